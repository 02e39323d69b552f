"""Packaging: README's commands, CI, plugin entry points, the public API."""

import pathlib
import re
import subprocess
import sys
from importlib.metadata import entry_points

import uas_codesign_mdao.api as uas

ROOT = pathlib.Path(__file__).resolve().parents[1]
COMPONENTS = ["GeometryComp", "VortexLatticeComp", "ProfileDragComp", "AeroCoefficientsComp",
              "FlatPerformanceComp", "StabilityComp"]


def quick_start_blocks():
    text = (ROOT / "README.md").read_text()
    section = re.split(r"^## .*[Qq]uick start.*$", text, maxsplit=1, flags=re.M)[1]
    section = section.split("\n## ", 1)[0]
    return [b.strip().splitlines() for b in re.findall(r"```bash\n(.*?)```", section, re.S)]


def test_readme_quick_start_has_two_bash_blocks_and_ci_runs_them():
    blocks = quick_start_blocks()
    assert len(blocks) == 2
    main_job, tests = blocks
    assert main_job[0].startswith("pip install")
    assert any("pytest" in line for line in tests)
    ci = [line.strip() for line in (ROOT / ".ci" / "run").read_text().splitlines()
          if line.strip() and not line.lstrip().startswith("#")]
    # every README command appears in CI, in README's order
    positions = [ci.index(cmd) for cmd in main_job + tests]
    assert positions == sorted(positions)


def test_openmdao_plugin_entry_points():
    comps = {ep.name: ep for ep in entry_points(group="openmdao_component")}
    groups = {ep.name: ep for ep in entry_points(group="openmdao_group")}
    for name in COMPONENTS:
        assert comps[name].load() is getattr(uas, name)
    assert groups["AeroGroup"].load() is uas.AeroGroup
    drivers = {ep.name: ep for ep in entry_points(group="openmdao_driver")}
    assert drivers["MultiObjectiveBayesianDriver"].load() is uas.MultiObjectiveBayesianDriver
    out = subprocess.run(["openmdao", "list_installed", "-i", "uas_codesign_mdao"],
                         capture_output=True, text=True, check=True).stdout
    for name in COMPONENTS + ["AeroGroup", "MultiObjectiveBayesianDriver"]:
        assert name in out
    commands = {ep.name: ep for ep in entry_points(group="openmdao_command")}
    import uas_codesign_mdao.xdsm as xdsm

    assert commands["uas_xdsm"].load() is xdsm.openmdao_command
    listed = subprocess.run(["openmdao", "--help"], capture_output=True, text=True,
                            check=True).stdout
    assert "uas_xdsm" in listed  # OpenMDAO's command line offers it


def test_console_script_is_installed():
    out = subprocess.run(["uas-codesign", "--help"], capture_output=True, text=True,
                         check=True).stdout
    assert "designs" in out and "aero" in out


def test_cores_do_not_import_openmdao():
    # the numerical cores, and the MOBO algorithm's ask/tell core
    code = ("import sys, uas_codesign_mdao.aero, uas_codesign_mdao.flight, "
            "uas_codesign_mdao.drivers.core; print('openmdao' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "False"


def test_api_reexports_the_cores_and_components():
    import uas_codesign_mdao._om_compat as compat
    import uas_codesign_mdao.aero as aero
    import uas_codesign_mdao.components as components
    import uas_codesign_mdao.drivers as drivers
    import uas_codesign_mdao.flight as flight

    for name in uas.__all__:
        source = next(m for m in (aero, components, flight, drivers, compat)
                      if hasattr(m, name))
        assert getattr(uas, name) is getattr(source, name), name


def _imports(path, module, is_package):
    """Modules of the package that ``path`` imports (module level or inside functions)."""
    import ast

    package = module if is_package else module.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[:len(parts) - node.level + 1])
                target = f"{base}.{node.module}" if node.module else base
            else:
                target = node.module or ""
            found.add(target)
            found.update(f"{target}.{alias.name}" for alias in node.names)
        elif isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
    return found


def test_the_package_has_no_import_cycles():
    """No module imports (at any depth, in any function) a module that imports it back;
    a module's own parent packages, which Python has already started importing, aside."""
    import pathlib

    import uas_codesign_mdao

    root = pathlib.Path(uas_codesign_mdao.__file__).parent
    modules = {}
    for path in root.rglob("*.py"):
        parts = list(path.relative_to(root.parent).with_suffix("").parts)
        is_package = parts[-1] == "__init__"
        modules[".".join(parts[:-1] if is_package else parts)] = (path, is_package)
    assert "uas_codesign_mdao.flight.strategy" in modules and len(modules) > 30
    graph = {}
    for name, (path, is_package) in modules.items():
        ancestors = {".".join(name.split(".")[:i]) for i in range(1, name.count(".") + 1)}
        graph[name] = {m for m in _imports(path, name, is_package)
                       if m in modules and m != name and m not in ancestors}
    cycles = []

    def walk(node, stack, done):
        if node in stack:
            cycles.append(stack[stack.index(node):] + [node])
            return
        if node in done:
            return
        for nxt in sorted(graph[node]):
            walk(nxt, stack + [node], done)
        done.add(node)

    done = set()
    for name in sorted(graph):
        walk(name, [], done)
    assert not cycles, "import cycles: " + "; ".join(" -> ".join(c) for c in cycles[:5])


def test_importing_the_package_changes_nothing_outside_it(tmp_path):
    """No OpenMDAO method is wrapped and no matplotlib backend chosen at import; the plots
    draw without pyplot, so a user's backend stays theirs, and they write PNGs."""
    import os
    import subprocess
    import sys

    code = ("import sys, matplotlib\n"
            "import uas_codesign_mdao.api, uas_codesign_mdao.cli, uas_codesign_mdao.plots as p\n"
            "import uas_codesign_mdao.study, uas_codesign_mdao.codesign\n"
            "from openmdao.approximation_schemes.finite_difference import FiniteDifference\n"
            "from openmdao.approximation_schemes.complex_step import ComplexStep\n"
            "from openmdao.core.problem import Problem\n"
            "assert not any(hasattr(m, 'restores_after_failure') for m in (\n"
            "    FiniteDifference.compute_approx_col_iter,\n"
            "    ComplexStep.compute_approx_col_iter, Problem.check_totals))\n"
            "assert matplotlib.rcParams['backend'] == 'svg', matplotlib.rcParams['backend']\n"
            "assert 'matplotlib.pyplot' not in sys.modules\n"
            f"p.hypervolume_plot({str(tmp_path / 'hv.png')!r}, [0.1, 0.2, 0.25])\n")
    env = dict(os.environ, MPLBACKEND="svg")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    assert (tmp_path / "hv.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_script_a_test_runs_imports_the_checkout_under_test(tmp_path):
    # tests run scripts (tests/drivers/resume_script.py, examples/*.py) as subprocesses,
    # whose path starts with the script's folder: conftest puts the checkout first
    script = tmp_path / "where.py"
    script.write_text("import uas_codesign_mdao\nprint(uas_codesign_mdao.__file__)\n")
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert pathlib.Path(out).resolve() == ROOT / "uas_codesign_mdao" / "__init__.py"


def test_tests_benchmarks_and_examples_use_no_private_names_of_the_package():
    """Through public interfaces only: no ``obj._name`` attribute and no ``_name`` import
    in tests, benchmarks or examples (the compat modules' own tests import them)."""
    attribute = re.compile(r"\.(_[a-z][A-Za-z0-9_]*)\b")
    private_import = re.compile(r"^\s*from [\w.]+ import .*\b(_[a-z]\w*)|^\s*import [\w.]*\._[a-z]")
    # not private: dunders, namedtuple's API, CPython's own
    allowed = {"_replace", "_asdict", "_fields", "_make", "_getframe", "_exit"}
    found = []
    for folder in ("tests", "benchmarks", "examples"):
        for path in sorted((ROOT / folder).rglob("*.py")):
            for number, line in enumerate(path.read_text().splitlines(), 1):
                # code, not comments or ``quoted`` names in docstrings
                code = re.sub(r"``.*?``", "", line.split("#", 1)[0])
                names = {m for m in attribute.findall(code) if m not in allowed}
                names -= {n for n in names if n.startswith("__")}
                if names or private_import.search(code):
                    found.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()}")
    compat = {"tests/drivers/test_om_compat.py", "tests/test_package.py"}
    found = [f for f in found if f.split(":", 1)[0] not in compat
             or "_om_compat" not in f and "_smt_compat" not in f]
    assert not found, "\n".join(found)

"""XDSM diagrams (pyXDSM) of any OpenMDAO problem, built from the live model.

:func:`xdsm_of` draws a set-up problem: the driver's block, named after the driver (its
``xdsm_label`` if it has one, else its class and optimizer) with what it returns (a
Pareto front for a multi-objective driver, a set of cases for a DOE driver, an optimal
design otherwise, or the driver's ``xdsm_returns``); one block per component (its path
in the model), stacked where a ``ParallelGroup`` runs them side by side; every
connection between components, from the driver's design variables and to its
objectives and constraints, labelled by the promoted variable names. A component that
runs an optimization of its own declares it with a method ``xdsm_inner_loop()``
returning a dict (``TrajectoryComp`` does)::

    {"optimizer": "inner optimizer's label",
     "analyses": [(name, label), ...],               # the inner loop's blocks, in order
     "connections": [(source, target, [labels]), ...],  # among "optimizer" and names
     "result": [labels]}                              # what the inner optimizer finds

It is drawn as one sub-optimization block, or with ``expand=True`` as its inner loop:
the inner optimizer (which receives the component's inputs and gives its outputs) and
its analyses. An ``om.SubmodelComp`` whose problem has a driver of its own is one too
(the paper's Fig. 1: the airframe's optimization, then its trajectories).

* :func:`codesign_xdsm`: the nested co-design (blocks, or the nested loops expanded);
* :func:`sequential_xdsm`: the sequential approach of the paper's Fig. 1 (one problem:
  the airframe's optimization in a SubmodelComp, then the trajectories);
* :func:`write_diagrams`: the three as ``.tex`` (and PDF with ``pdflatex``), what
  ``uas-codesign xdsm`` writes; ``openmdao uas_xdsm script.py`` draws a user's script.
"""

import pathlib
import shutil
import subprocess
import warnings

from openmdao.core.component import Component
from openmdao.core.parallel_group import ParallelGroup

_AUTO_IVC = "_auto_ivc"
#: how to get pyXDSM (the package's ``xdsm`` extra)
INSTALL = 'pip install "uas-codesign-mdao[xdsm]" (from a checkout: pip install ".[xdsm]")'


def require_pyxdsm():
    """Raise ImportError naming the install command when pyXDSM is missing."""
    try:
        import pyxdsm.XDSM  # noqa: F401
    except ImportError:
        raise ImportError(f"the XDSM diagrams need pyXDSM, which is not installed: "
                          f"{INSTALL}") from None


def _tex(name):
    return r"\text{" + str(name).replace("_", r"\_") + "}"


def model_graph(prob):
    """Components and their connections, from the live model.

    Returns
    -------
    components : list of (path, component)
        In execution order, without independent variables (OpenMDAO's automatic ones and
        any ``IndepVarComp``: their design variables come from the driver, the rest are
        fixed inputs).
    edges : dict of (source path, target path) -> sorted promoted names
        Component-to-component connections; the source is ``'driver'`` for inputs fed by
        design variables, the target ``'driver'`` for objectives and constraints.
    """
    from openmdao.core.indepvarcomp import IndepVarComp

    prob.final_setup()
    model = prob.model
    independent = {s.pathname for s in model.system_iter(recurse=True, typ=IndepVarComp)}
    components = [(s.pathname, s) for s in model.system_iter(recurse=True, typ=Component)
                  if not s.pathname.startswith(_AUTO_IVC) and s.pathname not in independent]
    paths = {p for p, _ in components}
    dv_sources = {meta["source"] for meta in
                  model.get_design_vars(recurse=True, use_prom_ivc=True).values()}
    edges = {}
    inputs = model.list_inputs(out_stream=None, prom_name=True, return_format="dict")
    for abs_name, meta in inputs.items():
        target = abs_name.rsplit(".", 1)[0]
        source_abs = model.get_source(abs_name)
        source = source_abs.rsplit(".", 1)[0]
        if source.startswith(_AUTO_IVC) or source in independent:
            if source_abs not in dv_sources:
                continue  # a fixed input, not a design variable
            source = "driver"
        elif source not in paths:
            continue
        # an input promoted nowhere is labelled by what arrives: the source's name
        prom = meta["prom_name"]
        edges.setdefault((source, target), set()).add(
            prom if "." not in prom else source_abs.rsplit(".", 1)[1])
    responses = list(model.get_objectives(recurse=True, use_prom_ivc=True).items()) + list(
        model.get_constraints(recurse=True, use_prom_ivc=True).items())
    for name, meta in responses:
        owner = meta["source"].rsplit(".", 1)[0]
        edges.setdefault((owner, "driver"), set()).add(name)
    return components, {k: sorted(v) for k, v in edges.items()}


def driver_label(driver):
    """The driver block's label: ``driver.xdsm_label``, else its class (and optimizer)."""
    label = getattr(driver, "xdsm_label", None)
    if label:
        return label
    name = type(driver).__name__
    if "optimizer" in driver.options:
        name += f" ({driver.options['optimizer']})"
    return name


def driver_returns(driver):
    """What the driver gives back: ``driver.xdsm_returns``, else by what it is."""
    from openmdao.drivers.doe_driver import DOEDriver

    returns = getattr(driver, "xdsm_returns", None)
    if returns:
        return returns
    if isinstance(driver, DOEDriver):
        return "DOE cases"
    if type(driver).__name__ == "Driver":
        return "model outputs"  # the plain driver runs the model once
    return "Pareto front" if driver.supports["multiple_objectives"] else "optimal design"


def _inner_loop(comp):
    """The component's ``xdsm_inner_loop()`` declaration, or None.

    An ``om.SubmodelComp`` whose problem has a driver of its own (an optimizer, a DOE)
    is a nested optimization too: its driver and components are its inner loop.
    """
    declare = getattr(comp, "xdsm_inner_loop", None)
    if callable(declare):
        return declare()
    from openmdao.components.submodel_comp import SubmodelComp
    from openmdao.core.driver import Driver

    if not isinstance(comp, SubmodelComp) or type(comp.problem.driver) is Driver:
        return None
    components, edges = model_graph(comp.problem)
    node = {"driver": "optimizer", **{p: p.replace(".", "_") for p, _ in components}}
    return {"optimizer": driver_label(comp.problem.driver),
            "analyses": [(node[p], p) for p, _ in components],
            "connections": [(node[a], node[b], labels) for (a, b), labels in edges.items()],
            "result": [driver_returns(comp.problem.driver)]}


def _parallel_paths(prob):
    """Paths of every ParallelGroup of the model."""
    return {g.pathname for g in prob.model.system_iter(recurse=True, typ=ParallelGroup)}


class _Builder:
    """One diagram: blocks, connections, outputs and the process, in pyXDSM."""

    def __init__(self, expand):
        from pyxdsm.XDSM import XDSM

        self.x = XDSM(use_sfmath=False)
        self.expand = expand
        self.entry, self.exit = {}, {}  # path -> the node its inputs enter / outputs leave
        self.process = []

    def add_problem(self, prob, components, edges):
        from pyxdsm.XDSM import FUNC, SUBOPT

        parallel = _parallel_paths(prob)
        for path, comp in components:
            node = path.replace(".", "_")
            stack = path.rsplit(".", 1)[0] in parallel if "." in path else False
            loop = _inner_loop(comp)
            if loop is None or not self.expand:  # one block (a nested optimization's: SUBOPT)
                self.x.add_system(node, FUNC if loop is None else SUBOPT, _tex(path),
                                  stack=stack)
                self.entry[path] = self.exit[path] = node
                self.process.append(node)
                continue
            opt = f"{node}_opt"
            self.x.add_system(opt, SUBOPT, _tex(f"{path}: {loop['optimizer']}"), stack=stack)
            nodes = {"optimizer": opt}
            for name, label in loop["analyses"]:
                nodes[name] = f"{node}_{name}"
                self.x.add_system(nodes[name], FUNC, _tex(label), stack=stack)
            for src, tgt, labels in loop["connections"]:
                self.x.connect(nodes[src], nodes[tgt], [_tex(v) for v in labels])
            self.x.add_output(opt, [_tex(v) for v in loop["result"]], side="right")
            self.entry[path] = self.exit[path] = opt
            self.process.extend([opt] + [nodes[n] for n, _ in loop["analyses"]] + [opt])
        for (src, tgt), labels in edges.items():
            self.x.connect(self.exit.get(src, src), self.entry.get(tgt, tgt),
                           [_tex(v) for v in labels])


def xdsm_of(prob, expand=False):
    """The pyXDSM diagram of a set-up problem (see the module docstring).

    Parameters
    ----------
    prob : om.Problem
        Set up (``final_setup`` is run here).
    expand : bool
        Draw every nested optimization (a component with ``xdsm_inner_loop()``) as its
        inner loop instead of one block.

    Returns
    -------
    pyxdsm.XDSM.XDSM
    """
    from pyxdsm.XDSM import LEFT, OPT

    require_pyxdsm()
    components, edges = model_graph(prob)
    b = _Builder(expand)
    b.x.add_system("driver", OPT, _tex(driver_label(prob.driver)))
    b.entry["driver"] = b.exit["driver"] = "driver"
    b.add_problem(prob, components, edges)
    b.x.add_output("driver", [_tex(driver_returns(prob.driver))], side=LEFT)
    b.x.add_process(["driver"] + b.process + ["driver"], arrow=True)
    return b.x


def codesign_xdsm(prob, expand=False):
    """The diagram of a co-design problem (from :func:`build_codesign_problem`).

    ``expand``: each trajectory optimization drawn as its inner loop (trajectory
    optimizer, flat map, flight model; x_T, u_T, g_T, J_T), the paper's nested
    architecture.
    """
    return xdsm_of(prob, expand=expand)


def sequential_xdsm(prob, expand=True):
    """The sequential approach (Fig. 1) of :func:`~uas_codesign_mdao.codesign.build_sequential`.

    One problem: the airframe's optimization (a SubmodelComp with SLSQP, expanded into
    its aero chain) feeding the two trajectory optimizations.
    """
    return xdsm_of(prob, expand=expand)


def write_diagrams(out, pdf=True, note=None):
    """Write the co-design (blocks and nested), and the sequential diagram into ``out``.

    ``codesign.tex`` (every nested trajectory optimization one block),
    ``codesign_nested.tex`` (each drawn as its inner loop) and ``sequential.tex`` (the
    paper's Fig. 1). pyXDSM and the folder are checked before anything is made. The
    ``.tex`` (and ``.tikz``) files are always written; with ``pdf`` the PDFs too when
    ``pdflatex`` exists and succeeds. Otherwise ``note`` (default: ``warnings.warn``)
    gets one line saying that PDFs were not built, and why. Returns the written files.
    """
    from .codesign import build_codesign_problem, build_sequential
    from .study import check_output_folder

    require_pyxdsm()
    out = pathlib.Path(out)
    check_output_folder(out)
    note = note or (lambda text: warnings.warn(text, stacklevel=3))
    # the problems are only set up: nothing is written into out by them
    codesign = build_codesign_problem(driver_options=dict(ledger_file=str(out / "unused.jsonl")))
    diagrams = {"codesign": codesign_xdsm(codesign),
                "codesign_nested": codesign_xdsm(codesign, expand=True),
                "sequential": sequential_xdsm(build_sequential())}
    return _write(diagrams, out, pdf, note)


def _write(diagrams, out, pdf, note):
    out.mkdir(parents=True, exist_ok=True)
    build = pdf and shutil.which("pdflatex") is not None
    if pdf and not build:
        note("PDFs not built: pdflatex not found (install a LaTeX distribution with TikZ, "
             "e.g. TeX Live; or pass --no-pdf); the .tex files are written")
    written = []
    for name, diagram in diagrams.items():
        diagram.write(name, build=False, outdir=str(out), quiet=True)
        written.append(out / f"{name}.tex")
        if build:
            try:
                # pdflatex resolves the .tex and its .tikz from the working directory
                subprocess.run(["pdflatex", "-halt-on-error", "-interaction=batchmode",
                                f"{name}.tex"], cwd=out, check=True, capture_output=True)
            except subprocess.CalledProcessError:
                note(f"PDF of {name} not built: pdflatex failed on {out / (name + '.tex')} "
                     f"(see {out / (name + '.log')})")
                continue
            for ext in ("aux", "log"):
                (out / f"{name}.{ext}").unlink(missing_ok=True)
            written.append(out / f"{name}.pdf")
    return written


# ------------------------------------------------- `openmdao uas_xdsm script.py`
def _openmdao_setup_parser(parser):
    parser.add_argument("file", nargs=1, help="Python script that sets up a Problem")
    parser.add_argument("-o", "--out", default="xdsm", help="output folder (default xdsm)")
    parser.add_argument("--expand", action="store_true",
                        help="draw nested optimizations as their inner loops")
    parser.add_argument("--no-pdf", action="store_true", help="only the .tex file")
    parser.add_argument("-p", "--problem", default=None, help="the Problem's name")


def _openmdao_exec(options, user_args):
    from . import _om_compat as compat

    out = pathlib.Path(options.out)

    def draw(prob):
        require_pyxdsm()
        stem = pathlib.Path(options.file[0]).stem
        for path in _write({stem: xdsm_of(prob, expand=options.expand)}, out,
                           not options.no_pdf, lambda text: print(f"uas_xdsm: {text}")):
            print(path)

    compat.run_script_at_final_setup(options.file[0], user_args, draw, options.problem)


def openmdao_command():
    """The ``openmdao uas_xdsm`` command (OpenMDAO's ``openmdao_command`` entry point)."""
    return (_openmdao_setup_parser, _openmdao_exec,
            "draw the XDSM diagram of the problem a script sets up")

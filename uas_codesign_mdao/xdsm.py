"""XDSM diagrams (pyXDSM) built from live OpenMDAO problems.

Block names are the components' paths in the model (``aero.geometry``,
``trajectories.efficiency``, ...), edge labels the promoted variable names, so the
diagram is the model: every component and every connection between components (and
from the driver's design variables, and to its objectives and constraints) appears.

* :func:`codesign_xdsm`: the nested multi-objective co-design (the MOBO driver, the
  aero chain, the two nested trajectory optimizers);
* :func:`sequential_xdsm`: the sequential approach of the paper's Fig. 1 (airframe
  optimized for L/D, then the trajectories of the one design).

``.tex`` (and ``.tikz``) files always; PDF when ``pdflatex`` exists.
"""

import pathlib
import shutil
import subprocess
import warnings

from openmdao.core.component import Component

from .components import TrajectoryComp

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
        In execution order, without OpenMDAO's automatic independent variables.
    edges : dict of (source path, target path) -> sorted promoted names
        Component-to-component connections; the source is ``'driver'`` for inputs fed by
        design variables, the target ``'driver'`` for objectives and constraints.
    """
    prob.final_setup()
    model = prob.model
    components = [(s.pathname, s) for s in model.system_iter(recurse=True, typ=Component)
                  if not s.pathname.startswith(_AUTO_IVC)]
    paths = {p for p, _ in components}
    dv_sources = {meta["source"] for meta in
                  model.get_design_vars(recurse=True, use_prom_ivc=True).values()}
    edges = {}
    inputs = model.list_inputs(out_stream=None, prom_name=True, return_format="dict")
    for abs_name, meta in inputs.items():
        target = abs_name.rsplit(".", 1)[0]
        source_abs = model.get_source(abs_name)
        source = source_abs.rsplit(".", 1)[0]
        if source.startswith(_AUTO_IVC):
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


def _diagram(prob, driver_name, driver_label, extra=None):
    from pyxdsm.XDSM import FUNC, LEFT, OPT, SUBOPT, XDSM

    components, edges = model_graph(prob)
    x = XDSM(use_sfmath=False)
    x.add_system(driver_name, OPT, _tex(driver_label))
    names = {"driver": driver_name}
    for path, comp in components:
        node = path.replace(".", "_")
        names[path] = node
        style = SUBOPT if isinstance(comp, TrajectoryComp) else FUNC
        x.add_system(node, style, _tex(path))
    for (src, tgt), labels in edges.items():
        x.connect(names[src], names[tgt], [_tex(v) for v in labels])
    if extra:
        extra(x, names)
    x.add_output(driver_name, [_tex(v) for v in ("Pareto front",)] if driver_label.startswith(
        "MultiObjective") else [_tex("optimal design")], side=LEFT)
    x.add_process([driver_name] + [names[p] for p, _ in components] + [driver_name],
                  arrow=True)
    return x, components, edges


def codesign_xdsm(prob):
    """The pyXDSM diagram of a co-design problem (from :func:`build_codesign_problem`)."""
    x, _, _ = _diagram(prob, "driver", "MultiObjectiveBayesianDriver (EHVI x PoF)")
    return x


def sequential_xdsm(prob, trajectory_prob):
    """The sequential approach (Fig. 1): step-1 problem, then the trajectories' problem.

    ``prob`` is :func:`build_sequential_problem`'s; ``trajectory_prob`` a problem whose
    trajectory components take the optimized design's coefficients (their blocks are
    appended, fed by the coefficient component after the optimizer has converged).
    """
    from pyxdsm.XDSM import SUBOPT

    def extra(x, names):
        for comp in trajectory_prob.model.system_iter(recurse=True, typ=TrajectoryComp):
            path = comp.pathname
            node = path.replace(".", "_")
            x.add_system(node, SUBOPT, _tex(path))
            x.connect(names["aero.coefficients"], node,
                      [_tex(v) for v in ("kL", "kD", "k_l", "k_m", "k_n")])
            x.add_output(node, [_tex("J_energy") if comp.options["objective"] == "efficiency"
                                else _tex("J_time")], side="right")

    x, _, _ = _diagram(prob, "driver", "ScipyOptimizeDriver (SLSQP, max L/D)", extra)
    return x


def write_diagrams(out, pdf=True, note=None):
    """Write both diagrams into folder ``out``; returns the written files.

    pyXDSM and the folder are checked before anything is made. The ``.tex`` (and
    ``.tikz``) files are always written; with ``pdf`` the PDFs too when ``pdflatex``
    exists and succeeds. Otherwise ``note`` (default: ``warnings.warn``) gets one line
    saying that PDFs were not built, and why.
    """
    from .codesign import build_codesign_problem, build_sequential_problem
    from .study import check_output_folder

    require_pyxdsm()
    out = pathlib.Path(out)
    check_output_folder(out)
    note = note or (lambda text: warnings.warn(text, stacklevel=3))
    # the problems are only set up: nothing is written into out by them
    codesign = build_codesign_problem(driver_options=dict(ledger_file=str(out / "unused.jsonl")))
    diagrams = {"codesign": codesign_xdsm(codesign),
                "sequential": sequential_xdsm(build_sequential_problem(), codesign)}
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

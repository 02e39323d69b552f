"""Run a design through real AVL (Drela & Youngren), via MDO Lab's ``optvl`` package.

This is the paper's own tool; the backend exists so users can check the built-in
vortex lattice against it. The AVL model is the one that reproduces
``tests/aero/data/avl_named_designs.json`` (to 1e-8 on every design):

* one surface with ``YDUPLICATE 0``, sections at the root (y = 0), the body edge,
  the elevon's inboard edge (when 0 < f_C < 1) and the tip;
* strips per section interval in proportion to its width (the body gets
  ``round(n * body_half_width / semispan)``), AVL cosine spacing in each interval;
* tip incidence lofted by AVL between the body edge and the tip; the section at
  the elevon edge carries AVL's lofted chord vector, so it changes nothing;
* controls ``elev`` (SgnDup +1) and ``ail`` (SgnDup -1), hinge at 0.75 chord.

AVL reports control derivatives per degree; they are returned per radian, under
the names of :data:`uas_codesign_mdao.aero.vlm.VLM_OUTPUTS`.
"""

import contextlib
import os
import sys
import tempfile

import numpy as np

from .geometry import PlanformOptions, check_design, planform_properties

_INSTALL_HINT = (
    "backend='avl' needs the optvl package (real AVL, compiled): "
    "pip install 'uas-codesign-mdao[avl]' (or pip install optvl)"
)


def import_optvl():
    """Optvl's ``OVLSolver`` (an ImportError saying what to install when it is missing)."""
    # optvl copies its shared library into a temporary folder and imports it from
    # there; with the temp folder itself on sys.path (a script run from /tmp) the
    # import collides, so load it with that entry hidden.
    tmp = os.path.realpath(tempfile.gettempdir())
    saved = list(sys.path)
    sys.path[:] = [p for p in sys.path if os.path.realpath(p or os.getcwd()) != tmp]
    try:
        from optvl import OVLSolver
    except ImportError as exc:  # pragma: no cover - exercised without the extra
        raise ImportError(_INSTALL_HINT) from exc
    finally:
        sys.path[:] = saved
    return OVLSolver


def avl_available():
    """True when the optvl package can be imported."""
    try:
        import_optvl()
    except ImportError:
        return False
    return True


@contextlib.contextmanager
def quiet_fortran_output():
    """Silence AVL's Fortran output, which bypasses sys.stdout."""
    sys.stdout.flush()
    saved = os.dup(1)
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
        try:
            yield
        finally:
            os.dup2(saved, 1)
            os.close(saved)


def avl_input_file(taper, sweep_le, twist_tip, control_fraction, options=None):
    """Text of the AVL geometry file of one design (see the module docstring)."""
    opts = options or PlanformOptions()
    check_design(taper, sweep_le, twist_tip, control_fraction)
    taper, sweep_le, twist_tip, control_fraction = (
        float(np.real(v)) for v in (taper, sweep_le, twist_tip, control_fraction))
    geo = planform_properties(taper, sweep_le, control_fraction, opts)
    cr, ct = opts.c_root, taper * opts.c_root
    yb, ys = opts.body_half_width, opts.semispan
    w = ys - yb
    tan = np.tan(np.radians(sweep_le))
    n = opts.num_spanwise
    n_body = opts.num_body_strips
    gamma = np.radians(twist_tip)
    twist_linear = opts.twist_law == "linear"

    # (y, x_le, chord, incidence_deg, has_control)
    sections = [(0.0, 0.0, cr, 0.0, False), (yb, 0.0, cr, 0.0, control_fraction >= 1.0)]
    y_in = ys - control_fraction * w
    split = 0.0 < control_fraction < 1.0
    if split:
        f = (y_in - yb) / w
        if twist_linear:
            chord, inc = cr + (ct - cr) * f, np.degrees(f * gamma)
        else:
            # AVL lofts the chord vector; a section carrying the lofted vector keeps
            # the loft of the undivided interval
            chsin = f * ct * np.sin(gamma)
            chcos = (1 - f) * cr + f * ct * np.cos(gamma)
            chord, inc = np.hypot(chsin, chcos), np.degrees(np.arctan2(chsin, chcos))
        sections.append((y_in, (y_in - yb) * tan, chord, inc, True))
    sections.append((ys, w * tan, ct, twist_tip, True))
    if twist_linear:
        raise NotImplementedError(
            "twist_law='linear' needs one AVL section per strip; only twist_law='avl' "
            "is available with backend='avl'")

    n_wing = n - n_body
    if split:
        n_in = int(min(max(1, round(n * (y_in - yb) / ys)), n_wing - 1))
        counts = [n_body, n_in, n_wing - n_in]
    else:
        counts = [n_body, n_wing]

    lines = [
        "uas-codesign-mdao design",
        "0.0",
        "0 0 0",
        f"{geo.S:.15g} {geo.mac:.15g} {opts.span:.15g}",
        f"{opts.x_cg:.15g} 0 0",
        "SURFACE",
        "wing",
        f"{opts.num_chordwise} 1.0",
        "YDUPLICATE",
        "0.0",
    ]
    for k, (y, x, chord, inc, control) in enumerate(sections):
        spacing = f" {counts[k]} 1.0" if k < len(counts) else ""
        lines += ["SECTION", f"{x:.15g} {y:.15g} 0 {chord:.15g} {inc:.15g}{spacing}"]
        if control and control_fraction > 0:
            lines += ["CONTROL", f"elev 1.0 {opts.hinge} 0 0 0 1",
                      "CONTROL", f"ail 1.0 {opts.hinge} 0 0 0 -1"]
    return "\n".join(lines) + "\n"


def solve_avl(taper, sweep_le, twist_tip, control_fraction, alpha=6.0, options=None):
    """Analyse one design with real AVL at the cruise point.

    Returns
    -------
    dict
        The same quantities as :func:`uas_codesign_mdao.aero.vlm.solve_vlm`.
    """
    OVLSolver = import_optvl()
    opts = options or PlanformOptions()
    text = avl_input_file(taper, sweep_le, twist_tip, control_fraction, opts)
    geo = planform_properties(taper, sweep_le, control_fraction, opts)
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "design.avl")
        with open(path, "w") as fh:
            fh.write(text)
        with quiet_fortran_output():
            solver = OVLSolver(geo_file=path)
            solver.set_variable("alpha", float(alpha))
            solver.set_variable("beta", 0.0)
            solver.execute_run()
            tot = solver.get_total_forces()
            sd = solver.get_stab_derivs()
            cd = solver.get_control_stab_derivs() if control_fraction > 0 else {}
    deg = 180.0 / np.pi
    a = np.radians(alpha)
    ca, sa = np.cos(a), np.sin(a)
    c = float(geo.mac)
    out = {
        "CL": tot["CL"],
        "CD_near": tot["CD"],
        "CDi": tot["CDff"],
        "CL_ff": tot["CLff"],
        "Cm": tot["Cm"],
        "CL_alpha": sd["dCL/dalpha"],
        "Cm_alpha": sd["dCm/dalpha"],
        "CY_beta": sd["dCY/dbeta"],
        "Cl_beta": sd["dCl'/dbeta"],
        "Cn_beta": sd["dCn'/dbeta"],
        "Cl_p": sd["dCl'/dp'"],
        "Cm_q": sd["dCm/dq'"],
        "Cn_r": sd["dCn'/dr'"],
        "CL_de": cd.get("dCL/delev", 0.0) * deg,
        "Cm_de": cd.get("dCm/delev", 0.0) * deg,
        "Cl_da": cd.get("dCl'/dail", 0.0) * deg,
        "Cn_da": cd.get("dCn'/dail", 0.0) * deg,
        "Cl_da_body": cd.get("dCl/dail", 0.0) * deg,
        "Cn_da_body": cd.get("dCn/dail", 0.0) * deg,
    }
    # body axes from stability axes (rotation by alpha about y)
    out["Cl_beta_body"] = out["Cl_beta"] * ca - out["Cn_beta"] * sa
    out["Cn_beta_body"] = out["Cn_beta"] * ca + out["Cl_beta"] * sa
    # normal force slope: CZ (up) = CL cos a + CD sin a
    cd_alpha = sd["dCD/dalpha"]
    out["CN_alpha"] = (out["CL_alpha"] * ca - tot["CL"] * sa + cd_alpha * sa
                       + tot["CD"] * ca)
    out["e"] = out["CL_ff"] ** 2 / (np.pi * float(geo.AR) * out["CDi"])
    out["x_np"] = opts.x_cg - c * out["Cm_alpha"] / out["CL_alpha"]
    out["static_margin"] = (out["x_np"] - opts.x_cg) / c
    out = {k: float(v) for k, v in out.items()}
    out.update(S=float(geo.S), b=opts.span, AR=float(geo.AR), mac=c,
               x_le_mac=float(geo.x_le_mac), x_ref=opts.x_cg)
    return out

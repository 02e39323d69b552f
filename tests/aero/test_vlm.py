"""Vortex lattice: analytic limits, the symmetry split, linearizations, convergence."""

import numpy as np
import pytest

from uas_codesign_mdao.aero import PlanformOptions, analyze_design
from uas_codesign_mdao.aero.geometry import (
    avl_spanwise_spacing,
    build_lattice,
    make_lattice,
    planform_properties,
)
from uas_codesign_mdao.aero.vlm import (
    influence_matrices,
    solve_lattice,
    solve_lattice_full,
)


def elliptic_lattice(aspect_ratio=8.0, semispan=1.0, nc=8, ns=40):
    """Unswept elliptic wing (straight quarter-chord line), AVL cosine spacing.

    The ellipse is inscribed strip by strip: exact chords at the strip edges,
    straight between them (as AVL sections would give); reference area and MAC
    are those of the polygon.
    """
    edges, centres = avl_spanwise_spacing(ns)
    ye = semispan * edges
    c0 = 4 * (4 * semispan ** 2 / aspect_ratio) / (np.pi * 2 * semispan)
    ce = c0 * np.sqrt(np.clip(1 - (ye / semispan) ** 2, 0, None))
    f = (centres - edges[:-1]) / np.diff(edges)
    yc = ye[:-1] + f * np.diff(ye)
    cc = ce[:-1] + f * np.diff(ce)
    lat = make_lattice(ye, yc, -ce / 4, ce, -cc / 4, cc, np.zeros(ns), nc)
    dy = np.diff(ye)
    area = 2 * np.sum(0.5 * (ce[1:] + ce[:-1]) * dy)
    c2 = 2 * np.sum(dy * (ce[:-1] ** 2 + ce[:-1] * ce[1:] + ce[1:] ** 2) / 3)
    return lat, area, 2 * semispan, c2 / area

def test_elliptic_wing_span_efficiency_and_helmbold_slope():
    ar = 8.0
    lat, S, b, mac = elliptic_lattice(ar)
    res = solve_lattice(lat, S, b, mac, x_ref=0.0, alpha=5.0)
    ar = b * b / S  # the polygon's aspect ratio (within 0.1 % of 8)
    assert res["e"] == pytest.approx(1.0, abs=0.01)
    helmbold = 2 * np.pi * ar / (2 + np.sqrt(ar ** 2 + 4))
    assert res["CL_alpha"] == pytest.approx(helmbold, rel=0.04)
    # Trefftz and near-field lift agree; induced drag is CL^2/(pi AR e)
    assert res["CL_ff"] == pytest.approx(res["CL"], rel=0.01)
    assert res["CDi"] == pytest.approx(res["CL_ff"] ** 2 / (np.pi * ar), rel=0.01)


def _kernel_3d(points, a, b):
    """Independent horseshoe Biot-Savart (3-D, segment by segment, legs to +x)."""
    far = 1e6

    def segment(p, x1, x2):
        r1, r2 = p - x1, p - x2
        c = np.cross(r1, r2)
        c2 = np.sum(c * c, axis=-1)
        r0 = x2 - x1
        k = np.sum(r0 * (r1 / np.linalg.norm(r1, axis=-1)[..., None]
                         - r2 / np.linalg.norm(r2, axis=-1)[..., None]), axis=-1)
        with np.errstate(invalid="ignore", divide="ignore"):
            v = c * (k / c2)[..., None] / (4 * np.pi)
        return np.where(c2[..., None] > 1e-20, v, 0.0)

    p = points[:, None, :]
    a_far = a + np.array([far, 0, 0])
    b_far = b + np.array([far, 0, 0])
    return segment(p, a_far, a) + segment(p, a, b) + segment(p, b, b_far)


def test_planar_kernel_equals_general_biot_savart():
    lat = build_lattice(0.3, 30.0, -3.0, 0.6, PlanformOptions(num_chordwise=3, num_spanwise=8))
    n = lat.rc.shape[0] * lat.rc.shape[1]
    rc = lat.rc.reshape(n, 3)
    rv1, rv2 = lat.rv1.reshape(n, 3), lat.rv2.reshape(n, 3)
    direct, mirror = influence_matrices(rc, lat.rv1, lat.rv2)
    v = _kernel_3d(rc, rv1[None], rv2[None])
    flip = np.array([1, -1, 1])
    vm = _kernel_3d(rc, (rv2 * flip)[None], (rv1 * flip)[None])
    # planar: the induced velocity is normal to the plane
    assert np.abs(v[..., :2]).max() < 1e-12
    np.testing.assert_allclose(direct, v[..., 2], rtol=1e-5, atol=1e-9)
    np.testing.assert_allclose(mirror, vm[..., 2], rtol=1e-5, atol=1e-9)


@pytest.fixture(scope="module")
def coarse():
    opts = PlanformOptions(num_chordwise=6, num_spanwise=16)
    design = (0.47, 37.5, -4.5, 0.7)
    lat = build_lattice(*design, opts)
    geo = planform_properties(0.47, 37.5, 0.7, opts)
    args = (lat, geo.S, opts.span, geo.mac, opts.x_cg)
    return args, solve_lattice(*args)


def test_symmetric_wing_has_no_lateral_forces_at_zero_sideslip(coarse):
    args, lin = coarse
    full = solve_lattice_full(*args)
    for key in ("CY", "Cl", "Cn", "Cl_body", "Cn_body"):
        assert abs(full[key]) < 1e-14
    # the symmetric half-system gives the unsplit system's answer
    assert full["CL"] == pytest.approx(lin["CL"], rel=1e-13)
    assert full["Cm"] == pytest.approx(lin["Cm"], rel=1e-12)
    assert full["CD_near"] == pytest.approx(lin["CD_near"], rel=1e-12)


@pytest.mark.parametrize("ours, theirs, kwarg, scale", [
    ("CL_alpha", "CL", "alpha", np.pi / 180),
    ("Cm_alpha", "Cm", "alpha", np.pi / 180),
    ("CY_beta", "CY", "beta", np.pi / 180),
    ("Cn_beta", "Cn", "beta", np.pi / 180),
    ("Cl_beta", "Cl", "beta", np.pi / 180),
    ("Cn_beta_body", "Cn_body", "beta", np.pi / 180),
    ("CL_de", "CL", "elevator", np.pi / 180),
    ("Cm_de", "Cm", "elevator", np.pi / 180),
    ("Cl_da", "Cl", "aileron", np.pi / 180),
    ("Cn_da", "Cn", "aileron", np.pi / 180),
    ("Cl_da_body", "Cl_body", "aileron", np.pi / 180),
    ("Cn_da_body", "Cn_body", "aileron", np.pi / 180),
    ("Cl_p", "Cl", 0, 1.0),
    ("Cm_q", "Cm", 1, 1.0),
    ("Cn_r", "Cn", 2, 1.0),
])
def test_linearized_derivatives_are_slopes_of_the_full_solution(coarse, ours, theirs, kwarg,
                                                                scale):
    args, lin = coarse
    h = 1e-3

    def run(sign):
        if isinstance(kwarg, int):
            rates = [0.0, 0.0, 0.0]
            rates[kwarg] = sign * h
            return solve_lattice_full(*args, rates=tuple(rates))[theirs]
        value = sign * h + (6.0 if kwarg == "alpha" else 0.0)
        return solve_lattice_full(*args, **{kwarg: value})[theirs]

    slope = (run(1) - run(-1)) / (2 * h * scale)
    assert lin[ours] == pytest.approx(slope, rel=1e-6, abs=1e-9)


def test_circulation_is_linear_in_the_freestream(coarse):
    args, _ = coarse
    # Gamma = Gx cos(a) + Gz sin(a), so the Trefftz lift fits A cos + B sin exactly
    cl = {a: solve_lattice(*args, alpha=a)["CL_ff"] for a in (0.0, 4.0, 9.0)}
    r = np.radians
    m = np.array([[np.cos(r(0.0)), np.sin(r(0.0))], [np.cos(r(4.0)), np.sin(r(4.0))]])
    coef = np.linalg.solve(m, [cl[0.0], cl[4.0]])
    assert coef @ [np.cos(r(9.0)), np.sin(r(9.0))] == pytest.approx(cl[9.0], rel=1e-12)
    # derivatives do not depend on which alpha they are taken at to first order
    lo = solve_lattice(*args, alpha=5.9)
    hi = solve_lattice(*args, alpha=6.1)
    assert (hi["CL"] - lo["CL"]) / np.radians(0.2) == pytest.approx(
        solve_lattice(*args)["CL_alpha"], rel=1e-5)


def test_moment_transfer_about_any_reference_point():
    design = dict(taper=0.3, sweep_le=35.0, twist_tip=-2.0, control_fraction=0.5)
    base = analyze_design(**design, num_chordwise=6, num_spanwise=16, x_cg=0.13)
    for x in (0.05, 0.2):
        moved = analyze_design(**design, num_chordwise=6, num_spanwise=16, x_cg=x)
        # exact: the normal force transfers the moment
        assert moved["Cm_alpha"] == pytest.approx(
            base["Cm_alpha"] + (x - 0.13) * base["CN_alpha"] / base["mac"], rel=1e-10)
        # AVL's neutral-point relation, with CL_alpha for CN_alpha, holds to ~1 %
        assert moved["Cm_alpha"] == pytest.approx(
            -base["CL_alpha"] * (base["x_np"] - x) / base["mac"], rel=0.02)
        # so AVL's x_np drifts by (x - x0)(1 - CN_alpha/CL_alpha), well under 1 % MAC
        drift = (x - 0.13) * (1 - base["CN_alpha"] / base["CL_alpha"])
        assert moved["x_np"] == pytest.approx(base["x_np"] + drift, rel=1e-10)
        assert abs(drift) < 0.01 * base["mac"]
        assert moved["CL"] == pytest.approx(base["CL"], rel=1e-13)


def test_results_converge_as_the_lattice_is_refined():
    design = dict(taper=0.47, sweep_le=37.499, twist_tip=-4.5, control_fraction=0.7)
    levels = [(4, 10), (8, 20), (16, 40), (24, 80)]
    res = [analyze_design(**design, num_chordwise=nc, num_spanwise=ns) for nc, ns in levels]
    for key in ("CL", "CL_alpha", "CDi", "Cm_alpha", "Cn_beta", "CL_de", "Cl_da"):
        vals = np.array([r[key] for r in res])
        steps = np.abs(np.diff(vals))
        assert steps[-1] < steps[0], key
        assert steps[-1] < 0.02 * abs(vals[-1]), key


def test_no_control_surface_gives_zero_control_derivatives():
    res = analyze_design(0.5, 30.0, 0.0, 0.0, num_chordwise=4, num_spanwise=12)
    for key in ("CL_de", "Cm_de", "Cl_da", "Cn_da", "Cl_da_body", "Cn_da_body"):
        assert res[key] == 0.0
    assert all(np.isfinite(v) for v in res.values())


def test_sweep_buys_stability():
    # docs/modelling.md section 3: with the CG fixed, sweep moves the neutral point aft
    unswept = analyze_design(0.47, 0.0, -4.5, 0.7, num_chordwise=6, num_spanwise=16)
    swept = analyze_design(0.47, 45.0, -4.5, 0.7, num_chordwise=6, num_spanwise=16)
    assert unswept["Cm_alpha"] > 0 > swept["Cm_alpha"]
    assert unswept["Cn_beta"] < 0 < swept["Cn_beta"]

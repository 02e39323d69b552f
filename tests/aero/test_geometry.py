"""Planform and lattice: reference values, continuity, twist law, bad input."""

import warnings

import numpy as np
import pytest

from uas_codesign_mdao.aero import BOUND_TOLERANCE, DesignOutOfBoundsWarning, PlanformOptions
from uas_codesign_mdao.aero.geometry import (
    DESIGN_BOUNDS,
    avl_chordwise_spacing,
    avl_spanwise_spacing,
    build_lattice,
    check_design,
    planform_properties,
)

from ..conftest import reference_design_inputs


def test_planform_matches_avl_reference(avl_reference):
    for entry in avl_reference["designs"]:
        d = reference_design_inputs(entry)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DesignOutOfBoundsWarning)
            geo = planform_properties(d["taper"], d["sweep_le"], d["control_fraction"])
        out, elev = entry["outputs"], entry["elevon"]
        assert geo.S == pytest.approx(0.06 + 0.12 * (1 + d["taper"]), rel=1e-14)
        assert geo.S == pytest.approx(out["S"], rel=1e-12)
        assert geo.AR == pytest.approx(out["AR"], rel=1e-12)
        assert geo.mac == pytest.approx(out["mac"], rel=1e-12)
        assert geo.x_le_mac == pytest.approx(out["x_le_mac"], rel=1e-12)
        assert geo.elevon_area == pytest.approx(elev["area"], rel=1e-12)
        # the reference centroids come from a quadrature (agree to 3e-6)
        assert geo.elevon_x_centroid == pytest.approx(elev["x_centroid"], rel=1e-5)
        assert geo.elevon_y_centroid == pytest.approx(elev["y_centroid"], rel=1e-5)
        assert geo.elevon_y_inboard == pytest.approx(elev["y0"], rel=1e-12)


def test_mesh_integrates_to_the_planform():
    opts = PlanformOptions(num_chordwise=6, num_spanwise=30)
    lat = build_lattice(0.3, 30.0, 2.0, 0.5, opts)
    geo = planform_properties(0.3, 30.0, 0.5, opts)
    le, te = lat.mesh[0], lat.mesh[-1]
    chord = te[:, 0] - le[:, 0]
    y = le[:, 1]
    # straight-tapered between edges: the trapezoid rule is exact
    area = 2 * np.sum(0.5 * (chord[1:] + chord[:-1]) * np.diff(y))
    assert area == pytest.approx(geo.S, rel=1e-13)
    # x of the area centroid by exact integration of each trapezoid
    x_mid = 0.5 * (le[:, 0] + te[:, 0])
    xc = 2 * np.sum(np.diff(y) * (chord[:-1] * (2 * x_mid[:-1] + x_mid[1:])
                                  + chord[1:] * (x_mid[:-1] + 2 * x_mid[1:])) / 6) / area
    assert xc == pytest.approx(geo.x_centroid, rel=1e-12)
    # elevon mask: its share of panel area equals the elevon's area
    panel = np.diff(lat.mesh[:, :, 0], axis=0)  # chordwise lengths (nc, ns+1)
    panel_area = 0.5 * (panel[:, 1:] + panel[:, :-1]) * np.diff(y)[None, :]
    # the hinge element is counted by chord fraction, as AVL does, so compare the
    # mask against the exact area with the hinge element's share weighted the same way
    assert np.all((lat.deflected >= 0) & (lat.deflected <= 1))
    assert np.sum(lat.deflected.T * panel_area) == pytest.approx(geo.elevon_area, rel=0.02)


def test_lattice_topology_is_fixed_and_continuous_in_the_design():
    opts = PlanformOptions(num_chordwise=8, num_spanwise=20)
    base = build_lattice(0.47, 37.5, -4.5, 0.7, opts)
    for design in [(0.05, 0.0, 5.0, 0.0), (1.0, 45.0, -5.0, 1.0), (0.5, 10.0, 0.0, 0.03)]:
        assert build_lattice(*design, opts).rc.shape == base.rc.shape
    # the elevon mask moves continuously as f_C sweeps across a strip edge
    fcs = np.linspace(0.6, 0.8, 401)
    areas = [build_lattice(0.47, 37.5, -4.5, f, opts).deflected.sum() for f in fcs]
    jumps = np.abs(np.diff(areas))
    assert jumps.max() < 5 * np.median(jumps[jumps > 0])
    assert np.all(np.diff(areas) >= 0)


def test_avl_twist_law_matches_avl_loft_strip_by_strip():
    opts = PlanformOptions(num_chordwise=4, num_spanwise=24)
    taper, twist = 0.3, -4.5
    lat = build_lattice(taper, 30.0, twist, 0.5, opts)
    y = lat.y_cp
    f = np.clip((y - 0.1) / 0.4, 0.0, 1.0)
    cr, ct, g = 0.3, 0.3 * taper, np.radians(twist)
    # AVL makesurf: chord projections lofted linearly, incidence = atan2 of them
    expected = np.arctan2(f * ct * np.sin(g), (1 - f) * cr + f * ct * np.cos(g))
    np.testing.assert_allclose(lat.incidence, expected, rtol=0, atol=1e-14)
    linear = build_lattice(taper, 30.0, twist, 0.5,
                           PlanformOptions(num_chordwise=4, num_spanwise=24,
                                           twist_law="linear"))
    np.testing.assert_allclose(linear.incidence, f * g, atol=1e-14)
    # the two laws agree at root and tip only; with taper 0.3 AVL's loft lags inboard
    inner = (f > 0.05) & (f < 0.95)
    assert np.all(np.abs(lat.incidence[inner]) < np.abs(linear.incidence[inner]))


def test_avl_spacings():
    edges, centres = avl_spanwise_spacing(4)
    np.testing.assert_allclose(edges, 0.5 * (1 - np.cos(np.pi * np.arange(0, 9, 2) / 8)))
    np.testing.assert_allclose(centres, 0.5 * (1 - np.cos(np.pi * np.arange(1, 9, 2) / 8)))
    xe, xv, xc = avl_chordwise_spacing(1)
    # one element: vortex at 1/4 and control point at 3/4 of the chord (AVL's classic)
    assert xe.tolist() == [0.0, 1.0]
    assert xv[0] == pytest.approx(0.5 * (1 - np.cos(np.pi / 3)))
    assert xc[0] == pytest.approx(0.5 * (1 - np.cos(2 * np.pi / 3)))


@pytest.mark.parametrize("name, value, message", [
    ("taper", 0.0, r"taper must lie in \[0.05, 1.0\]"),
    ("taper", float("nan"), r"taper must lie in \[0.05, 1.0\]"),
    ("sweep_le", 90.0, r"sweep_le must lie in \[0.0, 45.0\] deg"),
    ("twist_tip", -12.0, r"twist_tip must lie in \[-5.0, 5.0\] deg \(accepted"),
    ("control_fraction", 1.5, r"control_fraction must lie in \[0.0, 1.0\]"),
    ("control_fraction", float("inf"), r"control_fraction must lie in"),
])
def test_bad_design_values_name_the_variable(name, value, message):
    design = dict(taper=0.47, sweep_le=37.5, twist_tip=-4.5, control_fraction=0.7)
    design[name] = value
    with pytest.raises(ValueError, match=message):
        build_lattice(**design)


DEFAULT = dict(taper=0.47, sweep_le=37.5, twist_tip=-4.5, control_fraction=0.7)
#: the hard ranges (twist: the accepted one, wider than the paper's box)
HARD = dict(DESIGN_BOUNDS, twist_tip=(-10.0, 10.0))


def _past(name, ranges, fraction):
    """Designs ``fraction`` of the tolerance past each end of ``ranges[name]``."""
    low, high = ranges[name]
    tol = BOUND_TOLERANCE * (high - low)
    return [dict(DEFAULT, **{name: low - fraction * tol}),
            dict(DEFAULT, **{name: high + fraction * tol})]


@pytest.mark.parametrize("name", list(DESIGN_BOUNDS))
def test_values_a_tolerance_past_a_bound_are_accepted_silently(name):
    """A finite-difference step off a bound (OpenMDAO: 1e-6) evaluates, without a warning."""
    assert BOUND_TOLERANCE == 1e-4
    for design in _past(name, DESIGN_BOUNDS, 0.99):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            assert check_design(**design) == tuple(design.values())
    for design in _past(name, HARD, 1.01):
        with pytest.raises(ValueError, match=rf"^{name} must lie in \[.*\]( deg)?.*; got "):
            check_design(**design)
    if HARD[name] != DESIGN_BOUNDS[name]:  # the twist: warnings between box and range
        for design in _past(name, DESIGN_BOUNDS, 1.01) + _past(name, HARD, 0.99):
            with pytest.warns(DesignOutOfBoundsWarning, match=name):
                check_design(**design)


def test_elevon_stays_on_the_outer_wing_past_the_bounds():
    opts = PlanformOptions(num_chordwise=4, num_spanwise=12)
    tol = BOUND_TOLERANCE
    full = build_lattice(0.47, 37.5, -4.5, 1.0, opts).deflected
    assert np.array_equal(build_lattice(0.47, 37.5, -4.5, 1.0 + 0.5 * tol, opts).deflected,
                          full)
    assert np.all(full[:opts.num_body_strips] == 0)
    assert np.all(full[opts.num_body_strips:].sum(axis=1) > 0)
    assert np.all(build_lattice(0.47, 37.5, -4.5, -0.5 * tol, opts).deflected == 0)


@pytest.mark.parametrize("fc", [0.0, 1.0])
def test_elevon_derivative_on_a_bound_is_the_one_sided_difference_inwards(fc):
    """The elevon's edge is on a strip edge at f_C = 0 and 1: the complex step gives the
    derivative into [0, 1], the forward difference at 0 (it grows on the tip strip) and
    the backward one at 1 (past 1 the elevon cannot grow: forward would give zero)."""
    opts = PlanformOptions(num_chordwise=4, num_spanwise=12)
    h = 1e-7

    def mask(f):
        return build_lattice(0.47, 37.5, -4.5, f, opts).deflected

    complex_step = np.imag(mask(fc + 1e-30j)) / 1e-30
    inwards = (mask(fc + h) - mask(fc)) / h if fc == 0.0 else (mask(fc) - mask(fc - h)) / h
    assert complex_step == pytest.approx(inwards, rel=1e-6, abs=1e-6)
    assert np.abs(complex_step).sum() > 1.0
    if fc == 1.0:  # the side past the bound is flat
        assert np.all((mask(fc + h) - mask(fc)) == 0.0)


def test_elevon_centroid_is_smooth_down_to_no_elevon():
    """As f_C -> 0 the elevon shrinks onto the tip chord behind the hinge: its centroid
    tends to that chord's middle, so the paper model's pitch lever arm is continuous."""
    opts = PlanformOptions()
    taper, sweep = 0.47, 37.5
    ct = taper * opts.c_root
    w = opts.semispan - opts.body_half_width
    x_tip = w * np.tan(np.radians(sweep)) + (opts.hinge + 0.5 * (1 - opts.hinge)) * ct
    for fc in (0.0, 1e-9):
        geo = planform_properties(taper, sweep, fc, opts)
        assert geo.elevon_x_centroid == pytest.approx(x_tip, abs=1e-8)
        assert geo.elevon_y_centroid == pytest.approx(opts.semispan, abs=1e-8)
    assert planform_properties(taper, sweep, 0.0, opts).elevon_area == 0.0
    # complex-step slope of the centroid at 0 equals the forward difference
    cs = np.imag(planform_properties(taper, sweep, 1e-30j, opts).elevon_x_centroid) / 1e-30
    fd = (planform_properties(taper, sweep, 1e-6, opts).elevon_x_centroid - x_tip) / 1e-6
    assert cs == pytest.approx(fd, rel=1e-5)


def test_table1_design3_twist_warns_but_is_accepted():
    with pytest.warns(DesignOutOfBoundsWarning, match="twist_tip = -6.083"):
        lat = build_lattice(0.167, 45.0, -6.083, 1.0)
    assert np.all(np.isfinite(lat.normal))


@pytest.mark.parametrize("kwargs, message", [
    (dict(num_spanwise=-3), r"num_spanwise must be an integer >= 4"),
    (dict(num_chordwise=0), r"num_chordwise must be an integer >= 1"),
    (dict(num_chordwise=2.5), r"num_chordwise must be an integer"),
    (dict(twist_law="cubic"), r"twist_law must be one of \('avl', 'linear'\)"),
    (dict(hinge=1.2), r"hinge must lie in \(0, 1\)"),
    (dict(span=-1.0), r"span must be a finite positive number"),
    (dict(body_width=2.0), r"body_width must be smaller than span"),
])
def test_bad_options_name_the_option(kwargs, message):
    with pytest.raises(ValueError, match=message):
        PlanformOptions(**kwargs)

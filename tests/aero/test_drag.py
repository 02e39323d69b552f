"""The profile-drag build-up: textbook limits, a hand computation, trends, bad options."""

import math

import numpy as np
import pytest

from uas_codesign_mdao.aero import NAMED_DESIGNS, PlanformOptions
from uas_codesign_mdao.aero.drag import (
    ProfileDragOptions,
    form_factor,
    profile_drag,
    skin_friction,
)


def test_skin_friction_is_blasius_and_prandtl_schlichting():
    assert skin_friction(1e6, 1.0) == pytest.approx(1.328e-3, rel=1e-12)
    assert skin_friction(1e6, 0.0) == pytest.approx(0.455 / 6.0 ** 2.58, rel=1e-12)
    mixed = skin_friction(4e5, 0.3)
    assert mixed == pytest.approx(0.3 * 1.328 / math.sqrt(4e5)
                                  + 0.7 * 0.455 / math.log10(4e5) ** 2.58, rel=1e-12)
    # turbulent friction is higher than laminar at these Reynolds numbers
    assert skin_friction(3.5e5, 0.0) > 2 * skin_friction(3.5e5, 1.0)


def test_form_factor_limits():
    # no sweep, no compressibility: Hoerner's 1 + 2 t/c plus Shevell's quartic term
    assert form_factor(0.12, 0.0, 0.0) == pytest.approx(1 + 0.24 + 100 * 0.12 ** 4, rel=1e-14)
    # sweep lowers the supervelocities, Mach raises them; zero thickness: no form drag
    assert form_factor(0.12, math.radians(40.0), 0.0) < form_factor(0.12, 0.0, 0.0)
    assert form_factor(0.12, 0.0, 0.5) > form_factor(0.12, 0.0, 0.0)
    assert form_factor(0.0, 0.3, 0.3) == 1.0


def test_rectangular_unswept_wing_by_hand():
    """Taper 1, no sweep: three rectangles of chord 0.3 m (a hand computation)."""
    opt = ProfileDragOptions()
    res = profile_drag(1.0, 0.0, PlanformOptions(), opt)
    re = 1.225 * 22.0 * 0.3 / 1.789e-5
    cf = 0.455 / math.log10(re) ** 2.58
    mach = 22.0 / 340.3
    z = (2 - mach ** 2) / math.sqrt(1 - mach ** 2)
    S = 0.3 * 1.0
    expected = 0.0
    for area, t in ((0.3 * 0.2, 0.12), (0.3 * 0.8, 0.10)):
        expected += cf * (1 + z * t + 100 * t ** 4) * area * (1.977 + 0.52 * t) / S
    assert res["S"] == pytest.approx(S, rel=1e-14)
    assert res["CD0"] == pytest.approx(expected, rel=1e-12)
    assert res["wing"]["Re"] == pytest.approx(re, rel=1e-12)


def test_default_design_and_trends():
    d = NAMED_DESIGNS["default"]
    res = profile_drag(d["taper"], d["sweep_le"])
    # the value docs/departures.md section 20 quotes (thickness 0.10 / 0.12, turbulent)
    assert res["CD0"] == pytest.approx(0.01318, abs=5e-5)
    assert res["wing"]["Re"] == pytest.approx(3.47e5, rel=1e-2)
    # taper moves it through the outer wing's chords, sweep through the form factor
    assert profile_drag(0.05, 20.0)["CD0"] > profile_drag(1.0, 20.0)["CD0"]
    assert profile_drag(0.5, 45.0)["CD0"] < profile_drag(0.5, 0.0)["CD0"]
    # more laminar flow, less drag; excrescences scale it
    assert profile_drag(0.47, 37.5, options=ProfileDragOptions(laminar_fraction=0.5))[
        "CD0"] < res["CD0"]
    assert profile_drag(0.47, 37.499, options=ProfileDragOptions(misc=0.1))["CD0"] == \
        pytest.approx(1.1 * res["CD0"], rel=1e-12)
    # twist and the elevon do not enter: the profile drag is the planform's


def test_complex_step_matches_finite_differences():
    h = 1e-30
    for taper, sweep in ((0.47, 37.5), (0.05, 0.0), (1.0, 45.0)):
        cs_t = profile_drag(taper + 1j * h, sweep)["CD0"].imag / h
        cs_s = profile_drag(taper, sweep + 1j * h)["CD0"].imag / h
        fd_t = (profile_drag(taper + 1e-6, sweep)["CD0"]
                - profile_drag(taper - 1e-6, sweep)["CD0"]) / 2e-6
        fd_s = (profile_drag(taper, sweep + 1e-5)["CD0"]
                - profile_drag(taper, sweep - 1e-5)["CD0"]) / 2e-5
        assert cs_t == pytest.approx(fd_t, rel=1e-6)
        assert cs_s == pytest.approx(fd_s, rel=1e-6, abs=1e-12)
    assert np.isfinite(cs_t)


@pytest.mark.parametrize("field, value, message", [
    ("thickness_wing", 0.5, r"profile drag thickness_wing must lie in \(0, 0.3\]; got 0.5"),
    ("laminar_fraction", -0.1, r"laminar_fraction must lie in \[0, 1\]; got -0.1"),
    ("velocity", float("nan"), r"velocity must lie in \(0, inf\); got nan"),
    ("misc", True, r"misc must lie in \[0, 1\]; got True"),
])
def test_bad_options_name_the_field_and_its_range(field, value, message):
    with pytest.raises(ValueError, match=message):
        ProfileDragOptions(**{field: value})
    with pytest.raises(ValueError, match=r"velocity 400 m/s is not subsonic"):
        ProfileDragOptions(velocity=400.0)

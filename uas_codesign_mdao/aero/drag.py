"""Profile (zero-lift) drag of the planform: a component build-up.

Pure numpy, complex-step safe. The vortex lattice is inviscid: it gives the induced
drag only. The flat flight model (paper eq. 6a) needs the drag at zero lift,
``kD = q CD0`` (``docs/departures.md``, section 20), which comes from the skin friction
of the airframe's wetted surface, estimated the way a conceptual-design build-up does::

    CD0 = (1 + misc) / S  sum_c  Cf(Re_c) FF_c S_wet,c

over three components: the centre body (``|y| <= body_width / 2``, chord ``c_root``)
and the two outer-wing panels (trapezoids from ``c_root`` to ``taper c_root`` with the
leading-edge sweep). Per component:

* ``Re_c = rho V c_c / mu`` on the component's own mean aerodynamic chord ``c_c``;
* flat-plate skin friction, laminar (Blasius, ``1.328 / sqrt(Re)``) over
  ``laminar_fraction`` of the chord and turbulent (Prandtl-Schlichting,
  ``0.455 / log10(Re)^2.58``) over the rest, weighted by those fractions;
* a thickness form factor, Shevell's ``FF = 1 + Z t/c + 100 (t/c)^4`` with
  ``Z = (2 - M^2) cos(L) / sqrt(1 - M^2 cos(L)^2)`` and ``L`` the sweep of the
  quarter-chord line (at M -> 0 and no sweep Hoerner's ``1 + 2 t/c``): sweep lowers
  the supervelocities, so a swept panel has less form drag;
* the wetted area of a wing of thickness ratio ``t/c``,
  ``S_wet = S_exposed (1.977 + 0.52 t/c)`` (both surfaces and the thickness); a
  blended wing body has no fuselage hiding any of its planform.

Taper moves the result through the outer panels' chords (Reynolds numbers) and area,
sweep through the form factor. Assumed (the defaults of :class:`ProfileDragOptions`,
every one an option): airfoil thickness ratio 0.10 on the outer wing and 0.12 on the
centre body, fully turbulent boundary layers (``laminar_fraction = 0``: a small
airframe of foam and tape, with a propeller), no interference or excrescence drag
(``misc = 0``), sea-level ISA air (``rho = 1.225 kg/m^3``, ``mu = 1.789e-5 Pa s``,
speed of sound 340.3 m/s) at the cruise speed 22 m/s. On the default design this gives
CD0 = 0.0132 at Re = 3.5e5 on the outer wing's mean chord.
"""

from dataclasses import dataclass, fields

import numpy as np

from .geometry import PlanformOptions

_DEG = np.pi / 180.0  # np.deg2rad rejects complex-step values


@dataclass(frozen=True)
class ProfileDragOptions:
    """Assumptions of the profile-drag build-up (SI units).

    Attributes
    ----------
    velocity : float
        Cruise speed the Reynolds numbers are taken at [m/s] (the paper's 22).
    density : float
        Air density [kg/m^3].
    viscosity : float
        Dynamic viscosity of air [Pa s] (ISA sea level).
    speed_of_sound : float
        [m/s] (for the form factor's Mach number; 22 m/s is Mach 0.065).
    thickness_wing : float
        Airfoil thickness ratio t/c of the outer wing [-].
    thickness_body : float
        Thickness ratio of the centre body's section [-].
    laminar_fraction : float
        Fraction of each chord with a laminar boundary layer, in [0, 1) [-].
    misc : float
        Interference, excrescence and propeller drag, as a fraction of the skin-friction
        drag [-].
    """

    velocity: float = 22.0
    density: float = 1.225
    viscosity: float = 1.789e-5
    speed_of_sound: float = 340.3
    thickness_wing: float = 0.10
    thickness_body: float = 0.12
    laminar_fraction: float = 0.0
    misc: float = 0.0

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            low, high, closed_low, closed_high = _RANGES[f.name]
            number = (not isinstance(value, bool)
                      and isinstance(value, (int, float, np.floating)) and np.isfinite(value))
            if not (number and (value >= low if closed_low else value > low)
                    and (value <= high if closed_high else value < high)):
                brackets = ("[" if closed_low else "(", "]" if closed_high else ")")
                raise ValueError(f"profile drag {f.name} must lie in {brackets[0]}{low:g}, "
                                 f"{high:g}{brackets[1]}; got {value!r}")
        if self.velocity >= self.speed_of_sound:
            raise ValueError(f"profile drag velocity {self.velocity:g} m/s is not subsonic "
                             f"(speed_of_sound {self.speed_of_sound:g} m/s)")


#: allowed ranges of ProfileDragOptions: name -> (low, high, low included, high included)
_RANGES = {
    "velocity": (0.0, np.inf, False, False), "density": (0.0, np.inf, False, False),
    "viscosity": (0.0, np.inf, False, False), "speed_of_sound": (0.0, np.inf, False, False),
    "thickness_wing": (0.0, 0.3, False, True), "thickness_body": (0.0, 0.3, False, True),
    "laminar_fraction": (0.0, 1.0, True, True), "misc": (0.0, 1.0, True, True),
}


def skin_friction(reynolds, laminar_fraction=0.0):
    """Flat-plate mean skin-friction coefficient, laminar over a fraction of the chord.

    Blasius ``1.328 / sqrt(Re)`` (laminar) and Prandtl-Schlichting
    ``0.455 / log10(Re)^2.58`` (turbulent), weighted by ``laminar_fraction``.
    """
    laminar = 1.328 / np.sqrt(reynolds)
    turbulent = 0.455 / np.log10(reynolds) ** 2.58
    return laminar_fraction * laminar + (1.0 - laminar_fraction) * turbulent


def form_factor(thickness, sweep_quarter_chord, mach):
    """Shevell's thickness form factor ``1 + Z t/c + 100 (t/c)^4`` (sweep in rad)."""
    c = np.cos(sweep_quarter_chord)
    z = (2.0 - mach ** 2) * c / np.sqrt(1.0 - mach ** 2 * c ** 2)
    return 1.0 + z * thickness + 100.0 * thickness ** 4


def wetted_area(exposed_area, thickness):
    """Wetted area of a wing panel of planform ``exposed_area`` and thickness ratio."""
    return exposed_area * (1.977 + 0.52 * thickness)


def profile_drag(taper, sweep_le, planform=None, options=None):
    """Zero-lift drag coefficient of the planform by component build-up.

    Parameters
    ----------
    taper : float
        Tip chord / root chord [-].
    sweep_le : float
        Leading-edge sweep of the outer wing [deg].
    planform : PlanformOptions, optional
        Root chord, body width and span (the lattice's).
    options : ProfileDragOptions, optional
        The build-up's assumptions.

    Returns
    -------
    dict
        ``CD0`` [-] (on the planform area ``S``), ``S`` and ``S_wet`` [m^2], and per
        component (``body``, ``wing``: both outer panels) ``Re``, ``Cf``, ``FF``,
        ``S_wet`` and its share ``CD0`` of the total.
    """
    geo = planform or PlanformOptions()
    opt = options or ProfileDragOptions()
    cr = geo.c_root
    ct = taper * cr
    w = geo.semispan - geo.body_half_width  # one outer panel's span
    mach = opt.velocity / opt.speed_of_sound
    re_per_m = opt.density * opt.velocity / opt.viscosity
    # outer panel: quarter-chord sweep of the trapezoid, mean aerodynamic chord
    tan_qc = np.sin(sweep_le * _DEG) / np.cos(sweep_le * _DEG) + (ct - cr) / (4.0 * w)
    sweep_qc = np.arctan(tan_qc)
    mac_wing = 2.0 / 3.0 * (cr * cr + cr * ct + ct * ct) / (cr + ct)
    parts = {
        "body": dict(area=2.0 * geo.body_half_width * cr, chord=cr, sweep=0.0,
                     thickness=opt.thickness_body),
        "wing": dict(area=w * (cr + ct), chord=mac_wing, sweep=sweep_qc,
                     thickness=opt.thickness_wing),
    }
    S = parts["body"]["area"] + parts["wing"]["area"]
    out = {"S": S}
    total, swet = 0.0, 0.0
    for name, p in parts.items():
        re = re_per_m * p["chord"]
        cf = skin_friction(re, opt.laminar_fraction)
        ff = form_factor(p["thickness"], p["sweep"], mach)
        sw = wetted_area(p["area"], p["thickness"])
        share = (1.0 + opt.misc) * cf * ff * sw / S
        out[name] = dict(Re=re, Cf=cf, FF=ff, S_wet=sw, CD0=share)
        total = total + share
        swet = swet + sw
    out["CD0"] = total
    out["S_wet"] = swet
    return out

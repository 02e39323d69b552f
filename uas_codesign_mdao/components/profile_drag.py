"""ProfileDragComp: the zero-lift drag coefficient CD0 by a component build-up."""

import dataclasses

import numpy as np
import openmdao.api as om

from ..aero.drag import ProfileDragOptions, profile_drag
from ._options import declare_planform_options, planform_options

_DEFAULTS = ProfileDragOptions()
_DESCRIPTIONS = {
    "velocity": "cruise speed of the Reynolds numbers [m/s]",
    "density": "air density [kg/m**3]",
    "viscosity": "dynamic viscosity of air [Pa s]",
    "speed_of_sound": "speed of sound [m/s] (the form factor's Mach number)",
    "thickness_wing": "airfoil thickness ratio t/c of the outer wing [-]",
    "thickness_body": "thickness ratio of the centre body's section [-]",
    "laminar_fraction": "fraction of each chord with a laminar boundary layer [-]",
    "misc": "interference, excrescence and propeller drag, fraction of the friction drag [-]",
}
#: ProfileDragOptions fields that are component options
DRAG_FIELDS = tuple(f.name for f in dataclasses.fields(ProfileDragOptions))


def declare_drag_options(options, exclude=()):
    """Declare the build-up's assumptions (:class:`ProfileDragOptions`) as options."""
    for name in DRAG_FIELDS:
        if name in exclude:
            continue
        options.declare(name, default=getattr(_DEFAULTS, name), types=(int, float),
                        desc=_DESCRIPTIONS[name])


def drag_options(options):
    """The :class:`ProfileDragOptions` of a component's options (validated there)."""
    return ProfileDragOptions(**{name: float(options[name]) for name in DRAG_FIELDS})


class ProfileDragComp(om.ExplicitComponent):
    """Zero-lift (profile) drag of the planform, by a component build-up.

    Inputs
    ------
    taper [-], sweep_le [deg]

    Outputs
    -------
    CD0 : -
        Zero-lift drag coefficient on the planform area (the flat model's kD = q CD0).
    S_wet : m**2
        Wetted area of the whole airframe.
    Re_wing : -
        Reynolds number on the outer wing's mean aerodynamic chord.

    Skin friction at the cruise Reynolds number of each component (centre body, outer
    wing), Shevell's thickness form factor with the quarter-chord sweep, wetted areas
    from the thickness ratios (:func:`uas_codesign_mdao.aero.drag.profile_drag`; the
    assumptions are options: thickness ratios 0.10 wing and 0.12 body, fully turbulent,
    no interference or excrescence drag, sea level at 22 m/s). Partials by complex step.
    """

    def initialize(self):
        """Declare the options."""
        declare_planform_options(self.options)
        declare_drag_options(self.options)

    def setup(self):
        """Declare inputs, outputs and partials."""
        self._drag = drag_options(self.options)  # a bad assumption fails at setup
        self.add_input("taper", val=0.47, desc="taper ratio, tip chord / root chord")
        self.add_input("sweep_le", val=37.499, units="deg", desc="leading-edge sweep")
        self.add_output("CD0", val=0.013, desc="zero-lift drag coefficient (planform area)")
        self.add_output("S_wet", val=0.48, units="m**2", desc="wetted area of the airframe")
        self.add_output("Re_wing", val=3.5e5, desc="Reynolds number on the outer wing's MAC")
        self.declare_partials("*", ["taper", "sweep_le"], method="cs")

    def compute(self, inputs, outputs):
        """Compute the outputs."""
        taper, sweep = inputs["taper"][0], inputs["sweep_le"][0]
        if not (np.real(taper) > 0 and 0 <= np.real(sweep) < 89):
            raise om.AnalysisError(f"{self.msginfo}: taper must be > 0 and sweep_le in "
                                   f"[0, 89) deg; got {np.real(taper):g}, {np.real(sweep):g}")
        res = profile_drag(taper, sweep, planform_options(self.options), self._drag)
        outputs["CD0"] = res["CD0"]
        outputs["S_wet"] = res["S_wet"]
        outputs["Re_wing"] = res["wing"]["Re"]

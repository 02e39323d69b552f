"""FlatPerformanceComp: steady level flight of the flat model (trim, L/D)."""

import numpy as np
import openmdao.api as om

from ..flight.dynamics import PAPER_MASS
from ..flight.performance import CRUISE_SPEED, level_flight

_OUTPUTS = {
    # name: (units, description, angle in rad to convert)
    "alpha_trim": ("deg", "angle of attack of level flight at the cruise speed", True),
    "LD_cruise": (None, "lift-to-drag ratio of level flight at the cruise speed", False),
    "thrust_cruise": ("N", "thrust of level flight at the cruise speed", False),
    "LD_max": (None, "best lift-to-drag ratio of the flat model", False),
    "alpha_LD_max": ("deg", "angle of attack of the best lift-to-drag ratio", True),
    "speed_LD_max": ("m/s", "speed of level flight at the best lift-to-drag ratio", False),
}


class FlatPerformanceComp(om.ExplicitComponent):
    """Steady level flight of the flat model (eq. 6a): what an aircraft designer checks.

    Inputs
    ------
    kL, kD : kg/m
    alpha_0 : deg
        Zero-lift angle of attack.
    kDi : m/kg
        Induced-drag factor of the lattice's polar.
    suction : -
        Leading-edge suction (0: eq. 6a's tilt, 1: the lattice's polar).

    Outputs
    -------
    alpha_trim : deg, LD_cruise : -, thrust_cruise : N
        Level flight at the cruise speed (option ``speed``, 22 m/s).
    LD_max : -, alpha_LD_max : deg, speed_LD_max : m/s
        The best lift-to-drag ratio, its angle of attack and level-flight speed.

    Closed forms of :mod:`uas_codesign_mdao.flight.performance` (wings level, the
    thrust along the body axis; the lift and drag are the airframe's, thrust
    excluded; the same coefficients as the trajectories'); partials by complex step
    (with suction the best L/D's angle comes from a maximization with one complex
    Newton step: its partials are the implicit function theorem's to about 1e-6).
    """

    def initialize(self):
        """Declare the options."""
        self.options.declare("mass", default=PAPER_MASS, types=float, lower=0.0,
                             desc="vehicle mass [kg] (the mission's vehicle)")
        self.options.declare("g", default=9.81, types=float, lower=0.0,
                             desc="gravity [m/s**2]")
        self.options.declare("speed", default=CRUISE_SPEED, types=float, lower=0.0,
                             desc="cruise speed of the trim [m/s]")

    def setup(self):
        """Declare inputs, outputs and partials."""
        self.add_input("kL", val=0.518, units="kg/m", desc="lift coefficient of eq. 6a")
        self.add_input("kD", val=0.0019, units="kg/m", desc="zero-lift drag coefficient of "
                                                             "eq. 6a")
        self.add_input("alpha_0", val=0.0, units="deg", desc="zero-lift angle of attack")
        self.add_input("kDi", val=0.528, units="m/kg", desc="induced-drag factor")
        self.add_input("suction", val=1.0, desc="leading-edge suction (0: eq. 6a's tilt)")
        for name, (units, desc, _) in _OUTPUTS.items():
            self.add_output(name, val=1.0, units=units, desc=desc)
        self.declare_partials("*", "*", method="cs")

    def compute(self, inputs, outputs):
        """Compute the outputs."""
        kL, kD = inputs["kL"][0], inputs["kD"][0]
        if not np.real(kL) > np.real(kD) > 0:
            raise om.AnalysisError(f"{self.msginfo}: needs kL > kD > 0 [kg/m]; got "
                                   f"kL={np.real(kL):.6g}, kD={np.real(kD):.6g}")
        suction = inputs["suction"][0]
        if not -0.01 <= np.real(suction) <= 1.01:
            raise om.AnalysisError(f"{self.msginfo}: suction must lie in [0, 1]; got "
                                   f"{np.real(suction):.6g}")
        perf = level_flight(kL, kD, inputs["alpha_0"][0] * np.pi / 180.0,
                            self.options["mass"] * self.options["g"], self.options["speed"],
                            inputs["kDi"][0], suction)
        for name, (_, _, angle) in _OUTPUTS.items():
            value = getattr(perf, name)
            outputs[name] = value * 180.0 / np.pi if angle else value

"""TrajectoryComp: the nested optimal flat trajectory of one design."""

import numpy as np
import openmdao.api as om

from ..flight.trajectory import OBJECTIVES, get_optimizer

_OUTPUTS = {
    # name: (units, description)
    "J_energy": ("N*s", "integral of thrust over the flight"),
    "J_time": ("s", "flight time"),
    "objective_value": (None, "the paper's eq. 7 objective at the optimum"),
    "max_alpha": ("deg", "largest angle of attack"),
    "max_beta": ("deg", "largest |sideslip|"),
    "max_thrust": ("N", "largest thrust"),
    "max_bank": ("deg", "largest |bank angle|"),
    "max_deflection": ("deg", "largest |elevon deflection|"),
    "max_yaw_torque": ("N*m", "largest |virtual yaw torque r_z|"),
    "iterations": (None, "NLP iterations"),
    "success": (None, "1 when the trajectory optimization converged"),
}
_MAXIMA = {"max_alpha": ("alpha", True), "max_beta": ("beta", True),
           "max_thrust": ("thrust", False), "max_bank": ("bank", True),
           "max_deflection": ("deflection", True), "max_yaw_torque": ("yaw_torque", False)}


class TrajectoryComp(om.ExplicitComponent):
    """Optimal flat trajectory of the mission for one set of flat-model coefficients.

    Inputs
    ------
    kL, kD : kg/m
    k_l, k_m, k_n : kg

    Outputs
    -------
    J_energy : N*s, J_time : s, objective_value : -
    max_alpha, max_beta, max_bank, max_deflection : deg; max_thrust : N;
    max_yaw_torque : N*m; iterations, success : -

    The NLP is built once per setting (and process) and solved in ``compute``; a
    failed solve raises :class:`openmdao.api.AnalysisError` with the solver's reason,
    which drivers record as a failed evaluation. No partials are declared: the
    outputs come from an optimizer, and finite differences across it would be
    noise. With ``warm_start=True`` each solve starts from the previous one's
    solution (faster, but the result then depends on evaluation order).
    """

    def initialize(self):
        """Declare the options."""
        self.options.declare("objective", default="efficiency", values=OBJECTIVES,
                             desc="'efficiency' (l1) or 'effectiveness' (l2), paper eq. 7")
        self.options.declare("mission", default=None, allow_none=True, recordable=False,
                             desc="Mission, mission dict, YAML path, or None (the paper's "
                                  "survey)")
        self.options.declare("trajectory_options", default=None, types=dict, allow_none=True,
                             desc="TrajectoryOptimizer options (num_points, margin, ...)")
        self.options.declare("warm_start", default=False, types=bool,
                             desc="start each solve from the previous solution")

    def setup(self):
        """Declare inputs and outputs; build (or fetch) the NLP."""
        self.add_input("kL", val=0.518, units="kg/m", desc="lift coefficient of eq. 6a")
        self.add_input("kD", val=0.0253, units="kg/m", desc="drag coefficient of eq. 6a")
        self.add_input("k_l", val=0.126, units="kg", desc="roll torque coefficient (eq. 6b)")
        self.add_input("k_m", val=0.0855, units="kg", desc="pitch torque coefficient")
        self.add_input("k_n", val=0.0061, units="kg", desc="yaw torque coefficient")
        for name, (units, desc) in _OUTPUTS.items():
            self.add_output(name, val=0.0, units=units, desc=desc)
        self._optimizer = get_optimizer(self.options["mission"], self.options["objective"],
                                        **(self.options["trajectory_options"] or {}))
        self._last = None

    def compute(self, inputs, outputs):
        """Solve the trajectory optimization."""
        k = {name: float(inputs[name][0]) for name in ("kL", "kD", "k_l", "k_m", "k_n")}
        guess = self._last if self.options["warm_start"] else None
        try:
            result = self._optimizer.solve(k, initial_guess=guess)
        except ValueError as exc:  # bad coefficients: name them
            raise om.AnalysisError(f"{self.msginfo}: {exc}") from None
        outputs["iterations"] = result.iterations
        outputs["success"] = float(result.success)
        if not result.success:
            raise om.AnalysisError(
                f"{self.msginfo}: {self.options['objective']} trajectory did not converge "
                f"({result.message}, {result.iterations} iterations) for "
                + ", ".join(f"{n}={v:.4g}" for n, v in k.items()))
        self._last = result
        self.last_result = result
        outputs["J_energy"] = result.J_energy
        outputs["J_time"] = result.flight_time
        outputs["objective_value"] = result.objective_value
        for name, (key, angle) in _MAXIMA.items():
            value = result.maxima[key]
            outputs[name] = np.degrees(value) if angle else value

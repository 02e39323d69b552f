"""TrajectoryComp: the nested optimal flat trajectory of one design."""

import numpy as np
import openmdao.api as om

from ..flight.dynamics import COEFFICIENT_NAMES
from ..flight.guesses import Guess
from ..flight.trajectory import OBJECTIVES, get_optimizer

#: the inputs, in the flight core's coefficient order, and their interface units
_COEFFICIENTS = {
    "kL": ("kg/m", 0.518, "lift coefficient of eq. 6a (normal force per V v_z)"),
    "kD": ("kg/m", 0.00191, "zero-lift drag coefficient of eq. 6a"),
    "k_l": ("kg", 0.126, "roll torque coefficient (eq. 6b)"),
    "k_m": ("kg", 0.0855, "pitch torque coefficient"),
    "k_n": ("kg", 0.0061, "yaw torque coefficient"),
    "alpha_0": ("deg", 0.887, "zero-lift angle of attack (0: the paper's eq. 6a)"),
    "kDi": ("m/kg", 0.528, "induced-drag factor of the lattice's polar"),
    "suction": (None, 1.0, "leading-edge suction (0: eq. 6a's tilt, 1: the lattice's polar)"),
}
assert tuple(_COEFFICIENTS) == COEFFICIENT_NAMES
_DEG = np.pi / 180.0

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
    alpha_0 : deg
        Zero-lift angle of attack (0 gives the paper's eq. 6a).
    kDi : m/kg
        Induced-drag factor of the lattice's polar.
    suction : -
        Leading-edge suction: 0 is eq. 6a's tilt of the normal force, 1 the lattice's
        polar (kDi enters only with suction above 0).

    Outputs
    -------
    J_energy : N*s, J_time : s, objective_value : -
    max_alpha, max_beta, max_bank, max_deflection : deg; max_thrust : N;
    max_yaw_torque : N*m; iterations, success : -

    Discrete (no derivatives): input ``initial_guess``, output ``optimum``, and for
    ``objective='efficiency'`` input ``warmup``. The optimum is the solution as a plain
    dict (:meth:`~uas_codesign_mdao.flight.TrajectoryResult.state`: spline
    coefficients, flight time, target times, the NLP's primal point and multipliers,
    the basis and grid sizes); connected to the efficiency component's ``warmup``, the
    effectiveness optimum of the same design is where the efficiency warm-up
    (``trajectory_options`` ``warmup='effectiveness'``) and its fallbacks start (the
    co-design connects them; unconnected, the component solves the effectiveness
    problem itself for its warm-up); given as
    ``initial_guess`` to another design's evaluation it warm-starts that solve (the
    co-design driver's ``warm_start`` does this across designs). Measured on a paper
    co-design run: from the nearest evaluated design's optimum, 7-21 IPOPT iterations
    (effectiveness) and 9-18 (efficiency) against 27-30 and 55-75 after the
    effectiveness warm-up when cold, optima equal to 4e-5. A warm start that fails
    falls back to the cold start (with its own fallbacks); ``None`` starts cold.

    The NLP is built once per setting (and process) and solved in ``compute``; a
    failed solve raises :class:`openmdao.api.AnalysisError` with the solver's reason,
    which drivers record as a failed evaluation. With ``warm_start=True`` each solve
    starts from the previous one's solution (faster, but the result then depends on
    evaluation order).

    Partials (a gradient-based driver or ``check_totals`` must never see a silent
    zero): ``objective_value`` is exact, the post-optimality sensitivity
    dJ*/dk = -lambda_p of the NLP; ``J_energy``, ``J_time`` and the ``max_*`` outputs
    by central finite differences of re-solves, each warm-started from the solution at
    the unperturbed point so that every perturbed solve stays on the same local
    optimum (relative step 1e-3, for alpha_0 an absolute 1e-3 deg: the solves converge
    to about 1e-7, the difference error is then about 1e-4 relative). ``iterations``
    and ``success`` are piecewise constant: their derivative is zero. ``max_*`` are
    maxima over the flight: where the maximum switches between points their derivative
    is one-sided.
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

    @property
    def optimizer(self):
        """The TrajectoryOptimizer this component solves with (built at setup)."""
        return self._optimizer

    def setup(self):
        """Declare inputs and outputs; build (or fetch) the NLP."""
        for name, (units, val, desc) in _COEFFICIENTS.items():
            self.add_input(name, val=val, units=units, desc=desc)
        for name, (units, desc) in _OUTPUTS.items():
            self.add_output(name, val=0.0, units=units, desc=desc)
        self.add_discrete_input("initial_guess", val=None,
                                desc="warm start: another design's 'optimum' (None: cold)")
        self.add_discrete_output("optimum", val=None,
                                 desc="the solution as a warm start for other designs")
        if self.options["objective"] == "efficiency":
            self.add_discrete_input("warmup", val=None,
                                    desc="the effectiveness optimum of this design (its "
                                         "'optimum'), where the warm-up starts")
        self._optimizer = get_optimizer(self.options["mission"], self.options["objective"],
                                        **(self.options["trajectory_options"] or {}))
        self._last = None
        self._base = None
        inputs = list(_COEFFICIENTS)
        self.declare_partials("objective_value", inputs)
        relative = [n for n in inputs if n not in ("alpha_0", "suction")]
        self.declare_partials(["J_energy", "J_time", *_MAXIMA], relative, method="fd",
                              form="central", step=1e-3, step_calc="rel_element",
                              minimum_step=1e-7)
        # alpha_0 and suction are 0 in the paper's model: absolute steps (1e-3 deg, and
        # 1e-3 of the suction, which is accepted to 0.01 past [0, 1])
        self.declare_partials(["J_energy", "J_time", *_MAXIMA], ["alpha_0", "suction"],
                              method="fd", form="central", step=1e-3, step_calc="abs")

    def compute(self, inputs, outputs, discrete_inputs=None, discrete_outputs=None):
        """Solve the trajectory optimization."""
        k = _coefficients(inputs)
        perturbed = self.under_approx and self._base is not None
        given = None
        if perturbed:
            # a finite-difference step: stay on the unperturbed point's optimum
            guess = self._base
        else:
            given = self._given_guess(discrete_inputs["initial_guess"])
            guess = given or (self._last if self.options["warm_start"] else None)
        warmup = (discrete_inputs["warmup"]
                  if self.options["objective"] == "efficiency" and not perturbed else None)
        try:
            result = self._optimizer.solve(k, initial_guess=guess, warmup=warmup)
            if given is not None and not result.success:
                # the other design's optimum led nowhere: the cold start, fallbacks and all
                warm = result
                result = self._optimizer.solve(k, warmup=warmup)
                result.guess_source = (f"{result.guess_source} (after a failed warm start "
                                       f"from another design's optimum: {warm.message})")
        except ValueError as exc:  # bad coefficients: name them
            raise om.AnalysisError(f"{self.msginfo}: {exc}") from None
        outputs["iterations"] = result.iterations
        outputs["success"] = float(result.success)
        if not result.success:
            raise om.AnalysisError(
                f"{self.msginfo}: {self.options['objective']} trajectory did not converge "
                f"({result.message}, {result.iterations} iterations) for "
                + ", ".join(f"{n}={float(inputs[n][0]):.4g}" for n in _COEFFICIENTS))
        self._last = result
        if not perturbed:
            self._base = result
            self.last_result = result
        discrete_outputs["optimum"] = result.state()
        outputs["J_energy"] = result.J_energy
        outputs["J_time"] = result.flight_time
        outputs["objective_value"] = result.objective_value
        for name, (key, angle) in _MAXIMA.items():
            value = result.maxima[key]
            outputs[name] = np.degrees(value) if angle else value

    def xdsm_inner_loop(self):
        """The nested optimization of this component, for XDSM diagrams (the paper's notation).

        The trajectory optimizer (IPOPT) varies the flat trajectory x_T (spline
        coefficients, flight time, target times); the flat map gives the inputs and
        states u_T along it; the flight model the limits g_T and the objective J_T.
        """
        objective = "J_energy" if self.options["objective"] == "efficiency" else "J_time"
        return {"optimizer": f"trajectory optimizer ({self.options['objective']}, IPOPT)",
                "analyses": [("flat_map", "flat map: u_T(x_T)"),
                             ("flight_model", "flight model: g_T, J_T")],
                "connections": [("optimizer", "flat_map", ["x_T"]),
                                ("flat_map", "flight_model", ["u_T"]),
                                ("flight_model", "optimizer", ["g_T", "J_T"])],
                "result": ["x_T* (the optimal trajectory)", objective]}

    def _given_guess(self, state):
        """A warm start from another design's ``optimum``, or None to start cold.

        Only an optimum on this optimizer's basis with a finite primal point of this
        NLP's size is used (one found on a grown basis, or for another mission, is not).
        """
        if not isinstance(state, dict):
            return None
        opt = self._optimizer
        C = np.asarray(state.get("coefficients"))
        x = state.get("x")
        if (state.get("num_basis") != opt.basis.num_basis or C.shape != (opt.basis.num_basis, 4)
                or state.get("num_points", opt.num_points) != opt.num_points
                or x is None or np.asarray(x).shape != opt.nlp.lbx.shape
                or not np.all(np.isfinite(np.asarray(x, float)))):
            return None
        return Guess(C.copy(), float(state["flight_time"]),
                     np.asarray(state["tau_targets"], float).copy(),
                     source="another design's optimum (warm start)",
                     x=np.asarray(x, float).copy(),
                     lam_x=None if state.get("lam_x") is None else np.asarray(state["lam_x"]),
                     lam_g=None if state.get("lam_g") is None else np.asarray(state["lam_g"]))

    def compute_partials(self, inputs, partials, discrete_inputs=None):
        """Exact sensitivity of the optimal objective (post-optimality, -lambda_p)."""
        base = self._base
        k = np.array(list(_coefficients(inputs).values()))
        if base is None or not np.array_equal(base.design_coefficients, k):
            raise om.AnalysisError(f"{self.msginfo}: no converged trajectory at these "
                                   "inputs to differentiate (run the model first)")
        for name, value in base.objective_sensitivity.items():
            # the core's alpha_0 is in rad, the input in deg
            partials["objective_value", name] = value * (_DEG if name == "alpha_0" else 1.0)


def _coefficients(inputs):
    """The flight core's coefficients (alpha_0 in rad) from the component's inputs."""
    k = {name: float(inputs[name][0]) for name in _COEFFICIENTS}
    k["alpha_0"] *= _DEG
    return k

"""Analytic multi-objective test problems as OpenMDAO problems, with their true fronts.

ZDT1, ZDT2 (Zitzler et al. 2000), DTLZ2 with two objectives (Deb et al. 2002),
Branin-Currin (Belakaria et al. 2019, as in BoTorch) and the constrained SRN
(Srinivas & Deb 1994). ``true_hypervolume`` gives the exact hypervolume of the true
front for the reference points used in the tests and the benchmark.
"""

import numpy as np
import openmdao.api as om

#: name -> (dimension, reference point, exact hypervolume of the true front)
PROBLEMS = {
    # HV = 11 * 11 - 1 - int_0^1 (1 - sqrt f) df  = 120 + 2/3
    "zdt1": (4, (11.0, 11.0), 120.0 + 2.0 / 3.0),
    # 120 + 1/3
    "zdt2": (4, (11.0, 11.0), 120.0 + 1.0 / 3.0),
    # quarter circle: 1.1^2 - pi / 4
    "dtlz2": (4, (1.1, 1.1), 1.21 - np.pi / 4.0),
    # BoTorch's BraninCurrin max_hv at its reference point (18, 6)
    "branin_currin": (2, (18.0, 6.0), 59.36011874867746),
    # front on x1 = -2.5 and the two constraint boundaries; HV from true_front (below)
    "srn": (2, (250.0, 0.0), None),
}


class AnalyticComp(om.ExplicitComponent):
    """One analytic problem: input x (dimension d), outputs f (2) and, for SRN, g (2).

    Option ``fail_region``: evaluations with x[0] inside it raise om.AnalysisError
    (to test failure handling).
    """

    def initialize(self):
        """Declare the options."""
        self.options.declare("problem", values=list(PROBLEMS))
        self.options.declare("fail_region", default=None, allow_none=True,
                             desc="(lo, hi) of x[0] in which the evaluation fails")

    def setup(self):
        """Add x, f (and g for SRN)."""
        name = self.options["problem"]
        dim = PROBLEMS[name][0]
        self.add_input("x", val=np.full(dim, 0.5))
        self.add_output("f", val=np.zeros(2))
        if name == "srn":
            self.add_output("g", val=np.zeros(2))
        self.evaluations = 0

    def compute(self, inputs, outputs):
        """Evaluate the objectives (and constraints); fail inside ``fail_region``."""
        self.evaluations += 1
        x = inputs["x"]
        region = self.options["fail_region"]
        if region is not None and region[0] <= x[0] <= region[1]:
            raise om.AnalysisError(f"x[0] = {x[0]:.3f} inside the failing region {region}")
        outputs["f"] = evaluate(self.options["problem"], x)
        if self.options["problem"] == "srn":
            outputs["g"] = [x[0] ** 2 + x[1] ** 2, x[0] - 3.0 * x[1] + 10.0]


def evaluate(name, x):
    """Objectives of problem ``name`` at x (physical)."""
    x = np.asarray(x, dtype=float)
    if name in ("zdt1", "zdt2"):
        g = 1.0 + 9.0 * np.sum(x[1:]) / (x.size - 1)
        f1 = x[0]
        h = 1.0 - np.sqrt(f1 / g) if name == "zdt1" else 1.0 - (f1 / g) ** 2
        return np.array([f1, g * h])
    if name == "dtlz2":
        g = np.sum((x[1:] - 0.5) ** 2)
        return (1.0 + g) * np.array([np.cos(0.5 * np.pi * x[0]), np.sin(0.5 * np.pi * x[0])])
    if name == "branin_currin":
        a, b = 15.0 * x[0] - 5.0, 15.0 * x[1]
        branin = (b - 5.1 / (4 * np.pi ** 2) * a ** 2 + 5.0 / np.pi * a - 6.0) ** 2 + 10.0 * (
            1.0 - 1.0 / (8 * np.pi)) * np.cos(a) + 10.0
        u, v = x
        factor = 1.0 - np.exp(-1.0 / (2.0 * v)) if v > 0 else 1.0
        currin = factor * (2300 * u ** 3 + 1900 * u ** 2 + 2092 * u + 60) / (
            100 * u ** 3 + 500 * u ** 2 + 4 * u + 20)
        return np.array([branin, currin])
    if name == "srn":
        return np.array([2.0 + (x[0] - 2.0) ** 2 + (x[1] - 1.0) ** 2,
                         9.0 * x[0] - (x[1] - 1.0) ** 2])
    raise ValueError(f"unknown problem {name!r}")


def bounds(name):
    """Lower and upper bounds of the design variables."""
    dim = PROBLEMS[name][0]
    if name == "srn":
        return np.full(dim, -20.0), np.full(dim, 20.0)
    return np.zeros(dim), np.ones(dim)


def true_front(name, n=2001):
    """Points of the true Pareto front (n, 2)."""
    t = np.linspace(0.0, 1.0, n)
    if name == "zdt1":
        return np.column_stack([t, 1.0 - np.sqrt(t)])
    if name == "zdt2":
        return np.column_stack([t, 1.0 - t ** 2])
    if name == "dtlz2":
        return np.column_stack([np.cos(0.5 * np.pi * t), np.sin(0.5 * np.pi * t)])
    if name == "srn":
        # the Pareto set lies on the unconstrained one (x1 = -2.5: equal-weight
        # stationarity) and on the two constraint boundaries; sample all three densely
        # and keep the feasible non-dominated points
        from .pareto import non_dominated

        t = np.linspace(-20.0, 20.0, 50 * n)
        angle = np.linspace(0.0, 2.0 * np.pi, 50 * n)
        X = np.vstack([np.column_stack([np.full_like(t, -2.5), t]),
                       np.column_stack([3.0 * t - 10.0, t]),
                       15.0 * np.column_stack([np.cos(angle), np.sin(angle)])])
        ok = (X[:, 0] ** 2 + X[:, 1] ** 2 <= 225.0 + 1e-9) & (
            X[:, 0] - 3.0 * X[:, 1] + 10.0 <= 1e-9)
        X = X[ok]
        F = np.column_stack([2.0 + (X[:, 0] - 2.0) ** 2 + (X[:, 1] - 1.0) ** 2,
                             9.0 * X[:, 0] - (X[:, 1] - 1.0) ** 2])
        return F[non_dominated(F)]
    raise ValueError(f"no analytic front for {name!r}")


def true_hypervolume(name):
    """Exact hypervolume of the true front at the problem's reference point."""
    dim, ref, hv = PROBLEMS[name]
    if hv is not None:
        return hv
    from .pareto import hypervolume

    return hypervolume(true_front(name, 20001), ref)


def build_problem(name, driver=None, fail_region=None, setup=True):
    """An OpenMDAO problem for ``name``: design variable ``x``, objectives ``f1``, ``f2``.

    ``setup=False`` leaves it to the caller (to add more to the model first).
    """
    prob = om.Problem(reports=False)
    comp = prob.model.add_subsystem("p", AnalyticComp(problem=name, fail_region=fail_region),
                                    promotes=["*"])
    prob.model.add_subsystem("split", om.ExecComp(["f1 = f[0]", "f2 = f[1]"], f=np.zeros(2)),
                             promotes=["*"])
    lo, hi = bounds(name)
    prob.model.add_design_var("x", lower=lo, upper=hi)
    prob.model.add_objective("f1")
    prob.model.add_objective("f2")
    if name == "srn":
        prob.model.add_constraint("g", upper=np.array([225.0, 0.0]))
    if driver is not None:
        prob.driver = driver
    if setup:
        prob.setup()
    return prob, comp

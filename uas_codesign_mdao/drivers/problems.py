"""Analytic multi-objective test problems as OpenMDAO problems, with their true fronts.

ZDT1, ZDT2 (Zitzler et al. 2000), DTLZ2 with two objectives (Deb et al. 2002),
Branin-Currin (Belakaria et al. 2019, as in BoTorch) and the constrained SRN
(Srinivas & Deb 1994), written out here; and, as pymoo defines them, the wider set of
``PYMOO``: OSY (Osyczka & Kundu 1995; 6 variables, 6 constraints), BNH (Binh & Korn
1997), CTP1 (Deb et al. 2001), the car side-impact problem (Jain & Deb 2014; 3
objectives, 10 constraints), DTLZ2 with 3 objectives in 6 variables, ZDT3 in 6 variables
(disconnected front) and Kursawe (1991); and the test set ``TEST_SET``, never used to
choose a default: TNK (Tanaka et al. 1995; its front on a wavy constraint boundary),
DTLZ7 with 2 objectives in 4 variables (disconnected), MW3 in 6 variables (Ma & Wang
2019; 2 constraints) and three engineering problems written out in
``engineering_problems`` (four-bar truss, disc brake, speed reducer; objectives decades
apart). ``true_hypervolume`` gives the hypervolume of
the true front for the reference points used in the tests and the benchmarks: exact
where the front is known in closed form, else that of the reference front stored in
``fronts/<name>.csv`` (its header says how it was computed: ``benchmarks/
reference_fronts.py``).
"""

import functools
import pathlib

import numpy as np
import openmdao.api as om

#: where the stored reference fronts lie (package data)
FRONTS = pathlib.Path(__file__).with_name("fronts")

#: problems evaluated by pymoo's definitions: name -> (pymoo name, keyword arguments)
PYMOO = {
    "osy": ("osy", {}),
    "bnh": ("bnh", {}),
    "ctp1": ("ctp1", {}),
    "carside": ("carside", {}),
    "dtlz2_3": ("dtlz2", {"n_var": 6, "n_obj": 3}),
    "zdt3": ("zdt3", {"n_var": 6}),
    "kursawe": ("kursawe", {}),
    # the test set (never used to choose a default; see TEST_SET)
    "tnk": ("tnk", {}),
    "dtlz7": ("dtlz7", {"n_var": 4, "n_obj": 2}),
    "mw3": ("mw3", {"n_var": 6}),
    # engineering problems written out in engineering_problems.py (pymoo's interface)
    "four_bar_truss": ("four_bar_truss", {}),
    "disc_brake": ("disc_brake", {}),
    "speed_reducer": ("speed_reducer", {}),
}

#: the problems the driver's defaults were chosen on (issue-era benchmark)
TUNING_SET = ("zdt1", "zdt2", "branin_currin", "dtlz2", "srn", "osy", "bnh", "ctp1",
              "carside", "dtlz2_3", "zdt3", "kursawe")
#: held out: no default is chosen on them; a change of a default must not lose here
TEST_SET = ("tnk", "dtlz7", "mw3", "four_bar_truss", "disc_brake", "speed_reducer")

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
    # PYMOO's: the reference point is the reference front's nadir plus about 10 % of its
    # extent, rounded outwards; HV of the stored front, but DTLZ2's octant of the sphere
    "osy": (6, (-18.0, 85.0), None),
    "bnh": (2, (150.0, 55.0), None),
    "ctp1": (2, (1.1, 1.1), None),
    "carside": (7, (45.0, 4.05, 12.8), None),
    "dtlz2_3": (6, (1.1, 1.1, 1.1), 1.331 - np.pi / 6.0),
    "zdt3": (6, (1.0, 1.2), None),
    "kursawe": (3, (-13.8, 1.2), None),
    # the test set: reference points as for PYMOO's (nadir + ~10 % of the extent, two
    # significant digits, outwards)
    "tnk": (2, (1.2, 1.2), None),
    "dtlz7": (4, (0.95, 4.2), None),
    "mw3": (6, (1.1, 1.1), None),
    "four_bar_truss": (4, (3100.0, 0.044), None),
    "disc_brake": (4, (5.8, 3.3), None),
    "speed_reducer": (7, (6100.0, 1400.0), None),
}


@functools.lru_cache(maxsize=None)
def pymoo_problem(name):
    """Pymoo's definition of problem ``name`` of ``PYMOO`` (one instance per name)."""
    from pymoo.problems import get_problem

    from .engineering_problems import ENGINEERING

    pymoo_name, kwargs = PYMOO[name]
    if pymoo_name in ENGINEERING:
        return ENGINEERING[pymoo_name](**kwargs)
    return get_problem(pymoo_name, **kwargs)


def num_objectives(name):
    """Number of objectives of problem ``name``."""
    return pymoo_problem(name).n_obj if name in PYMOO else 2


def num_constraints(name):
    """Number of inequality constraints (g <= 0, or SRN's two bounds) of ``name``."""
    if name in PYMOO:
        return pymoo_problem(name).n_ieq_constr
    return 2 if name == "srn" else 0


class AnalyticComp(om.ExplicitComponent):
    """One analytic problem: input x (dimension d), outputs f (objectives) and g.

    ``g`` (constraints) exists for the constrained problems: SRN's two values with
    upper bounds (225, 0); pymoo's constraints, feasible where g <= 0.

    Option ``fail_region``: evaluations with x[0] inside it raise om.AnalysisError
    (to test failure handling).
    """

    def initialize(self):
        """Declare the options."""
        self.options.declare("problem", values=list(PROBLEMS))
        self.options.declare("fail_region", default=None, allow_none=True,
                             desc="(lo, hi) of x[0] in which the evaluation fails")

    def setup(self):
        """Add x, f (and g for the constrained problems)."""
        name = self.options["problem"]
        dim = PROBLEMS[name][0]
        lo, hi = bounds(name)
        self.add_input("x", val=0.5 * (lo + hi))
        self.add_output("f", val=np.zeros(num_objectives(name)))
        if num_constraints(name):
            self.add_output("g", val=np.zeros(num_constraints(name)))
        # by finite differences, if a gradient-based driver asks (the MOBO driver never
        # does); declared, so that OpenMDAO does not warn that nothing depends on x
        self.declare_partials("*", "x", method="fd")
        assert lo.size == dim
        self.evaluations = 0

    def compute(self, inputs, outputs):
        """Evaluate the objectives (and constraints); fail inside ``fail_region``."""
        self.evaluations += 1
        x = inputs["x"]
        region = self.options["fail_region"]
        if region is not None and region[0] <= x[0] <= region[1]:
            raise om.AnalysisError(f"x[0] = {x[0]:.3f} inside the failing region {region}")
        name = self.options["problem"]
        outputs["f"] = evaluate(name, x)
        if num_constraints(name):
            outputs["g"] = constraints(name, x)


def evaluate(name, x):
    """Objectives of problem ``name`` at x (physical)."""
    x = np.asarray(x, dtype=float)
    if name in PYMOO:
        return pymoo_problem(name).evaluate(x[None], return_values_of=["F"])[0]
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


def constraint_upper(name):
    """Upper bounds of the constraints ``g`` of problem ``name`` (feasible: g <= upper)."""
    return np.array([225.0, 0.0]) if name == "srn" else np.zeros(num_constraints(name))


def constraints(name, x):
    """Constraint values of problem ``name`` at x: SRN's two, or pymoo's (g <= 0)."""
    x = np.asarray(x, dtype=float)
    if name == "srn":
        return np.array([x[0] ** 2 + x[1] ** 2, x[0] - 3.0 * x[1] + 10.0])
    if num_constraints(name):
        return pymoo_problem(name).evaluate(x[None], return_values_of=["G"])[0]
    return np.zeros(0)


def bounds(name):
    """Lower and upper bounds of the design variables."""
    dim = PROBLEMS[name][0]
    if name in PYMOO:
        problem = pymoo_problem(name)
        return np.asarray(problem.xl, float).copy(), np.asarray(problem.xu, float).copy()
    if name == "srn":
        return np.full(dim, -20.0), np.full(dim, 20.0)
    return np.zeros(dim), np.ones(dim)


def stored_front(name):
    """The reference front stored for problem ``name`` of ``PYMOO`` (n, m), and its header.

    Raises FileNotFoundError naming ``benchmarks/reference_fronts.py`` if it is missing.
    """
    path = FRONTS / f"{name}.csv"
    if not path.is_file():
        raise FileNotFoundError(f"no reference front for {name!r} at {path}; "
                                "benchmarks/reference_fronts.py computes it")
    header = [ln[2:] for ln in path.read_text().splitlines() if ln.startswith("# ")]
    return np.atleast_2d(np.loadtxt(path, delimiter=",")), header


def true_front(name, n=2001):
    """Points of the true Pareto front (n, m): closed form, or the stored reference front."""
    if name in PYMOO:
        return stored_front(name)[0]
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


@functools.lru_cache(maxsize=None)
def true_hypervolume(name):
    """Hypervolume of the true front at the problem's reference point.

    Exact where known in closed form; else that of the densely sampled closed-form front
    (SRN) or of the stored reference front (``PYMOO``'s).
    """
    dim, ref, hv = PROBLEMS[name]
    if hv is not None:
        return hv
    from .pareto import hypervolume

    return hypervolume(true_front(name, 20001), ref)


def best_front_hypervolume(name, mu, start=None, max_points=2000):
    """Hypervolume ratio of ``start`` plus the best ``mu`` points of the true front.

    Two objectives (NaN for more, or where the front is not known). What ``mu``
    evaluated designs can add to ``start`` (e.g. a run's feasible DoE objectives) at
    best: every feasible objective vector is weakly dominated by a front
    point, so no ``mu`` designs beat the best ``mu`` front points, chosen exactly
    (:func:`~uas_codesign_mdao.drivers.pareto.best_subset_hypervolume`) among
    ``max_points`` evenly spread over the sorted front sample. The sample's spacing
    costs little: the optimum is stationary in the points' positions along the front
    (BNH, 117 points: 0.99733 from 2000 points and from all 5001).

    Parameters
    ----------
    name : str
    mu : int
        Number of designs.
    start : ndarray (s, 2), optional
        Objectives that are in the set anyway.
    max_points : int
        Front points to choose from (the selection is O(mu n^2)).

    Returns
    -------
    float
        The hypervolume divided by :func:`true_hypervolume`.
    """
    from .pareto import best_subset_hypervolume, non_dominated

    if num_objectives(name) != 2:
        return np.nan
    try:
        F = true_front(name)
    except ValueError:
        return np.nan  # its true hypervolume is known, not its front (Branin-Currin)
    F = F[non_dominated(F)]
    F = F[np.argsort(F[:, 0])]
    F = F[np.unique(np.linspace(0, len(F) - 1, min(len(F), max_points)).round().astype(int))]
    return best_subset_hypervolume(F, mu, PROBLEMS[name][1], start) / true_hypervolume(name)


def build_problem(name, driver=None, fail_region=None, setup=True):
    """An OpenMDAO problem for ``name``: design variable ``x``, objectives ``f1``, ``f2``...

    Constrained problems have the constraint ``g`` (SRN: upper bounds (225, 0); pymoo's:
    upper bound 0). ``setup=False`` leaves it to the caller (to add more to the model
    first).
    """
    prob = om.Problem(reports=False)
    comp = prob.model.add_subsystem("p", AnalyticComp(problem=name, fail_region=fail_region),
                                    promotes=["*"])
    m = num_objectives(name)
    prob.model.add_subsystem("split", om.ExecComp([f"f{j + 1} = f[{j}]" for j in range(m)],
                                                  f=np.zeros(m)), promotes=["*"])
    lo, hi = bounds(name)
    prob.model.add_design_var("x", lower=lo, upper=hi)
    for j in range(m):
        prob.model.add_objective(f"f{j + 1}")
    if num_constraints(name):
        prob.model.add_constraint("g", upper=constraint_upper(name))
    if driver is not None:
        prob.driver = driver
    if setup:
        prob.setup()
    return prob, comp

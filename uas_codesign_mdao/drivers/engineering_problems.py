"""Real-world engineering test problems, written out as pymoo problems.

Three problems of Tanabe & Ishibuchi's real-world suite (R. Tanabe and H. Ishibuchi,
"An easy-to-use real-world multi-objective optimization problem suite", Applied Soft
Computing 89, 106078, 2020), in the two-objective constrained form of its CRE set where
the problem has constraints (the RE set folds the constraint violations into a third
objective instead):

* ``FourBarTruss``: RE21 (Cheng & Li 1999), 4 variables, no constraint; volume
  [cm^3] against joint displacement [cm], objectives five decades apart. As RE21
  is published: its volume has ``sqrt(x3)`` where Cheng & Li's has ``sqrt(2) x3``.
* ``DiscBrake``: CRE23 (Ray & Liew 2002), 4 variables, 4 constraints; mass [kg]
  against stopping time [s].
* ``SpeedReducer``: CRE24 (Golinski 1970; the two objectives of Azarm et al.), 7
  variables, 11 constraints of very different scales; weight against the stress in
  shaft 1. Its number of teeth ``x3`` is an integer in the original and is relaxed to a
  real number here (a GP surrogate needs a continuous input; the relaxed front is
  computed the same way, ``benchmarks/reference_fronts.py``).

Constraints as pymoo's: feasible where g <= 0 (the suite writes g >= 0).
"""

import numpy as np
from pymoo.core import problem as _pymoo

SQRT2 = np.sqrt(2.0)


class FourBarTruss(_pymoo.Problem):
    """RE21: volume and displacement of a four-bar truss (F = 10 kN, L = 200 cm)."""

    def __init__(self):
        a = 10.0 / 10.0  # F / sigma
        super().__init__(n_var=4, n_obj=2, n_ieq_constr=0,
                         xl=np.array([a, SQRT2 * a, SQRT2 * a, a]), xu=np.full(4, 3.0 * a))

    def _evaluate(self, x, out, *args, **kwargs):
        force, modulus, length = 10.0, 2.0e5, 200.0
        x1, x2, x3, x4 = x.T
        volume = length * (2.0 * x1 + SQRT2 * x2 + np.sqrt(x3) + x4)
        displacement = force * length / modulus * (2.0 / x1 + 2.0 * SQRT2 / x2
                                                   - 2.0 * SQRT2 / x3 + 2.0 / x4)
        out["F"] = np.column_stack([volume, displacement])


class DiscBrake(_pymoo.Problem):
    """CRE23: mass and stopping time of a multiple-disc brake."""

    def __init__(self):
        super().__init__(n_var=4, n_obj=2, n_ieq_constr=4,
                         xl=np.array([55.0, 75.0, 1000.0, 11.0]),
                         xu=np.array([80.0, 110.0, 3000.0, 20.0]))

    def _evaluate(self, x, out, *args, **kwargs):
        inner, outer, force, surfaces = x.T
        area = outer ** 2 - inner ** 2
        cube = outer ** 3 - inner ** 3
        mass = 4.9e-5 * area * (surfaces - 1.0)
        time = 9.82e6 * area / (force * surfaces * cube)
        g = np.column_stack([
            20.0 - (outer - inner),                              # radii 20 mm apart
            force / (3.14 * area) - 0.4,                         # pressure
            2.22e-3 * force * cube / area ** 2 - 1.0,            # temperature
            900.0 - 2.66e-2 * force * surfaces * cube / area,    # torque
        ])
        out["F"] = np.column_stack([mass, time])
        out["G"] = g


class SpeedReducer(_pymoo.Problem):
    """CRE24: weight and shaft stress of a gear box (``x3``, the teeth, relaxed)."""

    def __init__(self):
        super().__init__(n_var=7, n_obj=2, n_ieq_constr=11,
                         xl=np.array([2.6, 0.7, 17.0, 7.3, 7.3, 2.9, 5.0]),
                         xu=np.array([3.6, 0.8, 28.0, 8.3, 8.3, 3.9, 5.5]))

    def _evaluate(self, x, out, *args, **kwargs):
        x1, x2, x3, x4, x5, x6, x7 = x.T
        weight = (0.7854 * x1 * x2 ** 2 * (10.0 * x3 ** 2 / 3.0 + 14.933 * x3 - 43.0934)
                  - 1.508 * x1 * (x6 ** 2 + x7 ** 2) + 7.477 * (x6 ** 3 + x7 ** 3)
                  + 0.7854 * (x4 * x6 ** 2 + x5 * x7 ** 2))
        stress1 = np.sqrt((745.0 * x4 / (x2 * x3)) ** 2 + 1.69e7) / (0.1 * x6 ** 3)
        stress2 = np.sqrt((745.0 * x5 / (x2 * x3)) ** 2 + 1.575e8) / (0.1 * x7 ** 3)
        g = np.column_stack([
            1.0 / (x1 * x2 ** 2 * x3) - 1.0 / 27.0,
            1.0 / (x1 * x2 ** 2 * x3 ** 2) - 1.0 / 397.5,
            x4 ** 3 / (x2 * x3 * x6 ** 4) - 1.0 / 1.93,
            x5 ** 3 / (x2 * x3 * x7 ** 4) - 1.0 / 1.93,
            x2 * x3 - 40.0,
            x1 / x2 - 12.0,
            5.0 - x1 / x2,
            1.9 - x4 + 1.5 * x6,
            1.9 - x5 + 1.1 * x7,
            stress1 - 1300.0,
            stress2 - 1100.0,
        ])
        out["F"] = np.column_stack([weight, stress1])
        out["G"] = g


#: name -> class, the problems of this module as ``problems`` knows them
ENGINEERING = {"four_bar_truss": FourBarTruss, "disc_brake": DiscBrake,
               "speed_reducer": SpeedReducer}

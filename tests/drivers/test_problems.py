"""The benchmark problems: pymoo's definitions behind the OpenMDAO problems, and the
stored reference fronts (feasible, non-dominated, not beaten by a long NSGA-II run)."""

import numpy as np
import pytest

from uas_codesign_mdao.drivers.pareto import hypervolume, non_dominated
from uas_codesign_mdao.drivers.problems import (
    PROBLEMS,
    PYMOO,
    TEST_SET,
    TUNING_SET,
    bounds,
    build_problem,
    constraint_upper,
    constraints,
    evaluate,
    num_constraints,
    num_objectives,
    pymoo_problem,
    stored_front,
    true_front,
    true_hypervolume,
)

SIZES = {  # name -> (variables, objectives, constraints): as the literature states them
    "osy": (6, 2, 6), "bnh": (2, 2, 2), "ctp1": (2, 2, 2), "carside": (7, 3, 10),
    "dtlz2_3": (6, 3, 0), "zdt3": (6, 2, 0), "kursawe": (3, 2, 0),
    # the test set
    "tnk": (2, 2, 2), "dtlz7": (4, 2, 0), "mw3": (6, 2, 2), "four_bar_truss": (4, 2, 0),
    "disc_brake": (4, 2, 4), "speed_reducer": (7, 2, 11),
}


def test_the_tuning_and_test_sets_are_disjoint_and_cover_the_benchmark():
    assert not set(TUNING_SET) & set(TEST_SET)
    assert set(TUNING_SET) | set(TEST_SET) == set(PROBLEMS)
    assert len(TEST_SET) >= 6


def test_the_wider_set_has_the_published_sizes():
    assert set(SIZES) == set(PYMOO)
    for name, (d, m, c) in SIZES.items():
        assert (PROBLEMS[name][0], num_objectives(name), num_constraints(name)) == (d, m, c)
        assert len(PROBLEMS[name][1]) == m


@pytest.mark.parametrize("name", sorted(PYMOO))
def test_the_openmdao_problem_evaluates_what_pymoo_defines(name):
    prob, _ = build_problem(name)
    lo, hi = bounds(name)
    x = lo + np.random.default_rng(1).random(lo.size) * (hi - lo)
    prob.set_val("x", x)
    prob.run_model()
    out = pymoo_problem(name).evaluate(x[None], return_values_of=["F", "G"])
    np.testing.assert_allclose(prob.get_val("f"), out[0][0], rtol=1e-14)
    for j in range(num_objectives(name)):
        assert prob.get_val(f"f{j + 1}")[0] == pytest.approx(out[0][0][j], rel=1e-14)
    if num_constraints(name):
        np.testing.assert_allclose(prob.get_val("g"), out[1][0], rtol=1e-14)
        cons = prob.model.get_constraints()
        np.testing.assert_array_equal(cons["g"]["upper"], constraint_upper(name))


def test_known_points_of_the_literature():
    # OSY: the front's ends (Deb 2001, table of the five Pareto regions): x = (5, 1, 5, 0,
    # 5, 0) gives (-274, 76); x = (1, 1, 1, 0, 1, 0) gives (-42 + ..., 4): f2 = 4
    np.testing.assert_allclose(evaluate("osy", [5, 1, 5, 0, 5, 0]), [-274.0, 76.0])
    assert np.all(constraints("osy", [5, 1, 5, 0, 5, 0]) <= 1e-12)
    # BNH: (0, 0) is f1's minimum with f2 = 50 (Binh & Korn)
    np.testing.assert_allclose(evaluate("bnh", [0.0, 0.0]), [0.0, 50.0])
    # Kursawe: f1 >= -20 (both exponentials at most 1), reached at x = 0
    np.testing.assert_allclose(evaluate("kursawe", [0.0, 0.0, 0.0]), [-20.0, 0.0])
    # speed reducer: Golinski's single-objective optimum (weight 2994.3 with the shaft-1
    # stress at its 1100 limit of the single-objective version), feasible here
    x = [3.5, 0.7, 17.0, 7.3, 7.715319, 3.350215, 5.286654]
    np.testing.assert_allclose(evaluate("speed_reducer", x), [2994.34, 1100.0], rtol=1e-5)
    assert np.all(constraints("speed_reducer", x) <= 1e-6)
    # four-bar truss: every area at its lower bound, the least volume (RE21's ideal
    # f1 = 200 (2 + 2 + 2^0.25 + 1)) with the largest displacement, 4 F L / E = 0.04 cm
    x = [1.0, np.sqrt(2.0), np.sqrt(2.0), 1.0]
    np.testing.assert_allclose(evaluate("four_bar_truss", x),
                               [200.0 * (5.0 + 2.0 ** 0.25), 0.04], rtol=1e-12)
    # disc brake: the front's heavy end is RE33's nadir mass 5.3067 kg (Tanabe &
    # Ishibuchi's table); the largest radii, force and 20 surfaces are feasible
    F, _ = stored_front("disc_brake")
    assert F[:, 0].max() == pytest.approx(5.3067, abs=1e-4)
    assert np.all(constraints("disc_brake", [80.0, 110.0, 3000.0, 20.0]) <= 0.0)
    # TNK: feasible only outside the wavy unit circle
    assert constraints("tnk", [0.5, 0.5])[0] > 0 and constraints("tnk", [1.0, 0.5])[0] < 0


@pytest.mark.parametrize("name", sorted(PYMOO))
def test_stored_fronts_are_non_dominated_and_say_how_they_were_made(name):
    F, header = stored_front(name)
    assert F.shape[1] == num_objectives(name) and 100 <= len(F) <= 5001
    assert len(non_dominated(F)) == len(F)
    text = "\n".join(header)
    assert "benchmarks/reference_fronts.py" in text and "pymoo" in text and "method:" in text
    # the header's hypervolume is these points' at the problem's reference point
    said = float(text.split("reference point")[1].split(":")[1].split()[0])
    assert hypervolume(F, PROBLEMS[name][1]) == pytest.approx(said, rel=1e-9)
    # every point lies inside the reference box (the reference point bounds the front)
    assert np.all(F < np.array(PROBLEMS[name][1]))


def test_dtlz2_three_objective_front_is_the_sphere_octant():
    F = true_front("dtlz2_3")
    np.testing.assert_allclose(np.sum(F ** 2, axis=1), 1.0, rtol=1e-10)  # 12 digits stored
    # the stored sample's hypervolume approaches the exact one from below
    ratio = hypervolume(F, PROBLEMS["dtlz2_3"][1]) / true_hypervolume("dtlz2_3")
    assert 0.985 < ratio < 1.0


@pytest.mark.parametrize("name", sorted(PYMOO))
def test_a_long_nsga2_run_does_not_beat_the_reference_front(name):
    """The reference is at least as good as 30 000 NSGA-II evaluations (pop 100)."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.optimize import minimize

    res = minimize(pymoo_problem(name), NSGA2(pop_size=100), ("n_gen", 300), seed=7,
                   verbose=False)
    F = res.pop.get("F")
    feasible = res.pop.get("CV").ravel() <= 0.0
    ref = PROBLEMS[name][1]
    ratio = hypervolume(F[feasible], ref) / true_hypervolume(name)
    # near it (the problem is the one the front was made for; NSGA-II spreads 3
    # objectives thinly: 0.87 on DTLZ2's) and never beyond it
    assert 0.8 < ratio <= 1.0 + 1e-6, ratio

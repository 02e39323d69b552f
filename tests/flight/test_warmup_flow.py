"""The efficiency warm-up from an effectiveness optimum given to the call (a connection in
the co-design), not found through the process's optimizer registry."""

import dataclasses

import numpy as np
import openmdao.api as om
import pytest

from uas_codesign_mdao.aero import NAMED_DESIGNS
from uas_codesign_mdao.codesign import build_codesign_problem, set_design
from uas_codesign_mdao.flight import (
    OPTIMIZERS,
    OptimumState,
    TrajectoryOptimizer,
    get_optimizer,
    load_mission,
)

#: the co-design's default-design coefficients (profile drag, lattice zero-lift angle,
#: polar): kL, kD, k_l, k_m, k_n, alpha_0 [rad], kDi, suction
K = np.array([0.5178, 0.001909, 0.1257, 0.0855, 0.00613, np.radians(0.887), 0.528, 1.0])


def _mission(name):
    """The survey under another name: optimizers of its own in the registry."""
    return dataclasses.replace(load_mission(None), name=name)


@pytest.fixture(scope="module")
def effectiveness():
    return get_optimizer(_mission("warmup_flow_given"), "effectiveness").solve(K)


def test_a_given_warmup_is_used_and_the_twin_never_solves(effectiveness):
    assert effectiveness.success
    mission = _mission("warmup_flow_fresh")
    eff = TrajectoryOptimizer(mission, "efficiency", warmup="effectiveness")
    given = eff.solve(K, warmup=effectiveness.state())
    assert given.success and given.guess_source.startswith("effectiveness optimum")
    # the twin of this mission (every other setting the same: the defaults) was never
    # asked to solve
    assert eff.cache is OPTIMIZERS
    twin = get_optimizer(mission, "effectiveness")
    assert twin.cached_cold_solve(K) is None
    # the same optimum as the warm-up solved here: the given optimum is the twin's
    alone = TrajectoryOptimizer(mission, "efficiency", warmup="effectiveness").solve(K)
    assert alone.success
    assert alone.J_energy == given.J_energy and alone.flight_time == given.flight_time
    # a result works as well as its state
    again = eff.solve(K, warmup=effectiveness)
    assert again.J_energy == given.J_energy


def test_a_warmup_that_does_not_fit_is_refused(effectiveness):
    eff = get_optimizer(_mission("warmup_flow_given"), "efficiency", warmup="effectiveness")
    other = K.copy()
    other[0] *= 1.01
    with pytest.raises(ValueError, match="effectiveness optimum of other coefficients"):
        eff.solve(other, warmup=effectiveness.state())
    with pytest.raises(ValueError, match="applies to objective='efficiency' only"):
        get_optimizer(_mission("warmup_flow_given"), "effectiveness").solve(
            K, warmup=effectiveness.state())
    state = effectiveness.state()
    del state["num_points"]
    with pytest.raises(ValueError, match="lacks num_points"):
        eff.solve(K, warmup=state)
    with pytest.raises(ValueError, match="TrajectoryResult or its state"):
        OptimumState.of([1.0, 2.0])


def test_the_codesign_connects_the_effectiveness_optimum_into_the_efficiency_warmup():
    prob = build_codesign_problem()
    traj = prob.model.trajectories
    # a chain, not a ParallelGroup: the efficiency solve needs the other's optimum
    assert type(traj) is om.Group
    set_design(prob, NAMED_DESIGNS["default"])
    prob.run_model()
    optimum = prob.get_val("trajectories.effectiveness.optimum")
    warmup = prob.get_val("trajectories.efficiency.warmup")
    assert warmup is optimum and warmup["num_points"] == 101
    np.testing.assert_array_equal(warmup["design_coefficients"],
                                  [prob.get_val(n)[0] if n != "alpha_0" else
                                   np.radians(prob.get_val(n)[0])
                                   for n in ("kL", "kD", "k_l", "k_m", "k_n", "alpha_0",
                                             "kDi", "suction")])
    # without the warm-up they are independent: a ParallelGroup
    independent = build_codesign_problem(trajectory_options=dict(warmup=None))
    assert isinstance(independent.model.trajectories, om.ParallelGroup)


def test_an_optimizer_cache_of_ones_own():
    """Optimizers of a cache of one's own find their related problems there."""
    from uas_codesign_mdao.flight import OptimizerCache

    mine = OptimizerCache()
    mission = _mission("warmup_flow_own_cache")
    eff = mine.get(mission, "efficiency", warmup="effectiveness")
    assert eff.cache is mine and mine.get(mission, "efficiency", warmup="effectiveness") is eff
    assert len(mine) == 1
    result = eff.solve(K)
    assert result.success and result.guess_source == "effectiveness optimum"
    # the warm-up's twin was built and solved in this cache, not in the process's
    assert len(mine) == 2 and all(opt.cache is mine for opt in mine)
    twin = mine.get(mission, "effectiveness")
    assert twin.cached_cold_solve(K) is not None
    assert eff.cached_cold_solve(K) is result
    mine.forget_solves()
    assert twin.cached_cold_solve(K) is None and eff.cached_cold_solve(K) is None
    mine.clear()
    assert len(mine) == 0
    with pytest.raises(TypeError, match=r"unknown trajectory settings \['num_point'\]"):
        mine.get(mission, "efficiency", num_point=11)
    with pytest.raises(TypeError, match="call get\\(\\) on the cache wanted"):
        mine.get(mission, "efficiency", cache=OPTIMIZERS)
    with pytest.raises(ValueError, match="cache must be an OptimizerCache"):
        TrajectoryOptimizer(mission, "efficiency", cache={})

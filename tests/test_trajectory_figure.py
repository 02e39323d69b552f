"""The Fig. 5-like figure: both objectives' trajectories, top and side views (real solves)."""

import numpy as np
from matplotlib.colors import to_rgba

from uas_codesign_mdao import plots
from uas_codesign_mdao.flight import load_mission, solve_trajectory

AERO = dict(kL=0.5178, kD=0.02527, k_l=0.1257, k_m=0.0855, k_n=0.00613)
SLOWER = dict(AERO, kL=0.45)  # a second aircraft: another path


def test_both_objectives_top_and_side_views_in_the_designs_colours(tmp_path):
    survey = load_mission(None)
    by_objective = {objective: {name: solve_trajectory(k, objective=objective)
                                for name, k in (("default", AERO), ("knee", SLOWER))}
                    for objective in ("efficiency", "effectiveness")}
    assert all(r.success for runs in by_objective.values() for r in runs.values())
    targets = [t.position for t in survey.targets]
    fig = plots.trajectories_figure(tmp_path / "t.png", by_objective, targets, survey.inlet,
                                    survey.outlet)
    assert (tmp_path / "t.png").stat().st_size > 10_000
    axes = np.array(fig.axes).reshape(2, 2)
    assert [ax.get_title() for ax in axes.ravel()] == [
        "efficiency optimum: top view", "efficiency optimum: side view",
        "effectiveness optimum: top view", "effectiveness optimum: side view"]
    for row, runs in zip(axes, by_objective.values()):
        for ax, (i, j) in zip(row, ((0, 1), (0, 2))):
            paths = [line for line in ax.lines if line.get_gid() == "path"]
            assert [p.get_label() for p in paths] == ["default", "knee"]
            for line, result in zip(paths, runs.values()):
                assert to_rgba(line.get_color()) == to_rgba(plots.design_colour(
                    line.get_label()))
                # the drawn path is the trajectory: its ends are the inlet and outlet
                xy = np.column_stack([line.get_xdata(), line.get_ydata()])
                np.testing.assert_allclose(xy[0], np.array(survey.inlet)[[i, j]], atol=1e-6)
                np.testing.assert_allclose(xy[-1], np.array(survey.outlet)[[i, j]], atol=1e-6)
            drawn = np.vstack([c.get_offsets() for c in ax.collections])
            for target in targets:  # every target drawn in this view
                assert np.min(np.linalg.norm(drawn - np.array(target)[[i, j]], axis=1)) < 1e-9
    # one scale per view across the objectives
    assert axes[0, 1].get_ylim() == axes[1, 1].get_ylim()
    assert axes[0, 0].get_xlim() == axes[1, 0].get_xlim()

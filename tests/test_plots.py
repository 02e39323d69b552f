"""The study's figures contain what they must (drawn from made-up data, no solves)."""

import numpy as np
from matplotlib.colors import to_rgba

from uas_codesign_mdao import plots

FRONT = np.array([[37.0, 14.022], [37.2, 14.018], [38.0, 14.012], [40.8, 13.989]])


def _evaluations():
    ev = [dict(phase="doe", F=list(f), success=True, feasible=True) for f in FRONT]
    ev += [dict(phase="infill", F=[39.0, 14.02], success=True, feasible=True),
           dict(phase="doe", F=[40.2, 13.992], success=True, feasible=False),
           dict(phase="doe", F=[900.0, 95.0], success=True, feasible=False),  # an outlier
           dict(phase="doe", F=[np.nan, np.nan], success=False, feasible=False)]
    return ev


def _texts(fig):
    return [t.get_text() for ax in fig.axes for t in ax.texts]


def test_the_pareto_figure_zooms_on_the_front_and_labels_each_design_once(tmp_path):
    predicted = np.array([[31.0, 14.01], [36.0, 13.945]])
    chosen = {"best J_energy": tuple(FRONT[0]), "knee": tuple(FRONT[0]),  # the same design
              "best J_time": tuple(FRONT[-1])}
    fig = plots.pareto_plot(tmp_path / "p.png", _evaluations(), FRONT, predicted,
                            default=(39.8, 13.996), chosen=chosen)
    assert (tmp_path / "p.png").stat().st_size > 10_000
    overview, zoom = fig.axes
    # the outlier is clipped from the overview, with a note; the front and the predicted
    # front are in view
    assert overview.get_xlim()[1] < 100.0
    assert "1 outlying designs drawn at the edge" in _texts(fig)
    lo, hi = zoom.get_xlim(), zoom.get_ylim()
    assert lo[0] < FRONT[:, 0].min() and FRONT[:, 0].max() < lo[1]
    assert hi[0] < FRONT[:, 1].min() and FRONT[:, 1].max() < hi[1]
    assert hi[1] - hi[0] < 0.1  # zoomed: the front fills it, not the 95 s outlier
    # coinciding designs share one label; no two labels overlap
    labels = [a for a in zoom.texts if a.get_text() in ("best J_energy, knee", "best J_time")]
    assert sorted(a.get_text() for a in labels) == ["best J_energy, knee", "best J_time"]
    renderer = fig.canvas.get_renderer()
    boxes = [a.get_window_extent(renderer) for a in labels]
    assert not boxes[0].overlaps(boxes[1])
    legend = [t.get_text() for t in overview.get_legend().get_texts()]
    for entry in ("default design", "unstable (infeasible)", "1 failed (no objectives)",
                  "predicted front (surrogates' means, NSGA-II)", "evaluated front"):
        assert entry in legend, entry
    # each chosen design ringed in its colour, the one the trajectory figure draws it in
    rings = {tuple(c.get_offsets()[0]): c.get_edgecolor()[0] for c in zoom.collections
             if len(c.get_offsets()) == 1 and c.get_sizes()[0] == 90}
    assert np.allclose(rings[tuple(FRONT[0])], to_rgba(plots.design_colour("best J_energy")))
    assert np.allclose(rings[tuple(FRONT[-1])], to_rgba(plots.design_colour("best J_time")))
    # the predicted front lies outside the zoom: said so
    assert any("predicted front lies outside this view" in t for t in _texts(fig))


def test_the_planform_figure_is_to_scale_with_elevon_cg_and_neutral_point(tmp_path):
    designs = {"default": dict(taper=0.47, sweep_le=37.5, twist_tip=-4.5,
                               control_fraction=0.7, x_cg=0.13, x_np=0.162),
               "swept": dict(taper=0.05, sweep_le=45.0, twist_tip=-5.0,
                             control_fraction=1.0, x_cg=0.13, x_np=0.173)}
    fig = plots.planform_plot(tmp_path / "f.png", designs, bar=0.2)
    axes = fig.axes
    assert axes[0].get_xlim() == axes[1].get_xlim() and axes[0].get_ylim() == axes[1].get_ylim()
    assert all(ax.get_aspect() == 1.0 for ax in axes)
    for ax, d in zip(axes, designs.values()):
        points = {line.get_label(): line.get_ydata()[0] for line in ax.lines
                  if line.get_label() in ("CG", "neutral point")}
        assert points == {"CG": -d["x_cg"], "neutral point": -d["x_np"]}  # nose up
        assert f"NP {d['x_np']:.3f} m" in ax.get_title()
    bar = [line for line in axes[0].lines if len(line.get_xdata()) == 2][0]
    assert np.ptp(bar.get_xdata()) == 0.2 and "0.2 m" in _texts(fig)
    assert "flight" in _texts(fig)
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert legend == ["planform", "elevon", "CG", "neutral point"]

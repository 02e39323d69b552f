"""Figures of a co-design study (matplotlib, written as PNG files).

* :func:`pareto_plot`: the evaluated designs (DoE, infill, validation), the predicted
  and validated fronts and the default design (paper Fig. 4);
* :func:`trajectories_figure`: top and side views of both objectives' trajectories of
  the chosen designs in one figure (paper Fig. 5);
* :func:`trajectory_plot`: plan and altitude views of optimized trajectories with the
  targets and, given the mission, target radii and altitudes, terrain ridges and the
  altitude band;
* :func:`trajectory_history_plot`: time histories of speed, alpha, beta, bank, thrust,
  r_z and both elevon deflections next to their limits;
* :func:`planform_plot`: planforms with their elevons;
* :func:`hypervolume_plot`: hypervolume per iteration.
"""

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle
from matplotlib.ticker import MaxNLocator

from .aero.geometry import planform_outline


def _figure(figsize, *grid, **kwargs):
    """A figure and its axes, without pyplot: no backend chosen, no window opened.

    ``savefig`` draws it with the file writer of the file's format.
    """
    fig = Figure(figsize=figsize)
    return fig, fig.subplots(*grid, **kwargs)

#: one colour per design, the same in every figure of a study (others: matplotlib's cycle)
DESIGN_COLOURS = {"default": "tab:purple", "best J_energy": "tab:orange",
                  "best J_time": "tab:green", "knee": "tab:red"}


def design_colour(name):
    """The colour of a design (by its label; merged labels take their first name's)."""
    return DESIGN_COLOURS.get(str(name).split(",")[0].strip())


_PHASE_STYLE = {"doe": dict(marker="o", color="0.6", label="DoE"),
                "infill": dict(marker=".", color="tab:blue", label="infill"),
                "validation": dict(marker="s", color="tab:green", label="validation")}


def _same_designs(chosen, rtol=1e-9):
    """Chosen designs grouped by their point: [(names, point), ...] (one label each)."""
    groups = []
    for name, point in (chosen or {}).items():
        point = np.asarray(point, float)
        for names, other in groups:
            if np.allclose(point, other, rtol=rtol, atol=0.0):
                names.append(name)
                break
        else:
            groups.append(([name], point))
    return [(", ".join(names), point) for names, point in groups]


def _place_labels(fig, ax, groups):
    """Annotate each (text, point), moving labels up until none overlaps another."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    renderer = FigureCanvasAgg(fig).get_renderer()
    placed, annotations = [], []
    for text, point in sorted(groups, key=lambda g: (g[1][0], g[1][1])):
        offset = [12.0, 10.0]
        ann = ax.annotate(text, point, textcoords="offset points", xytext=offset, fontsize=8,
                          arrowprops=dict(arrowstyle="-", lw=0.5, color="0.4"), zorder=6,
                          bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none",
                                    alpha=0.8))
        for _ in range(40):  # up in steps of a line until it is clear of the others
            box = ann.get_window_extent(renderer)
            if not any(box.overlaps(other) for other in placed):
                break
            offset[1] += 11.0
            ann.xyann = tuple(offset)
        placed.append(ann.get_window_extent(renderer))
        annotations.append(ann)
    return annotations


def _robust_limits(values, keep):
    """Axis limits around ``keep`` (always shown) and the bulk of ``values``.

    The bulk: values within 3 interquartile ranges of the quartiles; beyond are outliers
    (drawn at the edge, counted in a note).
    """
    values = np.asarray(values, float)
    values = values[np.isfinite(values)]
    keep = np.asarray(keep, float)
    keep = keep[np.isfinite(keep)]
    if not values.size and not keep.size:
        return None
    q1, q3 = np.percentile(values, [25, 75]) if values.size else (keep.min(), keep.max())
    spread = max(q3 - q1, 1e-12)
    bulk = values[(values >= q1 - 3 * spread) & (values <= q3 + 3 * spread)]
    both = np.concatenate([bulk, keep])
    lo, hi = both.min(), both.max()
    pad = 0.05 * max(hi - lo, 1e-9 * max(abs(hi), 1.0))
    return lo - pad, hi + pad


def pareto_plot(path, evaluations, front, predicted=None, default=None, chosen=None,
                labels=("J_energy [N s]", "J_time [s]")):
    """Objective space of a study: every design, and the evaluated front zoomed in.

    Left, every evaluated design by phase (DoE, infill, validation), the infeasible
    (unstable) ones and the default design; outliers beyond three interquartile ranges
    are drawn at the edge and counted in a note, failed designs (no objectives) are
    counted in the legend. Right, the evaluated front alone, with the surrogates'
    predicted front (NSGA-II on the Kriging means, labelled as such), the validated
    designs and the chosen designs labelled (coinciding ones under one label, labels
    moved apart until none overlaps).

    Parameters
    ----------
    path : str or path
    evaluations : list of dict
        ``phase``, ``F`` (2,), ``success``, ``feasible``.
    front : ndarray (n, 2)
        Feasible non-dominated evaluated designs.
    predicted : ndarray (k, 2), optional
        NSGA-II front on the surrogates.
    default : (float, float), optional
    chosen : dict of name -> (float, float), optional
        Designs to label (extremes, knee).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax, zoom) = _figure((12, 5), 1, 2)
    ok = [e for e in evaluations if e["success"]]
    failed = len(evaluations) - len(ok)
    front = np.asarray(front, float).reshape(-1, 2)
    F_all = np.array([e["F"] for e in ok], float).reshape(-1, 2)
    P = (np.zeros((0, 2)) if predicted is None
         else np.asarray(predicted, float).reshape(-1, 2))
    P = P[np.argsort(P[:, 0])]
    anchors = np.vstack([front, P] + ([np.asarray(default, float)[None]]
                                      if default is not None else []))
    limits = [_robust_limits(F_all[:, j], anchors[:, j]) for j in range(2)]
    outside = np.zeros(len(F_all), bool)
    for j, lim in enumerate(limits):
        if lim is not None:
            outside |= (F_all[:, j] < lim[0]) | (F_all[:, j] > lim[1])

    def clipped(F):
        if not len(F):
            return F
        F = F.copy()
        for j, lim in enumerate(limits):
            if lim is not None:
                F[:, j] = np.clip(F[:, j], *lim)
        return F

    for axes in (ax, zoom):
        for phase, style in _PHASE_STYLE.items():
            F = np.array([e["F"] for e in ok if e["phase"] == phase and e["feasible"]]
                         ).reshape(-1, 2)
            if len(F):
                axes.scatter(*clipped(F).T, s=18, alpha=0.8, **style)
        bad = np.array([e["F"] for e in ok if not e["feasible"]]).reshape(-1, 2)
        if len(bad):
            axes.scatter(*clipped(bad).T, s=14, marker="x", color="tab:red",
                         label="unstable (infeasible)")
        if len(front):
            F = front[np.argsort(front[:, 0])]
            axes.step(F[:, 0], F[:, 1], where="post", color="k", lw=1.5,
                      label="evaluated front")
        if default is not None:
            axes.scatter([default[0]], [default[1]], marker="*", s=220,
                         color=design_colour("default"), zorder=5, label="default design")
    predicted_label = "predicted front (surrogates' means, NSGA-II)"
    for axes in (ax, zoom):
        if len(P):
            axes.plot(*P.T, "-", color="tab:orange", lw=1.2, label=predicted_label)
    if failed:
        ax.scatter([], [], marker="", label=f"{failed} failed (no objectives)")
    for j, lim in enumerate(limits):
        if lim is not None:
            (ax.set_xlim if j == 0 else ax.set_ylim)(*lim)
    if outside.any():
        ax.text(0.99, 0.01, f"{int(outside.sum())} outlying designs drawn at the edge",
                transform=ax.transAxes, ha="right", va="bottom", fontsize=7, color="0.3")
    ax.set_title("every design")
    ax.legend(fontsize=7, loc="best")
    # the zoom: the evaluated front (and the chosen designs) with a margin
    box = np.vstack([front] + [np.asarray(p, float)[None] for p in (chosen or {}).values()])
    if len(box):
        span = np.maximum(box.max(axis=0) - box.min(axis=0),
                          1e-3 * np.maximum(np.abs(box.max(axis=0)), 1.0))
        lo, hi = box.min(axis=0) - 0.15 * span, box.max(axis=0) + 0.25 * span
        zoom.set_xlim(lo[0], hi[0])
        zoom.set_ylim(lo[1], hi[1])
        shown = np.all((P >= lo) & (P <= hi), axis=1)
        if len(P) and not shown.any():
            zoom.text(0.01, 0.01, "the predicted front lies outside this view (left): the "
                      "validated designs are its true values", transform=zoom.transAxes,
                      fontsize=7, color="tab:orange", va="bottom")
    zoom.set_title("the evaluated front")
    zoom.legend(fontsize=7, loc="upper right")
    for axes in (ax, zoom):
        axes.set_xlabel(labels[0])
        axes.set_ylabel(labels[1])
        axes.grid(alpha=0.3)
    fig.suptitle("Pareto front: efficiency vs effectiveness")
    fig.tight_layout()
    # after the layout: the labels are kept apart where they will be drawn
    groups = _same_designs(chosen)
    for text, point in groups:  # ringed in the colour the other figures draw it in
        zoom.scatter([point[0]], [point[1]], s=90, facecolors="none", lw=1.6,
                     edgecolors=design_colour(text) or "k", zorder=6)
    _place_labels(fig, zoom, groups)
    fig.savefig(path, dpi=120)
    return fig


def _terrain_extent(points, pad=0.15):
    lo, hi = points.min(axis=0), points.max(axis=0)
    span = np.maximum(hi - lo, 10.0)
    return lo - pad * span, hi + pad * span


def trajectory_plot(path, trajectories, targets, inlet, outlet, title="trajectories",
                    mission=None, num_points=400):
    """Plan (x-y) and altitude views of trajectories.

    Parameters
    ----------
    trajectories : dict of label -> TrajectoryResult
    targets : ndarray (n, 3)
        Target positions (ignored when ``mission`` is given: its targets are drawn).
    inlet, outlet : sequence of 3 floats
    mission : Mission, optional
        Adds what an engineer checks a path against: the terrain ridges (shaded
        elevation and ridge lines), each target's radius (circle) and altitude, the
        altitude band and, along each path, the floor it must stay above (ground
        clearance plus terrain plus terrain clearance).
    num_points : int
        Samples per trajectory.

    Returns
    -------
    matplotlib.figure.Figure
        The (closed) figure, for inspection. Lines carry a ``gid``: ``'altitude_min'``,
        ``'altitude_max'``, ``'terrain_floor'``, ``'path'``; target circles
        ``'target_radius'``.
    """
    fig, (top, side) = _figure((13, 5.2), 1, 2)
    if mission is not None:
        radii = [t.radius for t in mission.targets]
        targets = [t.position for t in mission.targets]
    targets = np.asarray(targets, dtype=float).reshape(-1, 3)
    radii = np.zeros(len(targets)) if mission is None else np.asarray(radii, dtype=float)
    samples = {}
    for label, result in trajectories.items():
        t = np.linspace(0.0, result.flight_time, num_points)
        samples[label] = (t, result.sample(t)["position"])
    if mission is not None and mission.ridges:
        pts = np.vstack([targets[:, :2], np.asarray([inlet[:2], outlet[:2]], float)]
                        + [p[:, :2] for _, p in samples.values()])
        lo, hi = _terrain_extent(pts)
        X, Y = np.meshgrid(np.linspace(lo[0], hi[0], 160), np.linspace(lo[1], hi[1], 160))
        Z = mission.terrain(X, Y)
        if np.max(Z) > 0:
            levels = MaxNLocator(8).tick_values(0.0, np.max(Z))
            shade = top.contourf(X, Y, Z, levels=levels[levels > 0],
                                 cmap="Greys", alpha=0.45, extend="neither")
            fig.colorbar(shade, ax=top, label="terrain elevation [m]", shrink=0.8)
        for i, ridge in enumerate(mission.ridges):
            (ax_, ay), (bx, by) = ridge.start, ridge.end
            top.plot([ax_, bx], [ay, by], "--", color="0.3", lw=1.0,
                     label="ridge crest" if i == 0 else None)
            top.annotate(f"ridge {ridge.height:g} m, width {ridge.width:g} m",
                         ((ax_ + bx) / 2, (ay + by) / 2), fontsize=7, color="0.25",
                         textcoords="offset points", xytext=(4, -10))
    for label, (t, p) in samples.items():
        line, = top.plot(p[:, 0], p[:, 1], lw=1.4, label=label, gid="path",
                         color=design_colour(label))
        side.plot(t, p[:, 2], lw=1.4, color=line.get_color(), label=label, gid="path")
        if mission is not None and mission.ridges:
            floor = (mission.altitude_min + mission.clearance
                     + mission.terrain(p[:, 0], p[:, 1]))
            side.plot(t, floor, ":", color=line.get_color(), lw=1.2, gid="terrain_floor",
                      label=f"{label}: floor below path (terrain + clearance)")
        result = trajectories[label]
        tt = np.asarray(result.target_times, dtype=float).ravel()
        if len(tt) == len(targets) and len(tt):
            side.errorbar(tt, targets[:, 2], yerr=radii, fmt="X", ms=8, color="k",
                          capsize=3, zorder=5)
    top.scatter(targets[:, 0], targets[:, 1], marker="X", s=90, color="k", zorder=5,
                label="targets")
    for i, (tgt, r) in enumerate(zip(targets, radii)):
        if r > 0:
            top.add_patch(Circle(tgt[:2], r, fill=False, ls="--", color="k", lw=0.9,
                                     gid="target_radius"))
        text = f"{i + 1}: z {tgt[2]:g} m" + (f", r {r:g} m" if r > 0 else "")
        top.annotate(text, tgt[:2], textcoords="offset points", xytext=(6, 4), fontsize=8)
    top.scatter([inlet[0], outlet[0]], [inlet[1], outlet[1]], marker="^", s=70,
                color="tab:red", zorder=5, label="inlet / outlet")
    for name, point in (("inlet", inlet), ("outlet", outlet)):
        top.annotate(f"{name}: z {point[2]:g} m", point[:2], textcoords="offset points",
                     xytext=(6, -12), fontsize=8, color="tab:red")
    if mission is not None:
        side.axhline(mission.altitude_min, color="tab:red", ls="--", lw=1.0,
                     gid="altitude_min", label=f"altitude band [{mission.altitude_min:g}, "
                                               f"{mission.altitude_max:g}] m")
        side.axhline(mission.altitude_max, color="tab:red", ls="--", lw=1.0,
                     gid="altitude_max")
        zs = np.concatenate([targets[:, 2], [inlet[2], outlet[2], mission.altitude_min]]
                            + [p[:, 2] for _, p in samples.values()])
        span = max(np.ptp(zs), 5.0)
        if mission.altitude_max <= zs.max() + span:
            side.set_ylim(min(0.0, zs.min()), mission.altitude_max + 0.05 * span)
        else:  # a ceiling far above the flight would flatten the plot: say where it is
            side.set_ylim(min(0.0, zs.min()), zs.max() + 0.5 * span)
            side.annotate(f"ceiling {mission.altitude_max:g} m (off scale)", (0.01, 0.97),
                          xycoords="axes fraction", va="top", fontsize=8, color="tab:red")
    top.set_aspect("equal", adjustable="datalim")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.set_title(f"{title}: plan view")
    side.set_xlabel("t [s]")
    side.set_ylabel("altitude z [m]")
    side.set_title(f"{title}: altitude (targets at their times, bars: radius)")
    for ax in (top, side):
        ax.grid(alpha=0.3)
    top.legend(fontsize=8)
    side.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    return fig


#: time-history panels: sample() key, label, unit, to-plot factor, limits(Limits) -> values
_HISTORY_PANELS = (
    ("speed", "speed |v|", "m/s", 1.0, lambda lim: ()),
    ("alpha", "angle of attack alpha", "deg", np.degrees(1.0),
     lambda lim: (lim.alpha_min, lim.alpha_max)),
    ("beta", "sideslip beta", "deg", np.degrees(1.0),
     lambda lim: (-lim.beta_max, lim.beta_max)),
    ("bank", "bank phi", "deg", np.degrees(1.0),
     lambda lim: (-lim.bank_max, lim.bank_max)),
    ("thrust", "thrust", "N", 1.0, lambda lim: (lim.thrust_min, lim.thrust_max)),
    ("yaw_torque", "virtual yaw torque r_z", "N m", 1.0,
     lambda lim: (-lim.yaw_torque_max, lim.yaw_torque_max)),
    ("delta1", "elevon 1 deflection", "deg", np.degrees(1.0),
     lambda lim: (-lim.deflection_max, lim.deflection_max)),
    ("delta2", "elevon 2 deflection", "deg", np.degrees(1.0),
     lambda lim: (-lim.deflection_max, lim.deflection_max)),
)


def trajectories_figure(path, by_objective, targets, inlet, outlet, num_points=400):
    """Both objectives' trajectories of the chosen designs, top and side views (Fig. 5).

    Parameters
    ----------
    path : str or path
    by_objective : dict of objective -> dict of label -> TrajectoryResult
        E.g. ``{"efficiency": {...}, "effectiveness": {...}}``: one row each.
    targets : ndarray (n, 3)
    inlet, outlet : sequence of 3 floats
    num_points : int
        Samples per trajectory.

    Returns
    -------
    matplotlib.figure.Figure
        One row per objective: the top view (x-y) and the side view (x-z), every design
        in its colour (:data:`DESIGN_COLOURS`), the targets, inlet and outlet; each view
        shares its axes with the other row's, so the rows compare at one scale.
    """
    rows = len(by_objective)
    fig, axes = _figure((12, 4.2 * rows), rows, 2, squeeze=False, sharex="col",
                        sharey="col")
    targets = np.asarray(targets, dtype=float).reshape(-1, 3)
    ends = np.asarray([inlet, outlet], dtype=float)
    for (objective, trajectories), (top, side) in zip(by_objective.items(), axes):
        for label, result in trajectories.items():
            p = result.sample(np.linspace(0.0, result.flight_time, num_points))["position"]
            colour = design_colour(label)
            top.plot(p[:, 0], p[:, 1], lw=1.4, color=colour, label=label, gid="path")
            side.plot(p[:, 0], p[:, 2], lw=1.4, color=colour, label=label, gid="path")
        for ax, (i, j) in ((top, (0, 1)), (side, (0, 2))):
            ax.scatter(targets[:, i], targets[:, j], marker="X", s=70, color="k", zorder=5,
                       label="targets")
            ax.scatter(ends[:, i], ends[:, j], marker="^", s=60, color="tab:red", zorder=5,
                       label="inlet / outlet")
            ax.grid(alpha=0.3)
        top.set_aspect("equal", adjustable="box")
        top.set_title(f"{objective} optimum: top view")
        side.set_title(f"{objective} optimum: side view")
        top.set_xlabel("x [m]")
        top.set_ylabel("y [m]")
        side.set_xlabel("x [m]")
        side.set_ylabel("altitude z [m]")
    axes[0][0].legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return fig


def history_limits(limits):
    """The limit lines of :func:`trajectory_history_plot`, per panel, in plotted units.

    Parameters
    ----------
    limits : Limits
        ``mission.limits`` (SI, rad).

    Returns
    -------
    dict of panel key -> tuple of float
        (lower, upper) in deg, N or N m; empty for speed (no limit).
    """
    return {key: tuple(float(v * factor) for v in bounds(limits))
            for key, _, _, factor, bounds in _HISTORY_PANELS}


def trajectory_history_plot(path, trajectories, limits, title="time histories",
                            num_points=400):
    """Time histories of speed, alpha, beta, bank, thrust, r_z and both elevons.

    Each panel carries its limit from ``limits`` as red dashed lines (angles in deg)
    and dotted vertical lines at the target times.

    Parameters
    ----------
    path : str or path
    trajectories : dict of label -> TrajectoryResult
    limits : Limits
        ``mission.limits``.
    num_points : int
        Samples per trajectory.

    Returns
    -------
    matplotlib.figure.Figure
        The (closed) figure; ``fig.axes[:8]`` in the order speed, alpha, beta, bank,
        thrust, r_z, delta1, delta2; limit lines have ``gid='limit'``, target times
        ``gid='target_time'``.
    """
    fig, axes = _figure((12, 10), 4, 2, sharex=True)
    axes = axes.ravel()
    bounds = history_limits(limits)
    peaks = {}
    for label, result in trajectories.items():
        t = np.linspace(0.0, result.flight_time, num_points)
        smp = result.sample(t)
        smp = dict(smp, bank=smp["attitude"][:, 1])
        for ax, (key, _, _, factor, _) in zip(axes, _HISTORY_PANELS):
            ax.plot(t, smp[key] * factor, lw=1.3, label=label, gid="history")
            peaks.setdefault(key, []).append(np.max(np.abs(smp[key] * factor)))
        for ax in axes:
            for tt in np.asarray(result.target_times, dtype=float).ravel():
                ax.axvline(tt, color="0.6", ls=":", lw=0.8, gid="target_time")
    for ax, (key, name, unit, _, _) in zip(axes, _HISTORY_PANELS):
        for i, value in enumerate(bounds[key]):
            ax.axhline(value, color="tab:red", ls="--", lw=1.0, gid="limit",
                       label="limit" if i == 0 else None)
        ax.set_ylabel(f"[{unit}]")
        # the peak in the title: a curve far inside its limits reads as flat at zero
        peak = " / ".join(f"{v:.3g}" for v in peaks.get(key, []))
        ax.set_title(f"{name}: peak |.| {peak} {unit}" + ("" if bounds[key] else
                                                          " (no limit)"), fontsize=9)
        ax.grid(alpha=0.3)
    for ax in axes[-2:]:
        ax.set_xlabel("t [s] (dotted: target times)")
    axes[0].legend(fontsize=8)
    axes[1].legend(fontsize=8)
    fig.suptitle(title)
    # fixed margins: tight_layout of eight panels costs more than the drawing
    fig.subplots_adjust(left=0.07, right=0.98, bottom=0.06, top=0.93, hspace=0.3, wspace=0.18)
    fig.savefig(path, dpi=110)
    return fig


def planform_plot(path, designs, bar=0.2):
    """Planforms (both halves) with their elevons, CG and neutral point, to one scale.

    Parameters
    ----------
    path : str or path
    designs : dict of label -> dict
        ``taper``, ``sweep_le`` [deg], ``twist_tip`` [deg], ``control_fraction``, and
        optionally ``x_cg`` and ``x_np`` [m aft of the root leading edge].
    bar : float
        Length of the scale bar [m].

    Returns
    -------
    matplotlib.figure.Figure
        One panel per design, all on the same scale (shared axes), nose up (the flight
        direction arrow), a scale bar of ``bar`` m in the first.
    """
    n = len(designs)
    fig, axes = _figure((3.2 * n, 3.3), 1, n, squeeze=False, sharex=True, sharey=True)
    for k, (ax, (label, d)) in enumerate(zip(axes[0], designs.items())):
        shapes = planform_outline(d["taper"], d["sweep_le"], d["control_fraction"])
        for sign in (1.0, -1.0):
            o, e = shapes["outline"], shapes["elevon"]
            ax.fill(sign * o[:, 1], -o[:, 0], color="0.85", ec="k", lw=1.0,
                    label="planform" if sign > 0 else None)
            ax.fill(sign * e[:, 1], -e[:, 0], color="tab:blue", alpha=0.6, lw=0.8,
                    label="elevon" if sign > 0 else None)
        balance = []
        if "x_cg" in d:
            ax.plot([0.0], [-d["x_cg"]], marker="o", ms=7, mfc="white", mec="k", mew=1.5,
                    ls="none", label="CG")
            balance.append(f"CG {d['x_cg']:.3f} m")
        if "x_np" in d:
            ax.plot([0.0], [-d["x_np"]], marker="^", ms=7, color="tab:red", ls="none",
                    label="neutral point")
            balance.append(f"NP {d['x_np']:.3f} m")
        ax.set_aspect("equal")
        ax.set_title(f"{label}\ntaper {d['taper']:.2f}, sweep {d['sweep_le']:.1f} deg,\n"
                     f"twist {d['twist_tip']:.1f} deg, f_C {d['control_fraction']:.2f}"
                     + (f"\n{', '.join(balance)} (aft of the root LE)" if balance else ""),
                     fontsize=8)
        ax.axis("off")
    first = axes[0][0]
    x0, x1 = first.get_xlim()
    y0, y1 = first.get_ylim()
    # a scale bar and the flight direction (nose up: x aft is drawn downwards)
    first.plot([x0, x0 + bar], [y1, y1], color="k", lw=2)
    first.text(x0 + bar / 2, y1, f"{bar:g} m", ha="center", va="bottom", fontsize=7)
    first.annotate("flight", (x1, y1), xytext=(x1, y1 - 0.15 * (y1 - y0)), fontsize=7,
                   ha="center", va="top", arrowprops=dict(arrowstyle="->", lw=1.0))
    handles, names = first.get_legend_handles_labels()
    fig.legend(handles, names, loc="lower center", ncol=len(names), fontsize=7,
               frameon=False)
    fig.tight_layout(rect=(0.0, 0.06, 1.0, 1.0))
    fig.savefig(path, dpi=120)
    return fig


def hypervolume_plot(path, history):
    """Hypervolume of the evaluated feasible front after the DoE and every iteration."""
    fig, ax = _figure((6, 4))
    ax.plot(np.arange(len(history)), history, "-o", ms=3)
    ax.set_xlabel("iteration (0: DoE; last: validation)")
    ax.set_ylabel("hypervolume [N s^2]")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)

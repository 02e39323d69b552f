"""Figures of a co-design study (matplotlib, written as PNG files).

* :func:`pareto_plot`: the evaluated designs (DoE, infill, validation), the predicted
  and validated fronts and the default design (paper Fig. 4);
* :func:`trajectory_plot`: top and side views of optimized trajectories with the
  targets (paper Fig. 5);
* :func:`planform_plot`: planforms with their elevons;
* :func:`hypervolume_plot`: hypervolume per iteration.
"""

import matplotlib

matplotlib.use("Agg")  # files only; never a window
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .aero.geometry import planform_outline  # noqa: E402

_PHASE_STYLE = {"doe": dict(marker="o", color="0.6", label="DoE"),
                "infill": dict(marker=".", color="tab:blue", label="infill"),
                "validation": dict(marker="s", color="tab:green", label="validation")}


def pareto_plot(path, evaluations, front, predicted=None, default=None, chosen=None,
                labels=("J_energy [N s]", "J_time [s]")):
    """Objective space of a study.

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
    """
    fig, ax = plt.subplots(figsize=(7, 5))
    for phase, style in _PHASE_STYLE.items():
        F = np.array([e["F"] for e in evaluations if e["phase"] == phase and e["success"]
                      and e["feasible"]]).reshape(-1, 2)
        if len(F):
            ax.scatter(F[:, 0], F[:, 1], s=18, alpha=0.8, **style)
    bad = np.array([e["F"] for e in evaluations if e["success"] and not e["feasible"]])
    if len(bad):
        ax.scatter(bad[:, 0], bad[:, 1], s=14, marker="x", color="tab:red",
                   label="unstable (infeasible)")
    if predicted is not None and len(predicted):
        P = predicted[np.argsort(predicted[:, 0])]
        ax.plot(P[:, 0], P[:, 1], "-", color="tab:orange", lw=1.2, label="predicted front")
    if len(front):
        F = front[np.argsort(front[:, 0])]
        ax.step(F[:, 0], F[:, 1], where="post", color="k", lw=1.5, label="evaluated front")
    if default is not None:
        ax.scatter([default[0]], [default[1]], marker="*", s=220, color="tab:purple",
                   zorder=5, label="default design")
    for i, (name, point) in enumerate((chosen or {}).items()):
        # stacked labels: the chosen designs can nearly coincide
        ax.annotate(name, point, textcoords="offset points", xytext=(14, 8 + 12 * i),
                    fontsize=8, arrowprops=dict(arrowstyle="-", lw=0.5, color="0.4"))
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    ax.set_title("Pareto front: efficiency vs effectiveness")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def trajectory_plot(path, trajectories, targets, inlet, outlet, title="trajectories"):
    """Top (x-y) and side (distance-altitude) views of trajectories.

    Parameters
    ----------
    trajectories : dict of label -> TrajectoryResult
    targets : ndarray (n, 3)
    inlet, outlet : sequence of 3 floats
    """
    fig, (top, side) = plt.subplots(1, 2, figsize=(12, 5))
    for label, result in trajectories.items():
        t = np.linspace(0.0, result.flight_time, 400)
        p = result.sample(t)["position"]
        top.plot(p[:, 0], p[:, 1], lw=1.4, label=label)
        side.plot(t, p[:, 2], lw=1.4, label=label)
    targets = np.asarray(targets, dtype=float).reshape(-1, 3)
    top.scatter(targets[:, 0], targets[:, 1], marker="X", s=90, color="k", zorder=5,
                label="targets")
    for i, tgt in enumerate(targets):
        top.annotate(str(i + 1), tgt[:2], textcoords="offset points", xytext=(6, 4))
    top.scatter([inlet[0], outlet[0]], [inlet[1], outlet[1]], marker="^", s=70,
                color="tab:red", zorder=5, label="inlet / outlet")
    top.set_aspect("equal", adjustable="datalim")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.set_title(f"{title}: top view")
    side.set_xlabel("t [s]")
    side.set_ylabel("altitude z [m]")
    side.set_title(f"{title}: altitude")
    for ax in (top, side):
        ax.grid(alpha=0.3)
    top.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def planform_plot(path, designs):
    """Planforms (both halves) with their elevons.

    Parameters
    ----------
    designs : dict of label -> dict(taper, sweep_le, control_fraction, ...)
    """
    n = len(designs)
    fig, axes = plt.subplots(1, n, figsize=(3.2 * n, 3.4), squeeze=False)
    for ax, (label, d) in zip(axes[0], designs.items()):
        shapes = planform_outline(d["taper"], d["sweep_le"], d["control_fraction"])
        for sign in (1.0, -1.0):
            o, e = shapes["outline"], shapes["elevon"]
            ax.fill(sign * o[:, 1], -o[:, 0], color="0.85", ec="k", lw=1.0)
            ax.fill(sign * e[:, 1], -e[:, 0], color="tab:blue", alpha=0.6, lw=0.8)
        ax.set_aspect("equal")
        ax.set_title(f"{label}\ntaper {d['taper']:.2f}, sweep {d['sweep_le']:.1f} deg,\n"
                     f"twist {d['twist_tip']:.1f} deg, f_C {d['control_fraction']:.2f}",
                     fontsize=8)
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def hypervolume_plot(path, history):
    """Hypervolume of the evaluated feasible front after the DoE and every iteration."""
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(np.arange(len(history)), history, "-o", ms=3)
    ax.set_xlabel("iteration (0: DoE; last: validation)")
    ax.set_ylabel("hypervolume [N s^2]")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)

"""The report of a finished study: summary, the paper's Table I and the figures."""

import pathlib
import warnings

import numpy as np

from ..aero import NAMED_DESIGNS
from ..codesign import (
    PERFORMANCE,
    FlatModelWarning,
    analyze_aircraft,
    design_name,
    evaluate_design,
    sanity,
)
from ..drivers.ledger import LedgerError, read_ledger, write_checkpoint
from ..drivers.pareto import hypervolume, non_dominated
from ..flight.mission import load_mission
from .folder import (
    DESIGN_NAMES,
    FolderLock,
    StudyError,
    check_format,
    load_json,
    settings_path,
    spec_of,
    stored_mission,
)


def choose_designs(front):
    """The two extremes and the knee of a two-objective front (rows of F).

    The knee is the design closest to the utopia point in objectives normalized by
    the front's range.

    Returns
    -------
    dict
        ``'best J_energy'``, ``'best J_time'``, ``'knee'`` -> row index.
    """
    F = np.asarray(front, dtype=float)
    span = np.maximum(F.max(axis=0) - F.min(axis=0), 1e-12)
    Z = (F - F.min(axis=0)) / span
    return {"best J_energy": int(np.argmin(F[:, 0])), "best J_time": int(np.argmin(F[:, 1])),
            "knee": int(np.argmin(np.linalg.norm(Z, axis=1)))}


def report(out, figures=True):
    """Rebuild ``summary.json``, ``table1.md`` and the figures of a study from its records.

    The default design and the chosen designs are solved with the folder's own copy of
    the mission (``mission.yaml``), never the file the study was started with.

    Returns
    -------
    dict
        The summary.
    """
    out = pathlib.Path(out)
    settings = load_json(settings_path(out))
    if settings is None or load_json(out / "driver.json") is None:
        raise StudyError(f"{str(out)!r} holds no finished study (settings.json, driver.json)")
    check_format(out, settings)
    lock = FolderLock(out)
    lock.acquire()
    try:
        return write_report(out, figures)
    finally:
        lock.release()


def write_report(out, figures):
    """Write summary.json, table1.md and (``figures``) the figures of a finished study."""
    settings = load_json(settings_path(out))
    results = load_json(out / "driver.json")
    if settings is None or results is None:
        raise StudyError(f"{str(out)!r} holds no finished study (settings.json, driver.json)")
    mission = stored_mission(out, settings)
    spec = spec_of(out, settings)
    evals = results["evaluations"]
    feasible = [e for e in evals if e["success"] and all(g is not None and g <= 0
                                                         for g in e["G"])]
    F = np.array([e["F"] for e in feasible], dtype=float).reshape(-1, 2)
    front_idx = non_dominated(F) if len(F) else np.zeros(0, int)
    front = [feasible[i] for i in front_idx]
    front.sort(key=lambda e: e["F"][0])
    default = evaluate_design(NAMED_DESIGNS["default"], mission=mission, spec=spec)
    ref = np.asarray(results["ref_point"], dtype=float)
    pareto = [dict(zip(DESIGN_NAMES, e["x"]), J_energy=e["F"][0], J_time=e["F"][1],
                   index=e["index"]) for e in front]
    findings = list(default["findings"])
    alpha_max = load_mission(mission).limits.alpha_max
    for p in pareto:  # the flat model's level flight of every Pareto design (no solve)
        craft = analyze_aircraft({k: p[k] for k in DESIGN_NAMES}, mission=mission,
                                 **spec.aero.as_dict())
        p.update({name: craft[name][0] for name in PERFORMANCE if name in craft})
        for finding in sanity(p, alpha_max, f"Pareto design {p['index']} ({design_name(p)})"):
            warnings.warn(finding, FlatModelWarning, stacklevel=2)
            findings.append(finding)
    chosen = choose_designs([[p["J_energy"], p["J_time"]] for p in pareto]) if pareto else {}
    summary = {
        "default": {**{k: NAMED_DESIGNS["default"][k] for k in DESIGN_NAMES},
                    "J_energy": default["J_energy"], "J_time": default["J_time"],
                    "Cm_alpha": default["Cm_alpha"], "Cn_beta": default["Cn_beta"],
                    **{name: default[name] for name in PERFORMANCE}},
        "flat_model_findings": findings,
        "pareto": pareto,
        "chosen": {name: pareto[i] for name, i in chosen.items()},
        "n_evaluations": len(evals),
        "n_failed": sum(not e["success"] for e in evals),
        "n_infeasible": sum(e["success"] for e in evals) - len(feasible),
        "hypervolume": hypervolume(np.array([[p["J_energy"], p["J_time"]] for p in pareto]),
                                   ref) if pareto else 0.0,
        "ref_point": ref.tolist(),
        "seed": spec.driver.seed,
        **{k: v for k, v in spec.aero.as_dict().items() if k != "lattice"},
        "spec_sha256": spec.sha256(),
        "mission_sha256": (load_json(out / "mission.json") or {}).get("sha256"),
        "versions": load_json(out / "versions.json"),
        "wall_time_s": results["wall_time_s"],
        "case_files": results["case_files"],
        "dominates_default": [p["index"] for p in pareto
                              if p["J_energy"] < default["J_energy"]
                              and p["J_time"] < default["J_time"]],
    }
    write_checkpoint(out / "summary.json", summary)
    (out / "table1.md").write_text(table1(summary))
    if figures:
        _figures(out, summary, results, default, mission, spec)
    return summary


def table1(summary):
    """The paper's Table I for the default design and the chosen Pareto designs.

    With the flat model's lift-to-drag ratios beside the objectives (level flight at
    22 m/s, and the best), where the study reports them.
    """
    d = summary["default"]
    rows = [("default", d)] + list(summary["chosen"].items())
    lines = ["| design | taper | sweep_le [deg] | twist_tip [deg] | f_C | J1 = J_energy [N s] "
             "| J2 = J_time [s] | J1 vs default | J2 vs default | L/D at 22 m/s | best L/D |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for name, r in rows:
        dj1 = (r["J_energy"] / d["J_energy"] - 1) if d["J_energy"] == d["J_energy"] else np.nan
        dj2 = (r["J_time"] / d["J_time"] - 1) if d["J_time"] == d["J_time"] else np.nan
        ld = [f"{r[k]:.2f}" if k in r else "-" for k in ("LD_cruise", "LD_max")]
        lines.append(f"| {name} | {r['taper']:.3f} | {r['sweep_le']:.2f} | "
                     f"{r['twist_tip']:.2f} | {r['control_fraction']:.3f} | "
                     f"{r['J_energy']:.2f} | {r['J_time']:.3f} | {dj1:+.1%} | {dj2:+.1%} | "
                     f"{ld[0]} | {ld[1]} |")
    return "\n".join(lines) + "\n"


def _figures(out, summary, results, default, mission, spec):
    from .. import plots

    evals = [dict(phase=e["phase"], F=e["F"], success=e["success"],
                  feasible=e["success"] and all(g is not None and g <= 0 for g in e["G"]))
             for e in results["evaluations"]]
    front = np.array([[p["J_energy"], p["J_time"]] for p in summary["pareto"]]).reshape(-1, 2)
    predicted = np.array([[p["J_energy"], p["J_time"]] for p in results["predicted_front"]
                          ]).reshape(-1, 2)
    chosen = {name: (p["J_energy"], p["J_time"]) for name, p in summary["chosen"].items()}
    plots.pareto_plot(out / "pareto.png", evals, front, predicted,
                      (default["J_energy"], default["J_time"]), chosen)
    plots.hypervolume_plot(out / "hypervolume.png", results["hv_history"])
    designs = {"default": summary["default"], **summary["chosen"]}
    designs = {name: {**d, **_balance(d, spec)} for name, d in designs.items()}
    plots.planform_plot(out / "planforms.png", designs)
    flown = load_mission(mission)
    solved = {"default": default}
    optima = _ledger_optima(out, [p["index"] for p in summary["chosen"].values()])
    for name, p in summary["chosen"].items():
        # from the optima the run found for this design (a few iterations), if kept
        solved[name] = evaluate_design({k: p[k] for k in DESIGN_NAMES}, mission=mission,
                                       initial_guess=optima.get(p["index"]), spec=spec)
    by_objective = {}
    for objective in ("efficiency", "effectiveness"):
        trajectories = {name: r[f"{objective}_result"] for name, r in solved.items()
                        if r["success"]}
        by_objective[objective] = trajectories
        plots.trajectory_plot(out / f"trajectories_{objective}.png", trajectories,
                              [t.position for t in flown.targets], flown.inlet,
                              flown.outlet, title=f"{objective} optimum")
    plots.trajectories_figure(out / "trajectories.png", by_objective,
                              [t.position for t in flown.targets], flown.inlet, flown.outlet)


def _balance(design, spec):
    """The design's CG (the CG rule, DEFAULT_X_CG) and neutral point [m], from the lattice."""
    from ..aero import analyze_design
    from ..aero.designs import DEFAULT_X_CG

    x_cg = DEFAULT_X_CG
    lattice = {} if spec.aero.lattice is None else dict(
        num_chordwise=spec.aero.lattice[0], num_spanwise=spec.aero.lattice[1])
    aero = analyze_design(**{k: design[k] for k in DESIGN_NAMES}, x_cg=x_cg, **lattice)
    return {"x_cg": x_cg, "x_np": float(aero["x_np"])}


def _ledger_optima(out, indices):
    """The trajectory optima the ledger keeps for evaluations ``indices`` (warm starts).

    ``{index: {'efficiency': optimum, 'effectiveness': optimum}}``; a study run with
    cold starts keeps none (nor does a ledger that cannot be read: the designs are then
    solved from the cold start).
    """
    try:
        ledger = read_ledger(pathlib.Path(out) / "ledger.jsonl")
    except LedgerError:
        return {}
    found = {}
    for index in indices:
        carry = ledger.carry(index) or {}
        optima = {objective: carry[f"trajectories.{objective}.optimum"]
                  for objective in ("efficiency", "effectiveness")
                  if f"trajectories.{objective}.optimum" in carry}
        if optima:
            found[index] = optima
    return found

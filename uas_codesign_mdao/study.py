"""A co-design study on disk: run, resume and report (what ``uas-codesign run`` does).

The output folder holds:

* ``settings.json``: the study's settings (a resume reuses them);
* ``ledger.jsonl`` and ``ledger.checkpoint.json``: the driver's evaluation ledger;
* ``cases.sql`` (``cases_resume<N>.sql`` for resumed parts): OpenMDAO case databases
  (under MPI with several colours, OpenMDAO's parallel files ``cases.sql_<rank>`` and
  ``cases.sql_meta``);
* ``driver.json``: the driver's results (fronts, hypervolume history, timing);
* ``summary.json``, ``table1.md`` and the PNG figures, rebuilt by :func:`report`.

Under ``mpirun`` every process runs the same call; rank 0 alone checks and writes the
folder, and the others get its result (or its error).
"""

import json
import pathlib
import re
import sys
import time

import numpy as np

from .aero import NAMED_DESIGNS
from .codesign import DESIGN_UNITS, build_codesign_problem, evaluate_design
from .drivers.evaluators import root_first, world_comm
from .drivers.ledger import write_checkpoint
from .drivers.pareto import hypervolume, non_dominated
from .flight.mission import load_mission

DESIGN_NAMES = tuple(DESIGN_UNITS)
OBJECTIVES = ("J_energy", "J_time")


class StudyError(RuntimeError):
    """The output folder cannot be used (message says why)."""


def _settings_path(out):
    return pathlib.Path(out) / "settings.json"


def run(out, n_initial=39, max_infill=100, seed=0, coefficient_model="paper",
        calibration=None, mission=None, n_validate=5, batch_size=1, driver_options=None,
        trajectory_options=None, lattice=None, progress=True, figures=True, workers=1,
        procs_per_model=1):
    """Run a co-design study into folder ``out`` (created; must not hold a study).

    ``workers`` (local processes) and ``procs_per_model`` (MPI) say how designs are
    evaluated, not what is computed: they are not settings of the study, and a resume
    may use others. ``batch_size`` is a setting (it changes the designs proposed).
    """
    out = pathlib.Path(out)

    def prepare():
        if _settings_path(out).exists():
            raise StudyError(f"{str(out)!r} already holds a study: use 'resume' or another "
                             "--out")
        path = mission
        if path is not None:
            load_mission(path)  # a bad mission file fails here, before any work
            path = str(pathlib.Path(path).resolve())
        settings = dict(n_initial=n_initial, max_infill=max_infill, seed=seed,
                        coefficient_model=coefficient_model, calibration=calibration,
                        mission=path, n_validate=n_validate, batch_size=batch_size,
                        driver_options=driver_options or {},
                        trajectory_options=trajectory_options or {},
                        lattice=list(lattice) if lattice else None)
        out.mkdir(parents=True, exist_ok=True)
        write_checkpoint(_settings_path(out), settings)
        return settings

    settings = root_first(world_comm(), prepare)
    return _execute(out, settings, resume=False, progress=progress, figures=figures,
                    workers=workers, procs_per_model=procs_per_model)


def resume(out, progress=True, figures=True, workers=1, procs_per_model=1):
    """Continue a crashed or interrupted study in folder ``out``."""
    out = pathlib.Path(out)

    def read():
        try:
            settings = json.loads(_settings_path(out).read_text())
        except OSError:
            raise StudyError(f"{str(out)!r} holds no study (no settings.json)") from None
        except json.JSONDecodeError as exc:
            raise StudyError(f"{str(_settings_path(out))!r} is corrupt ({exc})") from None
        return settings, (out / "ledger.jsonl").exists()

    settings, started = root_first(world_comm(), read)
    # killed before the driver wrote its ledger: nothing was evaluated, start afresh
    return _execute(out, settings, resume=started, progress=progress, figures=figures,
                    workers=workers, procs_per_model=procs_per_model)


def _drop_unstarted_case_files(out):
    """Remove case files of processes killed while the recorder was being set up.

    SQLite creates the file before OpenMDAO writes its metadata table; a file without
    one holds no case (cases are recorded after it) and no CaseReader can open it.
    """
    import sqlite3

    for path in sorted(out.glob("cases*.sql*")):
        try:
            with sqlite3.connect(f"file:{path}?mode=ro", uri=True) as con:
                con.execute("SELECT count(*) FROM metadata").fetchone()
        except sqlite3.DatabaseError:
            path.unlink()


def _resume_part(out):
    parts = [int(m.group(1)) for p in out.glob("cases_resume*.sql*")
             if (m := re.match(r"cases_resume(\d+)\.sql", p.name))]
    return 1 + max(parts, default=0)


def _execute(out, settings, resume, progress, figures, workers, procs_per_model):
    comm = world_comm()
    ledger = out / "ledger.jsonl"
    options = dict(settings["driver_options"])
    options.update(n_initial=settings["n_initial"], max_infill=settings["max_infill"],
                   seed=settings["seed"], n_validate=settings["n_validate"],
                   batch_size=settings["batch_size"], workers=workers,
                   procs_per_model=procs_per_model)
    if resume:
        options["restart_from"] = str(ledger)

        def part():
            _drop_unstarted_case_files(out)
            return _resume_part(out)

        cases = out / f"cases_resume{root_first(comm, part)}.sql"
    else:
        options["ledger_file"] = str(ledger)
        cases = out / "cases.sql"
    bar = ProgressBar() if progress and (comm is None or comm.rank == 0) else None
    if bar is not None:
        options["callback"] = bar
    prob = build_codesign_problem(
        mission=settings["mission"], coefficient_model=settings["coefficient_model"],
        calibration=settings["calibration"], driver_options=options, recorder=str(cases),
        trajectory_options=settings["trajectory_options"] or None,
        lattice=tuple(settings["lattice"]) if settings["lattice"] else None)
    t0 = time.perf_counter()
    prob.run_driver()
    prob.cleanup()
    wall = time.perf_counter() - t0
    if bar is not None:
        bar.close()
    return root_first(comm, lambda: _finish(out, prob.driver, wall, resume, figures))


def _finish(out, driver, wall, resume, figures):
    previous = _load_json(out / "driver.json") or {}
    results = {
        "wall_time_s": wall + (previous.get("wall_time_s", 0.0) if resume else 0.0),
        "ref_point": driver.ref_point,
        "hv_history": driver.hv_history,
        "timing": driver.timing,
        "predicted_front": _front_dict(driver.predicted_front),
        "validated_index": driver.validated_front["index"],
        "evaluations": [dict(index=e["index"], phase=e["phase"],
                             x=driver._to_physical(e["x"]), F=e["F"], G=e["G"],
                             success=e["success"], msg=e["msg"]) for e in driver.evaluations],
        "case_files": sorted(p.name for p in out.glob("cases*.sql*")),
    }
    write_checkpoint(out / "driver.json", results)
    return report(out, figures=figures)


def _load_json(path):
    try:
        return json.loads(pathlib.Path(path).read_text())
    except (OSError, json.JSONDecodeError):
        return None


def _front_dict(front):
    X, F = front.get("X", {}), front.get("F", {})
    if not X:
        return []
    n = len(next(iter(X.values())))
    return [{**{k: float(np.ravel(v[i])[0]) for k, v in X.items()},
             **{k: float(np.ravel(v[i])[0]) for k, v in F.items()}} for i in range(n)]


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

    Returns
    -------
    dict
        The summary.
    """
    out = pathlib.Path(out)
    settings = _load_json(_settings_path(out))
    results = _load_json(out / "driver.json")
    if settings is None or results is None:
        raise StudyError(f"{str(out)!r} holds no finished study (settings.json, driver.json)")
    evals = results["evaluations"]
    feasible = [e for e in evals if e["success"] and all(g is not None and g <= 0
                                                         for g in e["G"])]
    F = np.array([e["F"] for e in feasible], dtype=float).reshape(-1, 2)
    front_idx = non_dominated(F) if len(F) else np.zeros(0, int)
    front = [feasible[i] for i in front_idx]
    front.sort(key=lambda e: e["F"][0])
    kwargs = dict(mission=settings["mission"], coefficient_model=settings["coefficient_model"],
                  calibration=settings["calibration"],
                  trajectory_options=settings["trajectory_options"] or None,
                  lattice=tuple(settings["lattice"]) if settings["lattice"] else None)
    default = evaluate_design(NAMED_DESIGNS["default"], **kwargs)
    ref = np.asarray(results["ref_point"], dtype=float)
    pareto = [dict(zip(DESIGN_NAMES, e["x"]), J_energy=e["F"][0], J_time=e["F"][1],
                   index=e["index"]) for e in front]
    chosen = choose_designs([[p["J_energy"], p["J_time"]] for p in pareto]) if pareto else {}
    summary = {
        "default": {**{k: NAMED_DESIGNS["default"][k] for k in DESIGN_NAMES},
                    "J_energy": default["J_energy"], "J_time": default["J_time"],
                    "Cm_alpha": default["Cm_alpha"], "Cn_beta": default["Cn_beta"]},
        "pareto": pareto,
        "chosen": {name: pareto[i] for name, i in chosen.items()},
        "n_evaluations": len(evals),
        "n_failed": sum(not e["success"] for e in evals),
        "n_infeasible": sum(e["success"] for e in evals) - len(feasible),
        "hypervolume": hypervolume(np.array([[p["J_energy"], p["J_time"]] for p in pareto]),
                                   ref) if pareto else 0.0,
        "ref_point": ref.tolist(),
        "seed": settings["seed"],
        "coefficient_model": settings["coefficient_model"],
        "wall_time_s": results["wall_time_s"],
        "case_files": results["case_files"],
        "dominates_default": [p["index"] for p in pareto
                              if p["J_energy"] < default["J_energy"]
                              and p["J_time"] < default["J_time"]],
    }
    write_checkpoint(out / "summary.json", summary)
    (out / "table1.md").write_text(table1(summary))
    if figures:
        _figures(out, summary, results, default, kwargs)
    return summary


def table1(summary):
    """The paper's Table I for the default design and the chosen Pareto designs."""
    d = summary["default"]
    rows = [("default", d)] + list(summary["chosen"].items())
    lines = ["| design | taper | sweep_le [deg] | twist_tip [deg] | f_C | J1 = J_energy [N s] "
             "| J2 = J_time [s] | J1 vs default | J2 vs default |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for name, r in rows:
        dj1 = (r["J_energy"] / d["J_energy"] - 1) if d["J_energy"] == d["J_energy"] else np.nan
        dj2 = (r["J_time"] / d["J_time"] - 1) if d["J_time"] == d["J_time"] else np.nan
        lines.append(f"| {name} | {r['taper']:.3f} | {r['sweep_le']:.2f} | "
                     f"{r['twist_tip']:.2f} | {r['control_fraction']:.3f} | "
                     f"{r['J_energy']:.2f} | {r['J_time']:.3f} | {dj1:+.1%} | {dj2:+.1%} |")
    return "\n".join(lines) + "\n"


def _figures(out, summary, results, default, kwargs):
    from . import plots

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
    plots.planform_plot(out / "planforms.png", designs)
    mission = load_mission(kwargs["mission"])
    solved = {"default": default}
    for name, p in summary["chosen"].items():
        solved[name] = evaluate_design({k: p[k] for k in DESIGN_NAMES}, **kwargs)
    for objective in ("efficiency", "effectiveness"):
        trajectories = {name: r[f"{objective}_result"] for name, r in solved.items()
                        if r["success"]}
        plots.trajectory_plot(out / f"trajectories_{objective}.png", trajectories,
                              [t.position for t in mission.targets], mission.inlet,
                              mission.outlet, title=f"{objective} optimum")


class ProgressBar:
    """One-line progress display for the driver's callback (stderr)."""

    def __init__(self, stream=None, width=30):
        self.stream = stream or sys.stderr
        self.width = width
        self.t0 = time.perf_counter()
        self.fresh = 0

    def __call__(self, driver, entry):
        """Redraw the line after one evaluation."""
        done = len(driver.evaluations)
        total = max(driver.budget, done)
        if not entry.get("resumed"):
            self.fresh += 1
        elapsed = time.perf_counter() - self.t0
        rate = elapsed / self.fresh if self.fresh else 0.0
        eta = rate * (total - done)
        filled = int(self.width * done / total)
        _, F, G, ok = driver._arrays()
        feas = driver._feasible(G, ok)
        best = (f"best J_energy {np.nanmin(F[feas, 0]):.1f} N s, J_time "
                f"{np.nanmin(F[feas, 1]):.2f} s" if np.any(feas) else "no feasible design yet")
        hv = f"HV {driver.hv_history[-1]:.4g}  " if driver.hv_history else ""
        failed = int(np.sum(~ok))
        self.stream.write(f"\r[{'#' * filled}{'.' * (self.width - filled)}] {done}/{total} "
                          f"ETA {int(eta // 60)}m{int(eta % 60):02d}s  {hv}{best}"
                          f"  failed {failed}   ")
        self.stream.flush()

    def close(self):
        """End the progress line."""
        self.stream.write("\n")
        self.stream.flush()

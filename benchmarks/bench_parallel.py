"""Benchmark: parallel evaluation and batch infill.

Part 1, wall time of a fixed co-design budget (the paper's problem and mission, seed 0,
``--initial`` DoE designs + ``--infill`` infills in batches of ``--batch`` (4) +
``--validate`` validations; the same designs in every variant, checked):

* ``workers=1``: the batch's designs one after the other (the baseline);
* ``workers=2``: a local pool of two forked processes;
* ``mpirun -n 2``: two MPI colours (procs_per_model=1);
* ``mpirun -n 2 --procs-per-model 2``: one model on two ranks (batch 1: other
  designs); the co-design's warm-up chains a design's two trajectory solves (the
  efficiency solve starts from the effectiveness optimum, by a connection), so both
  ranks run both and this measures what a model split costs, not a speed-up.

and, as the machine's ceiling at the start of each round, four fixed designs evaluated
by the model alone in one process, then in a pool of two (no driver: what two cores
give this workload at that moment).

Part 2, hypervolume per evaluation for batch sizes q = 1, 2, 4 at equal evaluations
(11 d - 5 + ``--hv-infill``) on ZDT1, Branin-Currin and DTLZ2, ``--seeds`` seeds: the
median ratio to the true front's hypervolume, and q's loss against q = 1, with the
co-design's kernel and acquisition seeding (``codesign.PAPER_DRIVER_OPTIONS``).

Targets: speed-up >= 1.7x with 2 workers on 2 cores; q = 2 and 4 lose at most 2 %
hypervolume at equal evaluations.

The host of this VM steals up to half of the cores' time when it is busy (``steal``,
from /proc/stat, is printed per run) and its speed varies by 1.7x between runs minutes
apart even without steal (measured): the speed-up variants run in ``--repeat``
interleaved rounds, each variant compared with the same round's workers=1 run, and
the median of the rounds' ratios is the speed-up.

The figures go to the screen and to ``benchmarks/results/parallel_codesign.json`` and
``parallel_batches.json`` (``--json none``: not written), which docs/parallel.md renders.

Run: ``python3 benchmarks/bench_parallel.py [--initial 12] [--infill 12] [--batch 4] [--seeds 3]
[--repeat 3] [--skip-hv] [--skip-codesign] [--json none]``
"""

import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
from _common import write_record

from uas_codesign_mdao.drivers.problems import PROBLEMS, true_hypervolume

RESULTS = pathlib.Path(__file__).parent / "results"

ENV = {**os.environ, "OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
       "OMPI_MCA_rmaps_base_oversubscribe": "1"}


def codesign_child(out, initial, infill, validate, workers, procs_per_model, batch):
    """One co-design run (also under mpirun); rank 0 writes its timing to out/result.json."""
    from openmdao.utils.mpi import MPI

    from uas_codesign_mdao.codesign import build_codesign_problem

    options = dict(n_initial=initial, max_infill=infill, n_validate=validate, seed=0,
                   batch_size=batch, workers=workers, procs_per_model=procs_per_model,
                   ledger_file=f"{out}/ledger.jsonl")
    t0 = time.perf_counter()
    prob = build_codesign_problem(driver_options=options, recorder=f"{out}/cases.sql")
    setup = time.perf_counter() - t0
    t0 = time.perf_counter()
    prob.run_driver()
    wall = time.perf_counter() - t0
    prob.cleanup()
    if MPI is None or MPI.COMM_WORLD.rank == 0:
        d = prob.driver
        result = dict(wall=wall, setup=setup, doe=d.timing[0]["evaluation"],
                      fit=sum(t["fit"] for t in d.timing),
                      acquisition=sum(t["acquisition"] for t in d.timing),
                      evaluation=sum(t["evaluation"] for t in d.timing),
                      x=[np.asarray(e["x"]).tolist() for e in d.evaluations],
                      failed=sum(not e["success"] for e in d.evaluations))
        pathlib.Path(out, "result.json").write_text(json.dumps(result))


def machine_ceiling():
    """Four designs through the bare model: one process, then two forked ones."""
    import multiprocessing as mp

    from threadpoolctl import threadpool_limits

    from uas_codesign_mdao.codesign import build_codesign_problem, set_design

    prob = build_codesign_problem()
    designs = [dict(taper=t, sweep_le=s, twist_tip=w, control_fraction=c) for t, s, w, c in
               [(0.3, 30, 0, 0.5), (0.5, 20, -2, 0.6), (0.7, 40, 2, 0.4), (0.2, 10, -4, 0.8)]]

    def evaluate(design):
        set_design(prob, design)
        prob.run_model()

    global _EVALUATE
    _EVALUATE = evaluate
    with threadpool_limits(1):
        # lazy set-up outside the timing, on a design not timed (a design evaluated
        # twice is a cache hit); the workers are forked after it, before the serial
        # loop, so each starts from the same warm state as the serial loop
        evaluate(dict(taper=0.4, sweep_le=25, twist_tip=-1, control_fraction=0.55))
        with mp.get_context("fork").Pool(2) as pool:
            t0 = time.perf_counter()
            for d in designs:
                evaluate(d)
            serial = time.perf_counter() - t0
            t0 = time.perf_counter()
            pool.map(_call, designs, chunksize=1)
            parallel = time.perf_counter() - t0
    return serial, parallel


_EVALUATE = None


def _call(design):
    _EVALUATE(design)


def cpu_times():
    """This VM's CPU jiffies (all cores): (steal, total); steal is time the host gave away."""
    try:
        fields = [int(v) for v in pathlib.Path("/proc/stat").read_text().split()[1:9]]
    except OSError:
        return 0, 1
    return fields[7], sum(fields)


def steal_since(start):
    """Share of the cores' time stolen by the host since ``start`` (``cpu_times()``)."""
    steal, total = cpu_times()
    return (steal - start[0]) / max(total - start[1], 1)


def run_codesign(args, label, workers=1, mpi=0, procs_per_model=1, batch=None):
    batch = args.batch if batch is None else batch
    out = tempfile.mkdtemp(prefix="bench_parallel_")
    cmd = [sys.executable, __file__, "--child", out, "--initial", str(args.initial),
           "--infill", str(args.infill), "--validate", str(args.validate),
           "--workers", str(workers), "--procs-per-model", str(procs_per_model),
           "--batch", str(batch)]
    if mpi:
        cmd = [shutil.which("mpirun"), "-n", str(mpi)] + cmd
    t0, cpu0 = time.perf_counter(), cpu_times()
    subprocess.run(cmd, check=True, env=ENV, stdout=subprocess.DEVNULL)
    total = time.perf_counter() - t0
    result = json.loads(pathlib.Path(out, "result.json").read_text())
    result.update(label=label, total=total, steal=steal_since(cpu0))
    shutil.rmtree(out, ignore_errors=True)
    return result


def part_codesign(args):
    n = args.initial + args.infill + args.validate
    print(f"co-design, paper model, seed 0: {args.initial} DoE + {args.infill} infill "
          f"(batches of {args.batch}) + {args.validate} validation = {n} designs")
    variants = [("workers=1 (baseline)", {}), ("workers=2", dict(workers=2)),
                ("mpirun -n 2", dict(mpi=2))]
    # the host steals up to half of the cores' time when it is busy, and its speed
    # varies between runs minutes apart (measured): every variant runs once per round,
    # rounds interleaved, and is compared with its own round's workers=1 run
    repeats = {label: [] for label, _ in variants}
    ceilings = []
    for k in range(args.repeat):
        cpu0 = cpu_times()
        serial, parallel = machine_ceiling()
        ceilings.append(dict(serial=serial, parallel=parallel, ratio=serial / parallel,
                             steal=steal_since(cpu0)))
        print(f"round {k + 1}, machine ceiling: 4 designs through the bare model, 1 process "
              f"{serial:.1f} s, 2 processes {parallel:.1f} s: {serial / parallel:.2f}x (host "
              f"stole {steal_since(cpu0):.0%} of the cores' time)", flush=True)
        for label, kwargs in variants:
            repeats[label].append(run_codesign(args, label, **kwargs))
    runs = [min(repeats[label], key=lambda r: r["wall"]) for label, _ in variants]
    for r in runs:
        r["median"] = float(np.median([x["wall"] for x in repeats[r["label"]]]))
    runs += [run_codesign(args, "mpirun -n 2, procs_per_model=2 (q=1)", mpi=2,
                          procs_per_model=2, batch=1),
             run_codesign(args, "workers=1, q=1 (for the line above)", batch=1)]
    runs[3]["median"] = runs[3]["wall"]
    runs[4]["median"] = runs[4]["wall"]
    base = runs[0]
    print(f"{args.repeat} interleaved rounds of the first three variants; per round, wall s "
          "and speed-up against the same round's workers=1 run:")
    for k in range(args.repeat):
        w1 = repeats[variants[0][0]][k]
        cells = [f"{label} {repeats[label][k]['wall']:.1f} s "
                 f"({w1['wall'] / repeats[label][k]['wall']:.2f}x, steal "
                 f"{repeats[label][k]['steal']:.0%})" for label, _ in variants]
        print(f"  round {k + 1}: " + ", ".join(cells))
    rounds = [dict(ceiling=ceilings[k], **{
        label: dict(wall=repeats[label][k]["wall"], steal=repeats[label][k]["steal"],
                    speedup=repeats[variants[0][0]][k]["wall"] / repeats[label][k]["wall"])
        for label, _ in variants}) for k in range(args.repeat)]
    print("speed-up: median of the rounds' ratios; driver s: fastest run (median run)")
    print(f"{'variant':<40} {'driver s':>15} {'speed-up':>9} {'DoE s':>7} {'DoE x':>6} "
          f"{'eval s':>7} {'fit+acq s':>9} {'failed':>6} {'steal':>6} same designs")
    for r in runs:
        if r["label"] in repeats:
            ratio = float(np.median([a["wall"] / b["wall"] for a, b in
                                     zip(repeats[variants[0][0]], repeats[r["label"]])]))
            ref = base
        else:
            ref = runs[4]
            ratio = ref["wall"] / r["wall"]
        same = r["x"] == ref["x"] and all(x["x"] == ref["x"] for x in repeats.get(r["label"], []))
        wall = f"{r['wall']:.1f} ({r['median']:.1f})"
        print(f"{r['label']:<40} {wall:>15} {ratio:8.2f}x "
              f"{r['doe']:7.1f} {ref['doe'] / r['doe']:5.2f}x {r['evaluation']:7.1f} "
              f"{r['fit'] + r['acquisition']:9.1f} {r['failed']:6d} {r['steal']:6.0%} {same}")
        r.update(speedup=ratio, same_designs=same, fit_acquisition=r["fit"] + r["acquisition"])
    print("(speed-up of the procs_per_model=2 line against the q=1 serial line, one run each; "
          "steal: share of the cores' time the host gave to other machines during the run, "
          "/proc/stat)")
    for r in runs:
        r.pop("x", None)
    return dict(rounds=rounds, runs=runs)


def hv_run(name, q, seed, infill):
    from uas_codesign_mdao.codesign import PAPER_DRIVER_OPTIONS
    from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
    from uas_codesign_mdao.drivers.pareto import hypervolume
    from uas_codesign_mdao.drivers.problems import build_problem

    dim, ref, _ = PROBLEMS[name]
    with tempfile.TemporaryDirectory() as tmp:
        # the co-design's kernel and seeding: this measures its batches' cost
        driver = MultiObjectiveBayesianDriver(max_infill=infill, batch_size=q, seed=seed,
                                              ref_point=ref, n_validate=0,
                                              ledger_file=f"{tmp}/l.jsonl",
                                              **PAPER_DRIVER_OPTIONS)
        prob, _ = build_problem(name, driver)
        prob.run_driver()
    F = np.column_stack([driver.pareto["F"][k] for k in driver.pareto["F"]])
    return hypervolume(F, ref) / true_hypervolume(name)


def part_hv(args):
    print(f"\nhypervolume / true front's at equal evaluations (11 d - 5 + {args.hv_infill}), "
          f"{args.seeds} seeds, median (min-max)")
    print(f"{'problem':<14} {'q=1':>22} {'q=2':>22} {'q=4':>22}  loss q=2, q=4")
    rows = []
    for name in ("zdt1", "branin_currin", "dtlz2"):
        cells, medians, stats = [], {}, {}
        for q in (1, 2, 4):
            r = [hv_run(name, q, seed, args.hv_infill) for seed in range(args.seeds)]
            medians[q] = np.median(r)
            stats[q] = dict(median=float(medians[q]), min=float(min(r)), max=float(max(r)),
                            seeds=[float(v) for v in r])
            cells.append(f"{np.median(r):.4f} ({min(r):.4f}-{max(r):.4f})")
        loss = [1 - medians[q] / medians[1] for q in (2, 4)]
        print(f"{name:<14} {cells[0]:>22} {cells[1]:>22} {cells[2]:>22}  "
              f"{loss[0]:+.2%}, {loss[1]:+.2%}", flush=True)
        rows.append(dict(problem=name, **{f"q{q}": stats[q] for q in (1, 2, 4)},
                         loss_q2=loss[0], loss_q4=loss[1]))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--initial", type=int, default=12)
    parser.add_argument("--infill", type=int, default=12)
    parser.add_argument("--validate", type=int, default=2)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--repeat", type=int, default=3,
                        help="interleaved runs of each speed-up variant (fastest counts)")
    parser.add_argument("--hv-infill", type=int, default=40)
    parser.add_argument("--skip-hv", action="store_true")
    parser.add_argument("--skip-codesign", action="store_true")
    parser.add_argument("--json", default="results", choices=("results", "none"),
                        help="write the records to benchmarks/results/parallel_*.json "
                             "(default) or not ('none')")
    parser.add_argument("--child", default=None, help=argparse.SUPPRESS)
    parser.add_argument("--workers", type=int, default=1, help=argparse.SUPPRESS)
    parser.add_argument("--procs-per-model", type=int, default=1, help=argparse.SUPPRESS)
    parser.add_argument("--batch", type=int, default=4,
                        help="batch size of the co-design runs (default 4)")
    args = parser.parse_args()
    if args.child:
        codesign_child(args.child, args.initial, args.infill, args.validate, args.workers,
                       args.procs_per_model, args.batch)
        return
    settings = dict(initial=args.initial, infill=args.infill, validate=args.validate,
                    batch=args.batch, repeat=args.repeat)
    if not args.skip_codesign:
        out = part_codesign(args)
        write_record(None if args.json == "none" else RESULTS / "parallel_codesign.json",
                     "bench_parallel", settings, out["runs"], rounds=out["rounds"])
    if not args.skip_hv:
        rows = part_hv(args)
        write_record(None if args.json == "none" else RESULTS / "parallel_batches.json",
                     "bench_parallel", dict(seeds=args.seeds, hv_infill=args.hv_infill,
                                            driver_options="PAPER_DRIVER_OPTIONS"), rows)


if __name__ == "__main__":
    main()

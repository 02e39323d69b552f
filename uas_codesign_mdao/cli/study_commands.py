"""``uas-codesign run``, ``resume`` and ``report``: studies (:mod:`uas_codesign_mdao.study`)."""

from .arguments import check_solver_flags, spec_of_args

#: what a run writes into its folder (the figures unless --no-figures)
RUN_FILES = ("summary.json", "table1.md", "cases*.sql", "ledger.jsonl",
              "the study's own copy of its mission (mission.yaml, mission.json)",
              "versions.json")


FIGURES = ("pareto.png", "trajectories.png", "trajectories_*.png", "planforms.png",
           "hypervolume.png")


def study_summary(summary, out, written):
    """Print a study's summary, its Table I and what was written (rank 0 under MPI)."""
    from ..drivers.evaluators import world_comm

    comm = world_comm()
    if comm is not None and comm.rank != 0:
        return  # under mpirun: rank 0 speaks
    d = summary["default"]
    print(f"\n{summary['n_evaluations']} evaluations ({summary['n_failed']} failed, "
          f"{summary['n_infeasible']} unstable), {summary['wall_time_s'] / 60:.1f} min; "
          f"hypervolume {summary['hypervolume']:.6g} at reference {summary['ref_point']}")
    print(f"{len(summary['pareto'])} Pareto designs, {len(summary['dominates_default'])} "
          f"better than the default design in both objectives\n")
    with open(f"{out}/table1.md") as fh:
        print(fh.read())
    print(f"default design: J_energy {d['J_energy']:.2f} N s, J_time {d['J_time']:.3f} s")
    if "LD_max" in d:
        print(f"  its flat model in level flight: L/D {d['LD_cruise']:.2f} at 22 m/s (alpha "
              f"{d['alpha_trim']:.2f} deg, thrust {d['thrust_cruise']:.2f} N), best "
              f"{d['LD_max']:.2f} at {d['speed_LD_max']:.1f} m/s")
    print(f"written to {out}: {', '.join(written)}")


def files_written(args, files):
    """``files`` and, unless --no-figures, the figures."""
    return list(files) + ([] if args.no_figures else list(FIGURES))


def cmd_run(args):
    """Run the nested multi-objective co-design into --out.

    The MOBO driver over the aero chain and both trajectory optimizations; a progress
    bar, then a summary table.
    """
    from ..study import run

    check_solver_flags(args)
    summary = run(args.out, spec_of_args(args), mission=args.mission,
                  progress=not args.quiet, figures=not args.no_figures)
    study_summary(summary, args.out, files_written(args, RUN_FILES))
    return 0


def cmd_resume(args):
    """Continue a crashed or interrupted run from its ledger.

    No finished evaluation is repeated; the design in flight is evaluated again.
    """
    from ..study import resume

    summary = resume(args.dir, progress=not args.quiet, figures=not args.no_figures,
                     workers=args.workers, procs_per_model=args.procs_per_model)
    if summary.get("already_complete"):
        print(f"the study in {args.dir} is complete ({summary['n_evaluations']} evaluations, "
              f"{len(summary['pareto'])} Pareto designs): nothing to resume, nothing "
              f"changed; 'uas-codesign report {args.dir}' rebuilds its tables and figures")
        return 0
    study_summary(summary, args.dir, files_written(args, RUN_FILES))
    return 0


def cmd_report(args):
    """Rebuild summary.json, table1.md and the figures of a run from its records."""
    from ..study import report

    summary = report(args.dir, figures=not args.no_figures)
    study_summary(summary, args.dir, files_written(args, ("summary.json", "table1.md")))
    return 0

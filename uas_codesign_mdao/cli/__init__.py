"""The ``uas-codesign`` command line.

Sub-commands
------------
run         the nested multi-objective co-design (paper section IV) into a folder
resume      continue a crashed or interrupted run
report      rebuild summary, Table I and figures of a run from its records
designs     analyse the paper's four named designs and print a table (optionally
            side by side with real AVL)
aero        analyse one design: aerodynamics, stability and flat-model coefficients
trajectory  optimize one design's trajectories, write them (CSV, JSON) and plot them
sequential  the paper's Fig. 1 baseline: airframe for maximum L/D, then trajectories
check-mission
            a mission file's pre-check and one default-design solve of each objective
xdsm        write the XDSM diagrams of both architectures
"""

import argparse
import sys
import warnings

# light imports only (the parser's bounds and defaults): the numerical stack, OpenMDAO
# and CasADi load when a command runs, so '--help' answers at once
from ..execution import usable_cores
from ..spec import DriverSpec, ExecutionSpec, SpecError
from .aero_commands import cmd_aero, cmd_designs
from .arguments import (
    aircraft_model_args,
    design_args,
    lattice_args,
    solver_args,
    spec_args,
    spec_of_args,
    trajectory_args,
    trajectory_options_of_args,
)
from .baseline_commands import cmd_sequential, cmd_xdsm
from .flight_commands import cmd_check_mission, cmd_trajectory
from .study_commands import cmd_report, cmd_resume, cmd_run

__all__ = ["COMMANDS", "build_parser", "main", "spec_of_args", "trajectory_options_of_args"]


def _designs_flags(p):
    lattice_args(p)
    p.add_argument("--compare-avl", action="store_true",
                   help="also run real AVL (needs the 'avl' extra: optvl)")
    aircraft_model_args(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of tables")


def _aero_flags(p):
    design_args(p)
    lattice_args(p)
    p.add_argument("--x-cg", type=float, default=0.13,
                   help="centre of gravity aft of the root leading edge [m] (default 0.13)")
    p.add_argument("--backend", choices=("builtin", "avl"), default="builtin",
                   help="our vortex lattice (default) or real AVL through optvl")
    aircraft_model_args(p)
    p.add_argument("--json", action="store_true", help="print JSON")


def _study_flags(p):
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    spec_args(p, ExecutionSpec, {"workers": f" (every usable core: {usable_cores()} here)"})


def _mission_flags(p):
    aircraft_model_args(p)
    p.add_argument("--mission", default=None,
                   help="mission YAML file (default: the paper's survey)")


def _run_flags(p):
    spec_args(p, DriverSpec)
    p.add_argument("--out", default="codesign_run", help="output folder (default codesign_run)")
    _mission_flags(p)
    solver_args(p)
    _study_flags(p)


def _resume_flags(p):
    p.add_argument("dir", help="the run's output folder")
    _study_flags(p)


def _report_flags(p):
    p.add_argument("dir", help="the run's output folder")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")


def _trajectory_flags(p):
    design_args(p)
    p.add_argument("--coefficients", default=None, metavar="FILE",
                   help="fly your own aircraft: a JSON object of flat-model coefficients by "
                        "name (kL, kD, k_l, k_m, k_n; alpha_0 [deg], kDi, suction optional), "
                        "or 'uas-codesign aero --json' output; then the design and aircraft "
                        "model flags are not used")
    _mission_flags(p)
    trajectory_args(p)


def _check_mission_flags(p):
    p.add_argument("mission_file", help="mission YAML file")
    aircraft_model_args(p)
    solver_args(p)


def _sequential_flags(p):
    _mission_flags(p)
    p.add_argument("--out", default=None,
                   help="also write sequential.json and the trajectories' CSV and JSON "
                        "files into this folder (default: print only)")


def _xdsm_flags(p):
    p.add_argument("--out", default="xdsm", help="output folder (default xdsm)")
    p.add_argument("--no-pdf", action="store_true", help="only the .tex files")


#: the commands: name -> (what runs it, one-line help, its flags)
COMMANDS = {
    "designs": (cmd_designs, "analyse the paper's four named designs (table)", _designs_flags),
    "aero": (cmd_aero, "analyse one design", _aero_flags),
    "run": (cmd_run, "run the multi-objective co-design", _run_flags),
    "resume": (cmd_resume, "continue a crashed run", _resume_flags),
    "report": (cmd_report, "rebuild a run's tables and figures", _report_flags),
    "trajectory": (cmd_trajectory, "optimize, write (CSV, JSON) and plot one design's "
                                   "trajectories", _trajectory_flags),
    "check-mission": (cmd_check_mission, "pre-check a mission file and solve it once per "
                                         "objective", _check_mission_flags),
    "sequential": (cmd_sequential, "the sequential baseline (paper Fig. 1)", _sequential_flags),
    "xdsm": (cmd_xdsm, "write the XDSM diagrams", _xdsm_flags),
}


def build_parser():
    """The argument parser of ``uas-codesign`` (one sub-parser per :data:`COMMANDS` entry)."""
    parser = argparse.ArgumentParser(
        prog="uas-codesign",
        description=("Multi-objective co-design of a tailless blended-wing-body UAS "
                     "(Wauters, Lefebvre, Crevecoeur): airframe and trajectory optimized "
                     "together."),
        epilog=("The main job: 'uas-codesign run' (the paper's budget, 2-3 min on two "
                "cores) or 'uas-codesign run --initial 8 --infill 4' (half a minute); then "
                "look in "
                "codesign_run/ (summary.json, table1.md, *.png). 'uas-codesign COMMAND "
                "--help' for a command's options."))
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (command, text, flags) in COMMANDS.items():
        p = sub.add_parser(name, help=text, description=command.__doc__)
        flags(p)
        p.set_defaults(func=command)
    return parser


def main(argv=None):
    """Entry point of the ``uas-codesign`` console script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    from ..drivers.core import AllDesignsFailedError
    from ..drivers.ledger import LedgerError
    from ..flight.mission import MissionError
    from ..study import FlatModelWarning, StudyError, StudyWarning

    show = warnings.showwarning

    def one_line(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, (StudyWarning, FlatModelWarning)):
            print(f"uas-codesign {args.command}: warning: {message}", file=sys.stderr)
        else:
            show(message, category, filename, lineno, file, line)

    warnings.showwarning = one_line
    try:
        return args.func(args)
    except SpecError as exc:  # a setting: the flag that sets it, and why
        print(f"uas-codesign {args.command}: error: {exc.for_command_line()}", file=sys.stderr)
        return 2
    except (ValueError, ImportError, NotImplementedError, StudyError, MissionError,
            LedgerError, AllDesignsFailedError) as exc:
        # bad input: one clear line, no traceback
        print(f"uas-codesign {args.command}: error: {exc}", file=sys.stderr)
        return 2
    finally:
        warnings.showwarning = show

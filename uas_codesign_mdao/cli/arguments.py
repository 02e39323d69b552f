"""The command line's shared flags, their checks, and what they declare.

Flags are generated from the declarations they set (:mod:`uas_codesign_mdao.spec` and
the trajectory settings), and read back into them: :func:`spec_of_args` is the
co-design a ``run`` declares, :func:`trajectory_options_of_args` one objective's
trajectory options, :func:`aircraft_of_args` the aero chain's values (one path for every
command that prints them).
"""

import numpy as np

from ..aero.designs import NAMED_DESIGNS
from ..aero.geometry import DESIGN_BOUNDS
from ..flight.settings import bounds
from ..spec import (
    LATTICE_RANGE,
    SOLVER_FLAGS,
    AeroSpec,
    CodesignSpec,
    DriverSpec,
    ExecutionSpec,
    TrajectorySpec,
    codesign_defaults,
    flag_fields,
    trajectory_settings,
)


def design_args(parser):
    """The four design-variable flags (bounds and the default design's values)."""
    for name, (low, high) in DESIGN_BOUNDS.items():
        unit = " [deg]" if name in ("sweep_le", "twist_tip") else " [-]"
        default = NAMED_DESIGNS["default"][name]
        parser.add_argument(f"--{name.replace('_', '-')}", dest=name, type=float,
                            default=default,
                            help=f"{name}{unit}, in [{low}, {high}] (default {default})")


def lattice_args(parser, chordwise=12, spanwise=40):
    """The vortex lattice's density and twist-law flags."""
    parser.add_argument("--chordwise", type=int, default=chordwise,
                        help=f"chordwise vortices per strip (default {chordwise})")
    parser.add_argument("--spanwise", type=int, default=spanwise,
                        help=f"strips per semispan (default {spanwise})")
    parser.add_argument("--twist-law", choices=("avl", "linear"), default="avl",
                        help="tip-twist lofting: AVL's (default) or linear in angle")


def spec_args(p, part, extra_help=None):
    """The command-line flags of a specification part, from its declarations."""
    for f in flag_fields(part):
        meta = f.metadata
        text = meta["help"] + (extra_help or {}).get(f.name, "")
        if meta["negate"]:  # a switch that turns the (boolean) setting off
            p.add_argument(meta["flag"], dest=f.name, action="store_false", help=text)
            continue
        kind = meta["kind"] or (int if isinstance(f.default, int) else str)
        p.add_argument(meta["flag"], dest=f.name, type=kind, choices=meta["choices"],
                       default=f.default, help=text)


def part_of_args(part, args):
    """A specification part's settings from the flags that were declared for it."""
    return {f.name: getattr(args, f.name) for f in flag_fields(part) if hasattr(args, f.name)}


def aero_spec(args):
    """The aircraft model of the flags (:class:`~uas_codesign_mdao.spec.AeroSpec`).

    The lattice flags (``--chordwise``, ``--spanwise``) are checked here, naming the flag;
    the other settings by the specification.
    """
    lattice = None
    if getattr(args, "chordwise", None) is not None:
        for flag, (low, high) in zip(("chordwise", "spanwise"), LATTICE_RANGE):
            value = getattr(args, flag)
            if not low <= value <= high:
                raise ValueError(f"--{flag} must be an integer in [{low}, {high}]; got {value}")
        lattice = (args.chordwise, args.spanwise)
    return AeroSpec(**part_of_args(AeroSpec, args), lattice=lattice)


def model_settings(args):
    """The aircraft model's settings from the flags (codesign.AERO_SETTINGS' keywords)."""
    return aero_spec(args).as_dict()


def check_model_args(args):
    """Check the aircraft model's and lattice's flags before any work, naming the flag."""
    aero_spec(args)


def spec_of_args(args):
    """The co-design's specification of ``run``'s flags (checked: a SpecError names one).

    Parameters
    ----------
    args : argparse.Namespace
        ``build_parser().parse_args(["run", ...])``.

    Returns
    -------
    CodesignSpec
    """
    return CodesignSpec(aero=aero_spec(args),
                        trajectory=TrajectorySpec(options=solver_options(args)),
                        driver=DriverSpec(**part_of_args(DriverSpec, args)),
                        execution=ExecutionSpec(**part_of_args(ExecutionSpec, args)))


def aircraft_of_args(design, args, backend="builtin", x_cg=None):
    """Name -> (value, units) of the co-design's aero chain (one path for every command)."""
    from ..codesign import analyze_aircraft

    check_model_args(args)
    return analyze_aircraft(design, mission=getattr(args, "mission", None), x_cg=x_cg,
                            backend=backend, twist_law=getattr(args, "twist_law", "avl"),
                            **model_settings(args))


def aircraft_model_args(p):
    """The aircraft model's flags, shared by aero, designs, run, trajectory, sequential."""
    spec_args(p, AeroSpec)


def values_of(aircraft, names):
    """The values (no units) of ``names`` among the aero chain's name -> (value, units)."""
    return {name: aircraft[name][0] for name in names if name in aircraft}


def unit_suffix(units):
    """`` units`` to print after a value (nothing for a dimensionless one)."""
    return f" {units}" if units else ""


def check_design_args(args):
    """The design flags checked before any work: one line naming flag and range."""
    for name, (low, high) in DESIGN_BOUNDS.items():
        value = getattr(args, name)
        if not (np.isfinite(value) and low <= value <= high):
            raise ValueError(f"--{name.replace('_', '-')} must lie in [{low}, {high}]; "
                             f"got {value:g}")


def check_solver_flags(args):
    """The trajectory solver's flags (``trajectory``, ``run``): one line naming flag and range."""
    TrajectorySpec(options=solver_options(args))


def solver_options(args):
    """The trajectory solver's flags that were given, as TrajectoryOptimizer options."""
    return {name: getattr(args, name) for name in SOLVER_FLAGS
            if getattr(args, name, None) is not None}


def check_trajectory_args(args):
    """Every ``trajectory`` flag checked before any work: one line naming flag and range."""
    check_design_args(args)
    check_solver_flags(args)
    if not 2 <= args.num_samples <= 100001:
        raise ValueError(f"--num-samples must be an integer in [2, 100001]; "
                         f"got {args.num_samples}")


def trajectory_options_of_args(objective, args):
    """TrajectoryOptimizer options of one objective: the co-design's, where no flag is set.

    Parameters
    ----------
    objective : {'efficiency', 'effectiveness'}
    args : argparse.Namespace
        A command's parsed solver flags (``trajectory``, ``run``, ``sequential``).

    Returns
    -------
    dict
    """
    return trajectory_settings(objective, solver_options(args))


def trajectory_args(p):
    """The ``trajectory`` command's solver and output flags."""
    p.add_argument("--objective", choices=("both", "efficiency", "effectiveness"),
                   default="both",
                   help="which optimum: efficiency (min energy), effectiveness (min time) or "
                        "both (default)")
    solver_args(p)
    p.add_argument("--num-samples", type=int, default=201,
                   help="rows of the CSV and JSON, uniform in time over the flight, both "
                        "ends included, in [2, 100001] (default 201)")
    p.add_argument("--no-figures", action="store_true", help="only the CSV and JSON files")
    p.add_argument("--out", default=".",
                   help="folder for the files and figures (default: here)")


def solver_args(p):
    """The trajectory solver's flags (``trajectory``, ``run``): default the co-design's."""
    defaults = codesign_defaults()

    def what(name):
        low, high, description = bounds(name)
        return f"{description}, in [{low:g}, {high:g}] (default {defaults[name]:g}"

    p.add_argument("--num-points", type=int, default=None, help=what("num_points") + ")")
    p.add_argument("--num-breakpoints", type=int, default=None,
                   help=what("num_breakpoints") + "); the basis has num_breakpoints - 1 + "
                        "degree functions per flat output (default "
                        f"{defaults['num_breakpoints'] - 1 + defaults['degree']})")
    p.add_argument("--degree", type=int, default=None, help=what("degree") + ")")
    p.add_argument("--max-iter", type=int, default=None,
                   help=what("max_iter") + ", the co-design's; then the fallback starts "
                                           "take over)")
    p.add_argument("--max-time", type=float, default=None, help=what("max_time") + ")")
    p.add_argument("--time-budget", type=float, default=None, help=what("time_budget") + ")")

"""The ``uas-codesign`` command line.

Sub-commands
------------
designs   analyse the paper's four named designs and print a table (optionally
          side by side with real AVL)
aero      analyse one design: aerodynamics, stability and flat-model coefficients
"""

import argparse
import json
import sys
import warnings

from .aero import NAMED_DESIGNS, analyze_design
from .aero.coefficients import (
    CALIBRATIONS,
    COEFFICIENT_MODELS,
    COEFFICIENT_NAMES,
    calibration_factors,
    flat_model_coefficients,
)
from .aero.geometry import DESIGN_BOUNDS, PlanformOptions, planform_properties

_TABLE_COLUMNS = [
    # key, header, format
    ("CL", "CL", "{:.4f}"),
    ("CL_alpha", "CL_a", "{:.3f}"),
    ("CDi", "CDi", "{:.5f}"),
    ("e", "e", "{:.4f}"),
    ("Cm_alpha", "Cm_a", "{:+.4f}"),
    ("x_np", "x_np[m]", "{:.4f}"),
    ("static_margin", "SM", "{:+.3f}"),
    ("Cn_beta", "Cn_b", "{:+.5f}"),
    ("Cl_beta", "Cl_b", "{:+.4f}"),
    ("CL_de", "CL_de", "{:.3f}"),
    ("Cm_de", "Cm_de", "{:+.3f}"),
    ("Cl_da", "Cl_da", "{:+.4f}"),
    ("Cn_da", "Cn_da", "{:+.5f}"),
]


def _design_args(parser):
    for name, (low, high) in DESIGN_BOUNDS.items():
        unit = " [deg]" if name in ("sweep_le", "twist_tip") else " [-]"
        default = NAMED_DESIGNS["default"][name]
        parser.add_argument(f"--{name.replace('_', '-')}", dest=name, type=float,
                            default=default,
                            help=f"{name}{unit}, in [{low}, {high}] (default {default})")


def _lattice_args(parser, chordwise=12, spanwise=40):
    parser.add_argument("--chordwise", type=int, default=chordwise,
                        help=f"chordwise vortices per strip (default {chordwise})")
    parser.add_argument("--spanwise", type=int, default=spanwise,
                        help=f"strips per semispan (default {spanwise})")
    parser.add_argument("--twist-law", choices=("avl", "linear"), default="avl",
                        help="tip-twist lofting: AVL's (default) or linear in angle")


def _coefficients(design, aero, opts, model, calibration):
    geo = planform_properties(design["taper"], design["sweep_le"],
                              design["control_fraction"], opts)
    k = flat_model_coefficients(aero, design["control_fraction"],
                                float(geo.elevon_x_centroid), float(geo.elevon_y_centroid),
                                opts.x_cg, coefficient_model=model)
    if calibration:
        scale = calibration_factors(model, opts)
        k = {name: k[name] * scale[name] for name in COEFFICIENT_NAMES}
    return {name: float(k[name]) for name in COEFFICIENT_NAMES}


def _format_table(rows, title):
    headers = ["design", "taper", "sweep", "twist", "f_C"] + [h for _, h, _ in _TABLE_COLUMNS]
    body = []
    for name, design, res in rows:
        cells = [name, f"{design['taper']:.3f}", f"{design['sweep_le']:.3f}",
                 f"{design['twist_tip']:+.3f}", f"{design['control_fraction']:.3f}"]
        cells += [fmt.format(res[key]) for key, _, fmt in _TABLE_COLUMNS]
        body.append(cells)
    widths = [max(len(r[i]) for r in [headers] + body) for i in range(len(headers))]
    line = "  ".join(h.rjust(w) for h, w in zip(headers, widths))
    out = [title, line, "-" * len(line)]
    out += ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in body]
    return "\n".join(out)


def cmd_designs(args):
    """Analyse the paper's four named designs and print a table."""
    opts = dict(num_chordwise=args.chordwise, num_spanwise=args.spanwise,
                twist_law=args.twist_law)
    rows, avl_rows, payload = [], [], {}
    for name, design in NAMED_DESIGNS.items():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # design3's -6.083 deg twist is the paper's
            res = analyze_design(**design, **opts)
            if args.compare_avl:
                avl_rows.append((name, design, analyze_design(**design, **opts,
                                                              backend="avl")))
        rows.append((name, design, res))
        k = _coefficients(design, res, PlanformOptions(**opts), args.coefficient_model,
                          args.calibration)
        payload[name] = {"design": design, "aero": res, "coefficients": k}
    if args.json:
        print(json.dumps(payload, indent=2))
        return 0
    title = (f"Named designs at alpha 6 deg, x_cg 0.13 m, {args.chordwise} x {args.spanwise} "
             "vortices per semispan (derivatives per rad; stable: Cm_a < 0, Cn_b > 0)")
    print(_format_table(rows, title))
    if avl_rows:
        print()
        print(_format_table(avl_rows, "Same designs, real AVL (optvl), same lattice density"))
    print()
    print(f"Flat-model coefficients (coefficient_model={args.coefficient_model!r}, "
          f"calibration={args.calibration!r})")
    print(f"{'design':>8}  " + "  ".join(f"{n:>10}" for n in COEFFICIENT_NAMES)
          + "  stable")
    for name, _, res in rows:
        k = payload[name]["coefficients"]
        stable = "yes" if res["Cm_alpha"] < 0 and res["Cn_beta"] > 0 else "no"
        print(f"{name:>8}  " + "  ".join(f"{k[n]:10.4g}" for n in COEFFICIENT_NAMES)
              + f"  {stable:>6}")
    return 0


def cmd_aero(args):
    """Analyse one design."""
    design = {name: getattr(args, name) for name in DESIGN_BOUNDS}
    opts = dict(num_chordwise=args.chordwise, num_spanwise=args.spanwise,
                twist_law=args.twist_law, x_cg=args.x_cg)
    res = analyze_design(**design, **opts, backend=args.backend)
    k = _coefficients(design, res, PlanformOptions(**opts), args.coefficient_model,
                      args.calibration)
    if args.json:
        print(json.dumps({"design": design, "aero": res, "coefficients": k}, indent=2))
        return 0
    print("design: " + ", ".join(f"{n}={v:g}" for n, v in design.items()))
    width = max(len(n) for n in list(res) + list(k))
    for name, value in list(res.items()) + list(k.items()):
        print(f"  {name:<{width}}  {value: .6g}")
    stable = res["Cm_alpha"] < 0 and res["Cn_beta"] > 0
    print(f"  statically stable (Cm_alpha < 0 and Cn_beta > 0): {'yes' if stable else 'no'}")
    return 0


def build_parser():
    """The argument parser of ``uas-codesign``."""
    parser = argparse.ArgumentParser(
        prog="uas-codesign",
        description=("Multi-objective co-design of a tailless blended-wing-body UAS "
                     "(Wauters, Lefebvre, Crevecoeur): airframe and trajectory optimized "
                     "together."))
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser("designs", help="analyse the paper's four named designs (table)",
                       description=cmd_designs.__doc__)
    _lattice_args(p)
    p.add_argument("--compare-avl", action="store_true",
                   help="also run real AVL (needs the 'avl' extra: optvl)")
    p.add_argument("--coefficient-model", choices=COEFFICIENT_MODELS, default="paper",
                   help="flat-model torque coefficients: the paper's approximations or "
                        "the lattice's elevon derivatives")
    p.add_argument("--calibration", choices=[c for c in CALIBRATIONS if c], default=None,
                   help="scale coefficients onto the paper's published default values")
    p.add_argument("--json", action="store_true", help="print JSON instead of tables")
    p.set_defaults(func=cmd_designs)

    p = sub.add_parser("aero", help="analyse one design", description=cmd_aero.__doc__)
    _design_args(p)
    _lattice_args(p)
    p.add_argument("--x-cg", type=float, default=0.13,
                   help="centre of gravity aft of the root leading edge [m] (default 0.13)")
    p.add_argument("--backend", choices=("builtin", "avl"), default="builtin",
                   help="our vortex lattice (default) or real AVL through optvl")
    p.add_argument("--coefficient-model", choices=COEFFICIENT_MODELS, default="paper")
    p.add_argument("--calibration", choices=[c for c in CALIBRATIONS if c], default=None)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_aero)
    return parser


def main(argv=None):
    """Entry point of the ``uas-codesign`` console script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    try:
        return args.func(args)
    except (ValueError, ImportError, NotImplementedError) as exc:
        # bad input: one clear line, no traceback
        print(f"uas-codesign {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

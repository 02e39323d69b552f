"""``uas-codesign designs`` and ``uas-codesign aero``: the aero chain's numbers."""

import json
import warnings

from ..aero.coefficients import COEFFICIENT_NAMES
from ..aero.designs import NAMED_DESIGNS
from ..aero.geometry import DESIGN_BOUNDS
from .arguments import aircraft_of_args, check_design_args, unit_suffix, values_of

TABLE_COLUMNS = [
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


def format_table(rows, title):
    """The named designs' lattice results as a text table (:data:`TABLE_COLUMNS`)."""
    headers = ["design", "taper", "sweep", "twist", "f_C"] + [h for _, h, _ in TABLE_COLUMNS]
    body = []
    for name, design, res in rows:
        cells = [name, f"{design['taper']:.3f}", f"{design['sweep_le']:.3f}",
                 f"{design['twist_tip']:+.3f}", f"{design['control_fraction']:.3f}"]
        cells += [fmt.format(res[key]) for key, _, fmt in TABLE_COLUMNS]
        body.append(cells)
    widths = [max(len(r[i]) for r in [headers] + body) for i in range(len(headers))]
    line = "  ".join(h.rjust(w) for h, w in zip(headers, widths))
    out = [title, line, "-" * len(line)]
    out += ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in body]
    return "\n".join(out)


def lattice_names(aircraft):
    """The vortex-lattice and planform quantities among the aero chain's values."""
    from ..aero import VLM_OUTPUTS

    return [name for name in list(VLM_OUTPUTS) + ["S", "b", "AR", "MAC", "x_le_mac"]
            if name in aircraft]


#: the flat model's level flight, as printed: name -> (label, format)
PERFORMANCE = {
    "alpha_trim": ("trim angle of attack at {speed:g} m/s", "{:.3f}"),
    "LD_cruise": ("L/D at {speed:g} m/s", "{:.3f}"),
    "thrust_cruise": ("thrust at {speed:g} m/s", "{:.3f}"),
    "LD_max": ("best L/D", "{:.3f}"),
    "alpha_LD_max": ("angle of attack of the best L/D", "{:.3f}"),
    "speed_LD_max": ("speed of the best L/D", "{:.2f}"),
}


def cmd_designs(args):
    """Analyse the paper's four named designs and print a table."""
    from ..aero import analyze_design

    opts = dict(num_chordwise=args.chordwise, num_spanwise=args.spanwise,
                twist_law=args.twist_law)
    rows, avl_rows, payload = [], [], {}
    for name, design in NAMED_DESIGNS.items():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # design3's -6.083 deg twist is the paper's
            craft = aircraft_of_args(design, args)
            if args.compare_avl:
                avl_rows.append((name, design, analyze_design(**design, **opts,
                                                              backend="avl")))
        res = values_of(craft, lattice_names(craft))
        rows.append((name, design, res))
        payload[name] = {"design": design, "aero": res,
                         "coefficients": values_of(craft, COEFFICIENT_NAMES),
                         "performance": values_of(craft, ["CD0", *PERFORMANCE]),
                         "units": {n: u for n, (_, u) in craft.items()}}
    if args.json:
        print(json.dumps(payload, indent=2))
        return 0
    title = (f"Named designs at alpha 6 deg, x_cg 0.13 m, {args.chordwise} x {args.spanwise} "
             "vortices per semispan (derivatives per rad; stable: Cm_a < 0, Cn_b > 0)")
    print(format_table(rows, title))
    if avl_rows:
        print()
        print(format_table(avl_rows, "Same designs, real AVL (optvl), same lattice density"))
    print()
    print(f"Flat-model coefficients (coefficient_model={args.coefficient_model!r}, "
          f"drag_model={args.drag_model!r}, cd0={args.cd0!r}, zero_lift_angle="
          f"{args.zero_lift_angle!r}, calibration={args.calibration!r}; kL, kD kg/m, k_l, "
          "k_m, k_n kg, alpha_0 deg) and level flight at 22 m/s")
    extra = ("CD0", "LD_cruise", "LD_max")
    print(f"{'design':>8}  " + "  ".join(f"{n:>10}" for n in COEFFICIENT_NAMES + extra)
          + "  stable")
    for name, _, res in rows:
        k = {**payload[name]["coefficients"], **payload[name]["performance"]}
        stable = "yes" if res["Cm_alpha"] < 0 and res["Cn_beta"] > 0 else "no"
        print(f"{name:>8}  " + "  ".join(f"{k.get(n, float('nan')):10.4g}"
                                         for n in COEFFICIENT_NAMES + extra)
              + f"  {stable:>6}")
    return 0


def cmd_aero(args):
    """Analyse one design: lattice, profile drag, flat-model coefficients, level flight."""
    check_design_args(args)
    design = {name: getattr(args, name) for name in DESIGN_BOUNDS}
    craft = aircraft_of_args(design, args, backend=args.backend, x_cg=args.x_cg)
    lattice = lattice_names(craft)
    drag = [n for n in ("CD0", "S_wet", "Re_wing") if n in craft]
    units = {n: u for n, (_, u) in craft.items()}
    if args.json:
        print(json.dumps({"design": design, "aero": values_of(craft, lattice),
                          "drag": values_of(craft, drag),
                          "coefficients": values_of(craft, COEFFICIENT_NAMES),
                          "performance": values_of(craft, PERFORMANCE), "units": units},
                         indent=2))
        return 0
    print("design: " + ", ".join(f"{n}={v:g}" for n, v in design.items()))
    width = max(len(n) for n in craft)
    print(f"lattice ({args.backend}, alpha 6 deg, x_cg {args.x_cg:g} m):")
    for name in lattice:
        print(f"  {name:<{width}}  {craft[name][0]: .6g}{unit_suffix(units[name])}")
    where = ("build-up: skin friction, form factor, wetted area" if "S_wet" in craft
             else "given" if args.drag_model == "profile" else "not used by drag_model 'paper'")
    print(f"profile drag ({where}):")
    for name in drag:
        print(f"  {name:<{width}}  {craft[name][0]: .6g}{unit_suffix(units[name])}")
    print(f"flat-model coefficients (coefficient_model {args.coefficient_model!r}, drag_model "
          f"{args.drag_model!r}, zero_lift_angle {args.zero_lift_angle!r}, calibration "
          f"{args.calibration!r}):")
    for name in COEFFICIENT_NAMES:
        print(f"  {name:<{width}}  {craft[name][0]: .6g}{unit_suffix(units[name])}")
    print(f"flat model in level flight (wings level, the airframe's lift and drag; "
          f"leading_edge_suction {args.leading_edge_suction:g}):")
    for name, (label, fmt) in PERFORMANCE.items():
        print(f"  {label.format(speed=22.0):<40}  {fmt.format(craft[name][0])}"
              f"{unit_suffix(units[name])}")
    stable = craft["Cm_alpha"][0] < 0 and craft["Cn_beta"][0] > 0
    print(f"  statically stable (Cm_alpha < 0 and Cn_beta > 0): {'yes' if stable else 'no'}")
    return 0

"""The aircraft figures docs/aero.md quotes: the co-design's aero chain on the default design.

``analyze_aircraft`` (what ``uas-codesign aero`` prints) for the default design at three
centres of gravity (0.10, 0.13 and 0.16 m aft of the root leading edge; 12 x 40 lattice)
with the default aircraft model, and once with the paper's flat model as written
(``drag_model='paper'``, ``zero_lift_angle='none'``, ``leading_edge_suction=0``). Per
row: the build-up's CD0, the lattice's zero-lift angle, the stability derivatives, the
static margin, k_m, and the flat model's level flight at 22 m/s and best L/D.

Run from the repository root: ``PYTHONPATH=. python3 benchmarks/aero_figures.py
[--json benchmarks/results/aero.json]``
"""

import argparse
import math
import warnings

from _common import write_record

from uas_codesign_mdao.aero import NAMED_DESIGNS
from uas_codesign_mdao.codesign import analyze_aircraft

#: the rows: label -> (x_cg [m], aircraft model settings)
CASES = {"x_cg 0.10": (0.10, {}), "default": (0.13, {}), "x_cg 0.16": (0.16, {}),
         "paper model": (0.13, dict(drag_model="paper", zero_lift_angle="none",
                                    leading_edge_suction=0.0))}
FIELDS = ("CD0", "alpha_0", "Cm_alpha", "Cn_beta", "static_margin", "x_np", "kL", "kD",
          "k_m", "alpha_trim", "thrust_cruise", "LD_cruise", "LD_max")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--json", default=None, help="write the figures to this JSON record")
    args = parser.parse_args()
    rows = []
    print(f"{'case':>12} " + " ".join(f"{f:>13}" for f in FIELDS))
    for label, (x_cg, model) in CASES.items():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the paper model's best L/D is outside 4-25
            craft = analyze_aircraft(NAMED_DESIGNS["default"], x_cg=x_cg, **model)
        row = dict(case=label, x_cg=x_cg, **model)
        # NaN (CD0 under the paper's drag model) is left out: not a number JSON has
        row.update({f: float(craft[f][0]) for f in FIELDS
                    if f in craft and math.isfinite(craft[f][0])})
        row["units"] = {f: craft[f][1] for f in FIELDS if f in row}
        rows.append(row)
        print(f"{label:>12} " + " ".join(
            f"{row[f]:13.5g}" if f in row and math.isfinite(row[f]) else f"{'-':>13}"
            for f in FIELDS))
    write_record(args.json, "aero_figures", dict(design="default", lattice="12 x 40"), rows)


if __name__ == "__main__":
    main()

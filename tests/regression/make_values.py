"""Regenerate ``values.json``: optima the tests pin as regression values.

These numbers have no independent source (nobody else solves this NLP), so they are
regression values: measured by this package, with the provenance stored beside them
(command, commit, date, versions, settings). The tests compare against them with a
tolerance; the physics behind them is asserted independently in the tests themselves
(forward simulation, limits on a fine grid, relaxations, the prototype's optimum).

Run from the repository root after a change that is meant to move an optimum, and
say in the commit why it moved::

    python3 tests/regression/make_values.py
"""

import datetime
import json
import pathlib
import platform
import subprocess
from importlib import metadata

from uas_codesign_mdao.aero import NAMED_DESIGNS
from uas_codesign_mdao.codesign import evaluate_design
from uas_codesign_mdao.flight import get_optimizer

HERE = pathlib.Path(__file__).parent
#: the aero chain's default-design coefficients (its defaults: profile drag, the lattice's
#: zero-lift angle [rad] and polar, full leading-edge suction, paper torque model, 12 x 40
#: lattice)
AERO = dict(kL=0.5178, kD=0.001909, k_l=0.1257, k_m=0.0855, k_n=0.00613, alpha_0=0.01548,
            kDi=0.528, suction=1.0)
#: the same design in the paper's flat model (kD = q dCDi/dalpha, no zero-lift angle)
PAPER_FLAT = dict(kL=0.5178, kD=0.02527, k_l=0.1257, k_m=0.0855, k_n=0.00613)
#: the research prototype's set: kL 0.49 with the paper's other published values
PROTO = dict(kL=0.49, kD=2.66e-4, k_l=4.29e-2, k_m=1.46e-2, k_n=2.3e-3)
PACKAGES = ("uas-codesign-mdao", "openmdao", "numpy", "scipy", "casadi", "smt", "pymoo")


def _commit():
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                             cwd=HERE, check=True)
        dirty = subprocess.run(["git", "status", "--porcelain"], capture_output=True,
                               text=True, cwd=HERE, check=True).stdout.strip()
        return out.stdout.strip() + (" (with uncommitted changes)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def measure():
    """Every regression value, by name."""
    values = {}
    for objective in ("efficiency", "effectiveness"):
        for name, k in (("aero", AERO), ("paper_flat", PAPER_FLAT), ("proto", PROTO)):
            for ends, level in (("level", True), ("free", False)):
                res = get_optimizer(objective=objective, level_ends=level).solve(k)
                if not res.success:
                    continue
                key = f"trajectory.{objective}.{name}.{ends}"
                values[f"{key}.J_energy"] = res.J_energy
                values[f"{key}.flight_time"] = res.flight_time
    default = evaluate_design(NAMED_DESIGNS["default"])
    values["codesign.default.J_energy"] = default["J_energy"]
    values["codesign.default.J_time"] = default["J_time"]
    paper = evaluate_design(NAMED_DESIGNS["default"], drag_model="paper",
                            zero_lift_angle="none", leading_edge_suction=0.0)
    values["codesign.default.paper_flat.J_energy"] = paper["J_energy"]
    values["codesign.default.paper_flat.J_time"] = paper["J_time"]
    return values


def main():
    values = measure()
    record = {
        "provenance": {
            "command": "python3 tests/regression/make_values.py",
            "commit": _commit(),
            "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
            "python": platform.python_version(),
            "versions": {p: metadata.version(p) for p in PACKAGES},
            "settings": "TrajectoryOptimizer defaults (survey mission, paper inertias); "
                        "codesign.*: evaluate_design with the co-design's trajectory "
                        "settings, paper coefficient model, 12 x 40 lattice, profile "
                        "drag, the lattice's zero-lift angle and full leading-edge suction "
                        "(paper_flat: the paper's drag formula, no zero-lift angle, no "
                        "suction)",
        },
        "values": values,
    }
    (HERE / "values.json").write_text(json.dumps(record, indent=1, sort_keys=True) + "\n")
    for key, value in sorted(values.items()):
        print(f"{key:55s} {value:.6g}")


if __name__ == "__main__":
    main()

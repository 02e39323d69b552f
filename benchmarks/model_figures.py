"""The modelling figures docs/aero.md, docs/modelling.md and docs/departures.md quote.

Part ``aero`` (a few seconds): the co-design's aero chain (``analyze_aircraft``, what
``uas-codesign aero`` prints) on the default design at three centres of gravity and
under the flat-model variants; the lattice's stability and control derivatives, the
twist laws, the neutral sweep per taper, Cn_beta over the design box, the torque
coefficients of both models and their calibration factors, the lattice against the AVL
reference data (``tests/aero/data/avl_named_designs.json``) at its density, and the
paper's published coefficients against the computed ones.

Part ``flight`` (about a minute): trajectory solves on the survey with the co-design's
trajectory settings, one departure from the package's defaults at a time: free end
attitude (``level_ends=False``), free end speeds, the paper's yaw model, the paper's
flat model as written (its objectives against Table I's "kNt"), the paper's published
coefficients, and the basis fit of the Fourier start on every suite mission.

Run from the repository root: ``PYTHONPATH=. python3 benchmarks/model_figures.py
[--parts aero,flight] [--json benchmarks/results/model_figures.json]``; the pages quote
the record with the ``bench`` role, so a figure this script stops writing fails the
documentation build.
"""

import argparse
import json
import math
import pathlib
import time
import warnings

import numpy as np
from _common import write_record
from scipy.optimize import brentq

from uas_codesign_mdao.aero import NAMED_DESIGNS, analyze_design
from uas_codesign_mdao.aero.coefficients import PAPER_REFERENCE_COEFFICIENTS
from uas_codesign_mdao.codesign import analyze_aircraft, trajectory_settings
from uas_codesign_mdao.flight import get_optimizer, load_mission, suite_missions
from uas_codesign_mdao.flight.dynamics import COEFFICIENT_NAMES

ROOT = pathlib.Path(__file__).resolve().parents[1]
AVL_DATA = ROOT / "tests" / "aero" / "data" / "avl_named_designs.json"
PAPER_MODEL = dict(drag_model="paper", zero_lift_angle="none", leading_edge_suction=0.0)
#: the aircraft-chain outputs every row of part aero keeps
AIRCRAFT = ("CD0", "Re_wing", "S", "AR", "MAC", "alpha_0", "kL", "kD", "k_l", "k_m", "k_n",
            "kDi", "CL", "CL_alpha", "CDi", "e", "Cm_alpha", "Cn_beta", "Cn_beta_body",
            "Cl_beta", "static_margin", "x_np", "Cl_da_body", "Cm_de", "alpha_trim",
            "thrust_cruise", "LD_cruise", "LD_max", "alpha_LD_max", "speed_LD_max",
            "elevon_y_centroid")
#: AVL reference names of the lattice's outputs (tests/conftest.py's REFERENCE_KEYS)
AVL_NAMES = {"CL": "CL", "CL_alpha": "CL_alpha", "CDi": "CDff", "e": "e",
             "Cm_alpha": "Cm_alpha", "x_np": "x_np", "Cn_beta": "Cn_beta",
             "Cl_beta": "Cl_beta", "CL_de": "CL_delev", "Cm_de": "Cm_delev",
             "Cl_da": "Cl_dail", "Cn_da": "Cn_dail", "Cn_beta_body": "Cn_beta_body",
             "Cl_da_body": "Cl_dail_body", "Cn_da_body": "Cn_dail_body"}


def _quiet(fn, *args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # design 3's -6.083 deg twist; the paper model's L/D
        return fn(*args, **kw)


def aircraft(design="default", **kw):
    craft = _quiet(analyze_aircraft, NAMED_DESIGNS[design] if isinstance(design, str)
                   else design, **kw)
    return {n: float(craft[n][0]) for n in AIRCRAFT
            if n in craft and math.isfinite(craft[n][0])}


def flight_coefficients(row):
    k = {n: row[n] for n in COEFFICIENT_NAMES if n in row}
    k["alpha_0"] = math.radians(row.get("alpha_0", 0.0))
    k.setdefault("suction", 1.0)
    return k


def aero_part():
    out = {}
    rows = {"default": aircraft(), "x_cg 0.10": aircraft(x_cg=0.10),
            "x_cg 0.16": aircraft(x_cg=0.16), "vlm torques": aircraft(coefficient_model="vlm"),
            "paper drag": aircraft(drag_model="paper"),
            "paper model": aircraft(**PAPER_MODEL),
            "tilt": aircraft(leading_edge_suction=0.0),
            "calibrated": aircraft(calibration="paper"),
            "calibrated, paper model": aircraft(calibration="paper", **PAPER_MODEL),
            "calibrated vlm": aircraft(calibration="paper", coefficient_model="vlm")}
    # rows with a "case" field: the pages select them as aircraft[case=x_cg 0.10]
    out["aircraft"] = [dict(case=name, **row) for name, row in rows.items()]
    d, p, v = rows["default"], rows["paper model"], rows["vlm torques"]
    cal = {n: rows["calibrated"][n] / d[n] for n in ("kL", "kD", "k_l", "k_m", "k_n")}
    cal["kD paper drag"] = rows["calibrated, paper model"]["kD"] / p["kD"]
    cal.update({f"{n} vlm": rows["calibrated vlm"][n] / v[n] for n in ("k_l", "k_m", "k_n")})
    out["calibration_factors"] = cal
    published = PAPER_REFERENCE_COEFFICIENTS
    W = 2.5 * 9.81
    out["published"] = dict(
        published, kL_ratio=d["kL"] / published["kL"], kD_paper_ratio=p["kD"] / published["kD"],
        kD_profile_ratio=d["kD"] / published["kD"],
        lift_cruise=published["kL"] * 22.0 ** 2 * math.sin(math.radians(6.0)),
        v_alpha_max=math.sqrt(W / (published["kL"] * math.tan(math.radians(15.0)))),
        weight=W)
    out["torques"] = dict(roll_ratio=d["k_l"] / v["k_l"], pitch_ratio=d["k_m"] / v["k_m"])
    # level flight at 6 deg in the paper's eq. 6a (no zero-lift angle): kL V^2 tan = m g
    out["paper_level_speed_6deg"] = math.sqrt(W / (p["kL"] * math.tan(math.radians(6.0))))
    # the paper's written kD: the slope dCDi/dalpha = 2 CL CL_alpha / (pi e AR)
    slope = 2 * d["CL"] * d["CL_alpha"] / (math.pi * d["e"] * d["AR"])
    out["drag"] = dict(dCDi_dalpha=slope, CDi=d["CDi"],
                       kD_over_kL_formula=slope / d["CL_alpha"],
                       published_kD_over_kL=published["kD"] / published["kL"],
                       published_CD0=published["kD"] / published["kL"] * d["CL_alpha"],
                       tilt_over_polar=math.pi * d["e"] * d["AR"] / d["CL_alpha"])
    # the twist law: CL of AVL's loft against an incidence linear in y
    out["twist_law"] = {}
    for name in ("default", "design3"):
        loft = _quiet(analyze_design, **NAMED_DESIGNS[name])["CL"]
        linear = _quiet(analyze_design, **NAMED_DESIGNS[name], twist_law="linear")["CL"]
        out["twist_law"][name] = dict(avl=loft, linear=linear, change=linear / loft - 1)
    # the neutral sweep (Cm_alpha = 0 at x_cg 0.13 m) per taper, and how twist moves it
    base = NAMED_DESIGNS["default"]

    def neutral(taper, twist):
        return brentq(lambda s: analyze_design(taper, s, twist, base["control_fraction"])[
            "Cm_alpha"], 0.0, 45.0, xtol=1e-4)
    out["neutral_sweep"] = []
    for taper in (1.0, base["taper"], 0.05):
        at = [neutral(taper, t) for t in (-5.0, base["twist_tip"], 5.0)]
        out["neutral_sweep"].append(dict(taper=taper, sweep=at[1],
                                         twist_shift=max(at) - min(at)))
    # Cn_beta over the corners of the design box (control fraction 0.7)
    corners = [dict(taper=t, sweep_le=s, twist_tip=w, control_fraction=0.7)
               for t in (0.05, 1.0) for s in (0.0, 45.0) for w in (-5.0, 5.0)]
    cn = [(analyze_design(**c)["Cn_beta"], c) for c in corners]
    lo, hi = min(cn, key=lambda x: x[0]), max(cn, key=lambda x: x[0])
    out["Cn_beta_box"] = dict(min=lo[0], min_at=lo[1], max=hi[0], max_at=hi[1])
    # the elevon's roll derivative (body axes) against its span fraction
    out["Cl_da_body"] = [dict(control_fraction=f, Cl_da_body=analyze_design(
        **dict(base, control_fraction=f))["Cl_da_body"]) for f in (0.25, 0.7, 1.0)]
    # the build-up's CD0 over the design box (taper and sweep move it; twist and f_C not)
    cd0 = [aircraft(dict(taper=t, sweep_le=w, twist_tip=0.0, control_fraction=0.7))["CD0"]
           for t in (0.05, 1.0) for w in (0.0, 45.0)]
    out["CD0_box"] = dict(min=min(cd0), max=max(cd0))
    out["avl"] = avl_comparison()
    return out


def avl_comparison():
    """The lattice at the reference data's density against real AVL, per named design."""
    ref = json.loads(AVL_DATA.read_text())
    dims = ref["meta"]["panels"]["reference"]
    out = {"density": f"{dims['nchord']} x {dims['nspan_semi']}"}
    for entry in ref["designs"]:
        i = entry["inputs"]
        ours = _quiet(analyze_design, i["taper"], i["sweep_le_deg"], i["twist_tip_deg"],
                      i["f_C"], num_chordwise=dims["nchord"], num_spanwise=dims["nspan_semi"])
        diff = {}
        for name, key in AVL_NAMES.items():
            theirs = entry["outputs"][key]
            diff[name] = ((ours[name] - theirs) / entry["outputs"]["mac"] if name == "x_np"
                          else ours[name] / theirs - 1)
        out[entry["name"]] = dict(diff, largest=max(abs(x) for x in diff.values()))
        if entry["name"] == "default":
            k = entry["k"]
            out["k_avl"] = dict(kL=k["kL"], kD=k["kD"],
                                k_l=k["k_l_avl"], k_m=k["k_m_avl"], k_n=k["k_n_avl"],
                                full_span_roll_ratio=k["k_l"] / k["k_l_avl"])
    return out


def solve(k, objective, mission=None, **options):
    settings = dict(trajectory_settings(objective), **options)
    t0 = time.perf_counter()
    res = get_optimizer(mission, objective, **settings).solve(k)
    t = np.linspace(0.0, res.flight_time, 2001)
    smp = res.sample(t)
    horizontal = smp["position"][:, :2]
    path = float(np.sum(np.linalg.norm(np.diff(smp["position"], axis=0), axis=1)))
    row = dict(success=bool(res.success), J_energy=res.J_energy, J_omega2=res.J_omega2,
               flight_time=res.flight_time, iterations=res.iterations, margin=res.margin,
               objective_value=res.objective_value, path_length=path,
               speed_min=float(smp["speed"].min()), speed_max=float(smp["speed"].max()),
               speed_in=float(smp["speed"][0]), speed_out=float(smp["speed"][-1]),
               bank_ends=[float(np.degrees(abs(smp["attitude"][i, 1]))) for i in (0, -1)],
               max_deflection=float(np.degrees(res.maxima["deflection"])),
               max_yaw_torque=float(res.maxima["yaw_torque"]),
               max_distance_from_origin=float(np.max(np.linalg.norm(horizontal, axis=1))),
               seconds=time.perf_counter() - t0, message=res.message[:200])
    if res.success:
        # where the forward simulation of the inputs ends, with and without r_z (a
        # diverging simulation without it is recorded as None, not as infinity)
        for key, with_rz in (("simulated_error", True), ("simulated_without_yaw_torque", False)):
            miss = float(res.simulate(num_points=201, with_yaw_torque=with_rz)["position_error"])
            row[key] = miss if math.isfinite(miss) else None
    return row


def flight_part():
    k = flight_coefficients(aircraft())
    paper = flight_coefficients(aircraft(**PAPER_MODEL))
    paper["suction"] = 0.0
    published = dict(PAPER_REFERENCE_COEFFICIENTS, alpha_0=0.0, kDi=0.0, suction=0.0)
    survey = load_mission(None)
    free_speeds = dict(json.loads(json.dumps(_mission_dict(survey))), equal_end_speeds=False)
    cases = {
        "default": (k, None, {}),
        "free end attitude": (k, None, dict(level_ends=False)),
        "free end attitude, cold": (k, None, dict(level_ends=False, warmup=None)),
        "free end speeds": (k, free_speeds, {}),
        "paper yaw model": (k, None, dict(yaw_model="paper")),
        "paper model": (paper, None, {}),
        "published coefficients": (published, None, {}),
    }
    out = {}
    for name, (coefficients, mission, options) in cases.items():
        out[name] = {o: solve(coefficients, o, mission, **options)
                     for o in ("effectiveness", "efficiency")}
        print(f"  {name}: " + "; ".join(
            f"{o} {'ok' if r['success'] else 'FAILED'} {r['J_energy']:.2f} N s "
            f"{r['flight_time']:.3f} s" for o, r in out[name].items()))
    out["basis_fit"] = basis_fit(k)
    return out


def _mission_dict(m):
    return {"name": m.name, "inlet": list(m.inlet), "outlet": list(m.outlet),
            "targets": [{"position": list(t.position)} for t in m.targets]}


def basis_fit(k):
    """How far the Fourier start fitted onto the paper's 13 functions misses the targets."""
    from uas_codesign_mdao.flight import TrajectoryOptimizer
    from uas_codesign_mdao.flight.guesses import BASIS_FIT_TOLERANCE

    miss = {name: TrajectoryOptimizer(path, "effectiveness").guesses.target_miss(k)
            for name, path in suite_missions().items()}
    within = [m for m in miss.values() if m <= BASIS_FIT_TOLERANCE]
    return dict(miss=miss, tolerance=BASIS_FIT_TOLERANCE, missions=len(miss),
                within=len(within), largest_within=max(within),
                beyond=sorted(n for n, m in miss.items() if m > BASIS_FIT_TOLERANCE))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--parts", default="aero,flight")
    parser.add_argument("--json", default=None, help="write the figures to this JSON record")
    args = parser.parse_args()
    parts = args.parts.split(",")
    figures = {}
    if "aero" in parts:
        figures["aero"] = aero_part()
        for row in figures["aero"]["aircraft"]:
            print(f"{row['case']:>24}: " + ", ".join(f"{n} {row[n]:.5g}" for n in (
                "kL", "kD", "k_l", "k_m", "k_n", "alpha_0", "CD0", "LD_max") if n in row))
    if "flight" in parts:
        figures["flight"] = flight_part()
    write_record(args.json, "model_figures", dict(parts=parts, design="default",
                                                  lattice="12 x 40"), [], **figures)


if __name__ == "__main__":
    main()

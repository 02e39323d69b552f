"""The aerodynamic chain of the co-design problem, top to bottom.

Paper: J. Wauters, T. Lefebvre, G. Crevecoeur, "Multi-Objective Co-Design for
Mission-Specific Development of Unmanned Aerial Systems" (sections III.D, IV.B).

1. Build the AeroGroup (geometry -> vortex lattice and profile drag -> flat-model
   coefficients -> level flight) for the paper's default design and print what the
   trajectory optimizer will receive.
2. Sweep the leading-edge sweep and find where the wing becomes statically stable
   (the paper: "sweep buys stability").
3. Optionally compare with real AVL (needs the 'avl' extra).

Run: python3 examples/aero_chain.py [--quick] [--avl]
"""

import argparse

import numpy as np
import openmdao.api as om

import uas_codesign_mdao.api as uas

parser = argparse.ArgumentParser(description="aero chain of the co-design problem")
parser.add_argument("--quick", action="store_true", help="coarse lattice, few sweep points")
parser.add_argument("--avl", action="store_true", help="also run real AVL (optvl)")
args = parser.parse_args()
lattice = dict(num_chordwise=6, num_spanwise=16) if args.quick else dict(
    num_chordwise=12, num_spanwise=40)

# 1. the default design through the chain
prob = om.Problem(reports=False)
prob.model.add_subsystem("aero", uas.AeroGroup(**lattice), promotes=["*"])
prob.setup()
for name, value in uas.NAMED_DESIGNS["default"].items():
    prob.set_val(name, value)
prob.run_model()
print("default design (taper 0.47, sweep 37.5 deg, twist -4.5 deg, f_C 0.7):")
for name, unit in [("S", "m**2"), ("MAC", "m"), ("CL", None), ("CL_alpha", "1/rad"),
                   ("e", None), ("CD0", None), ("kL", "kg/m"), ("kD", "kg/m"),
                   ("k_l", "kg"), ("k_m", "kg"), ("k_n", "kg"), ("alpha_0", "deg"),
                   ("kDi", "m/kg"), ("suction", None), ("Cm_alpha", "1/rad"),
                   ("Cn_beta", "1/rad"), ("static_margin", None), ("alpha_trim", "deg"),
                   ("LD_cruise", None), ("LD_max", None)]:
    print(f"  {name:>14} = {prob.get_val(name, units=unit)[0]: .5g} {unit or ''}")
# lift at cruise from kL about the zero-lift line, against the 2.5 kg weight
a0 = prob.get_val("alpha_0", units="rad")[0]
lift = prob.get_val("kL")[0] * 22.0 ** 2 * np.sin(np.radians(6.0) - a0) / np.cos(a0)
print(f"  lift at 22 m/s, 6 deg: {lift:.1f} N (weight {2.5 * 9.81:.1f} N)")

# 2. where does sweep make the default planform stable?
sweeps = np.linspace(0.0, 45.0, 7 if args.quick else 46)
cm, cn = [], []
for sweep in sweeps:
    prob.set_val("sweep_le", sweep, units="deg")
    prob.run_model()
    cm.append(prob.get_val("Cm_alpha")[0])
    cn.append(prob.get_val("Cn_beta")[0])
cm, cn = np.array(cm), np.array(cn)
pitch = np.interp(0.0, -cm, sweeps)  # Cm_alpha falls with sweep
yaw = np.interp(0.0, cn, sweeps)
print(f"stable in pitch from {pitch:.1f} deg of sweep, in yaw from {yaw:.1f} deg")

# 3. the same design in real AVL
if args.avl:
    ours = uas.analyze_design(**uas.NAMED_DESIGNS["default"], **lattice)
    avl = uas.analyze_design(**uas.NAMED_DESIGNS["default"], **lattice, backend="avl")
    for name in ("CL", "CL_alpha", "CDi", "Cm_alpha", "Cn_beta", "CL_de", "Cl_da"):
        print(f"  {name:>9}: ours {ours[name]: .5g}  AVL {avl[name]: .5g}")

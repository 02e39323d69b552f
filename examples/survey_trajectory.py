"""The nested trajectory optimization of one design, top to bottom.

Paper: J. Wauters, T. Lefebvre, G. Crevecoeur, "Multi-Objective Co-Design for
Mission-Specific Development of Unmanned Aerial Systems" (sections II.C, III.A-C,
IV.A).

1. The aero chain gives the flat-model coefficients of the paper's default design.
2. The optimal flat trajectories through the survey targets, once for effectiveness
   (time) and once for efficiency (energy).
3. Proof that they are flyable: the forward model (eqs. 5-6) integrated with the
   returned inputs retraces them.

Run: python3 examples/survey_trajectory.py
"""

import numpy as np
import openmdao.api as om

import uas_codesign_mdao.api as uas
from uas_codesign_mdao.codesign import flight_coefficients

# 1. coefficients of the default design from the aero chain (all of them: the zero-lift
#    angle and the drag polar too; alpha_0 in rad for the flight core)
prob = om.Problem(reports=False)
prob.model.add_subsystem("aero", uas.AeroGroup(), promotes=["*"])
prob.setup()
prob.run_model()
k = flight_coefficients(prob)
print("coefficients:", ", ".join(f"{n}={v:.4g}" for n, v in k.items()))
print(f"level flight at 22 m/s: alpha {prob.get_val('alpha_trim')[0]:.2f} deg, L/D "
      f"{prob.get_val('LD_cruise')[0]:.2f} (best {prob.get_val('LD_max')[0]:.2f})")

# 2. both nested trajectory optimizations
for objective in ("effectiveness", "efficiency"):
    res = uas.solve_trajectory(k, objective=objective)
    print(f"\n{objective}: success={res.success} ({res.iterations} iterations, "
          f"{res.solve_time:.1f} s)")
    print(f"  flight time {res.flight_time:.2f} s, energy {res.J_energy:.1f} N s, "
          f"targets at {np.round(res.target_times, 2)} s")
    m = res.maxima
    print(f"  max alpha {np.degrees(m['alpha']):.1f} deg, |beta| {np.degrees(m['beta']):.2f}"
          f" deg, thrust {m['thrust']:.1f} N, bank {np.degrees(m['bank']):.1f} deg, "
          f"|r_z| {m['yaw_torque']:.3f} N m")
    # 3. flyability by forward simulation
    sim = res.simulate(num_points=51)
    print(f"  forward simulation: position error {sim['position_error']:.1e} m, attitude "
          f"error {np.degrees(sim['attitude_error']):.1e} deg")

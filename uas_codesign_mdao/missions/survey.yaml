# The paper's survey mission (section IV.A, Fig. 3), with the bounds described in
# docs/missions.md (every key, unit and default). Positions in m (world frame: x, y
# horizontal, z up), angles in deg, thrust in N, torque in N m.
name: survey
inlet: [0.0, 0.0, 5.0]
outlet: [0.0, 100.0, 5.0]
# touched in this order; radius 0 (or omitted) means the trajectory passes through
targets:
  - position: [30.0, 40.0, 5.0]
  - position: [-30.0, 80.0, 5.0]
  - position: [-40.0, 20.0, 5.0]
  - position: [40.0, 60.0, 5.0]
altitude:
  min: 1.0     # ground clearance
  max: 50.0    # ceiling
# |v(0)| = |v(T_f)|: otherwise the efficiency optimum enters fast and glides
equal_end_speeds: true
limits:
  alpha_max: 15.0
  alpha_min: -15.0
  beta_max: 5.0
  thrust_min: 0.0
  thrust_max: 25.0
  bank_max: 75.0
  deflection_max: 25.0
  yaw_torque_max: 0.1
# optional terrain ridges (Gaussian cross-section along a segment; docs/missions.md
# says what a ridge needs to be flyable), e.g. (flown with num_points=201: at the
# default 101 grid points the path dips below the clearance between points)
# terrain:
#   clearance: 1.0
#   ridges:
#     - {start: [-50.0, 50.0], end: [50.0, 50.0], height: 3.0, width: 10.0}
vehicle:
  mass: 2.5          # kg (paper, section IV.B)
  # principal inertias [kg m^2], the paper's (section IV.B); `inertia: plate` instead
  # estimates them as a uniform plate of the default planform carrying `mass`
  Ixx: 8.35e-3
  Iyy: 1.18e-2
  Izz: 1.99e-2
  kT: 2.5e-5         # N/(rad/s)^2: 25 N at 1000 rad/s (not given by the paper)

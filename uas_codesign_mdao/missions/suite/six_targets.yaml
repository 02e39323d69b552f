# Mission suite: six_targets.
# Six targets in a wide zigzag (the most targets of the suite: each takes one
# equality per axis against 11 free B-spline coefficients per axis).
# Flyable by the paper's four named designs (the co-design's default aircraft: profile
# drag, the lattice's zero-lift angle and polar, paper torque model; paper vehicle
# m = 2.5 kg, default limits), from the steady-flight relations of docs/missions.md:
#   - level flight at alpha_max 15 deg needs at least 13.7-14.5 m/s, and thrust_max
#     25 N holds it up to 114-124 m/s;
#   - a level turn at bank_max 75 deg held at alpha_max needs 26.9-28.5 m/s and has a
#     radius of 19.8-22.2 m (sustained: the tightest sustained turn);
#   - so a leg after a heading change of more than 90 deg wants at least a turn
#     diameter, 40-44 m;
#   - the steepest sustained climb at thrust_max 25 N is 76-78 deg at 25 m/s and
#     81-83 deg at 20 m/s (thrust_max > weight 24.5 N: slow climbs are steeper).
# This mission: legs 38.1-69.5 m, heading changes 75-120 deg (each turn above 90 deg is
#   followed by 57 m or more), steepest leg 1.6 deg, 1-30 m band; path at
#   least 419 m.
name: six_targets
inlet: [0.0, 0.0, 5.0]
outlet: [0.0, 245.0, 5.0]
targets:
  - position: [30.0, 35.0, 6.0]
  - position: [-30.0, 70.0, 6.0]
  - position: [30.0, 105.0, 8.0]
  - position: [-30.0, 140.0, 8.0]
  - position: [30.0, 175.0, 6.0]
  - position: [-15.0, 210.0, 6.0]
altitude: {min: 1.0, max: 30.0}

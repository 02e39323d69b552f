# Mission suite: climb_to_high_outlet.
# Climbing survey to a high outlet: three targets climbing from 5 to
# 27 m and the outlet at 40 m (35 m above the inlet).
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
# This mission: legs 50.0-75.0 m, heading changes 69-101 deg (the 101 deg turn is followed by
#   74 m), steepest leg 10.6 deg (13 m over 70 m, half the 25 m/s climb limit),
#   1-60 m band; path at least 271 m.
name: climb_to_high_outlet
inlet: [0.0, 0.0, 5.0]
outlet: [0.0, 200.0, 40.0]
targets:
  - position: [30.0, 40.0, 10.0]
  - position: [-30.0, 85.0, 18.0]
  - position: [25.0, 135.0, 27.0]
altitude: {min: 1.0, max: 60.0}

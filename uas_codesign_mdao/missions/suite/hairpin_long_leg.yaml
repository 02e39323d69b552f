# Mission suite: hairpin_long_leg.
# A long leg after a sharp turn: 70 m north, a 168 deg reversal onto a 143 m leg,
# then a 137 deg turn onto the 58 m leg to the outlet (written before tuning).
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
# This mission: legs 58.3-143.2 m, heading changes 137-168 deg (each followed by a leg
#   longer than the 40-44 m turn diameter), steepest leg 1.0 deg, 1-30 m band; path at
#   least 272 m.
name: hairpin_long_leg
inlet: [0.0, 0.0, 5.0]
outlet: [60.0, -20.0, 5.0]
targets:
  - position: [0.0, 70.0, 6.0]
  - position: [30.0, -70.0, 6.0]
altitude: {min: 1.0, max: 30.0}

# Mission suite: mixed_legs.
# Short and long legs: 27-32 m legs with small heading changes next to
# 102-175 m legs.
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
# This mission: legs 26.9-174.9 m, heading changes 17-53 deg (the short legs follow turns of
#   17 and 51 deg: a 51 deg turn at the 22.2 m sustained radius moves 8.1 m off
#   the line), steepest leg 3.8 deg, 1-30 m band; path at least 366 m.
name: mixed_legs
inlet: [0.0, 0.0, 5.0]
outlet: [-50.0, 330.0, 5.0]
targets:
  - position: [20.0, 25.0, 6.0]
  - position: [30.0, 50.0, 7.0]
  - position: [-60.0, 200.0, 10.0]
  - position: [-50.0, 228.0, 8.0]
altitude: {min: 1.0, max: 30.0}

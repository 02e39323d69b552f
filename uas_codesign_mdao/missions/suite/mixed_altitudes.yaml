# Mission suite: mixed_altitudes.
# Targets at mixed altitudes: up to 25 m, down to 8 m, up to 30 m, down to 10 m on
# 57-63 m legs around a square (written before tuning).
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
# This mission: legs 56.8-63.2 m, heading changes 45-90 deg (none above 90 deg), steepest
#   leg 21.3 deg (climbs and descents of 17-22 m per leg), 1-50 m band; path at least
#   303 m.
name: mixed_altitudes
inlet: [0.0, 0.0, 5.0]
outlet: [40.0, -40.0, 5.0]
targets:
  - position: [0.0, 60.0, 25.0]
  - position: [40.0, 100.0, 8.0]
  - position: [80.0, 60.0, 30.0]
  - position: [80.0, 0.0, 10.0]
altitude: {min: 1.0, max: 50.0}

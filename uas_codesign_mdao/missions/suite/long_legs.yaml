# Mission suite: long_legs.
# Long legs: 250-354 m between two targets, 873 m in all (about 40 s of
# flight at 22 m/s, several times the survey's).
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
# This mission: legs 250.0-353.6 m, heading changes 67-82 deg, steepest leg 1.5 deg, 1-40 m
#   band; path at least 873 m, well inside what 200 s of flight allows.
name: long_legs
inlet: [0.0, 0.0, 5.0]
outlet: [0.0, 700.0, 8.0]
targets:
  - position: [150.0, 200.0, 10.0]
  - position: [-100.0, 450.0, 15.0]
altitude: {min: 1.0, max: 40.0}

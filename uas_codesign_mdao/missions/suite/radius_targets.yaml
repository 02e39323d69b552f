# Mission suite: radius_targets.
# Targets with radii at varied altitudes: radii 2-5 m, targets at 6-20 m,
# the survey's layout climbing and descending between them.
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
# This mission: legs 50.0-89.4 m, heading changes 88-131 deg (each turn above 90 deg is
#   followed by 60 m or more), steepest leg 8.0 deg, 1-40 m band; every target
#   ball (centre +- radius) lies inside the band; path at least 335 m.
name: radius_targets
inlet: [0.0, 0.0, 8.0]
outlet: [0.0, 110.0, 12.0]
targets:
  - {position: [30.0, 40.0, 6.0], radius: 3.0}
  - {position: [-25.0, 85.0, 16.0], radius: 5.0}
  - {position: [-40.0, 25.0, 10.0], radius: 2.0}
  - {position: [40.0, 65.0, 20.0], radius: 4.0}
altitude: {min: 1.0, max: 40.0}

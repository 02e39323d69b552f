# Mission suite: ridge_narrow.
# Terrain: a narrow but resolvable ridge (2.5 m high, 12 m wide,
# clearance 1 m) across the leg from targets[0] to targets[1].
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
# This mission: legs 51.5-78.1 m, heading changes 80-101 deg (the 101 deg turn is
#   followed by 71 m), steepest leg 2.1 deg; the floor over the crest is 4.5 m (targets
#   at 5-6 m); grid spacing h about 2.55 m at 101 points (3.2 m if the path is 25 %
#   longer than the straight legs), dip height h^2 / (4 width^2) = 0.028-0.044 m against
#   0.049 m accepted (1e-3 of the 1-50 m band); path at least 255 m.
name: ridge_narrow
inlet: [0.0, 0.0, 4.0]
outlet: [0.0, 185.0, 4.0]
targets:
  - position: [30.0, 45.0, 6.0]
  - position: [-30.0, 95.0, 6.0]
  - position: [25.0, 140.0, 5.0]
altitude: {min: 1.0, max: 50.0}
terrain:
  clearance: 1.0
  ridges:
    - {start: [-50.0, 70.0], end: [50.0, 70.0], height: 2.5, width: 12.0}

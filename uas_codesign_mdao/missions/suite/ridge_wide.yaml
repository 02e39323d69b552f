# Mission suite: ridge_wide.
# Terrain: a wide ridge (4 m high, 20 m wide, clearance 1 m) across the
# middle leg, resolvable at the default 101 grid points.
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
# This mission: legs 50.0-78.1 m, heading changes 87-109 deg (followed by 53 m or more),
#   steepest leg 3.4 deg; the floor over the crest is 6 m (targets at 6-8 m);
#   the dip between grid points of a path riding the clearance,
#   height h^2 / (4 width^2) with h about the path over 100 (2.6 m), is 0.017 m
#   against the accepted 1e-3 of the 1-40 m band, 0.039 m.
name: ridge_wide
inlet: [0.0, 0.0, 5.0]
outlet: [0.0, 170.0, 5.0]
targets:
  - position: [30.0, 40.0, 8.0]
  - position: [-30.0, 90.0, 8.0]
  - position: [35.0, 130.0, 6.0]
altitude: {min: 1.0, max: 40.0}
terrain:
  clearance: 1.0
  ridges:
    - {start: [-60.0, 65.0], end: [60.0, 65.0], height: 4.0, width: 20.0}

# Mission suite: mixed_legs.
# Short and long legs: 27-32 m legs with small heading changes next to
# 102-175 m legs.
# Flyable by the paper's four named designs (paper coefficient model, paper vehicle
# m = 2.5 kg, default limits): from the steady-flight relations of docs/missions.md,
#   - level flight at alpha_max 15 deg needs at least 13.3-14.2 m/s;
#   - a level turn at bank_max 75 deg held at alpha_max needs 26.1-28.0 m/s and has a
#     radius of 18.7-21.4 m (beyond thrust_max: not sustained);
#   - the tightest sustained turn is 19.9-22.8 m at 20.4-22.0 m/s, so a leg after a
#     heading change of more than 90 deg wants at least a turn diameter, 40-46 m;
#   - the steepest sustained climb at thrust_max 25 N is 18-25 deg at 25 m/s and
#     32-37 deg at 20 m/s (thrust_max > weight 24.5 N: slow climbs are steeper).
# This mission: legs 26.9-174.9 m, heading changes 17-53 deg (the short legs follow turns of
#   17 and 51 deg: a 51 deg turn at the 22.8 m sustained radius moves 8.3 m off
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

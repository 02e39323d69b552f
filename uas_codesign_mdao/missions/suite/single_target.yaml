# Mission suite: single_target.
# One target only, off to one side, then a long leg to the outlet.
# Flyable by the paper's four named designs (paper coefficient model, paper vehicle
# m = 2.5 kg, default limits): from the steady-flight relations of docs/missions.md,
#   - level flight at alpha_max 15 deg needs at least 13.3-14.2 m/s;
#   - a level turn at bank_max 75 deg held at alpha_max needs 26.1-28.0 m/s and has a
#     radius of 18.7-21.4 m (beyond thrust_max: not sustained);
#   - the tightest sustained turn is 19.9-22.8 m at 20.4-22.0 m/s, so a leg after a
#     heading change of more than 90 deg wants at least a turn diameter, 40-46 m;
#   - the steepest sustained climb at thrust_max 25 N is 18-25 deg at 25 m/s and
#     32-37 deg at 20 m/s (thrust_max > weight 24.5 N: slow climbs are steeper).
# This mission: legs 72.1 and 145.6 m, heading change 50 deg, steepest leg 2.4 deg, 1-30 m
#   band; path at least 218 m (the docs: a 100 m mission without targets is
#   hard, one target and 300 m are not).
name: single_target
inlet: [0.0, 0.0, 5.0]
outlet: [0.0, 200.0, 5.0]
targets:
  - position: [40.0, 60.0, 8.0]
altitude: {min: 1.0, max: 30.0}

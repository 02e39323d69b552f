# Mission suite: figure_eight.
# A figure-eight: six targets on a lemniscate 160 m wide (x = 80 sin t,
# y = 40 sin 2t at t = 45 deg steps, the crossing left out), altitudes 8-12 m,
# inlet and outlet either side of the crossing (written before tuning).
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
# This mission: legs 46.4-138.7 m, heading changes 61-97 deg (the 95-97 deg ones
#   followed by 46.4 m legs, just over the 40-44 m turn diameter), steepest leg 3.0 deg,
#   1-30 m band; path at least 490 m.
name: figure_eight
inlet: [-15.0, -15.0, 8.0]
outlet: [15.0, -15.0, 8.0]
targets:
  - position: [56.6, 40.0, 8.0]
  - position: [80.0, 0.0, 10.0]
  - position: [56.6, -40.0, 12.0]
  - position: [-56.6, 40.0, 8.0]
  - position: [-80.0, 0.0, 10.0]
  - position: [-56.6, -40.0, 12.0]
altitude: {min: 1.0, max: 30.0}

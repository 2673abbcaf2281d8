# Volve 15/9-F-9 A, July 2009: the 12 1/4 in hole drilled from the 13 3/8 in shoe at 397 m to
# 848 m MD (8 to 41 deg). For `drillsim calibrate` and `drillsim replay` on
# ../shared/data/volve-drilling/15_9-F-9A (with --survey its trajectory.csv).
# Contains data from the Equinor Volve data set (hole, casing, bit size, mud density).
#
# What no record gives, assumed here and named in the results:
# - the string: a 12 1/4 in PDC bit, 8 in drill collars (60 m), 5 1/2 in HWDP (110 m) and
#   5 1/2 in drill pipe of 36.76 kg/m (the size the 2016 record lists);
# - the mud's Fann readings (a water-based mud of 1.21 sg with PV 20 cP, YP 15 lbf/100ft2),
#   the nozzles (6 x 16/32 in) and no pressure drop over the BHA but the bit's;
# - the hookload channel: a load reading corrected for the sheaves (sheave_efficiency 1.0)
#   with the travelling equipment in it -- the offset the calibration fits;
# - one claystone formation whose strength the calibration replaces by the drillability log.
version: 1
name: volve-f9a
description: Volve 15/9-F-9 A 12 1/4 in section of 2009, from the 13 3/8 in shoe at 397 m.
well:
  kickoff_md: 450 m
  dls_max: 4 deg/30m
  hold_after: 10 m
  targets:
    - {name: TD, tvd: 1013 m, north: -445 m, east: -70 m, radius: 50 m}
hole:
  - {name: 13 3/8 in casing, top: 0 m, bottom: 397 m, diameter: 0.31496 m, cased: true, friction: 0.25}
  - {name: 12 1/4 in open hole, top: 397 m, bottom: 1300 m, diameter: 12.25 in, cased: false, friction: 0.30}
formations:
  - {name: Hordaland claystone, top_tvd: 0 m, rock: claystone, ucs: 20 MPa, friction_angle: 24 deg, pore_gradient: 1.03 sg, fracture_gradient: 1.6 sg, aggressiveness: 1.0}
drill_string:
  bha: {type: rss}
  components:
    - {kind: bit, name: 12 1/4 in PDC bit, od: 12.25 in, id: 3 in, length: 0.4 m, linear_weight: 300 lbf/ft}
    - {kind: collar, name: 8 in drill collars, od: 8 in, id: 2.8125 in, length: 60 m, linear_weight: 147 lbf/ft}
    - {kind: hwdp, name: 5 1/2 in HWDP, od: 5.5 in, id: 3.375 in, length: 110 m, linear_weight: 57 lbf/ft, tool_joint_od: 7 in, tool_joint_length: 1.2 m}
    - {kind: drill_pipe, name: 5 1/2 in drill pipe, od: 0.1397 m, id: 0.1238 m, length: 1300 m, linear_weight: 36.76 kg/m, tool_joint_od: 7 in, tool_joint_length: 0.8 m}
bit: {diameter: 12.25 in, nozzles: [16/32 in, 16/32 in, 16/32 in, 16/32 in, 16/32 in, 16/32 in]}
mud: {density: 1.21 sg, fann: {600: 55, 300: 35, 200: 28, 100: 20, 6: 8, 3: 7}}
rig:
  drawworks: {sheave_efficiency: 1.0}
roadmap:
  - {from_md: 0 m, wob: 8 t, rpm: 136, flow_rate: 3450 L/min, rop_max: 60 m/h}

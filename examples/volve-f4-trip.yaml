# Volve 15/9-F-4, October 2016: one string -- 2,054 m of 7 in tubing below 5 1/2 in drill pipe --
# run in and pulled out in the 9 5/8 in casing at 26-27 deg, the well full of sea water.
# For `drillsim calibrate` on ../shared/data/volve-drilling/15_9-F-4 (with --survey its
# trajectory.csv). Contains data from the Equinor Volve data set (the hole and the string sizes).
#
# What the data do not record, assumed here and named in the calibration's output:
# - the tubing's weight: 29 lbf/ft (7 in, ID 0.1575 m, the nominal weight of that wall) and
#   the drill pipe's 36.76 kg/m (the 5 1/2 in pipe listed elsewhere in Volve), couplings and
#   tool joints 7.7 in and 7 in OD;
# - the hookload channel: a load reading corrected for the sheaves (sheave_efficiency 1.0)
#   with the travelling equipment in it -- the offset the calibration fits;
# - the plan and below are placeholders: the well's path comes from its survey.
version: 1
name: volve-f4-trip
description: Volve 15/9-F-4 trips of 2016 in 9 5/8 in casing, 7 in tubing below 5 1/2 in drill pipe.
well:
  kickoff_md: 380 m
  dls_max: 3 deg/30m
  hold_after: 10 m
  targets:
    - {name: TD, tvd: 3138 m, north: -884 m, east: 604 m, radius: 50 m}
hole:
  - {name: riser, top: 0 m, bottom: 20 m, diameter: 0.508 m, cased: true, friction: 0.25}
  - {name: 10 3/4 in casing, top: 20 m, bottom: 593 m, diameter: 0.24536 m, cased: true, friction: 0.25}
  - {name: 9 5/8 in casing, top: 593 m, bottom: 2630 m, diameter: 0.21679 m, cased: true, friction: 0.25}
  - {name: 7 in open hole, top: 2630 m, bottom: 3700 m, diameter: 0.1778 m, cased: false, friction: 0.30}
formations:
  - {name: Hordaland, top_tvd: 0 m, rock: claystone, ucs: 30 MPa, pore_gradient: 1.0 sg, fracture_gradient: 1.6 sg}
drill_string:
  bha: {type: rss}
  components:
    - {kind: bit, name: tubing shoe, od: 0.1778 m, id: 0.1575 m, length: 0.5 m, linear_weight: 29 lbf/ft}
    - {kind: bha, name: 7 in tubing, od: 0.1778 m, id: 0.1575 m, length: 2053.5 m, linear_weight: 29 lbf/ft, tool_joint_od: 7.7 in, tool_joint_length: 0.3 m}
    - {kind: drill_pipe, name: 5 1/2 in drill pipe, od: 0.1397 m, id: 0.1238 m, length: 1700 m, linear_weight: 36.76 kg/m, tool_joint_od: 7 in, tool_joint_length: 0.8 m}
bit: {diameter: 0.1778 m, nozzles: [16/32 in, 16/32 in, 16/32 in]}
mud: {density: 1.025 sg}
rig:
  drawworks: {sheave_efficiency: 1.0}
roadmap:
  - {from_md: 0 m, wob: 2 t, rpm: 60, flow_rate: 1000 L/min, rop_max: 10 m/h}  # not used by a calibration

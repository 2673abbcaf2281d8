# A deviated well for calibration tests: 45 deg through the 9 5/8 in casing, so that drag shows
# in the hookload both in casing and in the 8 1/2 in open hole below the shoe.
version: 1
name: deviated
description: 150 m of 8 1/2 in hole below a 9 5/8 in shoe at 1,520 m MD, 50 deg through the casing.
well:
  kickoff_md: 300 m
  dls_max: 3 deg/30m
  hold_after: 10 m
  targets:
    - {name: T1, tvd: 1250 m, north: 900 m, east: 0 m, radius: 15 m}
hole:
  - {name: 9 5/8 in casing, top: 0 m, bottom: 1520 m, diameter: 8.681 in, cased: true, friction: 0.20}
  - {name: 8 1/2 in open hole, top: 1520 m, bottom: 1800 m, diameter: 8.5 in, cased: false, friction: 0.35}
formations:
  - {name: Shale, top_tvd: 0 m, rock: shale, ucs: 12 MPa, friction_angle: 20 deg, pore_gradient: 1.03 sg, fracture_gradient: 1.6 sg, aggressiveness: 1.3}
drill_string:
  bha: {type: rss}
  components:
    - {kind: bit, od: 8.5 in, id: 2 in, length: 0.3 m, linear_weight: 150 lbf/ft}
    - {kind: rss, od: 6.75 in, id: 2.25 in, length: 4.5 m, linear_weight: 100 lbf/ft}
    - {kind: mwd, od: 6.75 in, id: 2.8125 in, length: 18 m, linear_weight: 100 lbf/ft}
    - {kind: collar, od: 6.5 in, id: 2.8125 in, length: 56 m, linear_weight: 91 lbf/ft}
    - {kind: drill_pipe, name: 5 in 19.5 ppf S-135, od: 5 in, id: 4.276 in, length: 1800 m, linear_weight: 22.6 lbf/ft, tool_joint_od: 6.625 in, tool_joint_id: 3.25 in, tool_joint_length: 0.8 m, grade: S-135, tool_joint_makeup_torque: 30700 ft*lbf}
bit: {diameter: 8.5 in, nozzles: [14/32 in, 14/32 in, 14/32 in, 14/32 in, 14/32 in]}
mud: {density: 1.2 sg}
roadmap:
  - {from_md: 0 m, wob: 10 t, rpm: 150, flow_rate: 2200 L/min, rop_max: 60 m/h}

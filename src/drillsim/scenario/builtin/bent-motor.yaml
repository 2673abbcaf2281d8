# The default well drilled with a 1.5 deg bent motor: slide to steer, rotate to hold.
version: 1
name: bent-motor
description: >-
  The default well with a 1.5 deg bent motor instead of the RSS: slide to steer, rotate to
  hold. 3D directional well, 3,324 m MD: kick-off at 600 m, build and turn to 37 deg, a second
  build and turn to 61 deg, then a drop towards vertical into the third target. The 8 1/2 in
  section is drilled from the 9 5/8 in shoe at 1,200 m with the motor through four formations.
well:
  kickoff_md: 600 m
  dls_max: 3 deg/30m
  hold_after: 60 m
  targets:
    - {name: T1, tvd: 1500 m, north: 500 m, east: 200 m, radius: 15 m}
    - {name: T2, tvd: 2050 m, north: 1250 m, east: 650 m, radius: 15 m}
    - {name: T3, tvd: 2500 m, north: 1500 m, east: 800 m, radius: 15 m}
hole:
  - {name: 9 5/8 in 47 ppf casing, top: 0 m, bottom: 1200 m, diameter: 8.681 in, cased: true, friction: 0.22}
  - {name: 8 1/2 in open hole, top: 1200 m, bottom: 3400 m, diameter: 8.5 in, cased: false, friction: 0.30}
formations:
  - {name: Nordland shale, top_tvd: 0 m, rock: shale, ucs: 15 MPa, friction_angle: 20 deg, pore_gradient: 1.03 sg, fracture_gradient: 1.55 sg, aggressiveness: 1.2, abrasiveness: 0.5}
  - {name: Hordaland claystone, top_tvd: 800 m, rock: claystone, ucs: 30 MPa, friction_angle: 24 deg, pore_gradient: 1.05 sg, fracture_gradient: 1.65 sg, aggressiveness: 1.0, abrasiveness: 0.8, walk_rate: 0.2 deg/30m}
  - {name: Balder tuff, top_tvd: 1600 m, rock: tuff, ucs: 55 MPa, friction_angle: 30 deg, pore_gradient: 1.08 sg, fracture_gradient: 1.75 sg, aggressiveness: 0.8, abrasiveness: 1.5, walk_rate: -0.3 deg/30m}
  - {name: Heimdal sandstone, top_tvd: 2100 m, rock: sandstone, ucs: 70 MPa, friction_angle: 34 deg, pore_gradient: 1.15 sg, fracture_gradient: 1.85 sg, aggressiveness: 0.9, abrasiveness: 2.5, walk_rate: 0.4 deg/30m}
drill_string:
  bha: {type: bent_motor, bend_angle: 1.5 deg, bit_to_bend: 1.8 m, bend_to_stabilizer: 5.5 m, rev_per_volume: 0.16 rev/gal, max_flow: 2650 L/min, max_dp: 750 psi, max_torque: 8000 ft.lbf, stall_dp: 1350 psi, toolface_lag: 30 s}
  components:   # from the bit up
    - {kind: bit, name: 8 1/2 in PDC bit, od: 8.5 in, id: 2 in, length: 0.3 m, linear_weight: 150 lbf/ft}
    - {kind: motor, name: 6 3/4 in 7/8 bent motor, od: 6.75 in, id: 2.25 in, length: 8.5 m, linear_weight: 100 lbf/ft}
    - {kind: mwd, name: MWD/LWD, od: 6.75 in, id: 2.8125 in, length: 18 m, linear_weight: 100 lbf/ft}
    - {kind: collar, name: 6 1/2 in drill collars, od: 6.5 in, id: 2.8125 in, length: 56 m, linear_weight: 91 lbf/ft}
    - {kind: hwdp, name: 5 in HWDP, od: 5 in, id: 3 in, length: 140 m, linear_weight: 49.3 lbf/ft, tool_joint_od: 6.625 in, tool_joint_length: 1.2 m}
    - {kind: drill_pipe, name: 5 in 19.5 ppf S-135, od: 5 in, id: 4.276 in, length: 3300 m, linear_weight: 22.6 lbf/ft, tool_joint_od: 6.625 in, tool_joint_id: 3.25 in, tool_joint_length: 0.8 m, grade: S-135, tool_joint_makeup_torque: 30700 ft*lbf}
bit:
  diameter: 8.5 in
  aggressiveness: 0.8
  efficiency: 0.35
  nozzles: [13/32 in, 13/32 in, 13/32 in, 13/32 in, 13/32 in]
mud:
  density: 1.25 sg
  fann: {600: 55, 300: 35, 200: 28, 100: 20, 6: 8, 3: 7}
roadmap:   # the driller's parameters by depth
  # a 1.5 deg bent housing is rotated at no more than 80 rev/min; the dP limit sits below the
  # motor's 750 psi rating
  - {from_md: 0 m, wob: 12 t, rpm: 60, flow_rate: 2200 L/min, wob_min: 6 t, wob_max: 18 t, rpm_min: 40, rpm_max: 80, rop_max: 60 m/h, dp_max: 650 psi}
  - {from_md: 1900 m, wob: 15 t, rpm: 60, flow_rate: 2200 L/min, wob_min: 8 t, wob_max: 20 t, rpm_min: 40, rpm_max: 80, rop_max: 60 m/h, dp_max: 650 psi}
  - {from_md: 2700 m, wob: 17 t, rpm: 60, flow_rate: 2100 L/min, wob_min: 8 t, wob_max: 22 t, rpm_min: 40, rpm_max: 80, rop_max: 50 m/h, dp_max: 650 psi}
sensors:
  mwd_bit_to_sensor: 12 m
  survey_interval: 28.5 m
simulation:
  dt: 1 s
  seed: 1

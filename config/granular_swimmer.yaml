# GeometricSystemPlotter's three-link granular swimmer: a body in sand, whose local
# connection nobody can write down, measured and shipped by sysplotter as
# measured/Granular_Local_Connection_Matrix.mat (unedited; source and licence in
# measured/SOURCES.md).  physics.model table reads it as sysplotter's
# sysf_three_link_granular.m does: A = -(the measured field), x and y in body
# lengths (table_length_scale 1/3 for its three unit links: here links of 1/3 m, a
# body 1 m long), averaged over its three_link symmetry, expressed in the middle
# link's frame (sysplotter's baseframe center, our centered).  Shapes off its grid,
# +-2.5 rad in each joint, are dropped (outside_grid); the driver's circle of
# radius 1.5 rad keeps well inside it.
#   python -m planar_kinematics.demo --config config/granular_swimmer.yaml
#   planar_kinematics_gait --params config/granular_swimmer.yaml --amplitude 1.5
/**:
  ros__parameters:
    chain:
      link_names: [link1, link2, link3]
      link_lengths: [0.3333333333333333, 0.3333333333333333, 0.3333333333333333]
      joint_names: [alpha1, alpha2]
      joint_types: [revolute, revolute]
      base: mobile
      base_link: link2
    body_frame:
      type: centered
      name: body
    twist:
      source: connection
    physics:
      model: table
      connection_table: measured/Granular_Local_Connection_Matrix.mat
      table_length_scale: 0.3333333333333333
      table_symmetry: three_link
      table_interpolation: linear
    odometry:
      enabled: true
      world_frame: odom
    publish:
      frames: [proximal, medial, distal]
      connection: true
gait_driver:
  ros__parameters:
    amplitude: 1.5
    phase: 1.5707963267948966

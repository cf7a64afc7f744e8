# The three-link kinematic snake: each link rides on a passive wheel pair at its
# midpoint that cannot slip sideways (physics.model wheeled), so the shape alone
# fixes the body velocity, xi_b = -A(r) r_dot.  The straight snake, and every
# shape with alpha1 = alpha2 for equal links, is singular (the three axles meet
# in one point or are parallel): the node publishes nothing there and says so.
# The driver's loop below keeps off that line (alpha1 - alpha2 >= 0.69 rad).
#   python -m planar_kinematics.demo --config config/kinematic_snake.yaml
#   planar_kinematics_gait --params config/kinematic_snake.yaml --amplitude 0.5 --offset 0.7 -0.7
/**:
  ros__parameters:
    chain:
      link_names: [link1, link2, link3]
      link_lengths: [1.0, 1.0, 1.0]
      joint_names: [alpha1, alpha2]
      joint_types: [revolute, revolute]
      base: mobile
      base_link: link2
    body_frame:
      type: com_mean
      name: body
    twist:
      source: connection
    physics:
      model: wheeled
      wheels: [link1, link2, link3]
    odometry:
      enabled: true
      world_frame: odom
    publish:
      frames: [proximal, medial, distal]
      connection: true
gait_driver:
  ros__parameters:
    amplitude: 0.5
    offset: [0.7, -0.7]

# The notes' three-link system as a swimmer in a viscous fluid: no body twist
# sensor, xi_b = -A(r) r_dot from resistive force theory (twist.source
# connection), odometry on, the local connection and the power published.
# make demo runs this file with the serpenoid gait driver.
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
      model: viscous
      drag_coefficient: 1.0
      drag_ratio: 2.0
    odometry:
      enabled: true
      world_frame: odom
    publish:
      frames: [proximal, medial, distal]
      connection: true
      power: true

# A free-floating three-link chain in vacuum (a space robot, a falling cat): no
# body twist sensor, zero total momentum, xi_b = -A(r) r_dot from the locked
# inertia (physics.model floating).  A shape loop off the straight shape turns
# it round while its centre of mass stays put: about +0.106 rad (6.1 deg) per
# cycle with the driver's gait below; a loop centred on the straight shape turns
# it by nothing (A_theta(-r) = A_theta(r)).
#   python -m planar_kinematics.demo --config config/floating_three_link.yaml
#   planar_kinematics_gait --params config/floating_three_link.yaml --offset 0.8 0.8
/**:
  ros__parameters:
    chain:
      link_names: [link1, link2, link3]
      link_lengths: [1.0, 1.0, 1.0]
      link_masses: [1.0, 1.0, 1.0]
      link_inertias: [0.0833, 0.0833, 0.0833]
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
      model: floating
    odometry:
      enabled: true
      world_frame: odom
    publish:
      frames: [proximal, medial, distal]
      connection: true
      kinetic_energy: true
gait_driver:
  ros__parameters:
    amplitude: 0.8
    offset: [0.8, 0.8]

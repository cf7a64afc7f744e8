# A three-link swimmer in an ideal fluid (high Reynolds number, no viscosity):
# zero total momentum of the links and the fluid they carry along, each link an
# ellipse (semi-axes L/2 and 0.1 L/2) with its added mass (physics.model
# perfect_fluid).  1 kg links in a fluid of planar density 12.7 kg/m^2 are about
# neutrally buoyant (the ellipse's area pi a b = 0.0785 m^2).  The serpenoid
# gait swims it about 0.65 m per cycle.
#   python -m planar_kinematics.demo --config config/ideal_fluid_swimmer.yaml
#   planar_kinematics_gait --params config/ideal_fluid_swimmer.yaml
/**:
  ros__parameters:
    chain:
      link_names: [link1, link2, link3]
      link_lengths: [1.0, 1.0, 1.0]
      link_masses: [1.0, 1.0, 1.0]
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
      model: perfect_fluid
      fluid_density: 12.7
      link_aspect_ratio: 0.1
    odometry:
      enabled: true
      world_frame: odom
    publish:
      frames: [proximal, medial, distal]
      connection: true
      kinetic_energy: true

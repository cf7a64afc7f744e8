# A 10-link serpenoid snake with equal links (0.1 m each, 1 kg/m), revolute
# joints, the middle link (ceil(N/2) = link5) as base, com_mean body frame.
/**:
  ros__parameters:
    chain:
      link_names: [link1, link2, link3, link4, link5, link6, link7, link8, link9, link10]
      link_lengths: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
      link_masses: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
      joint_names: [joint1, joint2, joint3, joint4, joint5, joint6, joint7, joint8, joint9]
      base: mobile
    body_frame:
      type: com_mean
      name: body
    publish:
      frames: [medial]

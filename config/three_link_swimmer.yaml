# The notes' three-link system (Hatton & Choset, ch. 2): equal links, two
# revolute joints, the middle link as base, the centre-of-mass / mean-orientation
# body frame.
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
      input_frame: base
      timeout: 0.5
    publish:
      frames: [proximal, medial, distal]

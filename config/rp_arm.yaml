# The notes' fixed RP arm: a revolute joint alpha at the fixed frame, then a
# prismatic joint delta between the two links (xi_h2 = (delta_dot,
# (l1 + delta + l2) alpha_dot, alpha_dot)).
/**:
  ros__parameters:
    chain:
      link_names: [link1, link2]
      link_lengths: [1.0, 0.5]
      joint_names: [alpha, delta]
      joint_types: [revolute, prismatic]
      base: fixed
      base_pose: [0.0, 0.0, 0.0]
    body_frame:
      type: link
      link: link2
      point: distal
      name: tool
    publish:
      frames: [medial, distal]

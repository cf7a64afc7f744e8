"""
The chains the tests run on, as node parameters, each written once.

A test module that needs more settings adds them to a copy:
``dict(THREE_LINK, **{'odometry.enabled': True})``.  The values are plain
choices (no reference derives from them); what a test checks comes from its
oracle.

- :data:`THREE_LINK`: the seeds' three-link chain of unit links, mobile;
- :data:`UNEQUAL_THREE`: the three-link chain on unequal links (1.0, 0.8, 1.2), based
  on link2;
- :data:`TAIL_MID_HEAD`: three short links (0.3, 0.4, 0.5), mobile;
- :data:`FOUR_LINK`: four unequal links s1..s4, mobile;
- :data:`FIVE_LINK`: five unequal links, mobile;
- :data:`TWO_LINK_ARM`: two links on a fixed base;
- :data:`FIXED_RP`: the notes' RP arm (a revolute, then a prismatic joint) on a
  fixed, placed base, its body frame at link2's distal end (the tool);
- :data:`FIXED_RP_TOOL`: the same with that body frame named tool;
- :data:`SWIMMER`: a three-link swimmer answering through the viscous connection;
- :data:`UNEQUAL_SWIMMER`: the same joints on unequal links (0.5, 0.8, 0.6);
- :data:`U_CHAIN`: long end links on a short middle one (3, 1, 3) with the
  principal_axes body frame: at (pi/2, pi/2) a U, whose ends lie across the
  major axis, so the frame is undefined there.
"""

THREE_LINK = {
    'chain.link_names': ['link1', 'link2', 'link3'],
    'chain.link_lengths': [1.0, 1.0, 1.0],
    'chain.joint_names': ['alpha1', 'alpha2'],
}

UNEQUAL_THREE = dict(THREE_LINK, **{'chain.link_lengths': [1.0, 0.8, 1.2],
                                    'chain.base_link': 'link2'})

TAIL_MID_HEAD = {
    'chain.link_names': ['tail', 'mid', 'head'],
    'chain.link_lengths': [0.3, 0.4, 0.5],
    'chain.joint_names': ['a1', 'a2'],
}

FOUR_LINK = {
    'chain.link_names': ['s1', 's2', 's3', 's4'],
    'chain.link_lengths': [0.5, 0.75, 0.4, 0.9],
    'chain.joint_names': ['j1', 'j2', 'j3'],
}

FIVE_LINK = {
    'chain.link_names': ['l1', 'l2', 'l3', 'l4', 'l5'],
    'chain.link_lengths': [0.5, 0.7, 0.4, 0.9, 0.3],
    'chain.joint_names': ['q1', 'q2', 'q3', 'q4'],
}

TWO_LINK_ARM = {
    'chain.link_names': ['a', 'b'], 'chain.link_lengths': [1.0, 0.5],
    'chain.joint_names': ['alpha1', 'alpha2'], 'chain.base': 'fixed',
}

FIXED_RP = {
    'chain.link_names': ['link1', 'link2'],
    'chain.link_lengths': [1.0, 0.5],
    'chain.joint_names': ['alpha', 'delta'],
    'chain.joint_types': ['revolute', 'prismatic'],
    'chain.base': 'fixed',
    'chain.base_pose': [0.3, -0.2, 0.5],
    'body_frame.type': 'link', 'body_frame.link': 'link2', 'body_frame.point': 'distal',
    'publish.frames': ['medial', 'distal'],
}

FIXED_RP_TOOL = dict(FIXED_RP, **{'body_frame.name': 'tool'})

SWIMMER = {
    'chain.link_names': ['tail', 'middle', 'head'],
    'chain.link_lengths': [0.3, 0.4, 0.3],
    'chain.joint_names': ['alpha1', 'alpha2'],
    'twist.source': 'connection',
}

UNEQUAL_SWIMMER = dict(SWIMMER, **{'chain.link_lengths': [0.5, 0.8, 0.6]})

U_CHAIN = {
    'chain.link_names': ['tail', 'middle', 'head'], 'chain.link_lengths': [3.0, 1.0, 3.0],
    'chain.joint_names': ['j1', 'j2'], 'chain.base_link': 'middle',
    'body_frame.type': 'principal_axes',
}

"""The parameters that turn every output of the node on (one place for the tests)."""

EVERY_OUTPUT = {
    'publish.frames': ['proximal', 'medial', 'distal'],
    'odometry.enabled': True,
    'publish.link_poses': True,
    'publish.markers': True,
    'publish.jacobians': True,
    'publish.aggregate': True,
    'tf.enabled': True,
    'twist.covariance': True,
    'joint_states.velocity_variance': [0.01],
    'publish.connection': True,
    'publish.power': True,
}

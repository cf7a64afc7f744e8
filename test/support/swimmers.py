"""Viscous swimmers for the curvature and gait-optimisation tests, built from parameter values."""

from planar_kinematics.pipeline.config.parameters import build_config


def swimmer_values(lengths=(1.0, 1.0, 1.0), base_link=1, kind='centered', types=None,
                   drag_ratio=2.0):
    """Return the parameter values of a viscous swimmer (twist.source connection)."""
    N = len(lengths)
    return {
        'chain.link_names': [f'l{i}' for i in range(N)],
        'chain.link_lengths': list(lengths),
        'chain.joint_names': [f'j{i}' for i in range(N - 1)],
        'chain.joint_types': list(types or ['revolute'] * (N - 1)),
        'chain.base': 'mobile', 'chain.base_link': f'l{base_link}',
        'body_frame.type': kind, 'body_frame.link': 'l0',
        'twist.source': 'connection', 'physics.model': 'viscous',
        'physics.drag_ratio': drag_ratio}


def swimmer_config(*args, **kwargs):
    """Return the swimmer_values' :class:`~planar_kinematics.pipeline.config.parameters.Config`."""
    return build_config(swimmer_values(*args, **kwargs))

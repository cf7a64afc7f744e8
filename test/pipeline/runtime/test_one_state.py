"""
One kinematic state per message: with every output on, a JointState propagates the chain once.

Every entry point that computes poses from joint values (Kernels.propagate,
the single-configuration path; Kernels.planar, half_angles, i_medial, the
batch path; and the readable formulation's Chain.compose_frames and
Chain.jacobians) is wrapped and counted while the pipeline takes JointStates
(f1b8f46 ran ten to twelve per message); the outputs are checked to be there, so that the
count is of a real update.
"""

import numpy as np
from planar_kinematics.core.chain import Chain
from planar_kinematics.core.kernels import Kernels
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.config.schema import EVERY_OUTPUT
from planar_kinematics.pipeline.runtime.update import Pipeline, PUBLISHED
import pytest

ENTRY_POINTS = {Kernels: ('propagate', 'planar', 'half_angles', 'i_medial'),
                Chain: ('compose_frames', 'jacobians')}
ONCE = {'propagate': 1, 'planar': 0, 'half_angles': 0, 'i_medial': 0, 'compose_frames': 0,
        'jacobians': 0}
SNAKE = {
    'chain.link_names': ['l1', 'l2', 'l3', 'l4', 'l5'],
    'chain.link_lengths': [0.5, 0.75, 0.4, 0.9, 0.6],
    'chain.joint_names': ['j1', 'j2', 'j3', 'j4'],
    'chain.joint_types': ['revolute', 'prismatic', 'revolute', 'revolute'],
    'body_frame.offset': [0.1, -0.05, 0.3],
}
EVERYTHING = dict(EVERY_OUTPUT, **{'publish.representation': 'spatial'})


@pytest.fixture
def counted(monkeypatch):
    """Count the calls of every kernel entry point that computes poses."""
    calls = dict.fromkeys(ONCE, 0)
    for cls, names in ENTRY_POINTS.items():
        for name in names:
            real = getattr(cls, name)

            def wrapped(self, *args, _real=real, _name=name, **kwargs):
                calls[_name] += 1
                return _real(self, *args, **kwargs)
            monkeypatch.setattr(cls, name, wrapped)
    return calls


@pytest.mark.parametrize('extra', [
    {},
    {'twist.input_frame': 'body'},
    {'twist.source': 'connection', 'twist.covariance': False},
    {'body_frame.type': 'centered', 'chain.base_link': 'l1'},
    {'body_frame.type': 'principal_axes', 'twist.input_frame': 'body'},
    {'body_frame.type': 'principal_axes', 'twist.source': 'connection',
     'twist.covariance': False},
], ids=['base_input', 'body_input', 'connection', 'centered', 'principal_axes',
        'principal_axes_connection'])
def test_every_output_on_propagates_the_chain_once_per_message(counted, extra):
    config = build_config({**SNAKE, **EVERYTHING, **extra})
    pipeline = Pipeline(config)
    rng = np.random.default_rng(3)
    names = list(config.chain.joint_names)
    covariance = (0.01 * np.eye(6)).ravel().tolist()
    for k in range(5):
        t = 1.0 + 0.01 * k
        assert pipeline.body_twist(t, rng.normal(size=3).tolist(), covariance) is None
        before = dict(counted)
        update = pipeline.joint_state(t, names, rng.uniform(-0.8, 0.8, 4).tolist(),
                                      rng.normal(size=4).tolist())
        assert update.outcome == PUBLISHED, update.reason
        # Every output is there (the first stamp only starts the odometry).
        assert all(x is not None for x in update.links)
        assert update.poses is not None and update.connection is not None
        assert update.power is not None and update.world.jacobians is not None
        assert (update.covariances is not None) == config.twist.covariance
        if k:
            assert update.world.twists is not None and update.world.pose is not None
        spent = {name: counted[name] - before[name] for name in ONCE}
        assert spent == ONCE, spent

"""
Property test of the pipeline: random input streams, every output on.

Hypothesis streams (support/fuzz.py) random JointState and TwistStamped messages (random subsets
of the chain's joints, unknown and duplicate names, wrong lengths, NaN, +-inf,
1e308, denormals; zero, negative, repeated, decreasing and huge stamps)
interleaved with good messages (a twist and a full JointState with
velocities, stamped a little after the previous good one) through
:class:`~planar_kinematics.pipeline.runtime.update.Pipeline`, and asserts: no exception,
nothing non-finite in any published update, and every good message answered
and equal to a fresh pipeline fed only that message's state.  At least 10^4
messages in all; on failure hypothesis prints the seed and the shrunk stream.
"""

from hypothesis import given, HealthCheck, settings
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.runtime import update as pl
from support.chains import FIVE_LINK
from support.fuzz import assert_equal_history_free, assert_finite, GOOD_COVARIANCE, stream

CHAIN = dict(FIVE_LINK, **{
    'chain.joint_types': ['revolute', 'prismatic', 'revolute', 'revolute'],
    'odometry.enabled': True, 'publish.link_poses': True, 'publish.markers': True,
    'publish.jacobians': True, 'publish.aggregate': True, 'tf.enabled': True,
    'publish.frames': ['proximal', 'medial', 'distal'],
})
CONFIGS = {
    'body': CHAIN,
    'world_aligned': dict(CHAIN, **{'publish.representation': 'world_aligned',
                                    'body_frame.type': 'centered'}),
    'spatial_no_odometry': dict(CHAIN, **{'publish.representation': 'spatial',
                                          'odometry.enabled': False,
                                          'twist.input_frame': 'body'}),
    'principal_axes': dict(CHAIN, **{'body_frame.type': 'principal_axes',
                                     'twist.input_frame': 'body'}),
    'covariance': dict(CHAIN, **{'twist.covariance': True,
                                 'joint_states.velocity_variance': [0.01],
                                 'odometry.pose_covariance_diagonal': [0.1] * 6}),
}
JOINTS = CHAIN['chain.joint_names']
EXAMPLES = 40   # per configuration and round; rounds until 10^4 messages
MESSAGES = 10 ** 4


def test_random_streams_never_raise_never_publish_non_finite():
    counted = [0]

    def check(config):
        representation = config.publish.representation

        @settings(max_examples=EXAMPLES, deadline=None, print_blob=True,
                  suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                         HealthCheck.large_base_example])
        @given(stream())
        def run(events):
            p = pl.Pipeline(config)
            for event in events:
                if event[0] == 'twist':
                    _, t, xi, covariance = event
                    p.body_twist(t, xi, covariance)
                    counted[0] += 1
                    continue
                if event[0] == 'joints':
                    update = p.joint_state(*event[1:])
                    counted[0] += 1
                else:
                    _, t, r, r_dot, xi = event
                    assert p.body_twist(t, xi, GOOD_COVARIANCE) is None
                    update = p.joint_state(t, JOINTS, r, r_dot)
                    counted[0] += 2
                    assert update.outcome == pl.PUBLISHED, (update.outcome, update.reason)
                    fresh = pl.Pipeline(config)
                    fresh.body_twist(t, xi, GOOD_COVARIANCE)
                    expected = fresh.joint_state(t, JOINTS, r, r_dot)
                    assert_equal_history_free(update, expected, representation)
                assert update.outcome in (pl.PUBLISHED, pl.DROPPED, pl.WAITING, pl.STALE,
                                          pl.STALE_JOINTS, pl.SKIPPED, pl.NON_FINITE, pl.IGNORED)
                if update.outcome == pl.PUBLISHED:
                    assert_finite(tuple(update))
                    assert pl.non_finite(update) is None
        run()

    configs = [build_config(params) for _, params in sorted(CONFIGS.items())]
    while counted[0] < MESSAGES:
        for config in configs:
            check(config)
    assert counted[0] >= MESSAGES

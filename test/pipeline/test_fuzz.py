"""
Property test of the pipeline (issue 9, point 4): random input streams, every output on.

Hypothesis streams random JointState and TwistStamped messages (random subsets
of the chain's joints, unknown and duplicate names, wrong lengths, NaN, +-inf,
1e308, denormals; zero, negative, repeated, decreasing and huge stamps)
interleaved with good messages (a twist and a full JointState with
velocities, stamped a little after the previous good one) through
:class:`~planar_kinematics.pipeline.update.Pipeline`, and asserts: no exception,
nothing non-finite in any published update, and every good message answered
and equal to a fresh pipeline fed only that message's state.  At least 10^4
messages in all; on failure hypothesis prints the seed and the shrunk stream.
"""

import math

from hypothesis import given, HealthCheck, settings, strategies as st
import numpy as np
from planar_kinematics.pipeline import update as pl
from planar_kinematics.pipeline.parameters import build_config

CHAIN = {
    'chain.link_names': ['l1', 'l2', 'l3', 'l4', 'l5'],
    'chain.link_lengths': [0.5, 0.7, 0.4, 0.9, 0.3],
    'chain.joint_names': ['q1', 'q2', 'q3', 'q4'],
    'chain.joint_types': ['revolute', 'prismatic', 'revolute', 'revolute'],
    'odometry.enabled': True, 'publish.link_poses': True, 'publish.markers': True,
    'publish.jacobians': True, 'publish.aggregate': True, 'tf.enabled': True,
    'publish.frames': ['proximal', 'medial', 'distal'],
}
CONFIGS = {
    'body': CHAIN,
    'world_aligned': dict(CHAIN, **{'publish.representation': 'world_aligned',
                                    'body_frame.type': 'centered'}),
    'spatial_no_odometry': dict(CHAIN, **{'publish.representation': 'spatial',
                                          'odometry.enabled': False,
                                          'twist.input_frame': 'body'}),
    'covariance': dict(CHAIN, **{'twist.covariance': True,
                                 'joint_states.velocity_variance': [0.01],
                                 'odometry.pose_covariance_diagonal': [0.1] * 6}),
}
GOOD_COVARIANCE = [0.0] * 36
for _k in (0, 7, 35):
    GOOD_COVARIANCE[_k] = 0.04
JOINTS = CHAIN['chain.joint_names']
NAMES = JOINTS + ['unknown', 'gripper']
EXAMPLES = 40   # per configuration and round; rounds until 10^4 messages
MESSAGES = 10 ** 4
# Fields of a published update that do not depend on the history (odometry pose).
HISTORY_FREE = ('xi_beta', 'links_beta', 'jacobians')

NASTY = st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -1.5e308, 1e306, 5e-324,
                         -5e-324, 1e100, 1e101, 0.0, -0.0, 2.2250738585072014e-308])
VALUE = st.one_of(NASTY, st.floats(-4.0, 4.0),
                  st.floats(allow_nan=True, allow_infinity=True))
MODERATE = st.floats(-1.5, 1.5)


@st.composite
def bad_message(draw, last, next_good):
    """Return ('joints', t, names, positions, velocities) or ('twist', t, xi), mostly bad."""
    t = draw(st.one_of(
        st.just(last),                                   # repeated
        st.floats(last - 0.9, last),                     # slightly out of order
        st.floats(last, next_good, exclude_max=True),    # in between
        st.sampled_from([0.0, -5.0, -1e-9, 1e9, 2.0 ** 31, 1e300, math.nan, math.inf,
                         -math.inf, 5e-324]),
        st.floats(0.0, last)))                           # decreasing, far back
    if draw(st.booleans()):
        covariance = draw(st.one_of(st.none(), st.just(GOOD_COVARIANCE),
                                    st.lists(VALUE, min_size=36, max_size=36),
                                    st.lists(VALUE, max_size=40)))
        return ('twist', t, (draw(VALUE), draw(VALUE), draw(VALUE)), covariance)
    names = draw(st.lists(st.sampled_from(NAMES), max_size=7))
    n = len(names)
    positions = draw(st.one_of(st.lists(VALUE, min_size=n, max_size=n),
                               st.lists(VALUE, max_size=7)))
    velocities = draw(st.one_of(st.just([]), st.lists(VALUE, min_size=n, max_size=n),
                                st.lists(VALUE, max_size=7)))
    return ('joints', t, names, positions, velocities)


@st.composite
def stream(draw, joints=4, events_between=(40, 80)):
    """Return a list of events: bad messages and ('good', t, r, r_dot, xi) of ``joints``."""
    events, last = [], 100.0
    next_good = last + draw(st.floats(0.01, 0.4))
    for _ in range(draw(st.integers(*events_between))):
        if draw(st.integers(0, 2)) == 0:
            r = draw(st.lists(MODERATE, min_size=joints, max_size=joints))
            r_dot = draw(st.lists(MODERATE, min_size=joints, max_size=joints))
            xi = (draw(MODERATE), draw(MODERATE), draw(MODERATE))
            events.append(('good', next_good, r, r_dot, xi))
            last, next_good = next_good, next_good + draw(st.floats(0.01, 0.4))
        else:
            events.append(draw(bad_message(last, next_good)))
    return events


def assert_finite(value, where='update'):
    """Assert every number in nested tuples, lists and arrays is finite (not non_finite)."""
    if value is None or isinstance(value, str):
        return
    if isinstance(value, (bool, int, float, np.floating)):
        assert math.isfinite(value), where
    elif isinstance(value, np.ndarray):
        assert np.all(np.isfinite(value)), where
    else:
        for k, v in enumerate(value):
            assert_finite(v, f'{where}[{k}]')


def assert_equal_history_free(update, expected, representation):
    """Assert the fields of two published updates that do not depend on the history."""
    if representation == 'body' or expected.world is None or (
            expected.world.pose is None and representation != 'body'):
        assert update.links == expected.links
        assert update.beta == expected.beta
    if expected.world is not None:
        for field in HISTORY_FREE:
            a, b = getattr(update.world, field), getattr(expected.world, field)
            if isinstance(a, tuple):
                for x, y in zip(a, b):
                    np.testing.assert_array_equal(np.asarray(x), np.asarray(y))
            else:
                np.testing.assert_array_equal(a, b)
    for a, b in zip(update.poses, expected.poses):
        np.testing.assert_array_equal(a, b)
    if expected.covariances is not None:
        for a, b in zip(update.covariances, expected.covariances):
            np.testing.assert_array_equal(np.asarray(a, dtype=float), np.asarray(b, dtype=float))


def test_random_streams_never_raise_never_publish_non_finite():
    counted = [0]

    def check(config):
        representation = config.representation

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

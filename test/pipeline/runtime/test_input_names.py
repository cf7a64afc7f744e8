"""
The input tracker's fast path: the names map kept while names repeat, any sequence type.

:class:`~planar_kinematics.pipeline.runtime.inputs.InputTracker` maps a JointState's
names to chain joints once and reuses the map while the next messages carry
equal names.  Each test changes the names (order, subset, in-place refill,
duplicates) after the map was made and checks the state by hand or against a
fresh pipeline fed the same inputs in chain order; the types rclpy and users
pass (tuples, array.array('d'), numpy arrays, numpy scalars) must give exactly
the update lists give.  Last, :func:`~planar_kinematics.pipeline.runtime.update.non_finite`
must still find a non-finite number in any field, a future one included.
"""

from array import array
from collections import namedtuple
import math

import numpy as np
from planar_kinematics.core.chain import LinkFrames
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.runtime import update as pl
import pytest
from support.chains import FIVE_LINK

FIVE = dict(FIVE_LINK, **{'twist.timeout': 1000.0})
ESTIMATING = dict(FIVE, **{'joint_states.estimate_velocity': True,
                           'joint_states.velocity_estimator': 'finite_difference'})
JOINTS = ['q1', 'q2', 'q3', 'q4']
XI = (0.2, -0.1, 0.3)


def make(params=FIVE):
    """Return a Pipeline with a body twist taken."""
    p = pl.Pipeline(build_config(params))
    assert p.body_twist(0.5, XI) is None
    return p


def fresh_update(t, r, r_dot, params=FIVE):
    """Return the update of a fresh pipeline fed only r, r_dot (chain order) at t."""
    update = make(params).joint_state(t, JOINTS, r, r_dot)
    assert update.outcome == pl.PUBLISHED, update.reason
    return update


def in_chain_order(names, values):
    """Return the values of a message with names, in chain order."""
    by_name = dict(zip(names, values))
    return [by_name[name] for name in JOINTS]


def warm(p, count=5, names=JOINTS):
    """Feed count identical-names messages (new lists each time); return the last r, r_dot."""
    for i in range(count):
        r = [0.1 * i, -0.2, 0.3, 0.05 * i]
        r_dot = [0.4, 0.1 * i, -0.3, 0.2]
        update = p.joint_state(1.0 + 0.01 * i, list(names), list(r), list(r_dot))
        assert update.outcome == pl.PUBLISHED, update.reason
    return r, r_dot


def test_same_names_in_another_order_after_the_map_was_made():
    p = make()
    warm(p)
    names = ['q3', 'q1', 'q4', 'q2']
    r, r_dot = [0.7, -0.5, 0.25, 0.125], [1.0, 2.0, 3.0, 4.0]
    update = p.joint_state(2.0, names, r, r_dot)
    assert p.inputs.r_list == [-0.5, 0.125, 0.7, 0.25]
    assert p.inputs.r_dot_list == [2.0, 4.0, 1.0, 3.0]
    assert update == fresh_update(2.0, in_chain_order(names, r), in_chain_order(names, r_dot))


def test_a_list_refilled_in_place_is_not_taken_for_its_old_names():
    # A driver that reuses one list object must not find the map of its old contents.
    p = make()
    names = list(JOINTS)
    for i in range(3):
        assert p.joint_state(1.0 + 0.01 * i, names, [0.1, 0.2, 0.3, 0.4],
                             [0.0] * 4).outcome == pl.PUBLISHED
    names.reverse()
    r, r_dot = [0.4, 0.3, 0.2, 0.1], [-1.0, -2.0, 0.5, 0.25]   # names q4, q3, q2, q1
    update = p.joint_state(2.0, names, r, r_dot)
    assert p.inputs.r_list == [0.1, 0.2, 0.3, 0.4]
    assert p.inputs.r_dot_list == [0.25, 0.5, -2.0, -1.0]
    assert update == fresh_update(2.0, [0.1, 0.2, 0.3, 0.4], [0.25, 0.5, -2.0, -1.0])


def test_fewer_names_update_only_their_joints():
    p = make()
    r0, r_dot0 = warm(p)
    names = ['q4', 'gripper', 'q2']   # a foreign joint in between
    update = p.joint_state(1.05, names, [0.9, 5.0, -0.6], [0.3, 7.0, -0.7])
    r = [r0[0], -0.6, r0[2], 0.9]
    r_dot = [r_dot0[0], -0.7, r_dot0[2], 0.3]
    assert p.inputs.r_list == r and p.inputs.r_dot_list == r_dot
    np.testing.assert_array_equal(p.inputs.stamp, [1.04, 1.05, 1.04, 1.05])
    assert update == fresh_update(1.05, r, r_dot)
    # One chain joint among other names (the single-index path).
    update = p.joint_state(1.06, ('gripper', 'q1'), array('d', [5.0, 0.55]),
                           array('d', [7.0, -0.25]))
    r[0], r_dot[0] = 0.55, -0.25
    assert p.inputs.r_list == r and p.inputs.r_dot_list == r_dot
    assert update == fresh_update(1.06, r, r_dot)


def test_names_that_change_after_several_identical_messages():
    p = make()
    warm(p, count=8)
    names = ['q2', 'q1', 'q3', 'q4']
    update = p.joint_state(2.0, names, [0.1, 0.2, 0.3, 0.4], [0.0, 0.5, 0.0, 0.0])
    assert p.inputs.r_list == [0.2, 0.1, 0.3, 0.4]
    assert update == fresh_update(2.0, [0.2, 0.1, 0.3, 0.4], [0.5, 0.0, 0.0, 0.0])
    # And back to the first names: a new map again, not the swapped one.
    update = p.joint_state(2.01, list(JOINTS), [0.1, 0.2, 0.3, 0.4], [0.0, 0.5, 0.0, 0.0])
    assert p.inputs.r_list == [0.1, 0.2, 0.3, 0.4]
    assert update == fresh_update(2.01, [0.1, 0.2, 0.3, 0.4], [0.0, 0.5, 0.0, 0.0])


def test_names_of_no_chain_joint_after_the_map_was_made_are_ignored():
    p = make()
    warm(p)
    before = p.inputs.r_list
    update = p.joint_state(2.0, ['gripper'], [1.0], [])
    assert update.outcome == pl.IGNORED
    assert p.inputs.r_list == before and p.inputs.latest == 1.04


def test_duplicate_names_after_the_map_was_made_drop_the_message_whole():
    p = make()
    warm(p)
    before = (p.inputs.r, p.inputs.r_dot, p.inputs.stamp, p.inputs.latest)
    names = ['q1', 'q2', 'q1', 'q3', 'q4']
    update = p.joint_state(2.0, names, [9.0] * 5, [9.0] * 5)
    assert update.outcome == pl.DROPPED
    assert update.reason == "duplicate joint names ['q1']" and update.kind == 'duplicates'
    np.testing.assert_array_equal(p.inputs.r, before[0])
    np.testing.assert_array_equal(p.inputs.r_dot, before[1])
    np.testing.assert_array_equal(p.inputs.stamp, before[2])
    assert p.inputs.latest == before[3]
    # The same duplicates again (the map of them is kept), then good names.
    assert p.joint_state(2.01, list(names), [9.0] * 5, []).kind == 'duplicates'
    update = p.joint_state(2.02, list(JOINTS), [0.1, 0.2, 0.3, 0.4], [0.0] * 4)
    assert update == fresh_update(2.02, [0.1, 0.2, 0.3, 0.4], [0.0] * 4)


def test_estimated_velocities_of_a_subset_after_the_map_was_made():
    p = make(ESTIMATING)
    r0, r1 = [0.1, 0.2, 0.3, 0.4], [0.15, 0.1, 0.35, 0.3]
    assert p.joint_state(1.0, JOINTS, r0, []).outcome == pl.WAITING
    update = p.joint_state(1.1, list(JOINTS), r1, [])
    r_dot = [(b - a) / (1.1 - 1.0) for a, b in zip(r0, r1)]
    assert p.inputs.r_dot_list == r_dot
    assert update == fresh_update(1.1, r1, r_dot, ESTIMATING)
    update = p.joint_state(1.2, ['q3', 'q2'], [0.5, -0.2], [])
    r = [r1[0], -0.2, 0.5, r1[3]]
    r_dot[1], r_dot[2] = (-0.2 - r1[1]) / (1.2 - 1.1), (0.5 - r1[2]) / (1.2 - 1.1)
    assert p.inputs.r_list == r and p.inputs.r_dot_list == r_dot
    assert update == fresh_update(1.2, r, r_dot, ESTIMATING)
    # A repeated stamp cannot give a rate: named, dropped whole.
    update = p.joint_state(1.2, ['q3', 'q2'], [0.6, -0.3], [])
    assert update.kind == 'stamp' and "of ['q3', 'q2']" in update.reason
    assert p.inputs.r_list == r


SEQUENCES = {
    'tuple': tuple,
    'array.array': lambda values: array('d', values),
    'numpy': lambda values: np.array(values, dtype=float),
    'numpy scalars': lambda values: [np.float64(v) for v in values],
    'ints': lambda values: [round(v) for v in values],
}


@pytest.mark.parametrize('kind', SEQUENCES)
@pytest.mark.parametrize('params', [FIVE, ESTIMATING], ids=['velocities', 'estimated'])
def test_any_sequence_type_gives_exactly_the_update_of_lists(kind, params):
    convert = SEQUENCES[kind]
    messages = [   # (t, names, positions, velocities): full, reordered, subsets, one joint
        (1.0, JOINTS, [1.0, -2.0, 3.0, 0.0], [2.0, 1.0, 0.0, -1.0]),
        (1.1, JOINTS, [2.0, -1.0, 1.0, 1.0], [0.0, 1.0, 2.0, 3.0]),
        (1.2, ['q4', 'q2', 'q1', 'q3'], [3.0, 0.0, -1.0, 2.0], [1.0, 1.0, 1.0, -2.0]),
        (1.3, ['q3', 'other', 'q1'], [1.0, 9.0, 0.0], [0.0, 1.0, 2.0]),
        (1.4, ['q2'], [4.0], [-3.0]),
        (1.5, ['other', 'q2'], [1.0, 5.0], [2.0, -3.0]),
        (1.6, ['other', 'q2'], [1.0, 6.0], [2.0, -3.0]),
    ]
    with_lists, with_other = make(params), make(params)
    for t, names, positions, velocities in messages:
        if params is ESTIMATING:
            velocities = []
        expected = with_lists.joint_state(t, list(names), list(positions), list(velocities))
        update = with_other.joint_state(t, tuple(names), convert(positions),
                                        convert(velocities))
        assert update == expected
        assert with_other.inputs.r_list == with_lists.inputs.r_list
        assert with_other.inputs.r_dot_list == with_lists.inputs.r_dot_list
        assert all(type(v) is float for v in with_other.inputs.r_list)
    assert expected.outcome == pl.PUBLISHED, expected.reason


@pytest.mark.parametrize('bad', [math.nan, math.inf, -math.inf, 1.5e100, -1e101])
@pytest.mark.parametrize('where', range(4))
def test_a_bad_value_anywhere_is_found_and_named(bad, where):
    # max() skips a NaN that is not first; the check must not.
    p = make()
    warm(p)
    names = ['q1', 'other', 'q2', 'q3', 'q4']
    values = [0.1, 0.2, 0.3, 0.4]
    values[where] = bad
    message = values[:1] + [0.0] + values[1:]
    update = p.joint_state(2.0, names, message, [0.0] * 5)
    assert update.outcome == pl.DROPPED and update.kind == 'position'
    assert update.reason == ('non-finite or huge (beyond +-1e+100) position of '
                             f"['{JOINTS[where]}']")
    if math.isnan(bad):
        # A NaN velocity is no velocity (ros2_control): estimated, not a bad value.
        assert p.joint_state(2.0, names, [0.0] * 5, message).outcome == pl.PUBLISHED
        p = make()
        warm(p)
    else:
        update = p.joint_state(2.0, names, [0.0] * 5, message)
        assert update.outcome == pl.DROPPED and update.kind == 'velocity'
        assert update.reason == ('non-finite or huge (beyond +-1e+100) velocity of '
                                 f"['{JOINTS[where]}']")
    # Both bad: the positions are named, as they are checked first.
    update = p.joint_state(2.0, names, message, message)
    assert update.kind == 'position' and f"['{JOINTS[where]}']" in update.reason
    assert p.inputs.latest == 1.04   # none was taken


def test_the_bounds_themselves_are_accepted():
    p = make()
    update = p.joint_state(1.0, JOINTS, [0.0] * 4, [1e100, -1e100, 0.0, 0.0])
    assert update.outcome != pl.DROPPED, update.reason
    assert p.inputs.r_dot_list == [1e100, -1e100, 0.0, 0.0]


def test_non_finite_walks_every_field_a_future_one_too():
    update = make().joint_state(1.0, JOINTS, [0.3, -0.4, 0.5, -0.2], [0.1, 0.2, -0.3, 0.4])
    assert update.outcome == pl.PUBLISHED and pl.non_finite(update) is None
    g = list(update.links.g)
    g[2] = (g[2][0], math.nan, g[2][2])
    assert pl.non_finite(update._replace(links=update.links._replace(g=g))) == 'links.g'
    assert pl.non_finite(update._replace(beta=(0.0, 0.0, math.inf))) == 'beta'
    assert pl.non_finite(update._replace(power=math.nan)) == 'power'
    assert pl.non_finite(update._replace(connection=np.full((3, 4), math.nan))) == 'connection'
    Later = namedtuple('Later', pl.Update._fields + ('future',))
    assert pl.non_finite(Later(*update, future=None)) is None
    assert pl.non_finite(Later(*update, future=[[1.0, 2.0], [3.0, math.nan]])) == 'future'
    nested = LinkFrames(None, None, [(0.0, -math.inf, 0.0)])
    assert pl.non_finite(Later(*update, future=nested)) == 'future.h'

"""
Reliability of the per-message pipeline, without rclpy.

Finite but huge inputs, results that overflow, stale joints and time jumps go
through :class:`planar_kinematics.pipeline.runtime.update.Pipeline` exactly as the node and
the bag tool feed it.  Expected twists come from finite differences of the
forward kinematics (support.oracles.expected_fd), and "answered as a fresh start"
means equal to a new pipeline fed only the good messages.
"""

import inspect
import math

import numpy as np
from planar_kinematics.core import world
from planar_kinematics.pipeline.config import schema
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.runtime import update as pl
import pytest
from support.chains import FIVE_LINK, THREE_LINK, TWO_LINK_ARM
from support.model import model
from support.oracles import expected_fd

EVERYTHING = {
    'odometry.enabled': True, 'publish.link_poses': True, 'publish.markers': True,
    'publish.jacobians': True, 'publish.aggregate': True,
    'publish.frames': ['proximal', 'medial', 'distal'],
}
THREE = dict(THREE_LINK, **{'twist.timeout': 1000.0})
FIXED = dict(TWO_LINK_ARM, **{'publish.frames': ['medial', 'distal']})
JOINTS4 = ['q1', 'q2', 'q3', 'q4']
GOOD_R = [0.3, -0.4, 0.5, -0.2]
GOOD_RATE = [0.1, 0.2, -0.3, 0.4]
GOOD_XI = (0.2, -0.1, 0.3)


def make(params):
    """Return a Pipeline of node parameters."""
    return pl.Pipeline(build_config(params))


def finite_numbers(update):
    """Assert that no number of an update is non-finite (independently of non_finite)."""
    def walk(value, where):
        if value is None or isinstance(value, str):
            return
        if isinstance(value, (float, int, np.floating)):
            assert math.isfinite(value), where
            return
        if isinstance(value, np.ndarray):
            assert np.all(np.isfinite(value)), where
            return
        for k, v in enumerate(value):
            walk(v, f'{where}[{k}]')
    walk(tuple(update), 'update')


def answered_like_fresh(update, params, t, r, r_dot, xi=None, names=JOINTS4):
    """Assert update is published and equals a fresh pipeline fed only (xi, r, r_dot) at t."""
    fresh = make(params)
    if xi is not None:
        assert fresh.body_twist(t, xi) is None
    expected = fresh.joint_state(t, names, r, r_dot)
    assert update.outcome == pl.PUBLISHED, update.reason
    assert expected.outcome == pl.PUBLISHED
    assert update.links == expected.links
    assert update.beta == expected.beta
    if expected.world is not None:
        for field in ('xi_beta', 'links_beta', 'jacobians'):
            a, b = getattr(update.world, field), getattr(expected.world, field)
            np.testing.assert_array_equal(np.asarray(a, dtype=object), np.asarray(b, dtype=object))


# -- 1, 2: never crash, never publish non-finite ----------------------------------

@pytest.mark.parametrize('params, positions', [
    (FIVE_LINK, [0.0, 0.0, 1e308, 1e308]),   # body_frame.py: rect(1.0, -inf)
    (dict(FIVE_LINK, **{'publish.link_poses': True}), [-1.5e308, 0.0, -1.5e308, 0.0]),
])
def test_huge_positions_are_dropped_and_the_next_message_answered(params, positions):
    p = make(params)
    assert p.body_twist(1.0, GOOD_XI) is None
    update = p.joint_state(1.0, JOINTS4, positions, [0.0] * 4)
    assert update.outcome == pl.DROPPED
    assert 'position' in update.reason and 'q3' in update.reason
    update = p.joint_state(1.1, JOINTS4, GOOD_R, GOOD_RATE)
    answered_like_fresh(update, params, 1.1, GOOD_R, GOOD_RATE, GOOD_XI)


def test_huge_twist_then_late_joint_state_with_odometry():
    params = dict(FIVE_LINK, **{'odometry.enabled': True, 'twist.timeout': 1e7})
    p = make(params)
    p.body_twist(0.0, (0.0, 0.0, 1e306))
    update = p.joint_state(0.0, JOINTS4, GOOD_R, GOOD_RATE)   # world.py: remainder(inf)
    assert update.outcome != pl.PUBLISHED or finite_numbers(update) is None
    p.body_twist(1e6, GOOD_XI)
    update = p.joint_state(1e6, JOINTS4, GOOD_R, GOOD_RATE)
    finite_numbers(update)
    assert update.outcome == pl.PUBLISHED, update.reason


def test_odometry_never_turns_nan_and_recovers():
    # The reproduction: twist (1e306, 0, 0) at t = 1, a normal one at t = 1e6.
    params = dict(FIVE_LINK, **{'odometry.enabled': True, 'publish.link_poses': True,
                                'twist.timeout': 1e7, 'body_frame.type': 'link',
                                'body_frame.link': 'l3'})
    p = make(params)
    p.body_twist(1.0, (1e306, 0.0, 0.0))
    finite_numbers(p.joint_state(1.0, JOINTS4, GOOD_R, [0.0] * 4))
    updates = []
    for t in (1e6, 1e6 + 1.0):
        p.body_twist(t, GOOD_XI)
        updates.append(p.joint_state(t, JOINTS4, GOOD_R, [0.0] * 4))
    first, second = updates
    for update in updates:
        assert update.outcome == pl.PUBLISHED, update.reason
        finite_numbers(update)
    # beta = l3's medial frame = the base link: xi_beta = GOOD_XI, the closed-form arc.
    v_x, v_y, w = GOOD_XI
    g0 = first.world.pose
    dx = (v_x * math.sin(w) - v_y * (1 - math.cos(w))) / w
    dy = (v_x * (1 - math.cos(w)) + v_y * math.sin(w)) / w
    c, s = math.cos(g0[2]), math.sin(g0[2])
    np.testing.assert_allclose(second.world.pose[:2], g0[:2] + [c * dx - s * dy,
                                                                s * dx + c * dy], atol=1e-9)


def test_odometry_interval_that_overflows_is_skipped_and_integration_restarts():
    odometry = world.Odometry()
    assert odometry.step(0.0, (1e99, 0.0, 0.0)) is None
    reason = odometry.step(1e300, (1.0, 0.0, 0.0))
    assert reason is not None and 'overflows' in reason
    assert np.all(np.isfinite(odometry.pose))
    assert odometry.step(1e300 + 2.0 ** 1000, (1.0, 0.0, 0.0)) is None
    np.testing.assert_allclose(odometry.pose, [2.0 ** 1000, 0.0, 0.0], rtol=1e-12)


def overflowing(monkeypatch):
    """Return a Pipeline with odometry whose link velocities overflow at a large omega."""
    # Links of 1e300 m: finite inputs, but the link velocities overflow.  The parameters
    # refuse such lengths (beyond 1e100); lift that bound to reach the pipeline's check.
    monkeypatch.setattr(schema, 'MAX_MAGNITUDE', math.inf)
    return make(dict(THREE, **{'chain.link_lengths': [1e300, 1e300, 1e300],
                               'odometry.enabled': True, 'body_frame.type': 'link',
                               'body_frame.link': 'link2'}))


def test_non_finite_result_rolls_back_inputs_and_odometry(monkeypatch):
    p = overflowing(monkeypatch)
    p.body_twist(1.0, (0.0, 0.0, 0.0))
    ok = p.joint_state(1.0, ['alpha1', 'alpha2'], [0.1, 0.2], [0.0, 0.0])
    assert ok.outcome == pl.PUBLISHED, ok.reason
    odometry = p.world.odometry
    before = (odometry.pose.copy(), odometry.stamp, p.inputs.r.copy(), p.inputs.r_dot.copy())
    p.body_twist(2.0, (0.0, 0.0, 1e10))
    update = p.joint_state(2.0, ['alpha1', 'alpha2'], [0.3, 0.4], [5.0, 5.0])
    assert update.outcome == pl.NON_FINITE
    assert 'joint_states at 2.000000000 s' in update.reason
    assert 'alpha1=0.3' in update.reason
    np.testing.assert_array_equal(odometry.pose, before[0])
    assert odometry.stamp == before[1]
    np.testing.assert_array_equal(p.inputs.r, before[2])
    np.testing.assert_array_equal(p.inputs.r_dot, before[3])


def test_a_message_dropped_whole_takes_its_time_jump_with_it(monkeypatch):
    # A JointState 98 s back (a jump: inputs forgotten, odometry reset) whose result
    # overflows: its inputs, the odometry reset and the jump are undone together.
    p = overflowing(monkeypatch)
    names = ['alpha1', 'alpha2']
    for t in (100.0, 100.05):
        p.body_twist(t, (0.0, 0.0, 1e-300))
        assert p.joint_state(t, names, [0.1, 0.2], [0.0, 0.0]).outcome == pl.PUBLISHED
    odometry = p.world.odometry
    before = (odometry.pose.copy(), odometry.stamp, odometry.xi, p.inputs.r_list,
              p.inputs.stamp_list, p.inputs.latest)
    assert before[1] == 100.05 and np.any(before[0] != 0.0)
    p.body_twist(2.0, (0.0, 0.0, 1e10))
    update = p.joint_state(2.0, names, [0.3, 0.4], [5.0, 5.0])
    assert update.outcome == pl.NON_FINITE and update.kind is None
    assert p.jumped is None and p.inputs.jumped is None
    np.testing.assert_array_equal(odometry.pose, before[0])
    assert (odometry.stamp, odometry.xi) == before[1:3]
    assert (p.inputs.r_list, p.inputs.stamp_list, p.inputs.latest) == before[3:]
    # The next message continues from 100.05 s: no jump, the odometry not reset.
    p.body_twist(100.1, (0.0, 0.0, 1e-300))
    update = p.joint_state(100.1, names, [0.1, 0.2], [0.0, 0.0])
    assert update.outcome == pl.PUBLISHED and p.jumped is None
    assert odometry.stamp == 100.1


def test_a_message_taken_but_waiting_keeps_its_time_jump():
    p = make(dict(THREE, **{'odometry.enabled': True}))
    names = ['alpha1', 'alpha2']
    for t in (100.0, 100.05):
        p.body_twist(t, GOOD_XI)
        p.joint_state(t, names, [0.1, 0.2], [0.0, 0.0])
    assert p.world.odometry.stamp == 100.05
    # Half the chain, 95 s back: taken (waiting for alpha2), so the jump's reset stays.
    update = p.joint_state(5.0, ['alpha1'], [0.1], [0.0])
    assert update.outcome == pl.WAITING and update.kind is None
    assert p.jumped == pytest.approx(95.05)
    assert p.world.odometry.stamp is None and p.inputs.latest == 5.0


def test_update_is_built_by_keyword_only():
    with pytest.raises(TypeError):
        pl.Update(pl.PUBLISHED, None)
    parameters = inspect.signature(pl.Update).parameters
    assert tuple(parameters) == pl.Update._fields
    assert {p.kind for p in parameters.values()} == {inspect.Parameter.KEYWORD_ONLY}
    whole = pl.Update(**{name: k for k, name in enumerate(pl.Update._fields)})
    assert whole == tuple(range(len(pl.Update._fields)))   # each value in its field
    update = pl.Update(outcome=pl.STALE, reason='no body_twist')
    assert (update.outcome, update.reason, update.kind, update.links) == (
        pl.STALE, 'no body_twist', None, None)
    assert update._replace(reason='other').reason == 'other'
    assert type(update._replace(reason='other')) is pl.Update


def test_non_finite_walks_every_field_even_new_ones():
    from collections import namedtuple
    Extra = namedtuple('Extra', ['tf', 'covariance'])
    Wide = namedtuple('Wide', pl.Update._fields + ('extra',),
                      defaults=(None,) * (len(pl.Update._fields) + 1))
    good = Wide(outcome=pl.PUBLISHED, links=[[(0.0, 1.0, 2.0)]], beta=[0.0, 0.0, 0.0],
                extra=Extra([[1.0, 2.0]], np.zeros((3, 3))))
    assert pl.non_finite(good) is None
    bad = good._replace(extra=Extra([[1.0, 2.0]], np.full((3, 3), np.nan)))
    assert pl.non_finite(bad) == 'extra.covariance'
    assert pl.non_finite(good._replace(beta=[0.0, math.inf, 0.0])) == 'beta'
    assert pl.non_finite(good._replace(links=[[(0.0, -math.inf, 2.0)]])) == 'links'


@pytest.mark.parametrize('stamp', [math.nan, math.inf, -math.inf, 1e300])
def test_unusable_stamp_is_dropped(stamp):
    p = make(FIXED)
    assert p.joint_state(stamp, ['alpha1', 'alpha2'], [0.1, 0.2], [0.0, 0.0]).outcome == \
        pl.DROPPED
    assert p.body_twist(stamp, GOOD_XI) is not None
    update = p.joint_state(1.0, ['alpha1', 'alpha2'], [0.1, 0.2], [0.0, 0.0])
    assert update.outcome == pl.PUBLISHED


# -- 5: stale joints --------------------------------------------------------------

def test_stale_joint_is_not_used():
    p = make(FIXED)
    assert p.joint_state(0.0, ['alpha1', 'alpha2'], [0.1, 0.2], [0.0, 1.0]).outcome == \
        pl.PUBLISHED
    outcomes = [p.joint_state(t, ['alpha1'], [0.1], [0.0])
                for t in np.arange(0.1, 1.05, 0.1)]
    assert all(u.outcome == pl.PUBLISHED for u in outcomes[:5])   # alpha2 0.1 .. 0.5 s old
    for u in outcomes[5:]:
        assert u.outcome == pl.STALE_JOINTS
        assert 'alpha2' in u.reason and 'alpha1' not in u.reason
        assert 'joint_states.timeout = 0.5 s' in u.reason
    assert '(1.000 s old)' in outcomes[-1].reason
    # A fresh alpha2 brings it back.
    assert p.joint_state(1.05, ['alpha2'], [0.2], [0.0]).outcome == pl.PUBLISHED


def test_timeout_parameter_and_hold_stale():
    params = dict(FIXED, **{'joint_states.timeout': 2.0, 'joint_states.hold_stale': True})
    p = make(params)
    p.joint_state(0.0, ['alpha1', 'alpha2'], [0.1, 0.2], [0.0, 1.0])
    update = p.joint_state(3.0, ['alpha1'], [0.1], [0.5])
    assert update.outcome == pl.PUBLISHED
    # alpha2 held at 0.2 with zero rate: compare with finite differences.
    m = model(params)
    fd = expected_fd(m, [0.1, 0.2], [0.5, 0.0])
    np.testing.assert_allclose(update.links.g[1], fd['link_twists/b'], atol=1e-6)
    np.testing.assert_allclose(update.beta, fd['body_frame/twist'], atol=1e-6)
    # Without hold_stale: not published.
    p = make(dict(params, **{'joint_states.hold_stale': False}))
    p.joint_state(0.0, ['alpha1', 'alpha2'], [0.1, 0.2], [0.0, 1.0])
    assert p.joint_state(1.5, ['alpha1'], [0.1], [0.5]).outcome == pl.PUBLISHED
    assert p.joint_state(3.0, ['alpha1'], [0.1], [0.5]).outcome == pl.STALE_JOINTS


def test_timeout_must_be_positive():
    with pytest.raises(ValueError, match='joint_states.timeout'):
        build_config(dict(FIXED, **{'joint_states.timeout': 0.0}))


def test_partial_joint_states_from_several_drivers():
    p = make(dict(FIXED, **{'joint_states.estimate_velocity': True}))
    outcomes = []
    for k in range(200):
        t = 0.01 * k
        name = ['alpha1', 'alpha2'][k % 2]
        outcomes.append(p.joint_state(t, [name], [0.1 * math.sin(t)], []).outcome)
    # Each joint needs two stamped positions for its rate; then every message is answered.
    assert outcomes[:3] == [pl.WAITING] * 3
    assert set(outcomes[3:]) == {pl.PUBLISHED}


# -- 6: time jumps back -----------------------------------------------------------

def test_time_jump_back_resets_inputs_and_odometry():
    params = dict(THREE, **{'odometry.enabled': True})
    p = make(params)
    names = ['alpha1', 'alpha2']
    for k in range(20):
        t = 100.0 + 0.05 * k
        p.body_twist(t, GOOD_XI)
        assert p.joint_state(t, names, [0.1 + 0.01 * k, 0.2], []).outcome in (
            pl.PUBLISHED, pl.WAITING)
    assert np.any(p.world.odometry.pose != 0.0)
    # The bag loops: the twist at the new time comes first, then the JointState.
    p.body_twist(5.0, GOOD_XI)
    update = p.joint_state(5.0, names, [0.1, 0.2], [])
    assert p.jumped == pytest.approx(100.95 - 5.0)
    assert update.outcome == pl.WAITING   # a fresh start: the rate needs a second stamp
    assert p.world.odometry.stamp is None and np.all(p.world.odometry.pose == 0.0)
    update = p.joint_state(5.05, names, [0.11, 0.2], [])
    assert p.jumped is None
    assert update.outcome == pl.PUBLISHED, update.reason   # the twist at 5.0 stayed in use
    np.testing.assert_allclose(p.inputs.r_dot, [0.2, 0.0], atol=1e-9)
    update = p.joint_state(5.1, names, [0.12, 0.2], [])
    assert update.outcome == pl.PUBLISHED and p.jumped is None
    # Odometry integrated from the identity since 5.05 s.
    assert update.world.pose is not None and abs(update.world.pose[2]) < 0.1


def test_one_far_future_stamp_costs_one_reset():
    p = make(FIXED)
    names = ['alpha1', 'alpha2']
    jumps, outcomes = 0, []
    stamps = [10.0, 10.1, 1e9, 10.2, 10.3, 10.4, 10.5]
    for k, t in enumerate(stamps):
        outcomes.append(p.joint_state(t, names, [0.1 * k, 0.2], []).outcome)
        jumps += p.jumped is not None
    assert jumps == 1
    assert outcomes[-2:] == [pl.PUBLISHED, pl.PUBLISHED]


def test_small_out_of_order_is_handled_per_message():
    p = make(FIXED)
    names = ['alpha1', 'alpha2']
    assert p.joint_state(10.0, names, [0.1, 0.2], []).outcome == pl.WAITING
    assert p.joint_state(10.1, names, [0.2, 0.2], []).outcome == pl.PUBLISHED
    # 0.5 s before: no jump; a rate cannot be estimated from it, so it is dropped.
    update = p.joint_state(9.6, names, [0.3, 0.2], [])
    assert update.outcome == pl.DROPPED and p.jumped is None
    # With velocities the same stamp is used.
    update = p.joint_state(9.6, names, [0.3, 0.2], [0.0, 0.0])
    assert update.outcome == pl.PUBLISHED and p.jumped is None
    # 1.5 s before the newest: a jump.
    p.joint_state(8.6, names, [0.3, 0.2], [0.0, 0.0])
    assert p.jumped == pytest.approx(1.5)


def test_clock_jump_forgets_only_later_inputs():
    p = make(dict(THREE, **{'odometry.enabled': True}))
    names = ['alpha1', 'alpha2']
    p.body_twist(50.0, GOOD_XI)
    p.joint_state(50.0, names, [0.1, 0.2], [0.0, 0.0])
    p.joint_state(50.5, names, [0.1, 0.2], [0.0, 0.0])
    p.time_jumped(3.0)
    assert p.world.odometry.stamp is None
    assert p.inputs.xi is None and not p.inputs.complete
    assert p.joint_state(3.1, names, [0.1, 0.2], [0.0, 0.0]).outcome == pl.STALE
    assert p.jumped is None   # already reset: no second reset


QUILL = '\n'.join([
    '<robot name="quill">', '<link name="root"/>', '<link name="link1"/>', '<link name="quill1"/>',
    '<link name="link2"/>',
    '<joint name="joint1" type="continuous"><parent link="root"/><child link="link1"/>'
    '<origin xyz="0.3 0 0"/><axis xyz="0 0 1"/></joint>',
    '<joint name="quill_joint1" type="prismatic"><parent link="link1"/><child link="quill1"/>'
    '<origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>'
    '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>',
    '<joint name="joint2" type="continuous"><parent link="quill1"/><child link="link2"/>'
    '<origin xyz="0.4 0 0"/><axis xyz="0 0 1"/></joint>', '</robot>'])


def test_a_dropped_message_leaves_a_urdf_axial_joint_as_it_was():
    p = make({'chain.description': 'urdf', 'robot_description': QUILL, 'chain.base': 'fixed',
              'chain.end_link_length': 0.2, 'publish.frames': ['proximal']})
    names = ['joint1', 'quill_joint1', 'joint2']
    update = p.joint_state(1.0, names, [0.1, 0.05, 0.2], [0.0, 0.5, 0.0])
    assert update.outcome == pl.PUBLISHED, update.reason
    before = dict(p.urdf_inputs.axial)
    assert before['quill_joint1'] == (1.0, 0.05, 0.5)
    update = p.joint_state(2.0, names, [math.nan, 0.07, 0.2], [0.0, 0.3, 0.0])
    assert (update.outcome, update.kind) == (pl.DROPPED, 'position')
    assert p.urdf_inputs.axial == before   # dropped whole, the quill's position too
    # The quill alone names no shape variable: ignored by the chain, its position kept.
    update = p.joint_state(3.0, ['quill_joint1'], [0.09], [0.1])
    assert update.outcome == pl.IGNORED
    assert p.urdf_inputs.axial['quill_joint1'] == (3.0, 0.09, 0.1)

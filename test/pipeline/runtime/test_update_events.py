"""
The events of an update (Update.events): what the node warns about and counts, told in one field.

Each event is held to the input stream that causes it (a stamp that jumps back,
a pause in a regular stream, another driver's joints, a repeated stamp), and a
normal message has none.  The node's table of what to say for each kind is
test/ros/test_events.py.
"""

from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.runtime import update as pl
import pytest
from support.model import read_config

# The shipped examples: a three-link swimmer (mobile) and the RP arm (fixed).
MOBILE = dict(read_config('three_link_swimmer.yaml'), **{'twist.timeout': 1000.0})
FIXED = read_config('rp_arm.yaml')
NAMES = MOBILE['chain.joint_names']
ARM = FIXED['chain.joint_names']
XI = (0.2, -0.1, 0.3)


def kinds(update):
    return [event.kind for event in update.events]


def test_a_normal_stream_has_no_events():
    p = pl.Pipeline(build_config(FIXED))
    for k in range(20):
        update = p.joint_state(1.0 + 0.01 * k, ARM, [0.01 * k, 0.2], [1.0, 0.0])
        assert update.outcome == pl.PUBLISHED and update.events == ()


def test_a_stamp_that_jumps_back_is_one_time_jump_event():
    p = pl.Pipeline(build_config(FIXED))
    p.joint_state(100.0, ARM, [0.1, 0.2], [0.0, 0.0])
    jumped = p.joint_state(5.0, ARM, [0.1, 0.2], [0.0, 0.0])
    assert kinds(jumped) == [pl.TIME_JUMP]
    assert jumped.events[0].value == pytest.approx(95.0)
    assert p.joint_state(5.1, ARM, [0.1, 0.2], [0.0, 0.0]).events == ()


@pytest.mark.parametrize('odometry', [False, True])
def test_a_pause_in_a_regular_stream_is_a_gap_event(odometry):
    p = pl.Pipeline(build_config(dict(MOBILE, **{'odometry.enabled': odometry})))
    p.body_twist(0.0, XI)
    for k in range(20):
        assert p.joint_state(0.01 * k, NAMES, [0.1, 0.2], [0.0, 0.0]).events == ()
    update = p.joint_state(0.19 + 0.5, NAMES, [0.1, 0.2], [0.0, 0.0])
    assert update.outcome == pl.PUBLISHED and kinds(update) == [pl.GAP]
    gap = update.events[0].value
    assert gap.start == pytest.approx(0.19) and gap.end == pytest.approx(0.69)
    assert update.events[0].odometry is odometry


def test_another_driver_s_joints_are_an_event_only_until_the_chain_s_come():
    p = pl.Pipeline(build_config(FIXED))
    update = p.joint_state(1.0, ['gripper'], [0.1], [])
    assert update.outcome == pl.IGNORED and kinds(update) == [pl.IGNORED]
    assert update.events[0].value.startswith('joint_states name no chain joint: received '
                                             '[gripper], the chain expects [alpha, delta]')
    p.joint_state(1.1, ARM, [0.1, 0.2], [0.0, 0.0])
    later = p.joint_state(1.2, ['gripper'], [0.1], [])
    assert later.outcome == pl.IGNORED and later.events == ()


def test_an_update_not_published_tells_its_outcome_and_reason():
    p = pl.Pipeline(build_config(FIXED))
    waiting = p.joint_state(1.0, ARM, [0.1, 0.2], [])
    assert waiting.outcome == pl.WAITING
    assert waiting.events == (pl.Event(pl.WAITING, waiting.reason),)
    dropped = p.joint_state(1.1, ARM, [0.1], [])
    assert dropped.outcome == pl.DROPPED
    assert dropped.events == (pl.Event(pl.DROPPED, dropped.reason, problem=dropped.kind),)
    assert dropped.kind == 'positions'   # one position for two names
    stale = pl.Pipeline(build_config(MOBILE)).joint_state(1.0, NAMES, [0.1, 0.2], [0.0, 0.0])
    assert stale.outcome == pl.STALE and kinds(stale) == [pl.STALE]


def test_a_stamp_the_odometry_skips_is_an_event_of_a_published_update():
    p = pl.Pipeline(build_config(dict(MOBILE, **{'odometry.enabled': True})))
    p.body_twist(1.0, XI)
    p.joint_state(1.0, NAMES, [0.1, 0.2], [0.0, 0.0])
    repeated = p.joint_state(1.0, NAMES, [0.1, 0.2], [0.0, 0.0])
    assert repeated.outcome == pl.PUBLISHED and kinds(repeated) == [pl.ODOMETRY_SKIPPED]
    assert repeated.events[0].value == repeated.world.skipped

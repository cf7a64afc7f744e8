"""
/diagnostics: the health rules with made-up times (no graph), the message, and the node.

The level rules are those of planar_kinematics.pipeline.runtime.health' docstring (and the
README): ERROR when joint_states arrive but none was answered for joint_states.timeout,
WARN for no joint_states, a stale input or anything dropped in the window,
OK otherwise.  Expected counts and rates are those of the made-up streams.
"""

import math
import re
import time
import tracemalloc

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from planar_kinematics.pipeline.runtime.health import (ERROR, Health, LISTEN, OK, STALL_MAX_WAIT,
                                                       StallWatch, STOP_LISTENING, SUBSCRIBE_AGAIN,
                                                       WARN)
from planar_kinematics.ros import messages
import pytest
from rclpy.qos import qos_profile_sensor_data, QoSReliabilityPolicy
from sensor_msgs.msg import JointState
from support import chains
from support.harness import status_values


def values(report):
    """Return the report's values as a dict."""
    return dict(report.values)


def stream(health, start, seconds, rate=50.0, outcome=None, twist=True, compute=0.002,
           count=4):
    """Feed joint states (and twists) at `rate` for `seconds`; return the end time."""
    n = int(round(seconds * rate))
    for k in range(n):
        now = start + k / rate
        if twist:
            health.body_twist(now)
        health.joint_state(now, outcome, compute * (1 + k % 2))
        if outcome is None:
            health.published_message(now, 100.0 + now, count)
    return start + n / rate


def test_no_input_yet_is_a_warning():
    health = Health(0.0)
    report = health.report(1.0)
    assert report.level == WARN and report.message == 'no joint_states received yet'
    v = values(report)
    assert v['stale inputs'] == 'joint_states, body_twist'
    assert v['time since last output (s)'] == 'never'
    assert v['compute time mean (ms)'] == 'no updates'


def test_steady_stream_is_ok_with_rates_counts_and_compute_time():
    health = Health(0.0, twist_timeout=0.5)
    end = stream(health, 0.0, 1.0)
    report = health.report(end)
    assert (report.level, report.message) == (OK, 'publishing')
    v = values(report)
    assert v['joint_states rate (Hz)'] == '50.0' and v['body_twist rate (Hz)'] == '50.0'
    assert v['messages published'] == '200' and v['messages published rate (Hz)'] == '200.0'
    assert v['updates'] == '50' and v['dropped'] == '0'
    assert v['stale inputs'] == 'none'
    assert v['compute time mean (ms)'] == '3.000' and v['compute time max (ms)'] == '4.000'
    assert float(v['last output stamp (s)']) == pytest.approx(100.98)
    assert float(v['time since last output (s)']) == pytest.approx(0.02)
    # A second window starts afresh; the totals go on.
    end2 = stream(health, end, 0.5, rate=10.0)
    v = values(health.report(end2))
    assert v['joint_states rate (Hz)'] == '10.0' and v['messages published'] == '220'
    assert v['window (s)'] == '0.500'


def test_counting_without_reports_takes_constant_memory():
    # diagnostics.enabled false: no report ever starts a new window. The compute times
    # were kept in a list, one float per message for the node's lifetime (1 kHz: ~100 MB
    # an hour).
    health = Health(0.0)
    stream(health, 0.0, 1.0, rate=1000.0)
    tracemalloc.start()
    before = tracemalloc.get_traced_memory()[0]
    stream(health, 1.0, 20.0, rate=1000.0)
    grown = tracemalloc.get_traced_memory()[0] - before
    tracemalloc.stop()
    assert grown < 20_000, grown
    v = values(health.report(21.0))
    assert v['compute time mean (ms)'] == '3.000' and v['compute time max (ms)'] == '4.000'


def test_inputs_without_output_for_the_input_timeout_is_an_error_naming_the_drops():
    health = Health(0.0)
    end = stream(health, 0.0, 1.2, outcome='stale', twist=False)
    report = health.report(end)
    assert report.level == ERROR
    assert report.message == ('no update in 1.2 s while 60 joint_states arrived '
                              '(joint_states.timeout 0.5 s); the last dropped: stale')
    v = values(report)
    assert v['dropped'] == '60' and v['dropped: stale'] == '60'
    assert v['stale inputs'] == 'body_twist'


def test_output_stopping_is_a_warning_then_an_error_after_the_input_timeout():
    health = Health(0.0, joint_timeout=0.75)
    end = stream(health, 0.0, 1.0)
    health.report(end)
    end = stream(health, end, 0.5, outcome='non_finite')
    report = health.report(end)
    assert report.level == WARN and report.message.startswith('not published in the last')
    assert '25 non_finite' in report.message
    end = stream(health, end, 0.4, outcome='non_finite')
    report = health.report(end)
    assert report.level == ERROR and report.message.startswith(
        'no update in 0.9 s while 45 joint_states arrived (joint_states.timeout 0.75 s)')


def test_the_watchdog_names_the_last_drop_and_its_reason():
    # The reason is kept as given (its str is the one line) and formatted only for the report.
    class Reason:
        def __str__(self):
            return "non-finite or huge velocity of ['j1']"
    health = Health(0.0, mobile=False, joint_timeout=0.2)
    health.joint_state(0.0)
    health.published_message(0.0, 1.0)
    health.joint_state(0.1, 'joint_states/length', reason='3 names, 2 positions')
    for k in range(2, 6):
        health.joint_state(0.1 * k, 'joint_states/non_finite', reason=Reason())
    assert health.level(0.25)[0] == WARN   # 0.15 s without an answer: within the timeout
    level, message = health.level(0.55)
    assert level == ERROR and message == (
        'no update in 0.5 s while 5 joint_states arrived (joint_states.timeout 0.2 s); the '
        "last dropped: joint_states/non_finite: non-finite or huge velocity of ['j1']")
    # Inputs that stop are no longer the watchdog's: no joint_states is a warning.
    assert health.level(5.0) == (WARN, 'no joint_states for 4.5 s')
    # One answered message ends it (the window's drops are still a warning).
    health.joint_state(5.0)
    health.published_message(5.0, 6.0)
    assert health.level(5.01)[:2] == (WARN, 'not published in the last 5.0 s: 1 '
                                      'joint_states/length, 4 joint_states/non_finite')


def test_the_watchdog_names_ignored_joint_states_when_none_was_dropped():
    health = Health(0.0, mobile=False, joint_timeout=0.5)
    for k in range(30):
        health.joint_state(k / 20.0, 'joint_states/not_this_chain')
    level, message = health.level(1.5)
    assert level == ERROR and message == (
        'no update in 1.5 s while 30 joint_states arrived (joint_states.timeout 0.5 s); '
        'ignored so far: 30 joint_states/not_this_chain')
    v = values(health.report(1.5))
    assert v['dropped'] == '0' and v['ignored: joint_states/not_this_chain'] == '30'


def test_every_outcome_is_counted_once_and_they_add_up_to_what_arrived():
    health = Health(0.0)
    outcomes = [None] * 7 + ['stale'] * 3 + ['joint_states/length'] * 2 + [
        'joint_states/not_this_chain'] * 4 + ['joint_states/no_chain_yet']
    for k, outcome in enumerate(outcomes):
        health.joint_states_received += 1
        health.joint_state(k / 100.0, outcome)
    for k, dropped in enumerate([None] * 5 + ['body_twist/twist', 'body_twist/undecodable']):
        health.body_twists_received += 1
        health.body_twist(k / 100.0, dropped)
    for outcome in ('accepted', 'refused', 'refused', 'ignored'):
        health.description('received')
        health.description(outcome)
    v = values(health.report(0.2))
    assert (v['joint_states received'], v['joint_states answered'], v['joint_states ignored'],
            v['joint_states dropped']) == ('17', '7', '5', '5')
    assert v['dropped: stale'] == '3' and v['dropped: joint_states/length'] == '2'
    assert (v['body_twist received'], v['body_twist taken'], v['body_twist dropped']) == (
        '7', '5', '2')
    assert v['dropped'] == '7'   # both inputs' drops
    assert (v['robot_description received'], v['robot_description accepted'],
            v['robot_description refused'], v['robot_description ignored']) == (
        '4', '1', '2', '1')


def test_a_silent_reliable_input_is_listened_to_and_subscribed_again_only_when_stalled():
    watch = StallWatch(0.0, timeout=0.5)
    assert watch.check(0.4, None, publishers=1) is None
    assert watch.check(0.6, None, publishers=0) is None   # nobody publishes: silence is normal
    assert watch.check(0.6, None, publishers=1) == LISTEN
    assert watch.check(5.0, None, publishers=1) is None   # a silent publisher: only listened to
    watch.listened(5.0)
    watch.listened(5.05)
    assert watch.check(5.09, None, publishers=1) is None  # heard over less than STALL_HEARD_FOR
    # A best-effort publisher the input cannot match may be what the listener hears.
    assert watch.check(5.11, None, publishers=1, listener_publishers=2) is None
    assert watch.check(5.11, None, publishers=1, listener_publishers=1) == SUBSCRIBE_AGAIN
    # The input speaks again while listened to: stop listening, nothing else.
    watch = StallWatch(0.0, timeout=0.5)
    assert watch.check(1.0, 0.2, publishers=1) == LISTEN   # 0.8 s since its last message
    watch.listened(1.1)
    assert watch.check(1.2, 1.1, publishers=1) == STOP_LISTENING
    assert watch.check(1.3, 1.1, publishers=1) is None
    # ... or loses its publishers; silence is now judged on its 0.9 s gap, not the timeout.
    assert watch.check(1.7, 1.1, publishers=1) is None
    assert watch.check(3.9, 1.1, publishers=1) == LISTEN
    assert watch.check(4.0, 1.1, publishers=0) == STOP_LISTENING
    # A stream that goes on is never listened to.
    watch = StallWatch(0.0, timeout=0.5)
    assert not any(watch.check(k / 100.0, k / 100.0 - 0.01, 1) for k in range(1, 1000))
    # A long input timeout waits at most STALL_MAX_WAIT.
    assert StallWatch(0.0, timeout=1e6).check(STALL_MAX_WAIT, None, 1) == LISTEN
    # The timeout as it is now (joint_states.timeout set meanwhile).
    assert StallWatch(0.0, timeout=0.5).check(0.6, None, 1, timeout=0.7) is None


@pytest.mark.parametrize('rate', [10.0, 1.0])
def test_a_healthy_stream_slower_than_its_timeout_is_never_listened_to(rate):
    # joint_states.timeout 0.05 s below the stream's period; the node checks every 0.1 s
    # with some jitter; every message arrives.
    watch, actions = StallWatch(0.0, timeout=0.05), []
    for k in range(1, 101 if rate == 10.0 else 401):
        now = 0.1 * k + 0.0371 * (k % 3)
        action = watch.check(now, math.floor(now * rate) / rate, publishers=1)
        if action == LISTEN:
            watch.listened(now)
        actions += [(now, action)] if action else []
    # Before the first gap between messages is seen, the timeout alone; never after.
    assert all(when < 1.5 for when, _ in actions), actions
    # When it stops (a stall), it is listened to within STALL_PERIODS of its period.
    now = math.floor(now * rate) / rate
    assert watch.check(now + 2.9 / rate, now, publishers=1) is None
    assert watch.check(now + 3.1 / rate, now, publishers=1) == LISTEN


def test_joint_states_stopping_is_a_warning():
    health = Health(0.0)
    end = stream(health, 0.0, 1.0)
    report = health.report(end + 2.0)
    assert report.level == WARN and report.message == 'no joint_states for 2.0 s'
    assert values(report)['joint_states rate (Hz)'] == '16.7'   # 50 in 3 s


def test_stale_body_twist_is_a_warning_only_for_a_mobile_chain():
    mobile = Health(0.0, mobile=True, twist_timeout=0.25)
    fixed = Health(0.0, mobile=False, twist_timeout=0.25)
    for health in (mobile, fixed):
        stream(health, 0.0, 0.2)
        stream(health, 0.2, 0.8, twist=False)   # twist.assume_zero keeps publishing
    assert mobile.report(1.0)[:2] == (WARN, 'stale input: body_twist')
    report = fixed.report(1.0)
    assert report.level == OK and values(report)['body_twist rate (Hz)'] == 'not used'


@pytest.mark.parametrize('joint_timeout, twist_timeout, stale', [
    (0.5, 2.0, False),    # stale by joint_states.timeout only
    (5.0, 0.25, True),    # stale by twist.timeout only
])
def test_body_twist_staleness_is_judged_by_twist_timeout(joint_timeout, twist_timeout, stale):
    # The last body twist at 0.18 s, joint states on until 1.18 s: then the twist is 1.0 s
    # old, stale exactly when 1.0 > twist.timeout, whatever joint_states.timeout is.
    health = Health(0.0, mobile=True, joint_timeout=joint_timeout, twist_timeout=twist_timeout)
    end = stream(health, 0.0, 0.2)
    end = stream(health, end, 1.0, twist=False)
    assert (health.last_body_twist, health.last_joint_state) == pytest.approx((0.18, 1.18))
    report = health.report(1.18)
    if stale:
        assert report[:2] == (WARN, 'stale input: body_twist')
        assert values(report)['stale inputs'] == 'body_twist'
    else:
        assert report[:2] == (OK, 'publishing')
        assert values(report)['stale inputs'] == 'none'


def test_dropped_body_twists_and_joint_states_are_counted_by_kind():
    health = Health(0.0)
    stream(health, 0.0, 0.5)
    health.body_twist(0.5, dropped='body_twist/twist')
    health.joint_state(0.5, 'joint_states/length', 0.001)
    report = health.report(0.52)
    v = values(report)
    assert v['dropped: body_twist/twist'] == '1' and v['dropped: joint_states/length'] == '1'
    assert report.level == WARN


def test_diagnostic_array_message():
    health = Health(0.0)
    stream(health, 0.0, 1.0)
    report = health.report(1.0)
    message = messages.diagnostic_array(Time(sec=3), 'planar_kinematics: kinematics', 'robot1',
                                        report)
    assert message.header.stamp == Time(sec=3)
    assert isinstance(message, DiagnosticArray) and len(message.status) == 1
    status = message.status[0]
    assert status.level == DiagnosticStatus.OK and status.name == 'planar_kinematics: kinematics'
    assert status.hardware_id == 'robot1' and status.message == 'publishing'
    assert [(kv.key, kv.value) for kv in status.values] == report.values
    report = Health(0.0).report(1.0)
    assert messages.diagnostic_array(message.header.stamp, 'n', '', report).status[0].level \
        == DiagnosticStatus.WARN


# -- the node -------------------------------------------------------------------------

THREE_LINK = dict(chains.THREE_LINK, **{'twist.timeout': 1000.0})


def diagnosed(graph_of, params):
    """Return a Graph of the node on params: a probe of its twists and /diagnostics."""
    return graph_of(params, name='diagnostics_probe')


@pytest.mark.ros
def test_node_reports_ok_with_its_counts_then_error_without_body_twist(graph_of):
    h = diagnosed(graph_of, dict(THREE_LINK, **{'frame_prefix': 'robot1/'}))
    h.probe.send_twist((0.1, 0.0, 0.2), 1.0)
    for k in range(10):
        # One at a time: the inputs are best effort, depth 5, and a busy machine may
        # delay the executor; the counts below must not depend on it.
        h.probe.send_joints(['alpha1', 'alpha2'], [0.1 * k, 0.2], [0.1, 0.0], 1.0 + k / 8.0)
        assert h.spin_until(lambda: len(h.probe.all_outputs()) == 4 * (k + 1))
    # Every message the node published reached the probe: 10 updates x 4 topics.
    status = h.wait_status(lambda s: status_values(s).get(
        'messages published') == '40')
    assert status.name == 'planar_kinematics: kinematics' and status.hardware_id == 'robot1'
    v = status_values(status)
    assert v['updates'] == '10' and v['dropped'] == '0'
    assert float(v['last output stamp (s)']) == pytest.approx(1.0 + 9 / 8.0)
    assert float(v['compute time max (ms)']) > 0.0
    # Joint states keep coming but the body twist is stale: nothing published -> ERROR.
    h.set_parameters({'twist.timeout': 0.1})
    for k in range(60):
        h.probe.send_joints(['alpha1', 'alpha2'], [0.1, 0.2], [0.0, 0.0], 10.0 + k / 16.0)
        h.spin_until(lambda: False, 0.04)
        if any(s.level == DiagnosticStatus.ERROR for s in h.statuses()):
            break
    status = h.wait_status(lambda s: s.level == DiagnosticStatus.ERROR)
    # The watchdog names the last drop and its reason.
    assert re.fullmatch(r'no update in \d+\.\d s while \d+ joint_states arrived \(joint_states'
                        r'\.timeout 0\.5 s\); the last dropped: stale: no body_twist within '
                        r'twist\.timeout = 0\.1 s', status.message), status.message


@pytest.mark.ros
def test_diagnostics_can_be_disabled(graph_of):
    h = diagnosed(graph_of, dict(THREE_LINK, **{'diagnostics.enabled': False}))
    h.spin_for(1.5)
    assert h.endpoints('/diagnostics') == [] and h.statuses() == []
    h.set_parameters({'diagnostics.enabled': True})
    h.wait_status(lambda s: s.level == DiagnosticStatus.WARN
                  and s.message == 'no joint_states received yet')


@pytest.mark.ros
def test_joint_states_of_other_drivers_are_not_counted_as_drops(graph_of):
    # A gripper driver on the same /joint_states names no chain joint: its messages are
    # not for this chain, not drops (/diagnostics stayed WARN on any such robot).
    h = diagnosed(graph_of, THREE_LINK)
    h.probe.send_twist((0.1, 0.0, 0.2), 1.0)
    for k in range(20):
        t = 1.0 + k / 16.0
        h.probe.send_joints(['alpha1', 'alpha2'], [0.1 * k, 0.2], [0.1, 0.0], t)
        h.probe.send_joints(['gripper_left', 'gripper_right'], [0.01, 0.02], [0.0, 0.0], t)
        h.spin_until(lambda: False, 0.02)
    assert h.spin_until(lambda: len(h.probe.all_outputs()) == 80)
    # Every one of the 40 JointStates has been counted by the time of this report.
    status = h.wait_status(lambda s: status_values(s).get('updates') == '40')
    v = status_values(status)
    assert v['dropped'] == '0' and not [key for key in v if key.startswith('dropped: ')], v
    assert v['messages published'] == '80'
    assert not [s.message for s in h.statuses() if 'not published' in s.message]


@pytest.mark.ros
def test_a_best_effort_publisher_beside_a_silent_reliable_one_is_no_stall(graph_of):
    # With odometry on joint_states is reliable: a best-effort publisher cannot connect
    # (warned), and the silent reliable one leaves the input silent.  The best-effort
    # listener hears the former, but that is no stall: the input is not subscribed again.
    h = diagnosed(graph_of, dict(THREE_LINK, **{'odometry.enabled': True}))
    best_effort = h.probe.node.create_publisher(JointState, 'joint_states',
                                                qos_profile_sensor_data)
    deadline = time.monotonic() + 2.0
    k = 0
    while time.monotonic() < deadline:
        best_effort.publish(JointState(name=['alpha1', 'alpha2'], position=[0.1, 0.2],
                                       velocity=[0.0, 0.0]))
        h.spin_until(lambda: False, 0.02)
        k += 1
    # The listener: a best-effort subscription of the node's beside its reliable one
    # (seen once discovery has carried it to the probe).
    assert h.spin_until(lambda: any(
        i.qos_profile.reliability == QoSReliabilityPolicy.BEST_EFFORT
        for i in h.endpoints('joint_states', publishers=False))), \
        'the silent reliable input was not listened to'
    # A report made after the best-effort stream: nothing taken, nothing subscribed again.
    v = h.wait_diagnostics()
    assert v.get('joint_states received') == '0', v
    assert 'joint_states subscribed again' not in v and k > 50, (k, v)


@pytest.mark.ros
def test_diagnostics_period_sets_the_report_rate_at_start_and_at_run_time(graph_of):
    # As diagnostic_updater.period: the seconds between two reports, on the steady clock.
    h = diagnosed(graph_of, dict(THREE_LINK, **{'diagnostics.period': 0.05}))

    def reports_in(seconds):
        before = len(h.statuses())
        h.spin_for(seconds)
        return len(h.statuses()) - before

    assert h.wait_status(lambda s: True)
    assert 5 <= reports_in(1.0) <= 22   # 20 on an idle machine, fewer when it is busy
    assert h.set_parameters({'diagnostics.period': 0.5})[0].successful
    h.spin_for(0.1)   # a report of the old timer may be on its way
    assert 1 <= reports_in(1.6) <= 4
    for period in (0.0, 0.001):   # under the 0.01 s floor: a flood of reports
        (result,) = h.set_parameters({'diagnostics.period': period})
        assert not result.successful and 'diagnostics.period' in result.reason, result.reason
    # Beyond what rclpy's timer holds (int64 ns, 9.2e9 s): refused, not a TypeError out of
    # the parameter callback; the reports go on at the period before.
    (result,) = h.set_parameters({'diagnostics.period': 1e10})
    assert not result.successful and 'diagnostics.period' in result.reason, result.reason
    assert 1 <= reports_in(1.6) <= 4

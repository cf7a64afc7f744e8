"""
Time in the node: sim time, clock and stamp jumps, stale joints.

use_sim_time with a /clock publisher, a stopped clock, a /clock that goes
back, a stamp that jumps back, a driver that goes stale.

conftest's ``graph_of`` (support.harness.Graph: the node, a probe with a
/clock publisher, one executor); the node is seen through its outputs, /odom
and /rosout only.  Stamps and clock times are dyadic, so exact in sec + nanosec.
"""

from nav_msgs.msg import Odometry
import pytest
from support.chains import THREE_LINK, TWO_LINK_ARM

pytestmark = pytest.mark.ros

MOBILE = dict(THREE_LINK, **{'odometry.enabled': True})
# A twist this long valid is still in use after a jump back unless the jump forgot it.
LONG_TWIST = {'twist.timeout': 1000.0}


class Sim:
    """A Graph of a node (optionally on sim time) with the outputs, /odom and warnings read."""

    def __init__(self, graph_of, params, sim_time=True):
        self.graph = graph_of(params, sim_time=sim_time,
                              subscribe={'odom': Odometry} if params.get('odometry.enabled')
                              else None)
        self.probe = self.graph.probe
        self.odom = self.graph.messages.get('odom')
        self.set_clock = self.graph.set_clock
        self.spin_until = self.graph.spin_until

    def outputs(self):
        """Return the stamps (sec, nanosec) of every body_frame/twist received."""
        return [(m.header.stamp.sec, m.header.stamp.nanosec)
                for m in self.probe.received['body_frame/twist']]

    def wait_count(self, count, timeout=5.0):
        """Spin until count body twists arrived; return the stamps."""
        self.spin_until(lambda: len(self.outputs()) >= count, timeout)
        return self.outputs()

    def wait_warning(self, *words, timeout=5.0):
        """Spin until a warning with every word; return them."""
        return self.graph.wait_warning(*words, timeout=timeout)

    def joints(self):
        """Send both joints of MOBILE, zero stamp (the clock's time), zero rates."""
        self.probe.send_joints(['alpha1', 'alpha2'], [0.1, 0.2], [0.0, 0.0])

    def odometry_started(self, count):
        """Spin until count /odom messages arrived; return whether they did."""
        return self.spin_until(lambda: len(self.odom) >= count)

    def twist_forgotten(self):
        """
        Assert that a JointState now is not answered for want of a body twist.

        The twist of before the jump is within twist.timeout (LONG_TWIST) of
        any time since: only forgetting it explains the refusal.
        """
        count = len(self.outputs())
        self.joints()
        warnings = self.wait_warning('no body_twist within twist.timeout')
        assert warnings, 'the body twist of before the jump is still in use'
        assert len(self.outputs()) == count

    def odometry_restarts_at(self, t):
        """Send a twist and joints at clock t; assert its /odom starts at the identity."""
        count = len(self.outputs())
        self.graph.twist((0.5, 0.0, 0.25))
        self.joints()
        sec, nanosec = divmod(round(t * 1e9), 1_000_000_000)
        assert self.wait_count(count + 1)[-1] == (sec, nanosec)
        assert self.spin_until(lambda: self.odom and (
            self.odom[-1].header.stamp.sec, self.odom[-1].header.stamp.nanosec) == (sec, nanosec))
        pose = self.odom[-1].pose.pose
        assert (pose.position.x, pose.position.y, pose.orientation.z) == (0.0, 0.0, 0.0)


@pytest.fixture
def sim(graph_of):
    """Return a factory of :class:`Sim` (its graphs are graph_of's: torn down after)."""
    return lambda *args, **kwargs: Sim(graph_of, *args, **kwargs)


def test_sim_time_stamps_outputs_and_a_stopped_clock_keeps_inputs_fresh(sim):
    h = sim(TWO_LINK_ARM)
    h.set_clock(1000.25)
    # Two drivers, one joint each, zero stamps: both take the sim time.
    h.probe.send_joints(['alpha1'], [0.1], [0.5])
    h.probe.send_joints(['alpha2'], [0.2], [-0.5])
    stamps = h.wait_count(1)
    assert stamps and set(stamps) == {(1000, 250000000)}, stamps
    # The clock stops: fresh inputs stay fresh (same time), every message is answered.
    count = len(h.outputs())
    for k in range(10):
        h.probe.send_joints(['alpha1' if k % 2 else 'alpha2'], [0.1], [0.5])
        stamps = h.wait_count(count + k + 1)   # one at a time: sensor-data QoS, depth 5
    assert len(stamps) == count + 10 and set(stamps) == {(1000, 250000000)}
    # The clock runs on, one driver stops: its joint goes stale on the sim time.
    h.set_clock(1000.5)
    h.probe.send_joints(['alpha1'], [0.1], [0.5])
    count = len(h.wait_count(count + 11))
    h.set_clock(1002.0)
    h.probe.send_joints(['alpha1'], [0.1], [0.5])
    warnings = h.wait_warning('stale joint_states', 'alpha2')
    assert warnings and '(1.750 s old)' in warnings[0], warnings
    assert 'joint_states.timeout = 0.5 s' in warnings[0]
    assert len(h.outputs()) == count
    # Header stamps are used as they are, whatever the clock says.
    h.probe.send_joints(['alpha1', 'alpha2'], [0.1, 0.2], [0.0, 0.0], stamp=7.5)
    assert h.wait_count(count + 1)[-1] == (7, 500000000)


def running_at_500_s(sim):
    """Return a mobile graph on sim time at 500.75 s: a twist, three answers, odometry on."""
    h = sim(dict(MOBILE, **LONG_TWIST))
    h.set_clock(500.0)
    h.probe.send_twist((0.5, 0.0, 0.25))
    for k in range(3):
        h.set_clock(500.0 + 0.25 * (k + 1))
        h.joints()
        h.wait_count(k + 1)
    assert h.odometry_started(3)
    return h


def test_clock_jump_back_resets_inputs_and_odometry_before_the_next_message(sim):
    h = running_at_500_s(sim)
    # The simulator restarts: /clock goes back to 10 s.
    h.set_clock(10.0)
    warnings = h.wait_warning('time jumped back by 490.750 s')
    assert warnings and 'inputs and odometry reset' in warnings[0], warnings
    h.twist_forgotten()   # the twist of the old run is forgotten
    # A fresh start on the new time; odometry from the identity.
    h.odometry_restarts_at(10.0)
    assert len(h.probe.warnings('time jumped back')) == 1


def test_a_small_clock_jump_back_resets_inputs_before_the_next_message(sim):
    # 2.5 s back: beyond TIME_JUMP_TOLERANCE (1 s), far below a simulator restart; the
    # clock's own jump callback must see it, not only the next JointState.
    h = running_at_500_s(sim)
    count = len(h.outputs())
    h.set_clock(498.25)
    warnings = h.wait_warning('time jumped back by 2.500 s (clock)')
    assert warnings and 'inputs and odometry reset' in warnings[0], warnings
    # No JointState since the jump: the reset came from the clock.
    assert len(h.outputs()) == count
    h.twist_forgotten()   # the twist at 500 s is after the new time
    h.odometry_restarts_at(498.25)
    # The JointStates after it found nothing to reset: the clock's was the only jump.
    assert len(h.probe.warnings('time jumped back')) == 1


def test_stamp_jump_back_warns_once_and_answers_a_fresh_start(sim):
    h = sim(dict(MOBILE, **{'twist.timeout': 100.0}), sim_time=False)
    names = ['alpha1', 'alpha2']
    for k in range(8):
        t = 200.0 + 0.125 * k
        h.probe.send_twist((0.5, 0.0, 0.25), t)
        h.probe.send_joints(names, [0.1 + 0.01 * k, 0.2], (), t)
        h.wait_count(k)
    count = len(h.wait_count(7))
    assert count == 7   # the first JointState only starts the rate estimate
    # The bag loops back to 100 s; the twist at the new time arrives first.
    for k in range(4):
        t = 100.0 + 0.125 * k
        h.probe.send_twist((0.5, 0.0, 0.25), t)
        h.probe.send_joints(names, [0.1 + 0.01 * k, 0.2], (), t)
        stamps = h.wait_count(count + k)
    assert stamps[count:] == [(100, 125000000), (100, 250000000), (100, 375000000)]
    warnings = h.wait_warning('time jumped back by 100.875 s')   # /rosout may lag
    assert len(warnings) == 1 and 'inputs and odometry reset' in warnings[0], warnings
    assert len(h.probe.warnings('time jumped back')) == 1
    assert h.spin_until(lambda: h.odom and h.odom[-1].header.stamp.sec == 100)

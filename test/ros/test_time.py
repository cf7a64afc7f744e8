"""
Time in the node: sim time, clock and stamp jumps, stale joints.

use_sim_time with a /clock publisher, a stopped clock, a /clock that goes
back, a stamp that jumps back, a driver that goes stale.

One rclpy context per test (conftest), a KinematicsNode with
``parameter_overrides``, a probe and a /clock publisher on one executor spun
in bounded loops.  Stamps and clock times are dyadic, so exact in sec + nanosec.
"""

from nav_msgs.msg import Odometry
from planar_kinematics.ros.node import KinematicsNode
import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock
from support.harness import Probe, RELIABLE, spin_until, stamp_msg

pytestmark = pytest.mark.ros

FIXED = {
    'chain.link_names': ['a', 'b'], 'chain.link_lengths': [1.0, 0.5],
    'chain.joint_names': ['alpha1', 'alpha2'], 'chain.base': 'fixed',
}
MOBILE = {
    'chain.link_names': ['link1', 'link2', 'link3'],
    'chain.link_lengths': [1.0, 1.0, 1.0],
    'chain.joint_names': ['alpha1', 'alpha2'],
    'odometry.enabled': True,
}


class SimHarness:
    """A node (optionally on sim time), a probe recording outputs, a /clock publisher."""

    def __init__(self, context, params, sim_time=True, topics=('body_frame/twist',)):
        overrides = [Parameter(name, value=value) for name, value in params.items()]
        if sim_time:
            overrides.append(Parameter('use_sim_time', value=True))
        self.node = KinematicsNode(context=context, parameter_overrides=overrides)
        self.mobile = params.get('chain.base', 'mobile') == 'mobile'
        self.probe = Probe(context, topics)
        self.clock_pub = self.probe.node.create_publisher(Clock, '/clock', RELIABLE)
        self.odom = []
        if params.get('odometry.enabled'):
            self.probe.node.create_subscription(Odometry, 'odom', self.odom.append, RELIABLE)
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.node)
        self.executor.add_node(self.probe.node)
        assert spin_until(self.executor, lambda: self.probe.matched(twist=self.mobile)
                          and (not sim_time or self.clock_pub.get_subscription_count() > 0))

    def destroy(self):
        """Tear down."""
        self.executor.shutdown(timeout_sec=1.0)
        self.probe.destroy()
        self.node.destroy_node()

    def set_clock(self, t):
        """Publish /clock = t and spin until the node's clock reads it."""
        self.clock_pub.publish(Clock(clock=stamp_msg(t)))
        target = round(t * 1e9)
        assert spin_until(self.executor,
                          lambda: self.node.get_clock().now().nanoseconds == target), \
            f'the node clock did not reach {t}'

    def outputs(self):
        """Return the stamps (sec, nanosec) of every body_frame/twist received."""
        return [(m.header.stamp.sec, m.header.stamp.nanosec)
                for m in self.probe.received['body_frame/twist']]

    def wait_count(self, count, timeout=5.0):
        """Spin until count body twists arrived; return the stamps."""
        spin_until(self.executor, lambda: len(self.outputs()) >= count, timeout)
        return self.outputs()

    def wait_warning(self, *words, timeout=5.0):
        """Spin until a warning with every word; return them."""
        spin_until(self.executor, lambda: self.probe.warnings(*words), timeout)
        return self.probe.warnings(*words)


@pytest.fixture
def sim(ros_context):
    """Return a factory of :class:`SimHarness`; destroy them in teardown."""
    made = []

    def make(*args, **kwargs):
        h = SimHarness(ros_context, *args, **kwargs)
        made.append(h)
        return h

    try:
        yield make
    finally:
        for h in made:
            h.destroy()


def test_sim_time_stamps_outputs_and_a_stopped_clock_keeps_inputs_fresh(sim):
    h = sim(FIXED)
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


def test_clock_jump_back_resets_inputs_and_odometry_before_the_next_message(sim):
    h = sim(MOBILE)
    h.set_clock(500.0)
    h.probe.send_twist((0.5, 0.0, 0.25))
    for k in range(3):
        h.set_clock(500.0 + 0.25 * (k + 1))
        h.probe.send_joints(['alpha1', 'alpha2'], [0.1, 0.2], [0.0, 0.0])
        h.wait_count(k + 1)
    assert h.node._pipeline.world.odometry.stamp is not None
    # The simulator restarts: /clock goes back to 10 s.
    h.set_clock(10.0)
    warnings = h.wait_warning('time jumped back by 490.750 s')
    assert warnings and 'inputs and odometry reset' in warnings[0], warnings
    assert h.node._pipeline.world.odometry.stamp is None
    assert h.node._pipeline.inputs.xi is None   # the twist of the old run is forgotten
    # A fresh start on the new time; odometry from the identity.
    count = len(h.outputs())
    h.probe.send_twist((0.5, 0.0, 0.25))
    spin_until(h.executor, lambda: h.node._pipeline.inputs.xi is not None)
    h.probe.send_joints(['alpha1', 'alpha2'], [0.1, 0.2], [0.0, 0.0])
    assert h.wait_count(count + 1)[-1] == (10, 0)
    assert spin_until(h.executor, lambda: h.odom and h.odom[-1].header.stamp.sec == 10)
    pose = h.odom[-1].pose.pose
    assert (pose.position.x, pose.position.y, pose.orientation.z) == (0.0, 0.0, 0.0)
    assert len(h.probe.warnings('time jumped back')) == 1


def test_a_small_clock_jump_back_resets_inputs_before_the_next_message(sim):
    # 2.5 s back: beyond TIME_JUMP_TOLERANCE (1 s), far below a simulator restart; the
    # clock's own jump callback must see it, not only the next JointState.
    h = sim(MOBILE)
    h.set_clock(500.0)
    h.probe.send_twist((0.5, 0.0, 0.25))
    for k in range(3):
        h.set_clock(500.0 + 0.25 * (k + 1))
        h.probe.send_joints(['alpha1', 'alpha2'], [0.1, 0.2], [0.0, 0.0])
        h.wait_count(k + 1)
    assert h.node._pipeline.world.odometry.stamp is not None
    count = len(h.outputs())
    h.set_clock(498.25)
    warnings = h.wait_warning('time jumped back by 2.500 s (clock)')
    assert warnings and 'inputs and odometry reset' in warnings[0], warnings
    # No JointState since the jump: the reset came from the clock.
    assert len(h.outputs()) == count
    assert h.node._pipeline.world.odometry.stamp is None
    assert h.node._pipeline.inputs.xi is None   # the twist at 500 s is after the new time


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
    assert spin_until(h.executor, lambda: h.odom and h.odom[-1].header.stamp.sec == 100)

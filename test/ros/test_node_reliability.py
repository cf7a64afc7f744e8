"""
The real ``kinematics_node`` under bad input and signals.

A random stream (with the issue's exact reproductions first) goes to a
subprocess with every output enabled; a probe records every output message of
every type and checks each number in it.  Signals are sent while joint states
arrive, several times: the exit status must be 0 with no traceback.
"""

import array
import math
import random
import signal
import time

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray
from nav_msgs.msg import Odometry
import numpy as np
import pytest
from rclpy.executors import SingleThreadedExecutor
from std_msgs.msg import Float64MultiArray
from support.harness import Probe, RELIABLE, spin_until
from trajectory_msgs.msg import MultiDOFJointTrajectory
from visualization_msgs.msg import MarkerArray

pytestmark = pytest.mark.ros

LINKS = ['l1', 'l2', 'l3', 'l4', 'l5']
JOINTS = ['q1', 'q2', 'q3', 'q4']
PARAMS = [
    'chain.link_names:=[l1, l2, l3, l4, l5]', 'chain.link_lengths:=[0.5, 0.7, 0.4, 0.9, 0.3]',
    'chain.joint_names:=[q1, q2, q3, q4]', 'odometry.enabled:=true',
    'publish.link_poses:=true', 'publish.markers:=true', 'publish.jacobians:=true',
    'publish.aggregate:=true', 'tf.enabled:=true', 'twist.timeout:=10000000.0',
    'publish.frames:=[proximal, medial, distal]',
]
TWIST_TOPICS = ([f'link_twists/{name}{suffix}' for name in LINKS
                 for suffix in ('', '_proximal', '_distal')] + ['body_frame/twist'])
OTHER_TOPICS = {'odom': Odometry, 'link_poses': PoseArray, 'link_poses/world': PoseArray,
                'markers': MarkerArray, 'link_twists_all': MultiDOFJointTrajectory,
                '/diagnostics': DiagnosticArray,
                **{f'jacobians/{name}': Float64MultiArray for name in LINKS + ['body_frame']}}
NASTY = [math.nan, math.inf, -math.inf, 1e308, -1.5e308, 1e306, 5e-324, 1e101, 0.0]


def node_args():
    """Return the command line of the node with every output enabled."""
    args = ['--ros-args']
    for p in PARAMS:
        args += ['-p', p]
    return args


def numbers(value):
    """Yield every float in a message (nested messages, sequences, arrays)."""
    if isinstance(value, float):
        yield value
    elif isinstance(value, (list, tuple, array.array, np.ndarray)):
        for v in value:
            yield from numbers(v)
    elif hasattr(value, 'get_fields_and_field_types'):
        for field in value.get_fields_and_field_types():
            yield from numbers(getattr(value, field))


class Recorder:
    """A probe with a subscription to every output of every type."""

    def __init__(self, context):
        self.probe = Probe(context, TWIST_TOPICS)
        self.other = {topic: [] for topic in OTHER_TOPICS}
        for topic, kind in OTHER_TOPICS.items():
            self.probe.node.create_subscription(kind, topic, self.other[topic].append, RELIABLE)
        self.tf = []
        try:
            from tf2_msgs.msg import TFMessage
        except ImportError:
            pass
        else:
            self.probe.node.create_subscription(TFMessage, '/tf', self.tf.append, RELIABLE)
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.probe.node)

    def messages(self):
        """Return every output message received."""
        return (self.probe.all_outputs() + [m for ms in self.other.values() for m in ms]
                + self.tf)

    def destroy(self):
        """Tear down."""
        self.executor.shutdown(timeout_sec=1.0)
        self.probe.destroy()


@pytest.fixture
def recorder(ros_context):
    """Return a :class:`Recorder`; destroy it in teardown."""
    r = Recorder(ros_context)
    try:
        yield r
    finally:
        r.destroy()


def random_stamp(rng, t):
    """Return a Time: mostly near t, else zero, negative, far future, decreasing."""
    kind = rng.integers(6)
    if kind == 0:
        return Time()
    if kind == 1:
        return Time(sec=-5, nanosec=int(rng.integers(10 ** 9)))
    if kind == 2:
        return Time(sec=2 ** 31 - 1, nanosec=999999999)
    if kind == 3:
        return Time(sec=int(rng.integers(0, max(1, int(t)))), nanosec=0)
    s = t + rng.uniform(-0.9, 0.1)
    return Time(sec=int(s), nanosec=int((s % 1.0) * 1e9))


def send_bad(rng, probe, t):
    """Publish one random, mostly bad, JointState or TwistStamped."""
    def value():
        return float(rng.choice(NASTY)) if rng.random() < 0.5 else float(rng.uniform(-3, 3))
    stamp = random_stamp(rng, t)
    if rng.random() < 0.3:
        probe.send_twist([value(), value(), value()], stamp)
        return
    names = [str(rng.choice(JOINTS + ['unknown'])) for _ in range(rng.integers(0, 6))]
    n = len(names) if rng.random() < 0.8 else int(rng.integers(0, 6))
    velocities = [] if rng.random() < 0.4 else [value() for _ in range(
        len(names) if rng.random() < 0.8 else int(rng.integers(0, 6)))]
    probe.send_joints(names, [value() for _ in range(n)], velocities, stamp)


def wait_answer(recorder, process, t, timeout=10.0):
    """Send good inputs stamped from t on until body_frame/twist answers; return True if so."""
    deadline = time.monotonic() + timeout
    k = 0
    while time.monotonic() < deadline and process.alive():
        s = t + k / 64.0
        stamp = Time(sec=int(s), nanosec=int((s % 1.0) * 1e9))
        recorder.probe.send_twist([0.1, 0.0, 0.2], stamp)
        recorder.probe.send_joints(JOINTS, [0.1, 0.2, -0.3, 0.4], [0.1, 0.0, 0.2, 0.0], stamp)
        k += 1
        if spin_until(recorder.executor, lambda: recorder.probe.outputs_at(
                stamp, ['body_frame/twist']), 0.1):
            return True
    return False


def test_random_stream_through_the_process_publishes_only_finite(node_process, recorder):
    seed = random.randrange(2 ** 32)
    rng = np.random.default_rng(seed)
    process = node_process(*node_args())
    probe = recorder.probe
    assert spin_until(recorder.executor, lambda: probe.matched() or not process.alive(), 20.0)
    assert wait_answer(recorder, process, 1000.0), process.output()
    # The reproductions, each followed by good input.
    probe.send_twist([0.1, 0.0, 0.2], 1000.5)
    probe.send_joints(JOINTS, [0.0, 0.0, 1e308, 1e308], [0.0] * 4, 1000.5)
    probe.send_joints(JOINTS, [-1.5e308, 0.0, -1.5e308, 0.0], [0.0] * 4, 1000.6)
    probe.send_twist([0.0, 0.0, 1e306], 1001.0)
    probe.send_joints(JOINTS, [0.1, 0.2, 0.3, 0.4], [0.0] * 4, 1001.0)
    probe.send_twist([1e306, 0.0, 0.0], 1002.0)
    probe.send_joints(JOINTS, [0.1, 0.2, 0.3, 0.4], [0.0] * 4, 1002.0)
    spin_until(recorder.executor, lambda: False, 0.2)
    probe.send_twist([0.1, 0.0, 0.2], 1e6)
    probe.send_joints(JOINTS, [0.1, 0.2, 0.3, 0.4], [0.0] * 4, 1e6)
    assert wait_answer(recorder, process, 1e6 + 1.0), process.output()
    # A random stream with good messages between.
    t = 2e6
    for k in range(1500):
        if k % 4 == 0:
            t += 0.05
            s = Time(sec=int(t), nanosec=int((t % 1.0) * 1e9))
            probe.send_twist(rng.uniform(-1, 1, 3), s)
            probe.send_joints(JOINTS, rng.uniform(-1, 1, 4), rng.uniform(-1, 1, 4), s)
        else:
            send_bad(rng, probe, t)
        if k % 16 == 0:
            recorder.executor.spin_once(timeout_sec=0.001)
    # The node is subscribed lossless here (odometry on): it works through the whole
    # backlog first, which takes longer on a busy machine.
    assert wait_answer(recorder, process, t + 5.0, timeout=60.0), \
        f'seed {seed}:\n{process.output()}'
    assert process.alive(), f'seed {seed}:\n{process.output()}'
    messages = recorder.messages()
    assert len(messages) > 100
    for msg in messages:
        bad = [v for v in numbers(msg) if not math.isfinite(v)]
        assert not bad, f'seed {seed}: {type(msg).__name__} with {bad}'
    assert recorder.other['odom'] and recorder.other['link_poses/world']
    # SIGTERM while joint states arrive.
    for _ in range(200):
        send_bad(rng, probe, t)
    process.proc.send_signal(signal.SIGTERM)
    deadline = time.monotonic() + 20.0
    while process.alive() and time.monotonic() < deadline:
        send_bad(rng, probe, t)
    assert process.wait(5.0) == 0, f'seed {seed}:\n{process.output()}'
    text = process.output()
    assert 'Traceback' not in text, text
    assert 'invalid parameters' not in text, text


@pytest.mark.parametrize('signum', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_signals_while_joint_states_arrive_exit_zero_every_time(node_process, recorder, signum):
    rng = random.Random()
    probe = recorder.probe
    for attempt in range(4):
        process = node_process('--ros-args', '-p', 'chain.link_names:=[l1, l2, l3, l4, l5]',
                               '-p', 'chain.link_lengths:=[0.5, 0.7, 0.4, 0.9, 0.3]',
                               '-p', 'chain.joint_names:=[q1, q2, q3, q4]',
                               '-p', 'twist.assume_zero:=true', '-p', 'odometry.enabled:=true',
                               '-p', 'publish.aggregate:=true', label=f'{signum.name}{attempt}')
        assert spin_until(recorder.executor,
                          lambda: probe.joint_pub.get_subscription_count() > 0
                          or not process.alive(), 20.0)
        start, when, sent = time.monotonic(), rng.uniform(0.1, 1.0), False
        k = 0
        while process.alive() and time.monotonic() - start < 25.0:
            probe.send_joints(JOINTS, [0.01 * (k % 100)] * 4, [0.1] * 4)
            k += 1
            if not sent and time.monotonic() - start > when:
                process.proc.send_signal(signum)
                sent = True
        assert sent
        status = process.wait(5.0)
        text = process.output()
        assert status == 0 and 'Traceback' not in text, \
            f'attempt {attempt}, {signum.name} after {when:.2f} s, {k} messages:\n{text}'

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
from geometry_msgs.msg import PoseArray
from nav_msgs.msg import Odometry
import numpy as np
import pytest
from std_msgs.msg import Float64MultiArray
from support.chains import FIVE_LINK
from support.harness import node_args
from trajectory_msgs.msg import MultiDOFJointTrajectory
from visualization_msgs.msg import MarkerArray

pytestmark = pytest.mark.ros

LINKS = FIVE_LINK['chain.link_names']
JOINTS = FIVE_LINK['chain.joint_names']
EVERY_OUTPUT = dict(FIVE_LINK, **{
    'odometry.enabled': True, 'publish.link_poses': True, 'publish.markers': True,
    'publish.jacobians': True, 'publish.aggregate': True, 'tf.enabled': True,
    'twist.timeout': 10000000.0, 'publish.frames': ['proximal', 'medial', 'distal']})
TWIST_TOPICS = ([f'link_twists/{name}{suffix}' for name in LINKS
                 for suffix in ('', '_proximal', '_distal')] + ['body_frame/twist'])
OTHER_TOPICS = {'odom': Odometry, 'link_poses': PoseArray, 'link_poses/world': PoseArray,
                'markers': MarkerArray, 'link_twists_all': MultiDOFJointTrajectory,
                **{f'jacobians/{name}': Float64MultiArray for name in LINKS + ['body_frame']}}
NASTY = [math.nan, math.inf, -math.inf, 1e308, -1.5e308, 1e306, 5e-324, 1e101, 0.0]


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


def every_message(graph):
    """Return every output message the graph recorded (twists, other outputs, /diagnostics)."""
    return graph.probe.all_outputs() + [m for ms in graph.messages.values() for m in ms]


@pytest.fixture
def recorder(graph_of):
    """Return a Graph without a node, recording every output of every type."""
    other = dict(OTHER_TOPICS)
    try:
        from tf2_msgs.msg import TFMessage
    except ImportError:
        pass
    else:
        other['/tf'] = TFMessage
    return graph_of(start=False, topics=TWIST_TOPICS, subscribe=other)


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
        if recorder.spin_until(lambda: recorder.probe.outputs_at(
                stamp, ['body_frame/twist']), 0.1):
            return True
    return False


def test_random_stream_through_the_process_publishes_only_finite(node_process, recorder):
    seed = random.randrange(2 ** 32)
    rng = np.random.default_rng(seed)
    process = node_process(*node_args(EVERY_OUTPUT))
    probe = recorder.probe
    assert recorder.spin_until(lambda: probe.matched() or not process.alive(), 20.0)
    assert wait_answer(recorder, process, 1000.0), process.output()
    # The reproductions, each followed by good input.
    probe.send_twist([0.1, 0.0, 0.2], 1000.5)
    probe.send_joints(JOINTS, [0.0, 0.0, 1e308, 1e308], [0.0] * 4, 1000.5)
    probe.send_joints(JOINTS, [-1.5e308, 0.0, -1.5e308, 0.0], [0.0] * 4, 1000.6)
    probe.send_twist([0.0, 0.0, 1e306], 1001.0)
    probe.send_joints(JOINTS, [0.1, 0.2, 0.3, 0.4], [0.0] * 4, 1001.0)
    probe.send_twist([1e306, 0.0, 0.0], 1002.0)
    probe.send_joints(JOINTS, [0.1, 0.2, 0.3, 0.4], [0.0] * 4, 1002.0)
    recorder.spin_until(lambda: False, 0.2)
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
    messages = every_message(recorder)
    assert len(messages) > 100
    for msg in messages:
        bad = [v for v in numbers(msg) if not math.isfinite(v)]
        assert not bad, f'seed {seed}: {type(msg).__name__} with {bad}'
    assert recorder.messages['odom'] and recorder.messages['link_poses/world']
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
        process = node_process(*node_args(dict(FIVE_LINK, **{
            'twist.assume_zero': True, 'odometry.enabled': True, 'publish.aggregate': True})),
            label=f'{signum.name}{attempt}')
        assert recorder.spin_until(lambda: probe.joint_pub.get_subscription_count() > 0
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

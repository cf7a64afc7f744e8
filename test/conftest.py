"""
Shared set-up of the node tests: DDS on loopback in a private domain, and helpers.

At import time, before any test can call ``rclpy.init``, the DDS traffic of
this test run is confined to the loopback interface
(``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``, no static peers) and to a domain
of its own: ``PLANAR_KINEMATICS_TEST_DOMAIN`` when set, otherwise a value in
1..100 derived from the process id, so that two concurrent runs rarely share.
Every subprocess gets the same environment (:func:`ros_env`).

Helpers:

- :func:`model`: the core's chain and body frame of a dict of node parameters,
  built with ``Chain.from_description`` / ``BodyFrame.from_description``
  directly (not through the node's parameter code), with the issue's defaults;
- :func:`expected_core`: the twist every output topic should carry, from
  :func:`planar_kinematics.core.body_frame.body_velocities`;
- :func:`expected_fd`: the same, independently, by central finite differences
  of the core's forward kinematics and body-frame pose, with the base moving
  along exp(t xi_b) (plain 3x3 matrices, not the core's SE(2) code);
- :class:`Probe`: a test-side rclpy node that publishes joint states and body
  twists, records every output twist and every /rosout line of the node;
- :func:`spin_until`: a bounded spin loop;
- the ``node_process`` fixture: starts ``kinematics_node`` as a subprocess with
  its output in files, and kills it in teardown.
"""

import math
import os
import signal
import subprocess
import sys
import time

from builtin_interfaces.msg import Time
from geometry_msgs.msg import TwistStamped
from hypothesis import settings
import numpy as np
from planar_kinematics.core.body_frame import body_velocities, BodyFrame
from planar_kinematics.core.chain import Chain
import pytest
from rcl_interfaces.msg import Log
import rclpy
from rclpy.context import Context
from rclpy.qos import QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import JointState
from support.tools import Processes, ros_env  # noqa: F401 (for the tests)
import yaml

# -- network confinement: before anything initialises rclpy ---------------------

os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ['ROS_STATIC_PEERS'] = ''
os.environ['ROS_DOMAIN_ID'] = (os.environ.get('PLANAR_KINEMATICS_TEST_DOMAIN')
                               or str(1 + os.getpid() % 100))
DOMAIN_ID = int(os.environ['ROS_DOMAIN_ID'])

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG_DIR = os.path.join(REPO, 'config')
NODE_EXECUTABLE = os.path.join(os.path.dirname(sys.executable), 'kinematics_node')
NODE_NAME = 'planar_kinematics'
POINTS = ('proximal', 'medial', 'distal')

RELIABLE = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=50,
                      reliability=QoSReliabilityPolicy.RELIABLE,
                      durability=QoSDurabilityPolicy.VOLATILE)
ROSOUT = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=1000,
                    reliability=QoSReliabilityPolicy.RELIABLE,
                    durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)

CORE_TOLERANCE = 1e-9
FD_TOLERANCE = 1e-6
FD_EPS = 1e-5


# -- the expected twists ---------------------------------------------------------

class Model:
    """The core objects and node options of one parameter set."""

    def __init__(self, params):
        self.params = dict(params)
        p = self.params
        joint_types = p.get('chain.joint_types') or None
        masses = p.get('chain.link_masses') or None
        self.chain = Chain.from_description(
            link_names=list(p['chain.link_names']),
            link_lengths=list(p['chain.link_lengths']),
            joint_names=list(p['chain.joint_names']),
            joint_types=None if joint_types is None else list(joint_types),
            link_masses=None if masses is None else list(masses),
            base=p.get('chain.base', 'mobile'),
            base_link=p.get('chain.base_link') or None,
            base_pose=list(p.get('chain.base_pose', [0.0, 0.0, 0.0])))
        self.body_frame = BodyFrame.from_description(
            self.chain, kind=p.get('body_frame.type', 'com_mean'),
            link=p.get('body_frame.link', ''), point=p.get('body_frame.point', 'medial'),
            offset=list(p.get('body_frame.offset', [0.0, 0.0, 0.0])))
        self.link_names = list(p['chain.link_names'])
        self.joint_names = list(p['chain.joint_names'])
        self.mobile = p.get('chain.base', 'mobile') == 'mobile'
        self.frames = list(p.get('publish.frames', ['medial']))
        self.prefix = p.get('frame_prefix', '')
        self.body_name = p.get('body_frame.name', 'body')
        self.input_frame = p.get('twist.input_frame', 'base')

    def link_frames(self):
        """Return (topic, frame_id, point, link index) of every link twist topic."""
        out = []
        for point in self.frames:
            for i, name in enumerate(self.link_names):
                frame = name if point == 'medial' else f'{name}_{point}'
                out.append((f'link_twists/{frame}', self.prefix + frame, point, i))
        return out

    def topics(self):
        """Return every output topic (relative names)."""
        return [t for t, _, _, _ in self.link_frames()] + ['body_frame/twist']

    def frame_ids(self):
        """Return topic -> expected header.frame_id."""
        ids = {t: f for t, f, _, _ in self.link_frames()}
        ids['body_frame/twist'] = self.prefix + self.body_name
        return ids


def model(params):
    """Return the :class:`Model` of a dict of node parameters."""
    return Model(params)


def expected_core(m, r, r_dot, xi=None):
    """Return topic -> (v_x, v_y, omega) computed by the core's body_velocities."""
    r = np.asarray(r, dtype=float)
    r_dot = np.asarray(r_dot, dtype=float)
    xi = None if xi is None or not m.mobile else np.asarray(xi, dtype=float)
    links, beta = body_velocities(m.body_frame, r, r_dot, xi, m.input_frame)
    out = {}
    for topic, _, point, i in m.link_frames():
        out[topic] = np.asarray(getattr(links, 'fgh'[POINTS.index(point)]))[i]
    out['body_frame/twist'] = np.asarray(beta)
    return out


def _mat(p):
    c, s = math.cos(p[2]), math.sin(p[2])
    return np.array([[c, -s, p[0]], [s, c, p[1]], [0.0, 0.0, 1.0]])


def _inv(M):
    R, t = M[:2, :2], M[:2, 2]
    out = np.eye(3)
    out[:2, :2] = R.T
    out[:2, 2] = -R.T @ t
    return out


def _v_matrix(theta):
    if abs(theta) < 1e-6:
        a, b = 1.0 - theta * theta / 6.0, theta / 2.0
    else:
        a, b = math.sin(theta) / theta, (1.0 - math.cos(theta)) / theta
    return np.array([[a, -b], [b, a]])


def _exp(xi):
    out = np.eye(3)
    c, s = math.cos(xi[2]), math.sin(xi[2])
    out[:2, :2] = [[c, -s], [s, c]]
    out[:2, 2] = _v_matrix(xi[2]) @ np.asarray(xi[:2], dtype=float)
    return out


def _log(M):
    theta = math.atan2(M[1, 0], M[0, 0])
    v = np.linalg.solve(_v_matrix(theta), M[:2, 2])
    return np.array([v[0], v[1], theta])


def _fd_poses(m, r, r_dot, xi_b, t):
    """Return key -> world matrix of every frame at time t."""
    rt = np.asarray(r, dtype=float) + t * np.asarray(r_dot, dtype=float)
    fk = m.chain.forward_kinematics(rt)
    if m.mobile:
        # An arbitrary world placement of the base: it must cancel.
        base = _mat([0.4, -1.1, 0.8]) @ _exp(t * np.asarray(xi_b, dtype=float))
    else:
        base = np.eye(3)
    poses = {}
    for point in POINTS:
        frames = np.asarray(getattr(fk, 'fgh'[POINTS.index(point)]))
        for i in range(len(m.link_names)):
            poses[(point, i)] = base @ _mat(frames[i])
    poses['beta'] = base @ _mat(np.asarray(m.body_frame.beta(rt)))
    return poses


def _fd_body_velocities(m, r, r_dot, xi_b, eps=FD_EPS):
    plus = _fd_poses(m, r, r_dot, xi_b, eps)
    minus = _fd_poses(m, r, r_dot, xi_b, -eps)
    return {k: _log(_inv(minus[k]) @ plus[k]) / (2.0 * eps) for k in plus}


def fd_base_from_beta(m, r, r_dot, xi_beta):
    """
    Return xi_b for which beta's finite-difference body velocity is xi_beta.

    beta's body velocity is affine in xi_b; its offset and columns are found by
    finite differences and the 3x3 system solved.
    """
    c = _fd_body_velocities(m, r, r_dot, np.zeros(3))['beta']
    A = np.stack([_fd_body_velocities(m, r, r_dot, e)['beta'] - c for e in np.eye(3)], axis=1)
    return np.linalg.solve(A, np.asarray(xi_beta, dtype=float) - c)


def expected_fd(m, r, r_dot, xi=None):
    """
    Return topic -> (v_x, v_y, omega) by finite differences of the forward kinematics.

    The body velocity of frame p is log(p(-eps)^-1 p(eps)) / (2 eps), with
    p(t) = exp(t xi_b) FK(r + t r_dot) (mobile) or FK(r + t r_dot) (fixed).
    With twist.input_frame = body, xi is beta's velocity and xi_b is solved for.
    """
    xi_b = np.zeros(3)
    if m.mobile:
        xi = np.zeros(3) if xi is None else np.asarray(xi, dtype=float)
        xi_b = fd_base_from_beta(m, r, r_dot, xi) if m.input_frame == 'body' else xi
    v = _fd_body_velocities(m, r, r_dot, xi_b)
    out = {topic: v[(point, i)] for topic, _, point, i in m.link_frames()}
    out['body_frame/twist'] = v['beta']
    return out


def twist_of(msg):
    """Return (v_x, v_y, omega) of a TwistStamped."""
    return np.array([msg.twist.linear.x, msg.twist.linear.y, msg.twist.angular.z])


def check_outputs(m, outputs, r, r_dot, xi=None, stamp=None):
    """
    Assert that outputs (topic -> TwistStamped) match the core and finite differences.

    Also checks frame ids, the stamp (when given), zero unused components and
    finiteness, and that there is an output on every expected topic.
    """
    core = expected_core(m, r, r_dot, xi)
    fd = expected_fd(m, r, r_dot, xi)
    ids = m.frame_ids()
    assert set(outputs) == set(core), f'outputs on {sorted(outputs)}, expected {sorted(core)}'
    for topic, msg in outputs.items():
        got = twist_of(msg)
        assert msg.header.frame_id == ids[topic], topic
        if stamp is not None:
            assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == \
                (stamp.sec, stamp.nanosec), topic
        assert np.all(np.isfinite(got)), (topic, got)
        assert (msg.twist.linear.z, msg.twist.angular.x, msg.twist.angular.y) == (0, 0, 0)
        np.testing.assert_allclose(got, core[topic], rtol=0, atol=CORE_TOLERANCE,
                                   err_msg=f'{topic} vs the core')
        np.testing.assert_allclose(got, fd[topic], rtol=FD_TOLERANCE, atol=FD_TOLERANCE,
                                   err_msg=f'{topic} vs finite differences')


# -- params files ------------------------------------------------------------------

def _flatten(tree, prefix=''):
    flat = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            flat.update(_flatten(value, f'{prefix}{key}.'))
        else:
            flat[f'{prefix}{key}'] = value
    return flat


def read_config(name):
    """Return the flat ``/**`` parameters of config/<name>."""
    with open(os.path.join(CONFIG_DIR, name), encoding='utf-8') as stream:
        document = yaml.safe_load(stream)
    return _flatten(document['/**']['ros__parameters'])


def write_params(path, params, key='/**'):
    """Write a params file with flat dotted parameters under one node key."""
    tree = {}
    for name, value in params.items():
        node = tree
        *parents, leaf = name.split('.')
        for part in parents:
            node = node.setdefault(part, {})
        node[leaf] = value
    with open(path, 'w', encoding='utf-8') as stream:
        yaml.safe_dump({key: {'ros__parameters': tree}}, stream)
    return str(path)


# -- rclpy helpers -----------------------------------------------------------------

def stamp_msg(t):
    """Return a builtin_interfaces Time for t seconds (exact for dyadic fractions)."""
    sec = int(math.floor(t))
    return Time(sec=sec, nanosec=int(round((t - sec) * 1e9)))


def stamp_seconds(stamp):
    """Return a Time as seconds, the way the node reads it."""
    return stamp.sec + 1e-9 * stamp.nanosec


def spin_until(executor, predicate, timeout=5.0):
    """Spin the executor until predicate() or the deadline; return predicate()."""
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            return bool(predicate())
        executor.spin_once(timeout_sec=0.02)
    return True


def spin_for(executor, seconds):
    """Spin the executor for a fixed, short time (to let stray messages arrive)."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.02)


class Probe:
    """
    The test side: publishes joint states and body twists, records outputs and logs.

    Topic names are relative to the probe's own namespace unless absolute.
    """

    def __init__(self, context, topics=(), joint_topic='joint_states', twist_topic='body_twist',
                 name='probe'):
        self.node = rclpy.create_node(name, context=context, start_parameter_services=False)
        self.joint_pub = self.node.create_publisher(JointState, joint_topic, RELIABLE)
        self.twist_pub = self.node.create_publisher(TwistStamped, twist_topic, RELIABLE)
        self.received = {}
        self.subscriptions = {}
        self.logs = []
        self.node.create_subscription(Log, '/rosout', self._on_log, ROSOUT)
        self.listen(topics)

    def listen(self, topics):
        """Subscribe to more output topics."""
        for topic in topics:
            if topic in self.subscriptions:
                continue
            self.received[topic] = []
            self.subscriptions[topic] = self.node.create_subscription(
                TwistStamped, topic, lambda msg, topic=topic: self.received[topic].append(msg),
                RELIABLE)

    def _on_log(self, msg):
        if msg.name.split('.')[-1] == NODE_NAME or msg.name.endswith('/' + NODE_NAME):
            self.logs.append(msg)

    def destroy(self):
        """Destroy the probe's node."""
        self.node.destroy_node()

    def matched(self, topics=None, twist=True):
        """Return True when the node's endpoints are matched with the probe's."""
        topics = self.subscriptions if topics is None else topics
        return (self.joint_pub.get_subscription_count() > 0
                and (not twist or self.twist_pub.get_subscription_count() > 0)
                and all(self.subscriptions[t].get_publisher_count() > 0 for t in topics))

    def send_joints(self, names, positions, velocities=(), stamp=0.0):
        """Publish one JointState; stamp is seconds or a Time; return the Time used."""
        msg = JointState()
        msg.header.stamp = stamp if not isinstance(stamp, (int, float)) else stamp_msg(stamp)
        msg.name = list(names)
        msg.position = [float(v) for v in positions]
        msg.velocity = [float(v) for v in velocities]
        self.joint_pub.publish(msg)
        return msg.header.stamp

    def send_twist(self, xi, stamp=0.0, linear_z=0.0, angular_x=0.0, angular_y=0.0):
        """Publish one body twist (v_x, v_y, omega)."""
        msg = TwistStamped()
        msg.header.stamp = stamp if not isinstance(stamp, (int, float)) else stamp_msg(stamp)
        msg.header.frame_id = 'base'
        msg.twist.linear.x, msg.twist.linear.y, msg.twist.angular.z = (float(v) for v in xi)
        msg.twist.linear.z, msg.twist.angular.x, msg.twist.angular.y = (
            float(linear_z), float(angular_x), float(angular_y))
        self.twist_pub.publish(msg)
        return msg.header.stamp

    def outputs_at(self, stamp, topics=None):
        """Return topic -> the message with this stamp, for topics that have one."""
        topics = self.received if topics is None else topics
        key = (stamp.sec, stamp.nanosec)
        out = {}
        for topic in topics:
            for msg in self.received[topic]:
                if (msg.header.stamp.sec, msg.header.stamp.nanosec) == key:
                    out[topic] = msg
        return out

    def all_outputs(self):
        """Return every received output message."""
        return [msg for msgs in self.received.values() for msg in msgs]

    def warnings(self, *words):
        """Return the node's warning-or-worse log lines containing every word."""
        return [log.msg for log in self.logs
                if log.level >= Log.WARN and all(w.lower() in log.msg.lower() for w in words)]


# -- subprocesses ------------------------------------------------------------------

class NodeProcess:
    """A ``kinematics_node`` subprocess with stdout and stderr in files."""

    def __init__(self, args, directory, label):
        self.stdout_path = os.path.join(directory, f'{label}.stdout')
        self.stderr_path = os.path.join(directory, f'{label}.stderr')
        self._stdout = open(self.stdout_path, 'wb')
        self._stderr = open(self.stderr_path, 'wb')
        self.args = [NODE_EXECUTABLE] + list(args)
        self.proc = subprocess.Popen(self.args, env=ros_env(), stdin=subprocess.DEVNULL,
                                     stdout=self._stdout, stderr=self._stderr, cwd=REPO)

    def wait(self, timeout):
        """Wait for the exit; return the code (kill and fail on timeout)."""
        try:
            return self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.stop()
            pytest.fail(f'{self.args} did not exit within {timeout} s:\n{self.output()}')

    def interrupt(self, timeout=10.0):
        """Send SIGINT and return the exit code."""
        self.proc.send_signal(signal.SIGINT)
        return self.wait(timeout)

    def alive(self):
        """Return True while the process runs."""
        return self.proc.poll() is None

    def stop(self, timeout=5.0):
        """Terminate, then kill after a timeout; close the output files."""
        try:
            if self.proc.poll() is None:
                self.proc.terminate()
                try:
                    self.proc.wait(timeout=timeout)
                except subprocess.TimeoutExpired:
                    self.proc.kill()
                    self.proc.wait(timeout=timeout)
        finally:
            self._stdout.close()
            self._stderr.close()

    def stderr(self):
        """Return stderr so far."""
        self._stderr.flush()
        with open(self.stderr_path, encoding='utf-8', errors='replace') as stream:
            return stream.read()

    def output(self):
        """Return stdout and stderr so far."""
        self._stdout.flush()
        with open(self.stdout_path, encoding='utf-8', errors='replace') as stream:
            text = stream.read()
        return text + self.stderr()


@pytest.fixture
def node_process(tmp_path):
    """Return a function starting ``kinematics_node`` with arguments; kill all in teardown."""
    started = []

    def start(*args, label=None):
        process = NodeProcess(args, tmp_path, label or f'node{len(started)}')
        started.append(process)
        return process

    try:
        yield start
    finally:
        for process in started:
            process.stop()


@pytest.fixture
def processes(tmp_path):
    """Return a :class:`tools_support.Processes`; every process is stopped in teardown."""
    procs = Processes(tmp_path)
    try:
        yield procs
    finally:
        procs.stop_all()


@pytest.fixture
def ros_context():
    """Return an initialised rclpy Context of its own; shut it down in teardown."""
    context = Context()
    rclpy.init(context=context, domain_id=DOMAIN_ID,
               signal_handler_options=SignalHandlerOptions.NO)
    try:
        yield context
    finally:
        rclpy.try_shutdown(context=context)


def harness_fixture(harness_class):
    """
    Return a ``harness`` fixture: a factory of ``harness_class(ros_context, params)``.

    Every harness it made is destroyed in teardown.
    """
    @pytest.fixture
    def harness(ros_context):
        made = []

        def make(params):
            made.append(harness_class(ros_context, params))
            return made[-1]

        try:
            yield make
        finally:
            for h in made:
                h.destroy()
    return harness


# -- hypothesis profiles -------------------------------------------------------------

# fast (default): 50 fixed examples, the same on every run.  thorough: many more
# examples from a fresh seed each run; a failure prints the falsifying example and
# a @reproduce_failure(...) line that replays it (also --hypothesis-seed=N).
# Chosen by PLANAR_KINEMATICS_HYPOTHESIS (fast or thorough);
# PLANAR_KINEMATICS_HYPOTHESIS_EXAMPLES overrides the thorough count.
HYPOTHESIS_PROFILE = os.environ.get('PLANAR_KINEMATICS_HYPOTHESIS', 'fast')
settings.register_profile('fast', max_examples=50, derandomize=True, database=None)
settings.register_profile(
    'thorough', max_examples=int(os.environ.get('PLANAR_KINEMATICS_HYPOTHESIS_EXAMPLES', 1000)),
    derandomize=False, database=None, print_blob=True)
if HYPOTHESIS_PROFILE not in ('fast', 'thorough'):
    raise pytest.UsageError(f'PLANAR_KINEMATICS_HYPOTHESIS={HYPOTHESIS_PROFILE!r}: '
                            'use fast or thorough')
settings.load_profile(HYPOTHESIS_PROFILE)


def pytest_report_header(config):
    """Name the hypothesis profile in pytest's header."""
    return f'planar_kinematics hypothesis profile: {HYPOTHESIS_PROFILE} ' \
           f'({settings.default.max_examples} examples per property)'


@pytest.fixture(autouse=True, scope='session')
def min_perturbation_cache(tmp_path_factory):
    """Keep min_perturbation tables (and the subprocesses' ones) out of the user's ~/.ros."""
    os.environ['PLANAR_KINEMATICS_CACHE'] = str(tmp_path_factory.mktemp('min_perturbation'))

"""
The ROS side of the node tests: QoS profiles, a probe node, spin loops, node subprocesses.

- :class:`Probe`: a test-side rclpy node that publishes joint states and body
  twists, records every output twist and every /rosout line of the node;
- :func:`spin_until`, :func:`spin_for`: bounded spin loops;
- :class:`NodeProcess`: ``kinematics_node`` as a subprocess with its output in
  files (conftest's ``node_process`` fixture starts and stops them), and
  :func:`node_args`, its command line for a dict of parameters;
- :class:`Graph`: the one in-process node fixture: a KinematicsNode (now or
  later), a Probe and one executor spinning both, with the model-aware steps and
  the public seams (topics, /diagnostics, parameters, the ROS graph) the tests
  observe the node through (conftest's ``graph_of`` makes them and tears them down);
- :func:`harness_fixture`: a fixture factory of in-process harnesses.

The DDS confinement (loopback, a private domain) is conftest's, at import time.
"""

import math
import os
import signal
import subprocess
import sys
import time

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TwistStamped, TwistWithCovarianceStamped
from planar_kinematics.ros.node import KinematicsNode
import pytest
from rcl_interfaces.msg import Log
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from support.model import model, REPO
from support.oracles import check_outputs
from support.tools import ros_env

NODE_EXECUTABLE = os.path.join(os.path.dirname(sys.executable), 'kinematics_node')
NODE_NAME = 'planar_kinematics'

RELIABLE = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=50,
                      reliability=QoSReliabilityPolicy.RELIABLE,
                      durability=QoSDurabilityPolicy.VOLATILE)
# As robot_state_publisher publishes robot_description: latched for late joiners.
LATCHED = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=1,
                     reliability=QoSReliabilityPolicy.RELIABLE,
                     durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)
# s between two /diagnostics of a Graph's node: Graph.twist waits for one.
FAST_DIAGNOSTICS = 0.02
ROSOUT = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=1000,
                    reliability=QoSReliabilityPolicy.RELIABLE,
                    durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)


# -- rclpy helpers -----------------------------------------------------------------

def stamp_msg(t):
    """Return a builtin_interfaces Time for t seconds (exact for dyadic fractions)."""
    sec = int(math.floor(t))
    return Time(sec=sec, nanosec=int(round((t - sec) * 1e9)))


def stamp_seconds(stamp):
    """Return a Time as seconds, the way the node reads it."""
    return stamp.sec + 1e-9 * stamp.nanosec


def status_values(status):
    """Return a DiagnosticStatus's key -> value."""
    return {kv.key: kv.value for kv in status.values}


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
                 name='probe', twist_type=TwistStamped):
        self.node = rclpy.create_node(name, context=context, start_parameter_services=False)
        self.joint_pub = self.node.create_publisher(JointState, joint_topic, RELIABLE)
        self.twist_pub = self.node.create_publisher(twist_type, twist_topic, RELIABLE)
        self.received = {}
        self.subscriptions = {}
        self.logs = []
        self.twists_sent = 0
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

    def use_twist_type(self, twist_type):
        """Publish body twists as twist_type (TwistStamped or TwistWithCovarianceStamped)."""
        # One process is one DDS participant: the publisher of the old type goes first.
        topic = self.twist_pub.topic_name
        self.node.destroy_publisher(self.twist_pub)
        self.twist_pub = self.node.create_publisher(twist_type, topic, RELIABLE)

    def send_twist(self, xi, stamp=0.0, linear_z=0.0, angular_x=0.0, angular_y=0.0,
                   covariance=None):
        """
        Publish one body twist (v_x, v_y, omega) of the publisher's type; return its stamp.

        :param covariance: the 36 row-major values of a TwistWithCovarianceStamped (zeros)
        """
        msg = self.twist_pub.msg_type()
        msg.header.stamp = stamp if not isinstance(stamp, (int, float)) else stamp_msg(stamp)
        msg.header.frame_id = 'base'
        twist = msg.twist
        if isinstance(msg, TwistWithCovarianceStamped):
            twist = msg.twist.twist
            if covariance is not None:
                msg.twist.covariance = [float(v) for v in covariance]
        twist.linear.x, twist.linear.y, twist.angular.z = (float(v) for v in xi)
        twist.linear.z, twist.angular.x, twist.angular.y = (
            float(linear_z), float(angular_x), float(angular_y))
        self.twist_pub.publish(msg)
        self.twists_sent += 1
        return msg.header.stamp

    def send_twist_bytes(self, data):
        """Publish serialized bytes on the twist topic (counted in ``twists_sent``)."""
        self.twist_pub.publish(data)
        self.twists_sent += 1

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


# -- the in-process graph, subprocesses -------------------------------------------

class Graph:
    """
    The one in-process node fixture: a KinematicsNode, a :class:`Probe`, one executor.

    The node is reached only through public seams: topics, parameters, the ROS
    graph.  ``body_twist taken`` on /diagnostics tells when the node took a
    twist, so the fixture runs the node with a short ``diagnostics.period``
    unless the parameters set one.

    :param params: parameter name -> value of the node (``parameter_overrides``)
    :param topics: TwistStamped output topics the probe records
    :param cli_args: the node's command line, e.g. ``['--ros-args', '--params-file', path]``
    :param sim_time: run the node on ``use_sim_time`` with a /clock publisher on the probe
    :param subscribe: topic -> message type (or (type, QoS)) the probe records as well
    :param start: create the node now; False: the probe only, ``start`` the node later
    :param model: with chain parameters, expect their :mod:`support.model` Model
        (``use``); False for a chain it cannot build (a min_perturbation frame)
    :param match: spin until the node and probe are matched (only when started now)
    :param unmatched: recorded topics not waited for (published later, or perhaps never)
    :param executor: the executor class (rclpy.experimental.EventsExecutor, say)
    :param probe: keyword arguments of :class:`Probe` (name, joint_topic, twist_topic,
        twist_type)
    """

    def __init__(self, context, params=None, topics=(), cli_args=None, sim_time=False,
                 subscribe=None, start=True, match=True, model=True, unmatched=(),
                 executor=SingleThreadedExecutor, **probe):
        self.context = context
        self.sim_time = sim_time
        self.node = None
        self.model = None
        self._twist_wanted = False   # until a model says so (use)
        self.probe = Probe(context, topics, **probe)
        self.executor = executor(context=context)
        self.executor.add_node(self.probe.node)
        self.clock_pub = (self.probe.node.create_publisher(Clock, '/clock', RELIABLE)
                          if sim_time else None)
        self.messages = {}
        self._subscriptions = {}
        self._unmatched = {'/diagnostics', *unmatched}
        self.subscribe(dict(subscribe or {}, **{'/diagnostics': DiagnosticArray}))
        self._publishers = {}
        self._twists_taken = 0
        self._twists_counted = 0   # probe.twists_sent when _twists_taken was read
        if start:
            try:
                self.start(params, cli_args, model)
            except Exception:   # a node refusing its parameters: no probe left behind
                self.destroy()
                raise
            if match:
                assert self.spin_until(self.matched), 'node and probe did not match'

    # -- set-up ------------------------------------------------------------------

    def start(self, params=None, cli_args=None, model=True):
        """Create the node (params as overrides, cli_args its command line); return it."""
        params = dict(params or {})
        overrides = dict(params)
        overrides.setdefault('diagnostics.period', FAST_DIAGNOSTICS)
        if self.sim_time:
            overrides['use_sim_time'] = True
        self.node = KinematicsNode(context=self.context, cli_args=cli_args, parameter_overrides=[
            Parameter(name, value=value) for name, value in overrides.items()])
        self.executor.add_node(self.node)
        if model and 'chain.link_names' in params:
            self.use(params, match=False)
        return self.node

    def use(self, params, match=True):
        """Expect the chain of these parameters (support.model) and record its twist topics."""
        self.model = model(params)
        self._twist_wanted = self.model.mobile and params.get('twist.source', 'topic') == 'topic'
        self.probe.listen(self.model.topics())
        if match:
            assert self.spin_until(self.matched), 'new output topics did not match'

    def subscribe(self, topics, qos=RELIABLE):
        """
        Record messages of more topics: {topic: type or (type, QoS)}; see ``messages``.

        :return: the list of the (last) topic's messages
        """
        got = None
        for topic, kind in topics.items():
            kind, profile = kind if isinstance(kind, tuple) else (kind, qos)
            if topic not in self._subscriptions:
                self.messages[topic] = []
                self._subscriptions[topic] = self.probe.node.create_subscription(
                    kind, topic, self.messages[topic].append, profile)
            got = self.messages[topic]
        return got

    def publisher(self, topic, msg_type, qos=RELIABLE):
        """Return the probe's publisher of a topic (made once), e.g. robot_description."""
        if topic not in self._publishers:
            self._publishers[topic] = self.probe.node.create_publisher(msg_type, topic, qos)
        return self._publishers[topic]

    def describe(self, text):
        """Publish a robot_description, latched as robot_state_publisher does."""
        self.publisher('robot_description', String, LATCHED).publish(String(data=text))

    def matched(self):
        """
        Return True when the node's inputs and recorded outputs match the probe's.

        The outputs are the current model's twist topics (not those of a chain
        it served before) and the recorded topics but /diagnostics and ``unmatched``.
        """
        twists = None if self.model is None else self.model.topics()
        return self.probe.matched(twists, twist=self._twist_wanted) and all(
            s.get_publisher_count() > 0 for topic, s in self._subscriptions.items()
            if topic not in self._unmatched) and (
            self.clock_pub is None or self.clock_pub.get_subscription_count() > 0)

    # -- spinning ------------------------------------------------------------------

    def spin_until(self, predicate, timeout=5.0):
        """Spin until predicate() is true; return whether it became so in time."""
        return spin_until(self.executor, predicate, timeout)

    def spin_for(self, seconds):
        """Spin for a fixed, short time (to let stray messages arrive)."""
        spin_for(self.executor, seconds)

    def set_clock(self, t):
        """Publish /clock = t (sim_time) and spin until the node's clock reads it."""
        self.clock_pub.publish(Clock(clock=stamp_msg(t)))
        target = round(t * 1e9)
        assert self.spin_until(lambda: self.node.get_clock().now().nanoseconds == target), \
            f'the node clock did not reach {t}'

    # -- inputs and outputs ----------------------------------------------------------

    def joints(self, r, r_dot=None, stamp=0.0, names=None):
        """Publish a JointState with every joint of the model, or with names; return its stamp."""
        names = self.model.joint_names if names is None else names
        return self.probe.send_joints(names, r, () if r_dot is None else r_dot, stamp)

    def twist(self, xi, stamp=0.0, **extra):
        """
        Publish a body twist and spin until the node has taken it (/diagnostics says so).

        A following JointState cannot overtake it then.  Fails when the node
        received it but did not take it (dropped), also after twists the probe
        sent without this step (their count is read first).
        """
        self.twists_counted()
        sent = self.probe.send_twist(xi, stamp, **extra)
        self.twist_taken()
        return sent

    def twists_counted(self, timeout=5.0):
        """
        Spin until the node received every twist sent so far; note how many it took.

        ``twist_taken`` then asserts one more than these: without this, a twist the
        probe sent on its own and the node took would pass for a later one dropped.
        """
        if self.probe.twists_sent == self._twists_counted:
            return
        values = self.wait_diagnostics(
            lambda v: int(v['body_twist received']) >= self.probe.twists_sent, timeout)
        self._twists_taken = int(values['body_twist taken'])
        self._twists_counted = self.probe.twists_sent

    def twist_taken(self, timeout=5.0):
        """Spin until the node received every twist sent; assert it took one more since."""
        values = self.wait_diagnostics(
            lambda v: int(v['body_twist received']) >= self.probe.twists_sent, timeout)
        taken = int(values['body_twist taken'])
        assert taken > self._twists_taken, f'the node did not take the body twist: {values}'
        self._twists_taken = taken
        self._twists_counted = self.probe.twists_sent

    def wait(self, stamp, topics=None, timeout=5.0):
        """Spin until every twist topic (the model's) has a message of this stamp; return them."""
        topics = self.model.topics() if topics is None else topics
        self.spin_until(lambda: len(self.probe.outputs_at(stamp, topics)) == len(topics),
                        timeout)
        return self.probe.outputs_at(stamp, topics)

    def step(self, r, r_dot, stamp, xi=None):
        """Send one complete JointState; check the answer against the model's core and FD."""
        sent = self.joints(r, r_dot, stamp)
        outputs = self.wait(sent)
        check_outputs(self.model, outputs, r, r_dot, xi, sent)
        return outputs

    def at(self, topic, stamp, timeout=5.0):
        """Spin until a recorded (``subscribe``) message with this stamp arrives; return it."""
        key = (stamp.sec, stamp.nanosec)

        def found():
            return [m for m in self.messages[topic]
                    if (m.header.stamp.sec, m.header.stamp.nanosec) == key]
        assert self.spin_until(found, timeout), f'no {topic} at {key}'
        return found()[-1]

    def wait_warning(self, *words, timeout=5.0):
        """Spin until the node logged a warning containing every word; return them."""
        self.spin_until(lambda: self.probe.warnings(*words), timeout)
        return self.probe.warnings(*words)

    def no_output_at(self, stamp):
        """Assert that no twist output carries this stamp."""
        got = self.probe.outputs_at(stamp)
        assert not got, f'unexpected output for stamp {stamp}: {sorted(got)}'

    def all_finite(self):
        """Assert that every twist output received so far is finite."""
        for msg in self.probe.all_outputs():
            values = [msg.twist.linear.x, msg.twist.linear.y, msg.twist.linear.z,
                      msg.twist.angular.x, msg.twist.angular.y, msg.twist.angular.z]
            assert all(math.isfinite(v) for v in values), msg

    # -- /diagnostics, parameters, the ROS graph ---------------------------------------

    def statuses(self):
        """Return the DiagnosticStatus of every /diagnostics report received, oldest first."""
        return [m.status[0] for m in self.messages['/diagnostics'] if m.status]

    def diagnostics(self):
        """Return the key -> value of every /diagnostics report received, oldest first."""
        return [status_values(status) for status in self.statuses()]

    def wait_status(self, predicate, timeout=5.0, since=0):
        """
        Spin until a report from the since-th on satisfies predicate(status); return the first.

        The first: the report of the window in which what it counts happened.
        """
        def found():
            return [s for s in self.statuses()[since:] if predicate(s)]
        assert self.spin_until(found, timeout), \
            f'no /diagnostics report as awaited; last: {self.diagnostics()[-1:]}'
        return found()[0]

    def wait_diagnostics(self, predicate=lambda values: True, timeout=5.0):
        """Spin until a new /diagnostics report satisfies predicate(values); return its values."""
        return status_values(self.wait_status(lambda s: predicate(status_values(s)), timeout,
                                              since=len(self.statuses())))

    def set_parameters(self, params):
        """Set parameters of the node; return the SetParametersResults."""
        return self.node.set_parameters([Parameter(n, value=v) for n, v in params.items()])

    def subscription_qos(self, topic):
        """Return the QoS profile of the node's subscription of a topic (the ROS graph's)."""
        infos = self.endpoints(topic, publishers=False)
        assert infos, f'the node has no subscription of {topic}'
        return infos[-1].qos_profile

    def endpoints(self, topic, publishers=True):
        """Return the ROS graph's endpoint infos of the node under test on a topic."""
        node = self.probe.node
        name = self.probe.node.resolve_topic_name(topic)
        infos = (node.get_publishers_info_by_topic(name) if publishers
                 else node.get_subscriptions_info_by_topic(name))
        return [i for i in infos if i.node_name == NODE_NAME]

    def destroy(self):
        """Shut the executor down, destroy the probe and the node (once; again: nothing)."""
        if self.executor is None:
            return
        self.executor.shutdown(timeout_sec=1.0)
        self.executor = None
        self.probe.destroy()
        if self.node is not None:
            self.node.destroy_node()


def node_args(params):
    """Return the node's command line (``--ros-args -p name:=value ...``) for these parameters."""
    args = ['--ros-args']
    for name, value in params.items():
        text = str(value).lower() if isinstance(value, bool) else str(value)
        args += ['-p', f'{name}:={text}']
    return args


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

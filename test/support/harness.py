"""
The ROS side of the node tests: QoS profiles, a probe node, spin loops, node subprocesses.

- :class:`Probe`: a test-side rclpy node that publishes joint states and body
  twists, records every output twist and every /rosout line of the node;
- :func:`spin_until`, :func:`spin_for`: bounded spin loops;
- :class:`NodeProcess`: ``kinematics_node`` as a subprocess with its output in
  files (conftest's ``node_process`` fixture starts and stops them);
- :class:`Graph`: a KinematicsNode, a Probe and one executor spinning both
  (conftest's ``graph_of`` fixture makes them and tears them down);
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
from geometry_msgs.msg import TwistStamped
from planar_kinematics.ros.node import KinematicsNode
import pytest
from rcl_interfaces.msg import Log
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy
from sensor_msgs.msg import JointState
from support.model import REPO
from support.tools import ros_env

NODE_EXECUTABLE = os.path.join(os.path.dirname(sys.executable), 'kinematics_node')
NODE_NAME = 'planar_kinematics'

RELIABLE = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=50,
                      reliability=QoSReliabilityPolicy.RELIABLE,
                      durability=QoSDurabilityPolicy.VOLATILE)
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

class Graph:
    """
    A KinematicsNode of parameter overrides, a :class:`Probe` and an executor of both.

    :param params: parameter name -> value of the node
    :param topics: output topics the probe records
    """

    def __init__(self, context, params, topics=(), **probe):
        self.node = KinematicsNode(context=context, parameter_overrides=[
            Parameter(name, value=value) for name, value in params.items()])
        self.probe = Probe(context, topics, **probe)
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.node)
        self.executor.add_node(self.probe.node)

    def spin_until(self, predicate, timeout=5.0):
        """Spin until predicate() is true; return whether it became so in time."""
        return spin_until(self.executor, predicate, timeout)

    def destroy(self):
        """Shut the executor down, destroy the probe and the node."""
        self.executor.shutdown(timeout_sec=1.0)
        self.probe.destroy()
        self.node.destroy_node()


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

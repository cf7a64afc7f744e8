"""
The ROS 2 node: joint states and body twist in, a TwistStamped per link frame out.

A thin adapter: parameters -> :func:`~planar_kinematics.parameters.build_config`,
messages -> :class:`~planar_kinematics.inputs.InputTracker`, kinematics ->
:func:`~planar_kinematics.body_frame.body_velocities`, results -> messages.
"""

import math
import sys
import time

from geometry_msgs.msg import TwistStamped
from planar_kinematics.body_frame import body_velocities
from planar_kinematics.chain import POINTS
from planar_kinematics.inputs import InputTracker
from planar_kinematics.parameters import build_config, NODE_NAME, PARAMETERS
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.qos import (qos_profile_sensor_data, QoSDurabilityPolicy, QoSHistoryPolicy,
                       QoSProfile, QoSReliabilityPolicy)
from rclpy.qos_overriding_options import QoSOverridingOptions
from sensor_msgs.msg import JointState

OUTPUT_QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=10,
                        reliability=QoSReliabilityPolicy.RELIABLE,
                        durability=QoSDurabilityPolicy.VOLATILE)
WARN_PERIOD = 2.0  # seconds between two warnings of one kind
SPIN_STEP = 0.2  # seconds: longest wait before a signal is noticed


def _seconds(stamp):
    return stamp.sec + 1e-9 * stamp.nanosec


class KinematicsNode(Node):
    """Publishes the body velocity of every link frame and of the body frame beta."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        for name, (default, description) in PARAMETERS.items():
            # Dynamic typing lets [1, 2] stand for [1.0, 2.0]; build_config checks types.
            self.declare_parameter(name, default, ParameterDescriptor(
                description=description, dynamic_typing=True))
        self._last_warning = {}
        self._warned_components = False
        self._config = None
        self._inputs = None
        self._outputs = {}
        self._twist_subscription = None
        self._apply(build_config(self._parameter_values()))
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self._joint_subscription = self.create_subscription(
            JointState, 'joint_states', self._on_joint_state, qos_profile_sensor_data,
            qos_overriding_options=QoSOverridingOptions.with_default_policies())
        chain = self._config.chain
        self.get_logger().info(
            f'{chain.base} chain of {chain.N} links {list(chain.link_names)}, body frame '
            f'{self._config.body_frame.kind}, publishing {len(self._link_topics)} link twists')

    # -- configuration ---------------------------------------------------

    def _parameter_values(self, changes=()):
        values = {name: self.get_parameter(name).value for name in PARAMETERS}
        values.update((p.name, p.value) for p in changes)
        return values

    def _on_set_parameters(self, changes):
        if not any(p.name in PARAMETERS for p in changes):
            return SetParametersResult(successful=True)
        try:
            config = build_config(self._parameter_values(changes))
        except ValueError as error:
            return SetParametersResult(successful=False, reason=str(error))
        self._apply(config)
        self.get_logger().info('parameters changed: ' + ', '.join(p.name for p in changes))
        return SetParametersResult(successful=True)

    def _apply(self, config):
        """Switch to a validated config: topics, twist subscription, input state."""
        prefix = config.frame_prefix
        wanted = {f'link_twists/{frame}': prefix + frame for _, _, frame in config.link_topics()}
        wanted['body_frame/twist'] = prefix + config.body_frame_name
        for topic in list(self._outputs):
            if topic not in wanted:
                self.destroy_publisher(self._outputs.pop(topic)[0])
        for topic, frame_id in wanted.items():
            if topic not in self._outputs:
                self._outputs[topic] = (
                    self.create_publisher(TwistStamped, topic, OUTPUT_QOS), TwistStamped())
            self._outputs[topic][1].header.frame_id = frame_id
        # Per link frame, in publishing order: (publisher, message, point index, link).
        self._link_topics = [
            (*self._outputs[f'link_twists/{frame}'], POINTS.index(point), i)
            for point, i, frame in config.link_topics()]
        self._beta_topic = self._outputs['body_frame/twist']
        if config.chain.mobile and self._twist_subscription is None:
            self._twist_subscription = self.create_subscription(
                TwistStamped, 'body_twist', self._on_body_twist, qos_profile_sensor_data,
                qos_overriding_options=QoSOverridingOptions.with_default_policies())
        elif not config.chain.mobile and self._twist_subscription is not None:
            self.destroy_subscription(self._twist_subscription)
            self._twist_subscription = None
        self._inputs = InputTracker(config, previous=self._inputs)
        self._config = config

    # -- messages --------------------------------------------------------

    def _warn(self, kind, text):
        now = time.monotonic()
        if now - self._last_warning.get(kind, -math.inf) >= WARN_PERIOD:
            self._last_warning[kind] = now
            self.get_logger().warning(text)

    def _time_of(self, stamp):
        t = _seconds(stamp)
        return t if t != 0.0 else self.get_clock().now().nanoseconds * 1e-9

    def _on_body_twist(self, msg):
        linear, angular = msg.twist.linear, msg.twist.angular
        reason = self._inputs.body_twist(self._time_of(msg.header.stamp),
                                         (linear.x, linear.y, angular.z))
        if reason is not None:
            self._warn('body_twist', f'body_twist dropped: {reason}')
        elif not self._warned_components and (linear.z or angular.x or angular.y):
            self._warned_components = True
            self.get_logger().warning(
                'body_twist has non-zero linear.z, angular.x or angular.y: a planar chain '
                'uses only linear.x, linear.y and angular.z; the others are ignored')

    def _on_joint_state(self, msg):
        config, inputs = self._config, self._inputs
        stamp = msg.header.stamp
        t = self._time_of(stamp)
        reason = inputs.joint_state(t, msg.name, msg.position, msg.velocity)
        if reason is not None:
            self._warn('joint_states', f'joint_states dropped: {reason}')
            return
        if not inputs.complete:
            self._warn('waiting', f'waiting for joint_states of {inputs.missing()}')
            return
        xi = inputs.twist_at(t) if config.chain.mobile else None
        if config.chain.mobile and xi is None:
            self._warn('stale', f'no body_twist within twist.timeout = {config.twist_timeout} s:'
                                ' not publishing (set twist.assume_zero to use zero)')
            return
        xi_links, xi_beta = body_velocities(config.body_frame, inputs.r, inputs.r_dot, xi,
                                            config.input_frame, config.publish_frames)
        twists = [None if x is None else x.tolist() for x in xi_links]
        xi_beta = xi_beta.tolist()
        if not all(math.isfinite(v) for v in xi_beta) or not all(
                math.isfinite(v) for x in twists if x is not None for row in x for v in row):
            self._warn('non_finite', 'kinematics gave a non-finite result: not publishing')
            return
        if stamp.sec == 0 and stamp.nanosec == 0:
            stamp = self.get_clock().now().to_msg()
        for publisher, message, point, i in self._link_topics:
            self._publish(publisher, message, stamp, twists[point][i])
        self._publish(*self._beta_topic, stamp, xi_beta)

    @staticmethod
    def _publish(publisher, message, stamp, xi):
        message.header.stamp = stamp
        twist = message.twist
        twist.linear.x, twist.linear.y, twist.angular.z = xi
        publisher.publish(message)


def spin(node):
    """
    Spin a node on the EventsExecutor until shutdown, SIGINT or SIGTERM.

    The EventsExecutor costs about half of the default executor per callback.
    Its spin() stays in C++ and never sees SIGINT, so spin in bounded steps:
    between two steps Python's signal handling (and rclpy's) gets to run.
    """
    executor = EventsExecutor(context=node.context)
    executor.add_node(node)
    try:
        while node.context.ok():
            executor.spin_once(timeout_sec=SPIN_STEP)
    finally:
        executor.remove_node(node)


def main(args=None):
    """Run the node until Ctrl-C or shutdown; exit 1 on invalid parameters."""
    rclpy.init(args=args)
    node, status = None, 0
    try:
        node = KinematicsNode()
        spin(node)
    except ValueError as error:
        rclpy.logging.get_logger(NODE_NAME).fatal(f'invalid parameters: {error}')
        status = 1
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return status


if __name__ == '__main__':
    sys.exit(main())

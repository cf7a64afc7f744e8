"""
The ROS 2 node: joint states and body twist in, a TwistStamped per link frame out.

A thin adapter: parameters -> :func:`~planar_kinematics.parameters.build_config`,
messages -> :class:`~planar_kinematics.pipeline.Pipeline` (the per-message
computation the offline tools share), results -> messages.
The optional world-frame outputs (odometry, link poses, RViz markers, other
velocity representations, Jacobians) come from
:class:`~planar_kinematics.world.WorldOutputs` the same way.
"""

import math
import sys
import time

from geometry_msgs.msg import TwistStamped, TwistWithCovarianceStamped
from planar_kinematics import messages
from planar_kinematics.chain import POINTS
from planar_kinematics.parameters import build_config, NODE_NAME, PARAMETERS
from planar_kinematics.pipeline import (DROPPED, frame_ids, NON_FINITE, Pipeline, PUBLISHED,
                                        STALE, WAITING)
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import (qos_profile_sensor_data, QoSDurabilityPolicy, QoSHistoryPolicy,
                       QoSProfile, QoSReliabilityPolicy)
from rclpy.qos_overriding_options import QoSOverridingOptions
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from std_srvs.srv import Trigger
from trajectory_msgs.msg import MultiDOFJointTrajectory

# As robot_state_publisher publishes robot_description: latched for late joiners.
DESCRIPTION_QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=1,
                             reliability=QoSReliabilityPolicy.RELIABLE,
                             durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)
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
        self._pipeline = None
        self._outputs = {}
        self._twist_subscription = None
        self._world_outputs = {}
        self._aggregate = None
        self._covariance_outputs = {}
        self._description_subscription = None
        self._robot_description = None   # the latest robot_description from the topic
        values = self._parameter_values()
        self._subscribe_description(values)
        if not self._waits_for_description(values):
            self._apply(build_config(values))
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self._joint_subscription = self.create_subscription(
            JointState, 'joint_states', self._on_joint_state, qos_profile_sensor_data,
            qos_overriding_options=QoSOverridingOptions.with_default_policies())
        self._reset_service = self.create_service(Trigger, 'odometry/reset',
                                                  self._on_odometry_reset)
        if self._config is None:
            self.get_logger().info('chain.description urdf: waiting for robot_description on '
                                   f'{self.resolve_topic_name("robot_description")}')
        else:
            self._log_chain()

    def _log_chain(self):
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
        for p in changes:
            if p.name in PARAMETERS and p.type_ == Parameter.Type.NOT_SET:
                # rclpy would undeclare it; an empty list restores a derived default.
                return SetParametersResult(
                    successful=False, reason=f'{p.name} cannot be unset; set it to [] or a '
                                             'value instead')
        values = self._parameter_values(changes)
        if self._waits_for_description(values):
            # Nothing to validate the chain against yet: taken, checked on arrival.
            self._subscribe_description(values)
            return SetParametersResult(successful=True)
        try:
            config = build_config(values, self._robot_description)
        except ValueError as error:
            return SetParametersResult(successful=False, reason=str(error))
        self._subscribe_description(values)
        self._apply(config)
        self.get_logger().info('parameters changed: ' + ', '.join(p.name for p in changes))
        return SetParametersResult(successful=True)

    def _apply(self, config):
        """Switch to a validated config: topics, twist subscription, input state."""
        link_ids, beta_id = frame_ids(config)
        wanted = {f'link_twists/{frame}': frame_id for frame, frame_id in link_ids.items()}
        wanted['body_frame/twist'] = beta_id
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
        twist_type = TwistWithCovarianceStamped if config.twist_covariance else TwistStamped
        if self._twist_subscription is not None and (
                not config.chain.mobile or self._twist_subscription.msg_type is not twist_type):
            self.destroy_subscription(self._twist_subscription)
            self._twist_subscription = None
        if config.chain.mobile and self._twist_subscription is None:
            self._twist_subscription = self.create_subscription(
                twist_type, 'body_twist', self._on_body_twist, qos_profile_sensor_data,
                qos_overriding_options=QoSOverridingOptions.with_default_policies())
        self._apply_covariance(config)
        self._apply_world(config)
        self._apply_aggregate(config)
        self._pipeline = Pipeline(config, previous=self._pipeline)
        self._config = config

    # -- the chain from the URDF (chain.description urdf) -----------------

    def _waits_for_description(self, values):
        """Whether these values need a robot_description that has not come yet."""
        return (values['chain.description'] == 'urdf'
                and not str(values['robot_description']).strip()
                and self._robot_description is None)

    def _subscribe_description(self, values):
        """Subscribe to robot_description with chain.description urdf, else unsubscribe."""
        wanted = values['chain.description'] == 'urdf'
        if wanted and self._description_subscription is None:
            self._description_subscription = self.create_subscription(
                String, 'robot_description', self._on_robot_description, DESCRIPTION_QOS)
        elif not wanted and self._description_subscription is not None:
            self.destroy_subscription(self._description_subscription)
            self._description_subscription = None

    def _on_robot_description(self, msg):
        """Apply a new URDF from the topic like a validated parameter change."""
        text = msg.data
        if text == self._robot_description:
            return
        values = self._parameter_values()
        if values['chain.description'] != 'urdf' or str(values['robot_description']).strip():
            self._robot_description = text   # the parameter is in use; kept for later
            return
        try:
            config = build_config(values, text)
        except ValueError as error:
            keeping = ('keeping the previous chain' if self._config is not None
                       else 'still waiting for a valid one')
            self.get_logger().warning(f'robot_description refused, {keeping}: {error}')
            return
        first = self._config is None
        self._robot_description = text
        self._apply(config)
        if first:
            self._log_chain()
        else:
            self.get_logger().info('robot_description changed: chain of '
                                   f'{config.chain.N} links {list(config.chain.link_names)}')

    # -- covariances (twist.covariance) ---------------------------------

    def _apply_covariance(self, config):
        """Create or destroy link_twists_cov/<frame> and body_frame/twist_cov."""
        wanted = {}
        if config.twist_covariance:
            prefix = config.frame_prefix
            wanted = {f'link_twists_cov/{frame}': prefix + frame
                      for _, _, frame in config.link_topics()}
            wanted['body_frame/twist_cov'] = prefix + config.body_frame_name
        outputs = self._covariance_outputs
        for topic in list(outputs):
            if topic not in wanted:
                self.destroy_publisher(outputs.pop(topic)[0])
        for topic, frame_id in wanted.items():
            publisher = (outputs[topic][0] if topic in outputs else self.create_publisher(
                TwistWithCovarianceStamped, topic, OUTPUT_QOS))
            outputs[topic] = (publisher, messages.twist_with_covariance_message(frame_id))
        # (publisher, message, point index, link index) per link frame, then beta's pair.
        self._covariance_topics = [
            (*outputs[f'link_twists_cov/{frame}'], POINTS.index(point), i)
            for point, i, frame in config.link_topics()] if wanted else []
        self._covariance_beta = outputs.get('body_frame/twist_cov')

    def _publish_covariances(self, stamp, covariances):
        """Publish the body velocities with their propagated covariances."""
        links, sigma = covariances.links, covariances.sigma_links
        for publisher, message, point, i in self._covariance_topics:
            messages.fill_twist_with_covariance(message, stamp, links[point][i], sigma[point][i])
            publisher.publish(message)
        publisher, message = self._covariance_beta
        messages.fill_twist_with_covariance(message, stamp, covariances.beta,
                                            covariances.sigma_beta)
        publisher.publish(message)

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
        twist, covariance = msg.twist, None
        if isinstance(msg, TwistWithCovarianceStamped):
            twist, covariance = twist.twist, twist.covariance
        linear, angular = twist.linear, twist.angular
        reason = self._pipeline.body_twist(self._time_of(msg.header.stamp),
                                           (linear.x, linear.y, angular.z), covariance)
        if reason is not None:
            self._warn('body_twist', f'body_twist dropped: {reason}')
        elif not self._warned_components and (linear.z or angular.x or angular.y):
            self._warned_components = True
            self.get_logger().warning(
                'body_twist has non-zero linear.z, angular.x or angular.y: a planar chain '
                'uses only linear.x, linear.y and angular.z; the others are ignored')

    def _on_joint_state(self, msg):
        if self._pipeline is None:
            self._warn('robot_description', 'joint_states ignored: waiting for '
                                            'robot_description (chain.description urdf)')
            return
        stamp = msg.header.stamp
        update = self._pipeline.joint_state(self._time_of(stamp), msg.name, msg.position,
                                            msg.velocity)
        if update.world is not None and update.world.skipped is not None:
            self._warn('odometry', f'odometry: {update.world.skipped}')
        if update.outcome != PUBLISHED:
            self._warn_about(update)
            return
        if stamp.sec == 0 and stamp.nanosec == 0:
            stamp = self.get_clock().now().to_msg()
        links = update.links
        for publisher, message, point, i in self._link_topics:
            self._publish(publisher, message, stamp, links[point][i])
        self._publish(*self._beta_topic, stamp, update.beta)
        if update.covariances is not None:
            self._publish_covariances(stamp, update.covariances)
        if update.world is not None:
            self._publish_world(stamp, update.world, update.covariances)
        if update.poses is not None and self._aggregate is not None:
            self._publish_aggregate(stamp, update)

    def _warn_about(self, update):
        if update.outcome == DROPPED:
            self._warn(f'joint_states/{update.reason.kind}',
                       f'joint_states dropped: {update.reason}')
        elif update.outcome == NON_FINITE:
            self._warn(NON_FINITE, f'joint_states dropped: {update.reason}')
        elif update.outcome == STALE:
            self._warn(STALE, f'{update.reason}: not publishing (set twist.assume_zero to '
                              'use zero)')
        elif update.outcome == WAITING:
            self._warn(WAITING, update.reason)

    @staticmethod
    def _publish(publisher, message, stamp, xi):
        messages.fill_twist_stamped(message, stamp, xi)
        publisher.publish(message)

    # -- all link frames in one message (publish.aggregate) ----------------

    def _apply_aggregate(self, config):
        """Create or destroy link_twists_all; one trajectory point, a slot per frame and beta."""
        if not config.publish_aggregate:
            if self._aggregate is not None:
                self.destroy_publisher(self._aggregate[0])
            self._aggregate = None
            return
        publisher = (self._aggregate[0] if self._aggregate is not None
                     else self.create_publisher(MultiDOFJointTrajectory, 'link_twists_all',
                                                OUTPUT_QOS))
        self._aggregate = (publisher, messages.aggregate_message(config))

    def _publish_aggregate(self, stamp, update):
        publisher, message = self._aggregate
        slots = [(k, i) for _, _, k, i in self._link_topics]
        messages.fill_aggregate(message, stamp, slots, update.poses, update.links, update.beta)
        publisher.publish(message)

    # -- world-frame outputs (planar_kinematics.world) ---------------------

    def _apply_world(self, config):
        """Create the world-frame publishers a config enables and destroy the others."""
        wanted, jacobian_topics = messages.world_messages(config)
        for topic in list(self._world_outputs):
            if topic not in wanted:
                self.destroy_publisher(self._world_outputs.pop(topic)[0])
        for topic, message in wanted.items():
            publisher = (self._world_outputs[topic][0] if topic in self._world_outputs
                         else self.create_publisher(type(message), topic, OUTPUT_QOS))
            self._world_outputs[topic] = (publisher, message)
        if 'odom' in wanted:
            messages.set_covariance_diagonal(wanted['odom'].pose.covariance,
                                             config.pose_covariance_diagonal)
        # (publisher, message, point index or None for beta, link index)
        self._jacobian_topics = [
            (*self._world_outputs[topic], None if point is None else POINTS.index(point), i)
            for topic, point, i in jacobian_topics]

    def _publish_world(self, stamp, update, covariances=None):
        """Publish the world-frame outputs of one :class:`world.Update`."""
        outputs = self._world_outputs
        if 'odom' in outputs and update.pose is not None:
            publisher, message = outputs['odom']
            messages.fill_odometry(message, stamp, update.pose.tolist(), update.xi_beta.tolist())
            if covariances is not None:
                messages.set_planar_covariance(message.twist.covariance, covariances.sigma_beta)
            publisher.publish(message)
        for topic, poses in (('link_poses', update.links_beta),
                             ('link_poses/world', update.links_world)):
            if topic in outputs and poses is not None:
                publisher, message = outputs[topic]
                messages.fill_pose_array(message, stamp, poses.tolist())
                publisher.publish(message)
        if 'markers' in outputs:
            publisher, message = outputs['markers']
            messages.fill_markers(message, stamp, update.links_beta.tolist())
            publisher.publish(message)
            messages.markers_published(message)
        if update.jacobians is not None:
            J_links, J_beta = update.jacobians
            for publisher, message, point, i in self._jacobian_topics:
                J = J_beta if point is None else J_links[point][i]
                message.data = J.ravel().tolist()
                publisher.publish(message)

    def _on_odometry_reset(self, request, response):
        """Serve odometry/reset (std_srvs/Trigger): back to the identity."""
        world_outputs = None if self._pipeline is None else self._pipeline.world
        odometry = None if world_outputs is None else world_outputs.odometry
        if odometry is None:
            response.success = False
            response.message = 'odometry.enabled is false: nothing to reset'
        else:
            odometry.reset()
            response.success = True
            response.message = ('odometry reset to the identity: the next joint state starts '
                                'the integration again')
            self.get_logger().info(response.message)
        return response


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
        while node.context.ok() and not getattr(node, 'done', False):
            executor.spin_once(timeout_sec=SPIN_STEP)
    finally:
        executor.remove_node(node)


def run(make_node, name, args=None):
    """
    Run a node the Jazzy way: init, spin until done or shutdown, destroy, try_shutdown.

    Ctrl-C and SIGTERM end it with status 0 and no traceback; a ValueError from
    the node's constructor (invalid parameters) with one fatal log line and 1.
    A node with a ``done`` attribute stops spinning when it becomes true.

    :param make_node: the node class (or any callable returning a node)
    :param name: the logger name of the fatal line
    :return: the process exit status
    """
    rclpy.init(args=args)
    node, status = None, 0
    try:
        node = make_node()
        spin(node)
    except ValueError as error:
        rclpy.logging.get_logger(name).fatal(f'invalid parameters: {error}')
        status = 1
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return status


def main(args=None):
    """Run kinematics_node until Ctrl-C or shutdown; exit 1 on invalid parameters."""
    return run(KinematicsNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())

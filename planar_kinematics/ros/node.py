"""
The ROS 2 node: joint states and body twist in, a TwistStamped per link frame out.

A thin adapter: parameters -> :func:`~planar_kinematics.pipeline.parameters.build_config`,
messages -> :class:`~planar_kinematics.pipeline.update.Pipeline` (the per-message
computation the offline tools share), results -> messages.
The optional world-frame outputs (odometry, link poses, RViz markers, other
velocity representations, Jacobians) come from
:class:`~planar_kinematics.core.world.WorldOutputs` the same way.
"""

import math
import os
import signal
import sys
import tempfile
import threading
import time
import traceback

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TwistStamped, TwistWithCovarianceStamped
from planar_kinematics.core.chain import POINTS
from planar_kinematics.pipeline.health import Health
from planar_kinematics.pipeline.inputs import (foreign_names_text, lossless_inputs,
                                               subscribed_inputs, TIME_JUMP_TOLERANCE)
from planar_kinematics.pipeline.parameters import (applies, build_config, check_arguments,
                                                   no_section_message, NODE_NAME, parameter_type,
                                                   PARAMETERS, ros_arguments, TOPIC,
                                                   unknown_parameters)
from planar_kinematics.pipeline.update import (DROPPED, frame_ids, IGNORED, NON_FINITE,
                                               OUTSIDE_GRID, Pipeline, PUBLISHED, STALE,
                                               STALE_JOINTS, WAITING)
from planar_kinematics.ros import messages
from planar_kinematics.ros.qos import incompatible_qos_text, input_qos
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
import rclpy
from rclpy.clock import Clock, ClockChange, ClockType, JumpThreshold
from rclpy.duration import Duration
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy
from rclpy.qos_overriding_options import QoSOverridingOptions
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, String
from std_srvs.srv import Trigger
from trajectory_msgs.msg import MultiDOFJointTrajectory

# As robot_state_publisher publishes robot_description: latched for late joiners.
DESCRIPTION_QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=1,
                             reliability=QoSReliabilityPolicy.RELIABLE,
                             durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)
OUTPUT_QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=10,
                        reliability=QoSReliabilityPolicy.RELIABLE,
                        durability=QoSDurabilityPolicy.VOLATILE)
# As tf2_ros's dynamic broadcaster: reliable, volatile, a deep queue.
TF_QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=100,
                    reliability=QoSReliabilityPolicy.RELIABLE,
                    durability=QoSDurabilityPolicy.VOLATILE)
DIAGNOSTICS_PERIOD = 1.0  # s between two /diagnostics, on the steady clock
WARN_PERIOD = 2.0  # seconds between two warnings of one kind
SPIN_STEP = 0.2  # seconds: longest wait before a signal is noticed


def _seconds(stamp):
    return stamp.sec + 1e-9 * stamp.nanosec


class KinematicsNode(Node):
    """Publishes the body velocity of every link frame and of the body frame beta."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        self._declare_parameters()
        self._last_warning = {}
        self._warned_components = False
        self._config = None
        self._pipeline = None
        self._outputs = {}
        self._twist_subscription = None
        self._world_outputs = {}
        self._aggregate = None
        self._tf = None
        self._connection = self._power = None
        self._warned_tf = False
        self._health = Health(time.monotonic())
        self._sent = 0   # messages published by the current update
        self._diagnostics = None
        self._covariance_outputs = {}
        self._description_subscription = None
        self._robot_description = None   # the latest robot_description from the topic
        values = self._parameter_values()
        # Chosen once: rclpy keeps a subscription's QoS override parameters from its first
        # creation, so a later parameter change cannot change them.
        self._lossless = lossless_inputs(values['odometry.enabled'] is True,
                                         values['twist.source'])
        self._input_qos = {topic: input_qos(topic in self._lossless)
                           for topic in ('joint_states', 'body_twist')}
        self._subscribe_description(values)
        if not self._waits_for_description(values):
            self._apply(build_config(values))
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self._joint_subscription = self._subscribe_input(JointState, 'joint_states',
                                                         self._on_joint_state)
        self._reset_service = self.create_service(Trigger, 'odometry/reset',
                                                  self._on_odometry_reset)
        # A /clock that goes back (use_sim_time) is seen before the next JointState.
        self._jump_handle = self.get_clock().create_jump_callback(
            JumpThreshold(min_forward=None,
                          min_backward=Duration(seconds=-TIME_JUMP_TOLERANCE),
                          on_clock_change=True),
            post_callback=self._on_clock_jump)
        if self._config is None:
            self.get_logger().info('chain.description urdf: waiting for robot_description on '
                                   f'{self.resolve_topic_name("robot_description")}')
        else:
            self._log_chain()

    def _log_chain(self):
        chain = self._config.chain
        self.get_logger().info(
            f'{chain.base} chain of {chain.N} links {list(chain.link_names)}, body frame '
            f'{self._config.body_frame.kind}, publishing {len(self._link_topics)} link twists'
            + (', xi from the local connection (viscous swimmer)'
               if self._config.twist_source != TOPIC else ''))
        self._warn_unknown_parameters()

    # -- configuration ---------------------------------------------------

    def _declare_parameters(self):
        """
        Declare PARAMETERS, each holding a value of its own type from the start.

        Dynamic typing lets a value of a wrong type through to build_config, which
        names the parameter; but a number where a double is expected is stored as
        a double (1 -> 1.0, [1, 2] -> [1.0, 2.0], by a pre-set callback, so also
        when set later), and a required or derived default is an empty value of
        its type ([] for chain.link_masses: the lengths), never NOT_SET.
        """
        for name, (_, description) in PARAMETERS.items():
            self.declare_parameter(name, None, ParameterDescriptor(
                description=description, dynamic_typing=True), ignore_override=True)
        self.add_pre_set_parameters_callback(_typed)
        # rclpy's parameter overrides of this node (params files, -p, parameter_overrides);
        # declare_parameter reads the same dict.
        overrides = self._parameter_overrides
        self.set_parameters([
            overrides[name] if name in overrides else _default(name, default)
            for name, (default, _) in PARAMETERS.items()])

    def _warn_unknown_parameters(self):
        """Warn once for every override of this node that names no declared parameter."""
        declared = self.list_parameters([], 0).names
        for text in unknown_parameters(self._parameter_overrides, declared):
            self.get_logger().warning(text)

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
        # twist.source connection: xi comes from the shape, no body_twist subscription.
        wants_twist = 'body_twist' in subscribed_inputs(config)
        if self._twist_subscription is not None and (
                not wants_twist or self._twist_subscription.msg_type is not twist_type):
            self.destroy_subscription(self._twist_subscription)
            self._twist_subscription = None
        if wants_twist and self._twist_subscription is None:
            self._twist_subscription = self._subscribe_input(twist_type, 'body_twist',
                                                             self._on_body_twist)
        if lossless_inputs(config.odometry_enabled, config.twist_source) != self._lossless:
            self._warn('qos', 'odometry.enabled or twist.source changed which inputs must not '
                              'be lost, but the input QoS chosen at start-up stays until the '
                              f'node restarts (lossless: {sorted(self._lossless) or "none"})')
        self._apply_covariance(config)
        self._apply_world(config)
        self._apply_physics(config)
        self._apply_aggregate(config)
        self._apply_tf(config)
        self._apply_diagnostics(config)
        self._pipeline = Pipeline(config, previous=self._pipeline)
        self._config = config

    def _subscribe_input(self, msg_type, topic, callback):
        """Subscribe an input with its QoS (ros/qos.py), overridable, warning on a mismatch."""
        def incompatible(_):
            self._warn(f'qos/{topic}', incompatible_qos_text(topic, subscription.qos_profile))
        subscription = self.create_subscription(
            msg_type, topic, callback, self._input_qos[topic],
            qos_overriding_options=QoSOverridingOptions.with_default_policies(),
            event_callbacks=SubscriptionEventCallbacks(incompatible_qos=incompatible))
        return subscription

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
        self._sent += len(self._covariance_topics) + 1

    # -- messages --------------------------------------------------------

    def _warn(self, kind, text):
        now = time.monotonic()
        if now - self._last_warning.get(kind, -math.inf) >= WARN_PERIOD:
            self._last_warning[kind] = now
            self.get_logger().warning(text)

    def _time_of(self, stamp):
        """Return (seconds, stamp) of a header stamp; a zero stamp takes the node's clock."""
        if stamp.sec == 0 and stamp.nanosec == 0:
            now = self.get_clock().now()
            return now.nanoseconds * 1e-9, now.to_msg()
        return _seconds(stamp), stamp

    def _on_clock_jump(self, jump):
        """Reset the inputs and odometry when the clock goes back or changes source."""
        if self._pipeline is None:
            return   # waiting for robot_description: no inputs yet
        now = self.get_clock().now().nanoseconds * 1e-9
        self._pipeline.time_jumped(now)
        if jump.clock_change in (ClockChange.ROS_TIME_ACTIVATED,
                                 ClockChange.ROS_TIME_DEACTIVATED):
            self.get_logger().warning(f'clock changed ({jump.clock_change.name}): inputs and '
                                      'odometry reset')
        else:
            self.get_logger().warning(f'time jumped back by {-jump.delta.nanoseconds * 1e-9:.3f}'
                                      ' s (clock): inputs and odometry reset')

    def _on_body_twist(self, msg):
        twist, covariance = msg.twist, None
        if isinstance(msg, TwistWithCovarianceStamped):
            twist, covariance = twist.twist, twist.covariance
        linear, angular = twist.linear, twist.angular
        reason = self._pipeline.body_twist(self._time_of(msg.header.stamp)[0],
                                           (linear.x, linear.y, angular.z), covariance)
        self._health.body_twist(time.monotonic(), None if reason is None
                                else f'body_twist/{getattr(reason, "kind", "invalid")}')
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
        t, stamp = self._time_of(msg.header.stamp)
        start = time.perf_counter()
        update = self._pipeline.joint_state(t, msg.name, msg.position, msg.velocity)
        self._health.joint_state(time.monotonic(), _not_published(update),
                                 time.perf_counter() - start)
        gap = self._pipeline.gap
        if gap is not None:
            self._on_gap(gap)
        if update.outcome == IGNORED and not self._pipeline.inputs.has_r.any():
            # Until the chain's own joints come: another driver's beside them are normal.
            self._warn(IGNORED, foreign_names_text(msg.name, self._config.chain.joint_names))
        if self._pipeline.jumped is not None:
            # Throttled too: inputs stamped by two clocks that disagree would jump each time.
            self._warn('time_jump', f'time jumped back by {self._pipeline.jumped:.3f} s: '
                                    'inputs and odometry reset')
        if update.world is not None and update.world.skipped is not None:
            self._warn('odometry', f'odometry: {update.world.skipped}')
        if update.outcome != PUBLISHED:
            self._warn_about(update)
            return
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
        if self._tf is not None:
            self._publish_tf(stamp, update)
        if update.connection is not None and self._connection is not None:
            messages.fill_connection(self._connection[1], update.connection)
            self._connection[0].publish(self._connection[1])
            self._sent += 1
        if update.power is not None and self._power is not None:
            messages.fill_power(self._power[1], update.power)
            self._power[0].publish(self._power[1])
            self._sent += 1
        self._health.published_message(time.monotonic(), t, self._sent)
        self._sent = 0

    def _on_gap(self, gap):
        """Count a gap in the joint_states stream and warn, throttled, naming it."""
        crossed = self._pipeline.world is not None and self._pipeline.world.odometry is not None
        self._health.gap(gap, crossed)
        self._warn('gap', f'joint_states gap: {gap.end - gap.start:.3f} s between stamps '
                          f'{gap.start:.3f} s and {gap.end:.3f} s, about {gap.missed} missed '
                          f'at the median period {gap.period:.4f} s' + (
                              '; the odometry held its velocity across it and its pose '
                              'covariance grew' if crossed else ''))

    def _warn_about(self, update):
        if update.outcome == DROPPED:
            self._warn(f'joint_states/{update.reason.kind}',
                       f'joint_states dropped: {update.reason}')
        elif update.outcome == NON_FINITE:
            self._warn(NON_FINITE, f'joint_states dropped: {update.reason}')
        elif update.outcome == STALE:
            self._warn(STALE, f'{update.reason}: not publishing (set twist.assume_zero to '
                              'use zero)')
        elif update.outcome == STALE_JOINTS:
            self._warn(STALE_JOINTS, f'{update.reason}: not publishing (set '
                                     'joint_states.hold_stale to hold their last values)')
        elif update.outcome == WAITING:
            self._warn(WAITING, update.reason)
        elif update.outcome == OUTSIDE_GRID:
            self._warn(OUTSIDE_GRID, update.reason)

    def _publish(self, publisher, message, stamp, xi):
        messages.fill_twist_stamped(message, stamp, xi)
        publisher.publish(message)
        self._sent += 1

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
        self._sent += 1

    # -- the viscous swimmer (publish.connection, publish.power) -------------

    def _apply_physics(self, config):
        """Create or destroy the connection and power publishers."""
        for attribute, wanted, topic, make in (
                ('_connection', config.publish_connection, 'connection',
                 lambda: messages.connection_message(config)),
                ('_power', config.publish_power, 'power', Float64)):
            current = getattr(self, attribute, None)
            if not wanted:
                if current is not None:
                    self.destroy_publisher(current[0])
                setattr(self, attribute, None)
                continue
            message = make()
            publisher = (current[0] if current is not None
                         else self.create_publisher(type(message), topic, OUTPUT_QOS))
            setattr(self, attribute, (publisher, message))

    # -- TF (tf.enabled) ------------------------------------------------------

    def _apply_tf(self, config):
        """Create or destroy the /tf publisher; without tf2_msgs say so and run on."""
        output = messages.tf_output(config) if (
            config.tf_enabled and messages.TFMessage is not None) else None
        if output is not None and not (output.odom or output.links):
            output = None   # tf.links none without odometry: nothing to broadcast
        if config.tf_enabled and messages.TFMessage is None and not self._warned_tf:
            self._warned_tf = True   # once: later parameter changes do not repeat it
            self.get_logger().warning(
                'tf.enabled = true but tf2_msgs is not installed: not broadcasting /tf '
                '(a ROS install has it; without one, make venv builds it from interfaces/)')
        if output is None:
            if self._tf is not None:
                self.destroy_publisher(self._tf[0])
            self._tf = None
            return
        publisher = (self._tf[0] if self._tf is not None
                     else self.create_publisher(messages.TFMessage, '/tf', TF_QOS))
        self._tf = (publisher, output)

    def _publish_tf(self, stamp, update):
        publisher, output = self._tf
        pose = None
        if update.world is not None and update.world.pose is not None:
            pose = update.world.pose.tolist()
        message = messages.fill_tf(output, stamp, pose, update.poses)
        if message is not None:
            publisher.publish(message)
            self._sent += 1

    # -- /diagnostics (diagnostics.enabled) ----------------------------------

    def _apply_diagnostics(self, config):
        """Create or destroy the /diagnostics publisher and its 1 Hz steady-clock timer."""
        self._health.configure('body_twist' in subscribed_inputs(config), config.joint_timeout,
                               config.twist_timeout)
        if not config.diagnostics_enabled:
            if self._diagnostics is not None:
                publisher, timer = self._diagnostics
                self.destroy_timer(timer)
                self.destroy_publisher(publisher)
            self._diagnostics = None
            return
        if self._diagnostics is None:
            # Steady: the report goes on when a simulated /clock stops, as it should then.
            timer = self.create_timer(DIAGNOSTICS_PERIOD, self._on_diagnostics,
                                      clock=Clock(clock_type=ClockType.STEADY_TIME))
            self._diagnostics = (
                self.create_publisher(DiagnosticArray, '/diagnostics', OUTPUT_QOS), timer)

    def _on_diagnostics(self):
        report = self._health.report(time.monotonic())
        self._diagnostics[0].publish(messages.diagnostic_array(
            self.get_clock().now().to_msg(), f'{self.get_name()}: kinematics',
            self._config.frame_prefix.strip('/'), report))

    # -- world-frame outputs (planar_kinematics.core.world) ---------------------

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
        self._odom_diagonal = None   # set from the pipeline's at the next odometry
        # (publisher, message, point index or None for beta, link index)
        self._jacobian_topics = [
            (*self._world_outputs[topic], None if point is None else POINTS.index(point), i)
            for topic, point, i in jacobian_topics]

    def _publish_world(self, stamp, update, covariances=None):
        """Publish the world-frame outputs of one :class:`world.Update`."""
        outputs = self._world_outputs
        if 'odom' in outputs and update.pose is not None:
            publisher, message = outputs['odom']
            diagonal = self._pipeline.pose_covariance_diagonal   # grown over gaps
            if diagonal is not self._odom_diagonal:
                self._odom_diagonal = diagonal
                messages.set_covariance_diagonal(message.pose.covariance, diagonal)
            messages.fill_odometry(message, stamp, update.pose.tolist(), update.xi_beta.tolist())
            if covariances is not None:
                messages.set_planar_covariance(message.twist.covariance, covariances.sigma_beta)
            publisher.publish(message)
            self._sent += 1
        for topic, poses in (('link_poses', update.links_beta),
                             ('link_poses/world', update.links_world)):
            if topic in outputs and poses is not None:
                publisher, message = outputs[topic]
                messages.fill_pose_array(message, stamp, poses.tolist())
                publisher.publish(message)
                self._sent += 1
        if 'markers' in outputs:
            publisher, message = outputs['markers']
            messages.fill_markers(message, stamp, update.links_beta.tolist())
            publisher.publish(message)
            self._sent += 1
            messages.markers_published(message)
        if update.jacobians is not None:
            J_links, J_beta = update.jacobians
            for publisher, message, point, i in self._jacobian_topics:
                J = J_beta if point is None else J_links[point][i]
                message.data = J.ravel().tolist()
                publisher.publish(message)
                self._sent += 1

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


_ROS_TYPES = {'bool': Parameter.Type.BOOL, 'double': Parameter.Type.DOUBLE,
              'integer': Parameter.Type.INTEGER, 'string': Parameter.Type.STRING,
              'double[]': Parameter.Type.DOUBLE_ARRAY, 'string[]': Parameter.Type.STRING_ARRAY}
_ARRAYS = {Parameter.Type.BYTE_ARRAY, Parameter.Type.BOOL_ARRAY, Parameter.Type.INTEGER_ARRAY,
           Parameter.Type.DOUBLE_ARRAY, Parameter.Type.STRING_ARRAY}


def _default(name, default):
    """Return a parameter's default as a typed Parameter (None: an empty list)."""
    kind = _ROS_TYPES[parameter_type(name)]
    return Parameter(name, kind, [] if default is None else default)


def _typed(parameters):
    """
    Pre-set callback: numbers where doubles are expected become doubles.

    An integer (list) for a double (list) parameter, and an empty list of any
    type (or none: rcl gives ``[]`` in a params file as NOT_SET) for a list
    parameter, are stored with the parameter's own type.  Anything else is left
    for build_config to accept or name.
    """
    out = []
    for p in parameters:
        kind = parameter_type(p.name) if p.name in PARAMETERS else None
        if kind == 'double' and p.type_ == Parameter.Type.INTEGER:
            p = Parameter(p.name, Parameter.Type.DOUBLE, float(p.value))
        elif kind == 'double[]' and p.type_ == Parameter.Type.INTEGER_ARRAY:
            p = Parameter(p.name, Parameter.Type.DOUBLE_ARRAY, [float(v) for v in p.value])
        elif kind is not None and kind.endswith('[]') and p.type_ in _ARRAYS and not len(
                p.value):
            p = Parameter(p.name, _ROS_TYPES[kind], [])
        out.append(p)
    return out


def _not_published(update):
    """Return None for a published update, else its kind for the diagnostics' counts."""
    if update.outcome in (PUBLISHED, IGNORED):   # another driver's joints are not a drop
        return None
    if update.outcome == DROPPED:
        return f'joint_states/{getattr(update.reason, "kind", "invalid")}'
    return update.outcome


def spin(node):
    """
    Spin a node on the EventsExecutor until shutdown, SIGINT or SIGTERM.

    The EventsExecutor costs about half of the default executor per callback.
    Its spin() stays in C++ and never sees SIGINT, so spin in bounded steps.
    In the main thread, SIGINT and SIGTERM only end the loop (they stay
    ignored afterwards, while the caller tears down): rclpy's own handlers would
    shut the context down under a running callback ("publisher's context is
    invalid") or raise KeyboardInterrupt inside the executor's argument
    conversion (a RuntimeError), so a signal would end in a traceback.
    Returns normally after a signal.
    """
    signalled = []
    previous = {}
    if threading.current_thread() is threading.main_thread():
        for signum in (signal.SIGINT, signal.SIGTERM):
            previous[signum] = signal.signal(signum, lambda signum, _: signalled.append(signum))
    executor = EventsExecutor(context=node.context)
    executor.add_node(node)
    try:
        while not signalled and node.context.ok() and not getattr(node, 'done', False):
            executor.spin_once(timeout_sec=SPIN_STEP)
    except Exception:
        if not (signalled or not node.context.ok()):
            raise
        # Shut down while a callback ran: the process is ending anyway.
    finally:
        executor.remove_node(node)
        if not signalled:
            for signum, handler in previous.items():
                signal.signal(signum, handler)


def run(make_node, name, args=None):
    """
    Run a node the Jazzy way: init, spin until done or shutdown, destroy, try_shutdown.

    Ctrl-C and SIGTERM end it with status 0 and no traceback.  Every user error
    at start-up ends it with one fatal log line and status 1: a params file or
    ``-p`` value rcl would refuse (checked before ``rclpy.init``, which would
    print a traceback), params files with no section for the node (which keys
    they have), a ValueError from the node's constructor (invalid parameters).
    An exception while spinning is a bug, not a parameter error: its traceback
    and status 1.  A node with a ``done`` attribute stops spinning when it
    becomes true.

    :param make_node: the node class (or any callable returning a node)
    :param name: the node's name, also the logger name of the fatal line
    :return: the process exit status
    """
    logger = rclpy.logging.get_logger(name)
    arguments = ros_arguments(sys.argv if args is None else args)
    try:
        files = check_arguments(arguments)
    except ValueError as error:
        logger.fatal(str(error))
        return 1
    try:
        _init_quietly(args)
    except (_rclpy.RCLError, _rclpy.UnknownROSArgsError) as error:
        # What check_arguments did not foresee (a bad --log-level, an unknown argument).
        what = ('unknown ROS arguments ' if isinstance(error, _rclpy.UnknownROSArgsError)
                else '')
        logger.fatal(f'cannot start: {what}{str(error).splitlines()[0]}')
        return 1
    node, status = None, 0
    try:
        try:
            node = make_node()
        except ValueError as error:
            logger.fatal(_startup_error(error, name, arguments, files))
            status = 1
        else:
            spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception as error:
        traceback.print_exc()
        logger.fatal(f'internal error (a bug, please report it with the input): '
                     f'{type(error).__name__}: {error}')
        status = 1
    finally:
        if node is not None:
            node.destroy_node()
        try:
            rclpy.try_shutdown()
        except _rclpy.RCLError:
            pass   # shut down meanwhile (rclpy's signal handler): the end we wanted
    return status


def _init_quietly(args):
    """
    Call rclpy.init; when it fails, drop rcl's own error line (the exception says it all).

    rcl logs "Failed to parse global arguments" on stderr before raising, which
    would make a second line; what it writes on success is passed on.
    """
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            rclpy.init(args=args)
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        sink.seek(0)
        said = sink.read()
    if said:
        sys.stderr.buffer.write(said)
        sys.stderr.flush()


def _startup_error(error, name, arguments, files):
    """Return the fatal line of a constructor's ValueError: a misplaced file, or the error."""
    name = arguments.node_name or name
    namespace = (arguments.namespace or '/').rstrip('/')
    fqn = ('' if namespace.startswith('/') or not namespace else '/') + f'{namespace}/{name}'
    if files and not any(applies(key, fqn) for _, sections in files for key, _ in sections):
        return no_section_message([path for path, _ in files],
                                  [key for _, sections in files for key, _ in sections],
                                  name, fqn)
    return f'invalid parameters: {error}'


def main(args=None):
    """Run kinematics_node until Ctrl-C or shutdown; exit 1 on a start-up error."""
    return run(KinematicsNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())

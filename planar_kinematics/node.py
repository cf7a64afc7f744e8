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
import traceback

from geometry_msgs.msg import Pose, PoseArray, Transform, Twist, TwistStamped
from nav_msgs.msg import Odometry
from planar_kinematics import world
from planar_kinematics.chain import POINTS
from planar_kinematics.parameters import (applies, build_config, check_arguments,
                                          no_section_message, NODE_NAME, parameter_type,
                                          PARAMETERS, ros_arguments, unknown_parameters)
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
from std_msgs.msg import Float64MultiArray, MultiArrayDimension
from std_srvs.srv import Trigger
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint
from visualization_msgs.msg import Marker, MarkerArray

OUTPUT_QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=10,
                        reliability=QoSReliabilityPolicy.RELIABLE,
                        durability=QoSDurabilityPolicy.VOLATILE)
WARN_PERIOD = 2.0  # seconds between two warnings of one kind
SPIN_STEP = 0.2  # seconds: longest wait before a signal is noticed
MARKER_WIDTH = 0.1  # link marker width and height, per metre of mean link length
LINK_COLOR = (0.3, 0.5, 0.8, 0.8)
BODY_FRAME_COLOR = (0.9, 0.2, 0.2, 1.0)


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
        self._apply(build_config(self._parameter_values()))
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self._joint_subscription = self.create_subscription(
            JointState, 'joint_states', self._on_joint_state, qos_profile_sensor_data,
            qos_overriding_options=QoSOverridingOptions.with_default_policies())
        self._reset_service = self.create_service(Trigger, 'odometry/reset',
                                                  self._on_odometry_reset)
        chain = self._config.chain
        self.get_logger().info(
            f'{chain.base} chain of {chain.N} links {list(chain.link_names)}, body frame '
            f'{self._config.body_frame.kind}, publishing {len(self._link_topics)} link twists')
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
        try:
            config = build_config(self._parameter_values(changes))
        except ValueError as error:
            return SetParametersResult(successful=False, reason=str(error))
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
        if config.chain.mobile and self._twist_subscription is None:
            self._twist_subscription = self.create_subscription(
                TwistStamped, 'body_twist', self._on_body_twist, qos_profile_sensor_data,
                qos_overriding_options=QoSOverridingOptions.with_default_policies())
        elif not config.chain.mobile and self._twist_subscription is not None:
            self.destroy_subscription(self._twist_subscription)
            self._twist_subscription = None
        self._apply_world(config)
        self._apply_aggregate(config)
        self._pipeline = Pipeline(config, previous=self._pipeline)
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
        reason = self._pipeline.body_twist(self._time_of(msg.header.stamp),
                                           (linear.x, linear.y, angular.z))
        if reason is not None:
            self._warn('body_twist', f'body_twist dropped: {reason}')
        elif not self._warned_components and (linear.z or angular.x or angular.y):
            self._warned_components = True
            self.get_logger().warning(
                'body_twist has non-zero linear.z, angular.x or angular.y: a planar chain '
                'uses only linear.x, linear.y and angular.z; the others are ignored')

    def _on_joint_state(self, msg):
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
        if update.world is not None:
            self._publish_world(stamp, update.world)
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
        message.header.stamp = stamp
        twist = message.twist
        twist.linear.x, twist.linear.y, twist.angular.z = xi
        publisher.publish(message)

    # -- all link frames in one message (publish.aggregate) ----------------

    def _apply_aggregate(self, config):
        """Create or destroy link_twists_all; one trajectory point, a slot per frame and beta."""
        if not config.publish_aggregate:
            if self._aggregate is not None:
                self.destroy_publisher(self._aggregate[0])
            self._aggregate = None
            return
        prefix = config.frame_prefix
        message = MultiDOFJointTrajectory()
        message.header.frame_id = prefix + config.body_frame_name
        # In the order of _link_topics, then beta.
        message.joint_names = [prefix + frame for _, _, frame in config.link_topics()] + [
            prefix + config.body_frame_name]
        point = MultiDOFJointTrajectoryPoint()
        point.transforms = [Transform() for _ in message.joint_names]
        point.velocities = [Twist() for _ in message.joint_names]
        point.transforms[-1].rotation.w = 1.0   # beta relative to itself
        message.points = [point]
        publisher = (self._aggregate[0] if self._aggregate is not None
                     else self.create_publisher(MultiDOFJointTrajectory, 'link_twists_all',
                                                OUTPUT_QOS))
        self._aggregate = (publisher, message)

    def _publish_aggregate(self, stamp, update):
        publisher, message = self._aggregate
        message.header.stamp = stamp
        point = message.points[0]
        poses = [p.tolist() for p in update.poses]
        for (_, _, k, i), transform, twist in zip(self._link_topics, point.transforms,
                                                  point.velocities):
            x, y, theta = poses[k][i]
            transform.translation.x, transform.translation.y = x, y
            transform.rotation.z = math.sin(0.5 * theta)
            transform.rotation.w = math.cos(0.5 * theta)
            twist.linear.x, twist.linear.y, twist.angular.z = update.links[k][i]
        beta = point.velocities[-1]
        beta.linear.x, beta.linear.y, beta.angular.z = update.beta
        publisher.publish(message)

    # -- world-frame outputs (planar_kinematics.world) ---------------------

    def _apply_world(self, config):
        """Create the world-frame publishers a config enables and destroy the others."""
        body_id = config.frame_prefix + config.body_frame_name
        messages = {}
        if config.odometry_enabled:
            odom = Odometry()
            odom.header.frame_id = config.world_frame
            odom.child_frame_id = body_id
            messages['odom'] = odom
        if config.publish_link_poses:
            messages['link_poses'] = _pose_array(body_id, config.chain.N)
            if config.odometry_enabled:
                messages['link_poses/world'] = _pose_array(config.world_frame, config.chain.N)
        if config.publish_markers:
            messages['markers'] = _markers(config, body_id)
        jacobian_topics = []
        if config.publish_jacobians:
            columns = world.jacobian_columns(config.chain)
            for point, i, frame in config.link_topics() + [(None, None, 'body_frame')]:
                messages[f'jacobians/{frame}'] = _jacobian_message(columns)
                jacobian_topics.append((f'jacobians/{frame}', point, i))
        for topic in list(self._world_outputs):
            if topic not in messages:
                self.destroy_publisher(self._world_outputs.pop(topic)[0])
        for topic, message in messages.items():
            publisher = (self._world_outputs[topic][0] if topic in self._world_outputs
                         else self.create_publisher(type(message), topic, OUTPUT_QOS))
            self._world_outputs[topic] = (publisher, message)
        # (publisher, message, point index or None for beta, link index)
        self._jacobian_topics = [
            (*self._world_outputs[topic], None if point is None else POINTS.index(point), i)
            for topic, point, i in jacobian_topics]

    def _publish_world(self, stamp, update):
        """Publish the world-frame outputs of one :class:`world.Update`."""
        outputs = self._world_outputs
        if 'odom' in outputs and update.pose is not None:
            publisher, message = outputs['odom']
            message.header.stamp = stamp
            _set_pose(message.pose.pose, update.pose.tolist())
            twist = message.twist.twist
            twist.linear.x, twist.linear.y, twist.angular.z = update.xi_beta.tolist()
            publisher.publish(message)
        for topic, poses in (('link_poses', update.links_beta),
                             ('link_poses/world', update.links_world)):
            if topic in outputs and poses is not None:
                publisher, message = outputs[topic]
                message.header.stamp = stamp
                for pose, p in zip(message.poses, poses.tolist()):
                    _set_pose(pose, p)
                publisher.publish(message)
        if 'markers' in outputs:
            publisher, message = outputs['markers']
            links = iter(update.links_beta.tolist())
            for marker in message.markers:
                marker.header.stamp = stamp
                if marker.type == Marker.CUBE:
                    _set_pose(marker.pose, next(links))
            publisher.publish(message)
            if message.markers[0].action == Marker.DELETEALL:
                # Only the first array after a (re)configuration clears old markers.
                message.markers = message.markers[1:]
        if update.jacobians is not None:
            J_links, J_beta = update.jacobians
            for publisher, message, point, i in self._jacobian_topics:
                J = J_beta if point is None else J_links[point][i]
                message.data = J.ravel().tolist()
                publisher.publish(message)

    def _on_odometry_reset(self, request, response):
        """Serve odometry/reset (std_srvs/Trigger): back to the identity."""
        world_outputs = self._pipeline.world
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
              'string': Parameter.Type.STRING, 'double[]': Parameter.Type.DOUBLE_ARRAY,
              'string[]': Parameter.Type.STRING_ARRAY}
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


def _set_pose(pose, p):
    """Set a geometry_msgs/Pose from (x, y, theta): a rotation about z."""
    pose.position.x, pose.position.y = p[0], p[1]
    pose.orientation.z, pose.orientation.w = math.sin(0.5 * p[2]), math.cos(0.5 * p[2])


def _pose_array(frame_id, count):
    message = PoseArray()
    message.header.frame_id = frame_id
    message.poses = [Pose() for _ in range(count)]
    return message


def _markers(config, frame_id):
    """
    Return the MarkerArray of a chain: a CUBE per link (ns links, id = link index).

    Also an ARROW at beta (ns body_frame, id 0), drawn just above the links, and a
    leading DELETEALL so that the first array after a (re)configuration clears
    markers of an earlier chain.  Poses are relative to beta and frame_locked.
    """
    lengths = config.chain.link_lengths
    width = MARKER_WIDTH * float(lengths.mean())
    clear = Marker(action=Marker.DELETEALL)
    clear.header.frame_id = frame_id
    markers = [clear]
    for i, length in enumerate(lengths.tolist()):
        cube = Marker(ns='links', id=i, type=Marker.CUBE, action=Marker.ADD, frame_locked=True)
        cube.scale.x, cube.scale.y, cube.scale.z = length, width, width
        cube.color.r, cube.color.g, cube.color.b, cube.color.a = LINK_COLOR
        markers.append(cube)
    arrow = Marker(ns='body_frame', id=0, type=Marker.ARROW, action=Marker.ADD,
                   frame_locked=True)
    arrow.pose.position.z = width
    arrow.pose.orientation.w = 1.0
    arrow.scale.x, arrow.scale.y, arrow.scale.z = float(lengths.mean()), 0.5 * width, width
    arrow.color.r, arrow.color.g, arrow.color.b, arrow.color.a = BODY_FRAME_COLOR
    markers.append(arrow)
    for marker in markers:
        marker.header.frame_id = frame_id
    return MarkerArray(markers=markers)


def _jacobian_message(columns):
    """Return a Float64MultiArray with the row-major layout of a 3 x len(columns) Jacobian."""
    message = Float64MultiArray()
    message.layout.dim = [
        MultiArrayDimension(label='rows:v_x,v_y,omega', size=3, stride=3 * len(columns)),
        MultiArrayDimension(label='columns:' + ','.join(columns), size=len(columns),
                            stride=len(columns))]
    message.layout.data_offset = 0
    return message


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
        rclpy.init(args=args)
    except Exception as error:   # rcl's RCLError: what check_arguments did not foresee
        logger.fatal(f'cannot start: {str(error).splitlines()[0]}')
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
        rclpy.try_shutdown()
    return status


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

"""
Message building for the node: ROS messages from the pipeline's plain numbers.

Pure functions on message objects; no rclpy node, no graph, so every layout is
tested without one.  Poses are (x, y, theta) and twists (v_x, v_y, omega), as
in :mod:`planar_kinematics.core.se2`; a planar pose becomes a rotation about z.
Builders (``*_message``) make a message once per configuration with its
constant fields set; fillers (``fill_*``, ``set_*``) write one update's numbers
into it, so the node allocates nothing per update.
"""

from collections import namedtuple
import math

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import (Pose, PoseArray, Transform, TransformStamped, Twist,
                               TwistWithCovarianceStamped)
from nav_msgs.msg import Odometry
from planar_kinematics.core import world
from planar_kinematics.core.chain import POINTS
from planar_kinematics.core.covariance import PLANAR
from planar_kinematics.pipeline.description.urdf_frames import frame_pose, pose_in_frame
from std_msgs.msg import Float64MultiArray, MultiArrayDimension
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint
from visualization_msgs.msg import Marker, MarkerArray

try:
    from tf2_msgs.msg import TFMessage
except ImportError:   # no ROS install and no interfaces/build.py run: the node runs without TF
    TFMessage = None

MARKER_WIDTH = 0.1  # link marker width and height, per metre of mean link length
LINK_COLOR = (0.3, 0.5, 0.8, 0.8)
BODY_FRAME_COLOR = (0.9, 0.2, 0.2, 1.0)


# -- planar poses and twists -------------------------------------------------

def set_pose(pose, p):
    """Set a geometry_msgs/Pose from (x, y, theta): a rotation about z."""
    pose.position.x, pose.position.y = p[0], p[1]
    pose.orientation.z, pose.orientation.w = math.sin(0.5 * p[2]), math.cos(0.5 * p[2])


def set_transform(transform, p):
    """Set a geometry_msgs/Transform from (x, y, theta): a rotation about z."""
    transform.translation.x, transform.translation.y = p[0], p[1]
    transform.rotation.z, transform.rotation.w = math.sin(0.5 * p[2]), math.cos(0.5 * p[2])


def set_twist(twist, xi):
    """Set a geometry_msgs/Twist from (v_x, v_y, omega), or all six of a URDF frame's."""
    if len(xi) == 6:
        (twist.linear.x, twist.linear.y, twist.linear.z,
         twist.angular.x, twist.angular.y, twist.angular.z) = xi
    else:
        twist.linear.x, twist.linear.y, twist.angular.z = xi


def set_transform_3d(transform, translation, quaternion):
    """Set a geometry_msgs/Transform from a translation (x, y, z) and a quaternion (x, y, z, w)."""
    t, q = transform.translation, transform.rotation
    t.x, t.y, t.z = translation
    q.x, q.y, q.z, q.w = quaternion


def _rows(poses):
    """Return (N, 3) poses as a list of rows, from a list or an array."""
    return poses.tolist() if hasattr(poses, 'tolist') else poses


# -- world-frame outputs (planar_kinematics.core.world) ---------------------------

def odometry_message(config):
    """Return the nav_msgs/Odometry of a config: world frame -> beta (with frame_prefix)."""
    message = Odometry()
    message.header.frame_id = config.odometry.world_frame
    message.child_frame_id = config.frame_prefix + config.body_frame.name
    return message


def fill_odometry(message, stamp, pose, xi_beta):
    """Write one update into an Odometry: the pose of beta and its body velocity."""
    message.header.stamp = stamp
    set_pose(message.pose.pose, pose)
    set_twist(message.twist.twist, xi_beta)


def pose_array(frame_id, count):
    """Return a PoseArray in ``frame_id`` with ``count`` poses."""
    message = PoseArray()
    message.header.frame_id = frame_id
    message.poses = [Pose() for _ in range(count)]
    return message


def fill_pose_array(message, stamp, poses):
    """Write one update into a PoseArray; ``poses`` an iterable of (x, y, theta)."""
    message.header.stamp = stamp
    for pose, p in zip(message.poses, poses):
        set_pose(pose, p)


def markers(config, frame_id):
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
    array = [clear]
    for i, length in enumerate(lengths.tolist()):
        cube = Marker(ns='links', id=i, type=Marker.CUBE, action=Marker.ADD, frame_locked=True)
        cube.scale.x, cube.scale.y, cube.scale.z = length, width, width
        cube.color.r, cube.color.g, cube.color.b, cube.color.a = LINK_COLOR
        array.append(cube)
    arrow = Marker(ns='body_frame', id=0, type=Marker.ARROW, action=Marker.ADD,
                   frame_locked=True)
    arrow.pose.position.z = width
    arrow.pose.orientation.w = 1.0
    arrow.scale.x, arrow.scale.y, arrow.scale.z = float(lengths.mean()), 0.5 * width, width
    arrow.color.r, arrow.color.g, arrow.color.b, arrow.color.a = BODY_FRAME_COLOR
    array.append(arrow)
    for marker in array:
        marker.header.frame_id = frame_id
    return MarkerArray(markers=array)


def fill_markers(message, stamp, links_beta):
    """Write one update into a :func:`markers` array; ``links_beta`` the (x, y, theta)."""
    links = iter(links_beta)
    for marker in message.markers:
        marker.header.stamp = stamp
        if marker.type == Marker.CUBE:
            set_pose(marker.pose, next(links))


def markers_published(message):
    """After publishing: only the first array after a (re)configuration clears old markers."""
    if message.markers[0].action == Marker.DELETEALL:
        message.markers = message.markers[1:]


def jacobian_message(columns, rows='v_x,v_y,omega'):
    """
    Return a Float64MultiArray with the row-major layout of a rows x len(columns) Jacobian.

    :param rows: the rows' labels; a URDF frame's are its 6-D twist's,
        ``v_x,v_y,v_z,w_x,w_y,w_z``
    """
    message = Float64MultiArray()
    size = len(rows.split(','))
    message.layout.dim = [
        MultiArrayDimension(label='rows:' + rows, size=size, stride=size * len(columns)),
        MultiArrayDimension(label='columns:' + ','.join(columns), size=len(columns),
                            stride=len(columns))]
    message.layout.data_offset = 0
    return message


def world_messages(config):
    """
    Return the world-frame messages a config enables, by topic.

    :return: (dict topic -> message, list of (jacobian topic, point or None for
        beta, link index or None))
    """
    body_id = config.frame_prefix + config.body_frame.name
    messages = {}
    if config.odometry.enabled:
        messages['odom'] = odometry_message(config)
    if config.publish.link_poses:
        messages['link_poses'] = pose_array(body_id, config.chain.N)
        if config.odometry.enabled:
            messages['link_poses/world'] = pose_array(config.odometry.world_frame, config.chain.N)
    if config.publish.markers:
        messages['markers'] = markers(config, body_id)
    jacobian_topics = []
    if config.publish.jacobians:
        columns = world.jacobian_columns(config.chain)
        for point, i, frame in config.link_topics() + [(None, None, 'body_frame')]:
            messages[f'jacobians/{frame}'] = jacobian_message(columns)
            jacobian_topics.append((f'jacobians/{frame}', point, i))
    return messages, jacobian_topics


# -- the viscous swimmer (publish.connection, publish.power) -------------------

def connection_message(config):
    """
    Return the Float64MultiArray of the local connection A_beta: 3 x n, row-major.

    Labelled like the Jacobian topics: rows ``v_x,v_y,omega`` of xi_beta = -A_beta
    r_dot, a column per joint.
    """
    return jacobian_message(list(config.chain.joint_names))


def fill_connection(message, A):
    """Write one update's A_beta ``(3, n)`` into its Float64MultiArray."""
    message.data = A.ravel().tolist()


def fill_power(message, power):
    """Write one update's dissipated power (W) into a std_msgs/Float64."""
    message.data = power


# -- all link frames in one message (publish.aggregate) ----------------------

def aggregate_message(config):
    """
    Return link_twists_all's MultiDOFJointTrajectory: one point, a slot per frame and beta.

    In the order of ``config.link_topics()``, then beta (relative to itself: the
    identity and beta's twist).
    """
    prefix = config.frame_prefix
    message = MultiDOFJointTrajectory()
    message.header.frame_id = prefix + config.body_frame.name
    message.joint_names = [prefix + frame for _, _, frame in config.link_topics()] + [
        prefix + config.body_frame.name]
    point = MultiDOFJointTrajectoryPoint()
    point.transforms = [Transform() for _ in message.joint_names]
    point.velocities = [Twist() for _ in message.joint_names]
    point.transforms[-1].rotation.w = 1.0   # beta relative to itself
    message.points = [point]
    return message


def fill_aggregate(message, stamp, slots, poses, links, beta):
    """
    Write one update into an :func:`aggregate_message`.

    :param slots: (point index, link index[, URDF LinkFrame or None]) per published
        link frame, in order (a URDF frame is placed in 3-D on its proximal frame)
    :param poses: LinkFrames of (N, 3) poses relative to beta (arrays or lists of rows)
    :param links: LinkFrames of lists of (v_x, v_y, omega), or a URDF frame's six
    :param beta: (v_x, v_y, omega) of beta
    """
    message.header.stamp = stamp
    point = message.points[0]
    poses = [_rows(p) for p in poses]
    for slot, transform, twist in zip(slots, point.transforms, point.velocities):
        k, i, frame = slot if len(slot) == 3 else (*slot, None)
        if frame is None:
            set_transform(transform, poses[k][i])
        else:
            set_transform_3d(transform, *frame_pose(frame, poses[k][i]))
        set_twist(twist, links[k][i])
    set_twist(point.velocities[-1], beta)


# -- TF (tf.enabled) ---------------------------------------------------------

TfOutput = namedtuple('TfOutput', ['message', 'odom', 'links', 'ground'], defaults=(None,))
TfOutput.__doc__ = """\
The TFMessage of a config and its parts: ``odom`` the world frame -> beta
TransformStamped (None without odometry), ``links`` (TransformStamped, point
index, link index, URDF LinkFrame or None) of every beta -> link frame transform
(a URDF frame is placed in 3-D on its chain link's proximal frame), ``ground``
(a fixed URDF chain, ``tf.links`` its root) (TransformStamped, the root's
LinkFrame) of the URDF root -> beta transform, else None.
"""


def tf_output(config):
    """
    Return the :class:`TfOutput` of a config: frame ids set, numbers zero.

    Parents and children as ``config.tf_links_frames()`` says, with frame_prefix;
    the world frame keeps its name (as on odom).
    """
    beta = config.frame_prefix + config.body_frame.name
    odom = None
    if config.tf.enabled and config.odometry.enabled:
        odom = TransformStamped(child_frame_id=beta)
        odom.header.frame_id = config.odometry.world_frame
    links = []
    for point, i, frame in config.tf_links_frames():
        transform = TransformStamped(child_frame_id=config.frame_prefix + frame)
        transform.header.frame_id = beta
        # chain.description urdf: the proximal point is the URDF link's own frame.
        description = config.description.urdf
        frame = None if description is None or point != 'proximal' else description.frames[i]
        links.append((transform, POINTS.index(point), i, frame))
    ground, root = None, config.tf_ground()
    if root is not None:
        transform = TransformStamped(child_frame_id=beta)
        transform.header.frame_id = config.frame_prefix + root.name
        ground = (transform, root)
    return TfOutput(TFMessage(), odom, links, ground)


def fill_tf(output, stamp, pose, poses, ground=None):
    """
    Write one update into a :func:`tf_output`'s message; return the message or None if empty.

    :param pose: beta's (x, y, theta) in the world frame, or None (no odometry
        this update: the world frame -> beta transform is left out)
    :param poses: LinkFrames of (N, 3) poses relative to beta (arrays or lists of rows)
    :param ground: beta's (x, y, theta) in the URDF ground's plane frame (Update.ground)
    """
    transforms = []
    if output.ground is not None and ground is not None:
        transform, root = output.ground
        transform.header.stamp = stamp
        set_transform_3d(transform.transform, *pose_in_frame(root, ground))
        transforms.append(transform)
    if output.odom is not None and pose is not None:
        output.odom.header.stamp = stamp
        set_transform(output.odom.transform, pose)
        transforms.append(output.odom)
    if output.links:
        poses = [_rows(p) for p in poses]
        for transform, k, i, frame in output.links:
            transform.header.stamp = stamp
            if frame is None:
                set_transform(transform.transform, poses[k][i])
            else:
                set_transform_3d(transform.transform, *frame_pose(frame, poses[k][i]))
            transforms.append(transform)
    output.message.transforms = transforms
    return output.message if transforms else None


# -- /diagnostics (diagnostics.enabled) --------------------------------------

def diagnostic_array(stamp, name, hardware_id, report):
    """
    Return the DiagnosticArray of one :class:`~planar_kinematics.pipeline.runtime.health.Report`.

    :param name: the status name, ``<node name>: <what>`` as diagnostic_updater names them
    :param hardware_id: the robot or device, may be empty
    """
    status = DiagnosticStatus(level=bytes([report.level]), name=name, message=report.message,
                              hardware_id=hardware_id,
                              values=[KeyValue(key=k, value=v) for k, v in report.values])
    message = DiagnosticArray(status=[status])
    message.header.stamp = stamp
    return message


# -- covariances (twist.covariance) -------------------------------------------

def twist_with_covariance_message(frame_id):
    """Return a TwistWithCovarianceStamped in ``frame_id``, its covariance all zero."""
    message = TwistWithCovarianceStamped()
    message.header.frame_id = frame_id
    return message


def set_planar_covariance(covariance, sigma):
    """
    Write a planar (v_x, v_y, omega) 3 x 3 covariance into a ROS row-major 6 x 6 one.

    Rows and columns x, y and rot z (0, 1, 5); the others stay as they are (zero:
    a planar chain does not move along z nor about x or y).
    """
    rows = sigma.tolist() if hasattr(sigma, 'tolist') else sigma
    for a, row in zip(PLANAR, rows):
        for b, value in zip(PLANAR, row):
            covariance[6 * a + b] = value


def set_covariance_diagonal(covariance, diagonal):
    """Write the diagonal of a row-major 6 x 6 covariance (x, y, z, rot x, rot y, rot z)."""
    for k, value in enumerate(diagonal):
        covariance[7 * k] = value


def fill_twist_with_covariance(message, stamp, xi, sigma):
    """
    Write one update into a TwistWithCovarianceStamped: the twist and its covariance.

    :param sigma: the planar (3, 3) block, or a URDF frame's whole (6, 6)
    """
    message.header.stamp = stamp
    set_twist(message.twist.twist, xi)
    if len(sigma) == 6:
        message.twist.covariance = [float(v) for row in sigma for v in row]
    else:
        set_planar_covariance(message.twist.covariance, sigma)

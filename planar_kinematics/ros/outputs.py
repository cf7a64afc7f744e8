"""
The node's outputs, one table: topic, message type, QoS, when enabled, what fills it.

Each entry of :data:`OUTPUTS` is one kind of output.  ``topics(config)`` says
which topics a configuration enables, each with the message (made once per
configuration by a builder of :mod:`planar_kinematics.ros.messages`) and a
slot (which frame of the update it carries); ``fill(message, stamp, update,
slot)`` writes one :class:`~planar_kinematics.pipeline.runtime.update.Update` into it
and returns the message to publish (or its serialized bytes: the link twists,
written by :mod:`planar_kinematics.pipeline.wire`, the one output of every
update), or None when this update has nothing for it.  The node creates and
destroys publishers from this table and publishes in its order; adding an
output is adding an entry.  No rclpy node here: every entry is tested on plain
updates.
"""

from dataclasses import dataclass
from typing import Callable

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray, TwistStamped, TwistWithCovarianceStamped
from nav_msgs.msg import Odometry
from planar_kinematics.core import world
from planar_kinematics.core.chain import POINTS
from planar_kinematics.core.world import BODY
from planar_kinematics.pipeline import wire
from planar_kinematics.pipeline.runtime.update import frame_ids
from planar_kinematics.ros import messages
from rclpy.qos import QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy
from std_msgs.msg import Float64, Float64MultiArray
from trajectory_msgs.msg import MultiDOFJointTrajectory
from visualization_msgs.msg import MarkerArray

OUTPUT_QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=10,
                        reliability=QoSReliabilityPolicy.RELIABLE,
                        durability=QoSDurabilityPolicy.VOLATILE)
# As tf2_ros's dynamic broadcaster: reliable, volatile, a deep queue.
TF_QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=100,
                    reliability=QoSReliabilityPolicy.RELIABLE,
                    durability=QoSDurabilityPolicy.VOLATILE)
BETA = None   # the slot of beta, where a link frame's is (point index, link index)


class Stamp:
    """The header stamp of one update: the start of its CDR messages, a builtin_interfaces/Time."""

    __slots__ = ('sec', 'nanosec', 'wire', '_message')

    def __init__(self, sec, nanosec):
        """Take the stamp's seconds and nanoseconds."""
        self.sec, self.nanosec = sec, nanosec
        self.wire = wire.stamp(sec, nanosec)
        self._message = None

    @property
    def message(self):
        """Return the stamp as a builtin_interfaces/Time, made when a message output asks."""
        if self._message is None:
            self._message = Time(sec=self.sec, nanosec=self.nanosec)
        return self._message


@dataclass(frozen=True)
class Output:
    """
    One kind of output of the node.

    :param kind: its name in this table
    :param msg_type: the message class of its topics
    :param qos: the QoS of its publishers
    :param topics: config -> [(topic, message, slot)], empty when disabled
    :param fill: (message, stamp, update, slot) -> the message (or its bytes) to
        publish, or None; ``stamp`` a :class:`Stamp`.  None for an output published
        on a timer (diagnostics), not per update
    :param published: called with the message after it is published, or None
    """

    kind: str
    msg_type: object
    qos: QoSProfile
    topics: Callable
    fill: Callable = None
    published: Callable = None


URDF_ROWS = 'v_x,v_y,v_z,w_x,w_y,w_z'   # a URDF frame's Jacobian rows: its 6-D twist


def _urdf_frame(config, slot):
    """Return the URDF LinkFrame of a slot's frame (a URDF's proximal point), or None."""
    if (config.description.urdf is None or slot is BETA or slot[0] != 0
            or config.publish.representation != BODY):
        return None
    return config.description.urdf.frames[slot[1]]


def _link_slots(config):
    """Return (frame name, slot) of every published link frame, in publishing order."""
    return [(frame, (POINTS.index(point), i)) for point, i, frame in config.link_topics()]


# -- link twists and beta's (always) ---------------------------------------------------

def _twist_topics(config):
    link_ids, beta_id = frame_ids(config)
    return [(f'link_twists/{frame}', wire.TwistStamped(link_ids[frame]), slot)
            for frame, slot in _link_slots(config)] + [
        ('body_frame/twist', wire.TwistStamped(beta_id), BETA)]


def _fill_twist(message, stamp, update, slot):
    xi = update.beta if slot is BETA else update.links[slot[0]][slot[1]]
    return message.serialize(stamp.wire, xi)


# -- the same with their covariances (twist.covariance) --------------------------------

def _covariance_topics(config):
    if not config.twist.covariance:
        return []
    prefix = config.frame_prefix
    topics = [(f'link_twists_cov/{frame}', messages.twist_with_covariance_message(prefix + frame),
               slot) for frame, slot in _link_slots(config)]
    return topics + [('body_frame/twist_cov', messages.twist_with_covariance_message(
        prefix + config.body_frame.name), BETA)]


def _fill_covariance(message, stamp, update, slot):
    covariances = update.covariances
    if covariances is None:
        return None
    if slot is BETA:
        xi, sigma = covariances.beta, covariances.sigma_beta
    else:
        k, i = slot
        xi, sigma = covariances.links[k][i], covariances.sigma_links[k][i]
    messages.fill_twist_with_covariance(message, stamp.message, xi, sigma)
    return message


# -- world-frame outputs (planar_kinematics.core.world) --------------------------------

def _odometry_topics(config):
    if not config.odometry.enabled:
        return []
    message = messages.odometry_message(config)
    messages.set_covariance_diagonal(message.pose.covariance,
                                     config.odometry.pose_covariance_diagonal)
    return [('odom', message, None)]


def _fill_odometry(message, stamp, update, slot):
    state = update.world
    if state is None or state.pose is None:
        return None
    messages.fill_odometry(message, stamp.message, state.pose.tolist(), state.xi_beta.tolist())
    if update.pose_covariance is not None:   # odometry.pose_covariance_diagonal, grown over gaps
        messages.set_covariance_diagonal(message.pose.covariance, update.pose_covariance)
    if update.covariances is not None:
        messages.set_planar_covariance(message.twist.covariance, update.covariances.sigma_beta)
    return message


def _link_pose_topics(config):
    if not config.publish.link_poses:
        return []
    topics = [('link_poses', messages.pose_array(config.frame_prefix + config.body_frame.name,
                                                 config.chain.N), 'links_beta')]
    if config.odometry.enabled:
        topics.append(('link_poses/world', messages.pose_array(config.odometry.world_frame,
                                                               config.chain.N), 'links_world'))
    return topics


def _fill_link_poses(message, stamp, update, slot):
    poses = None if update.world is None else getattr(update.world, slot)
    if poses is None:
        return None
    messages.fill_pose_array(message, stamp.message, poses.tolist())
    return message


def _marker_topics(config):
    if not config.publish.markers:
        return []
    return [('markers', messages.markers(config, config.frame_prefix + config.body_frame.name),
             None)]


def _fill_markers(message, stamp, update, slot):
    if update.world is None or update.world.links_beta is None:
        return None
    messages.fill_markers(message, stamp.message, update.world.links_beta.tolist())
    return message


def _jacobian_topics(config):
    if not config.publish.jacobians:
        return []
    columns = world.jacobian_columns(config.chain)
    return [(f'jacobians/{frame}', messages.jacobian_message(
        columns, URDF_ROWS if _urdf_frame(config, slot) is not None else 'v_x,v_y,omega'), slot)
        for frame, slot in _link_slots(config) + [('body_frame', BETA)]]


def _fill_jacobian(message, stamp, update, slot):
    if update.world is None or update.world.jacobians is None:
        return None
    J_links, J_beta = update.world.jacobians
    J = J_beta if slot is BETA else J_links[slot[0]][slot[1]]
    message.data = J.ravel().tolist()
    return message


# -- all link frames in one message (publish.aggregate) --------------------------------

def _aggregate_topics(config):
    if not config.publish.aggregate:
        return []
    return [('link_twists_all', messages.aggregate_message(config),
             [(*slot, _urdf_frame(config, slot)) for _, slot in _link_slots(config)])]


def _fill_aggregate(message, stamp, update, slots):
    if update.poses is None:
        return None
    messages.fill_aggregate(message, stamp.message, slots, update.poses, update.links, update.beta)
    return message


# -- TF (tf.enabled) -------------------------------------------------------------------

def _tf_topics(config):
    if not config.tf.enabled or messages.TFMessage is None:
        return []   # without tf2_msgs the node says so once and runs on
    output = messages.tf_output(config)
    if not (output.odom or output.links or output.ground):
        return []   # tf.links none without odometry: nothing to broadcast
    return [('/tf', output, None)]


def _fill_tf(output, stamp, update, slot):
    pose = None
    if update.world is not None and update.world.pose is not None:
        pose = update.world.pose.tolist()
    return messages.fill_tf(output, stamp.message, pose, update.poses, update.ground)


# -- the physics model (publish.connection, publish.power, publish.kinetic_energy) -----

def _connection_topics(config):
    return [('connection', messages.connection_message(config), None)] if (
        config.publish.connection) else []


def _fill_connection(message, stamp, update, slot):
    if update.connection is None:
        return None
    messages.fill_connection(message, update.connection)
    return message


def _power_topics(config):
    return [('power', Float64(), None)] if config.publish.power else []


def _fill_power(message, stamp, update, slot):
    if update.power is None:
        return None
    messages.fill_power(message, update.power)
    return message


def _kinetic_energy_topics(config):
    return [('kinetic_energy', Float64(), None)] if config.publish.kinetic_energy else []


def _fill_kinetic_energy(message, stamp, update, slot):
    if update.kinetic_energy is None:
        return None
    messages.fill_power(message, update.kinetic_energy)   # a Float64 in J, filled alike
    return message


# -- /diagnostics (diagnostics.enabled): on the node's 1 Hz timer ----------------------

def _diagnostics_topics(config):
    return [('/diagnostics', DiagnosticArray(), None)] if config.diagnostics.enabled else []


# In publishing order: the link twists first, as subscribers of one update expect.
OUTPUTS = (
    Output('link_twists', TwistStamped, OUTPUT_QOS, _twist_topics, _fill_twist),
    Output('twist_covariance', TwistWithCovarianceStamped, OUTPUT_QOS, _covariance_topics,
           _fill_covariance),
    Output('odometry', Odometry, OUTPUT_QOS, _odometry_topics, _fill_odometry),
    Output('link_poses', PoseArray, OUTPUT_QOS, _link_pose_topics, _fill_link_poses),
    Output('markers', MarkerArray, OUTPUT_QOS, _marker_topics, _fill_markers,
           published=messages.markers_published),
    Output('jacobians', Float64MultiArray, OUTPUT_QOS, _jacobian_topics, _fill_jacobian),
    Output('aggregate', MultiDOFJointTrajectory, OUTPUT_QOS, _aggregate_topics,
           _fill_aggregate),
    Output('tf', messages.TFMessage, TF_QOS, _tf_topics, _fill_tf),
    Output('connection', Float64MultiArray, OUTPUT_QOS, _connection_topics, _fill_connection),
    Output('power', Float64, OUTPUT_QOS, _power_topics, _fill_power),
    Output('kinetic_energy', Float64, OUTPUT_QOS, _kinetic_energy_topics, _fill_kinetic_energy),
    Output('diagnostics', DiagnosticArray, OUTPUT_QOS, _diagnostics_topics),
)


def enabled(config):
    """
    Return every topic a config enables, in publishing order.

    :return: list of (topic, :class:`Output`, message, slot)
    """
    return [(topic, output, message, slot) for output in OUTPUTS
            for topic, message, slot in output.topics(config)]

"""
The node's parameter schema: every parameter's name, ROS type, default and meaning.

One entry per parameter, read by the node (declarations, descriptors, types
of its pre-set callback), by :func:`~planar_kinematics.pipeline.parameters.build_config`
(defaults) and by the documentation generator.  Pure Python, no rclpy.
A type is ``bool``, ``integer``, ``double``, ``string``, ``double[]`` or
``string[]``; ``double[3]`` is a ``double[]`` of exactly three values.
"""

from dataclasses import dataclass
import re

from planar_kinematics.core import rate_estimators
from planar_kinematics.pipeline.errors import ConfigError

NODE_NAME = 'planar_kinematics'
# Parameters every rclpy node declares itself (not in PARAMETERS).
ROS_NODE_PARAMETERS = ('use_sim_time', 'start_type_description_service')
# Declared by rclpy for the subscriptions' QoS overrides (qos_overriding_options).
QOS_OVERRIDES = 'qos_overrides.'
TYPES = ('bool', 'integer', 'double', 'string', 'double[]', 'string[]')
_SIZED = re.compile(r'^(\w+)\[(\d*)\]$')

TF_ALL = 'all'
TF_NONE = 'none'
TOPIC = 'topic'
CONNECTION = 'connection'
TWIST_SOURCES = (TOPIC, CONNECTION)


@dataclass(frozen=True)
class ParameterSpec:
    """
    One parameter: its type, default and meaning.

    :param type: one of :data:`TYPES`, or ``double[K]`` for exactly K values
    :param default: the default value; None for a parameter that is required
        or whose default is derived from others (the description says which):
        the node declares those with an empty value of their type
    :param description: what it means, units and bounds first
    """

    type: str  # noqa: A003 (the word ROS parameter descriptors use)
    default: object
    description: str

    def __post_init__(self):
        if self.kind not in TYPES:
            raise ConfigError(f'parameter type {self.type!r}: must be one of {", ".join(TYPES)}'
                              ' (or double[K])')

    @property
    def kind(self):
        """Return the ROS parameter type: ``double[3]`` is a ``double[]``."""
        sized = _SIZED.match(self.type)
        return self.type if sized is None else sized.group(1) + '[]'

    @property
    def size(self):
        """Return the number of values a sized list must have (``double[3]``: 3), else None."""
        sized = _SIZED.match(self.type)
        return int(sized.group(2)) if sized is not None and sized.group(2) else None

    @property
    def text(self):
        """Return the text of the parameter's ROS descriptor: type, then description."""
        return f'{self.type}: {self.description}'


PARAMETERS = {
    'chain.link_names': ParameterSpec(
        'string[]', None,
        'required: links 1..N, tail to head; used in topic names and frame ids'),
    'chain.link_lengths': ParameterSpec(
        'double[]', None,
        'required: link lengths in metres, each > 0; with chain.joint_origins either N values '
        '(each but the last equal to hypot(x, y) of the origin of the joint after it, within '
        '1e-9) or the length of the last link alone'),
    'chain.link_masses': ParameterSpec(
        'double[]', None,
        'kg, each > 0, used by com_mean; default: the lengths (uniform density)'),
    'chain.link_inertias': ParameterSpec(
        'double[]', None,
        'kg m^2, each >= 0 (0: a point mass): rotational inertia of each link about its '
        'medial point (its centre of mass), used by physics.model floating and perfect_fluid; '
        'default: thin rods, m L^2/12; with chain.description urdf these models take izz '
        'and the centre of mass from each <inertial>, and refuse this parameter'),
    'chain.joint_names': ParameterSpec(
        'string[]', None,
        'required: N-1 (mobile) or N (fixed) joint names as they appear in '
        'sensor_msgs/JointState'),
    'chain.joint_types': ParameterSpec(
        'string[]', None,
        'revolute or prismatic, one per joint; default: all revolute'),
    'chain.joint_origins': ParameterSpec(
        'double[]', None,
        'x m, y m, theta rad per joint between links, 3 (N - 1) values: the pose of the joint '
        'joining link i to link i + 1 in the proximal frame of link i (the frame of the joint '
        'before it); a link runs from joint to joint, its medial and distal frames on that '
        'segment with x along it; empty: each at (l_i, 0, 0), every joint on the x axis of '
        'the link before it'),
    'chain.base': ParameterSpec(
        'string', 'mobile',
        'mobile (free-floating, needs body_twist) or fixed (joint 1 at chain.base_pose)'),
    'chain.base_link': ParameterSpec(
        'string', '',
        'mobile chain: the link whose medial frame the input twist describes; empty: the middle'
        ' link ceil(N/2)'),
    'chain.base_pose': ParameterSpec(
        'double[3]', [0.0, 0.0, 0.0],
        'fixed chain: pose (x m, y m, theta rad) of joint 1 in the fixed frame'),
    'body_frame.type': ParameterSpec(
        'string', 'com_mean',
        'link, centered, com_mean, principal_axes (the virtual chassis: the principal axes of '
        'the mass-weighted medial points, x from tail to head; nothing is published at shapes '
        'where it is undefined) or min_perturbation (the minimum-perturbation frame of the '
        'viscous model, body_frame.min_perturbation.*, physics.drag_ratio; mobile chains of 2 '
        'to 4 links)'),
    'body_frame.link': ParameterSpec(
        'string', '',
        'the link for body_frame.type link'),
    'body_frame.point': ParameterSpec(
        'string', 'medial',
        'proximal, medial or distal, for body_frame.type link'),
    'body_frame.offset': ParameterSpec(
        'double[3]', [0.0, 0.0, 0.0],
        'constant SE(2) offset (x m, y m, theta rad) composed on the right'),
    'body_frame.name': ParameterSpec(
        'string', 'body',
        'frame id of the body frame beta'),
    'twist.input_frame': ParameterSpec(
        'string', 'base',
        'base (body_twist is the base link medial frame velocity) or body (it is the velocity '
        'of beta)'),
    'twist.timeout': ParameterSpec(
        'double', 0.5,
        's, > 0: a body_twist older than this is stale'),
    'twist.assume_zero': ParameterSpec(
        'bool', False,
        'with no fresh body_twist use xi = 0 instead of skipping the update'),
    'twist.source': ParameterSpec(
        'string', 'topic',
        'topic (xi from body_twist) or connection (no body_twist: xi_b = -A(r) r_dot, the local'
        ' connection of a drag-dominated swimmer, physics.*; needs chain.base mobile)'),
    'physics.model': ParameterSpec(
        'string', 'viscous',
        'viscous (resistive force theory: link i feels -c diag(L, k L, k L^3/12) xi_i at its '
        'midpoint; no inertia), floating (zero total momentum in vacuum; chain.link_masses, '
        'chain.link_inertias), perfect_fluid (zero momentum in an ideal fluid: each link an '
        'ellipse with its added mass; physics.fluid_density, physics.link_aspect_ratio) or '
        'wheeled (physics.wheels: three links on passive wheels that cannot slip sideways) or '
        'table (A(r) measured: physics.connection_table)'),
    'physics.connection_table': ParameterSpec(
        'string', '',
        'physics.model table: path of the connection table, a .npz (r1..rn, A, frame; '
        'optional samples, residual, metric) or a GeometricSystemPlotter .mat (alpha1, alpha2, '
        'Ax1..Atheta2); relative: to the working directory, else to the installed config '
        'directory'),
    'physics.table_length_scale': ParameterSpec(
        'double', 1.0,
        '> 0: factor on the x and y rows of a .mat table (sysplotter divides by its body '
        'length: 1/3 for three unit links)'),
    'physics.table_symmetry': ParameterSpec(
        'string', 'none',
        'none, three_link or even_odd: average a two-joint table over the four reflected and '
        "rotated copies of its field, as sysplotter's four_way_symmetry (None, 3link, EvenOdd)"),
    'physics.table_interpolation': ParameterSpec(
        'string', 'linear',
        "linear (multilinear, as sysplotter's interpn) or cubic (not-a-knot tensor spline) "
        'between the grid points of physics.connection_table'),
    'physics.fluid_density': ParameterSpec(
        'double', 1.0,
        'kg/m^2, > 0: planar density of the ideal fluid, physics.model perfect_fluid'),
    'physics.link_aspect_ratio': ParameterSpec(
        'double', 0.1,
        "b/a in (0, 1], one value for all links or a double[] with one per link: each link's "
        'ellipse (semi-axes a = L/2 along it, b across), physics.model perfect_fluid'),
    'physics.wheels': ParameterSpec(
        'string[]', None,
        'physics.model wheeled: exactly three links of chain.link_names that ride on a passive '
        'wheel pair at their medial point (no lateral velocity there); empty: none'),
    'physics.drag_coefficient': ParameterSpec(
        'double', 1.0,
        'c > 0, one value for all links or a double[] with one per link: longitudinal drag per '
        'unit length, N s/m^2 (scales power only, not the motion)'),
    'physics.drag_ratio': ParameterSpec(
        'double', 2.0,
        'k > 0, one value for all links or a double[] with one per link: lateral over '
        'longitudinal drag (2: slender body in a viscous fluid; large: links that cannot slip '
        'sideways, a wheeled snake)'),
    'joint_states.estimate_velocity': ParameterSpec(
        'bool', True,
        'when a JointState has no velocity array, or a NaN velocity for a joint (ros2_control: '
        'no velocity state interface), estimate that r_dot from the stamped positions with '
        'joint_states.velocity_estimator; false: take it as zero'),
    'joint_states.velocity_estimator': ParameterSpec(
        'string', rate_estimators.DEFAULT,
        'adaptive_kalman (a Kalman filter of position, rate and acceleration per joint that '
        'tunes its bandwidth and noise to the motion; causal, no lag of half a step) or '
        'finite_difference (backward difference of the last two stamped positions): how '
        'joint_states.estimate_velocity estimates a rate; the estimated rates carry their '
        'variance into twist.covariance'),
    'joint_states.timeout': ParameterSpec(
        'double', 0.5,
        's, > 0: a chain joint whose last JointState is older than this (header stamps, against'
        ' the newest JointState) is stale: the update is not published, or see '
        'joint_states.hold_stale'),
    'joint_states.hold_stale': ParameterSpec(
        'bool', False,
        'use a stale joint with its last position and zero rate instead of not publishing'),
    'publish.frames': ParameterSpec(
        'string[]', ['medial'],
        'which of proximal, medial, distal get a link_twists topic per link (with '
        'chain.description urdf: proximal is the URDF link frame, link_twists/<link>, its '
        '6-D twist; medial and distal are <link>_medial, <link>_distal)'),
    'frame_prefix': ParameterSpec(
        'string', '',
        'prefix of every published frame id (multi-robot)'),
    'odometry.enabled': ParameterSpec(
        'bool', False,
        'integrate the body velocity of beta into its pose in odometry.world_frame (exact SE(2)'
        ' exponential over each interval between joint-state stamps) and publish odom '
        '(nav_msgs/Odometry); needs chain.base mobile'),
    'odometry.world_frame': ParameterSpec(
        'string', 'odom',
        'non-empty: frame id of the world frame the odometry integrates in (no frame_prefix '
        'added); must differ from the body frame id'),
    'publish.link_poses': ParameterSpec(
        'bool', False,
        'publish link_poses (geometry_msgs/PoseArray, every link medial frame relative to beta)'
        ' and, with odometry, link_poses/world (in odometry.world_frame)'),
    'publish.markers': ParameterSpec(
        'bool', False,
        'publish markers (visualization_msgs/MarkerArray for RViz): a CUBE per link and an '
        'ARROW for beta, in the frame of beta'),
    'publish.representation': ParameterSpec(
        'string', 'body',
        'body, spatial or world_aligned: how link_twists/* and body_frame/twist express the '
        'velocity of a frame: body velocity in the frame itself, spatial velocity Ad_g xi, or '
        'g_dot = T_e L_g xi (m/s, m/s, rad/s), the latter two in odometry.world_frame with '
        'odometry, else in beta'),
    'publish.jacobians': ParameterSpec(
        'bool', False,
        'publish jacobians/<frame> and jacobians/body_frame (std_msgs/Float64MultiArray, 3 x (3'
        ' + n) mobile or 3 x n fixed, row-major): body-velocity Jacobians of every published '
        'link frame and of beta'),
    'publish.aggregate': ParameterSpec(
        'bool', False,
        'also publish link_twists_all (trajectory_msgs/MultiDOFJointTrajectory, one point): '
        'joint_names = the published link frames and beta, velocities = their twists as on '
        'their own topics, transforms = their poses relative to beta'),
    'tf.enabled': ParameterSpec(
        'bool', False,
        'broadcast TF on /tf (tf2_msgs/TFMessage), stamped like the twists: '
        'odometry.world_frame -> beta with odometry.enabled, and beta -> the frames tf.links '
        'names'),
    'tf.links': ParameterSpec(
        'string', 'all',
        'all (beta -> every published link frame; with chain.description urdf only the '
        "chain's own medial and distal frames), none, or a chain link name (beta -> that "
        "link's medial frame only; with chain.description urdf the URDF root: mobile, beta -> "
        "its URDF frame in 3-D; fixed, the root -> beta and the chain's own frames under beta; "
        'beside robot_state_publisher)'),
    'publish.connection': ParameterSpec(
        'bool', False,
        'publish connection (std_msgs/Float64MultiArray, 3 x n row-major, labelled like the '
        'Jacobian topics): the local connection A_beta in beta, xi_beta = -A_beta r_dot; needs '
        'chain.base mobile'),
    'publish.power': ParameterSpec(
        'bool', False,
        'publish power (std_msgs/Float64): the dissipated power r_dot^T M(r) r_dot of the '
        'viscous model, W with c in N s/m^2; needs chain.base mobile and physics.model '
        'viscous'),
    'publish.kinetic_energy': ParameterSpec(
        'bool', False,
        'publish kinetic_energy (std_msgs/Float64, J): 1/2 r_dot^T M_r(r) r_dot at zero '
        'momentum; needs chain.base mobile and physics.model floating or perfect_fluid'),
    'body_frame.min_perturbation.from': ParameterSpec(
        'string', 'com_mean',
        'com_mean or centered: the frame body_frame.type min_perturbation starts from'),
    'body_frame.min_perturbation.range': ParameterSpec(
        'double', 1.0,
        'rad (m for a prismatic joint), > 0: the min_perturbation grid spans +-range in every '
        'shape variable; shapes outside are refused'),
    'body_frame.min_perturbation.points': ParameterSpec(
        'integer', 31,
        '>= 3: min_perturbation grid nodes per axis (points^n nodes; 31 x 31 for three links '
        'takes well under a second, cached)'),
    'diagnostics.enabled': ParameterSpec(
        'bool', True,
        'publish /diagnostics (diagnostic_msgs/DiagnosticArray) once a second: input rates, '
        'messages published, dropped by kind, stale inputs, last output, compute time; level '
        'OK, WARN or ERROR'),
    'chain.description': ParameterSpec(
        'string', 'parameters',
        'parameters (chain.link_names ... chain.joint_types) or urdf (the chain from the URDF: '
        'the robot_description parameter when set, else the robot_description topic)'),
    'robot_description': ParameterSpec(
        'string', '',
        'the URDF (xacro expanded), read with chain.description urdf; empty: from the '
        'robot_description topic (std_msgs/String, transient local)'),
    'chain.end_link_length': ParameterSpec(
        'double', 0.0,
        'm, >= 0: chain.description urdf: the length of the last link (no joint after it); 0: '
        'the farthest x of its box, cylinder or sphere geometry'),
    'twist.covariance': ParameterSpec(
        'bool', False,
        'body_twist is geometry_msgs/TwistWithCovarianceStamped and link_twists_cov/<frame>, '
        'body_frame/twist_cov (TwistWithCovarianceStamped) and the odometry twist carry its '
        'covariance propagated through the kinematics; with twist.source connection only for '
        "physics.model table with a residual (the table's uncertainty and the joint rates')"),
    'joint_states.velocity_variance': ParameterSpec(
        'double[]', [0.0],
        '>= 0, (rad/s)^2 or (m/s)^2: variance of each joint rate, one value for all joints or '
        'one per chain joint; used by twist.covariance'),
    'odometry.pose_covariance_diagonal': ParameterSpec(
        'double[6]', [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        '>= 0: diagonal (x, y, z, roll, pitch, yaw) of the odom pose covariance, as '
        'diff_drive_controller'),
}


def parameter_type(name):
    """Return the ROS type of a parameter: bool, integer, double, string, double[] or string[]."""
    return PARAMETERS[name].kind

"""
The node's parameters: their table, validation into a :class:`Config`, params files.

Pure Python (no rclpy), so the node, the bag tool and the plot tool read a
params file the same way and give the same verdict on it: a file rcl would
refuse (unreadable, invalid YAML, a list mixing types) is refused here with one
line, a file with no section for the node says which sections it has, and a
parameter that is not the node's is warned about with the closest name.  Every
check raises ``ValueError`` whose message starts with the parameter's name (or
the file's path).
"""

from collections.abc import Sequence
from dataclasses import dataclass
import difflib
import math
import re
import sys

from planar_kinematics.core.body_frame import BodyFrame, MIN_PERTURBATION
from planar_kinematics.core.bounds import MAX_MAGNITUDE
from planar_kinematics.core.chain import Chain, POINTS
from planar_kinematics.core.world import REPRESENTATIONS
from planar_kinematics.locomotion.connection import Drag, MODELS, physics_of, VISCOUS
from planar_kinematics.locomotion.min_perturbation import min_perturbation_frame
from planar_kinematics.pipeline import urdf
import yaml

NODE_NAME = 'planar_kinematics'
# Parameters every rclpy node declares itself (not in PARAMETERS).
ROS_NODE_PARAMETERS = ('use_sim_time', 'start_type_description_service')
# Declared by rclpy for the subscriptions' QoS overrides (qos_overriding_options).
QOS_OVERRIDES = 'qos_overrides.'
INPUT_FRAMES = ('base', 'body')
# One token, or tokens joined by '/' (xacro-prefixed names like snake/link_1).
TOPIC_TOKEN = re.compile(r'^[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*$')
DESCRIPTIONS = ('parameters', 'urdf')

# name -> (default, description).  A default of None marks a parameter that is
# required or whose default is derived from others (the description says which);
# the node declares those with an empty value of their type ([] for a list).
# Each description starts with the parameter's type (see parameter_type).
PARAMETERS = {
    'chain.link_names': (None, 'string[], required: links 1..N, tail to head; used in topic '
                               'names and frame ids'),
    'chain.link_lengths': (None, 'double[], required: link lengths in metres, each > 0'),
    'chain.link_masses': (None, 'double[], kg, each > 0, used by com_mean; default: the '
                                'lengths (uniform density)'),
    'chain.link_inertias': (None, 'double[], kg m^2, each > 0: rotational inertia of each link '
                                  'about its medial point (its centre of mass), used by '
                                  'physics.model floating and perfect_fluid; default: thin '
                                  'rods, m L^2/12'),
    'chain.joint_names': (None, 'string[], required: N-1 (mobile) or N (fixed) joint names '
                                'as they appear in sensor_msgs/JointState'),
    'chain.joint_types': (None, 'string[]: revolute or prismatic, one per joint; default: '
                                'all revolute'),
    'chain.base': ('mobile', 'string: mobile (free-floating, needs body_twist) or fixed '
                             '(joint 1 at chain.base_pose)'),
    'chain.base_link': ('', 'string: mobile chain: the link whose medial frame the input '
                            'twist describes; empty: the middle link ceil(N/2)'),
    'chain.base_pose': ([0.0, 0.0, 0.0], 'double[3]: fixed chain: pose (x m, y m, theta rad) '
                                         'of joint 1 in the fixed frame'),
    'body_frame.type': ('com_mean', 'string: link, centered, com_mean or min_perturbation '
                                    '(the minimum-perturbation frame of the viscous model, '
                                    'body_frame.min_perturbation.*, physics.drag_ratio; '
                                    'mobile chains of 2 to 4 links)'),
    'body_frame.link': ('', 'string: the link for body_frame.type link'),
    'body_frame.point': ('medial', 'string: proximal, medial or distal, for body_frame.type '
                                   'link'),
    'body_frame.offset': ([0.0, 0.0, 0.0], 'double[3]: constant SE(2) offset (x m, y m, '
                                           'theta rad) composed on the right'),
    'body_frame.name': ('body', 'string: frame id of the body frame beta'),
    'twist.input_frame': ('base', 'string: base (body_twist is the base link medial frame '
                                  'velocity) or body (it is the velocity of beta)'),
    'twist.timeout': (0.5, 'double, s, > 0: a body_twist older than this is stale'),
    'twist.assume_zero': (False, 'bool: with no fresh body_twist use xi = 0 instead of '
                                 'skipping the update'),
    'twist.source': ('topic', 'string: topic (xi from body_twist) or connection (no body_twist: '
                              'xi_b = -A(r) r_dot, the local connection of a drag-dominated '
                              'swimmer, physics.*; needs chain.base mobile)'),
    'physics.model': ('viscous', 'string: viscous (resistive force theory: link i feels '
                                 '-c diag(L, k L, k L^3/12) xi_i at its midpoint; no inertia), '
                                 'floating (zero total momentum in vacuum; chain.link_masses, '
                                 'chain.link_inertias), perfect_fluid (zero momentum in an '
                                 'ideal fluid: each link an ellipse with its added mass; '
                                 'physics.fluid_density, physics.link_aspect_ratio) or wheeled '
                                 '(physics.wheels: three links on passive wheels that cannot '
                                 'slip sideways)'),
    'physics.fluid_density': (1.0, 'double, kg/m^2, > 0: planar density of the ideal fluid, '
                                   'physics.model perfect_fluid'),
    'physics.link_aspect_ratio': (0.1, 'double, or double[] one per link: b/a in (0, 1] of '
                                       "each link's ellipse (semi-axes a = L/2 along it, b "
                                       'across), physics.model perfect_fluid'),
    'physics.wheels': (None, 'string[]: physics.model wheeled: exactly three links of '
                             'chain.link_names that ride on a passive wheel pair at their '
                             'medial point (no lateral velocity there); empty: none'),
    'physics.drag_coefficient': (1.0, 'double, or double[] one per link: c > 0, longitudinal '
                                      'drag per unit length, N s/m^2 (scales power only, not '
                                      'the motion)'),
    'physics.drag_ratio': (2.0, 'double, or double[] one per link: k > 0, lateral over '
                                'longitudinal drag (2: slender body in a viscous fluid; large: '
                                'links that cannot slip sideways, a wheeled snake)'),
    'joint_states.estimate_velocity': (True, 'bool: when a JointState has no velocity array, '
                                             'estimate r_dot by finite differences of '
                                             'consecutive stamped positions'),
    'joint_states.timeout': (0.5, 'double, s, > 0: a chain joint whose last JointState is '
                                  'older than this (header stamps, against the newest '
                                  'JointState) is stale: the update is not published, or '
                                  'see joint_states.hold_stale'),
    'joint_states.hold_stale': (False, 'bool: use a stale joint with its last position and '
                                       'zero rate instead of not publishing'),
    'publish.frames': (['medial'], 'string[]: which of proximal, medial, distal get a '
                                   'link_twists topic per link'),
    'frame_prefix': ('', 'string: prefix of every published frame id (multi-robot)'),
    'odometry.enabled': (False, 'bool: integrate the body velocity of beta into its pose in '
                                'odometry.world_frame (exact SE(2) exponential over each '
                                'interval between joint-state stamps) and publish odom '
                                '(nav_msgs/Odometry); needs chain.base mobile'),
    'odometry.world_frame': ('odom', 'string, non-empty: frame id of the world frame the '
                                     'odometry integrates in (no frame_prefix added); must '
                                     'differ from the body frame id'),
    'publish.link_poses': (False, 'bool: publish link_poses (geometry_msgs/PoseArray, every '
                                  'link medial frame relative to beta) and, with odometry, '
                                  'link_poses/world (in odometry.world_frame)'),
    'publish.markers': (False, 'bool: publish markers (visualization_msgs/MarkerArray for '
                               'RViz): a CUBE per link and an ARROW for beta, in the frame '
                               'of beta'),
    'publish.representation': (
        'body', 'string: body, spatial or world_aligned: how link_twists/* and '
                'body_frame/twist express the velocity of a frame: body velocity in the frame '
                'itself, spatial velocity Ad_g xi, or g_dot = T_e L_g xi (m/s, m/s, rad/s), '
                'the latter two in odometry.world_frame with odometry, else in beta'),
    'publish.jacobians': (False, 'bool: publish jacobians/<frame> and jacobians/body_frame '
                                 '(std_msgs/Float64MultiArray, 3 x (3 + n) mobile or 3 x n '
                                 'fixed, row-major): body-velocity Jacobians of every '
                                 'published link frame and of beta'),
    'publish.aggregate': (False, 'bool: also publish link_twists_all '
                                 '(trajectory_msgs/MultiDOFJointTrajectory, one point): '
                                 'joint_names = the published link frames and beta, '
                                 'velocities = their twists as on their own topics, '
                                 'transforms = their poses relative to beta'),
    'tf.enabled': (False, 'bool: broadcast TF on /tf (tf2_msgs/TFMessage), stamped like the '
                          'twists: odometry.world_frame -> beta with odometry.enabled, and '
                          'beta -> the frames tf.links names'),
    'tf.links': ('all', 'string: all (beta -> every published link frame), none, or a chain '
                        "link name (beta -> that link's medial frame only: the URDF root "
                        'link beside robot_state_publisher)'),
    'publish.connection': (False, 'bool: publish connection (std_msgs/Float64MultiArray, '
                                  '3 x n row-major, labelled like the Jacobian topics): the '
                                  'local connection A_beta in beta, xi_beta = -A_beta r_dot; '
                                  'needs chain.base mobile'),
    'publish.power': (False, 'bool: publish power (std_msgs/Float64): the dissipated power '
                             'r_dot^T M(r) r_dot of the viscous model, W with c in N s/m^2; '
                             'needs chain.base mobile and physics.model viscous'),
    'publish.kinetic_energy': (False, 'bool: publish kinetic_energy (std_msgs/Float64, J): '
                                      '1/2 r_dot^T M_r(r) r_dot at zero momentum; needs '
                                      'chain.base mobile and physics.model floating or '
                                      'perfect_fluid'),
    'body_frame.min_perturbation.from': ('com_mean', 'string: com_mean or centered: the frame '
                                                     'body_frame.type min_perturbation starts '
                                                     'from'),
    'body_frame.min_perturbation.range': (1.0, 'double, rad (m for a prismatic joint), > 0: '
                                               'the min_perturbation grid spans +-range in '
                                               'every shape variable; shapes outside are '
                                               'refused'),
    'body_frame.min_perturbation.points': (31, 'integer, >= 3: min_perturbation grid nodes '
                                               'per axis (points^n nodes; 31 x 31 for three '
                                               'links takes well under a second, cached)'),
    'diagnostics.enabled': (True, 'bool: publish /diagnostics (diagnostic_msgs/'
                                  'DiagnosticArray) once a second: input rates, messages '
                                  'published, dropped by kind, stale inputs, last output, '
                                  'compute time; level OK, WARN or ERROR'),
    'chain.description': ('parameters', 'string: parameters (chain.link_names ... '
                                        'chain.joint_types) or urdf (the chain from the URDF: '
                                        'the robot_description parameter when set, else the '
                                        'robot_description topic)'),
    'robot_description': ('', 'string: the URDF (xacro expanded), read with '
                              'chain.description urdf; empty: from the robot_description '
                              'topic (std_msgs/String, transient local)'),
    'chain.end_link_length': (0.0, 'double, m, >= 0: chain.description urdf: the length of '
                                   'the last link (no joint after it); 0: the farthest x of '
                                   'its box, cylinder or sphere geometry'),
    'twist.covariance': (False, 'bool: body_twist is geometry_msgs/TwistWithCovarianceStamped '
                                'and link_twists_cov/<frame>, body_frame/twist_cov '
                                '(TwistWithCovarianceStamped) and the odometry twist carry '
                                'its covariance propagated through the kinematics'),
    'joint_states.velocity_variance': ([0.0], 'double[], >= 0, (rad/s)^2 or (m/s)^2: '
                                              'variance of each joint rate, one value for '
                                              'all joints or one per chain joint; used by '
                                              'twist.covariance'),
    'odometry.pose_covariance_diagonal': ([0.0] * 6, 'double[6], >= 0: diagonal (x, y, z, '
                                                     'roll, pitch, yaw) of the odom pose '
                                                     'covariance, as diff_drive_controller'),
}
TF_ALL = 'all'
TF_NONE = 'none'
TOPIC = 'topic'
CONNECTION = 'connection'
TWIST_SOURCES = (TOPIC, CONNECTION)


_TYPE = re.compile(r'^(bool|double|integer|string)(\[\d*\])?[,:]')


def parameter_type(name):
    """
    Return the type of a parameter: bool, double, integer, string, double[] or string[].

    Read from the start of its description, so that the table states it once.
    """
    match = _TYPE.match(PARAMETERS[name][1])
    if match is None:   # a programming error, caught by test_user_errors
        raise RuntimeError(f'PARAMETERS[{name!r}]: the description must start with the type '
                           '(bool, double, string, double[] or string[]) and a comma or colon')
    return match.group(1) + ('[]' if match.group(2) else '')


@dataclass(frozen=True)
class Config:
    """A validated node configuration."""

    chain: Chain
    body_frame: BodyFrame
    body_frame_name: str
    input_frame: str
    twist_timeout: float
    assume_zero: bool
    estimate_velocity: bool
    publish_frames: tuple
    frame_prefix: str
    joint_timeout: float = 0.5
    hold_stale: bool = False
    odometry_enabled: bool = False
    world_frame: str = 'odom'
    publish_link_poses: bool = False
    publish_markers: bool = False
    representation: str = 'body'
    publish_jacobians: bool = False
    publish_aggregate: bool = False
    tf_enabled: bool = False
    tf_links: str = TF_ALL
    diagnostics_enabled: bool = True
    # -1.0 where a URDF joint turns about -z (or slides along -x): alpha = -q.
    joint_signs: tuple = ()
    # chain.description urdf: each chain link's URDF frame is its proximal frame f_i.
    from_urdf: bool = False
    twist_covariance: bool = False
    velocity_variance: tuple = ()
    pose_covariance_diagonal: tuple = (0.0,) * 6
    twist_source: str = TOPIC
    drag: object = None           # connection.Drag, mobile chains
    physics: object = None        # physics.model's validated parameters (connection.physics_of)
    publish_kinetic_energy: bool = False
    connection: object = None     # connection.Connection when something needs it
    publish_connection: bool = False
    publish_power: bool = False

    def link_topics(self):
        """
        Return (point, link index, frame name) for every published link frame.

        The medial frame is named after its link; the others ``<link>_proximal``
        and ``<link>_distal``.
        """
        return [(point, i, name if point == 'medial' else f'{name}_{point}')
                for point in self.publish_frames
                for i, name in enumerate(self.chain.link_names)]

    def _checked_tf(self):
        # TF needs one tree: no broadcast child may carry beta's or the world's frame id.
        beta = self.frame_prefix + self.body_frame_name
        for _, _, frame in self.tf_links_frames():
            if self.frame_prefix + frame == beta:
                raise ValueError(f'tf.enabled = true: link frame {frame!r} has the frame id of '
                                 f'beta ({beta!r}); rename the link or body_frame.name')
            if self.odometry_enabled and self.frame_prefix + frame == self.world_frame:
                raise ValueError(f'tf.enabled = true: link frame {frame!r} has the frame id of '
                                 f'odometry.world_frame ({self.world_frame!r})')
        return self

    def tf_links_frames(self):
        """
        Return (point, link index, frame name) of every frame broadcast under beta on /tf.

        ``tf.links`` all: the published link frames; a link name: its medial frame
        (with chain.description urdf: its URDF frame, the proximal frame f_i, so that
        robot_state_publisher's tree hangs under beta); none: nothing.
        """
        if not self.tf_enabled or self.tf_links == TF_NONE:
            return []
        if self.tf_links == TF_ALL:
            return self.link_topics()
        return [('proximal' if self.from_urdf else 'medial',
                 self.chain.link_names.index(self.tf_links), self.tf_links)]


def _string(values, name):
    value = values.get(name)
    if not isinstance(value, str):
        raise ValueError(f'{name} = {value!r}: expected a string')
    return value


def _choice(values, name, allowed):
    value = _string(values, name)
    if value not in allowed:
        raise ValueError(f'{name} = {value!r}: must be one of {", ".join(allowed)}')
    return value


def _list(values, name, required):
    # rclpy gives arrays as list or array.array (over the parameter services).
    value = values.get(name)
    is_list = isinstance(value, Sequence) and not isinstance(value, (str, bytes))
    if value is None or (is_list and len(value) == 0):
        if required:
            raise ValueError(f'{name} is required ({PARAMETERS[name][1]})')
        return None
    if not is_list:
        raise ValueError(f'{name} = {value!r}: expected a list')
    return list(value)


def _string_list(values, name, required=False):
    value = _list(values, name, required)
    if value is not None and not all(isinstance(v, str) for v in value):
        raise ValueError(f'{name} = {value!r}: expected a list of strings')
    return None if value is None else list(value)


def _number_list(values, name, required=False):
    value = _list(values, name, required)
    if value is None:
        return None
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        raise ValueError(f'{name} = {value!r}: expected a list of numbers')
    for k, v in enumerate(value):
        _check_magnitude(f'{name}[{k}]', v)
    return [float(v) for v in value]


def _check_magnitude(name, value):
    # As for inputs: a finite but huge value (1e308) only overflows later, in every update.
    if not math.isfinite(value):
        raise ValueError(f'{name} = {value}: must be finite')
    if abs(value) > MAX_MAGNITUDE:
        raise ValueError(f'{name} = {value:g}: beyond +-{MAX_MAGNITUDE:g}, no chain has such '
                         'a value (products of it overflow)')


def _topic_tokens(name, names):
    # The names become topic-name tokens (link_twists/<link>): ROS allows
    # letters, digits and underscores, not starting with a digit.
    for k, token in enumerate(names):
        if not TOPIC_TOKEN.match(token):
            raise ValueError(f'{name}[{k}] = {token!r}: must be letters, digits and underscores, '
                             "not starting with a digit, or such parts joined by '/' (it is "
                             'part of a topic name)')


def _number(values, name):
    value = values.get(name)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f'{name} = {value!r}: expected a number')
    _check_magnitude(name, value)
    return float(value)


def _bool(values, name):
    value = values.get(name)
    if not isinstance(value, bool):
        raise ValueError(f'{name} = {value!r}: expected true or false')
    return value


def _urdf_description(values, robot_description):
    """
    Return the chain keywords and joint signs of chain.description urdf.

    :param robot_description: the latest robot_description topic message, or None
    """
    text, source = _string(values, 'robot_description'), 'parameter'
    if not text.strip():
        if robot_description is None:
            raise ValueError('robot_description: chain.description = urdf, but the parameter '
                             'is empty and nothing came on the robot_description topic yet')
        text, source = robot_description, 'topic'
    end = _number(values, 'chain.end_link_length')
    if end < 0.0:
        raise ValueError(f'chain.end_link_length = {end}: must be >= 0 (0: from geometry)')
    try:
        description = urdf.chain_description(text, _string(values, 'chain.base'), end)
    except ValueError as error:
        if str(error).startswith('robot_description'):
            raise
        raise ValueError(f'robot_description ({source}): {error}') from None
    return description.chain_keywords(), description.joint_signs


def _covariance_options(values, chain):
    """Return (velocity variances per joint, pose covariance diagonal)."""
    variance = _number_list(values, 'joint_states.velocity_variance') or [0.0]
    if len(variance) == 1:
        variance = variance * chain.n
    elif len(variance) != chain.n:
        raise ValueError(f'joint_states.velocity_variance has {len(variance)} values: give one '
                         f'for all joints or one per chain joint ({chain.n})')
    diagonal = _number_list(values, 'odometry.pose_covariance_diagonal', required=True)
    if len(diagonal) != 6:
        raise ValueError(f'odometry.pose_covariance_diagonal has {len(diagonal)} values, '
                         'expected 6 (x, y, z, roll, pitch, yaw)')
    for name, numbers in (('joint_states.velocity_variance', variance),
                          ('odometry.pose_covariance_diagonal', diagonal)):
        for k, v in enumerate(numbers):
            if not math.isfinite(v) or v < 0.0:
                raise ValueError(f'{name}[{k}] = {v}: must be finite and >= 0')
    return tuple(variance), tuple(diagonal)


def build_config(values, robot_description=None):
    """
    Validate parameter values and build the chain, body frame and node options.

    :param values: parameter name -> value; missing names take their defaults
    :param robot_description: the URDF last received on the robot_description
        topic, used by chain.description urdf when the parameter is empty
    :return: :class:`Config`
    :raises ValueError: whose message names the parameter and the problem
    """
    values = {**{name: default for name, (default, _) in PARAMETERS.items()}, **values}
    joint_signs = ()
    from_urdf = _choice(values, 'chain.description', DESCRIPTIONS) == 'urdf'
    if from_urdf:
        description, joint_signs = _urdf_description(values, robot_description)
        # First, so that a bad name is named rather than a consequence of it
        # (e.g. chain.base_link not found among the names).
        _topic_tokens('robot_description link names', description['link_names'])
    else:
        link_names = _string_list(values, 'chain.link_names', required=True)
        _topic_tokens('chain.link_names', link_names)
        description = {
            'link_names': link_names,
            'link_lengths': _number_list(values, 'chain.link_lengths', required=True),
            'joint_names': _string_list(values, 'chain.joint_names', required=True) or [],
            'joint_types': _string_list(values, 'chain.joint_types'),
            'link_masses': _number_list(values, 'chain.link_masses')}
    chain = Chain.from_description(
        **description,
        base=_string(values, 'chain.base'),
        base_link=_string(values, 'chain.base_link'),
        base_pose=_number_list(values, 'chain.base_pose', required=True))
    model = _choice(values, 'physics.model', MODELS)
    drag = Drag.from_description(chain, _per_link_value(values, 'physics.drag_coefficient'),
                                 _per_link_value(values, 'physics.drag_ratio'))
    physics = drag if model == VISCOUS else physics_of(
        chain, model, link_inertias=_number_list(values, 'chain.link_inertias'),
        fluid_density=values.get('physics.fluid_density'),
        link_aspect_ratio=_per_link_value(values, 'physics.link_aspect_ratio'),
        wheels=_string_list(values, 'physics.wheels'))
    kind = _string(values, 'body_frame.type')
    if kind == MIN_PERTURBATION:
        body_frame = min_perturbation_frame(
            chain, physics, start=_string(values, 'body_frame.min_perturbation.from'),
            extent=values.get('body_frame.min_perturbation.range'),
            points=values.get('body_frame.min_perturbation.points'),
            offset=_number_list(values, 'body_frame.offset', required=True),
            log=lambda text: print(text, file=sys.stderr))
    else:
        body_frame = BodyFrame.from_description(
            chain,
            kind=kind,
            link=_string(values, 'body_frame.link'),
            point=_string(values, 'body_frame.point'),
            offset=_number_list(values, 'body_frame.offset', required=True))
    twist_source = _choice(values, 'twist.source', TWIST_SOURCES)
    publish_connection = _bool(values, 'publish.connection')
    publish_power = _bool(values, 'publish.power')
    publish_kinetic_energy = _bool(values, 'publish.kinetic_energy')
    for name, wanted, needs in (('publish.power', publish_power, 'viscous'),
                                ('publish.kinetic_energy', publish_kinetic_energy,
                                 'floating or perfect_fluid')):
        output = name.partition('.')[2]
        if wanted and physics.energy_output != output:
            raise ValueError(f'{name} = true: needs physics.model {needs}; physics.model = '
                             f'{model} has no {output.replace("_", " ")}')
    for name, wanted in (('twist.source', twist_source == CONNECTION),
                         ('publish.connection', publish_connection),
                         ('publish.power', publish_power),
                         ('publish.kinetic_energy', publish_kinetic_energy)):
        if wanted and not chain.mobile:
            value = 'connection' if name == 'twist.source' else 'true'
            raise ValueError(f'{name} = {value}: needs chain.base mobile (a fixed chain does '
                             'not swim: its base does not move, so it has no local connection)')
    connection = None
    if chain.mobile and (twist_source == CONNECTION or publish_connection or publish_power
                         or publish_kinetic_energy):
        connection = physics.connection(chain)
    if twist_source == CONNECTION and _bool(values, 'twist.covariance'):
        raise ValueError('twist.covariance = true: needs twist.source topic (the covariance '
                         "comes from body_twist's; the connection's uncertainty is not "
                         'modelled)')
    body_frame_name = _string(values, 'body_frame.name')
    if not body_frame_name.strip():
        raise ValueError('body_frame.name is empty: it is the frame id of the body frame')
    timeout = _number(values, 'twist.timeout')
    if timeout <= 0.0:
        raise ValueError(f'twist.timeout = {timeout}: must be positive (seconds)')
    joint_timeout = _number(values, 'joint_states.timeout')
    if joint_timeout <= 0.0:
        raise ValueError(f'joint_states.timeout = {joint_timeout}: must be positive (seconds)')
    frames = _string_list(values, 'publish.frames') or []
    for k, point in enumerate(frames):
        if point not in POINTS:
            raise ValueError(f'publish.frames[{k}] = {point!r}: must be one of '
                             f'{", ".join(POINTS)}')
        if frames.index(point) != k:
            raise ValueError(f'publish.frames[{k}] = {point!r} is a duplicate')
    prefix = _string(values, 'frame_prefix')
    odometry_enabled = _bool(values, 'odometry.enabled')
    world_frame = _string(values, 'odometry.world_frame')
    if not world_frame.strip():
        raise ValueError('odometry.world_frame is empty: it is the frame id of the world frame')
    if odometry_enabled:
        if not chain.mobile:
            raise ValueError('odometry.enabled = true: needs chain.base mobile (a fixed '
                             "chain's poses are already in its fixed frame)")
        if world_frame == prefix + body_frame_name:
            raise ValueError(f'odometry.world_frame = {world_frame!r} is the body frame id '
                             '(frame_prefix + body_frame.name): they must differ')
    publish_jacobians = _bool(values, 'publish.jacobians')
    # A medial frame is named after its link, so only a link 'body_frame' could clash.
    if publish_jacobians and 'medial' in frames and 'body_frame' in chain.link_names:
        raise ValueError("publish.jacobians = true: the link 'body_frame' would share the "
                         'topic jacobians/body_frame with beta')
    tf_enabled = _bool(values, 'tf.enabled')
    tf_links = _tf_links(values, chain)
    variance, pose_diagonal = _covariance_options(values, chain)
    return Config(
        chain=chain,
        body_frame=body_frame,
        body_frame_name=body_frame_name,
        input_frame=_choice(values, 'twist.input_frame', INPUT_FRAMES),
        twist_timeout=timeout,
        assume_zero=_bool(values, 'twist.assume_zero'),
        estimate_velocity=_bool(values, 'joint_states.estimate_velocity'),
        joint_timeout=joint_timeout,
        hold_stale=_bool(values, 'joint_states.hold_stale'),
        publish_frames=tuple(frames),
        frame_prefix=prefix,
        odometry_enabled=odometry_enabled,
        world_frame=world_frame,
        publish_link_poses=_bool(values, 'publish.link_poses'),
        publish_markers=_bool(values, 'publish.markers'),
        representation=_choice(values, 'publish.representation', REPRESENTATIONS),
        publish_jacobians=publish_jacobians,
        publish_aggregate=_bool(values, 'publish.aggregate'),
        tf_enabled=tf_enabled,
        tf_links=tf_links,
        diagnostics_enabled=_bool(values, 'diagnostics.enabled'),
        joint_signs=joint_signs if -1.0 in joint_signs else (),
        from_urdf=from_urdf,
        twist_covariance=_bool(values, 'twist.covariance'),
        velocity_variance=variance,
        pose_covariance_diagonal=pose_diagonal,
        twist_source=twist_source,
        drag=drag,
        physics=physics,
        publish_kinetic_energy=publish_kinetic_energy,
        connection=connection,
        publish_connection=publish_connection,
        publish_power=publish_power)._checked_tf()


def _per_link_value(values, name):
    # A number for every link, or a list (rclpy: list or array.array) one per link.
    value = values.get(name)
    if isinstance(value, Sequence) and not isinstance(value, (str, bytes)):
        return list(value)
    return value


def _tf_links(values, chain):
    tf_links = _string(values, 'tf.links')
    if tf_links not in (TF_ALL, TF_NONE) and tf_links not in chain.link_names:
        raise ValueError(f'tf.links = {tf_links!r}: must be all, none or a link of '
                         f'chain.link_names {list(chain.link_names)}')
    return tf_links


class _Loader(yaml.SafeLoader):
    """YAML as rcl reads it: ``1e3`` is a double (PyYAML's YAML 1.1 wants ``1.0e3``)."""


_Loader.add_implicit_resolver(
    'tag:yaml.org,2002:float',
    re.compile(r'^[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)[eE][-+]?[0-9]+$'),
    list('-+0123456789.'))

_KINDS = ((bool, 'bool'), (int, 'integer'), (float, 'double'), (str, 'string'))


def _kind(value):
    return next((kind for cls, kind in _KINDS if isinstance(value, cls)), None)


def check_value(name, value):
    """
    Refuse a parameter value that rcl refuses, with one line saying how to fix it.

    :raises ValueError: for no value, a nested list or map in a list, or a list
        whose elements are not all of one type
    """
    if value is None:
        raise ValueError(f'{name} has no value: give one (rcl refuses an empty entry)')
    if not isinstance(value, list):
        return
    kinds = [_kind(v) for v in value]
    if None in kinds:
        raise ValueError(f'{name} = {value!r}: the elements of a list must be numbers, '
                         'strings or booleans')
    if len(set(kinds)) > 1:
        if set(kinds) == {'integer', 'double'}:
            k = kinds.index('integer')
            raise ValueError(f'{name} = {_yaml_list(value)}: write {value[k]}.0 for '
                             f'{value[k]}: rcl needs all elements of a list to have one type')
        raise ValueError(f'{name} = {_yaml_list(value)} mixes {kinds[0]} and '
                         f'{next(k for k in kinds if k != kinds[0])} elements: rcl needs all '
                         'elements of a list to have one type')


def _yaml_list(value):
    return '[' + ', '.join(str(v).lower() if isinstance(v, bool) else str(v)
                           for v in value) + ']'


def _flatten(tree, prefix=''):
    flat = {}
    for key, value in tree.items():
        name = f'{prefix}{key}'
        if isinstance(value, dict):
            flat.update(_flatten(value, name + '.'))
        else:
            flat[name] = value
    return flat


def read_params_file(path):
    """
    Read a ROS 2 params file and check it as rcl would at ``rclpy.init``.

    :param path: a YAML file with ``<node>: ros__parameters: ...``
    :return: list of (node key, parameter name -> value), in file order; a key
        is absolute as rcl makes it (``/planar_kinematics``, ``/**``); nested
        keys are namespaces
    :raises ValueError: one line, naming the file and the problem
    """
    try:
        with open(path, encoding='utf-8') as stream:
            document = yaml.load(stream, Loader=_Loader)
    except OSError as error:
        raise ValueError(f'{path}: cannot read params file: '
                         f'{error.strerror or error}') from None
    except UnicodeDecodeError as error:
        raise ValueError(f'{path}: cannot read params file: not UTF-8 text ({error.reason})'
                         ) from None
    except yaml.YAMLError as error:
        mark = getattr(error, 'problem_mark', None)
        where = f' at line {mark.line + 1}, column {mark.column + 1}' if mark else ''
        problem = getattr(error, 'problem', None) or str(error).splitlines()[0]
        raise ValueError(f'{path}: invalid YAML: {problem}{where}') from None
    if document is None:
        return []
    if not isinstance(document, dict):
        raise ValueError(f'{path}: not a ROS 2 params file: expected node names as keys, '
                         f'e.g. "{NODE_NAME}: ros__parameters: ..."')
    sections = []

    def walk(tree, keys):
        for key, value in tree.items():
            if key == 'ros__parameters' and keys:
                if not isinstance(value, dict):
                    raise ValueError(f'{path}: {"/".join(keys)}: ros__parameters must be a '
                                     'mapping of parameter names to values')
                flat = _flatten(value)
                for name, leaf in flat.items():
                    try:
                        check_value(name, leaf)
                    except ValueError as error:
                        raise ValueError(f'{path}: {error}') from None
                node = '/'.join(str(k) for k in keys)
                sections.append((node if node.startswith('/') else '/' + node, flat))
            elif isinstance(value, dict):
                walk(value, keys + [str(key)])
            else:
                raise ValueError(f'{path}: no ros__parameters above '
                                 f'{"/".join(keys + [str(key)])}: a params file reads '
                                 '"<node name>: ros__parameters: <parameters>"')
    walk(document, [])
    return sections


def applies(key, fqn):
    """
    Return True when a params file's node key applies to a node.

    As rcl/rclpy match: ``/*`` stands for one name token, ``/**`` for any number.

    :param key: absolute node key of a params file (``/**``, ``/robot/*``)
    :param fqn: the node's fully qualified name (``/planar_kinematics``)
    """
    pattern = re.escape(key).replace(r'/\*\*', r'(/\w+)*').replace(r'/\*', r'(/\w+)')
    return re.fullmatch(pattern, fqn) is not None


def no_section_message(paths, keys, node_name=NODE_NAME, fqn=None):
    """Return the one line for params files none of whose sections applies to the node."""
    fqn = fqn or '/' + node_name
    found = ', '.join(f'"{k.lstrip("/") if k.count("/") == 1 and k != "/**" else k}:"'
                      for k in keys) or 'none'
    return (f'{", ".join(str(p) for p in paths)}: no section applies to this node (sections '
            f'found: {found}); the node is named {node_name} ({fqn}): put its parameters '
            f'under "{node_name}:" or "/**:", then "ros__parameters:"')


def load_params_file(path, node_name=NODE_NAME):
    """
    Read a ROS 2 params file the way the node would see it.

    Every section whose key applies to ``/<node_name>`` (``/**``, ``<node_name>``,
    ``/<node_name>``, wildcards) applies, later ones over earlier ones, as in rcl;
    nested keys become dotted names.

    :param path: a YAML file with ``<node>: ros__parameters: ...``
    :return: parameter name -> value
    :raises ValueError: when the file is unreadable, one rcl would refuse, or one
        with no section for the node
    """
    sections = read_params_file(path)
    fqn = '/' + node_name
    values, found = {}, False
    for key, flat in sections:
        if applies(key, fqn):
            values.update(flat)
            found = True
    if not found:
        raise ValueError(no_section_message([path], [key for key, _ in sections], node_name))
    return values


def unknown_parameters(names, declared):
    """
    Return one warning per name that is not declared, naming the closest declared one.

    :param names: parameter names given to the node (overrides, a params file)
    :param declared: the node's declared parameter names
    """
    declared = sorted(declared)
    warnings = []
    for name in sorted(names):
        if name in declared:
            continue
        close = difflib.get_close_matches(name, declared, n=1, cutoff=0.6)
        hint = f'did you mean {close[0]}?' if close else f'{NODE_NAME} has no such parameter'
        warnings.append(f'unknown parameter {name} is ignored: {hint}')
    return warnings


def _warn_on_stderr(text):
    print(f'warning: {text}', file=sys.stderr)


def config_from_file(path, node_name=NODE_NAME, warn=_warn_on_stderr):
    """
    Return the validated :class:`Config` of a params file.

    :param warn: called with each warning (unknown parameters); default: stderr
    """
    values = load_params_file(path, node_name)
    # The node declares its QoS override parameters itself; they do not concern the tools.
    given = [name for name in values if not name.startswith(QOS_OVERRIDES)]
    for text in unknown_parameters(given, list(PARAMETERS) + list(ROS_NODE_PARAMETERS)):
        warn(text)
    return build_config(values)


@dataclass
class RosArguments:
    """What the ``--ros-args`` of a command line say about parameters and the node's name."""

    params_files: list
    parameters: list     # (name, value as YAML text) of each -p name:=value
    node_name: str = None
    namespace: str = None


def ros_arguments(argv):
    """
    Return the :class:`RosArguments` of a command line, as rcl will read it.

    Only ``--params-file``, ``-p``/``--param`` and the ``__node``/``__ns``
    remappings matter here; everything else is left to rcl.
    """
    found = RosArguments([], [])
    inside, words = False, iter(argv or ())
    for word in words:
        if word == '--ros-args':
            inside = True
        elif word == '--':
            inside = False
        elif inside and word == '--params-file':
            found.params_files.append(next(words, ''))
        elif inside and word in ('-p', '--param'):
            name, _, value = next(words, '').partition(':=')
            found.parameters.append((name.rpartition(':')[2], value))
        elif inside and word in ('-r', '--remap'):
            rule = next(words, '')
            source, _, target = rule.partition(':=')
            source = source.rpartition(':')[2] if source.count(':') else source
            if source == '__node' or source == '__name':
                found.node_name = target
            elif source == '__ns':
                found.namespace = target
    return found


def check_arguments(arguments):
    """
    Check the params files and ``-p`` values of a command line as rcl would.

    :param arguments: :class:`RosArguments`
    :return: the sections of each params file, (path, [(node key, values)])
    :raises ValueError: one line, for what rcl would refuse with a traceback
    """
    files = [(path, read_params_file(path)) for path in arguments.params_files]
    for name, text in arguments.parameters:
        try:
            value = yaml.load(text, Loader=_Loader)
        except yaml.YAMLError:
            continue   # rcl takes it as a string
        check_value(name, value)
    return files

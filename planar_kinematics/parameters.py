"""
The node's parameters: their table, validation into a :class:`Config`, params files.

Pure Python (no rclpy), so the node, the bag tool and the plot tool read a
params file the same way.  Every check raises ``ValueError`` whose message
starts with the parameter's name.
"""

from collections.abc import Sequence
from dataclasses import dataclass
import math
import re

from planar_kinematics import urdf
from planar_kinematics.body_frame import BodyFrame
from planar_kinematics.chain import Chain, POINTS
from planar_kinematics.world import REPRESENTATIONS
import yaml

NODE_NAME = 'planar_kinematics'
INPUT_FRAMES = ('base', 'body')
# One token, or tokens joined by '/' (xacro-prefixed names like snake/link_1).
TOPIC_TOKEN = re.compile(r'^[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*$')
DESCRIPTIONS = ('parameters', 'urdf')

# name -> (default, description).  A default of None marks a parameter that is
# required or whose default is derived from others (the description says which).
PARAMETERS = {
    'chain.link_names': (None, 'string[], required: links 1..N, tail to head; used in topic '
                               'names and frame ids'),
    'chain.link_lengths': (None, 'double[], required: link lengths in metres, each > 0'),
    'chain.link_masses': (None, 'double[], kg, each > 0, used by com_mean; default: the '
                                'lengths (uniform density)'),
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
    'body_frame.type': ('com_mean', 'string: link, centered or com_mean'),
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
    'joint_states.estimate_velocity': (True, 'bool: when a JointState has no velocity array, '
                                             'estimate r_dot by finite differences of '
                                             'consecutive stamped positions'),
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
    odometry_enabled: bool = False
    world_frame: str = 'odom'
    publish_link_poses: bool = False
    publish_markers: bool = False
    representation: str = 'body'
    publish_jacobians: bool = False
    publish_aggregate: bool = False
    # -1.0 where a URDF joint turns about -z (or slides along -x): alpha = -q.
    joint_signs: tuple = ()
    twist_covariance: bool = False
    velocity_variance: tuple = ()
    pose_covariance_diagonal: tuple = (0.0,) * 6

    def link_topics(self):
        """
        Return (point, link index, frame name) for every published link frame.

        The medial frame is named after its link; the others ``<link>_proximal``
        and ``<link>_distal``.
        """
        return [(point, i, name if point == 'medial' else f'{name}_{point}')
                for point in self.publish_frames
                for i, name in enumerate(self.chain.link_names)]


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
    if value is None or (not required and is_list and len(value) == 0):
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
    return [float(v) for v in value]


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
    if not math.isfinite(value):
        raise ValueError(f'{name} = {value}: must be finite')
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
    else:
        description = {
            'link_names': _string_list(values, 'chain.link_names', required=True),
            'link_lengths': _number_list(values, 'chain.link_lengths', required=True),
            'joint_names': _string_list(values, 'chain.joint_names', required=True) or [],
            'joint_types': _string_list(values, 'chain.joint_types'),
            'link_masses': _number_list(values, 'chain.link_masses')}
    chain = Chain.from_description(
        **description,
        base=_string(values, 'chain.base'),
        base_link=_string(values, 'chain.base_link'),
        base_pose=_number_list(values, 'chain.base_pose', required=True))
    _topic_tokens('robot_description link names' if from_urdf else 'chain.link_names',
                  chain.link_names)
    body_frame = BodyFrame.from_description(
        chain,
        kind=_string(values, 'body_frame.type'),
        link=_string(values, 'body_frame.link'),
        point=_string(values, 'body_frame.point'),
        offset=_number_list(values, 'body_frame.offset', required=True))
    body_frame_name = _string(values, 'body_frame.name')
    if not body_frame_name.strip():
        raise ValueError('body_frame.name is empty: it is the frame id of the body frame')
    timeout = _number(values, 'twist.timeout')
    if timeout <= 0.0:
        raise ValueError(f'twist.timeout = {timeout}: must be positive (seconds)')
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
    variance, pose_diagonal = _covariance_options(values, chain)
    return Config(
        chain=chain,
        body_frame=body_frame,
        body_frame_name=body_frame_name,
        input_frame=_choice(values, 'twist.input_frame', INPUT_FRAMES),
        twist_timeout=timeout,
        assume_zero=_bool(values, 'twist.assume_zero'),
        estimate_velocity=_bool(values, 'joint_states.estimate_velocity'),
        publish_frames=tuple(frames),
        frame_prefix=prefix,
        odometry_enabled=odometry_enabled,
        world_frame=world_frame,
        publish_link_poses=_bool(values, 'publish.link_poses'),
        publish_markers=_bool(values, 'publish.markers'),
        representation=_choice(values, 'publish.representation', REPRESENTATIONS),
        publish_jacobians=publish_jacobians,
        publish_aggregate=_bool(values, 'publish.aggregate'),
        joint_signs=joint_signs if -1.0 in joint_signs else (),
        twist_covariance=_bool(values, 'twist.covariance'),
        velocity_variance=variance,
        pose_covariance_diagonal=pose_diagonal)


def _flatten(tree, prefix=''):
    flat = {}
    for key, value in tree.items():
        name = f'{prefix}{key}'
        if isinstance(value, dict):
            flat.update(_flatten(value, name + '.'))
        else:
            flat[name] = value
    return flat


def load_params_file(path, node_name=NODE_NAME):
    """
    Read a ROS 2 params file the way the node would see it.

    Sections ``/**``, ``<node_name>`` and ``/<node_name>`` apply, in that order;
    nested keys become dotted names.

    :param path: a YAML file with ``<node>: ros__parameters: ...``
    :return: parameter name -> value
    :raises ValueError: when the file is unreadable or has no section for the node
    """
    try:
        with open(path, encoding='utf-8') as stream:
            document = yaml.safe_load(stream)
    except (OSError, yaml.YAMLError) as error:
        raise ValueError(f'{path}: cannot read params file: {error}') from None
    if not isinstance(document, dict):
        raise ValueError(f'{path}: not a ROS 2 params file (expected a mapping)')
    values, found = {}, False
    for key in ('/**', node_name, '/' + node_name):
        section = document.get(key)
        if isinstance(section, dict) and isinstance(section.get('ros__parameters'), dict):
            values.update(_flatten(section['ros__parameters']))
            found = True
    if not found:
        raise ValueError(f'{path}: no "/**" or "{node_name}" section with ros__parameters')
    return values


def config_from_file(path, node_name=NODE_NAME):
    """Return the validated :class:`Config` of a params file."""
    return build_config(load_params_file(path, node_name))

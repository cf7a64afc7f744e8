"""
The node's parameters: their table, validation into a :class:`Config`, params files.

Pure Python (no rclpy), so the node, the bag tool and the plot tool read a
params file the same way.  Every check raises ``ValueError`` whose message
starts with the parameter's name.
"""

from dataclasses import dataclass
import math

from planar_kinematics.body_frame import BodyFrame
from planar_kinematics.chain import Chain, POINTS
import yaml

NODE_NAME = 'planar_kinematics'
INPUT_FRAMES = ('base', 'body')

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


def _string_list(values, name, required=False):
    value = values.get(name)
    if value is None or (not required and len(value) == 0):
        if required:
            raise ValueError(f'{name} is required ({PARAMETERS[name][1]})')
        return None
    if isinstance(value, str) or not all(isinstance(v, str) for v in value):
        raise ValueError(f'{name} = {value!r}: expected a list of strings')
    return list(value)


def _number_list(values, name, required=False):
    value = values.get(name)
    if value is None:
        if required:
            raise ValueError(f'{name} is required ({PARAMETERS[name][1]})')
        return None
    if isinstance(value, (str, bytes)) or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        raise ValueError(f'{name} = {value!r}: expected a list of numbers')
    return [float(v) for v in value]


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


def build_config(values):
    """
    Validate parameter values and build the chain, body frame and node options.

    :param values: parameter name -> value; missing names take their defaults
    :return: :class:`Config`
    :raises ValueError: whose message names the parameter and the problem
    """
    values = {**{name: default for name, (default, _) in PARAMETERS.items()}, **values}
    chain = Chain.from_description(
        link_names=_string_list(values, 'chain.link_names', required=True),
        link_lengths=_number_list(values, 'chain.link_lengths', required=True),
        joint_names=_string_list(values, 'chain.joint_names', required=True) or [],
        joint_types=_string_list(values, 'chain.joint_types'),
        link_masses=_number_list(values, 'chain.link_masses'),
        base=_string(values, 'chain.base'),
        base_link=_string(values, 'chain.base_link'),
        base_pose=_number_list(values, 'chain.base_pose', required=True))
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
    return Config(
        chain=chain,
        body_frame=body_frame,
        body_frame_name=body_frame_name,
        input_frame=_choice(values, 'twist.input_frame', INPUT_FRAMES),
        twist_timeout=timeout,
        assume_zero=_bool(values, 'twist.assume_zero'),
        estimate_velocity=_bool(values, 'joint_states.estimate_velocity'),
        publish_frames=tuple(frames),
        frame_prefix=_string(values, 'frame_prefix'))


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

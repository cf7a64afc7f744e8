"""
The parameters of both nodes, declared once: name, ROS type, default, validation, meaning.

One :class:`ParameterSpec` per parameter, in the spirit of generate_parameter_library:
from it come the node's and the gait driver's declarations and descriptors
(``ros/node.py``, ``ros/gait_driver.py``), the typed and validated value of
every parameter (:meth:`ParameterSpec.read`, used by
:func:`~planar_kinematics.pipeline.config.parameters.build_config` and
:mod:`~planar_kinematics.pipeline.config.driver_config`), the defaults of params files and
``--ros-args``, and the tables of docs/parameters.md (docs/generate_parameters.py).
Pure Python, no rclpy.  A type is ``bool``, ``integer``, ``double``, ``string``,
``double[]`` or ``string[]``; ``double[3]`` is a ``double[]`` of exactly three
values.  Validators by name, as generate_parameter_library's: ``gt``, ``ge``, ``le``
(of the value, or of each element of a list), ``choices`` (one of), the size of
``double[K]``, ``required``, ``or_list`` (a double, or a double[] of one per link or joint).
"""

from collections.abc import Sequence
from dataclasses import dataclass, replace
import math
import operator
import re

from planar_kinematics.core.body_frame import KINDS, MIN_PERTURBATION, STARTS
from planar_kinematics.core.bounds import MAX_MAGNITUDE
from planar_kinematics.core.chain import BASES, JOINT_TYPES, POINTS
from planar_kinematics.core.rate_estimators import DEFAULT as DEFAULT_ESTIMATOR, ESTIMATORS
from planar_kinematics.core.world import REPRESENTATIONS
from planar_kinematics.locomotion.connection import MODELS
from planar_kinematics.locomotion.table import INTERPOLATIONS, SYMMETRIES
from planar_kinematics.pipeline.errors import ConfigError

NODE_NAME = 'planar_kinematics'
GAIT_DRIVER_NAME = 'gait_driver'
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
INPUT_FRAMES = ('base', 'body')
DESCRIPTIONS = ('parameters', 'urdf')
_BOUNDS = (('gt', '>'), ('ge', '>='), ('le', '<='))


@dataclass(frozen=True)
class ParameterSpec:
    """
    One parameter: its type, default, validation and meaning.

    :param type: one of :data:`TYPES`, or ``double[K]`` for exactly K values
    :param default: the default value; None for a parameter that is required
        or whose default is derived from others (the description says which):
        the node declares those with an empty value of their type
    :param description: what it means, units first
    :param choices: the values a string (or each string of a list) may take
    :param gt: a number (each number of a list) must be greater than this
    :param ge: ... at least this
    :param le: ... at most this
    :param required: an empty value is refused
    :param or_list: a double may also be a double[] (one value per link, or per joint)
    :param distinct: the strings of a list are non-empty and none repeats
    """

    type: str  # noqa: A003 (the schema field the issue names)
    default: object
    description: str
    choices: tuple = ()
    gt: float = None
    ge: float = None
    le: float = None
    required: bool = False
    or_list: bool = False
    distinct: bool = False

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
    def type_text(self):
        """Return the type as the documentation states it (``double or double[]`` per link)."""
        return self.type + (' or double[]' if self.or_list else '')

    @property
    def constraints(self):
        """Return the validation in words (``> 0``, ``one of: a, b``, ``required``), or ''."""
        words = [self._bounds_text()] if (self.gt, self.ge, self.le) != (None,) * 3 else []
        if self.choices:
            words.append('one of: ' + ', '.join(self.choices))
        if self.distinct:
            words.append('distinct, non-empty')
        if self.required:
            words.append('required')
        return ', '.join(words)

    @property
    def text(self):
        """Return the text of the parameter's ROS descriptor: type, then description."""
        required = 'required: ' if self.required else ''
        return f'{self.type_text}: {required}{self.description}'

    def read(self, name, value):
        """
        Return a value of this parameter checked and typed, or None for an empty list.

        :param name: the parameter's name, which every error names
        :return: bool, int, float or str; a tuple for a list (for a ``or_list``
            double: a float or a tuple)
        :raises ConfigError: one line naming the parameter and the problem
        """
        if self.or_list and _is_list(value):
            return tuple(self._checked(f'{name}[{k}]', _number(f'{name}[{k}]', v))
                         for k, v in enumerate(value))
        if self.kind.endswith('[]'):
            return self._read_list(name, value)
        return self._checked(name, _SCALARS[self.kind](name, value))

    def _read_list(self, name, value):
        if self.size is None and (value is None or (_is_list(value) and len(value) == 0)):
            if self.required:
                raise ConfigError(f'{name} is required ({self.description})')
            return None
        if not _is_list(value):
            raise ConfigError(f'{name} = {value!r}: expected a list')
        if self.kind == 'string[]':
            if not all(isinstance(v, str) for v in value):
                raise ConfigError(f'{name} = {list(value)!r}: expected a list of strings')
        elif not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
            raise ConfigError(f'{name} = {list(value)!r}: expected a list of numbers')
        if self.size is not None and len(value) != self.size:
            raise ConfigError(f'{name} has {len(value)} values, expected {self.size}')
        if self.kind == 'double[]':
            value = [_number(f'{name}[{k}]', v) for k, v in enumerate(value)]
        if self.distinct:
            _distinct(name, value)
        return tuple(self._checked(f'{name}[{k}]', v) for k, v in enumerate(value))

    def _checked(self, name, value):
        if self.choices and value not in self.choices:
            raise ConfigError(f'{name} = {value!r}: must be one of {", ".join(self.choices)}')
        if any(bound is not None and not holds(value, bound)
               for bound, holds in ((self.gt, operator.gt), (self.ge, operator.ge),
                                    (self.le, operator.le))):
            raise ConfigError(f'{name} = {value}: must be {self._bounds_text(words=True)}')
        return value

    def _bounds_text(self, words=False):
        if self.gt is not None and self.le is not None:
            return f'in ({self.gt:g}, {self.le:g}]'
        bounds = [f'{symbol} {getattr(self, key):g}' for key, symbol in _BOUNDS
                  if getattr(self, key) is not None]
        if not words:
            return ', '.join(bounds)
        text = 'positive' if bounds == ['> 0'] else ' and '.join(bounds)
        return f'an integer {text}' if self.kind == 'integer' else text


def _is_list(value):
    # rclpy gives arrays as list or array.array (over the parameter services).
    return isinstance(value, Sequence) and not isinstance(value, (str, bytes))


def _bool(name, value):
    if not isinstance(value, bool):
        raise ConfigError(f'{name} = {value!r}: expected true or false')
    return value


def _integer(name, value):
    if isinstance(value, bool) or not isinstance(value, int):
        raise ConfigError(f'{name} = {value!r}: expected an integer')
    return value


def _number(name, value):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f'{name} = {value!r}: expected a number')
    # As for inputs: a finite but huge value (1e308) only overflows later, in every update.
    if not math.isfinite(value):
        raise ConfigError(f'{name} = {value}: must be finite')
    if abs(value) > MAX_MAGNITUDE:
        raise ConfigError(f'{name} = {value:g}: beyond +-{MAX_MAGNITUDE:g}, no chain has such '
                          'a value (products of it overflow)')
    return float(value)


def _string(name, value):
    if not isinstance(value, str):
        raise ConfigError(f'{name} = {value!r}: expected a string')
    return value


def _distinct(name, value):
    for k, item in enumerate(value):
        if not item.strip():
            raise ConfigError(f'{name}[{k}] is empty')
        if list(value).index(item) != k:
            raise ConfigError(f'{name}[{k}] = {item!r} is a duplicate')


_SCALARS = {'bool': _bool, 'integer': _integer, 'double': _number, 'string': _string}


def with_defaults(declaration, values):
    """Return parameter name -> value with every name of ``declaration`` missing at its default."""
    return {**{name: spec.default for name, spec in declaration.items()}, **values}


def read_all(declaration, values):
    """
    Return every parameter of ``declaration`` read (:meth:`ParameterSpec.read`) from ``values``.

    :param values: parameter name -> value; missing names take their defaults
    :raises ConfigError: naming the first parameter that is not valid, in declaration order
    """
    values = with_defaults(declaration, values)
    return {name: spec.read(name, values[name]) for name, spec in declaration.items()}


PARAMETERS = {
    'chain.link_names': ParameterSpec(
        'string[]', None,
        'links 1..N, tail to head; used in topic names and frame ids',
        required=True),
    'chain.link_lengths': ParameterSpec(
        'double[]', None,
        'link lengths in metres, each > 0; with chain.joint_origins either N values '
        '(each but the last equal to hypot(x, y) of the origin of the joint after it, within '
        '1e-9) or the length of the last link alone',
        required=True),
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
        'N-1 (mobile) or N (fixed) joint names as they appear in '
        'sensor_msgs/JointState',
        required=True),
    'chain.joint_types': ParameterSpec(
        'string[]', None,
        'revolute or prismatic, one per joint; default: all revolute',
        choices=JOINT_TYPES),
    'chain.joint_origins': ParameterSpec(
        'double[]', None,
        'x m, y m, theta rad per joint between links, 3 (N - 1) values: the pose of the joint '
        'joining link i to link i + 1 in the proximal frame of link i (the frame of the joint '
        'before it); a link runs from joint to joint, its medial and distal frames on that '
        'segment with x along it; empty: each at (l_i, 0, 0), every joint on the x axis of '
        'the link before it'),
    'chain.base': ParameterSpec(
        'string', 'mobile',
        'mobile (free-floating, needs body_twist) or fixed (joint 1 at chain.base_pose)',
        choices=BASES),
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
        'to 4 links)',
        choices=(*KINDS, MIN_PERTURBATION)),
    'body_frame.link': ParameterSpec(
        'string', '',
        'the link for body_frame.type link'),
    'body_frame.point': ParameterSpec(
        'string', 'medial',
        'proximal, medial or distal, for body_frame.type link',
        choices=POINTS),
    'body_frame.offset': ParameterSpec(
        'double[3]', [0.0, 0.0, 0.0],
        'constant SE(2) offset (x m, y m, theta rad) composed on the right'),
    'body_frame.name': ParameterSpec(
        'string', 'body',
        'frame id of the body frame beta'),
    'twist.input_frame': ParameterSpec(
        'string', 'base',
        'base (body_twist is the base link medial frame velocity) or body (it is the velocity '
        'of beta)',
        choices=INPUT_FRAMES),
    'twist.timeout': ParameterSpec(
        'double', 0.5,
        's: a body_twist older than this is stale',
        gt=0.0),
    'twist.assume_zero': ParameterSpec(
        'bool', False,
        'with no fresh body_twist use xi = 0 instead of skipping the update'),
    'twist.source': ParameterSpec(
        'string', 'topic',
        'topic (xi from body_twist) or connection (no body_twist: xi_b = -A(r) r_dot, the local'
        ' connection of a drag-dominated swimmer, physics.*; needs chain.base mobile)',
        choices=TWIST_SOURCES),
    'physics.model': ParameterSpec(
        'string', 'viscous',
        'viscous (resistive force theory: link i feels -c diag(L, k L, k L^3/12) xi_i at its '
        'midpoint; no inertia), floating (zero total momentum in vacuum; chain.link_masses, '
        'chain.link_inertias), perfect_fluid (zero momentum in an ideal fluid: each link an '
        'ellipse with its added mass; physics.fluid_density, physics.link_aspect_ratio) or '
        'wheeled (physics.wheels: three links on passive wheels that cannot slip sideways) or '
        'table (A(r) measured: physics.connection_table)',
        choices=MODELS),
    'physics.connection_table': ParameterSpec(
        'string', '',
        'physics.model table: path of the connection table, a .npz (r1..rn, A, frame; '
        'optional samples, residual, metric) or a GeometricSystemPlotter .mat (alpha1, alpha2, '
        'Ax1..Atheta2); relative: to the working directory, else to the installed config '
        'directory'),
    'physics.table_length_scale': ParameterSpec(
        'double', 1.0,
        'factor on the x and y rows of a .mat table (sysplotter divides by its body '
        'length: 1/3 for three unit links)',
        gt=0.0),
    'physics.table_symmetry': ParameterSpec(
        'string', 'none',
        'none, three_link or even_odd: average a two-joint table over the four reflected and '
        "rotated copies of its field, as sysplotter's four_way_symmetry (None, 3link, EvenOdd)",
        choices=SYMMETRIES),
    'physics.table_interpolation': ParameterSpec(
        'string', 'linear',
        "linear (multilinear, as sysplotter's interpn) or cubic (not-a-knot tensor spline) "
        'between the grid points of physics.connection_table',
        choices=INTERPOLATIONS),
    'physics.fluid_density': ParameterSpec(
        'double', 1.0,
        'kg/m^2: planar density of the ideal fluid, physics.model perfect_fluid',
        gt=0.0),
    'physics.link_aspect_ratio': ParameterSpec(
        'double', 0.1,
        "b/a, one value for all links or a double[] with one per link: each link's "
        'ellipse (semi-axes a = L/2 along it, b across), physics.model perfect_fluid',
        gt=0.0, le=1.0, or_list=True),
    'physics.wheels': ParameterSpec(
        'string[]', None,
        'physics.model wheeled: exactly three links of chain.link_names that ride on a passive '
        'wheel pair at their medial point (no lateral velocity there); empty: none'),
    'physics.drag_coefficient': ParameterSpec(
        'double', 1.0,
        'c, one value for all links or a double[] with one per link: longitudinal drag per '
        'unit length, N s/m^2 (scales power only, not the motion)',
        gt=0.0, or_list=True),
    'physics.drag_ratio': ParameterSpec(
        'double', 2.0,
        'k, one value for all links or a double[] with one per link: lateral over '
        'longitudinal drag (2: slender body in a viscous fluid; large: links that cannot slip '
        'sideways, a wheeled snake)',
        gt=0.0, or_list=True),
    'joint_states.estimate_velocity': ParameterSpec(
        'bool', True,
        'when a JointState has no velocity array, or a NaN velocity for a joint (ros2_control: '
        'no velocity state interface), estimate that r_dot from the stamped positions with '
        'joint_states.velocity_estimator; false: take it as zero'),
    'joint_states.velocity_estimator': ParameterSpec(
        'string', DEFAULT_ESTIMATOR,
        'adaptive_kalman (a Kalman filter of position, rate and acceleration per joint that '
        'tunes its bandwidth and noise to the motion; causal, no lag of half a step) or '
        'finite_difference (backward difference of the last two stamped positions): how '
        'joint_states.estimate_velocity estimates a rate; the estimated rates carry their '
        'variance into twist.covariance',
        choices=ESTIMATORS),
    'joint_states.timeout': ParameterSpec(
        'double', 0.5,
        's: a chain joint whose last JointState is older than this (header stamps, against'
        ' the newest JointState) is stale: the update is not published, or see '
        'joint_states.hold_stale',
        gt=0.0),
    'joint_states.hold_stale': ParameterSpec(
        'bool', False,
        'use a stale joint with its last position and zero rate instead of not publishing'),
    'publish.frames': ParameterSpec(
        'string[]', ['medial'],
        'which of proximal, medial, distal get a link_twists topic per link (with '
        'chain.description urdf: proximal is the URDF link frame, link_twists/<link>, its '
        '6-D twist; medial and distal are <link>_medial, <link>_distal)',
        choices=POINTS, distinct=True),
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
        'odometry, else in beta',
        choices=REPRESENTATIONS),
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
        'com_mean or centered: the frame body_frame.type min_perturbation starts from',
        choices=STARTS),
    'body_frame.min_perturbation.range': ParameterSpec(
        'double', 1.0,
        'rad (m for a prismatic joint): the min_perturbation grid spans +-range in every '
        'shape variable; shapes outside are refused',
        gt=0.0),
    'body_frame.min_perturbation.points': ParameterSpec(
        'integer', 31,
        'min_perturbation grid nodes per axis (points^n nodes; 31 x 31 for three links '
        'takes well under a second, cached)',
        ge=3),
    'diagnostics.enabled': ParameterSpec(
        'bool', True,
        'publish /diagnostics (diagnostic_msgs/DiagnosticArray) every diagnostics.period: input '
        'rates, messages published, dropped by kind, stale inputs, last output, compute time; '
        'level OK, WARN or ERROR'),
    'diagnostics.period': ParameterSpec(
        'double', 1.0,
        's (steady clock) between two /diagnostics reports (diagnostic_updater: '
        'diagnostic_updater.period); at least 0.01 s, so that no parameter change can keep '
        'the node busy reporting; at most a day (rclpy holds a timer period in int64 ns)',
        ge=0.01, le=86400.0),
    'chain.description': ParameterSpec(
        'string', 'parameters',
        'parameters (chain.link_names ... chain.joint_types) or urdf (the chain from the URDF: '
        'the robot_description parameter when set, else the robot_description topic)',
        choices=DESCRIPTIONS),
    'robot_description': ParameterSpec(
        'string', '',
        'the URDF (xacro expanded), read with chain.description urdf; empty: from the '
        'robot_description topic (std_msgs/String, transient local)'),
    'chain.end_link_length': ParameterSpec(
        'double', 0.0,
        'm: chain.description urdf: the length of the last link (no joint after it); 0: '
        'the farthest x of its box, cylinder or sphere geometry',
        ge=0.0),
    'twist.covariance': ParameterSpec(
        'bool', False,
        'body_twist is geometry_msgs/TwistWithCovarianceStamped and link_twists_cov/<frame>, '
        'body_frame/twist_cov (TwistWithCovarianceStamped) and the odometry twist carry its '
        'covariance propagated through the kinematics; with twist.source connection only for '
        "physics.model table with a residual (the table's uncertainty and the joint rates')"),
    'joint_states.velocity_variance': ParameterSpec(
        'double[]', [0.0],
        '(rad/s)^2 or (m/s)^2: variance of each joint rate, one value for all joints or '
        'one per chain joint; used by twist.covariance',
        ge=0.0),
    'odometry.pose_covariance_diagonal': ParameterSpec(
        'double[6]', [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        'diagonal (x, y, z, roll, pitch, yaw) of the odom pose covariance, as '
        'diff_drive_controller',
        ge=0.0),
}

# The values that turn on every output of a mobile chain under the default physics.model
# viscous (its power; kinetic_energy is the inertial models'), with covariances: the most
# work per message, as the tests and benchmarks/pipeline_cost.py run it.  A new output's
# switch belongs here too (test/pipeline/config/test_schema.py holds every publish.* bool).
EVERY_OUTPUT = {
    'publish.frames': ['proximal', 'medial', 'distal'],
    'odometry.enabled': True,
    'publish.link_poses': True,
    'publish.markers': True,
    'publish.jacobians': True,
    'publish.aggregate': True,
    'tf.enabled': True,
    'twist.covariance': True,
    'joint_states.velocity_variance': [0.01],
    'publish.connection': True,
    'publish.power': True,
}


def _kinematics_nodes(name, description, **changes):
    """Return the kinematics node's parameter ``name`` as the gait driver declares it."""
    return replace(PARAMETERS[name], description=description, required=False, **changes)


# The gait driver's parameters.  chain.joint_names, chain.base and twist.source are
# the kinematics node's (their type, default and choices), read from the same params
# file when given.
GAIT_DRIVER_PARAMETERS = {
    'amplitude': ParameterSpec(
        'double', 0.8, 'rad (or m for a prismatic joint): A in A sin(omega t + k phi)'),
    'frequency': ParameterSpec('double', 0.5, 'Hz: f = omega / (2 pi)', gt=0.0),
    'phase': ParameterSpec(
        'double', math.pi / 2, 'rad: phi, the phase lag from one joint to the next'),
    'offset': ParameterSpec(
        'double', [0.0], 'rad (or m): c_k in c_k + A sin(omega t + k phi), one value for '
        'every joint or one per joint', or_list=True),
    'rate': ParameterSpec(
        'double', 50.0, 'Hz: how often joint_states is published', gt=0.0, le=1000.0),
    'cycles': ParameterSpec(
        'double', 0.0, 'stop after this many gait cycles; 0: run until stopped', ge=0.0),
    'duration': ParameterSpec(
        'double', 0.0, 's: stop after this time; 0: run until stopped (set cycles or '
        'duration, not both)', ge=0.0),
    'joint_names': ParameterSpec(
        'string[]', None, 'joints to drive, in order k = 0, 1, ...; default: '
        'chain.joint_names of the same params file', distinct=True),
    'body_twist': ParameterSpec(
        'double[3]', [0.2, 0.0, 0.0], 'constant (v_x m/s, v_y m/s, omega rad/s) published '
        'on body_twist for a mobile chain'),
    'wait_for_subscribers': ParameterSpec(
        'integer', 0, 'start the gait clock only once this many nodes subscribe to '
        'joint_states (a node with two subscriptions counts once)', ge=0),
    'twist.source': _kinematics_nodes(
        'twist.source', "the kinematics node's twist.source (from its params file): "
        'body_twist is published only with topic'),
    'chain.joint_names': _kinematics_nodes(
        'chain.joint_names', "the kinematics node's joint names (from its params file), the "
        'default of joint_names', distinct=True),
    'chain.base': _kinematics_nodes(
        'chain.base', 'body_twist is published only for a mobile chain'),
}


def parameter_type(name):
    """Return the ROS type of a parameter: bool, integer, double, string, double[] or string[]."""
    return PARAMETERS[name].kind

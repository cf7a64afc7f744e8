"""
The node's parameters validated into a :class:`Config`: :func:`build_config`.

Pure Python (no rclpy).  The schema (names, types, defaults, descriptions) is
:mod:`planar_kinematics.pipeline.schema`, params files are read by
:mod:`~planar_kinematics.pipeline.params_file` and ``--ros-args`` by
:mod:`~planar_kinematics.pipeline.ros_args`.  Every check raises a
:class:`~planar_kinematics.pipeline.errors.ConfigError` (a ``ValueError``) whose
message starts with the parameter's name (or the file's path).
"""

from collections.abc import Sequence
from dataclasses import dataclass, replace
import math
from pathlib import Path
import re
import sys

import numpy as np

from planar_kinematics.core import se2
from planar_kinematics.core.body_frame import BodyFrame, MIN_PERTURBATION
from planar_kinematics.core.bounds import MAX_MAGNITUDE
from planar_kinematics.core.chain import Chain, POINTS
from planar_kinematics.core.rate_estimators import DEFAULT as DEFAULT_ESTIMATOR, ESTIMATORS
from planar_kinematics.core.world import BODY, REPRESENTATIONS
from planar_kinematics.locomotion import min_perturbation
from planar_kinematics.locomotion.connection import Drag, MODELS, physics_of, VISCOUS
from planar_kinematics.pipeline import urdf
from planar_kinematics.pipeline.errors import ConfigError, DescriptionError, refused_as_config
from planar_kinematics.pipeline.params_file import load_params_file, unknown_parameters
# The schema's names, for the importers of this module.
from planar_kinematics.pipeline.schema import (CONNECTION, NODE_NAME, parameter_type,  # noqa: F401
                                               PARAMETERS, QOS_OVERRIDES, ROS_NODE_PARAMETERS,
                                               TF_ALL, TF_NONE, TOPIC, TWIST_SOURCES)

INPUT_FRAMES = ('base', 'body')
# One token, or tokens joined by '/' (xacro-prefixed names like snake/link_1).
TOPIC_TOKEN = re.compile(r'^[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*$')
DESCRIPTIONS = ('parameters', 'urdf')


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
    # chain.description urdf: each chain link's URDF frame is its 'proximal' point.
    from_urdf: bool = False
    urdf: object = None           # chain.description urdf: the urdf.UrdfChain
    notices: tuple = ()           # INFO lines to say once when the config is applied
    joint_limits: tuple = ()      # chain.description urdf: (lower, upper) or None per joint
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
    velocity_estimator: str = DEFAULT_ESTIMATOR   # a kind of core.rate_estimators

    def link_topics(self):
        """
        Return (point, link index, frame name) for every published link frame.

        From parameters the medial frame is named after its link, the others
        ``<link>_proximal`` and ``<link>_distal``.  With chain.description urdf the
        proximal point is the URDF link's own frame, under its name, and the
        chain's own frames are ``<link>_medial`` and ``<link>_distal`` (not the
        last link's while its length is unknown).
        """
        if self.urdf is not None:
            last = self.chain.N - 1
            return [(point, i, name) for point in self.publish_frames
                    for i, name in enumerate(urdf.frame_names(self.urdf, point))
                    if point == 'proximal' or i != last or self.urdf.end_length_known]
        return [(point, i, name if point == 'medial' else f'{name}_{point}')
                for point in self.publish_frames
                for i, name in enumerate(self.chain.link_names)]

    def _checked_tf(self):
        # TF needs one tree: no broadcast child may carry beta's or the world's frame id.
        beta = self.frame_prefix + self.body_frame_name
        for _, _, frame in self.tf_links_frames():
            if self.frame_prefix + frame == beta:
                raise ConfigError(f'tf.enabled = true: link frame {frame!r} has the frame id of '
                                  f'beta ({beta!r}); rename the link or body_frame.name')
            if self.odometry_enabled and self.frame_prefix + frame == self.world_frame:
                raise ConfigError(f'tf.enabled = true: link frame {frame!r} has the frame id of '
                                  f'odometry.world_frame ({self.world_frame!r})')
        return self

    def tf_ground(self):
        """
        Return the URDF root's frame when /tf carries the URDF root -> beta, else None.

        With chain.description urdf, a fixed chain and ``tf.links`` naming the URDF
        root (the ground), beta hangs under robot_state_publisher's root; the
        chain's own frames hang under beta as ``tf.links`` all would put them.
        """
        if (not self.tf_enabled or self.urdf is None or self.chain.mobile
                or self.tf_links != self.urdf.root_frame.name):
            return None
        return self.urdf.root_frame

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
            # robot_state_publisher owns the URDF's frames: only the chain's own ones here.
            return [topic for topic in self.link_topics()
                    if self.urdf is None or topic[0] != 'proximal']
        if self.tf_ground() is not None:   # under beta: the chain's own frames
            return [topic for topic in self.link_topics() if topic[0] != 'proximal']
        return [('proximal' if self.from_urdf else 'medial',
                 self.chain.link_names.index(self.tf_links), self.tf_links)]


def _string(values, name):
    value = values.get(name)
    if not isinstance(value, str):
        raise ConfigError(f'{name} = {value!r}: expected a string')
    return value


def _choice(values, name, allowed):
    value = _string(values, name)
    if value not in allowed:
        raise ConfigError(f'{name} = {value!r}: must be one of {", ".join(allowed)}')
    return value


def _list(values, name, required):
    # rclpy gives arrays as list or array.array (over the parameter services).
    value = values.get(name)
    is_list = isinstance(value, Sequence) and not isinstance(value, (str, bytes))
    if value is None or (is_list and len(value) == 0):
        if required:
            raise ConfigError(f'{name} is required ({PARAMETERS[name].description})')
        return None
    if not is_list:
        raise ConfigError(f'{name} = {value!r}: expected a list')
    return list(value)


def _string_list(values, name, required=False):
    value = _list(values, name, required)
    if value is not None and not all(isinstance(v, str) for v in value):
        raise ConfigError(f'{name} = {value!r}: expected a list of strings')
    return None if value is None else list(value)


def _number_list(values, name, required=False):
    value = _list(values, name, required)
    if value is None:
        return None
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        raise ConfigError(f'{name} = {value!r}: expected a list of numbers')
    for k, v in enumerate(value):
        _check_magnitude(f'{name}[{k}]', v)
    return [float(v) for v in value]


def _check_magnitude(name, value):
    # As for inputs: a finite but huge value (1e308) only overflows later, in every update.
    if not math.isfinite(value):
        raise ConfigError(f'{name} = {value}: must be finite')
    if abs(value) > MAX_MAGNITUDE:
        raise ConfigError(f'{name} = {value:g}: beyond +-{MAX_MAGNITUDE:g}, no chain has such '
                          'a value (products of it overflow)')


def _topic_tokens(name, names):
    # The names become topic-name tokens (link_twists/<link>): ROS allows
    # letters, digits and underscores, not starting with a digit.
    for k, token in enumerate(names):
        if not TOPIC_TOKEN.match(token):
            raise ConfigError(f'{name}[{k}] = {token!r}: must be letters, digits and underscores, '
                              "not starting with a digit, or such parts joined by '/' (it is "
                              'part of a topic name)')


def _number(values, name):
    value = values.get(name)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f'{name} = {value!r}: expected a number')
    _check_magnitude(name, value)
    return float(value)


def _bool(values, name):
    value = values.get(name)
    if not isinstance(value, bool):
        raise ConfigError(f'{name} = {value!r}: expected true or false')
    return value


def _urdf_description(values, robot_description):
    """
    Return the chain keywords, joint signs and :class:`~.urdf.UrdfChain` of chain.description urdf.

    :param robot_description: the latest robot_description topic message, or None
    """
    text, source = _string(values, 'robot_description'), 'parameter'
    if not text.strip():
        if robot_description is None:
            raise ConfigError('robot_description: chain.description = urdf, but the parameter '
                              'is empty and nothing came on the robot_description topic yet')
        text, source = robot_description, 'topic'
    end = _number(values, 'chain.end_link_length')
    if end < 0.0:
        raise ConfigError(f'chain.end_link_length = {end}: must be >= 0 (0: from geometry)')
    try:
        # A momentum model needs every chain link's inertial, leaves included (their
        # masses then count in link_masses; link_inertias, com_offsets for the model).
        model = values.get('physics.model')
        momentum = model if model in urdf.MOMENTUM_MODELS and model in MODELS else None
        description = urdf.chain_description(text, _string(values, 'chain.base'), end,
                                             momentum)
    except DescriptionError as error:
        text = str(error)
        raise DescriptionError(text if text.startswith('robot_description')
                               else f'robot_description ({source}): {text}') from None
    return description.chain_keywords(), description.joint_signs, description


def _momentum_options(values, model, urdf_chain):
    """
    Return the inertial keywords of a momentum model: from the URDF, or the parameter.

    With chain.description urdf the URDF's ``<inertial>`` elements give each link's
    izz and centre of mass (its masses are already in the chain); a
    ``chain.link_inertias`` beside them would say the same thing twice, perhaps
    differently, so it is refused rather than silently preferred.
    """
    link_inertias = _number_list(values, 'chain.link_inertias')
    if urdf_chain is None or model not in urdf.MOMENTUM_MODELS:
        return {'link_inertias': link_inertias}
    if link_inertias is not None:
        raise ConfigError(f'chain.link_inertias = {link_inertias}: chain.description urdf with '
                          f"physics.model {model} takes each link's izz from its <inertial>; "
                          'leave chain.link_inertias empty (or edit the URDF)')
    return {'link_inertias': list(urdf_chain.link_inertias),
            'com_offsets': [list(c) for c in urdf_chain.com_offsets]}


def _covariance_options(values, chain):
    """Return (velocity variances per joint, pose covariance diagonal)."""
    variance = _number_list(values, 'joint_states.velocity_variance') or [0.0]
    if len(variance) == 1:
        variance = variance * chain.n
    elif len(variance) != chain.n:
        raise ConfigError(f'joint_states.velocity_variance has {len(variance)} values: give one '
                          f'for all joints or one per chain joint ({chain.n})')
    diagonal = _number_list(values, 'odometry.pose_covariance_diagonal', required=True)
    if len(diagonal) != 6:
        raise ConfigError(f'odometry.pose_covariance_diagonal has {len(diagonal)} values, '
                          'expected 6 (x, y, z, roll, pitch, yaw)')
    for name, numbers in (('joint_states.velocity_variance', variance),
                          ('odometry.pose_covariance_diagonal', diagonal)):
        for k, v in enumerate(numbers):
            if not math.isfinite(v) or v < 0.0:
                raise ConfigError(f'{name}[{k}] = {v}: must be finite and >= 0')
    return tuple(variance), tuple(diagonal)


def _warn_on_stderr(text):
    print(f'warning: {text}', file=sys.stderr)


@refused_as_config
def build_config(values, robot_description=None, tables=min_perturbation.load_or_compute,
                 log=_warn_on_stderr):
    """
    Validate parameter values and build the chain, body frame and node options.

    :param values: parameter name -> value; missing names take their defaults
    :param robot_description: the URDF last received on the robot_description
        topic, used by chain.description urdf when the parameter is empty
    :param tables: the source of a min_perturbation table, called last (after
        every check) as :func:`~planar_kinematics.locomotion.min_perturbation.load_or_compute`
        is, the default: from the cache, else computed here (up to ~30 s); the node
        passes one that only reads the cache and computes in a worker thread
    :param log: called with a line when the table cannot be cached
    :return: :class:`Config`
    :raises ConfigError: whose message names the parameter and the problem
    """
    values = {**{name: p.default for name, p in PARAMETERS.items()}, **values}
    joint_signs, urdf_chain = (), None
    from_urdf = _choice(values, 'chain.description', DESCRIPTIONS) == 'urdf'
    if from_urdf:
        description, joint_signs, urdf_chain = _urdf_description(values, robot_description)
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
            'link_masses': _number_list(values, 'chain.link_masses'),
            'joint_origins': _number_list(values, 'chain.joint_origins')}
    chain = Chain.from_description(
        **description,
        base=_string(values, 'chain.base'),
        base_link=_string(values, 'chain.base_link'),
        base_pose=_base_pose(values, urdf_chain))
    model = _choice(values, 'physics.model', MODELS)
    drag = Drag.from_description(chain, _per_link_value(values, 'physics.drag_coefficient'),
                                 _per_link_value(values, 'physics.drag_ratio'))
    physics = drag if model == VISCOUS else physics_of(
        chain, model, **_momentum_options(values, model, urdf_chain),
        fluid_density=values.get('physics.fluid_density'),
        link_aspect_ratio=_per_link_value(values, 'physics.link_aspect_ratio'),
        wheels=_string_list(values, 'physics.wheels'),
        connection_table=table_path(_string(values, 'physics.connection_table')),
        table_length_scale=values.get('physics.table_length_scale'),
        table_symmetry=_string(values, 'physics.table_symmetry'),
        table_interpolation=_string(values, 'physics.table_interpolation'))
    kind = _string(values, 'body_frame.type')
    body_frame = minimum_perturbation = None
    if kind == MIN_PERTURBATION:
        # Checked here, built last: its table (read or computed, up to ~30 s) comes after
        # every other check, so that a caller that defers the computation has a verdict.
        start, extent, points = min_perturbation.validate(
            chain, _string(values, 'body_frame.min_perturbation.from'),
            values.get('body_frame.min_perturbation.range'),
            values.get('body_frame.min_perturbation.points'))
        minimum_perturbation = {
            'start': start, 'extent': extent, 'points': points,
            'offset': _number_list(values, 'body_frame.offset', required=True)}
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
            raise ConfigError(f'{name} = true: needs physics.model {needs}; physics.model = '
                              f'{model} has no {output.replace("_", " ")}')
    for name, wanted in (('twist.source', twist_source == CONNECTION),
                         ('publish.connection', publish_connection),
                         ('publish.power', publish_power),
                         ('publish.kinetic_energy', publish_kinetic_energy)):
        if wanted and not chain.mobile:
            value = 'connection' if name == 'twist.source' else 'true'
            raise ConfigError(f'{name} = {value}: needs chain.base mobile (a fixed chain does '
                              'not swim: its base does not move, so it has no local connection)')
    connection = None
    if chain.mobile and (twist_source == CONNECTION or publish_connection or publish_power
                         or publish_kinetic_energy):
        connection = physics.connection(chain)
    if (twist_source == CONNECTION and _bool(values, 'twist.covariance')
            and getattr(physics, 'residual', None) is None):
        raise ConfigError('twist.covariance = true: needs twist.source topic (the covariance '
                          "comes from body_twist's; the connection's uncertainty is not "
                          'modelled, but for a physics.model table with a residual)')
    body_frame_name = _string(values, 'body_frame.name')
    if not body_frame_name.strip():
        raise ConfigError('body_frame.name is empty: it is the frame id of the body frame')
    timeout = _number(values, 'twist.timeout')
    if timeout <= 0.0:
        raise ConfigError(f'twist.timeout = {timeout}: must be positive (seconds)')
    joint_timeout = _number(values, 'joint_states.timeout')
    if joint_timeout <= 0.0:
        raise ConfigError(f'joint_states.timeout = {joint_timeout}: must be positive (seconds)')
    frames = _string_list(values, 'publish.frames') or []
    for k, point in enumerate(frames):
        if point not in POINTS:
            raise ConfigError(f'publish.frames[{k}] = {point!r}: must be one of '
                              f'{", ".join(POINTS)}')
        if frames.index(point) != k:
            raise ConfigError(f'publish.frames[{k}] = {point!r} is a duplicate')
    prefix = _string(values, 'frame_prefix')
    odometry_enabled = _bool(values, 'odometry.enabled')
    world_frame = _string(values, 'odometry.world_frame')
    if not world_frame.strip():
        raise ConfigError('odometry.world_frame is empty: it is the frame id of the world frame')
    if odometry_enabled:
        if not chain.mobile:
            raise ConfigError('odometry.enabled = true: needs chain.base mobile (a fixed '
                              "chain's poses are already in its fixed frame)")
        if world_frame == prefix + body_frame_name:
            raise ConfigError(f'odometry.world_frame = {world_frame!r} is the body frame id '
                              '(frame_prefix + body_frame.name): they must differ')
    publish_jacobians = _bool(values, 'publish.jacobians')
    # A medial frame is named after its link, so only a link 'body_frame' could clash.
    if publish_jacobians and 'medial' in frames and 'body_frame' in chain.link_names:
        raise ConfigError("publish.jacobians = true: the link 'body_frame' would share the "
                          'topic jacobians/body_frame with beta')
    tf_enabled = _bool(values, 'tf.enabled')
    tf_links = _tf_links(values, chain, urdf_chain)
    variance, pose_diagonal = _covariance_options(values, chain)
    config = Config(
        chain=chain,
        body_frame=body_frame,
        body_frame_name=body_frame_name,
        input_frame=_choice(values, 'twist.input_frame', INPUT_FRAMES),
        twist_timeout=timeout,
        assume_zero=_bool(values, 'twist.assume_zero'),
        estimate_velocity=_bool(values, 'joint_states.estimate_velocity'),
        velocity_estimator=_choice(values, 'joint_states.velocity_estimator', ESTIMATORS),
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
        joint_limits=() if urdf_chain is None else urdf_chain.joint_limits,
        urdf=urdf_chain,
        notices=_urdf_notices(urdf_chain),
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
    if urdf_chain is not None:
        _check_urdf_frames(config, values)
    if minimum_perturbation is not None:
        config = replace(config, body_frame=min_perturbation.min_perturbation_frame(
            chain, physics, **minimum_perturbation, log=log, tables=tables))
    return config


def _base_pose(values, description):
    """
    Return joint 1's pose: chain.base_pose, or with a URDF the URDF's in the parameter's.

    With chain.description urdf the parameter places the URDF ground's plane
    frame in the fixed frame, and joint 1 sits in it where the URDF puts it.
    """
    base_pose = _number_list(values, 'chain.base_pose', required=True)
    if description is None or len(base_pose) != 3:
        return base_pose
    return se2.compose(np.array(base_pose), np.array(description.base_pose)).tolist()


def _urdf_notices(description):
    """Return the INFO lines of a URDF chain: the last link's length, when unknown."""
    if description is None or description.end_length_known:
        return ()
    name = description.link_names[-1]
    return (f'robot_description: link {name!r} (the last) has no length in the URDF (a mesh, '
            f'or no geometry): its URDF frame is published; {name}{urdf.MEDIAL_SUFFIX} and '
            f'{name}{urdf.DISTAL_SUFFIX} come once chain.end_link_length is given',)


def _needs_end_length(config, values):
    """Return what needs the last link's length (a parameter's setting), or None."""
    kind = values.get('body_frame.type')
    if kind == MIN_PERTURBATION:
        return f'body_frame.type = {kind}'
    if config.connection is not None:
        return ('the physics model (twist.source connection, publish.connection, '
                'publish.power or publish.kinetic_energy)')
    frame = config.body_frame
    if kind != 'link':
        return f'body_frame.type = {kind}'
    if frame.link == config.chain.N - 1 and frame.point != 'proximal':
        return f'body_frame.type = link at its {frame.point} point'
    for name in ('publish.link_poses', 'publish.markers'):
        if values.get(name) is True:
            return f'{name} = true'
    return None


def _check_urdf_frames(config, values):
    """
    Refuse what a URDF chain cannot give: names taken by URDF links, an unknown length.

    The chain's own medial and distal frames are ``<link>_medial`` and
    ``<link>_distal``: a URDF link of that name would be two frames under one id.
    """
    description, taken = config.urdf, set(config.urdf.urdf_links)
    for point, i, frame in config.link_topics():
        if point != 'proximal' and frame in taken:
            raise ConfigError(f'publish.frames: {point} frame {frame!r} of link '
                              f'{config.chain.link_names[i]!r} has the name of a URDF link; '
                              f'leave {point} out of publish.frames')
    if not description.end_length_known:
        needs = _needs_end_length(config, values)
        if needs is not None:
            raise ConfigError(f'chain.end_link_length = 0: {needs} needs the length of link '
                              f'{config.chain.link_names[-1]!r}, the last, which the URDF does '
                              'not give (a mesh, or no geometry): set chain.end_link_length')
    root = description.root_frame.name
    if config.tf_enabled and config.tf_links not in (TF_ALL, TF_NONE, root):
        raise ConfigError(f'tf.links = {config.tf_links!r}: with chain.description urdf only '
                          f'the URDF root {root!r} (robot_state_publisher publishes every other '
                          'URDF link from its parent)')
    if config.representation != BODY and 'proximal' in config.publish_frames:
        raise ConfigError(f'publish.representation = {config.representation}: not yet for the '
                          'URDF frames (publish.frames proximal with chain.description urdf); '
                          'publish their medial or distal frames, or the body representation')


def table_path(value):
    """
    Return physics.connection_table as a path: as given, else in the package's config directory.

    A relative path that does not exist from the working directory is looked up in
    the source tree's config/ and in the installed share/planar_kinematics/config, so
    that an installed params file may name ``measured/<file>`` beside it.
    """
    if not value or Path(value).is_absolute() or Path(value).exists():
        return value
    # The source tree, a pip install's data_files, then a colcon install's share.
    directories = [Path(__file__).resolve().parents[2] / 'config',
                   Path(sys.prefix) / 'share' / NODE_NAME / 'config']
    try:
        from ament_index_python.packages import get_package_share_directory
        directories.append(Path(get_package_share_directory(NODE_NAME)) / 'config')
    except (ImportError, LookupError, OSError, ValueError):
        pass
    for directory in directories:
        if (directory / value).exists():
            return str(directory / value)
    return value


def _per_link_value(values, name):
    # A number for every link, or a list (rclpy: list or array.array) one per link.
    value = values.get(name)
    if isinstance(value, Sequence) and not isinstance(value, (str, bytes)):
        return list(value)
    return value


def _tf_links(values, chain, description=None):
    tf_links = _string(values, 'tf.links')
    if description is not None and not chain.mobile and tf_links == description.root_frame.name:
        return tf_links   # a fixed chain's ground: the URDF root -> beta
    if tf_links not in (TF_ALL, TF_NONE) and tf_links not in chain.link_names:
        raise ConfigError(f'tf.links = {tf_links!r}: must be all, none or a link of '
                          f'chain.link_names {list(chain.link_names)}')
    return tf_links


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

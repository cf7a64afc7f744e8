"""
The node's parameters validated into a :class:`Config`: :func:`build_config`.

Pure Python (no rclpy).  Each parameter is declared once (type, default,
validators, meaning) in :mod:`planar_kinematics.pipeline.config.schema`, whose
:meth:`~planar_kinematics.pipeline.config.schema.ParameterSpec.read` checks and types
each value; here are the cross-checks between parameters.  Params files are read by
:mod:`~planar_kinematics.pipeline.config.params_file` and ``--ros-args`` by
:mod:`~planar_kinematics.pipeline.config.ros_args`.  Every check raises a
:class:`~planar_kinematics.pipeline.errors.ConfigError` (a ``ValueError``) whose
message starts with the parameter's name (or the file's path).
"""

from dataclasses import dataclass, replace
from pathlib import Path
import re
import sys

import numpy as np

from planar_kinematics.core import se2
from planar_kinematics.core.body_frame import BodyFrame, MIN_PERTURBATION
from planar_kinematics.core.chain import Chain
from planar_kinematics.core.world import BODY
from planar_kinematics.locomotion import min_perturbation
from planar_kinematics.locomotion.connection import Drag, INERTIAL_MODELS, physics_of, VISCOUS
from planar_kinematics.pipeline.config.params_file import load_params_file, unknown_parameters
# The schema's names, for the importers of this module.
from planar_kinematics.pipeline.config.schema import (CONNECTION, NODE_NAME,  # noqa: F401
                                                      parameter_type, PARAMETERS, QOS_OVERRIDES,
                                                      ROS_NODE_PARAMETERS, TF_ALL, TF_NONE, TOPIC,
                                                      TWIST_SOURCES)
from planar_kinematics.pipeline.config.sections import (BodyFrameSection, DescriptionSection,
                                                        DiagnosticsSection, JointStatesSection,
                                                        OdometrySection, PhysicsSection,
                                                        PublishSection, TfSection, TwistSection)
from planar_kinematics.pipeline.description import urdf
from planar_kinematics.pipeline.errors import ConfigError, DescriptionError, refused_as_config

# One token, or tokens joined by '/' (xacro-prefixed names like snake/link_1).
TOPIC_TOKEN = re.compile(r'^[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*$')


@dataclass(frozen=True)
class Config:
    """A validated node configuration: the chain and one section per parameter prefix."""

    chain: Chain
    body_frame: BodyFrameSection
    physics: PhysicsSection
    twist: TwistSection
    joint_states: JointStatesSection
    odometry: OdometrySection
    publish: PublishSection
    tf: TfSection
    diagnostics: DiagnosticsSection
    description: DescriptionSection
    frame_prefix: str
    notices: tuple                # INFO lines to say once when the config is applied

    @property
    def beta_id(self):
        """Return the frame id of the body frame beta: frame_prefix + body_frame.name."""
        return self.frame_prefix + self.body_frame.name

    def link_topics(self):
        """
        Return (point, link index, frame name) for every published link frame.

        From parameters the medial frame is named after its link, the others
        ``<link>_proximal`` and ``<link>_distal``.  With chain.description urdf the
        proximal point is the URDF link's own frame, under its name, and the
        chain's own frames are ``<link>_medial`` and ``<link>_distal`` (not the
        last link's while its length is unknown).
        """
        description = self.description.urdf
        if description is not None:
            last = self.chain.N - 1
            return [(point, i, name) for point in self.publish.frames
                    for i, name in enumerate(urdf.frame_names(description, point))
                    if point == 'proximal' or i != last or description.end_length_known]
        return [(point, i, name if point == 'medial' else f'{name}_{point}')
                for point in self.publish.frames
                for i, name in enumerate(self.chain.link_names)]

    def _checked_tf(self):
        # TF needs one tree: no broadcast child may carry beta's or the world's frame id.
        world = self.odometry.world_frame
        for _, _, frame in self.tf_links_frames():
            if self.frame_prefix + frame == self.beta_id:
                raise ConfigError(f'tf.enabled = true: link frame {frame!r} has the frame id of '
                                  f'beta ({self.beta_id!r}); rename the link or body_frame.name')
            if self.odometry.enabled and self.frame_prefix + frame == world:
                raise ConfigError(f'tf.enabled = true: link frame {frame!r} has the frame id of '
                                  f'odometry.world_frame ({world!r})')
        return self

    def tf_ground(self):
        """
        Return the URDF root's frame when /tf carries the URDF root -> beta, else None.

        With chain.description urdf, a fixed chain and ``tf.links`` naming the URDF
        root (the ground), beta hangs under robot_state_publisher's root; the
        chain's own frames hang under beta as ``tf.links`` all would put them.
        """
        description = self.description.urdf
        if (not self.tf.enabled or description is None or self.chain.mobile
                or self.tf.links != description.root_frame.name):
            return None
        return description.root_frame

    def tf_links_frames(self):
        """
        Return (point, link index, frame name) of every frame broadcast under beta on /tf.

        ``tf.links`` all: the published link frames; a link name: its medial frame
        (with chain.description urdf: its URDF frame, the proximal frame f_i, so that
        robot_state_publisher's tree hangs under beta); none: nothing.
        """
        if not self.tf.enabled or self.tf.links == TF_NONE:
            return []
        if self.tf.links == TF_ALL or self.tf_ground() is not None:
            # robot_state_publisher owns the URDF's frames: only the chain's own ones here
            # (and under beta, with the URDF root -> beta).
            return [topic for topic in self.link_topics()
                    if self.description.urdf is None or topic[0] != 'proximal']
        return [('proximal' if self.description.from_urdf else 'medial',
                 self.chain.link_names.index(self.tf.links), self.tf.links)]


def _read(values, name):
    """Return one parameter's value, read by its declaration's ``ParameterSpec.read``."""
    return PARAMETERS[name].read(name, values.get(name))


def _topic_tokens(name, names):
    # The names become topic-name tokens (link_twists/<link>): ROS allows
    # letters, digits and underscores, not starting with a digit.
    for k, token in enumerate(names):
        if not TOPIC_TOKEN.match(token):
            raise ConfigError(f'{name}[{k}] = {token!r}: must be letters, digits and underscores, '
                              "not starting with a digit, or such parts joined by '/' (it is "
                              'part of a topic name)')


def _urdf_description(values, robot_description):
    """
    Return the chain keywords, joint signs and :class:`~.urdf.UrdfChain` of chain.description urdf.

    :param robot_description: the latest robot_description topic message, or None
    """
    text, source = _read(values, 'robot_description'), 'parameter'
    if not text.strip():
        if robot_description is None:
            raise ConfigError('robot_description: chain.description = urdf, but the parameter '
                              'is empty and nothing came on the robot_description topic yet')
        text, source = robot_description, 'topic'
    end = _read(values, 'chain.end_link_length')
    try:
        # A momentum model needs every chain link's inertial, leaves included (their
        # masses then count in link_masses; link_inertias, com_offsets for the model).
        model = values.get('physics.model')
        momentum = model if model in INERTIAL_MODELS else None
        description = urdf.chain_description(text, _read(values, 'chain.base'), end,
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
    link_inertias = _read(values, 'chain.link_inertias')
    if urdf_chain is None or model not in INERTIAL_MODELS:
        return {'link_inertias': link_inertias}
    if link_inertias is not None:
        raise ConfigError(f'chain.link_inertias = {list(link_inertias)}: chain.description '
                          f"urdf with physics.model {model} takes each link's izz from its "
                          '<inertial>; leave chain.link_inertias empty (or edit the URDF)')
    return {'link_inertias': list(urdf_chain.link_inertias),
            'com_offsets': [list(c) for c in urdf_chain.com_offsets]}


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

    def read(name):
        return _read(values, name)

    chain, description = _chain(values, robot_description)
    urdf_chain = description.urdf
    physics = _physics(read, values, chain, urdf_chain)
    frame, minimum_perturbation = _body_frame(read, chain)
    twist, publish = TwistSection.from_values(read), PublishSection.from_values(read, chain)
    physics = physics.checked_outputs(chain, twist, publish)
    body_frame = BodyFrameSection(frame, BodyFrameSection.name_from(read))
    prefix = read('frame_prefix')
    config = Config(
        chain=chain, body_frame=body_frame, physics=physics, twist=twist,
        joint_states=JointStatesSection.from_values(read, chain),
        odometry=OdometrySection.from_values(read, chain, prefix + body_frame.name),
        publish=publish, tf=TfSection.from_values(read, chain, urdf_chain),
        diagnostics=DiagnosticsSection.from_values(read),
        description=description, frame_prefix=prefix,
        notices=_urdf_notices(urdf_chain))._checked_tf()
    if urdf_chain is not None:
        _check_urdf_frames(config, values)
    if minimum_perturbation is not None:
        frame = min_perturbation.min_perturbation_frame(
            chain, physics.model, **minimum_perturbation, log=log, tables=tables)
        config = replace(config, body_frame=replace(body_frame, frame=frame))
    return config


def _chain(values, robot_description):
    """Return the chain and its ``DescriptionSection`` (with the URDF's chain, or None)."""
    joint_signs, urdf_chain = (), None
    from_urdf = _read(values, 'chain.description') == 'urdf'
    if from_urdf:
        description, joint_signs, urdf_chain = _urdf_description(values, robot_description)
        # First, so that a bad name is named rather than a consequence of it
        # (e.g. chain.base_link not found among the names).
        _topic_tokens('robot_description link names', description['link_names'])
    else:
        link_names = _read(values, 'chain.link_names')
        _topic_tokens('chain.link_names', link_names)
        description = {
            'link_names': link_names,
            'link_lengths': _read(values, 'chain.link_lengths'),
            'joint_names': _read(values, 'chain.joint_names') or [],
            'joint_types': _read(values, 'chain.joint_types'),
            'link_masses': _read(values, 'chain.link_masses'),
            'joint_origins': _read(values, 'chain.joint_origins')}
    chain = Chain.from_description(
        **description,
        base=_read(values, 'chain.base'),
        base_link=_read(values, 'chain.base_link'),
        base_pose=_base_pose(values, urdf_chain))
    return chain, DescriptionSection(
        from_urdf=from_urdf, joint_signs=joint_signs if -1.0 in joint_signs else (),
        joint_limits=() if urdf_chain is None else urdf_chain.joint_limits, urdf=urdf_chain)


def _base_pose(values, description):
    """
    Return joint 1's pose: chain.base_pose, or with a URDF the URDF's in the parameter's.

    With chain.description urdf the parameter places the URDF ground's plane
    frame in the fixed frame, and joint 1 sits in it where the URDF puts it.
    """
    base_pose = _read(values, 'chain.base_pose')
    if description is None:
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
    if config.physics.connection is not None:
        return ('the physics model (twist.source connection, publish.connection, '
                'publish.power or publish.kinetic_energy)')
    frame = config.body_frame.frame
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
    description = config.description.urdf
    taken = set(description.urdf_links)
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
    root, tf = description.root_frame.name, config.tf
    if tf.enabled and tf.links not in (TF_ALL, TF_NONE, root):
        raise ConfigError(f'tf.links = {tf.links!r}: with chain.description urdf only '
                          f'the URDF root {root!r} (robot_state_publisher publishes every other '
                          'URDF link from its parent)')
    representation = config.publish.representation
    if representation != BODY and 'proximal' in config.publish.frames:
        raise ConfigError(f'publish.representation = {representation}: not yet for the '
                          'URDF frames (publish.frames proximal with chain.description urdf); '
                          'publish their medial or distal frames, or the body representation')


def _physics(read, values, chain, urdf_chain):
    """Return the ``PhysicsSection`` of the ``physics.*`` values, without its connection."""
    model = read('physics.model')
    drag = Drag.from_description(chain, read('physics.drag_coefficient'),
                                 read('physics.drag_ratio'))
    physics = drag if model == VISCOUS else physics_of(
        chain, model, **_momentum_options(values, model, urdf_chain),
        fluid_density=read('physics.fluid_density'),
        link_aspect_ratio=read('physics.link_aspect_ratio'),
        wheels=read('physics.wheels'),
        connection_table=table_path(read('physics.connection_table')),
        table_length_scale=read('physics.table_length_scale'),
        table_symmetry=read('physics.table_symmetry'),
        table_interpolation=read('physics.table_interpolation'))
    return PhysicsSection(physics, drag, None)


def _body_frame(read, chain):
    """
    Return (the body frame, None), or (None, the min_perturbation frame's arguments).

    A min_perturbation frame is checked here and built last: its table (read or
    computed, up to ~30 s) comes after every other check, so that a caller that
    defers the computation has a verdict.
    """
    kind = read('body_frame.type')
    if kind == MIN_PERTURBATION:
        start, extent, points = min_perturbation.validate(
            chain, read('body_frame.min_perturbation.from'),
            read('body_frame.min_perturbation.range'),
            read('body_frame.min_perturbation.points'))
        return None, {'start': start, 'extent': extent, 'points': points,
                      'offset': read('body_frame.offset')}
    return BodyFrame.from_description(
        chain, kind=kind, link=read('body_frame.link'), point=read('body_frame.point'),
        offset=read('body_frame.offset')), None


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
    # (this file is planar_kinematics/pipeline/config/parameters.py in the source tree)
    directories = [Path(__file__).resolve().parents[3] / 'config',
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

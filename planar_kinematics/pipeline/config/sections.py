"""
The sections of the node's Config, one per prefix.

:class:`~planar_kinematics.pipeline.config.parameters.Config` holds one of each.

Each section is a frozen dataclass of typed, validated values, built by its
``from_values(read, ...)`` from the parameters of its prefix (``twist.*``,
``joint_states.*``...) with its own cross-checks; ``read(name)`` returns one
parameter's value checked by its declaration
(:meth:`~planar_kinematics.pipeline.config.schema.ParameterSpec.read`).  Pure Python, no
rclpy.  Every check raises a :class:`~planar_kinematics.pipeline.errors.ConfigError`
whose message starts with the parameter's name.
"""

from dataclasses import dataclass, fields, replace

from planar_kinematics.core.body_frame import BodyFrame
from planar_kinematics.locomotion.connection import Drag, FastConnection, PhysicsModel
from planar_kinematics.pipeline.config.schema import CONNECTION, TF_ALL, TF_NONE
from planar_kinematics.pipeline.description.urdf import UrdfChain
from planar_kinematics.pipeline.errors import ConfigError


def read_section(cls, prefix, read, **given):
    """Return a section ``cls``: each field not ``given`` is the parameter ``<prefix>.<field>``."""
    return cls(**{field.name: given[field.name] if field.name in given
                  else read(f'{prefix}.{field.name}') for field in fields(cls)})


_NO_SWIMMING = ('needs chain.base mobile (a fixed chain does not swim: its base does not '
                'move, so it has no local connection)')


@dataclass(frozen=True)
class DescriptionSection:
    """``chain.description``: where the chain came from, and what a URDF adds to it."""

    from_urdf: bool = False       # each chain link's URDF frame is its proximal frame f_i
    joint_signs: tuple = ()       # -1.0 where a URDF joint turns about -z: alpha = -q; () none
    joint_limits: tuple = ()      # (lower, upper) or None per joint, from a URDF
    urdf: UrdfChain | None = None  # chain.description urdf: what the URDF says of the chain


@dataclass(frozen=True)
class BodyFrameSection:
    """``body_frame.*``: the body frame beta and its frame id."""

    frame: BodyFrame              # a min_perturbation frame once its table is built
    name: str

    @staticmethod
    def name_from(read):
        """Return body_frame.name, refusing an empty one."""
        name = read('body_frame.name')
        if not name.strip():
            raise ConfigError('body_frame.name is empty: it is the frame id of the body frame')
        return name


@dataclass(frozen=True)
class PhysicsSection:
    """``physics.*``: the physics model, the viscous drag, the fast connection if needed."""

    model: PhysicsModel           # the viscous model is its Drag
    drag: Drag
    connection: FastConnection | None

    @property
    def name(self):
        """Return the value of physics.model: viscous, floating, perfect_fluid, wheeled, table."""
        return self.model.model

    def checked_outputs(self, chain, twist, publish):
        """
        Return the section with its connection, when twist.source or an output needs it.

        :raises ConfigError: for an output the model does not have, or a fixed chain
        """
        energy = (('publish.power', publish.power, 'viscous'),
                  ('publish.kinetic_energy', publish.kinetic_energy, 'floating or perfect_fluid'))
        for name, wanted, needs in energy:
            output = name.partition('.')[2]
            if wanted and self.model.energy_output != output:
                raise ConfigError(f'{name} = true: needs physics.model {needs}; physics.model = '
                                  f'{self.model.model} has no {output.replace("_", " ")}')
        wanted = [('twist.source = connection', twist.source == CONNECTION),
                  ('publish.connection = true', publish.connection),
                  ('publish.power = true', publish.power),
                  ('publish.kinetic_energy = true', publish.kinetic_energy)]
        for setting, on in wanted:
            if on and not chain.mobile:
                raise ConfigError(f'{setting}: {_NO_SWIMMING}')
        if twist.covariance and twist.source == CONNECTION and getattr(
                self.model, 'residual', None) is None:
            raise ConfigError('twist.covariance = true: needs twist.source topic (the covariance '
                              "comes from body_twist's; the connection's uncertainty is not "
                              'modelled, but for a physics.model table with a residual)')
        if any(on for _, on in wanted):
            return replace(self, connection=self.model.connection(chain))
        return self


@dataclass(frozen=True)
class TwistSection:
    """``twist.*``: where xi comes from and how it is read."""

    source: str
    input_frame: str
    timeout: float
    assume_zero: bool
    covariance: bool

    @classmethod
    def from_values(cls, read):
        """Return the section of the ``twist.*`` values."""
        return read_section(cls, 'twist', read)


@dataclass(frozen=True)
class JointStatesSection:
    """``joint_states.*``: rates, staleness and the rates' variances."""

    estimate_velocity: bool
    velocity_estimator: str
    timeout: float
    hold_stale: bool
    velocity_variance: tuple   # one per chain joint

    @classmethod
    def from_values(cls, read, chain):
        """Return the section, with one velocity variance per joint of ``chain``."""
        variance = read('joint_states.velocity_variance') or (0.0,)
        if len(variance) == 1:
            variance = variance * chain.n
        elif len(variance) != chain.n:
            raise ConfigError(f'joint_states.velocity_variance has {len(variance)} values: give '
                              f'one for all joints or one per chain joint ({chain.n})')
        return read_section(cls, 'joint_states', read, velocity_variance=variance)


@dataclass(frozen=True)
class OdometrySection:
    """``odometry.*``: beta's pose integrated in the world frame."""

    enabled: bool
    world_frame: str
    pose_covariance_diagonal: tuple

    @classmethod
    def from_values(cls, read, chain, beta):
        """
        Return the section; ``beta`` is the body frame's frame id (with frame_prefix).

        :raises ConfigError: for an empty world frame, a fixed chain, or the id of beta
        """
        enabled, world_frame = read('odometry.enabled'), read('odometry.world_frame')
        if not world_frame.strip():
            raise ConfigError('odometry.world_frame is empty: it is the frame id of the world '
                              'frame')
        if enabled and not chain.mobile:
            raise ConfigError('odometry.enabled = true: needs chain.base mobile (a fixed '
                              "chain's poses are already in its fixed frame)")
        if enabled and world_frame == beta:
            raise ConfigError(f'odometry.world_frame = {world_frame!r} is the body frame id '
                              '(frame_prefix + body_frame.name): they must differ')
        return read_section(cls, 'odometry', read)


@dataclass(frozen=True)
class PublishSection:
    """``publish.*``: which outputs the node publishes, and how velocities are expressed."""

    frames: tuple
    link_poses: bool
    markers: bool
    representation: str
    jacobians: bool
    aggregate: bool
    connection: bool
    power: bool
    kinetic_energy: bool

    @classmethod
    def from_values(cls, read, chain):
        """Return the section, refusing a link whose Jacobian topic would be beta's."""
        frames = read('publish.frames') or ()
        jacobians = read('publish.jacobians')
        # A medial frame is named after its link, so only a link 'body_frame' could clash.
        if jacobians and 'medial' in frames and 'body_frame' in chain.link_names:
            raise ConfigError("publish.jacobians = true: the link 'body_frame' would share the "
                              'topic jacobians/body_frame with beta')
        return read_section(cls, 'publish', read, frames=frames)


@dataclass(frozen=True)
class TfSection:
    """``tf.*``: what the node broadcasts on /tf."""

    enabled: bool
    links: str

    @classmethod
    def from_values(cls, read, chain, description=None):
        """
        Return the section; tf.links is all, none or a link of the chain.

        :param description: the URDF's chain, or None: a fixed chain's tf.links may then
            name the URDF root (the ground), the root -> beta
        """
        links = read('tf.links')
        if description is not None and not chain.mobile and links == \
                description.root_frame.name:
            return read_section(cls, 'tf', read, links=links)
        if links not in (TF_ALL, TF_NONE) and links not in chain.link_names:
            raise ConfigError(f'tf.links = {links!r}: must be all, none or a link of '
                              f'chain.link_names {list(chain.link_names)}')
        return read_section(cls, 'tf', read, links=links)


@dataclass(frozen=True)
class DiagnosticsSection:
    """``diagnostics.*``: whether /diagnostics is published, and how often."""

    enabled: bool
    period: float

    @classmethod
    def from_values(cls, read):
        """Return the section of the ``diagnostics.*`` values."""
        return read_section(cls, 'diagnostics', read)

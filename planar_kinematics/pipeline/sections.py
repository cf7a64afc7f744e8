"""
The sections of the node's :class:`~planar_kinematics.pipeline.parameters.Config`, one per prefix.

Each section is a frozen dataclass of typed, validated values, built by its
``from_values(read, ...)`` from the parameters of its prefix (``twist.*``,
``joint_states.*``...) with its own cross-checks; ``read(name)`` returns one
parameter's value checked by its declaration
(:meth:`~planar_kinematics.pipeline.schema.ParameterSpec.read`).  Pure Python, no
rclpy.  Every check raises ``ValueError`` whose message starts with the parameter's name.
"""

from dataclasses import dataclass

from planar_kinematics.core.body_frame import BodyFrame
from planar_kinematics.locomotion.connection import Drag, FastConnection, PhysicsModel
from planar_kinematics.pipeline.schema import CONNECTION, TF_ALL, TF_NONE, TOPIC

_NO_SWIMMING = ('needs chain.base mobile (a fixed chain does not swim: its base does not '
                'move, so it has no local connection)')


@dataclass(frozen=True)
class DescriptionSection:
    """``chain.description``: where the chain came from, and what a URDF adds to it."""

    from_urdf: bool = False       # each chain link's URDF frame is its proximal frame f_i
    joint_signs: tuple = ()       # -1.0 where a URDF joint turns about -z: alpha = -q; () none
    joint_limits: tuple = ()      # (lower, upper) or None per joint, from a URDF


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
            raise ValueError('body_frame.name is empty: it is the frame id of the body frame')
        return name


@dataclass(frozen=True)
class PhysicsSection:
    """``physics.*``: the physics model, the viscous drag, the fast connection if needed."""

    model: PhysicsModel           # the viscous model is its Drag
    drag: Drag
    connection: FastConnection | None = None

    @property
    def name(self):
        """Return the value of physics.model: viscous, floating, perfect_fluid, wheeled, table."""
        return self.model.model

    def checked_outputs(self, chain, twist, publish):
        """
        Return the section with its connection, when twist.source or an output needs it.

        :raises ValueError: for an output the model does not have, or a fixed chain
        """
        energy = (('publish.power', publish.power, 'viscous'),
                  ('publish.kinetic_energy', publish.kinetic_energy, 'floating or perfect_fluid'))
        for name, wanted, needs in energy:
            output = name.partition('.')[2]
            if wanted and self.model.energy_output != output:
                raise ValueError(f'{name} = true: needs physics.model {needs}; physics.model = '
                                 f'{self.model.model} has no {output.replace("_", " ")}')
        wanted = [('twist.source = connection', twist.source == CONNECTION),
                  ('publish.connection = true', publish.connection),
                  ('publish.power = true', publish.power),
                  ('publish.kinetic_energy = true', publish.kinetic_energy)]
        for setting, on in wanted:
            if on and not chain.mobile:
                raise ValueError(f'{setting}: {_NO_SWIMMING}')
        if twist.covariance and twist.source == CONNECTION and getattr(
                self.model, 'residual', None) is None:
            raise ValueError('twist.covariance = true: needs twist.source topic (the covariance '
                             "comes from body_twist's; the connection's uncertainty is not "
                             'modelled, but for a physics.model table with a residual)')
        if any(on for _, on in wanted):
            return PhysicsSection(self.model, self.drag, self.model.connection(chain))
        return self


@dataclass(frozen=True)
class TwistSection:
    """``twist.*``: where xi comes from and how it is read."""

    source: str = TOPIC
    input_frame: str = 'base'
    timeout: float = 0.5
    assume_zero: bool = False
    covariance: bool = False

    @classmethod
    def from_values(cls, read):
        """Return the section of the ``twist.*`` values."""
        return cls(source=read('twist.source'), input_frame=read('twist.input_frame'),
                   timeout=read('twist.timeout'), assume_zero=read('twist.assume_zero'),
                   covariance=read('twist.covariance'))


@dataclass(frozen=True)
class JointStatesSection:
    """``joint_states.*``: rates, staleness and the rates' variances."""

    estimate_velocity: bool = True
    velocity_estimator: str = 'adaptive_kalman'
    timeout: float = 0.5
    hold_stale: bool = False
    velocity_variance: tuple = ()   # one per chain joint

    @classmethod
    def from_values(cls, read, chain):
        """Return the section, with one velocity variance per joint of ``chain``."""
        variance = read('joint_states.velocity_variance') or (0.0,)
        if len(variance) == 1:
            variance = variance * chain.n
        elif len(variance) != chain.n:
            raise ValueError(f'joint_states.velocity_variance has {len(variance)} values: give '
                             f'one for all joints or one per chain joint ({chain.n})')
        return cls(estimate_velocity=read('joint_states.estimate_velocity'),
                   velocity_estimator=read('joint_states.velocity_estimator'),
                   timeout=read('joint_states.timeout'),
                   hold_stale=read('joint_states.hold_stale'), velocity_variance=variance)


@dataclass(frozen=True)
class OdometrySection:
    """``odometry.*``: beta's pose integrated in the world frame."""

    enabled: bool = False
    world_frame: str = 'odom'
    pose_covariance_diagonal: tuple = (0.0,) * 6

    @classmethod
    def from_values(cls, read, chain, beta):
        """
        Return the section; ``beta`` is the body frame's frame id (with frame_prefix).

        :raises ValueError: for an empty world frame, a fixed chain, or the id of beta
        """
        enabled, world_frame = read('odometry.enabled'), read('odometry.world_frame')
        if not world_frame.strip():
            raise ValueError('odometry.world_frame is empty: it is the frame id of the world '
                             'frame')
        if enabled and not chain.mobile:
            raise ValueError('odometry.enabled = true: needs chain.base mobile (a fixed '
                             "chain's poses are already in its fixed frame)")
        if enabled and world_frame == beta:
            raise ValueError(f'odometry.world_frame = {world_frame!r} is the body frame id '
                             '(frame_prefix + body_frame.name): they must differ')
        return cls(enabled=enabled, world_frame=world_frame,
                   pose_covariance_diagonal=read('odometry.pose_covariance_diagonal'))


@dataclass(frozen=True)
class PublishSection:
    """``publish.*``: which outputs the node publishes, and how velocities are expressed."""

    frames: tuple = ('medial',)
    link_poses: bool = False
    markers: bool = False
    representation: str = 'body'
    jacobians: bool = False
    aggregate: bool = False
    connection: bool = False
    power: bool = False
    kinetic_energy: bool = False

    @classmethod
    def from_values(cls, read, chain):
        """Return the section, refusing a link whose Jacobian topic would be beta's."""
        frames = read('publish.frames') or ()
        jacobians = read('publish.jacobians')
        # A medial frame is named after its link, so only a link 'body_frame' could clash.
        if jacobians and 'medial' in frames and 'body_frame' in chain.link_names:
            raise ValueError("publish.jacobians = true: the link 'body_frame' would share the "
                             'topic jacobians/body_frame with beta')
        return cls(frames=frames, link_poses=read('publish.link_poses'),
                   markers=read('publish.markers'),
                   representation=read('publish.representation'), jacobians=jacobians,
                   aggregate=read('publish.aggregate'), connection=read('publish.connection'),
                   power=read('publish.power'), kinetic_energy=read('publish.kinetic_energy'))


@dataclass(frozen=True)
class TfSection:
    """``tf.*``: what the node broadcasts on /tf."""

    enabled: bool = False
    links: str = TF_ALL

    @classmethod
    def from_values(cls, read, chain):
        """Return the section; tf.links is all, none or a link of the chain."""
        links = read('tf.links')
        if links not in (TF_ALL, TF_NONE) and links not in chain.link_names:
            raise ValueError(f'tf.links = {links!r}: must be all, none or a link of '
                             f'chain.link_names {list(chain.link_names)}')
        return cls(enabled=read('tf.enabled'), links=links)


@dataclass(frozen=True)
class DiagnosticsSection:
    """``diagnostics.*``: whether /diagnostics is published."""

    enabled: bool = True

"""
One update without rclpy: the node's per-message computation, messages in, twists out.

:class:`~planar_kinematics.ros.node.KinematicsNode` and the offline tools (bag and
plot) both run it, so they answer an input stream the same way, to the bit:
:class:`~planar_kinematics.pipeline.runtime.inputs.InputTracker` takes the message, a mobile
chain needs a fresh twist, :meth:`~planar_kinematics.core.body_frame.BodyFrame.state`
propagates the chain once into a
:class:`~planar_kinematics.core.state.KinematicState` (the single-configuration
path, plain Python), and every output is read from that state: the twists,
poses in beta, covariances, the connection and power and, when the config
enables them, :class:`~planar_kinematics.pipeline.runtime.world_outputs.WorldOutputs`
(odometry, poses, Jacobians, the twists re-expressed for ``publish.representation``).

Nothing non-finite leaves it: :func:`non_finite` checks every number of an
update (twists, poses, odometry, Jacobians, aggregates, and whatever field is
added to :class:`Update` or
:class:`~planar_kinematics.pipeline.runtime.world_outputs.Update` later)
before :data:`PUBLISHED` is returned, and an update that fails is dropped
whole, its JointState and the odometry step rolled back.  Each JointState is
one transaction (:meth:`Pipeline.joint_state`): whatever refuses it raises a
:class:`~planar_kinematics.pipeline.errors.Rejected`, and one place turns that
into the :class:`Update` and undoes what the message changed.  Stale joints
(``joint_states.timeout``) and time jumps back
(:data:`~planar_kinematics.pipeline.runtime.inputs.TIME_JUMP_TOLERANCE`) are decided here too.

Gaps in the joint_states stream (:class:`~planar_kinematics.pipeline.runtime.inputs.GapDetector`)
are flagged, not bridged: the odometry holds the body velocity of the message
before a gap across it (the shape in between is unknown), and its pose
covariance grows by the motion that may have been missed.  Per gap the standard
deviation of x and of y grows by the larger linear speed |(v_x, v_y)|, that of
yaw by the larger |omega|, of the two body velocities at the gap's ends, times
the missed time (the gap less one median period); the variances add up until
the odometry is reset.
"""

from collections import namedtuple
import itertools
import math

import numpy as np
from planar_kinematics.core import covariance, se2
from planar_kinematics.core.chain import LinkFrames, POINTS
from planar_kinematics.core.covariance import planar_block
from planar_kinematics.core.errors import OutsideGrid, UndefinedFrame
from planar_kinematics.core.world import BODY
from planar_kinematics.locomotion.connection import (body_velocity_from_shape,
                                                     connection_in_body_frame)
from planar_kinematics.locomotion.errors import SingularShape
from planar_kinematics.pipeline.config.parameters import CONNECTION
from planar_kinematics.pipeline.description.urdf_frames import lift_matrices, UrdfInputs
from planar_kinematics.pipeline.errors import DROPPED, Rejected
from planar_kinematics.pipeline.runtime import world_outputs
from planar_kinematics.pipeline.runtime.inputs import (foreign_names_text, GapDetector,
                                                       InputTracker, TIME_JUMP_TOLERANCE)

PUBLISHED = 'published'
# DROPPED (pipeline.errors): the JointState itself was bad; Update.kind says how
WAITING = 'waiting'         # some chain joint has no position or rate yet
STALE = 'stale'             # mobile chain without a fresh body twist
SKIPPED = 'skipped'         # the odometry skipped the stamp: no re-expressed twists
NON_FINITE = 'non_finite'   # the kinematics gave inf or nan
STALE_JOINTS = 'stale_joints'   # some chain joint older than joint_states.timeout
OUTSIDE_GRID = 'outside_grid'   # a shape off a min_perturbation or connection table's grid
SINGULAR = 'singular_shape'     # the physics model's constraints do not fix xi at this shape
UNDEFINED_FRAME = 'undefined_frame'   # beta has no value at this shape (principal_axes)
# The end of a WAITING reason when only the rates are missing: the first JointState of a
# stream without velocities, a normal start.
RATES_PENDING = 'a second stamped JointState is needed to estimate the rates'
IGNORED = 'ignored'         # the JointState names no chain joint: nothing to update
# Events of an update beside its outcome (Update.events).
GAP = 'gap'                 # the JointState ended a gap in the stream
TIME_JUMP = 'time_jump'     # its stamp jumped back: inputs and odometry reset
ODOMETRY_SKIPPED = 'odometry_skipped'   # the odometry did not integrate this stamp

Event = namedtuple('Event', ['kind', 'value', 'odometry', 'problem'], defaults=(False, None))
Event.__doc__ = (
    'Something an update tells beside its outputs: ``kind`` GAP (``value`` the '
    'inputs.Gap, ``odometry`` whether the odometry held its velocity across it), '
    'TIME_JUMP (the seconds it jumped back), ODOMETRY_SKIPPED (why), or the outcome of '
    'an update not published (``value`` its reason, ``problem`` the Update.kind of a '
    'DROPPED one; IGNORED only while no chain joint has come, with the names that came '
    'instead).')
_NO_EVENTS = ()

# The rejections that drop a JointState whole: its inputs (a URDF's axial joints too), odometry
# step and time-jump reset undone.  Kept are one WAITING, STALE or STALE_JOINTS (taken: the
# next message completes it) and one IGNORED (no chain joint; a URDF's axial joints count).
DROPPED_WHOLE = frozenset({DROPPED, OUTSIDE_GRID, UNDEFINED_FRAME, SINGULAR, NON_FINITE})
# The refusals at one shape of the core and of the physics models: outcome, end of the reason.
_AT_SHAPE = ((UndefinedFrame, UNDEFINED_FRAME, '; dropped'), (OutsideGrid, OUTSIDE_GRID,
                                                              '; dropped'),
             (SingularShape, SINGULAR, ''))

_Fields = namedtuple('Update', ['outcome', 'reason', 'kind', 'links', 'beta', 'world', 'poses',
                                'covariances', 'connection', 'power', 'kinetic_energy',
                                'pose_covariance', 'ground', 'events'],
                     defaults=(None,) * 12 + (_NO_EVENTS,))


class Update(_Fields):
    """
    The outcome of one JointState, built by keyword only.

    When published: ``links`` a LinkFrames of lists of (v_x, v_y, omega) per link
    (None for points not published), ``beta`` the (v_x, v_y, omega) of beta,
    ``world`` the world_outputs.Update or None, ``poses`` (publish.aggregate or
    tf.enabled) a LinkFrames of lists of (x, y, theta) relative to beta per link,
    or None, ``covariances`` (twist.covariance) a Covariances or None,
    ``connection`` (publish.connection) the (3, n) local connection A_beta or None,
    ``power`` (publish.power) r_dot^T M r_dot in W or None, ``kinetic_energy``
    (publish.kinetic_energy) 1/2 r_dot^T M_r r_dot in J or None,
    ``pose_covariance`` (with odometry) the pose covariance diagonal, grown over
    joint_states gaps, ``ground`` (a fixed URDF chain with tf.links its root)
    beta's (x, y, theta) in the plane frame of the URDF ground.  Otherwise the
    one-line ``reason`` and, when :data:`DROPPED`, the ``kind`` of problem
    (``'position'``, ``'stamp'``, ...).  ``events``: the :class:`Event` values of
    the update, in the order they happened.
    """

    __slots__ = ()

    # Spelled out, not **fields: a third of the time per update (a test holds it to _fields).
    def __new__(cls, *, outcome, reason=None, kind=None, links=None, beta=None, world=None,
                poses=None, covariances=None, connection=None, power=None, kinetic_energy=None,
                pose_covariance=None, ground=None, events=_NO_EVENTS):
        """Take the fields by name: ``Update(outcome=PUBLISHED, links=..., beta=...)``."""
        return tuple.__new__(cls, (outcome, reason, kind, links, beta, world, poses,
                                   covariances, connection, power, kinetic_energy,
                                   pose_covariance, ground, events))


Covariances = namedtuple('Covariances', ['links', 'beta', 'sigma_links', 'sigma_beta'])
Covariances.__doc__ = (
    'Body velocities and their covariances (twist.covariance): ``links`` a LinkFrames of '
    'lists of (v_x, v_y, omega) (None for points not published), ``beta`` that of beta, '
    '``sigma_links`` a LinkFrames of (N, 3, 3) arrays, ``sigma_beta`` (3, 3).')


def _all_finite(value):
    """Return True when every number in value (nested tuples, lists, arrays) is finite."""
    kind = type(value)
    if kind is list or kind is tuple:   # what the per-message twists and poses are
        if not value:
            return True
        first = value[0]
        # One sum for floats, or rows of floats: inf or nan anywhere shows (so would an
        # overflow, which bounded inputs cannot reach).
        try:
            if type(first) is float:
                return math.isfinite(sum(value))
            if (type(first) is tuple or type(first) is list) and first and \
                    type(first[0]) is float:
                return math.isfinite(sum(itertools.chain.from_iterable(value)))
        except TypeError:
            pass
        return all(map(_all_finite, value))
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, np.ndarray):
        return value.dtype.kind not in 'fc' or bool(np.isfinite(value).all())
    if isinstance(value, (list, tuple)):   # subclasses
        return all(map(_all_finite, value))
    return True   # None, str, bool, int: nothing to check


def non_finite(update):
    """
    Return the dotted name of the first output of an update with a non-finite number.

    Every field of :class:`Update` is walked, nested named tuples (the world
    outputs, LinkFrames) by field name, so an output added to either is
    checked without changing this function.  A huge sum counts as overflow.

    :param update: :class:`Update`
    :return: e.g. ``'world.pose'``, or None when every number is finite
    """
    for name, value in zip(update._fields, update):
        if value is None or type(value) is str:   # most fields of most updates
            continue
        if isinstance(value, tuple) and hasattr(type(value), '_fields'):   # by field name
            inner = non_finite(value)
            if inner is not None:
                return f'{name}.{inner}'
        elif not _all_finite(value):
            return name
    return None


def _describe(t, names, positions, velocities):
    """Name the input of a dropped update for the warning (values of at most 8 joints)."""
    values = ', '.join(f'{name}={float(p):.6g}' for name, p in list(zip(names, positions))[:8])
    rates = ', '.join(f'{float(v):.6g}' for v in list(velocities)[:8])
    return f'joint_states at {t:.9f} s ({values}' + (f'; velocities {rates}' if rates else '') \
        + ')'


def _planar_covariance(covariance):
    """
    Return the (x, y, yaw) block of a body twist's 6 x 6 covariance, or refuse it.

    :raises Rejected: :data:`DROPPED`, kind ``'covariance'``: not 36 finite numbers,
        a negative variance, or not symmetric positive semi-definite
    """
    sigma = planar_block(covariance) if len(covariance) == 36 else None
    if sigma is None or not np.all(np.isfinite(sigma)):
        problem = 'twist covariance must be 36 finite numbers'
    elif np.any(np.diag(sigma) < 0.0):
        problem = (f'negative variance in the twist covariance (x, y, yaw) diagonal '
                   f'{np.diag(sigma).tolist()}')
    else:
        # A covariance is symmetric positive semi-definite (up to rounding).
        scale = float(np.abs(sigma).max())
        if np.allclose(sigma, sigma.T, rtol=0.0, atol=1e-9 * scale) and not (
                scale > 0.0 and np.linalg.eigvalsh(sigma).min() < -1e-9 * scale):
            return sigma
        problem = (f'the twist covariance (x, y, yaw) block {sigma.tolist()} is not '
                   'symmetric positive semi-definite')
    raise Rejected(DROPPED, f'{problem}; the previous twist stays in use', 'covariance')


def _signed(flipped, names, positions, velocities):
    """Return positions and velocities negated for the joints in flipped."""
    def sign(values):
        if len(values) != len(names):
            return values   # the tracker drops the message and says why
        return [-v if name in flipped else v for name, v in zip(names, values)]
    return sign(positions), sign(velocities)


class Pipeline:
    """The input state of one config and the computation of each update."""

    def __init__(self, config, previous=None):
        """
        Start with no inputs, or with what ``previous`` knew of same-named joints.

        :param config: :class:`~planar_kinematics.pipeline.config.parameters.Config`
        :param previous: the :class:`Pipeline` of an earlier config, or None
        """
        self.config = config
        # URDF joints about -z (or along -x): the chain's alpha is -q.
        signs = zip(config.chain.joint_names, config.description.joint_signs)
        self._flipped = frozenset(name for name, sign in signs if sign < 0.0)
        self.inputs = InputTracker(config, None if previous is None else previous.inputs)
        # The planar covariance of the latest accepted body twist (twist.covariance).
        self.sigma_xi = np.zeros((3, 3)) if previous is None else previous.sigma_xi
        self.world = None
        if world_outputs.enabled(config):
            self.world = world_outputs.WorldOutputs(
                config, None if previous is None else previous.world)
        # Seconds by which the last JointState jumped back (inputs and odometry were
        # reset), else None.
        self.jumped = None
        self.gaps = GapDetector() if previous is None else previous.gaps
        self.gap = None   # the Gap the last JointState ended, else None
        # Odometry pose variance (x, y, yaw) grown over gaps since the last reset, and the
        # pose covariance diagonal (x, y, z, roll, pitch, yaw) it gives with
        # odometry.pose_covariance_diagonal: a new tuple whenever it changes.
        self.gap_variance = np.zeros(3) if previous is None else previous.gap_variance
        self.pose_covariance_diagonal = None
        self._set_pose_variance(self.gap_variance)
        # What every message asks of the config, looked up once.
        self._from_shape = config.twist.source == CONNECTION
        self._needs_twist = config.chain.mobile and not self._from_shape
        self._plain = self.world is None and not config.twist.covariance   # floats only
        self._points = tuple(point in config.publish.frames for point in POINTS)
        # chain.description urdf: mimic and axial joints, and the URDF frames' 6-D twists.
        self.urdf_inputs = None
        description = config.description.urdf
        if description is not None and (description.mimics or description.axial_joints):
            self.urdf_inputs = UrdfInputs(description, None if previous is None
                                          else previous.urdf_inputs)
        self._urdf_frames = description.frames if description is not None and \
            self._points[0] and config.publish.representation == BODY else None
        self._lift = None if self._urdf_frames is None else lift_matrices(self._urdf_frames)
        # TF's URDF root -> beta (a fixed chain): the ground's plane frame G^-1 in the fixed
        # frame, G = chain.base_pose (URDF joint 1)^-1.
        self._ground = None
        if config.tf_ground() is not None:
            self._ground = se2.inverse(se2.compose(
                config.chain.base_pose, se2.inverse(np.array(config.description.urdf.base_pose))))
        # Frames a quill moves along the axis: R^T n = the lift's angular column.
        self._after_quills = [] if self._urdf_frames is None else [
            (k, frame) for k, frame in enumerate(self._urdf_frames) if frame.axial]

    def body_twist(self, t, xi, covariance=None):
        """
        Take one body twist (v_x, v_y, omega) at t seconds.

        :param covariance: with twist.covariance, the message's row-major 6 x 6
            covariance (36 numbers), of which the (x, y, yaw) block is used
        :return: None, or the :class:`~planar_kinematics.pipeline.errors.Rejected`
            saying why it was dropped (kind ``'twist'`` or ``'covariance'``)
        """
        try:
            sigma = None
            if self.config.twist.covariance and covariance is not None:
                sigma = _planar_covariance(covariance)
            self.inputs.body_twist(t, xi)
        except Rejected as rejected:
            return rejected
        if sigma is not None:
            self.sigma_xi = sigma
        return None

    def time_jumped(self, t):
        """
        Time went back to t seconds (a clock jump): forget the inputs after it, reset odometry.

        Inputs stamped up to TIME_JUMP_TOLERANCE after t stay in use.
        """
        self.inputs.forget_after(t + TIME_JUMP_TOLERANCE)
        self.gaps.restart()
        if self.world is not None and self.world.odometry is not None:
            self.world.odometry.reset()
            self._set_pose_variance(np.zeros(3))

    def _odometry_state(self):
        odometry = None if self.world is None else self.world.odometry
        if odometry is None:
            return None
        return odometry, odometry.pose.copy(), odometry.stamp, odometry.xi

    def joint_state(self, t, names, positions, velocities):
        """
        Take one JointState at t seconds and return what to publish.

        One transaction: the message's inputs, the odometry step and the time-jump
        reset are kept together or, when it is dropped whole
        (:data:`DROPPED_WHOLE`), all undone here, whatever refused it.

        :param names: joint names
        :param positions: one per name
        :param velocities: one per name, or empty
        :return: :class:`Update`, with its :class:`Event` values; when
            :data:`PUBLISHED`, every number in it is finite
        """
        update = self._joint_state(t, names, positions, velocities)
        if update.outcome == PUBLISHED and self.gap is None and self.jumped is None and (
                update.world is None or update.world.skipped is None):
            return update   # most messages: nothing else to tell
        return update._replace(events=self._events(update, names))

    def _events(self, update, names):
        """Return the :class:`Event` values of an update, in the order they happened."""
        events = []
        if self.gap is not None:
            events.append(Event(GAP, self.gap, self.world is not None
                                and self.world.odometry is not None))
        if self.jumped is not None:
            events.append(Event(TIME_JUMP, self.jumped))
        if update.world is not None and update.world.skipped is not None:
            events.append(Event(ODOMETRY_SKIPPED, update.world.skipped))
        if update.outcome == IGNORED:
            if not self.inputs.has_r.any():
                # Until the chain's own joints come: another driver's beside them are normal.
                events.append(Event(IGNORED, foreign_names_text(
                    names, self.config.chain.joint_names)))
        elif update.outcome not in (PUBLISHED, SKIPPED):
            events.append(Event(update.outcome, update.reason, problem=update.kind))
        return tuple(events)

    def _joint_state(self, t, names, positions, velocities):
        """Take one JointState and return its :class:`Update`, without its events."""
        self.jumped = self.gap = None
        saved, axial = self._odometry_state(), None
        urdf_inputs = self.urdf_inputs
        if urdf_inputs is not None:
            axial = urdf_inputs.axial.copy()   # (stamp, q, rate) tuples: a copy suffices
            names, positions, velocities = urdf_inputs.take(t, names, positions, velocities)
        if self._flipped:
            positions, velocities = _signed(self._flipped, names, positions, velocities)
        try:
            update = self._take(t, names, positions, velocities, saved)
        except Rejected as rejected:
            if rejected.outcome in DROPPED_WHOLE:   # the next message starts from before it
                self.inputs.rollback()   # nothing to undo when the tracker refused it
                if saved is not None:
                    odometry, odometry.pose, odometry.stamp, odometry.xi = saved
                if axial is not None:
                    urdf_inputs.axial = axial
                self.jumped = None
            return Update(outcome=rejected.outcome, reason=rejected.reason, kind=rejected.kind)
        if saved is not None and update.outcome == PUBLISHED:
            self._grow_pose_variance(saved, update.world, self.jumped is not None)
            # The odometry's pose covariance diagonal, grown over the gaps it crossed.
            update = update._replace(pose_covariance=self.pose_covariance_diagonal)
        return update

    def _take(self, t, names, positions, velocities, saved):
        """Take the JointState into the inputs and return its update, or raise Rejected."""
        config, inputs = self.config, self.inputs
        inputs.joint_state(t, names, positions, velocities)
        if inputs.ignored:
            raise Rejected(IGNORED, 'names no chain joint')
        if inputs.jumped is not None:
            self.jumped = inputs.jumped
            self.gaps.restart()
            if saved is not None:
                saved[0].reset()
        self.gap = self.gaps.take(t, names)
        if not inputs.complete:
            raise Rejected(WAITING, _waiting(inputs))
        r_dot = inputs.r_dot_list
        stale = inputs.stale(config.joint_states.timeout)
        if stale:
            r_dot = self._stale_rates(stale, r_dot)
        table = config.body_frame.frame.table
        if table is not None and not table.contains(inputs.r_list):
            raise Rejected(OUTSIDE_GRID, f'{_describe(t, names, positions, velocities)}: the '
                                         'shape is outside the min_perturbation grid (+-'
                                         f'{table.extent} in every joint: '
                                         'body_frame.min_perturbation.range); dropped')
        xi = (0.0, 0.0, 0.0)
        if self._from_shape:
            xi = None   # from the shape: _compute
        elif self._needs_twist:
            xi = inputs.twist_at(t)
            if xi is None:
                raise Rejected(STALE, f'no body_twist within twist.timeout = '
                                      f'{config.twist.timeout} s')
        try:
            if self._plain:   # plain Python floats
                update = self._compute(t, xi, r_dot)
            else:
                with np.errstate(all='ignore'):
                    update = self._compute(t, xi, r_dot)
            bad = non_finite(update)
        except (UndefinedFrame, OutsideGrid, SingularShape) as error:
            # The virtual chassis near an isotropic moment or a U: every output reads beta;
            # physics.model table at a shape off its grid: it has no A there; the wheeled
            # model at a shape whose wheels do not fix xi: nothing to publish.
            outcome, end = next((o, e) for kind, o, e in _AT_SHAPE if isinstance(error, kind))
            raise Rejected(outcome, f'{_describe(t, names, positions, velocities)}: '
                                    f'{error}{end}') from None
        except (ArithmeticError, ValueError) as error:
            # A domain error (sin(inf), rect(1, -inf)) is one more non-finite result.
            bad = f'computation ({error})'
        if bad is not None:
            raise Rejected(NON_FINITE, f'{_describe(t, names, positions, velocities)}: the '
                                       f'kinematics gave a non-finite {bad}; dropped')
        return update

    def _stale_rates(self, stale, r_dot):
        """Return the joint rates with those of stale joints zero (hold_stale), or refuse them."""
        config, inputs = self.config, self.inputs
        if not config.joint_states.hold_stale:
            ages = ', '.join(f'{name} ({age:.3f} s old)' for name, age in stale)
            raise Rejected(STALE_JOINTS, f'stale joint_states of {ages}: older than '
                                         f'joint_states.timeout = {config.joint_states.timeout} s')
        r_dot = r_dot.copy()   # the tracker's list is never changed in place
        for name, _ in stale:
            r_dot[inputs.joint_index[name]] = 0.0
        return r_dot

    def _set_pose_variance(self, variance):
        """Take the gap variance (x, y, yaw) and the pose covariance diagonal it gives."""
        self.gap_variance = variance
        diagonal = list(self.config.odometry.pose_covariance_diagonal)
        for k, v in zip((0, 1, 5), variance.tolist()):
            diagonal[k] += v
        self.pose_covariance_diagonal = tuple(diagonal)

    def _grow_pose_variance(self, saved, update, restarted):
        """After a published update: start afresh, or grow the pose variance over a gap."""
        _, _, stamp, xi_held = saved
        if stamp is None or restarted:
            if self.gap_variance.any():   # the integration (re)started here: a reset
                self._set_pose_variance(np.zeros(3))
        elif self.gap is not None and update.skipped is None:
            missed_time = max(0.0, self.gap.end - self.gap.start - self.gap.period)
            ends = np.abs(np.vstack([xi_held, update.xi_beta]))   # (2, 3)
            speed = float(np.hypot(ends[:, 0], ends[:, 1]).max())
            turn = float(ends[:, 2].max())
            grown = np.array([speed, speed, turn]) * missed_time
            self._set_pose_variance(self.gap_variance + grown * grown)

    def _compute(self, t, xi, r_dot):
        """Return the Update of the current inputs at time t, not yet checked."""
        config, inputs = self.config, self.inputs
        body_frame = config.body_frame.frame
        r, rates = inputs.r_list, r_dot   # plain floats, never changed in place
        connection = config.physics.connection
        A = None
        # The one propagation of this message: every output below is read from it.
        if self._from_shape:
            # The physics model: xi_b = -A(r) r_dot from the shape-induced state.  The
            # one-configuration path refuses a shape the model's constraints do not fix.
            state = body_frame.state(r, rates)
            A = connection.local_connection_one(state)
            xi_b = body_velocity_from_shape(A, rates)
            state.add_base_twist(complex(xi_b[0], xi_b[1]), xi_b[2])
        else:
            state = body_frame.state(r, rates, xi, config.twist.input_frame)
        f, g, h = self._points
        proximal = state.twists('proximal') if f else None
        if self._urdf_frames is not None:
            proximal = self._urdf_twists(proximal)
        links = LinkFrames(proximal,
                           state.twists('medial') if g else None,
                           state.twists('distal') if h else None)
        beta = state.beta_twist()
        power = kinetic_energy = A_beta = None
        if connection is not None:
            power, kinetic_energy, A_beta = self._physics_outputs(state, rates, A)
        covariances = None
        if config.twist.covariance:
            # Before the world outputs; checked with everything else by non_finite().
            covariances = self._covariances(t, state, links, beta, A)
        poses = None
        if config.publish.aggregate or config.tf.enabled:
            # TF and link_twists_all carry these; joint_state checks them with the rest.
            poses = state.poses_in_beta()
        update = None
        if self.world is not None:
            update = self.world.update(t, state, poses)
            if self._urdf_frames is not None and update.jacobians is not None:
                # The URDF frames' 6-row Jacobians, L J.
                J_links, J_beta = update.jacobians
                update = update._replace(jacobians=(J_links._replace(f=self._lift @ J_links.f),
                                                    J_beta))
            if config.publish.representation != BODY:
                if update.twists is None:
                    return Update(outcome=SKIPPED, reason=f'odometry: {update.skipped}',
                                  world=update)
                xi_links, xi_beta = update.twists
                links = LinkFrames(*(None if x is None else x.tolist() for x in xi_links))
                beta = xi_beta.tolist()
        ground = None
        if self._ground is not None:
            ground = se2.compose(self._ground, state.beta_pose()).tolist()
        return Update(outcome=PUBLISHED, links=links, beta=beta, world=update, poses=poses,
                      covariances=covariances, connection=A_beta, power=power,
                      kinetic_energy=kinetic_energy, ground=ground)

    def _physics_outputs(self, state, rates, A):
        """
        Return (power, kinetic energy, A_beta) of one state, each None unless published.

        :param A: the local connection A(r) if the twist came from it, else None
        """
        config, connection = self.config, self.config.physics.connection
        power = kinetic_energy = A_beta = None
        if config.publish.power or config.publish.kinetic_energy:
            A, M = connection.metric(state)
            rates_array = np.array(rates)
            energy = float(rates_array @ M @ rates_array)
            if config.publish.power:
                power = energy
            else:
                kinetic_energy = 0.5 * energy
        if config.publish.connection:
            if A is None:
                A = connection.local_connection_one(state)
            A_beta = connection_in_body_frame(config.body_frame.frame, state, np.asarray(A))
        return power, kinetic_energy, A_beta

    def _urdf_twists(self, planar):
        """
        Return the 6-D twists of the chain links' URDF frames from their f_i's.

        urdf_frames.frame_twist for every frame at once: L (v_x, v_y, omega), plus
        the axial rate times the frame's axis column for frames after a quill.
        """
        with np.errstate(all='ignore'):   # non_finite() checks the result
            twists = np.einsum('nij,nj->ni', self._lift, np.array(planar))
            inputs = self.urdf_inputs
            if inputs is not None:
                for k, frame in self._after_quills:
                    twists[k, :3] += inputs.along(frame)[1] * self._lift[k, 3:, 2]
        return twists.tolist()

    def _covariances(self, t, state, links, beta, A=None):
        """Return the :class:`Covariances` of one update (A: its A in g_b, if computed)."""
        config, inputs = self.config, self.inputs
        fresh = inputs.xi is not None and abs(t - inputs.xi_time) <= config.twist.timeout
        # A twist assumed zero (twist.assume_zero) is taken as exact.
        sigma_xi = self.sigma_xi if fresh else np.zeros((3, 3))
        input_frame, sigma_in = config.twist.input_frame, None
        variance = inputs.r_dot_variance_list
        if self._from_shape:   # a table with a residual: xi_b = -A r_dot + its noise
            input_frame = 'base'
            sigma_in = config.physics.connection.input_covariance(state, variance, A)
        sigma_links, sigma_beta = covariance.covariances(
            config.body_frame.frame, state, sigma_xi, variance, input_frame,
            config.publish.frames, sigma_in)
        if self._urdf_frames is not None:
            # The URDF frames' 6 x 6 covariances, L Sigma L^T (the quills' rates exact).
            L = self._lift
            sigma_links = sigma_links._replace(f=L @ sigma_links.f @ L.transpose(0, 2, 1))
        return Covariances(links, beta, sigma_links, sigma_beta)


def frame_ids(config):
    """
    Return the header frame id of ``link_twists/<frame>`` and of ``body_frame/twist``.

    As the node sets them: the frame itself (with frame_prefix) for body
    velocities; for another representation, the reference frame (the odometry's
    world frame, else beta).

    :return: (dict link frame name -> frame id, beta's frame id)
    """
    prefix = config.frame_prefix
    beta = prefix + config.body_frame.name
    links = {frame: prefix + frame for _, _, frame in config.link_topics()}
    if config.publish.representation != BODY:
        reference = config.odometry.world_frame if config.odometry.enabled else beta
        return dict.fromkeys(links, reference), reference
    return links, beta


def _waiting(inputs):
    """Say which joints are missing; when they only lack rates, why the rates are missing."""
    missing = inputs.missing()
    text = f'waiting for joint_states of {missing}'
    if all(inputs.has_r_list[inputs.joint_index[name]] for name in missing):
        text += f': they have positions but no velocities; {RATES_PENDING}'
    return text

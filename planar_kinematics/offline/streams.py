"""
The streams a connection is measured from: joint states and a body's world poses or twists.

Conventions: a pose is (x, y, theta) of a chain frame in the world, a twist
(v_x, v_y, omega) is a body velocity in the frame itself; times are seconds
(a message's header stamp, or its bag time when the stamp is zero).

Every stream is read whole, sorted by time, cleaned of non-finite values and
of outliers (:func:`outliers`), and resampled at the joint states' stamps by a
local polynomial (:func:`local_polynomial`): a tricube-weighted quadratic fit
over a window of +-``window`` seconds around each stamp, whose value and first
derivative are the estimate.  The same fit gives the joint rates (a non-causal
estimate: no lag between the rates and the body velocity) and the world
velocity of the pose, so that both carry the same smoothing.  A stamp whose
window holds a gap of either stream (an interval longer than
:data:`GAP_FACTOR` times the stream's median period) or lacks samples on one
side has no estimate.  Headings are unwrapped before they are fitted.
"""

from collections import namedtuple
import math

import numpy as np
from planar_kinematics.core.body_frame import BodyFrame
from planar_kinematics.locomotion.errors import ArgumentError
from planar_kinematics.offline.bags import (BagError, connections_of, deserialize, JOINT_STATE,
                                            stamp_seconds, topic_name)
from planar_kinematics.pipeline.runtime.inputs import InputTracker

POSE_STAMPED = 'geometry_msgs/msg/PoseStamped'
POSE_COVARIANCE = 'geometry_msgs/msg/PoseWithCovarianceStamped'
ODOMETRY = 'nav_msgs/msg/Odometry'
TF_MESSAGE = 'tf2_msgs/msg/TFMessage'
TWIST_STAMPED = 'geometry_msgs/msg/TwistStamped'
TWIST_COVARIANCE = 'geometry_msgs/msg/TwistWithCovarianceStamped'
POSE_TYPES = (POSE_STAMPED, POSE_COVARIANCE, ODOMETRY, TF_MESSAGE)
TWIST_TYPES = (TWIST_STAMPED, TWIST_COVARIANCE)
GAP_FACTOR = 1.5     # an interval longer than this many median periods is a gap
OUTLIER_SCALE = 8.0  # a sample this many robust deviations off its neighbours' fit is dropped
BETA = 'beta'

# How the joint rates are obtained: the local polynomial of the positions (default), the
# JointState's velocity array, or the node's own per-message estimator (causal).
RATES = ('smoothed', 'recorded', 'node')

Stream = namedtuple('Stream', ['t', 'values'])
Stream.__doc__ = 'Samples over time: ``t`` (M,) increasing seconds, ``values`` (M, k).'
Samples = namedtuple('Samples', ['t', 'r', 'r_dot', 'xi'])
Samples.__doc__ = ('Aligned samples at joint-state stamps: ``t`` (M,), shapes ``r`` (M, n), '
                   'rates ``r_dot`` (M, n), body velocities ``xi`` (M, 3) of the fitted frame.')


def _time_of(stamp, timestamp):
    return stamp_seconds(stamp) if (stamp.sec or stamp.nanosec) else timestamp * 1e-9


def yaw_of(q):
    """Return the rotation about z of a quaternion (x, y, z, w), in rad."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _sorted_stream(t, values, width):
    """Return the finite samples as a :class:`Stream`, sorted by time, one per stamp."""
    t = np.asarray(t, dtype=float).reshape(-1)
    values = np.asarray(values, dtype=float).reshape(len(t), width)
    keep = np.isfinite(t) & np.all(np.isfinite(values), axis=1)
    t, values = t[keep], values[keep]
    order = np.argsort(t, kind='stable')
    t, values = t[order], values[order]
    later = np.diff(t, prepend=-np.inf) > 0.0   # the first of equal stamps (none: empty)
    return Stream(t[later], values[later])


def read_joint_states(reader, config, topic='/joint_states'):
    """
    Return (positions Stream (M, n), velocities Stream or None, messages) in chain order.

    Only JointStates naming every chain joint count; URDF joints about -z are
    negated as the node does.  Velocities are given when every such message
    carries a full, finite velocity array.

    :raises BagError: when the topic is missing or no message names every chain joint
    """
    joints = connections_of(reader, topic_name(topic), JOINT_STATE,
                            why=' (the joint states the connection is fitted from)')
    names = list(config.chain.joint_names)
    signs = np.array(config.description.joint_signs or [1.0] * len(names))
    t, r, r_dot, messages = [], [], [], []
    for connection, timestamp, data in reader.messages(connections=joints):
        msg = deserialize(connection, timestamp, data)
        index = {name: k for k, name in enumerate(msg.name)}
        if any(name not in index for name in names) or len(msg.position) != len(msg.name):
            continue
        k = [index[name] for name in names]
        t.append(_time_of(msg.header.stamp, timestamp))
        r.append(np.asarray(msg.position, dtype=float)[k] * signs)
        rates = np.asarray(msg.velocity, dtype=float)
        r_dot.append(rates[k] * signs if len(rates) == len(msg.name) else
                     np.full(len(names), np.nan))
        messages.append((t[-1], list(msg.name), np.asarray(msg.position, dtype=float),
                         rates))
    if not t:
        raise BagError(f'{reader.path}: no joint state on {topic_name(topic)} names every '
                       f'chain joint {names}')
    positions = _sorted_stream(t, r, len(names))
    rated = np.all(np.isfinite(r_dot))
    velocities = _sorted_stream(t, r_dot, len(names)) if rated else None
    return positions, velocities, messages


def read_poses(reader, topic, child=None):
    """
    Return the world poses (x, y, theta) on ``topic`` as a :class:`Stream`, theta unwrapped.

    PoseStamped, PoseWithCovarianceStamped, Odometry, or a TFMessage's transforms
    to ``child`` (its child_frame_id; None: the topic's only child frame).

    :raises BagError: for a missing topic, another type, or an ambiguous TF child
    """
    name = topic_name(topic)
    found = [c for c in reader.connections if c.topic == name]
    kinds = sorted({c.msgtype for c in found})
    if len(kinds) != 1 or kinds[0] not in POSE_TYPES:
        return _wrong_topic(reader, name, kinds, POSE_TYPES)
    kind = kinds[0]
    t, poses, children = [], [], set()
    for connection, timestamp, data in reader.messages(connections=found):
        msg = deserialize(connection, timestamp, data)
        if kind == TF_MESSAGE:
            for transform in msg.transforms:
                children.add(transform.child_frame_id)
                if child is None or transform.child_frame_id == child:
                    p, q = transform.transform.translation, transform.transform.rotation
                    t.append((_time_of(transform.header.stamp, timestamp),
                              transform.child_frame_id))
                    poses.append((p.x, p.y, yaw_of(q)))
            continue
        pose = msg.pose.pose if kind in (ODOMETRY, POSE_COVARIANCE) else msg.pose
        t.append((_time_of(msg.header.stamp, timestamp), None))
        poses.append((pose.position.x, pose.position.y, yaw_of(pose.orientation)))
    if kind == TF_MESSAGE:
        if child is None and len(children) > 1:
            raise BagError(f'{reader.path}: {name} carries transforms to several frames '
                           f'{sorted(children)}: name the pose frame (the TF child frame id)')
        if child is not None and child not in children:
            raise BagError(f'{reader.path}: {name} has no transform to {child!r} (its child '
                           f'frames: {sorted(children) or "none"})')
    stream = _sorted_stream([s for s, _ in t], poses, 3)
    return Stream(stream.t, np.column_stack([stream.values[:, :2],
                                             np.unwrap(stream.values[:, 2])]))


def read_twists(reader, topic):
    """
    Return the body twists (v_x, v_y, omega) on ``topic`` as a :class:`Stream`.

    :raises BagError: for a missing topic or another type
    """
    name = topic_name(topic)
    found = [c for c in reader.connections if c.topic == name]
    kinds = sorted({c.msgtype for c in found})
    if len(kinds) != 1 or kinds[0] not in TWIST_TYPES:
        return _wrong_topic(reader, name, kinds, TWIST_TYPES)
    t, xi = [], []
    for connection, timestamp, data in reader.messages(connections=found):
        msg = deserialize(connection, timestamp, data)
        twist = msg.twist.twist if kinds[0] == TWIST_COVARIANCE else msg.twist
        t.append(_time_of(msg.header.stamp, timestamp))
        xi.append((twist.linear.x, twist.linear.y, twist.angular.z))
    return _sorted_stream(t, xi, 3)


def _wrong_topic(reader, name, kinds, wanted):
    if not kinds:
        listing = ', '.join(sorted({c.topic for c in reader.connections})) or 'none'
        raise BagError(f'{reader.path}: no topic {name} (topics in the bag: {listing})')
    raise BagError(f'{reader.path}: topic {name} has type {", ".join(kinds)}, expected one of '
                   f'{", ".join(wanted)}')


def median_period(t):
    """Return the median interval of increasing stamps, or inf with fewer than two."""
    return float(np.median(np.diff(t))) if len(t) > 1 else math.inf


def local_polynomial(stream, at, window, degree=2, leave_out=False):
    """
    Fit a tricube-weighted polynomial around each time of ``at``: value and derivative.

    :param stream: the :class:`Stream` (M, k)
    :param at: (Q,) times; with ``leave_out`` they are the stream's own times
        and each fit leaves its own sample out (outlier detection)
    :param window: half-width in s
    :return: (value (Q, k), derivative (Q, k), ok (Q,)): ok where the window
        holds samples on both sides, enough of them and no gap
    """
    t, y = stream
    at = np.asarray(at, dtype=float)
    Q = len(at)
    lo = np.searchsorted(t, at - window, 'left')
    hi = np.searchsorted(t, at + window, 'right')
    width = int((hi - lo).max()) if Q and len(t) else 0
    if width == 0:
        return np.zeros((Q, y.shape[1])), np.zeros((Q, y.shape[1])), np.zeros(Q, bool)
    index = lo[:, None] + np.arange(width)                        # (Q, m)
    inside = index < hi[:, None]
    index = np.minimum(index, len(t) - 1)
    if leave_out:
        inside &= index != np.arange(Q)[:, None]
    tau = np.where(inside, (t[index] - at[:, None]) / window, 0.0)
    weight = np.where(inside, (1.0 - np.abs(tau) ** 3) ** 3, 0.0)
    V = tau[..., None] ** np.arange(degree + 1)                    # (Q, m, d + 1)
    N = np.einsum('qm,qma,qmb->qab', weight, V, V)
    b = np.einsum('qm,qma,qmk->qak', weight, V, y[index])
    count = inside.sum(axis=1)
    ends = (np.where(inside, tau, np.inf).min(axis=1) <= -0.5) & \
        (np.where(inside, tau, -np.inf).max(axis=1) >= 0.5)
    steps = np.diff(np.where(inside, t[index], np.nan), axis=1)   # nan outside
    gap = GAP_FACTOR * median_period(t)
    no_gap = ~np.any(steps > gap, axis=1)
    ok = (count >= degree + 2) & ends & no_gap
    N[~ok] = np.eye(degree + 1)
    coefficients = np.linalg.solve(N, b)                           # (Q, d + 1, k)
    return coefficients[:, 0], coefficients[:, 1] / window, ok


def outliers(stream, window, scale=OUTLIER_SCALE):
    """
    Return a mask of the samples that lie far off the fit of their neighbours.

    Each sample is compared with the local polynomial of the others around it;
    a residual beyond ``scale`` robust deviations (1.4826 times the median
    absolute residual) of its component marks it (a marker swap, a glitch).
    """
    value, _, ok = local_polynomial(stream, stream.t, window, leave_out=True)
    residual = np.abs(stream.values - value)
    deviation = 1.4826 * np.median(residual[ok], axis=0) if ok.any() else np.zeros(
        stream.values.shape[1])
    floor = 1e-9 * (1.0 + np.abs(stream.values).max(axis=0))
    return ok & np.any(residual > scale * np.maximum(deviation, floor), axis=1)


def cleaned(stream, window):
    """Return ``stream`` without its outliers (twice: a glitch can hide a smaller one)."""
    for _ in range(2):
        bad = outliers(stream, window)
        if not bad.any():
            break
        stream = Stream(stream.t[~bad], stream.values[~bad])
    return stream


def node_rates(config, messages, at):
    """
    Return the rates the node's own estimator gives at the stamps ``at`` (M, n).

    Every JointState goes through the node's
    :class:`~planar_kinematics.pipeline.runtime.inputs.InputTracker` in stamp order
    (whatever estimator ``joint_states.*`` chooses); a stamp it drops or leaves
    without a rate is nan.
    """
    tracker = InputTracker(config)
    rates = {}
    flipped = [s < 0.0 for s in (config.description.joint_signs or ())]
    index = {name: j for j, name in enumerate(config.chain.joint_names)}
    for t, names, positions, velocities in sorted(messages, key=lambda m: m[0]):
        if flipped:
            sign = np.array([-1.0 if name in index and flipped[index[name]] else 1.0
                             for name in names])
            positions = positions * sign
            velocities = velocities * sign if len(velocities) else velocities
        if tracker.joint_state(t, names, positions, velocities) is None and tracker.complete:
            rates[t] = list(tracker.r_dot_list)
    n = config.chain.n
    return np.array([rates.get(t, [math.nan] * n) for t in at], dtype=float).reshape(-1, n)


def frame_of(config, name):
    """
    Return the :class:`BodyFrame` of a chain frame by name: ``beta`` (or body_frame.name).

    Link frames are named as on ``link_twists/<frame>``: the link's name for its
    medial frame, ``<link>_proximal``, ``<link>_distal``.

    :raises ArgumentError: for a name that is no chain frame
    """
    if name in (BETA, config.body_frame.name):
        return config.body_frame.frame
    chain = config.chain
    for link in chain.link_names:
        for point in ('proximal', 'medial', 'distal'):
            if name == (link if point == 'medial' else f'{link}_{point}'):
                return BodyFrame.from_description(chain, 'link', link=link, point=point)
    raise ArgumentError('pose_frame', name, f'no chain frame: beta, {config.body_frame.name}, '
                        f'a link name ({", ".join(chain.link_names)}), or <link>_proximal, '
                        '<link>_distal')


def body_twist_of_poses(value, derivative):
    """Return the body velocity (v_x, v_y, omega) of world poses and their time derivative."""
    c, s = np.cos(value[:, 2]), np.sin(value[:, 2])
    x_dot, y_dot = derivative[:, 0], derivative[:, 1]
    return np.column_stack([c * x_dot + s * y_dot, -s * x_dot + c * y_dot, derivative[:, 2]])


def carried(config, r, r_dot, xi_p, pose_frame, target):
    """
    Return the body velocity of ``target`` from that of ``pose_frame`` (both BodyFrames).

    xi_b = Ad_p xi_p - v_p (the base's), then xi_target = Ad^-1 (xi_b + v_target):
    the notes' eq. (2.63) both ways, on the chain's own frames.
    """
    if pose_frame is target:
        return xi_p
    xi_b = pose_frame.xi_b_from_xi_beta(r, r_dot, xi_p)
    return target.xi_beta(r, r_dot, xi_b)

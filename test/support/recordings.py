"""
Synthetic motion-capture recordings of a swimmer whose connection is known.

A random smooth shape path (a Lissajous figure with slowly drifting phases,
so that every part of the shape box is crossed in many directions) is
followed for ``duration`` seconds; the body velocity of beta is the model's,
xi_beta = -A_beta(r) r_dot (``config.connection`` in ``config.body_frame``, or
a given function of r), integrated on exact SE(2) exponentials at 2 kHz.  The
recording holds the world pose of a chain frame at 100 Hz with 0.5 mm /
0.1 deg Gaussian noise (geometry_msgs/PoseStamped, or a TFMessage) and joint
positions at 50 Hz (no velocities), written with rosbags' writer.
"""

import math

import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.locomotion.connection import connection_in_body_frame
from support.tools import joint_state, split, TWIST_STAMPED, twist_stamped, TYPESTORE, write_bag

POSE_STAMPED = 'geometry_msgs/msg/PoseStamped'
TF_MESSAGE = 'tf2_msgs/msg/TFMessage'
ODOMETRY = 'nav_msgs/msg/Odometry'
POSE_COVARIANCE = 'geometry_msgs/msg/PoseWithCovarianceStamped'
INTEGRATION_RATE = 2000.0


def shape_path(n, duration, low, high, seed):
    """
    Return r(t), r_dot(t) functions of a smooth path inside the box [low, high]^n.

    r_j = c_j + h_j sin(w_j t + p_j + a_j sin(v_j t)): incommensurate
    frequencies, phases that drift so the path does not repeat.
    """
    rng = np.random.default_rng(seed)
    low, high = np.broadcast_to(low, (n,)).astype(float), np.broadcast_to(high, (n,)).astype(float)
    c, h = 0.5 * (low + high), 0.5 * (high - low)
    w = rng.uniform(0.9, 1.6, n) * 2 * math.pi / 6.0
    p = rng.uniform(-math.pi, math.pi, n)
    a, v = rng.uniform(0.8, 1.6, n), rng.uniform(0.05, 0.12, n) * 2 * math.pi

    def r(t):
        t = np.asarray(t, dtype=float)[..., None]
        return c + h * np.sin(w * t + p + a * np.sin(v * t))

    def r_dot(t):
        t = np.asarray(t, dtype=float)[..., None]
        return h * np.cos(w * t + p + a * np.sin(v * t)) * (w + a * v * np.cos(v * t))
    return r, r_dot


def model_connection(config):
    """Return A_beta(r) (..., 3, n) of the config's physics model in its body frame."""
    def A_beta(r):
        A = config.connection.local_connection(r)
        return connection_in_body_frame(config.body_frame, r, A)
    return A_beta


def integrated(xi, dt):
    """
    Return the poses (K + 1, 3) of g_{k+1} = g_k exp(xi_k dt) from the identity.

    Vectorised: the headings add up, and each step's displacement exp(xi_k dt)
    (v dt times (sin(w dt) / (w dt), (1 - cos(w dt)) / (w dt)) turned) is
    carried into the world by the heading before it.
    """
    w = xi[:, 2] * dt
    theta = np.concatenate([[0.0], np.cumsum(w)])
    small = np.abs(w) < 1e-8
    safe = np.where(small, 1.0, w)
    a = np.where(small, 1.0 - w * w / 6.0, np.sin(safe) / safe)
    b = np.where(small, w / 2.0, (1.0 - np.cos(safe)) / safe)
    v = (xi[:, 0] + 1j * xi[:, 1]) * dt * (a + 1j * b)
    z = np.concatenate([[0.0], np.cumsum(np.exp(1j * theta[:-1]) * v)])
    return np.column_stack([z.real, z.imag, theta])


def world_poses(config, A_beta, r, r_dot, duration, frame=None):
    """
    Return (t (K,), poses (K, 3)) of ``frame`` (a BodyFrame; None: beta) at 2 kHz.

    beta from the identity by the midpoint rule on SE(2) exponentials.
    """
    K = int(round(duration * INTEGRATION_RATE))
    t = np.arange(K + 1) / INTEGRATION_RATE
    middle = 0.5 * (t[1:] + t[:-1])
    xi = -np.einsum('kij,kj->ki', A_beta(r(middle)), r_dot(middle))
    beta = integrated(xi, 1.0 / INTEGRATION_RATE)
    if frame is None or frame is config.body_frame:
        return t, beta
    shapes = r(t)
    g_b = se2.compose(beta, se2.inverse(config.body_frame.beta(shapes)))
    return t, se2.compose(g_b, frame.beta(shapes))


def pose_message(t, pose, frame_id='world'):
    """Return a rosbags PoseStamped of a planar pose (x, y, theta)."""
    types = TYPESTORE.types
    sec, nanosec = split(t)
    return types[POSE_STAMPED](
        header=types['std_msgs/msg/Header'](
            stamp=types['builtin_interfaces/msg/Time'](sec=sec, nanosec=nanosec),
            frame_id=frame_id),
        pose=types['geometry_msgs/msg/Pose'](
            position=types['geometry_msgs/msg/Point'](x=pose[0], y=pose[1], z=0.0),
            orientation=types['geometry_msgs/msg/Quaternion'](
                x=0.0, y=0.0, z=math.sin(pose[2] / 2), w=math.cos(pose[2] / 2))))


def odometry_message(t, pose, covariance=False, frame_id='world'):
    """Return a rosbags nav_msgs/Odometry (or PoseWithCovarianceStamped) of a planar pose."""
    types = TYPESTORE.types
    stamped = pose_message(t, pose, frame_id)
    with_covariance = types['geometry_msgs/msg/PoseWithCovariance'](
        pose=stamped.pose, covariance=np.zeros(36))
    if covariance:
        return types[POSE_COVARIANCE](header=stamped.header, pose=with_covariance)
    twist = types['geometry_msgs/msg/TwistWithCovariance'](
        twist=types['geometry_msgs/msg/Twist'](
            linear=types['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0),
            angular=types['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0)),
        covariance=np.zeros(36))
    return types[ODOMETRY](header=stamped.header, child_frame_id='body', pose=with_covariance,
                           twist=twist)


def tf_message(t, pose, child, parent='world'):
    """Return a rosbags TFMessage with one transform parent -> child of a planar pose."""
    types = TYPESTORE.types
    sec, nanosec = split(t)
    transform = types['geometry_msgs/msg/TransformStamped'](
        header=types['std_msgs/msg/Header'](
            stamp=types['builtin_interfaces/msg/Time'](sec=sec, nanosec=nanosec),
            frame_id=parent),
        child_frame_id=child,
        transform=types['geometry_msgs/msg/Transform'](
            translation=types['geometry_msgs/msg/Vector3'](x=pose[0], y=pose[1], z=0.0),
            rotation=types['geometry_msgs/msg/Quaternion'](
                x=0.0, y=0.0, z=math.sin(pose[2] / 2), w=math.cos(pose[2] / 2))))
    return types[TF_MESSAGE](transforms=[transform])


def recording(path, config, duration, low, high, seed=0, A_beta=None, frame=None,
              pose_noise=(5e-4, math.radians(0.1)), pose_rate=100.0, joint_rate=50.0,
              pose_topic='/mocap/pose', tf_child=None, start=50.0, joint_offset=0.003,
              drop=None, glitches=(), twist_topic=None, origin=(0.0, 0.0, 0.0),
              pose_type=POSE_STAMPED):
    """
    Write a synthetic recording; return its path.

    :param A_beta: the connection to follow (default: the config's model)
    :param frame: the BodyFrame whose pose is recorded (default beta)
    :param tf_child: write a TFMessage to this child frame id instead of PoseStamped
    :param pose_type: PoseStamped, Odometry or PoseWithCovarianceStamped (without tf_child)
    :param joint_offset: the joint states' clock offset from the poses' (s)
    :param drop: a function of time, True where neither stream has a message (a gap)
    :param origin: the world pose of beta at the start
    :param glitches: indices of pose messages moved by 5 cm and 5 deg (marker swaps)
    :param twist_topic: write beta's body twists (TwistStamped, same noise per second of
        the pose's over 0.1 s) there instead of poses
    """
    n = config.chain.n
    r, r_dot = shape_path(n, duration, low, high, seed)
    connection = A_beta or model_connection(config)
    t, poses = world_poses(config, connection, r, r_dot, duration, frame)
    poses = se2.compose(np.asarray(origin, dtype=float), poses)
    rng = np.random.default_rng(seed + 1000)
    records = []
    step = int(round(INTEGRATION_RATE / pose_rate))
    glitches = set(glitches)
    for m, k in enumerate(range(0, len(t), step)):
        if drop is not None and drop(t[k]):
            continue
        noise = rng.normal(0.0, 1.0, 3) * np.array([pose_noise[0], pose_noise[0], pose_noise[1]])
        if twist_topic is not None:
            xi = -connection(r(t[k])) @ r_dot(t[k]) + noise / 0.1
            records.append((start + t[k], (twist_topic, TWIST_STAMPED, start + t[k],
                                           twist_stamped(start + t[k], xi))))
            continue
        noisy = poses[k] + noise + (np.array([0.05, 0.0, math.radians(5.0)]) if m in glitches
                                    else 0.0)
        noisy[2] = math.atan2(math.sin(noisy[2]), math.cos(noisy[2]))   # as mocap sends it
        if tf_child:
            kind, msg = TF_MESSAGE, tf_message(start + t[k], noisy, tf_child)
        elif pose_type == POSE_STAMPED:
            kind, msg = pose_type, pose_message(start + t[k], noisy)
        else:
            kind, msg = pose_type, odometry_message(start + t[k], noisy,
                                                    pose_type == POSE_COVARIANCE)
        records.append((start + t[k], (pose_topic, kind, start + t[k], msg)))
    for tj in np.arange(joint_offset, duration - 1e-9, 1.0 / joint_rate):
        if drop is not None and drop(tj):
            continue
        records.append((start + tj, ('/joint_states', 'sensor_msgs/msg/JointState',
                                     start + tj, joint_state(start + tj,
                                                             config.chain.joint_names,
                                                             r(tj)))))
    records.sort(key=lambda item: item[0])
    return write_bag(path, [record for _, record in records])


def model_table(config, axes, A_beta=None):
    """Return the model's A_beta on the grid of ``axes``: (3, n, K, ..., K)."""
    grid = np.stack(np.meshgrid(*axes, indexing='ij'), axis=-1)
    A = (A_beta or model_connection(config))(grid)                # (K, ..., K, 3, n)
    return np.moveaxis(np.moveaxis(A, -2, 0), -1, 1)

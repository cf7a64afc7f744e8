"""
The URDF's own frames riding on the planar chain: their 6-D twists and 3-D poses.

Pure Python and numpy (no rclpy).  Twists are
(v_x, v_y, v_z, w_x, w_y, w_z): a frame's body velocity in its own axes, as
pinocchio's ``getFrameVelocity(..., LOCAL)`` gives it.  A URDF frame sits at
C = (R, p) in the lift of its chain link's f_i (z along the plane's axis n,
:mod:`~planar_kinematics.pipeline.description.urdf_plane`), and the lift of f_i moves with
f_i's planar body velocity (v_x, v_y, omega) plus, along n, the rates of the
axial joints before it (a SCARA's quill).  Hence, with u = (v_x, v_y, a) and
w = (0, 0, omega): the frame's angular velocity is R^T w and its linear one
R^T (u + w x p).

:class:`UrdfInputs` also fills mimic joints from their leaders before the
chain sees a JointState, q = multiplier q_leader + offset (its rate
multiplier q_dot_leader), as robot_state_publisher does.
"""

import math

import numpy as np


def frame_twist(frame, xi, axial_rate=0.0):
    """
    Return a URDF frame's body velocity (v_x, v_y, v_z, w_x, w_y, w_z) in its axes.

    :param frame: :class:`~planar_kinematics.pipeline.description.urdf.LinkFrame`
    :param xi: the planar body velocity (v_x, v_y, omega) of its chain link's f_i
    :param axial_rate: the frame's rate along the plane's axis (m/s)
    """
    R, (px, py, _) = frame.rotation, frame.position
    vx, vy, w = xi
    u = (vx - w * py, vy + w * px, axial_rate)   # u + w x p, in the lift of f_i
    return (R[0][0] * u[0] + R[1][0] * u[1] + R[2][0] * u[2],
            R[0][1] * u[0] + R[1][1] * u[1] + R[2][1] * u[2],
            R[0][2] * u[0] + R[1][2] * u[1] + R[2][2] * u[2],
            R[2][0] * w, R[2][1] * w, R[2][2] * w)


def lift_matrix(frame):
    """
    Return L (6, 3): a URDF frame's 6-D twist from its f_i's planar one, L (v_x, v_y, omega).

    :func:`frame_twist` as a matrix (without the axial rate): for the
    covariances, L Sigma L^T, and the Jacobians, L J.
    """
    R, (px, py, _) = np.array(frame.rotation), frame.position
    L = np.zeros((6, 3))
    L[:3, 0], L[:3, 1] = R[0], R[1]            # R^T e_x, R^T e_y: rows of R
    L[:3, 2] = R.T @ np.array([-py, px, 0.0])  # R^T (e_z x p)
    L[3:, 2] = R[2]                            # R^T e_z
    return L


def lift_matrices(frames):
    """Return the (N, 6, 3) :func:`lift_matrix` of every chain link's URDF frame."""
    return np.stack([lift_matrix(frame) for frame in frames])


def frame_pose(frame, planar, axial_position=0.0):
    """
    Return a URDF frame's pose as (translation (x, y, z), quaternion (x, y, z, w)).

    :param planar: the pose (x, y, theta) of its chain link's f_i in some planar
        frame, whose lift (z along the plane's axis) the result is in
    :param axial_position: the sum of the axial joints' sign q before the frame
    """
    x, y, theta = planar
    c, s = math.cos(theta), math.sin(theta)
    R, (px, py, pz) = frame.rotation, frame.position
    translation = (x + c * px - s * py, y + s * px + c * py, pz + axial_position)
    rows = [[c * R[0][k] - s * R[1][k] for k in range(3)],
            [s * R[0][k] + c * R[1][k] for k in range(3)],
            list(R[2])]
    return translation, quaternion(rows)


def pose_in_frame(frame, planar):
    """
    Return the lift of a planar pose in a URDF frame, C^-1 lift(planar): (translation, quaternion).

    The inverse of :func:`frame_pose` (without axial motion): e.g. beta in the
    URDF root's frame, from beta's planar pose in the root's chain link's frame.
    """
    x, y, theta = planar
    c, s = math.cos(theta), math.sin(theta)
    R, p = np.array(frame.rotation), np.array(frame.position)
    Rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    rotation = R.T @ Rz
    return tuple((R.T @ (np.array([x, y, 0.0]) - p)).tolist()), quaternion(rotation.tolist())


def quaternion(R):
    """Return the unit quaternion of a rotation matrix (rows) as (x, y, z, w)."""
    trace = R[0][0] + R[1][1] + R[2][2]
    if trace > 0.0:
        k = 0.5 / math.sqrt(trace + 1.0)
        return ((R[2][1] - R[1][2]) * k, (R[0][2] - R[2][0]) * k, (R[1][0] - R[0][1]) * k,
                0.25 / k)
    i = max(range(3), key=lambda a: R[a][a])
    j, m = (i + 1) % 3, (i + 2) % 3
    k = math.sqrt(max(0.0, 1.0 + R[i][i] - R[j][j] - R[m][m])) * 2.0
    q = [0.0, 0.0, 0.0]
    q[i] = 0.25 * k
    q[j] = (R[j][i] + R[i][j]) / k
    q[m] = (R[m][i] + R[i][m]) / k
    return q[0], q[1], q[2], (R[m][j] - R[j][m]) / k


class UrdfInputs:
    """
    What a JointState says of a URDF's joints that are not shape variables.

    Mimic joints are filled from their leaders; axial joints keep their latest
    position and rate (from the velocity field, else a backward difference of
    positions; 0 until known).
    """

    def __init__(self, description, previous=None):
        """
        Start from nothing, or from what ``previous`` knew.

        :param description: :class:`~planar_kinematics.pipeline.description.urdf.UrdfChain`
        """
        self.mimics = description.mimics
        self.signs = dict(description.axial_joints)
        known = {} if previous is None else previous.axial
        self.axial = {name: known.get(name, (None, 0.0, 0.0)) for name in self.signs}

    def take(self, t, names, positions, velocities):
        """Return (names, positions, velocities) with the mimic joints filled in."""
        if self.mimics:
            names, positions, velocities = self._mimic(names, positions, velocities)
        if self.signs:
            self._axial(t, names, positions, velocities)
        return names, positions, velocities

    def _mimic(self, names, positions, velocities):
        index = {name: k for k, name in enumerate(names)}
        names, positions = list(names), list(positions)
        rates = list(velocities) if len(velocities) == len(index) else None
        for mimic in self.mimics:
            k = index.get(mimic.leader)
            if k is None or mimic.joint in index or k >= len(positions):
                continue
            index[mimic.joint] = len(names)   # a mimic of this mimic follows it
            names.append(mimic.joint)
            positions.append(mimic.multiplier * positions[k] + mimic.offset)
            if rates is not None:
                rates.append(mimic.multiplier * rates[k])
        return names, positions, velocities if rates is None else rates

    def _axial(self, t, names, positions, velocities):
        for k, name in enumerate(names):
            if name not in self.signs or k >= len(positions):
                continue
            q = float(positions[k])
            stamp, last, _ = self.axial[name]
            if k < len(velocities) and math.isfinite(velocities[k]):
                rate = float(velocities[k])
            elif stamp is not None and t > stamp:
                rate = (q - last) / (t - stamp)
            else:
                rate = 0.0
            if math.isfinite(q) and math.isfinite(rate):
                self.axial[name] = (t, q, rate)

    def along(self, frame):
        """Return (position, rate) of a frame along the plane's axis: its axial joints' sum."""
        position = rate = 0.0
        for name, sign in frame.axial:
            _, q, q_dot = self.axial[name]
            position += sign * q
            rate += sign * q_dot
        return position, rate

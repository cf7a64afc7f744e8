"""
The plane of a URDF's movable joints, and every link frame projected onto it.

Pure Python and numpy (no rclpy), for :mod:`~planar_kinematics.pipeline.description.urdf`.
The plane is perpendicular to the common axis n of the revolute joints, taken
in the root link's frame after composing every origin at zero position.  The
**plane frame** P has its z along n and x along the projection of the root's
first axis (x, else y) that is not along n.  A frame (R, p) of the root
projects to the planar pose (x, y, theta) of P^T p and of the heading of its
axis most nearly in the plane (x first); its lift, the 3-D frame of a planar
pose, is P Rz(theta) at (x, y, 0) in P.  Motions of a planar chain (turns about
n, slides in the plane) and along n (a SCARA's quill) keep every link's axes'
components along n, so each URDF link keeps one pose C in the lift of its
chain link's proximal frame f_i: that is how the 3-D frames ride on the chain.
"""

from dataclasses import dataclass
import math

import numpy as np

from planar_kinematics.core.chain import PRISMATIC, REVOLUTE
from planar_kinematics.pipeline.description import urdf_tree
from planar_kinematics.pipeline.description.urdf_tree import relative
from planar_kinematics.pipeline.errors import DescriptionError

TOLERANCE = 1e-6   # metres or radians: how far a planar quantity may be from exact
AXIAL = 'axial'    # a prismatic joint along n: not a chain joint, its rate is along n
URDF_TYPES = {'revolute': REVOLUTE, 'continuous': REVOLUTE, 'prismatic': PRISMATIC}


@dataclass(frozen=True)
class Movable:
    """
    A movable joint of the spine: its chain kind, sign and (prismatic) direction.

    ``kind`` is ``revolute``, ``prismatic`` (in the plane) or :data:`AXIAL`;
    ``sign`` +1 or -1: the chain's value is sign q (a revolute turning about -n,
    an axial joint sliding along -n, a prismatic one whose direction is taken
    backwards); ``angle`` a prismatic joint's direction in its child's zero-pose
    proximal frame (rad, within +-pi/2).
    """

    joint: object
    kind: str
    sign: float
    angle: float = 0.0


def _root_axis(n):
    """Return the root's axis (x, y or z) most nearly along n."""
    return int(np.argmax(np.abs(n)))


def _refuse_type(joint):
    raise DescriptionError(f'joint {joint.name!r}: type {joint.type!r} is not planar serial '
                           '(revolute, continuous or prismatic)')


def common_axis(movable, poses, root):
    """
    Return n, the unit common axis of the revolute joints in the root's frame, or refuse.

    Its sign makes it point along the root axis it is nearest (+z for a chain
    about z or -z).  Without revolute joints, n is the first of the joints' own z
    axes, then of the root's axes (z, y, x), to which every prismatic one is
    perpendicular or parallel.
    """
    first, n = None, None
    for joint in movable:
        if joint.type not in URDF_TYPES:
            _refuse_type(joint)
        local, shown = urdf_tree.axis(joint)
        if URDF_TYPES[joint.type] != REVOLUTE:
            continue
        a = poses[joint.child][0] @ local
        if n is None:
            first, n = joint, a if a[_root_axis(a)] > 0.0 else -a
        elif np.linalg.norm(np.cross(a, n)) > TOLERANCE:
            raise DescriptionError(
                f'joint {joint.name!r}: {joint.type} axis {shown} is not parallel to joint '
                f"{first.name!r}'s: not planar (in root link {root!r} they turn about "
                f'{_vector(a)} and {_vector(n)})')
    if n is not None:
        return n
    # Prismatic joints alone: the first of the joint frames' z axes, then the root's
    # axes (z, y, x), perpendicular to every direction.
    directions = [poses[j.child][0] @ urdf_tree.axis(j)[0] for j in movable]
    candidates = [poses[j.child][0][:, 2] for j in movable] + [np.eye(3)[k] for k in (2, 1, 0)]
    for c in candidates:
        # Each one in the plane or (a quill) along its axis.
        if all(abs(d @ c) <= TOLERANCE or np.linalg.norm(np.cross(d, c)) <= TOLERANCE
               for d in directions):
            return c if c[_root_axis(c)] > 0.0 else -c
    raise DescriptionError(f'joints {[j.name for j in movable]}: prismatic axes in root link '
                           f'{root!r} that span space: not planar')


def _vector(a):
    return '(' + ', '.join(urdf_tree.show(v) for v in a) + ')'


def plane_frame(n):
    """Return P (3, 3): columns x_P, y_P = n x x_P, n."""
    for e in np.eye(3):
        x = e - (e @ n) * n
        if np.linalg.norm(x) > 0.5:
            x = x / np.linalg.norm(x)
            return np.column_stack([x, np.cross(n, x), n])
    raise AssertionError('unreachable: n is a unit vector')


def project(P, frame):
    """Return the planar pose (x, y, theta) of a root frame (R, p) and its height along n."""
    R, p = frame
    q = P.T @ p
    columns = P.T @ R                # the frame's axes in P
    k = min(range(3), key=lambda c: (round(abs(columns[2, c]), 9), c))
    heading = math.atan2(columns[1, k], columns[0, k])
    return np.array([q[0], q[1], heading]), float(q[2])


def lift(P, planar):
    """Return the 3-D frame (R, p) in the root of a planar pose (x, y, theta) in P."""
    x, y, theta = planar
    c, s = math.cos(theta), math.sin(theta)
    Rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return P @ Rz, P @ np.array([x, y, 0.0])


def on_link(P, planar, frame):
    """Return C = lift(planar)^-1 frame: a root frame's pose in the lift of a planar pose."""
    return relative(lift(P, planar), frame)


def planar_relative(a, b):
    """Return a^-1 b of two planar poses (x, y, theta)."""
    c, s = math.cos(a[2]), math.sin(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    return np.array([c * dx + s * dy, -s * dx + c * dy, _wrap(b[2] - a[2])])


def _wrap(angle):
    return math.atan2(math.sin(angle), math.cos(angle))


def classify(joint, poses, P, child_planar):
    """
    Return the :class:`Movable` of a spine joint, or refuse a prismatic one out of the plane.

    :param child_planar: the planar pose of the joint's child link at zero
    """
    local, shown = urdf_tree.axis(joint)
    n = P[:, 2]
    a = poses[joint.child][0] @ local
    if URDF_TYPES[joint.type] == REVOLUTE:
        return Movable(joint, REVOLUTE, 1.0 if a @ n > 0.0 else -1.0)
    along = float(a @ n)
    if abs(abs(along) - 1.0) <= TOLERANCE:
        return Movable(joint, AXIAL, 1.0 if along > 0.0 else -1.0)
    if abs(along) > TOLERANCE:
        degrees = math.degrees(math.acos(max(-1.0, min(1.0, along))))
        raise DescriptionError(f'joint {joint.name!r}: prismatic axis {shown} is neither in the '
                               f'plane nor along its axis {_vector(n)} (it makes '
                               f'{urdf_tree.show(degrees)} degrees with it): not planar')
    d = P.T @ a
    angle = _wrap(math.atan2(d[1], d[0]) - child_planar[2])
    if abs(angle) > 0.5 * math.pi + TOLERANCE:
        return Movable(joint, PRISMATIC, -1.0, _wrap(angle + math.pi))
    return Movable(joint, PRISMATIC, 1.0, angle)

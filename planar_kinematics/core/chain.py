"""
Serial planar chains: description, forward kinematics, body-velocity Jacobians.

Conventions (Hatton & Choset, ch. 2, with joints anywhere in the plane):

- Links 1..N run proximal (tail) to distal (head).  Link i carries a proximal
  frame f_i (the frame of the joint that precedes it: a URDF link frame), and
  the pose P_i = (x_i, y_i, theta_i) of its distal joint's frame in f_i
  (``joint_origins``; the seeds' P_i = (l_i, 0, 0)).  Its segment runs from
  the joint at f_i to the joint at P_i, at angle phi_i = atan2(y_i, x_i) in f_i,
  of length l_i = hypot(x_i, y_i) (0 for two joints at one point, phi_i = 0);
  the last link's segment lies along its proximal x axis (phi = 0), of length
  ``link_lengths[-1]`` > 0.  The medial and
  distal frames lie on the segment with x along it:
  g_i = f_i (0, 0, phi_i) (l_i/2, 0, 0) and h_i = f_i (0, 0, phi_i) (l_i, 0, 0).
- A joint joins link k to link k+1 at f_k P_k.  Revolute: f_{k+1} = f_k P_k (0, 0, alpha_k),
  i.e. link k+1 is rotated by +alpha_k about the joint's z.  Prismatic:
  f_{k+1} = f_k P_k (delta_k cos a_k, delta_k sin a_k, 0), sliding at the
  angle a_k (``prismatic_angles``, default 0) in the joint's frame.  With the
  seeds' layout these are f_{k+1} = h_k (0, 0, alpha_k) and h_k (delta_k, 0, 0).
- ``mobile``: N-1 joints, Q = SE(2) x M.  Poses are relative to the base link's
  medial frame g_b, and the input is its body velocity xi_b.
- ``fixed``: N joints; joint 1 sits at ``base_pose`` and carries f_1
  (f_1 = base_pose (0, 0, alpha_1) or base_pose (delta_1 cos a_1, delta_1 sin a_1, 0)),
  joint k > 1 joins link k-1 to link k.  Poses are in the fixed frame.
- Jacobian columns: mobile ``[xi_b (v_x, v_y, omega), r_dot_1 .. r_dot_n]`` (3 + n),
  fixed ``[r_dot_1 .. r_dot_n]`` (n).  Rows are body velocities (v_x, v_y, omega).

Indices in the API are 0-based (link 0 is the notes' link 1); ``joint_origins[i]``
is P_i of link i (i < N - 1), ``prismatic_angles[j]`` belongs to joint j as
``joint_types[j]`` does.  Arrays of joint values ``r`` have shape ``(..., n)``;
link poses and twists ``(..., N, 3)``.

This module is the description and the readable formulation in the notes'
notation: :meth:`Chain.compose_frames` (forward kinematics by composition) and
:meth:`Chain.jacobians` (the iterative Jacobians, eq. 2.37).  The fast paths
(:meth:`Chain.forward_kinematics`, :meth:`Chain.body_velocities`,
:meth:`Chain.propagate`) run on precomputed tables in
:mod:`planar_kinematics.core.kernels`; property tests hold them equal.
"""

from collections import namedtuple
import math
import numbers

import numpy as np

from planar_kinematics.core import se2
from planar_kinematics.core.errors import ChainError
from planar_kinematics.core.kernels import Kernels
from planar_kinematics.core.threads import single_threaded_blas

REVOLUTE = 'revolute'
PRISMATIC = 'prismatic'
JOINT_TYPES = (REVOLUTE, PRISMATIC)
MOBILE = 'mobile'
FIXED = 'fixed'
BASES = (MOBILE, FIXED)
POINTS = ('proximal', 'medial', 'distal')

LinkFrames = namedtuple('LinkFrames', ['f', 'g', 'h'])
LinkFrames.__doc__ = 'Per-link proximal (f), medial (g) and distal (h) frames, each (..., N, 3).'


def _is_list(values):
    return isinstance(values, (list, tuple, np.ndarray))


def finite_array(field, values, length=None, positive=False):
    """
    Return ``values`` as a 1-D float array of finite numbers, or refuse it naming ``field``.

    :param length: the number of values required, or None for any
    :param positive: whether each value must be > 0
    :raises ChainError: ``<field> ...: <what is wrong>``
    """
    try:
        if not _is_list(values):
            raise TypeError
        array = np.array(values, dtype=float)
        if array.ndim != 1:
            raise TypeError
    except (TypeError, ValueError):
        raise ChainError(f'{field} = {values!r}: expected a list of numbers') from None
    if length is not None and array.size != length:
        raise ChainError(f'{field} has {array.size} values, expected {length}')
    for k, value in enumerate(array):
        if not math.isfinite(value):
            raise ChainError(f'{field}[{k}] = {value}: must be finite')
        if positive and value <= 0.0:
            raise ChainError(f'{field}[{k}] = {value}: must be positive')
    return array


def _is_empty(values):
    return values is None or (_is_list(values) and len(values) == 0)


def _link_masses(link_masses, link_lengths, N):
    """Return the N link masses, >= 0 with a positive total (default: the lengths)."""
    if link_masses is None or (_is_list(link_masses) and len(link_masses) == 0):
        return link_lengths.copy()
    # A URDF link without <inertial> is massless: zeros, but not all of them.
    link_masses = finite_array('chain.link_masses', link_masses, N, positive=False)
    for k, mass in enumerate(link_masses):
        if mass < 0.0:
            raise ChainError(f'chain.link_masses[{k}] = {mass}: must be positive '
                             '(or 0: a massless link)')
    if not np.any(link_masses > 0.0):   # not the sum: 1e308 kg twice overflows it
        raise ChainError(f'chain.link_masses = {link_masses.tolist()}: every link '
                         'massless; the chain needs a positive total mass')
    return link_masses


def _joint_types(joint_types, n):
    """Return the n joint types as a tuple (default: all revolute)."""
    if joint_types is None or (_is_list(joint_types) and len(joint_types) == 0):
        return (REVOLUTE,) * n
    if not _is_list(joint_types):
        raise ChainError(f'chain.joint_types = {joint_types!r}: expected a list of strings')
    if len(joint_types) != n:
        raise ChainError(f'chain.joint_types has {len(joint_types)} entries, expected {n}')
    for k, joint_type in enumerate(joint_types):
        if joint_type not in JOINT_TYPES:
            raise ChainError(f'chain.joint_types[{k}] = {joint_type!r}: must be '
                             'revolute or prismatic')
    return tuple(joint_types)


def _base_link_index(base_link, link_names):
    """Return the base link's 0-based index from its name or index (default: the middle)."""
    N = len(link_names)
    if base_link is None or base_link == '':
        return (N + 1) // 2 - 1
    if isinstance(base_link, numbers.Integral) and not isinstance(base_link, bool):
        if not 0 <= base_link < N:
            raise ChainError(f'chain.base_link = {base_link}: no such link index')
        return int(base_link)
    if base_link in link_names:
        return link_names.index(base_link)
    raise ChainError(f'chain.base_link = {base_link!r} is not in chain.link_names')


def _modes(modes, n):
    """Return the mode matrix B as an (n, m) array of finite numbers."""
    try:
        modes = np.array(modes, dtype=float)
    except (TypeError, ValueError):
        raise ChainError(f'modes = {modes!r}: expected an (n, m) matrix of numbers') from None
    if modes.ndim == 1:
        modes = modes[:, None]
    if modes.ndim != 2 or modes.shape[0] != n:
        raise ChainError(f'modes has shape {modes.shape}, expected ({n}, m)')
    if not np.all(np.isfinite(modes)):
        raise ChainError('modes contains a non-finite value')
    return modes


def _wrapped_turns(origins, phi):
    """
    Return the joint origins P_i, each theta_i moved by a multiple of 2 pi.

    The turn between the segments, theta_i - phi_i + phi_{i+1}, then lies in
    (-pi, pi].  The poses are the same SE(2) elements; the cumulative segment angles (and the body
    frames that average them, com_mean) then do not depend on how theta is written, nor
    on which side of pi atan2 puts a segment angle.
    """
    turn = origins[:, 2] - phi[:-1] + phi[1:]
    k = np.ceil((turn - math.pi) / (2.0 * math.pi))
    if not np.any(k):
        return origins
    origins = np.array(origins, dtype=float)
    origins[:, 2] -= 2.0 * math.pi * k
    return origins


def _joint_origins(origins, link_lengths, N):
    """Return validated P_i (N - 1, 3) and the link lengths they give (see from_description)."""
    field = 'chain.joint_origins'
    try:
        origins = np.array(origins, dtype=float)
    except (TypeError, ValueError):
        raise ChainError(f'{field} = {origins!r}: expected poses (x, y, theta)') from None
    flat = origins.ndim == 1
    if flat and origins.size == 3 * (N - 1):
        origins = origins.reshape(N - 1, 3)
    if origins.shape != (N - 1, 3):
        raise ChainError(f'{field} has shape {origins.shape}: a chain of {N} links needs '
                         f'{N - 1} poses (x, y, theta), {3 * (N - 1)} numbers')

    def name(i):
        # A flat list (the parameter) is named by its entries, poses by their index.
        return f'{field}[{3 * i}:{3 * i + 3}]' if flat else f'{field}[{i}]'

    for i, (x, y, theta) in enumerate(origins):
        if not all(map(math.isfinite, (x, y, theta))):
            raise ChainError(f'{name(i)} = ({x}, {y}, {theta}): must be finite')
    # Two joints at one point make a link of length 0: its g_i and h_i are f_i (phi_i = 0).
    derived = np.hypot(origins[:, 0], origins[:, 1])
    if _is_list(link_lengths) and len(link_lengths) == 1 and N > 1:
        last = finite_array('chain.link_lengths', link_lengths, 1, positive=True)
        return origins, np.append(derived, last)
    link_lengths = finite_array('chain.link_lengths', link_lengths, N)
    if not link_lengths[-1] > 0.0:
        raise ChainError(f'chain.link_lengths[{N - 1}] = {link_lengths[-1]}: must be positive')
    for i, length in enumerate(derived):
        if abs(link_lengths[i] - length) > 1e-9:
            raise ChainError(f'chain.link_lengths[{i}] = {link_lengths[i]} but '
                             f'{name(i)} puts the next joint at {length} m: give '
                             'hypot(x, y), or the last link length alone')
    # The lengths the origins give, so that P_i and (l_i, phi_i) agree to the last bit.
    return origins, np.append(derived, link_lengths[-1])


def _names(field, names, length=None):
    if not _is_list(names) or not all(isinstance(name, str) for name in names):
        raise ChainError(f'{field} = {names!r}: expected a list of strings')
    names = tuple(names)
    if length is not None and len(names) != length:
        raise ChainError(f'{field} has {len(names)} names, expected {length}')
    for k, name in enumerate(names):
        if not name.strip():
            raise ChainError(f'{field}[{k}] is empty')
        if names.index(name) != k:
            raise ChainError(f'{field}[{k}] = {name!r} is a duplicate')
    return names


class Chain:
    """
    A serial chain of N rigid links in the plane.

    Build it with :meth:`from_description`, which validates every field.
    Everything the per-message path needs is precomputed here.
    """

    def __init__(self, link_names, link_lengths, link_masses, joint_names, joint_types,
                 base, base_link, base_pose, modes, joint_origins=None, prismatic_angles=None):
        self.link_names = link_names
        self.link_lengths = link_lengths
        self.link_masses = link_masses
        self.joint_names = joint_names
        self.joint_types = joint_types
        self.base = base
        self.base_link = base_link
        self.base_pose = base_pose
        self.modes = modes
        N, n = len(link_names), len(joint_names)
        self.N, self.n = N, n
        # P_i, the pose of link i's distal joint in f_i (N - 1, 3); the seeds' (l_i, 0, 0).
        self.seeds_layout = joint_origins is None and prismatic_angles is None
        if joint_origins is None:
            joint_origins = np.zeros((N - 1, 3))
            joint_origins[:, 0] = link_lengths[:-1]
        self.prismatic_angles = np.zeros(n) if prismatic_angles is None else prismatic_angles
        # phi_i: the segment's angle in f_i (the last link's: 0).
        self.segment_angles = np.append(np.arctan2(joint_origins[:, 1], joint_origins[:, 0]), 0.0)
        self.joint_origins = _wrapped_turns(joint_origins, self.segment_angles)
        self.mobile = base == MOBILE
        # joint_link[j]: the link that joint j moves (its distal neighbour).
        self.joint_link = np.arange(n) + (1 if self.mobile else 0)
        revolute = np.array([t == REVOLUTE for t in joint_types], dtype=float)
        self.revolute = revolute
        self.n_columns = n + (3 if self.mobile else 0)
        # The precomputed tables and fast paths (planar_kinematics.core.kernels).
        self.kernels = Kernels(self)

    @classmethod
    def from_description(cls, link_names, link_lengths, joint_names, joint_types=None,
                         link_masses=None, base=MOBILE, base_link=None,
                         base_pose=(0.0, 0.0, 0.0), modes=None, joint_origins=None,
                         prismatic_angles=None):
        """
        Validate a chain description and build the chain.

        Field names match the node's ``chain.*`` parameters.  Empty
        ``joint_types``, ``link_masses``, ``base_link``, ``joint_origins`` or
        ``prismatic_angles`` take their defaults: all revolute, masses
        proportional to length, the middle link ceil(N/2), the seeds' layout
        P_i = (l_i, 0, 0), slides along the joint's x.

        :param link_names: N names, tail to head
        :param link_lengths: N lengths in metres, > 0.  With ``joint_origins``
            either N values, each l_i = hypot(x_i, y_i) within 1e-9 (>= 0) but
            the last, or the last link's length alone (the others are derived)
        :param joint_names: N-1 (mobile) or N (fixed) names
        :param joint_types: ``'revolute'`` or ``'prismatic'`` per joint
        :param link_masses: N masses in kg, >= 0 with a positive total
        :param base: ``'mobile'`` or ``'fixed'``
        :param base_link: mobile: name (or 0-based index) of the base link
        :param base_pose: fixed: pose (x, y, theta) of joint 1
        :param modes: optional (n, m) matrix B with joint values r = B s
        :param joint_origins: N - 1 poses (x, y, theta), or 3 (N - 1) numbers: P_i, the
            pose of the joint joining link i to link i + 1 in link i's proximal frame f_i
        :param prismatic_angles: n angles a_j in radians: joint j slides along
            (cos a_j, sin a_j) of its frame (ignored for a revolute joint)
        :raises ChainError: naming the offending field and value
        """
        if base not in BASES:
            raise ChainError(f'chain.base = {base!r}: must be mobile or fixed')
        link_names = _names('chain.link_names', link_names)
        N = len(link_names)
        if N == 0:
            raise ChainError('chain.link_names is empty: a chain needs at least one link')
        if _is_empty(joint_origins):
            joint_origins = None
            link_lengths = finite_array('chain.link_lengths', link_lengths, N, positive=True)
        else:
            joint_origins, link_lengths = _joint_origins(joint_origins, link_lengths, N)
        link_masses = _link_masses(link_masses, link_lengths, N)
        n = N - 1 if base == MOBILE else N
        joint_names = _names('chain.joint_names', joint_names)
        if len(joint_names) != n:
            count = 'N - 1' if base == MOBILE else 'N'
            raise ChainError(
                f'chain.joint_names has {len(joint_names)} names: a {base} chain of {N} links '
                f'needs {count} = {n}')
        joint_types = _joint_types(joint_types, n)
        b = _base_link_index(base_link, link_names)
        base_pose = finite_array('chain.base_pose', base_pose, 3)
        if not _is_empty(prismatic_angles):
            prismatic_angles = finite_array('chain.prismatic_angles', prismatic_angles, n)
        else:
            prismatic_angles = None
        modes = None if modes is None else _modes(modes, n)
        return cls(link_names, link_lengths, link_masses, joint_names, joint_types,
                   base, b, base_pose, modes, joint_origins, prismatic_angles)

    # -- forward kinematics ------------------------------------------------

    def segment_poses(self, i):
        """
        Return link i's medial and distal poses in f_i: (0, 0, phi_i) (l_i/2 or l_i, 0, 0).

        :return: ``{'f': identity, 'g': f_i^-1 g_i, 'h': f_i^-1 h_i}``, each ``(3,)``
        """
        phi, length = self.segment_angles[i], self.link_lengths[i]
        c, s = math.cos(phi), math.sin(phi)
        return {'f': np.zeros(3), 'g': np.array([0.5 * length * c, 0.5 * length * s, phi]),
                'h': np.array([length * c, length * s, phi])}

    def joint_motion(self, j, q):
        """
        Return J_j(q), the pose joint j adds at value q: (0, 0, q) or (q cos a_j, q sin a_j, 0).

        :param q: joint values ``(...)``
        :return: poses ``(..., 3)``
        """
        q = np.asarray(q, dtype=float)
        pose = np.zeros(q.shape + (3,))
        if self.revolute[j]:
            pose[..., 2] = q
        else:
            a = self.prismatic_angles[j]
            pose[..., 0], pose[..., 1] = q * math.cos(a), q * math.sin(a)
        return pose

    def joint_twist(self, j):
        """Return joint j's body twist per unit rate: (0, 0, 1) or (cos a_j, sin a_j, 0)."""
        return self.joint_motion(j, 1.0)

    def joint_frame(self, i):
        """Return the pose in f_i (link i < N - 1) of the joint that carries f_{i+1}: P_i."""
        return self.joint_origins[i]

    @single_threaded_blas
    def compose_frames(self, r):
        """
        Return the poses of every f_i, g_i, h_i by the notes' composition of link transforms.

        The readable formulation (the batch kernel :meth:`forward_kinematics`
        gives the same poses), with the SE(2) elements of the module's
        conventions composed literally: along a link g_i = f_i (0, 0, phi_i)
        (l_i/2, 0, 0) and h_i = f_i (0, 0, phi_i) (l_i, 0, 0); across joint k,
        f_{k+1} = f_k P_k J_k(q_k), and towards the tail f_k = f_{k+1} J_k^-1 P_k^-1.

        :param r: joint values ``(..., n)``
        :return: :class:`LinkFrames` of poses, each ``(..., N, 3)``
        """
        r = np.asarray(r, dtype=float)
        batch = r.shape[:-1]
        f, g, h = ([None] * self.N for _ in range(3))

        def joint(j):
            return self.joint_motion(j, r[..., j])

        def fill_link(i, f_i):
            segment = self.segment_poses(i)
            f[i] = f_i
            g[i] = se2.compose(f_i, segment['g'])
            h[i] = se2.compose(f_i, segment['h'])

        if self.mobile:
            b = self.base_link
            fill_link(b, np.broadcast_to(se2.inverse(self.segment_poses(b)['g']), batch + (3,)))
            for i in range(b + 1, self.N):
                fill_link(i, se2.compose(se2.compose(f[i - 1], self.joint_frame(i - 1)),
                                         joint(i - 1)))
            for i in range(b - 1, -1, -1):
                # f_i = f_{i+1} (joint i)^-1 P_i^-1.
                fill_link(i, se2.compose(se2.compose(f[i + 1], se2.inverse(joint(i))),
                                         se2.inverse(self.joint_frame(i))))
        else:
            fill_link(0, se2.compose(self.base_pose, joint(0)))
            for i in range(1, self.N):
                fill_link(i, se2.compose(se2.compose(f[i - 1], self.joint_frame(i - 1)),
                                         joint(i)))
        return LinkFrames(*(np.stack(x, axis=-2) for x in (f, g, h)))

    @single_threaded_blas
    def forward_kinematics(self, r):
        """
        Return the poses of every f_i, g_i, h_i (mobile: relative to g_b).

        The angles are cumulative sums of joint angles, never wrapped.

        :param r: joint values ``(..., n)``
        :return: :class:`LinkFrames` of poses, each ``(..., N, 3)``
        """
        theta, _, f, g, h = self.kernels.planar(np.asarray(r, dtype=float))
        # f_i is the segment-aligned f'_i turned back by phi_i.
        return LinkFrames(*(np.stack([p.real, p.imag, theta - phi], axis=-1)
                            for p, phi in ((f, self.segment_angles), (g, 0.0), (h, 0.0))))

    @single_threaded_blas
    def joint_screws(self, frames):
        """
        Return each link's preceding-joint screw, as a spatial twist (..., N, 3).

        A revolute joint at point p is (p_y, -p_x, 1); a prismatic one along
        unit direction u is (u_x, u_y, 0).  A link with no preceding joint
        (the mobile chain's link 1) gets zeros.

        :param frames: :class:`LinkFrames` from :meth:`forward_kinematics`
        """
        f, g = frames.f, frames.g
        S_v, S_w = self.kernels.screws(np.exp(1j * g[..., 2]), f[..., 0] + 1j * f[..., 1])
        return np.stack([S_v.real, S_v.imag, S_w + 0.0 * f[..., 2]], axis=-1)

    @single_threaded_blas
    def spatial_jacobians(self, r, frames=None):
        """
        Return each link's shape-induced spatial-velocity Jacobian (..., N, 3, n).

        Column j is the joint-j screw, with sign +1 where joint j lies distal of
        the base and proximal of link i, -1 where it lies between link i and a
        more distal base, 0 otherwise; the spatial velocity (in the base frame)
        of every frame on link i is ``V_i = S_i @ r_dot``.

        :param r: joint values ``(..., n)``
        """
        frames = self.forward_kinematics(r) if frames is None else frames
        screws = self.joint_screws(frames)[..., self.joint_link, :]   # (..., n, 3)
        sign = self.kernels.spatial_sign[:, None, :]
        return np.swapaxes(screws, -1, -2)[..., None, :, :] * sign

    @single_threaded_blas
    def spatial_velocities(self, frames, r_dot):
        """
        Return each link's shape-induced spatial velocity V_i (..., N, 3).

        :param frames: :class:`LinkFrames` from :meth:`forward_kinematics`
        :param r_dot: joint rates ``(..., n)``
        """
        f, g = frames.f, frames.g
        V_v, V_w = self.kernels.spatial(np.exp(1j * g[..., 2]), f[..., 0] + 1j * f[..., 1], r_dot)
        return np.stack([V_v.real, V_v.imag, V_w + 0.0 * f[..., 2]], axis=-1)

    # -- body velocities -----------------------------------------------------

    @single_threaded_blas
    def body_velocities(self, r, r_dot, xi_b=None, points=POINTS):
        """
        Return xi_i = J_i [xi_b; r_dot] for every frame, without forming J.

        Every frame on link i has the spatial velocity xi_b + V_i (base
        coordinates), so its body velocity is Ad_{p}^-1 (xi_b + V_i).

        :param r: joint values ``(..., n)``
        :param r_dot: joint rates ``(..., n)``
        :param xi_b: mobile: body velocity of g_b ``(..., 3)``; ignored when fixed
        :param points: which of ``'proximal'``, ``'medial'``, ``'distal'`` to compute
        :return: :class:`LinkFrames` of body velocities, each ``(..., N, 3)``, None
            for a point not asked for
        """
        kernels = self.kernels
        theta, u, *frames = kernels.planar(np.asarray(r, dtype=float))
        W_v, W_w = kernels.spatial(u, frames[0], r_dot)
        if self.mobile:
            xi_b = np.asarray(xi_b, dtype=float)
            W_v = W_v + (xi_b[..., 0] + 1j * xi_b[..., 1])[..., None]
            W_w = W_w + xi_b[..., 2:3]
        turn = kernels.proximal_turn
        return LinkFrames(*(kernels.body(u if k or turn is None else u * turn, p, W_v, W_w)
                            if point in points else None
                            for k, (point, p) in enumerate(zip(POINTS, frames))))

    @single_threaded_blas
    def jacobians(self, r):
        """
        Return every frame's body-velocity Jacobian by iterative assembly.

        The notes' eq. (2.37) run outward from the base link in both directions,
        on the SE(2) elements of :meth:`compose_frames`: the body velocity of a
        product A B is Ad_B^-1 xi_A + xi_B, so distally
        xi_{f_{k+1}} = Ad^-1_{J_k} Ad^-1_{P_k} xi_{f_k} + v_k, and proximally
        xi_{f_k} = Ad^-1_{P_k^-1} (Ad^-1_{J_k^-1} xi_{f_{k+1}} - v_k), where v_k is
        joint k's twist times its rate, (0, 0, alpha_dot_k) or delta_dot_k
        (cos a_k, sin a_k, 0).  Frames on one link are related by Ad^-1 of their
        constant relative pose.

        :param r: joint values ``(..., n)``
        :return: :class:`LinkFrames` of Jacobians, each ``(..., N, 3, 3 + n)``
            (mobile) or ``(..., N, 3, n)`` (fixed)
        """
        r = np.asarray(r, dtype=float)
        batch = r.shape[:-1]
        J = LinkFrames(*(np.zeros(batch + (self.N, 3, self.n_columns)) for _ in range(3)))
        col0 = 3 if self.mobile else 0

        def distal(J_f, i, j):
            # From f_i (or the ground, i None) across joint j to the next link's f.
            J_joint = J_f if i is None else se2.Ad_inv(self.joint_frame(i)) @ J_f
            J_next = se2.Ad_inv(self.joint_motion(j, r[..., j])) @ J_joint
            J_next[..., :, col0 + j] += self.joint_twist(j)
            return J_next

        def proximal(J_f, i):
            # From f_{i+1} back across joint i to f_i.
            J_joint = se2.Ad_inv(self.joint_motion(i, -r[..., i])) @ J_f
            J_joint[..., :, col0 + i] -= self.joint_twist(i)
            return se2.Ad_inv(se2.inverse(self.joint_frame(i))) @ J_joint

        def fill_link(i, known, J_known):
            # Frames on one rigid body: Ad^-1 of their constant relative pose.
            segment = self.segment_poses(i)
            to_f = se2.Ad_inv(se2.inverse(segment[known])) @ J_known
            for name in 'fgh':
                J._asdict()[name][..., i, :, :] = se2.Ad_inv(segment[name]) @ to_f

        if self.mobile:
            b = self.base_link
            J_g_b = np.zeros(batch + (3, self.n_columns))
            J_g_b[..., :, :3] = np.eye(3)
            fill_link(b, 'g', J_g_b)
            for i in range(b + 1, self.N):
                fill_link(i, 'f', distal(J.f[..., i - 1, :, :], i - 1, i - 1))
            for i in range(b - 1, -1, -1):
                fill_link(i, 'f', proximal(J.f[..., i + 1, :, :], i))
        else:
            fill_link(0, 'f', distal(np.zeros(batch + (3, self.n_columns)), None, 0))
            for i in range(1, self.N):
                fill_link(i, 'f', distal(J.f[..., i - 1, :, :], i - 1, i))
        return J

    # -- one configuration, in pure Python ------------------------------------

    def propagate(self, r, r_dot, xi_b=(0.0, 0.0, 0.0)):
        """
        Return each link's medial frame state for one configuration, by the notes' eq. (2.37).

        The body velocity is carried outward from the base link in both
        directions on plain Python complex numbers, with no matrix formed:
        across joint k, xi_{f'_{k+1}} = xi_{h_k} + v_k then Ad^-1 of the joint's
        relative pose (rotate by -alpha_k, or move delta_k along x); along a
        link, Ad^-1 of (x, 0, 0) adds i omega x to the linear part.  Proximally
        the same steps run backwards (-v_k, rotate by +alpha_k).  For one
        configuration this costs a few microseconds where numpy's per-call
        overhead costs tens; :meth:`body_velocities` is the batch path.

        :param r: joint values, a sequence of n floats
        :param r_dot: joint rates, n floats
        :param xi_b: mobile: body velocity of g_b; ignored when fixed
        :return: lists over links of: heading e_i (unit complex), position z_i
            of g_i (complex, base or fixed frame), angle theta_i, body velocity
            of g_i as linear part v_i (complex) and omega_i
        """
        return self.kernels.propagate(r, r_dot, xi_b)[:5]

    # -- shape modes -----------------------------------------------------------

    def joints_from_modes(self, s):
        """Return joint values r = B s for mode amplitudes s ``(..., m)``."""
        self._require_modes()
        return np.asarray(s, dtype=float) @ self.modes.T

    @single_threaded_blas
    def mode_jacobians(self, s):
        """
        Return Jacobians with respect to the mode rates s_dot (r_dot = B s_dot).

        :param s: mode amplitudes ``(..., m)``
        :return: :class:`LinkFrames`, each ``(..., N, 3, 3 + m)`` or ``(..., N, 3, m)``
        """
        self._require_modes()
        col0 = 3 if self.mobile else 0
        J = self.jacobians(self.joints_from_modes(s))
        return LinkFrames(*(np.concatenate([j[..., :col0], j[..., col0:] @ self.modes], axis=-1)
                            for j in J))

    def _require_modes(self):
        if self.modes is None:
            raise ChainError('this chain has no shape modes (modes = None)')

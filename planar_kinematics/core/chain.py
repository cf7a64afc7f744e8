"""
Serial planar chains: description, forward kinematics, body-velocity Jacobians.

Conventions (Hatton & Choset, ch. 2):

- Links 1..N run proximal (tail) to distal (head).  Link i carries a proximal
  frame f_i, a medial frame g_i = f_i (l_i/2, 0, 0) and a distal frame
  h_i = f_i (l_i, 0, 0), all with x along the link.
- A joint joins link k to link k+1 at h_k.  Revolute: f_{k+1} = h_k (0, 0, alpha_k),
  i.e. link k+1 is rotated by +alpha_k.  Prismatic: f_{k+1} = h_k (delta_k, 0, 0).
- ``mobile``: N-1 joints, Q = SE(2) x M.  Poses are relative to the base link's
  medial frame g_b, and the input is its body velocity xi_b.
- ``fixed``: N joints; joint 1 sits at ``base_pose`` and carries f_1
  (f_1 = base_pose (0, 0, alpha_1) or base_pose (delta_1, 0, 0)), joint k > 1
  joins link k-1 to link k.  Poses are in the fixed frame.
- Jacobian columns: mobile ``[xi_b (v_x, v_y, omega), r_dot_1 .. r_dot_n]`` (3 + n),
  fixed ``[r_dot_1 .. r_dot_n]`` (n).  Rows are body velocities (v_x, v_y, omega).

Indices in the API are 0-based (link 0 is the notes' link 1).  Arrays of joint
values ``r`` have shape ``(..., n)``; link poses and twists ``(..., N, 3)``.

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
    :raises ValueError: ``<field> ...: <what is wrong>``
    """
    try:
        if not _is_list(values):
            raise TypeError
        array = np.array(values, dtype=float)
        if array.ndim != 1:
            raise TypeError
    except (TypeError, ValueError):
        raise ValueError(f'{field} = {values!r}: expected a list of numbers') from None
    if length is not None and array.size != length:
        raise ValueError(f'{field} has {array.size} values, expected {length}')
    for k, value in enumerate(array):
        if not math.isfinite(value):
            raise ValueError(f'{field}[{k}] = {value}: must be finite')
        if positive and value <= 0.0:
            raise ValueError(f'{field}[{k}] = {value}: must be positive')
    return array


def _names(field, names, length=None):
    if not _is_list(names) or not all(isinstance(name, str) for name in names):
        raise ValueError(f'{field} = {names!r}: expected a list of strings')
    names = tuple(names)
    if length is not None and len(names) != length:
        raise ValueError(f'{field} has {len(names)} names, expected {length}')
    for k, name in enumerate(names):
        if not name.strip():
            raise ValueError(f'{field}[{k}] is empty')
        if names.index(name) != k:
            raise ValueError(f'{field}[{k}] = {name!r} is a duplicate')
    return names


class Chain:
    """
    A serial chain of N rigid links in the plane.

    Build it with :meth:`from_description`, which validates every field.
    Everything the per-message path needs is precomputed here.
    """

    def __init__(self, link_names, link_lengths, link_masses, joint_names, joint_types,
                 base, base_link, base_pose, modes):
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
                         base_pose=(0.0, 0.0, 0.0), modes=None):
        """
        Validate a chain description and build the chain.

        Field names match the node's ``chain.*`` parameters.  Empty
        ``joint_types``, ``link_masses`` or ``base_link`` take their defaults:
        all revolute, masses proportional to length, the middle link ceil(N/2).

        :param link_names: N names, tail to head
        :param link_lengths: N lengths in metres, > 0
        :param joint_names: N-1 (mobile) or N (fixed) names
        :param joint_types: ``'revolute'`` or ``'prismatic'`` per joint
        :param link_masses: N masses in kg, > 0
        :param base: ``'mobile'`` or ``'fixed'``
        :param base_link: mobile: name (or 0-based index) of the base link
        :param base_pose: fixed: pose (x, y, theta) of joint 1
        :param modes: optional (n, m) matrix B with joint values r = B s
        :raises ValueError: naming the offending field and value
        """
        if base not in BASES:
            raise ValueError(f'chain.base = {base!r}: must be mobile or fixed')
        link_names = _names('chain.link_names', link_names)
        N = len(link_names)
        if N == 0:
            raise ValueError('chain.link_names is empty: a chain needs at least one link')
        link_lengths = finite_array('chain.link_lengths', link_lengths, N, positive=True)
        if link_masses is None or (_is_list(link_masses) and len(link_masses) == 0):
            link_masses = link_lengths.copy()
        else:
            link_masses = finite_array('chain.link_masses', link_masses, N, positive=True)
        n = N - 1 if base == MOBILE else N
        joint_names = _names('chain.joint_names', joint_names)
        if len(joint_names) != n:
            count = 'N - 1' if base == MOBILE else 'N'
            raise ValueError(
                f'chain.joint_names has {len(joint_names)} names: a {base} chain of {N} links '
                f'needs {count} = {n}')
        if joint_types is None or (_is_list(joint_types) and len(joint_types) == 0):
            joint_types = (REVOLUTE,) * n
        if not _is_list(joint_types):
            raise ValueError(f'chain.joint_types = {joint_types!r}: expected a list of strings')
        if len(joint_types) != n:
            raise ValueError(f'chain.joint_types has {len(joint_types)} entries, expected {n}')
        for k, joint_type in enumerate(joint_types):
            if joint_type not in JOINT_TYPES:
                raise ValueError(f'chain.joint_types[{k}] = {joint_type!r}: must be '
                                 'revolute or prismatic')
        joint_types = tuple(joint_types)
        if base_link is None or base_link == '':
            b = (N + 1) // 2 - 1
        elif isinstance(base_link, numbers.Integral) and not isinstance(base_link, bool):
            if not 0 <= base_link < N:
                raise ValueError(f'chain.base_link = {base_link}: no such link index')
            b = int(base_link)
        elif base_link in link_names:
            b = link_names.index(base_link)
        else:
            raise ValueError(f'chain.base_link = {base_link!r} is not in chain.link_names')
        base_pose = finite_array('chain.base_pose', base_pose, 3)
        if modes is not None:
            try:
                modes = np.array(modes, dtype=float)
            except (TypeError, ValueError):
                raise ValueError(f'modes = {modes!r}: expected an (n, m) matrix of numbers') \
                    from None
            if modes.ndim == 1:
                modes = modes[:, None]
            if modes.ndim != 2 or modes.shape[0] != n:
                raise ValueError(f'modes has shape {modes.shape}, expected ({n}, m)')
            if not np.all(np.isfinite(modes)):
                raise ValueError('modes contains a non-finite value')
        return cls(link_names, link_lengths, link_masses, joint_names, joint_types,
                   base, b, base_pose, modes)

    # -- forward kinematics ------------------------------------------------

    @single_threaded_blas
    def compose_frames(self, r):
        """
        Return the poses of every f_i, g_i, h_i by the notes' composition of link transforms.

        The readable formulation (the batch kernel :meth:`forward_kinematics`
        gives the same poses): along a link g_i = f_i (l_i/2, 0, 0) and
        h_i = f_i (l_i, 0, 0); across joint k, f_{k+1} = h_k (0, 0, alpha_k) or
        h_k (delta_k, 0, 0), and towards the tail h_k = f_{k+1} (joint k)^-1.

        :param r: joint values ``(..., n)``
        :return: :class:`LinkFrames` of poses, each ``(..., N, 3)``
        """
        r = np.asarray(r, dtype=float)
        batch = r.shape[:-1]
        f, g, h = ([None] * self.N for _ in range(3))

        def joint(j):
            # The joint's relative pose: (0, 0, alpha_j) or (delta_j, 0, 0).
            pose = np.zeros(batch + (3,))
            pose[..., 2 if self.revolute[j] else 0] = r[..., j]
            return pose

        def along(x):
            return np.array([x, 0.0, 0.0])

        def fill_link(i, f_i):
            f[i] = f_i
            g[i] = se2.compose(f_i, along(0.5 * self.link_lengths[i]))
            h[i] = se2.compose(f_i, along(self.link_lengths[i]))

        if self.mobile:
            b = self.base_link
            fill_link(b, np.broadcast_to(along(-0.5 * self.link_lengths[b]), batch + (3,)))
            for i in range(b + 1, self.N):
                fill_link(i, se2.compose(h[i - 1], joint(i - 1)))
            for i in range(b - 1, -1, -1):
                # h_i = f_{i+1} (joint i)^-1, then f_i = h_i (-l_i, 0, 0).
                h_i = se2.compose(f[i + 1], se2.inverse(joint(i)))
                fill_link(i, se2.compose(h_i, along(-self.link_lengths[i])))
        else:
            fill_link(0, se2.compose(self.base_pose, joint(0)))
            for i in range(1, self.N):
                fill_link(i, se2.compose(h[i - 1], joint(i)))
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
        return LinkFrames(*(np.stack([p.real, p.imag, theta], axis=-1) for p in (f, g, h)))

    @single_threaded_blas
    def joint_screws(self, frames):
        """
        Return each link's preceding-joint screw, as a spatial twist (..., N, 3).

        A revolute joint at point p is (p_y, -p_x, 1); a prismatic one along
        unit direction u is (u_x, u_y, 0).  A link with no preceding joint
        (the mobile chain's link 1) gets zeros.

        :param frames: :class:`LinkFrames` from :meth:`forward_kinematics`
        """
        f = frames.f
        S_v, S_w = self.kernels.screws(np.exp(1j * f[..., 2]), f[..., 0] + 1j * f[..., 1])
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
        f = frames.f
        V_v, V_w = self.kernels.spatial(np.exp(1j * f[..., 2]), f[..., 0] + 1j * f[..., 1], r_dot)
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
        return LinkFrames(*(kernels.body(u, p, W_v, W_w) if point in points else None
                            for point, p in zip(POINTS, frames)))

    @single_threaded_blas
    def jacobians(self, r):
        """
        Return every frame's body-velocity Jacobian by iterative assembly.

        The notes' eq. (2.37) run outward from the base link in both directions:
        xi_{f'_{k+1}} = xi_{h_k} + v_k, xi_{f_{k+1}} = Ad^-1_{f_{k+1}, f'_{k+1}} xi_{f'_{k+1}}
        distally, and xi_{h'_k} = xi_{f_{k+1}} - v_k, xi_{h_k} = Ad^-1_{h_k, h'_k} xi_{h'_k}
        proximally, where v_k is (0, 0, alpha_dot_k) or (delta_dot_k, 0, 0).  Frames
        on one link are related by Ad^-1 of their constant relative pose.

        :param r: joint values ``(..., n)``
        :return: :class:`LinkFrames` of Jacobians, each ``(..., N, 3, 3 + n)``
            (mobile) or ``(..., N, 3, n)`` (fixed)
        """
        r = np.asarray(r, dtype=float)
        batch = r.shape[:-1]
        J = LinkFrames(*(np.zeros(batch + (self.N, 3, self.n_columns)) for _ in range(3)))
        col0 = 3 if self.mobile else 0
        zeros = np.zeros(batch + (3,))

        def along(x):
            return se2.Ad_inv(np.array([x, 0.0, 0.0]))

        def joint_pose(j, sign):
            pose = zeros.copy()
            pose[..., 2 if self.revolute[j] else 0] = sign * r[..., j]
            return se2.Ad_inv(pose)

        def across(J_from, j, sign):
            # xi_{g'} = xi_from + sign * v_j, then the joint's own relative pose.
            J_prime = J_from.copy()
            J_prime[..., 2 if self.revolute[j] else 0, col0 + j] += sign
            return joint_pose(j, sign) @ J_prime

        def fill_link(i, known, J_known):
            # Frames on one rigid body: Ad^-1 of their constant relative pose.
            offsets = {'f': 0.0, 'g': 0.5 * self.link_lengths[i], 'h': self.link_lengths[i]}
            for name in 'fgh':
                J._asdict()[name][..., i, :, :] = along(offsets[name] - offsets[known]) @ J_known

        if self.mobile:
            b = self.base_link
            J_g_b = np.zeros(batch + (3, self.n_columns))
            J_g_b[..., :, :3] = np.eye(3)
            fill_link(b, 'g', J_g_b)
            first = b + 1
        else:
            fill_link(0, 'f', across(np.zeros(batch + (3, self.n_columns)), 0, 1.0))
            first = 1
        for i in range(first, self.N):
            fill_link(i, 'f', across(J.h[..., i - 1, :, :], i - 1 if self.mobile else i, 1.0))
        if self.mobile:
            for i in range(self.base_link - 1, -1, -1):
                fill_link(i, 'h', across(J.f[..., i + 1, :, :], i, -1.0))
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
            raise ValueError('this chain has no shape modes (modes = None)')

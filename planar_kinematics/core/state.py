"""
One configuration's kinematic state: the chain propagated once (pinocchio's Data).

Internal parameterization as in kernels.py: a position is the complex number
x + i y, a heading the unit complex e = exp(i theta), a body velocity
(v = v_x + i v_y, omega).  The state holds, per link i, the medial frame g_i
(heading e_i, position z_i, unwrapped angle theta_i; relative to g_b for a
mobile chain, to the fixed frame otherwise) and its body velocity (v_i,
omega_i), and beta's pose (z, theta) with its spatial velocity (V_v, V_w) in
base coordinates.  Every output of a message is derived from it: link twists
at f_i, g_i, h_i (h_i is g_i (l_i / 2, 0, 0), f_i is g_i (-l_i / 2, 0, -phi_i):
turned back by its segment's angle phi_i in f_i), xi_beta, poses in beta,
and, through :meth:`KinematicState.arrays`, the numpy derivations (world poses,
Jacobians, covariances, the connection).  Numbers become (v_x, v_y, omega)
tuples of floats only in :meth:`twists`, for the messages.

Build one with :meth:`BodyFrame.state <planar_kinematics.core.body_frame.BodyFrame.state>`.
"""

from cmath import rect
from operator import mul

import numpy as np
from planar_kinematics.core.chain import LinkFrames, POINTS

# The sign of the step from g_i to each point: f_i = g_i (-l_i / 2), h_i = g_i (+l_i / 2).
_POINT_SIGN = {'proximal': -1.0, 'medial': 0.0, 'distal': 1.0}


class KinematicState:
    """Poses and body velocities of every frame of one configuration; see the module."""

    __slots__ = ('chain', 'r', 'r_dot', 'e', 'z', 'theta', 'v', 'omega', 'means', 'beta',
                 '_arrays', '_derived')

    def __init__(self, chain, r, r_dot, propagated):
        """
        Hold one propagation.

        :param chain: the :class:`~planar_kinematics.core.chain.Chain`
        :param r: joint values, n floats
        :param r_dot: joint rates, n floats
        :param propagated: (e, z, theta, v, omega) lists and the medial frames' mass-weighted
            means (or None) from :meth:`~planar_kinematics.core.kernels.Kernels.propagate`
        """
        self.chain, self.r, self.r_dot = chain, r, r_dot
        self.e, self.z, self.theta, self.v, self.omega, self.means = propagated
        self.beta = None      # (z, theta, V_v, V_w), set by the body frame
        self._arrays = None
        self._derived = {}

    def link_spatial(self, i):
        """Return link i's spatial velocity (V_v, V_w) in base coordinates: Ad_{g_i} xi_i."""
        w, z = self.omega[i], self.z[i]
        return self.e[i] * self.v[i] - 1j * w * z, w

    def add_base_twist(self, xi_v, xi_w):
        """
        Add a rigid motion xi_b = (xi_v complex, xi_w) of the whole chain to every frame.

        Every frame's spatial velocity gains xi_b, so g_i's body velocity gains
        Ad_{g_i}^-1 xi_b = (conj(e_i) (xi_v + i xi_w z_i), xi_w), and beta's spatial
        velocity gains xi_b itself.
        """
        v, omega = self.v, self.omega
        i_w = 1j * xi_w
        for i, (e_i, z_i) in enumerate(zip(self.e, self.z)):
            v[i] += e_i.conjugate() * (xi_v + i_w * z_i)
            omega[i] += xi_w
        z, angle, V_v, V_w = self.beta
        self.beta = z, angle, V_v + xi_v, V_w + xi_w
        self.means = None    # they were of the velocities before
        self._arrays = None
        self._derived = {}

    def medial_means(self):
        """
        Return the medial frames' mass-weighted means (z, theta, omega, e v), w_i = m_i / sum m.

        The sums sum w_i z_i, sum w_i theta_i, sum w_i omega_i and sum w_i e_i v_i
        (the mean medial point's position, the mean angle and angular rate, the
        mean point's velocity in base coordinates): propagated with the state when
        it was asked for, else summed here over the lists.
        """
        if self.means is not None:
            return self.means
        w, w_c = self.chain.kernels.mean_weight_lists
        return (sum(map(mul, w_c, self.z), 0j), sum(map(mul, w, self.theta)),
                sum(map(mul, w, self.omega)), sum(map(mul, w_c, map(mul, self.e, self.v)), 0j))

    # -- the outputs, in plain Python ------------------------------------------

    def twists(self, point):
        """Return the body velocity (v_x, v_y, omega) of one point of every link, as floats."""
        if point == 'medial':
            return [(v_i.real, v_i.imag, w_i) for v_i, w_i in zip(self.v, self.omega)]
        sign = 1j * _POINT_SIGN[point]
        out = []
        turns = self.chain.kernels.proximal_turn_list
        if point == 'proximal' and turns is not None:
            # f_i = f'_i (0, 0, -phi_i), f'_i = g_i (-l_i / 2, 0, 0): turned by +phi_i.
            for v_i, w_i, half, turn in zip(self.v, self.omega, self.chain.kernels.half_list,
                                            turns):
                p = (v_i + sign * w_i * half) * turn
                out.append((p.real, p.imag, w_i))
            return out
        for v_i, w_i, half in zip(self.v, self.omega, self.chain.kernels.half_list):
            # Ad^-1 of (-+ l_i / 2, 0, 0): the linear part gains -+ i omega l_i / 2.
            p = v_i + sign * w_i * half
            out.append((p.real, p.imag, w_i))
        return out

    def xi_beta(self):
        """Return beta's body velocity as (v complex, omega): Ad_beta^-1 of its spatial one."""
        z, angle, V_v, V_w = self.beta
        return rect(1.0, -angle) * (V_v + 1j * V_w * z), V_w

    def beta_twist(self):
        """Return beta's body velocity (v_x, v_y, omega) as floats."""
        v, w = self.xi_beta()
        return v.real, v.imag, w

    def poses_in_beta(self):
        """
        Return every link frame's pose relative to beta, p_beta = beta^-1 p, as float rows.

        g_i relative to beta is ((z_i - z_beta) e^{-i theta_beta}, theta_i - theta_beta)
        and f_i, h_i are -+ l_i / 2 along e_i; angles are not wrapped.

        :return: :class:`~planar_kinematics.core.chain.LinkFrames` of lists of (x, y, theta)
        """
        z_beta, theta_beta = self.beta[:2]
        to_beta = rect(1.0, -theta_beta)
        frames = []
        kernels = self.chain.kernels
        for point in POINTS:
            sign = _POINT_SIGN[point]
            rows = []
            for e_i, z_i, theta_i, half in zip(self.e, self.z, self.theta, kernels.half_list):
                p = (z_i + sign * half * e_i - z_beta) * to_beta
                rows.append((p.real, p.imag, theta_i - theta_beta))
            if point == 'proximal' and kernels.proximal_turn_list is not None:
                rows = [(x, y, t - phi) for (x, y, t), phi in zip(rows,
                                                                  kernels.proximal_angle_list)]
            frames.append(rows)
        return LinkFrames(*frames)

    # -- the same state as arrays, for the numpy derivations -------------------

    def arrays(self):
        """
        Return the angles, headings and f, g, h positions, each a numpy array of N values.

        The layout of :meth:`Kernels.planar`'s (theta, u, f, g, h).

        Converted once per state; the Jacobians, covariances, world poses and the
        connection all read them.
        """
        if self._arrays is None:
            theta = np.array(self.theta)
            u = np.array(self.e)
            g = np.array(self.z)
            half_u = self.chain.kernels.half * u
            self._arrays = theta, u, g - half_u, g, g + half_u
        return self._arrays

    def derived(self, key, compute):
        """
        Return compute() once per state and key: a quantity several outputs read.

        For the pose-only derivations (beta's spatial Jacobian, the linear maps
        of the Jacobians and covariances), so that each is computed once per
        message however many outputs use it.
        """
        value = self._derived.get(key)
        if value is None:
            value = self._derived[key] = compute()
        return value

    def twist_array(self, point):
        """Return the body velocities of one point of every link as an (N, 3) array."""
        v = np.array(self.v)
        omega = np.array(self.omega)
        v = v + (1j * _POINT_SIGN[point]) * omega * self.chain.kernels.half
        if point == 'proximal' and self.chain.kernels.proximal_turn is not None:
            v = v * np.conj(self.chain.kernels.proximal_turn)
        return np.stack([v.real, v.imag, omega], axis=-1)

    def beta_pose(self):
        """Return beta's pose (x, y, theta) as a (3,) array."""
        z, angle = self.beta[:2]
        return np.array([z.real, z.imag, angle])

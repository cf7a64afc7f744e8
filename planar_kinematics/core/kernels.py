"""
Fast kernels of a :class:`~planar_kinematics.core.chain.Chain`: tables, complex numbers.

The readable formulation (the notes' forward kinematics by composition and
their iterative Jacobians, eq. 2.37) is in :mod:`planar_kinematics.core.chain`;
this module computes the same quantities faster, and the property tests
(test/core/test_kernels.py, test/core/test_properties.py) hold the two equal on random chains.

Internally a planar position is the complex number x + i y and a heading the
unit complex u = exp(i theta): a rotation is a product, and a spatial velocity
is (v complex, omega).  Every link is carried in its segment-aligned frame
f'_i = f_i (0, 0, phi_i), whose heading g_i and h_i share: there a joint with
origin P_i is the seeds' joint with constant turns before and after it
(:meth:`Kernels.joint_turns`), so the kernels keep the seeds' structure plus
constant angle offsets, and f_i itself is f'_i turned back by phi_i.  Arrays
are laid out per link ``(..., N)`` or per joint ``(..., n)``; joint j moves
link ``joint_link[j]`` (a mobile chain's link 1 has no preceding joint).  Two paths:

- the batch path, a handful of vectorised numpy calls per chunk of
  configurations: :meth:`Kernels.planar` and the spatial velocities, with
  cumulative sums as one product with a constant triangle (N <= 32);
- the single-configuration path :meth:`Kernels.propagate` on plain Python
  complex numbers, a few microseconds where numpy's per-call overhead costs tens.
"""

from cmath import rect
import math

import numpy as np

TRIANGLE_MAX_LINKS = 32


def heading(theta):
    """
    Return exp(i theta) = cos theta + i sin theta, elementwise.

    By the half-angle tangent t = tan(theta / 2): cos = 2 / (1 + t^2) - 1 and
    sin = t 2 / (1 + t^2), absolute error ~1e-16.  numpy's float64 cos and sin
    (and complex exp) are not vectorised in current builds; tan is, so this
    is several times faster on batches.

    :param theta: angles ``(...)``
    :return: unit complex numbers ``(...)``
    """
    return heading_of_half(np.tan(0.5 * theta))


def heading_of_half(t):
    """Return exp(i theta) from t = tan(theta / 2) (see :func:`heading`)."""
    u = np.empty(np.shape(t), dtype=complex)
    d = np.multiply(t, t, out=u.imag)
    d += 1.0
    np.divide(2.0, d, out=d)
    np.subtract(d, 1.0, out=u.real)
    d *= t
    return u


class Kernels:
    """The precomputed tables of one chain and the fast paths that run on them."""

    def __init__(self, chain):
        """
        Precompute every table the fast paths need from a validated chain.

        :param chain: the :class:`~planar_kinematics.core.chain.Chain` (its description
            fields, ``joint_link`` and ``revolute``)
        """
        N, n = chain.N, chain.n
        self.N, self.n, self.mobile = N, n, chain.mobile
        self.base_link = chain.base_link
        self.joint_link = chain.joint_link
        self._joint_link_list = chain.joint_link.tolist()
        self.link_lengths = chain.link_lengths
        self.revolute = chain.revolute
        pre, post = self.joint_turns(chain)
        base_pose = chain.base_pose
        self._theta_0 = 0.0 if self.mobile else float(base_pose[2])
        self._origin = 0.0 if self.mobile else complex(base_pose[0], base_pose[1])
        self.half = 0.5 * self.link_lengths
        incidence, slide = self._link_tables(chain, pre, post)
        self._batch_tables(incidence, slide, pre, post)
        self._propagate_tables(pre, post)
        # The links' mass fractions m_i / sum m, the weights of propagate()'s means.
        masses = chain.link_masses
        with np.errstate(over='ignore'):
            total = masses.sum()
        if not math.isfinite(total):   # huge masses (1e308 kg): the weights are ratios
            masses = masses / masses.max()
            total = masses.sum()
        self.mass_fractions = masses / total
        weight_list = self.mass_fractions.tolist()
        # Complex copies for the complex sums: complex * complex skips float's failed __mul__.
        self.mean_weight_lists = (weight_list, [complex(x) for x in weight_list])

    def _link_tables(self, chain, pre, post):
        """Set the per-link and per-joint tables both paths read; return (incidence, slide)."""
        N, n, revolute, base_link = self.N, self.n, self.revolute, self.base_link
        # Joints whose turns are not zero take propagate()'s general step.
        self._general = np.flatnonzero((pre != 0.0) | (post != 0.0))
        # Per link: is its preceding joint revolute / prismatic (a link with none: 0).
        incidence = np.zeros((n, N))
        incidence[np.arange(n), self.joint_link] = 1.0
        self.link_revolute = revolute @ incidence
        # A prismatic joint slides along exp(-i post) of the next link's segment heading.
        slide = 1.0 - revolute
        if np.any(post[revolute == 0.0] != 0.0):
            slide = slide * np.exp(-1j * post)
        self.link_prismatic = slide @ incidence
        # Per joint, for the plain-Python screws: the slide direction on the segment heading.
        self.slide_list = [complex(x) if np.iscomplexobj(slide) else float(x) for x in slide]
        # f_i's heading relative to the segment's (f_i = f'_i (0, 0, -phi_i)), if not 1.
        phi = chain.segment_angles
        self.proximal_turn = np.exp(-1j * phi) if np.any(phi != 0.0) else None
        # Plain-Python copies: exp(+i phi_i) turns a velocity from f'_i's axes into f_i's.
        self.proximal_turn_list = self.proximal_angle_list = None
        if self.proximal_turn is not None:
            self.proximal_turn_list = np.conj(self.proximal_turn).tolist()
            self.proximal_angle_list = phi.tolist()
        # The turn from h_p to the frame of joint j (theta - phi_p + a_j), for beta.
        self.pre_turn = pre
        self._link_revolute_i = -1j * self.link_revolute   # revolute screw: v = -i p
        # sign[i, j]: +1 or -1 when joint j lies between the base and link i.
        reached = (self.joint_link[None, :] <= np.arange(N)[:, None]).astype(float)
        if self.mobile:
            reached = reached - (self.joint_link <= base_link)[None, :]
        self.spatial_sign = reached
        return incidence, slide

    def _batch_tables(self, incidence, slide, pre, post):
        """Set the batch path's constant matrices: triangles, angle and position products."""
        N, n, base_link = self.N, self.n, self.base_link
        revolute, link_lengths = self.revolute, self.link_lengths
        # Cumulative sums relative to the base as one product with a triangle
        # (a @ T)_i = sum_{k <= i} a_k - sum_{k <= b} a_k; only for short chains,
        # so that the cost stays linear in N.
        self._triangle = self._triangle_complex = None
        if N <= TRIANGLE_MAX_LINKS:
            T = np.triu(np.ones((N, N)))
            if self.mobile:
                T = T - T[:, [base_link]]
            self._triangle, self._triangle_complex = T, T.astype(complex)
        # The angles' constant part: the cumulative joint turns and the base's angle
        # (None if zero, a scalar for the seeds' layout).
        self._theta_offset = self._theta_0 or None
        if self._general.size:
            self._theta_offset = self.cumulative((pre + post) @ incidence) + self._theta_0
        # For the batch body-velocity path: per-joint forms of the same sums.
        # Joint j moves link joint_link[j] (a contiguous run of links), so a sum
        # over joints of x_j times row joint_link[j] of the triangle is the
        # cumulative sum relative to the base; the revolute angles, and the
        # positions i g = i (sum_k (delta_k + l_k) u_k - l_i u_i / 2), relative to g_b,
        # are products with constant matrices.
        first = int(self.joint_link[0]) if n else 0
        self._joints = slice(first, first + n)
        self._prismatic_joints = np.flatnonzero(revolute == 0.0)
        self._prismatic_links = self.joint_link[self._prismatic_joints]
        # Screw times rate: r_dot_j (c_j u_j - rev_j i g_j), the revolute one -i f_j.
        self._screw_u = (slide + 0.5j * revolute * link_lengths[self.joint_link])
        self._screw_g = -revolute
        if self._triangle is not None:
            Tj = T[self.joint_link]                                     # (n, N)
            self._joint_triangle = Tj.astype(complex)
            self._angle_matrix = revolute[:, None] * Tj
            self._half_angle_matrix = 0.5 * self._angle_matrix
            G = link_lengths[:, None] * T - np.diag(self.half)
            if self.mobile:
                G[base_link, :] += self.half[base_link]
            # One product gives i g and the screws per unit rate, c_j u_j - rev_j i g_j.
            iG = 1j * G
            screws = -revolute * iG[:, self.joint_link]
            screws[self.joint_link, np.arange(n)] += self._screw_u
            self._ig_matrix = np.concatenate([iG, screws], axis=1)             # (N, N + n)
            p = self._prismatic_joints
            iP = 1j * (slide[p, None] * Tj[p])
            # A fixed chain's positions start at the origin of joint 1.
            self._i_origin = np.concatenate([np.full(N, 1j * self._origin),
                                             -revolute * 1j * self._origin])
            self._ig_prismatic_matrix = np.concatenate(
                [iP, -revolute * iP[:, self.joint_link]], axis=1)

    def _propagate_tables(self, pre, post):
        """Set propagate()'s plain-Python lists: half lengths, its two walks, the turns."""
        N, n = self.N, self.n
        # Plain-Python copies for propagate().
        self.half_list = self.half.tolist()
        self._ihalf_list = [1j * h for h in self.half_list]
        self.revolute_list = [bool(x) for x in self.revolute]
        self._base_heading = complex(math.cos(self._theta_0), math.sin(self._theta_0))
        # propagate()'s loops, one tuple per link: distally (link i, its preceding joint
        # j, revolute?, l_i / 2, i l_i / 2) for i = 0..N-1, sliced from the first link
        # after the base; proximally (link i = joint i, revolute?, l_i / 2, i l_i / 2)
        # for i = N-1..0, sliced from link b - 1 down.
        joint = -1 if self.mobile else 0
        # (link, joint, revolute, forward, half length, i half length) per step of
        # propagate's two walks; backwards the half lengths are negated.
        kind = [None if j in self._general else x for j, x in enumerate(self.revolute_list)]
        self._distal_plan = [
            (i, i + joint, kind[i + joint] if 0 <= i + joint < n else False,
             True, self.half_list[i], self._ihalf_list[i]) for i in range(N)]
        self._proximal_plan = [
            (i, i, kind[i] if i < n else False, False, -self.half_list[i],
             -self._ihalf_list[i]) for i in range(N - 1, -1, -1)]
        # The general joints' steps, (j, forward): revolute? and the turns before and
        # after J(q) as (angle, exp(-i angle)); backwards they run the other way round.
        self._turns = {}
        for j in self._general.tolist():
            steps = [(float(x), rect(1.0, -float(x))) for x in (pre[j], post[j])]
            backwards = [(-x, c.conjugate()) for x, c in reversed(steps)]
            self._turns[j, True] = (self.revolute_list[j],) + tuple(steps)
            self._turns[j, False] = (self.revolute_list[j],) + tuple(backwards)

    @staticmethod
    def joint_turns(chain):
        """
        Return (pre, post) (n,): joint j's constant turns in the segment-aligned frames.

        Joint j joins link p to link i (a fixed chain's first joint joins the
        ground at ``base_pose`` to link 0: P = identity, phi_p = 0), with origin
        P_p = (x, y, theta) and slide angle a_j (0 for a revolute joint).  As
        f'_p = f_p (0, 0, phi_p), h_p = f'_p (l_p, 0, 0) and P_p = (0, 0, phi_p)
        (l_p, 0, 0) (0, 0, theta - phi_p),

            f'_i = h_p (0, 0, pre_j) J(q_j) (0, 0, post_j),  J = (0, 0, q) or (q, 0, 0),

        with pre_j = theta - phi_p + a_j and post_j = phi_i - a_j: the seeds'
        joint with constant turns about it, both zero in the seeds' layout.
        pre_j + post_j lies in (-pi, pi]: the chain took theta modulo 2 pi.
        """
        phi, n = chain.segment_angles, chain.n
        a = np.where(chain.revolute == 1.0, 0.0, chain.prismatic_angles)
        links = chain.joint_link
        parent_turn = np.zeros(n)
        between = links > 0                           # a fixed chain's joint 0 has no parent
        p = links[between] - 1
        parent_turn[between] = chain.joint_origins[p, 2] - phi[p]
        pre = parent_turn + a
        return pre, phi[links] - a

    # -- the batch path ------------------------------------------------------

    def per_link(self, q):
        """Return joint values (..., n) laid out per link (..., N): the link's preceding joint."""
        if not self.mobile:
            return q
        return np.concatenate([np.zeros(q.shape[:-1] + (1,), dtype=q.dtype), q], axis=-1)

    def _relative_to_base(self, a):
        """Return a (..., N) minus its base-link entry (mobile) or a itself (fixed)."""
        if not self.mobile:
            return a
        return a - a[..., self.base_link:self.base_link + 1]

    def cumulative(self, a):
        """Return the cumulative sum of a (..., N) over links, relative to the base link."""
        if self._triangle is None:
            return self._relative_to_base(np.cumsum(a, axis=-1))
        # One small matrix product does both, several times faster than
        # numpy's cumsum along short rows.
        return a @ (self._triangle_complex if a.dtype.kind == 'c' else self._triangle)

    def planar(self, r):
        """Return (theta, u, f, g, h): angles, headings and complex positions (..., N)."""
        q = self.per_link(r)
        theta = self.cumulative(q * self.link_revolute)
        if self._theta_offset is not None:
            theta = theta + self._theta_offset
        u = heading(theta)
        half_u = self.half * u
        g = self._medial_positions(u, q, half_u)
        return theta, u, g - half_u, g, g + half_u

    def _medial_positions(self, u, q, half_u):
        """Return g (..., N) from headings u, per-link joint values q and l u / 2."""
        # h_i = sum_{k <= i} (delta_k + l_k) u_k and g_i = h_i - l_i u_i / 2, relative to g_b.
        g = self.cumulative((q * self.link_prismatic + self.link_lengths) * u) - half_u
        if self.mobile:
            return g + half_u[..., self.base_link:self.base_link + 1]
        return g + self._origin

    def half_angles(self, r):
        """Return theta / 2 (..., N) for joint values r (..., n)."""
        if self._triangle is not None:
            half = r @ self._half_angle_matrix
        else:
            half = 0.5 * self.cumulative(self.per_link(r) * self.link_revolute)
        if self._theta_offset is not None:
            half += 0.5 * self._theta_offset
        return half

    def i_medial(self, u, r):
        """
        Return (i g, screws) (..., N), (..., n) from headings u and joint values r.

        i g: i times the medial positions; screws: joint j's screw per unit rate,
        c_j u_j - rev_j i g_j (revolute: -i f_j, prismatic: u_j).
        """
        if self._triangle is None:
            ig = 1j * self._medial_positions(u, self.per_link(r), self.half * u)
            joints = self._joints
            return ig, u[..., joints] * self._screw_u + ig[..., joints] * self._screw_g
        x = u @ self._ig_matrix
        p = self._prismatic_joints
        if p.size:   # an all-revolute chain skips an empty product and a pass over x
            x += (r[..., p] * u[..., self._prismatic_links]) @ self._ig_prismatic_matrix
        if not self.mobile:
            x += self._i_origin
        return x[..., :self.N], x[..., self.N:]

    def joint_sum(self, x):
        """Return the sum over joints j of x_j (..., n, complex) onto the links beyond j."""
        if self._triangle is not None:
            return x @ self._joint_triangle
        return self.cumulative(self.per_link(x))

    def angular_rates(self, r_dot):
        """Return each link's shape-induced angular velocity (..., N)."""
        if self._triangle is not None:
            return r_dot @ self._angle_matrix
        return self.cumulative(self.per_link(r_dot) * self.link_revolute)

    def screws(self, u, f):
        """Return each link's preceding-joint screw as (v complex, omega) (..., N)."""
        return self._link_revolute_i * f + self.link_prismatic * u, self.link_revolute

    def screws_one(self, e, z):
        """
        Return each joint's screw (v_x, v_y, omega) of one configuration, as n tuples.

        Plain Python on the poses' headings e and positions z (lists of complex):
        joint j moving link L at unit rate turns it about its proximal point
        f_L = z_L - e_L l_L / 2, v = -i f_L and omega = 1 (revolute), or slides it
        along e_L times the joint's slide direction, omega = 0 (prismatic).
        """
        half, screws = self.half_list, []
        for L, revolute, slide in zip(self._joint_link_list, self.revolute_list,
                                      self.slide_list):
            if revolute:
                f = z[L] - e[L] * half[L]
                screws.append((f.imag, -f.real, 1.0))
            else:
                u = e[L] * slide
                screws.append((u.real, u.imag, 0.0))
        return screws

    def spatial(self, u, f, r_dot):
        """Return each link's shape-induced spatial velocity V_i as (v, omega) (..., N)."""
        rates = self.per_link(np.asarray(r_dot, dtype=float))
        V_w = self.cumulative(rates * self.link_revolute)
        S_v, _ = self.screws(u, f)
        return self.cumulative(S_v * rates), V_w

    @staticmethod
    def body(u, p, W_v, W_w):
        """Return Ad_p^-1 (W) (..., 3): the velocity of point p under the spatial twist W."""
        v = np.conj(u) * (W_v + 1j * W_w * p)
        xi = np.empty(v.shape + (3,))
        xi[..., 0], xi[..., 1], xi[..., 2] = v.real, v.imag, W_w
        return xi

    # -- one configuration, in pure Python ------------------------------------

    def propagate(self, r, r_dot, xi_b=(0.0, 0.0, 0.0), means=False):
        """
        Return each link's medial frame state for one configuration, by the notes' eq. (2.37).

        See :meth:`~planar_kinematics.core.chain.Chain.propagate`, which calls it.
        With ``means``, the mass-weighted means of the medial frames (sum w_i z_i,
        sum w_i theta_i, sum w_i omega_i, sum w_i e_i v_i, with w_i =
        ``self.mass_fractions``) are accumulated in the same pass and returned
        sixth (else None): in the loop they cost 1.25 us for ten links, four
        passes over the lists afterwards 1.84 us (:meth:`KinematicState.medial_means
        <planar_kinematics.core.state.KinematicState.medial_means>` is that
        fallback), which the core's 2.5x-pinocchio target cannot spare.

        One function of over 60 lines on purpose: its loop is the per-message hot
        path, and a call per link step (34 ns bare on this machine, more with its
        arguments and results, once per link) would cost more than the 2.5x target
        leaves (the single update measures 2.46-2.50x).
        """
        N, half, ihalf = self.N, self.half_list, self._ihalf_list
        e, z, theta, v, omega = [1.0 + 0j] * N, [0j] * N, [0.0] * N, [0j] * N, [0.0] * N
        s_z, s_t, s_w, s_v = 0j, 0.0, 0.0, 0j
        if means:
            w_list, w_complex = self.mean_weight_lists
        if self.mobile:
            b = self.base_link
            w0 = float(xi_b[2])
            v0 = v[b] = complex(xi_b[0], xi_b[1])
            omega[b] = w0
            # Distal: start at h_b; joint i - 1 precedes link i.
            first, ee, zz, t = b + 1, 1.0 + 0j, complex(half[b]), 0.0
            vv, w = v0 + w0 * ihalf[b], w0
            if means:
                # The base link's terms: g_b is the origin, at angle 0.
                s_w, s_v = w_list[b] * w0, w_complex[b] * v0
        else:
            # The ground ends at "h_0" = base_pose, at rest; joint i precedes link i.
            first, ee, zz, t, vv, w = 0, self._base_heading, self._origin, self._theta_0, 0j, 0.0
        passes = [(self._distal_plan[first:], (ee, zz, t, vv, w))]
        if self.mobile:
            # Proximal: start at f_b; joint i joins link i to link i + 1, walked backwards.
            passes.append((self._proximal_plan[N - b:],
                           (1.0 + 0j, complex(-half[b]), 0.0, v0 - w0 * ihalf[b], w0)))
        for plan, (ee, zz, t, vv, w) in passes:
            for i, j, revolute_j, forward, hl, ihl in plan:
                # Backwards the joint turns (slides) the other way and hl, ihl are negated.
                q = r[j]
                q_dot = r_dot[j]
                if not forward:
                    q = -q
                    q_dot = -q_dot
                if revolute_j:
                    # vv / c turns vv back by q (|c| = 1), 13 ns cheaper than * c.conjugate().
                    c = rect(1.0, q)
                    w += q_dot
                    vv, ee, t = vv / c, ee * c, t + q
                elif revolute_j is False:
                    vv += q_dot + w * q * 1j
                    zz += ee * q
                else:
                    # A joint off the seeds' layout: turn, J(q), turn (Kernels.joint_turns).
                    revolute_j, (a_0, c_0), (a_1, c_1) = self._turns[j, forward]
                    vv, ee, t = vv * c_0, ee * c_0.conjugate(), t + a_0
                    if revolute_j:
                        c = rect(1.0, q)
                        w += q_dot
                        vv, ee, t = vv / c, ee * c, t + q
                    else:
                        vv += q_dot + w * q * 1j
                        zz += ee * q
                    vv, ee, t = vv * c_1, ee * c_1.conjugate(), t + a_1
                # Half a link at a time: to g_i, store, then on to h_i (f_i backwards).
                dv, dz = w * ihl, ee * hl
                vv += dv
                zz += dz
                e[i] = ee
                z[i] = zz
                theta[i] = t
                v[i] = vv
                omega[i] = w
                if means:
                    w_i, w_c = w_list[i], w_complex[i]
                    s_z += w_c * zz
                    s_t += w_i * t
                    s_w += w_i * w
                    s_v += w_c * (ee * vv)
                vv += dv
                zz += dz
        return e, z, theta, v, omega, ((s_z, s_t, s_w, s_v) if means else None)

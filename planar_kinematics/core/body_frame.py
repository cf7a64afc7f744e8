"""
Generalized body frames beta(r) and their body velocity (Hatton & Choset, ch. 2).

beta(r) is a pose relative to the base link's medial frame g_b (mobile chain) or
to the fixed frame (fixed chain).  Its body velocity is the notes' eq. (2.63),

    xi_beta = Ad_beta^-1 (xi_b + T_beta R_{beta^-1} (d beta / d r) r_dot),

where ``v_beta = T_beta R_{beta^-1} (d beta / d r) r_dot`` is the shape-induced
spatial velocity of beta in base coordinates, and its inverse is
xi_b = Ad_beta xi_beta - v_beta.  For a fixed chain xi_b = 0.

Kinds (one class each, :data:`START_FRAMES`, giving beta's pose and velocity on
arrays and on a :class:`~planar_kinematics.core.state.KinematicState`):

- ``link``: a link's proximal, medial or distal frame;
- ``centered``: odd N, the middle link's medial frame; even N, the middle
  joint's frame f_k P_k rotated by alpha_k / 2 (revolute) or shifted by
  delta_k / 2 along its slide (prismatic) (the seeds' layout: h_k);
- ``com_mean``: the mass-weighted mean of the medial positions with the
  mass-weighted mean of the (unwrapped, cumulative) medial orientations;
- ``principal_axes``: the virtual chassis, the principal axes of the mass-weighted
  medial points, x from tail to head (:mod:`planar_kinematics.core.principal_axes`);
  undefined at some shapes, where the per-message path raises :class:`UndefinedFrame`;
- ``min_perturbation``: one of the last two composed with a tabulated E(r)
  (:class:`ShapeTable`, :func:`compose_table`).

Every kind may carry a constant offset composed on the right: beta' = beta o.
A constant right offset leaves v_beta unchanged, so only Ad_beta' changes.
"""

from cmath import rect
import math
from operator import mul

import numpy as np

from planar_kinematics.core import se2
from planar_kinematics.core.chain import finite_array, LinkFrames, POINTS
from planar_kinematics.core.errors import ChainError, OutsideGrid, UndefinedFrame
from planar_kinematics.core.kernels import heading_of_half
from planar_kinematics.core.principal_axes import chassis, chassis_one, PRINCIPAL_AXES
from planar_kinematics.core.state import KinematicState
from planar_kinematics.core.threads import single_threaded_blas

LINK = 'link'
CENTERED = 'centered'
COM_MEAN = 'com_mean'
MIN_PERTURBATION = 'min_perturbation'
KINDS = (LINK, CENTERED, COM_MEAN, PRINCIPAL_AXES)
STARTS = (COM_MEAN, CENTERED)   # the frames a min_perturbation frame may start from


class BodyFrame:
    """A choice of body frame beta(r) for one chain; build with :meth:`from_description`."""

    def __init__(self, chain, kind, link, point, offset, table=None, start=COM_MEAN):
        self.chain = chain
        self.kind = kind
        self.link = link
        self.point = point
        self.offset = offset
        self.has_offset = bool(np.any(offset != 0.0))
        # min_perturbation: beta = (the start frame) E(r) (offset), E tabulated.
        self.table = table
        self.start = start if kind == MIN_PERTURBATION else kind
        self.weights = chain.kernels.mass_fractions
        self._offset = (complex(offset[0], offset[1]), float(offset[2]))
        N = chain.N
        # The middle joint for an even chain: the one joining links N/2 and N/2 + 1.
        self.middle_link = N // 2 - 1 if N % 2 == 0 else (N - 1) // 2
        self.middle_joint = None
        if self.start == CENTERED and N % 2 == 0:
            self.middle_joint = int(np.flatnonzero(chain.joint_link == N // 2)[0])
        self.start_frame = START_FRAMES[self.start](self)

    @classmethod
    def from_description(cls, chain, kind='com_mean', link='', point='medial',
                         offset=(0.0, 0.0, 0.0), table=None, start=COM_MEAN):
        """
        Validate a body-frame description against a chain and build it.

        :param chain: the :class:`~planar_kinematics.core.chain.Chain`
        :param kind: ``'link'``, ``'centered'``, ``'com_mean'``, ``'principal_axes'`` or
            ``'min_perturbation'``
        :param link: for ``'link'``: a link name (or 0-based index)
        :param point: for ``'link'``: ``'proximal'``, ``'medial'`` or ``'distal'``
        :param offset: constant pose (x, y, theta) composed on the right
        :param table: for ``'min_perturbation'``: the :class:`ShapeTable` of E(r),
            computed above this module (planar_kinematics.locomotion.min_perturbation)
        :param start: for ``'min_perturbation'``: ``'com_mean'`` or ``'centered'``, the
            frame E(r) is composed onto
        :raises ChainError: naming the offending field and value
        """
        if kind == MIN_PERTURBATION:
            if not isinstance(table, ShapeTable) or table.m != chain.n:
                raise ChainError('body_frame.type min_perturbation needs its table of E(r) '
                                 f'over the {chain.n} shape variables')
            if start not in STARTS:
                raise ChainError(f'body_frame.min_perturbation.from = {start!r}: must be '
                                 'com_mean or centered')
            return cls(chain, kind, None, point,
                       finite_array('body_frame.offset', offset, 3), table, start)
        if kind not in KINDS:
            raise ChainError(f"body_frame.type = {kind!r}: must be 'link', 'centered', "
                             "'com_mean', 'principal_axes' or 'min_perturbation'")
        if point not in POINTS:
            raise ChainError(f"body_frame.point = {point!r}: must be 'proximal', 'medial' or "
                             "'distal'")
        index = None
        if kind == LINK:
            if (isinstance(link, (int, np.integer)) and not isinstance(link, bool)
                    and 0 <= link < chain.N):
                index = int(link)
            elif link in chain.link_names:
                index = chain.link_names.index(link)
            elif link == '':
                raise ChainError("body_frame.link is empty: body_frame.type 'link' needs a "
                                 'link name from chain.link_names')
            else:
                raise ChainError(f'body_frame.link = {link!r} is not in chain.link_names '
                                 f'{list(chain.link_names)}')
        offset = finite_array('body_frame.offset', offset, 3)
        return cls(chain, kind, index, point, offset)

    # -- beta and its shape-induced spatial velocity ---------------------------
    #
    # Positions are complex x + i y and a spatial velocity (in base coordinates)
    # is (v complex, omega), as in kernels.py.  beta is the start kind's frame
    # (a class each, below), then E(r) for min_perturbation, then the offset;
    # the last two are composed by the same functions on numpy arrays (batch)
    # and on Python numbers (one configuration).

    def _compose(self, beta, E):
        """Return beta = beta_0 E(r) o from beta_0 and E's terms (or None)."""
        if E is not None:
            beta = compose_table(beta, *E)
        if self.has_offset:
            beta = compose_offset(beta, self._offset)
        return beta

    def _beta(self, theta, u, frames, V_v, V_w, r, P=None, r_dot=None):
        """
        Return (z, theta, v, omega) of beta (offset included) and of v_beta, on arrays.

        P, if given, is V_v + i V_w g, the spatial velocities of the medial points,
        and frames then a :class:`_Frames`.  r_dot: the rates that gave V (or, for
        per-joint columns, the identity); a min_perturbation frame needs them.
        """
        beta = self.start_frame.batch(theta, u, frames, V_v, V_w, r, P)
        E = None if self.table is None else self.table.terms(r, r_dot)
        return self._compose(beta, E)

    def beta_of_state(self, state):
        """Return (z, theta, V_v, V_w) of beta from a :class:`KinematicState`, in plain Python."""
        beta = self.start_frame.one(state)
        if self.table is None and not self.has_offset:
            return beta
        E = None if self.table is None else self.table.terms_one(state.r, state.r_dot)
        return self._compose(beta, E)

    def state(self, r, r_dot, xi=None, input_frame='base'):
        """
        Propagate one configuration once: the :class:`KinematicState` every output reads.

        The per-message path: plain Python on :meth:`Kernels.propagate`, a few
        microseconds for ten links.  With ``input_frame='body'`` xi is xi_beta,
        and xi_b = Ad_beta xi_beta - v_beta (:func:`base_from_beta`) is added to
        the shape-induced state; with xi None (a mobile chain whose xi_b comes
        later, e.g. from the local connection) the state is shape-induced only:
        add xi_b with :meth:`KinematicState.add_base_twist`.

        :param r: joint values, n floats
        :param r_dot: joint rates, n floats
        :param xi: mobile: input body velocity (v_x, v_y, omega), or None; ignored when fixed
        :param input_frame: ``'base'`` (xi is xi_b of g_b) or ``'body'`` (xi is xi_beta)
        :return: :class:`KinematicState` with its ``beta`` set
        """
        chain = self.chain
        if input_frame not in ('base', 'body'):
            raise ChainError(f"input_frame = {input_frame!r}: must be 'base' or 'body'")
        base = chain.mobile and xi is not None and input_frame == 'base'
        state = KinematicState(chain, r, r_dot, chain.kernels.propagate(
            r, r_dot, xi if base else _REST, self.start_frame.uses_means))
        state.beta = self.beta_of_state(state)
        if chain.mobile and xi is not None and not base:
            state.add_base_twist(*base_from_beta(state.beta, complex(xi[0], xi[1]), xi[2]))
        return state

    def update(self, r, r_dot, xi=(0.0, 0.0, 0.0), input_frame='base', points=POINTS):
        """
        Return the body velocity of the link frames and of beta for one configuration.

        :meth:`state` read out as floats; :func:`body_velocities` is the batch
        path and gives the same numbers.

        :param r: joint values, n floats
        :param r_dot: joint rates, n floats
        :param xi: mobile: input body velocity (v_x, v_y, omega); ignored when fixed
        :param input_frame: ``'base'`` (xi is xi_b of g_b) or ``'body'`` (xi is xi_beta)
        :param points: which of ``'proximal'``, ``'medial'``, ``'distal'`` to give
        :return: ({point: [(v_x, v_y, omega) per link]}, (v_x, v_y, omega) of beta)
        """
        state = self.state(r, r_dot, xi, input_frame)
        return {point: state.twists(point) for point in points}, state.beta_twist()

    @single_threaded_blas
    def beta(self, r):
        """
        Return the body frame's pose at joint values r, offset included.

        :param r: joint values ``(..., n)``
        :return: poses ``(..., 3)``
        """
        r = np.asarray(r, dtype=float)
        theta, u, *frames = self.chain.kernels.planar(r)
        zero = np.zeros(theta.shape)
        z, angle, _, _ = self._beta(theta, u, frames, zero, zero, r)
        return np.stack([z.real, z.imag, angle], axis=-1)

    @single_threaded_blas
    def spatial_jacobian(self, r):
        """
        Return (beta, T_beta R_{beta^-1} d beta / d r); the latter is ``(..., 3, n)``.

        Column j is the spatial velocity of beta (base coordinates) per unit r_dot_j.

        :param r: joint values ``(..., n)``, or the :class:`KinematicState` of one
            configuration (its poses are used, nothing is propagated again)
        """
        if isinstance(r, KinematicState):
            state = r
            return state.derived(('spatial_jacobian', id(self)), lambda: self._spatial_jacobian(
                np.asarray(state.r, dtype=float), *state.arrays()))
        r = np.asarray(r, dtype=float)
        return self._spatial_jacobian(r, *self.chain.kernels.planar(r))

    def _spatial_jacobian(self, r, theta, u, *frames):
        chain = self.chain
        S_v, S_w = chain.kernels.screws(u, frames[0])
        sign = chain.kernels.spatial_sign.T                                   # (n, N)
        V_v = S_v[..., chain.joint_link, None] * sign                  # (..., n, N)
        V_w = S_w[chain.joint_link, None] * sign
        z, angle, v_v, v_w = self._beta(theta[..., None, :], u[..., None, :],
                                        [p[..., None, :] for p in frames], V_v, V_w,
                                        r[..., None, :], r_dot=np.eye(chain.n))
        beta = np.stack([z[..., 0].real, z[..., 0].imag, angle[..., 0]], axis=-1)
        return beta, np.stack(np.broadcast_arrays(v_v.real, v_v.imag, v_w), axis=-2)

    @single_threaded_blas
    def d_beta_d_r(self, r):
        """
        Return d beta / d r, the derivative of beta's (x, y, theta) coordinates.

        :param r: joint values ``(..., n)``
        :return: ``(..., 3, n)``
        """
        beta, S = self.spatial_jacobian(r)
        return se2.T_eR_g(beta) @ S

    @single_threaded_blas
    def jacobian(self, r):
        """
        Return J_beta with xi_beta = J_beta [xi_b; r_dot] (mobile) or J_beta r_dot (fixed).

        :param r: joint values ``(..., n)``, or a :class:`KinematicState`
        :return: ``(..., 3, 3 + n)`` or ``(..., 3, n)``
        """
        beta, S = self.spatial_jacobian(r)
        Ad_inv = se2.Ad_inv(beta)
        J_shape = Ad_inv @ S
        if not self.chain.mobile:
            return J_shape
        return np.concatenate([np.broadcast_to(Ad_inv, J_shape.shape[:-1] + (3,)), J_shape],
                              axis=-1)

    @single_threaded_blas
    def xi_beta(self, r, r_dot, xi_b=None):
        """
        Return xi_beta = Ad_beta^-1 (xi_b + v_beta), the notes' eq. (2.63).

        :param r: joint values ``(..., n)``
        :param r_dot: joint rates ``(..., n)``
        :param xi_b: mobile: body velocity of g_b ``(..., 3)``
        :return: ``(..., 3)``
        """
        return body_velocities(self, r, r_dot, xi_b, points=())[1]

    @single_threaded_blas
    def xi_b_from_xi_beta(self, r, r_dot, xi_beta):
        """
        Return xi_b = Ad_beta xi_beta - v_beta: the base's velocity from beta's.

        :param r: joint values ``(..., n)``
        :param r_dot: joint rates ``(..., n)``
        :param xi_beta: body velocity of beta ``(..., 3)``
        :return: ``(..., 3)``
        """
        if not self.chain.mobile:
            # The fixed frame does not move: xi_b = 0 whatever beta does.
            return np.zeros(np.broadcast_shapes(np.shape(r)[:-1], np.shape(xi_beta)[:-1]) + (3,))
        r = np.asarray(r, dtype=float)
        theta, u, *frames = self.chain.kernels.planar(r)
        V_v, V_w = self.chain.kernels.spatial(u, frames[0], r_dot)
        beta = self._beta(theta, u, frames, V_v, V_w, r, r_dot=r_dot)
        xi_beta = np.asarray(xi_beta, dtype=float)
        xi_v, xi_w = base_from_beta(beta, xi_beta[..., 0] + 1j * xi_beta[..., 1],
                                    xi_beta[..., 2])
        return np.stack(np.broadcast_arrays(xi_v.real, xi_v.imag, xi_w), axis=-1)


_REST = (0.0, 0.0, 0.0)


def unit(angle):
    """Return exp(i angle): cmath for a Python float, numpy for arrays."""
    if isinstance(angle, float):
        return rect(1.0, angle)
    return np.exp(1j * angle)


def compose_table(beta, E_xy, E_theta, E_dot_xy=None, E_dot_theta=None):
    """
    Return beta = beta_0 E(r) from beta_0's pose and v_beta_0 (spatial, base coordinates).

    v_beta = v_beta_0 + Ad_{beta_0} (E_dot E^-1), the spatial velocity of E in
    beta_0 being (E_dot_xy - i E_dot_theta E_xy, E_dot_theta).  Numbers or arrays.
    """
    z, angle, v_v, v_w = beta
    u_0 = unit(angle)
    if E_dot_xy is not None:
        v_v = v_v + u_0 * (E_dot_xy - 1j * E_dot_theta * E_xy) - 1j * E_dot_theta * z
        v_w = v_w + E_dot_theta
    return z + u_0 * E_xy, angle + E_theta, v_v, v_w


def compose_offset(beta, offset):
    """
    Return beta o for a constant offset o = (o_xy complex, o_theta).

    A constant right offset moves beta but not its spatial velocity.  Numbers or arrays.
    """
    z, angle, v_v, v_w = beta
    return z + unit(angle) * offset[0], angle + offset[1], v_v, v_w


def base_from_beta(beta, xi_v, xi_w):
    """
    Return xi_b = Ad_beta xi_beta - v_beta as (v complex, omega): ``twist.input_frame: body``.

    The notes' eq. (2.63) solved for xi_b.  Numbers or arrays.

    :param beta: (z, theta, V_v, V_w) of beta, its spatial velocity shape-induced only
    :param xi_v: xi_beta's linear part v_x + i v_y
    :param xi_w: xi_beta's omega
    """
    z, angle, v_v, v_w = beta
    return unit(angle) * xi_v - 1j * xi_w * z - v_v, xi_w - v_w


# -- the kinds of body frame, one class each ---------------------------------
#
# Each gives beta's pose (z, theta) and its spatial velocity (V_v, V_w) in base
# coordinates in two forms: ``batch`` on the arrays of Kernels.planar (linear in
# (V_v, V_w), so the same code gives v_beta from per-link velocities (..., N) and
# the spatial Jacobian from per-joint columns (..., n, N), the geometry broadcast
# to match), and ``one`` on a KinematicState in plain Python.  A new kind is one
# more class here and its entry in START_FRAMES.

class LinkPoint:
    """``link``: a link's proximal, medial or distal frame (``centered``, N odd: g_{(N+1)/2})."""

    uses_means = False

    def __init__(self, body_frame, link, point):
        chain = body_frame.chain
        self.link, self.k = link, POINTS.index(point)
        self.x = (self.k - 1) * float(chain.kernels.half[link])
        # f_i is turned back from its segment by phi_i (kernels.py).
        self.turn = float(chain.segment_angles[link]) if self.k == 0 else 0.0

    def batch(self, theta, u, frames, V_v, V_w, r, P=None):
        """Return (z, theta, V_v, V_w) of the frame on arrays."""
        i = self.link
        angle = theta[..., i] - self.turn if self.turn else theta[..., i]
        return frames[self.k][..., i], angle, V_v[..., i], V_w[..., i]

    def one(self, state):
        """Return (z, theta, V_v, V_w) of the frame from a state (points move with the link)."""
        i = self.link
        angle = state.theta[i] - self.turn if self.turn else state.theta[i]
        return (state.z[i] + state.e[i] * self.x, angle) + state.link_spatial(i)


class MiddleJoint:
    """
    ``centered``, N even: the middle joint's frame turned by alpha_k / 2 (or moved delta_k / 2).

    The joint's frame f_k P_k is h_k turned by Kernels.joint_turns' pre_k - a_k;
    beta turns (or slides) at half the joint rate about the same screw: its
    spatial velocity is the mean of links k and k + 1's.
    """

    uses_means = False

    def __init__(self, body_frame, k, j):
        chain = body_frame.chain
        self.k, self.j, self.revolute = k, j, bool(chain.revolute[j])
        self.half = float(chain.kernels.half[k])
        pre = float(chain.kernels.pre_turn[j])
        # The slide direction on h_k's heading, and the joint frame's angle on h_k's.
        self.slide = rect(1.0, pre)
        self.turn = pre if self.revolute else pre - float(chain.prismatic_angles[j])

    def _pose(self, h, angle, u, q):
        if self.revolute:
            return h, angle + (0.5 * q + self.turn)
        return h + 0.5 * q * (u * self.slide), angle + self.turn

    def batch(self, theta, u, frames, V_v, V_w, r, P=None):
        """Return (z, theta, V_v, V_w) of the frame on arrays."""
        k = self.k
        z, angle = self._pose(frames[2][..., k], theta[..., k], u[..., k], r[..., self.j])
        return (z, angle, 0.5 * (V_v[..., k] + V_v[..., k + 1]),
                0.5 * (V_w[..., k] + V_w[..., k + 1]))

    def one(self, state):
        """Return (z, theta, V_v, V_w) of the frame from a state."""
        k = self.k
        e = state.e[k]
        z, angle = self._pose(state.z[k] + e * self.half, state.theta[k], e, state.r[self.j])
        (V_0, W_0), (V_1, W_1) = state.link_spatial(k), state.link_spatial(k + 1)
        return z, angle, 0.5 * (V_0 + V_1), 0.5 * (W_0 + W_1)


class ComMean:
    """
    ``com_mean``: the mass-weighted mean of the medial positions and of the link angles.

    beta_dot is the weighted mean of the medial points' velocities; its spatial
    velocity moves the reference to the origin: v_beta = z_dot - i omega z, the
    notes' T_beta R_{beta^-1} beta_dot.  They are the state's medial means,
    propagated with it (``uses_means``).
    """

    uses_means = True

    def __init__(self, body_frame):
        self.weights = body_frame.weights

    def batch(self, theta, u, frames, V_v, V_w, r, P=None):
        """Return (z, theta, V_v, V_w) of the frame on arrays (P: medial points' velocities)."""
        w = self.weights
        angle, v_w = theta @ w, V_w @ w
        if P is None:
            g = frames[1]
            z = g @ w
            v_v = (V_v + 1j * V_w * (g - z[..., None])) @ w
        else:
            z = frames.medial_mean(w)
            v_v = P @ w - 1j * v_w * z
        return z, angle, v_v, v_w

    def one(self, state):
        """Return (z, theta, V_v, V_w) of the frame from a state."""
        z, angle, w_beta, z_dot = state.means or state.medial_means()
        return z, angle, z_dot - 1j * w_beta * z, w_beta


class PrincipalAxesFrame:
    """
    ``principal_axes``: the virtual chassis on the medial points (core/principal_axes.py).

    The medial point of link i moves at P_i = V_i + i W_i g_i in base coordinates
    ((V_i, W_i) link i's spatial velocity); on a state that is e_i v_i.  At an
    undefined shape :meth:`one` raises :class:`UndefinedFrame`; :meth:`batch`
    gives values there that are not meaningful (omega nan at an isotropic moment).
    """

    uses_means = False

    def __init__(self, body_frame):
        self.weights = body_frame.weights
        self._weight_list = self.weights.tolist()
        self.length = float(np.sum(body_frame.chain.link_lengths))

    def batch(self, theta, u, frames, V_v, V_w, r, P=None):
        """Return (z, theta, V_v, V_w) of the frame on arrays (P: medial points' velocities)."""
        g = frames[1]
        if P is None:
            P = V_v + 1j * V_w * g
        z, angle, _, _, _, v_v, v_w = chassis(g, self.weights, P)
        return z, angle, v_v, v_w

    def one(self, state):
        """
        Return (z, theta, V_v, V_w) of the frame from a state.

        :raises UndefinedFrame: within the thresholds of an undefined shape
        """
        beta = chassis_one(self._weight_list, state.z, list(map(mul, state.e, state.v)),
                           self.length)
        if isinstance(beta, str):
            raise UndefinedFrame(f'body_frame.type principal_axes is undefined at this shape: '
                                 f'{beta}')
        return beta


def _centered(body_frame):
    if body_frame.middle_joint is None:
        return LinkPoint(body_frame, body_frame.middle_link, 'medial')
    return MiddleJoint(body_frame, body_frame.middle_link, body_frame.middle_joint)


# The frame beta starts from, per kind (min_perturbation: its ``from``, then E(r)).
START_FRAMES = {
    LINK: lambda body_frame: LinkPoint(body_frame, body_frame.link, body_frame.point),
    CENTERED: _centered,
    COM_MEAN: ComMean,
    PRINCIPAL_AXES: PrincipalAxesFrame,
}


class ShapeTable:
    """
    A pose E(r) tabulated on a regular grid over the shape space.

    The grid spans [-range, range] in each of the m shape variables with
    ``points`` nodes per axis; between nodes E is interpolated multilinearly
    (the Q1 finite element that min_perturbation solves for) and dE/dr is that
    interpolant's own derivative, so the published xi_beta is exactly the rate of
    the published beta (within a cell; the derivative jumps across cell faces).
    What E is, and how it is computed, is not this module's business: a
    min_perturbation frame's table comes from planar_kinematics.locomotion.min_perturbation.
    """

    def __init__(self, extent, values):
        """
        Hold a table.

        :param extent: the grid's half-width (range) in every shape variable
        :param values: E at the nodes ``(points,) * m + (3,)``
        """
        values = np.asarray(values, dtype=float)
        self.m = values.ndim - 1
        self.points = values.shape[0]
        self.extent = float(extent)
        self.spacing = 2.0 * self.extent / (self.points - 1)
        self.values = values
        # Plain-Python copy for evaluate_one(): E per node, nodes row-major.
        self._flat = values.reshape(-1, 3).tolist()
        self._strides = [self.points ** (self.m - 1 - d) for d in range(self.m)]
        self._corners = [tuple((c >> (self.m - 1 - d)) & 1 for d in range(self.m))
                         for c in range(2 ** self.m)]

    def contains(self, r):
        """Return whether one shape (m floats) lies on the grid (its boundary included)."""
        limit = self.extent * (1.0 + 1e-12)
        return all(-limit <= q <= limit for q in r)

    def evaluate(self, r):
        """
        Return E(r) ``(..., 3)`` and dE/dr ``(..., 3, m)``; nan for shapes off the grid.

        :param r: shapes ``(..., m)``
        """
        r = np.asarray(r, dtype=float)
        t = (r + self.extent) / self.spacing
        inside = np.all((t >= -1e-9) & (t <= self.points - 1 + 1e-9), axis=-1)
        cell = np.clip(np.floor(t), 0, self.points - 2).astype(int)
        f = np.clip(t - cell, 0.0, 1.0)
        E = np.zeros(r.shape[:-1] + (3,))
        dE = np.zeros(r.shape[:-1] + (3, self.m))
        for corner in self._corners:
            index = tuple(cell[..., d] + corner[d] for d in range(self.m))
            # The corner's weight prod_d w_d, and its derivative in r_k (w_k -> +-1/h).
            w = [f[..., d] if corner[d] else 1.0 - f[..., d] for d in range(self.m)]
            node = self.values[index]
            E += np.prod(w, axis=0)[..., None] * node
            for k in range(self.m):
                slope = (1.0 if corner[k] else -1.0) / self.spacing
                others = np.prod([w[d] for d in range(self.m) if d != k] or [1.0], axis=0)
                dE[..., k] += (slope * others)[..., None] * node
        E[~inside] = np.nan
        dE[~inside] = np.nan
        return E, dE

    def terms(self, r, r_dot=None):
        """Return (E_xy, E_theta, E_dot_xy, E_dot_theta) on arrays for :func:`compose_table`."""
        E, dE = self.evaluate(r)
        if r_dot is None:
            return E[..., 0] + 1j * E[..., 1], E[..., 2]
        E_dot = (dE @ np.asarray(r_dot, dtype=float)[..., None])[..., 0]
        return (E[..., 0] + 1j * E[..., 1], E[..., 2], E_dot[..., 0] + 1j * E_dot[..., 1],
                E_dot[..., 2])

    def terms_one(self, r, r_dot):
        """Return :meth:`terms` of one shape in plain Python."""
        (ex, ey, et), dE = self.evaluate_one(r)
        dx, dy, dt = (sum(map(mul, row, r_dot)) for row in dE)
        return complex(ex, ey), et, complex(dx, dy), dt

    def evaluate_one(self, r):
        """
        Return (E, dE/dr) of one shape on the grid: 3 floats and 3 rows of m floats.

        :raises OutsideGrid: for a shape off the grid
        """
        if not self.contains(r):
            raise OutsideGrid(f'shape {list(r)} is outside the min_perturbation grid '
                              f'(+-{self.extent} in every shape variable)')
        m = self.m
        cells, fractions = [], []
        for q in r:
            t = (q + self.extent) / self.spacing
            k = min(max(int(math.floor(t)), 0), self.points - 2)
            cells.append(k)
            fractions.append(min(max(t - k, 0.0), 1.0))
        E = [0.0, 0.0, 0.0]
        dE = [[0.0] * m for _ in range(3)]
        for corner in self._corners:
            w = [fractions[d] if c else 1.0 - fractions[d] for d, c in enumerate(corner)]
            node = self._flat[sum((cells[d] + c) * self._strides[d]
                                  for d, c in enumerate(corner))]
            weight = math.prod(w)
            for a in range(3):
                E[a] += weight * node[a]
            for k in range(m):
                slope = (1.0 if corner[k] else -1.0) / self.spacing
                others = math.prod(w[d] for d in range(m) if d != k)
                for a in range(3):
                    dE[a][k] += slope * others * node[a]
        return E, dE


# Batches are evaluated this many configurations at a time, so that the
# temporaries stay in cache.
CHUNK = 512


@single_threaded_blas
def body_velocities(body_frame, r, r_dot, xi=None, input_frame='base', points=POINTS):
    """
    Return the body velocity of every link frame and of beta, for a batch.

    The vectorised path (one configuration: :meth:`BodyFrame.update`).  Every
    frame on link i has the spatial velocity xi_b + V_i in base coordinates,
    V_i the cumulative sum of the joint screws between the base and link i,
    so its body velocity is Ad_p^-1 (xi_b + V_i).

    :param body_frame: the :class:`BodyFrame` (it knows its chain)
    :param r: joint values ``(..., n)``
    :param r_dot: joint rates ``(..., n)``
    :param xi: mobile: input body velocity ``(..., 3)``; ignored for a fixed chain
    :param input_frame: ``'base'`` (xi is xi_b of g_b) or ``'body'`` (xi is xi_beta)
    :param points: which of ``'proximal'``, ``'medial'``, ``'distal'`` to compute
    :return: (:class:`LinkFrames` of ``(..., N, 3)`` body velocities, None for a
        point not asked for; xi_beta ``(..., 3)``)
    """
    chain = body_frame.chain
    if input_frame not in ('base', 'body'):
        raise ChainError(f"input_frame = {input_frame!r}: must be 'base' or 'body'")
    r, r_dot = np.asarray(r, dtype=float), np.asarray(r_dot, dtype=float)
    xi = np.zeros(3) if xi is None or not chain.mobile else np.asarray(xi, dtype=float)
    batch = np.broadcast_shapes(r.shape[:-1], r_dot.shape[:-1], xi.shape[:-1])
    M = math.prod(batch)
    r = np.broadcast_to(r, batch + r.shape[-1:]).reshape(M, -1)
    r_dot = np.broadcast_to(r_dot, batch + r_dot.shape[-1:]).reshape(M, -1)
    xi = np.broadcast_to(xi, batch + (3,)).reshape(M, 3)
    links = [np.empty((M, chain.N, 3)) if point in points else None for point in POINTS]
    beta = np.empty((M, 3))
    for k in range(0, M, CHUNK):
        part = slice(k, k + CHUNK)
        _body_velocities(body_frame, r[part], r_dot[part], xi[part], input_frame,
                         [None if x is None else x[part] for x in links], beta[part])
    return (LinkFrames(*(None if x is None else x.reshape(batch + (chain.N, 3))
                         for x in links)), beta.reshape(batch + (3,)))


class _Frames:
    """The f, g, h positions (..., N) of :meth:`Kernels.planar`, computed from i g when asked."""

    def __init__(self, chain, u, ig):
        self._chain, self._u, self._ig, self._frames = chain, u, ig, [None] * 3

    def medial_mean(self, w):
        """Return the weighted mean g @ w (...)."""
        return -1j * (self._ig @ w)

    def __getitem__(self, k):
        if self._frames[k] is None:
            g = self._frames[1] = -1j * self._ig if self._frames[1] is None else self._frames[1]
            if k != 1:
                self._frames[k] = g + (k - 1) * (self._chain.kernels.half * self._u)
        return self._frames[k]


def _body_velocities(body_frame, r, r_dot, xi, input_frame, links, beta_out):
    """Fill links (f, g, h outputs (C, N, 3) or None) and beta_out (C, 3) for one chunk."""
    chain = body_frame.chain
    theta = chain.kernels.half_angles(r)
    u = heading_of_half(np.tan(theta))
    theta *= 2.0
    ig, screws = chain.kernels.i_medial(u, r)                        # i g, screws per unit rate
    # The sums of screws times rates over the joints between the base and each link.
    V_v = chain.kernels.joint_sum(screws * r_dot)
    V_w = chain.kernels.angular_rates(r_dot)
    if chain.mobile and input_frame == 'base':
        # xi_b is known: every spatial velocity gains it (beta's is affine in them), so
        # beta and the medial points are computed once with it.
        xi_v, xi_w = xi[:, 0] + 1j * xi[:, 1], xi[:, 2:3]
        V_v += xi_v[:, None]
        V_w += xi_w
    P = V_w * ig                                               # i omega g
    P += V_v                                                   # the medial points' velocities
    beta = body_frame._beta(theta, u, _Frames(chain, u, ig), V_v, V_w, r, P, r_dot)
    z, angle, v_v, v_w = beta
    if chain.mobile and input_frame == 'body':
        xi_v, xi_w = base_from_beta(beta, xi[:, 0] + 1j * xi[:, 1], xi[:, 2])
        P += ig * xi_w[:, None]
        P += xi_v[:, None]
        V_w = V_w + xi_w[:, None]                              # not in place: beta may be a view
        v_v, v_w = v_v + xi_v, v_w + xi_w
    # Ad_g^-1: rotate into the medial frame; f and h differ by -+ omega l / 2 along y.
    P *= np.conj(u)
    turn = chain.kernels.proximal_turn
    if links[0] is not None and turn is not None:
        # f_i = g_i (-l_i / 2, 0, 0) (0, 0, -phi_i): turned by +phi_i.
        v_f = (P - 1j * chain.kernels.half * V_w) * np.conj(turn)
        links[0][..., 0], links[0][..., 1], links[0][..., 2] = v_f.real, v_f.imag, V_w
        links = [None] + list(links[1:])
    for k, out in enumerate(links):
        if out is not None:
            out[..., 0] = P.real
            if k == 1:
                out[..., 1] = P.imag
            else:
                np.multiply(V_w, (k - 1) * chain.kernels.half, out=out[..., 1])
                out[..., 1] += P.imag
            out[..., 2] = V_w
    e = heading_of_half(np.tan(0.5 * angle))
    v = np.conj(e) * (v_v + 1j * v_w * z)
    beta_out[..., 0], beta_out[..., 1], beta_out[..., 2] = v.real, v.imag, v_w

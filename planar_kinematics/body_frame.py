"""
Generalized body frames beta(r) and their body velocity (Hatton & Choset, ch. 2).

beta(r) is a pose relative to the base link's medial frame g_b (mobile chain) or
to the fixed frame (fixed chain).  Its body velocity is the notes' eq. (2.63),

    xi_beta = Ad_beta^-1 (xi_b + T_beta R_{beta^-1} (d beta / d r) r_dot),

where ``v_beta = T_beta R_{beta^-1} (d beta / d r) r_dot`` is the shape-induced
spatial velocity of beta in base coordinates, and its inverse is
xi_b = Ad_beta xi_beta - v_beta.  For a fixed chain xi_b = 0.

Kinds:

- ``link``: a link's proximal, medial or distal frame;
- ``centered``: odd N, the middle link's medial frame; even N, the middle
  joint's frame h_k rotated by alpha_k / 2 (revolute) or shifted by delta_k / 2
  along x (prismatic);
- ``com_mean``: the mass-weighted mean of the medial positions with the
  mass-weighted mean of the (unwrapped, cumulative) link orientations.

Every kind may carry a constant offset composed on the right: beta' = beta o.
A constant right offset leaves v_beta unchanged, so only Ad_beta' changes.
"""

import numpy as np

from planar_kinematics import se2
from planar_kinematics.chain import _finite_array, LinkFrames, POINTS

LINK = 'link'
CENTERED = 'centered'
COM_MEAN = 'com_mean'
KINDS = (LINK, CENTERED, COM_MEAN)


class BodyFrame:
    """A choice of body frame beta(r) for one chain; build with :meth:`from_description`."""

    def __init__(self, chain, kind, link, point, offset):
        self.chain = chain
        self.kind = kind
        self.link = link
        self.point = point
        self.offset = offset
        self.has_offset = bool(np.any(offset != 0.0))
        self.weights = chain.link_masses / chain.link_masses.sum()
        N = chain.N
        # The middle joint for an even chain: the one joining links N/2 and N/2 + 1.
        self.middle_link = N // 2 - 1 if N % 2 == 0 else (N - 1) // 2
        self.middle_joint = None
        if kind == CENTERED and N % 2 == 0:
            self.middle_joint = int(np.flatnonzero(chain.joint_link == N // 2)[0])

    @classmethod
    def from_description(cls, chain, kind='com_mean', link='', point='medial',
                         offset=(0.0, 0.0, 0.0)):
        """
        Validate a body-frame description against a chain and build it.

        :param chain: the :class:`~planar_kinematics.chain.Chain`
        :param kind: ``'link'``, ``'centered'`` or ``'com_mean'``
        :param link: for ``'link'``: a link name (or 0-based index)
        :param point: for ``'link'``: ``'proximal'``, ``'medial'`` or ``'distal'``
        :param offset: constant pose (x, y, theta) composed on the right
        :raises ValueError: naming the offending field and value
        """
        if kind not in KINDS:
            raise ValueError(f"body_frame.type = {kind!r}: must be 'link', 'centered' or "
                             "'com_mean'")
        if point not in POINTS:
            raise ValueError(f"body_frame.point = {point!r}: must be 'proximal', 'medial' or "
                             "'distal'")
        index = None
        if kind == LINK:
            if isinstance(link, (int, np.integer)) and 0 <= link < chain.N:
                index = int(link)
            elif link in chain.link_names:
                index = chain.link_names.index(link)
            elif link == '':
                raise ValueError("body_frame.link is empty: body_frame.type 'link' needs a "
                                 'link name from chain.link_names')
            else:
                raise ValueError(f'body_frame.link = {link!r} is not in chain.link_names '
                                 f'{list(chain.link_names)}')
        offset = _finite_array('body_frame.offset', offset, 3)
        return cls(chain, kind, index, point, offset)

    # -- the body frame and its shape-induced spatial velocity --------------

    def _pose_and_spatial(self, frames, V, r):
        """
        Return (beta without offset, v_beta) from link frames and spatial velocities.

        ``V`` is per-link spatial velocities ``(..., N, 3)`` or spatial
        Jacobians moved to ``(..., n, N, 3)`` with frames broadcast to match;
        v_beta is linear in V, so the same code serves both.
        """
        if self.kind == LINK:
            i = self.link
            return frames._asdict()['fgh'[POINTS.index(self.point)]][..., i, :], V[..., i, :]
        if self.kind == CENTERED:
            if self.middle_joint is None:
                return frames.g[..., self.middle_link, :], V[..., self.middle_link, :]
            k, j = self.middle_link, self.middle_joint
            half = np.zeros(np.shape(r)[:-1] + (3,))
            half[..., 2 if self.chain.revolute[j] else 0] = 0.5 * np.asarray(r)[..., j]
            beta = se2.compose(frames.h[..., k, :], half)
            # beta turns (or slides) at half the joint rate about the same screw.
            return beta, 0.5 * (V[..., k, :] + V[..., k + 1, :])
        g = frames.g
        w = self.weights
        beta = np.stack([g[..., 0] @ w, g[..., 1] @ w, g[..., 2] @ w], axis=-1)
        # Transport each link's spatial velocity to beta's origin, then average:
        # T_beta R_{beta^-1} T_e R_{g_i} V_i = V_i + omega_i (d_y, -d_x, 0), d = beta - g_i.
        dx = beta[..., None, 0] - g[..., 0]
        dy = beta[..., None, 1] - g[..., 1]
        v = np.stack([((V[..., 0] + V[..., 2] * dy) @ w), ((V[..., 1] - V[..., 2] * dx) @ w),
                      V[..., 2] @ w], axis=-1)
        return beta, v

    def _with_offset(self, beta):
        return se2.compose(beta, self.offset) if self.has_offset else beta

    def beta(self, r, frames=None):
        """
        Return the body frame's pose at joint values r, offset included.

        :param r: joint values ``(..., n)``
        :return: poses ``(..., 3)``
        """
        r = np.asarray(r, dtype=float)
        frames = self.chain.forward_kinematics(r) if frames is None else frames
        zero_V = np.zeros(frames.g.shape)
        return self._with_offset(self._pose_and_spatial(frames, zero_V, r)[0])

    def spatial_jacobian(self, r):
        """Return (beta, T_beta R_{beta^-1} d beta / d r), the latter ``(..., 3, n)``."""
        r = np.asarray(r, dtype=float)
        frames = self.chain.forward_kinematics(r)
        S = np.moveaxis(self.chain.spatial_jacobians(r, frames), -1, -3)   # (..., n, N, 3)
        frames_b = LinkFrames(*(p[..., None, :, :] for p in frames))
        beta, v = self._pose_and_spatial(frames_b, S, r[..., None, :])
        return self._with_offset(beta[..., 0, :]), np.swapaxes(v, -1, -2)

    def d_beta_d_r(self, r):
        """
        Return d beta / d r, the derivative of beta's (x, y, theta) coordinates.

        :param r: joint values ``(..., n)``
        :return: ``(..., 3, n)``
        """
        beta, S = self.spatial_jacobian(r)
        return se2.T_eR_g(beta) @ S

    def jacobian(self, r):
        """
        Return J_beta with xi_beta = J_beta [xi_b; r_dot] (mobile) or J_beta r_dot (fixed).

        :param r: joint values ``(..., n)``
        :return: ``(..., 3, 3 + n)`` or ``(..., 3, n)``
        """
        beta, S = self.spatial_jacobian(r)
        Ad_inv = se2.Ad_inv(beta)
        J_shape = Ad_inv @ S
        if not self.chain.mobile:
            return J_shape
        return np.concatenate([Ad_inv, J_shape], axis=-1)

    def beta_and_v_beta(self, frames, V, r):
        """Return (beta with offset, v_beta) from precomputed frames and V_i."""
        beta, v = self._pose_and_spatial(frames, V, r)
        return self._with_offset(beta), v

    def xi_beta(self, r, r_dot, xi_b=None):
        """
        Return xi_beta = Ad_beta^-1 (xi_b + v_beta), the notes' eq. (2.63).

        :param r: joint values ``(..., n)``
        :param r_dot: joint rates ``(..., n)``
        :param xi_b: mobile: body velocity of g_b ``(..., 3)``
        :return: ``(..., 3)``
        """
        return body_velocities(self, r, r_dot, xi_b)[1]

    def xi_b_from_xi_beta(self, r, r_dot, xi_beta):
        """
        Return xi_b = Ad_beta xi_beta - v_beta: the base's velocity from beta's.

        :param r: joint values ``(..., n)``
        :param r_dot: joint rates ``(..., n)``
        :param xi_beta: body velocity of beta ``(..., 3)``
        :return: ``(..., 3)``
        """
        r = np.asarray(r, dtype=float)
        frames = self.chain.forward_kinematics(r)
        beta, v = self.beta_and_v_beta(frames, self.chain.spatial_velocities(frames, r_dot), r)
        return se2.Ad_apply(beta, xi_beta) - v


def body_velocities(body_frame, r, r_dot, xi=None, input_frame='base'):
    """
    Return the body velocity of every link frame and of beta: one update.

    :param body_frame: the :class:`BodyFrame` (it knows its chain)
    :param r: joint values ``(..., n)``
    :param r_dot: joint rates ``(..., n)``
    :param xi: mobile: input body velocity ``(..., 3)``; ignored for a fixed chain
    :param input_frame: ``'base'`` (xi is xi_b of g_b) or ``'body'`` (xi is xi_beta)
    :return: (:class:`LinkFrames` of ``(..., N, 3)`` body velocities, xi_beta ``(..., 3)``)
    """
    chain = body_frame.chain
    r = np.asarray(r, dtype=float)
    frames = chain.forward_kinematics(r)
    V = chain.spatial_velocities(frames, r_dot)
    beta, v_beta = body_frame.beta_and_v_beta(frames, V, r)
    if chain.mobile:
        xi = np.asarray(xi, dtype=float)
        xi_b = se2.Ad_apply(beta, xi) - v_beta if input_frame == 'body' else xi
        W = V + xi_b[..., None, :]
        v_beta = v_beta + xi_b
    else:
        W = V
    return LinkFrames(*(se2.Ad_inv_apply(p, W) for p in frames)), se2.Ad_inv_apply(beta, v_beta)

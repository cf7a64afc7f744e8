"""
Covariances of the body velocities: exact propagation through the linear maps.

At joint values r every output body velocity is linear in the input twist xi
and the joint rates r_dot,

    xi_p = M_p xi + J_p r_dot = A_p [xi; r_dot],

so for independent inputs with covariances Sigma_xi (3 x 3) and
Sigma_rdot = diag(joint-rate variances: joint_states.velocity_variance for
rates that came with the JointState, the estimator's own for rates estimated
from positions, :mod:`~planar_kinematics.core.rate_estimators`) the output
covariance is
exactly

    Sigma_p = M_p Sigma_xi M_p^T + J_p Sigma_rdot J_p^T = A_p Sigma_in A_p^T,

Sigma_in = blockdiag(Sigma_xi, Sigma_rdot).  With the input xi_b (the base
link's medial frame), A_p = [M_p J_p] is the body-velocity Jacobian of frame p
(:meth:`Chain.jacobians <planar_kinematics.core.chain.Chain.jacobians>`,
:meth:`BodyFrame.jacobian <planar_kinematics.core.body_frame.BodyFrame.jacobian>`):
every frame on link i has the spatial velocity xi_b + S_i r_dot in base
coordinates, so A_p = Ad_p^-1 [I S_i], built here from the poses of the
update's kinematic state (the tests hold it equal to the iterative assembly).
When the input is beta's velocity (``twist.input_frame`` body),
xi_b = Ad_beta xi_beta - S_beta r_dot (the notes' eq. (2.63) inverted,
S_beta = T_beta R_{beta^-1} d beta / d r), so A_p is composed with
[[Ad_beta, -S_beta], [0, I]]: M_p = J_p,xi Ad_beta, J_p = J_p,r - J_p,xi S_beta;
beta's own velocity is then the input itself (M = I, J = 0).  A fixed chain
has no input twist: A_p = J_p and Sigma_in = Sigma_rdot.

Only the uncertainty of xi and r_dot is propagated; r is taken as measured.
Twists and covariances are in the (v_x, v_y, omega) order of se2.py.
"""

from collections import namedtuple

import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.chain import LinkFrames, POINTS
from planar_kinematics.core.state import KinematicState

PLANAR = (0, 1, 5)   # the x, y, yaw rows and columns of a ROS 6 x 6 covariance

Maps = namedtuple('Maps', ['links', 'beta'])
Maps.__doc__ = (
    'The input Jacobians A = [M J] of one configuration (columns [xi; r_dot], or r_dot '
    'alone for a fixed chain): ``links`` a LinkFrames of (N, 3, 3 + n) or (N, 3, n) '
    'arrays, None for a point not asked for; ``beta`` (3, 3 + n) or (3, n).')


def linear_maps(body_frame, r, input_frame='base', points=POINTS):
    """
    Return A_p with xi_p = A_p [xi; r_dot] (fixed chain: A_p r_dot) for every frame p.

    :param body_frame: the :class:`~planar_kinematics.core.body_frame.BodyFrame` (knows its chain)
    :param r: joint values ``(n,)``, or the update's
        :class:`~planar_kinematics.core.state.KinematicState` (its poses are used:
        nothing is propagated again)
    :param input_frame: ``'base'`` (xi is xi_b of g_b) or ``'body'`` (xi is xi_beta)
    :param points: which of ``'proximal'``, ``'medial'``, ``'distal'`` to give
    :return: :class:`Maps`
    """
    if not isinstance(r, KinematicState):
        r = body_frame.state(np.asarray(r, dtype=float).tolist(), [0.0] * body_frame.chain.n)
    # Once per state: the Jacobians and the covariances of one message share them.
    state = r
    return state.derived(('linear_maps', id(body_frame), input_frame, tuple(points)),
                         lambda: _linear_maps(body_frame, state, input_frame, points))


def _linear_maps(body_frame, state, input_frame, points):
    chain, kernels = body_frame.chain, body_frame.chain.kernels
    N, n = chain.N, chain.n
    col0 = 3 if chain.mobile else 0
    # Positions x + i y and headings u = exp(i theta), as in kernels.py: the state's poses.
    _, u, *frames = state.arrays()                       # each (N,)
    S_v, S_w = kernels.screws(u, frames[0])              # each link's preceding joint
    sign = kernels.spatial_sign                          # (N, n)
    V_v = S_v[chain.joint_link] * sign                   # (N, n): S_i, linear part
    V_w = S_w[chain.joint_link] * sign                   # (N, n): S_i, angular part
    u_conj = np.conj(u)[:, None]
    beta, S_beta = body_frame.spatial_jacobian(state)    # (3,), (3, n)
    A_beta = np.zeros((3, col0 + n))
    A_beta[:, col0:] = S_beta
    if chain.mobile:
        A_beta[:, :3] = np.eye(3)
    A_beta = se2.Ad_inv(beta) @ A_beta
    T = None
    if chain.mobile and input_frame == 'body':
        # [xi_b; r_dot] = T [xi_beta; r_dot].
        T = np.eye(3 + n)
        T[:3, :3] = se2.Ad(beta)
        T[:3, 3:] = -S_beta
        A_beta = np.eye(3, 3 + n)                        # beta's velocity is the input

    def maps(P, u_conj=u_conj):
        # Ad_p^-1 of a spatial twist (a_v, a_w): v = conj(u) (a_v + i a_w P), omega = a_w.
        A = np.zeros((N, 3, col0 + n))
        if chain.mobile:
            # xi_b's columns (1, 0; 0), (i, 0; 0), (0, 0; 1).
            v = u_conj * np.stack([np.ones(N), np.full(N, 1j), 1j * P], axis=-1)
            A[:, 0, :3], A[:, 1, :3], A[:, 2, 2] = v.real, v.imag, 1.0
        v = u_conj * (V_v + 1j * V_w * P[:, None])
        A[:, 0, col0:], A[:, 1, col0:], A[:, 2, col0:] = v.real, v.imag, V_w
        return A if T is None else A @ T

    headings = [u_conj] * 3
    if kernels.proximal_turn is not None:
        # f_i is turned back from its segment by phi_i (kernels.py).
        headings[0] = np.conj(u * kernels.proximal_turn)[:, None]
    return Maps(LinkFrames(*(maps(P, heading) if point in points else None
                             for point, P, heading in zip(POINTS, frames, headings))), A_beta)


def input_covariance(sigma_xi, variance, mobile=True):
    """
    Return Sigma_in = blockdiag(Sigma_xi, diag(variance)), or diag(variance) when fixed.

    :param sigma_xi: the input twist's covariance ``(3, 3)``
    :param variance: the joint-rate variances ``(n,)``
    """
    variance = np.asarray(variance, dtype=float)
    if not mobile:
        return np.diag(variance)
    n = variance.size
    sigma = np.zeros((3 + n, 3 + n))
    sigma[:3, :3] = sigma_xi
    sigma[3:, 3:] = np.diag(variance)
    return sigma


def propagate(A, sigma_in):
    """
    Return A Sigma_in A^T.

    :param A: input Jacobians ``(..., 3, k)``
    :param sigma_in: the inputs' covariance ``(k, k)``
    :return: ``(..., 3, 3)``
    """
    return A @ sigma_in @ np.swapaxes(A, -1, -2)


def covariances(body_frame, r, sigma_xi, variance, input_frame='base', points=POINTS,
                sigma_in=None):
    """
    Return the covariance of every frame's body velocity and of beta's.

    :param body_frame: the :class:`~planar_kinematics.core.body_frame.BodyFrame`
    :param r: joint values ``(n,)``, or a :class:`~planar_kinematics.core.state.KinematicState`
    :param sigma_xi: the input twist's covariance ``(3, 3)`` (ignored for a fixed chain)
    :param variance: the joint-rate variances ``(n,)``
    :param input_frame: ``'base'`` or ``'body'``
    :param points: which link frames to give
    :param sigma_in: the inputs' joint covariance ``(3 + n, 3 + n)`` instead of
        blockdiag(sigma_xi, diag(variance)), for inputs that are not independent (a
        measured connection's xi_b = -A r_dot + noise)
    :return: (LinkFrames of ``(N, 3, 3)`` or None, beta's ``(3, 3)``)
    """
    maps = linear_maps(body_frame, r, input_frame, points)
    if sigma_in is None:
        sigma_in = input_covariance(sigma_xi, variance, body_frame.chain.mobile)
    links = LinkFrames(*(None if A is None else propagate(A, sigma_in) for A in maps.links))
    return links, propagate(maps.beta, sigma_in)


def planar_block(covariance):
    """
    Return the planar 3 x 3 block (x, y, yaw) of a row-major 6 x 6 twist covariance.

    ROS orders a twist covariance (x, y, z, rot x, rot y, rot z): the planar
    components are indices 0, 1 and 5.

    :param covariance: 36 numbers
    :return: ``(3, 3)``
    """
    full = np.asarray(covariance, dtype=float).reshape(6, 6)
    return full[np.ix_(PLANAR, PLANAR)]

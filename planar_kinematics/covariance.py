"""
Covariances of the body velocities: exact propagation through the linear maps.

At joint values r every output body velocity is linear in the input twist xi
and the joint rates r_dot,

    xi_p = M_p xi + J_p r_dot,

so for independent inputs with covariances Sigma_xi (3 x 3) and
Sigma_rdot = diag(joint_states.velocity_variance) the output covariance is
exactly

    Sigma_p = M_p Sigma_xi M_p^T + J_p Sigma_rdot J_p^T.

The maps come from the body-velocity Jacobians [M_p J_p] of
:meth:`Chain.jacobians <planar_kinematics.chain.Chain.jacobians>` (link frames)
and :meth:`BodyFrame.jacobian <planar_kinematics.body_frame.BodyFrame.jacobian>`
(beta), whose columns are [xi_b; r_dot].  When the input is beta's velocity
(``twist.input_frame`` body), xi_b = Ad_beta xi_beta - S_beta r_dot (the notes'
eq. (2.63) inverted, S_beta = T_beta R_{beta^-1} d beta / d r), so
M_p = J_p,xi Ad_beta and J_p = J_p,r - J_p,xi S_beta; beta's own velocity is
then the input itself (M = I, J = 0).  A fixed chain has no input twist: M = 0.

Only the uncertainty of xi and r_dot is propagated; r is taken as measured.
Twists and covariances are in the (v_x, v_y, omega) order of se2.py.
"""

from collections import namedtuple

import numpy as np
from planar_kinematics import se2
from planar_kinematics.chain import LinkFrames, POINTS

PLANAR = (0, 1, 5)   # the x, y, yaw rows and columns of a ROS 6 x 6 covariance

Maps = namedtuple('Maps', ['links', 'beta'])
Maps.__doc__ = ('The linear maps of one configuration: ``links`` a LinkFrames of (M, J) pairs, '
                'M (N, 3, 3) and J (N, 3, n), None for a point not asked for; ``beta`` the '
                '(M (3, 3), J (3, n)) of beta.')


def linear_maps(body_frame, r, input_frame='base', points=POINTS):
    """
    Return the maps (M, J) with xi_p = M xi + J r_dot for every frame p.

    :param body_frame: the :class:`~planar_kinematics.body_frame.BodyFrame` (it knows its chain)
    :param r: joint values ``(n,)``
    :param input_frame: ``'base'`` (xi is xi_b of g_b) or ``'body'`` (xi is xi_beta)
    :param points: which of ``'proximal'``, ``'medial'``, ``'distal'`` to give
    :return: :class:`Maps`
    """
    chain = body_frame.chain
    r = np.asarray(r, dtype=float)
    J_links = chain.jacobians(r)                 # each (N, 3, 3 + n) or (N, 3, n)
    J_beta = body_frame.jacobian(r)              # (3, 3 + n) or (3, n)
    if not chain.mobile:
        zero = np.zeros((3, 3))
        return Maps(LinkFrames(*((np.broadcast_to(zero, (chain.N, 3, 3)), J)
                                 if point in points else None
                                 for point, J in zip(POINTS, J_links))), (zero, J_beta))
    if input_frame == 'body':
        beta, S_beta = body_frame.spatial_jacobian(r)
        Ad_beta = se2.Ad(beta)

        def maps(J):
            J_xi, J_r = J[..., :3], J[..., 3:]
            return J_xi @ Ad_beta, J_r - J_xi @ S_beta
        beta_maps = (np.eye(3), np.zeros((3, chain.n)))
    else:
        def maps(J):
            return J[..., :3], J[..., 3:]
        beta_maps = maps(J_beta)
    return Maps(LinkFrames(*(maps(J) if point in points else None
                             for point, J in zip(POINTS, J_links))), beta_maps)


def propagate(M, J, sigma_xi, variance):
    """
    Return M Sigma_xi M^T + J diag(variance) J^T.

    :param M: ``(..., 3, 3)``
    :param J: ``(..., 3, n)``
    :param sigma_xi: the input twist's covariance ``(3, 3)``
    :param variance: the joint-rate variances ``(n,)``
    :return: ``(..., 3, 3)``
    """
    M, J = np.asarray(M), np.asarray(J)
    variance = np.asarray(variance, dtype=float)
    return M @ sigma_xi @ np.swapaxes(M, -1, -2) + (J * variance) @ np.swapaxes(J, -1, -2)


def covariances(body_frame, r, sigma_xi, variance, input_frame='base', points=POINTS):
    """
    Return the covariance of every frame's body velocity and of beta's.

    :param body_frame: the :class:`~planar_kinematics.body_frame.BodyFrame`
    :param r: joint values ``(n,)``
    :param sigma_xi: the input twist's covariance ``(3, 3)`` (ignored for a fixed chain)
    :param variance: the joint-rate variances ``(n,)``
    :param input_frame: ``'base'`` or ``'body'``
    :param points: which link frames to give
    :return: (LinkFrames of ``(N, 3, 3)`` or None, beta's ``(3, 3)``)
    """
    sigma_xi = np.asarray(sigma_xi, dtype=float)
    maps = linear_maps(body_frame, r, input_frame, points)
    links = LinkFrames(*(None if m is None else propagate(*m, sigma_xi, variance)
                         for m in maps.links))
    return links, propagate(*maps.beta, sigma_xi, variance)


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

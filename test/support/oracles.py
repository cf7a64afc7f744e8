"""
Expected values by routes independent of the code under test, and the checks using them.

- :func:`expected_core`: the twist every output topic should carry, from
  :func:`planar_kinematics.core.body_frame.body_velocities` (the node tests
  check the node against the core; the core has its own independent tests);
- :func:`expected_fd`: the same, independently, by central finite differences
  of the core's forward kinematics and body-frame pose, with the base moving
  along exp(t xi_b) (plain 3x3 matrices, not the core's SE(2) code);
- :func:`check_outputs`: asserts output TwistStampeds against both;
- :func:`world_poses`, :func:`fd_representations`, :func:`fd_jacobians`:
  world poses of every frame, and the spatial / world-aligned twists and the
  body-velocity Jacobians by central differences of them
  (:mod:`support.reference_kinematics` matrices).
"""

import math

import numpy as np
from planar_kinematics.core.body_frame import body_velocities
from support import reference_kinematics as ref

CORE_TOLERANCE = 1e-9
FD_TOLERANCE = 1e-6
FD_EPS = 1e-5
POINTS = ('proximal', 'medial', 'distal')   # the columns f, g, h of the chain's frames


def expected_core(m, r, r_dot, xi=None):
    """Return topic -> (v_x, v_y, omega) computed by the core's body_velocities."""
    r = np.asarray(r, dtype=float)
    r_dot = np.asarray(r_dot, dtype=float)
    xi = None if xi is None or not m.mobile else np.asarray(xi, dtype=float)
    links, beta = body_velocities(m.body_frame, r, r_dot, xi, m.input_frame)
    out = {}
    for topic, _, point, i in m.link_frames():
        out[topic] = np.asarray(getattr(links, 'fgh'[POINTS.index(point)]))[i]
    out['body_frame/twist'] = np.asarray(beta)
    return out


def _mat(p):
    c, s = math.cos(p[2]), math.sin(p[2])
    return np.array([[c, -s, p[0]], [s, c, p[1]], [0.0, 0.0, 1.0]])


def _inv(M):
    R, t = M[:2, :2], M[:2, 2]
    out = np.eye(3)
    out[:2, :2] = R.T
    out[:2, 2] = -R.T @ t
    return out


def _v_matrix(theta):
    if abs(theta) < 1e-6:
        a, b = 1.0 - theta * theta / 6.0, theta / 2.0
    else:
        a, b = math.sin(theta) / theta, (1.0 - math.cos(theta)) / theta
    return np.array([[a, -b], [b, a]])


def _exp(xi):
    out = np.eye(3)
    c, s = math.cos(xi[2]), math.sin(xi[2])
    out[:2, :2] = [[c, -s], [s, c]]
    out[:2, 2] = _v_matrix(xi[2]) @ np.asarray(xi[:2], dtype=float)
    return out


def _log(M):
    theta = math.atan2(M[1, 0], M[0, 0])
    v = np.linalg.solve(_v_matrix(theta), M[:2, 2])
    return np.array([v[0], v[1], theta])


def _fd_poses(m, r, r_dot, xi_b, t):
    """Return key -> world matrix of every frame at time t."""
    rt = np.asarray(r, dtype=float) + t * np.asarray(r_dot, dtype=float)
    fk = m.chain.forward_kinematics(rt)
    if m.mobile:
        # An arbitrary world placement of the base: it must cancel.
        base = _mat([0.4, -1.1, 0.8]) @ _exp(t * np.asarray(xi_b, dtype=float))
    else:
        base = np.eye(3)
    poses = {}
    for point in POINTS:
        frames = np.asarray(getattr(fk, 'fgh'[POINTS.index(point)]))
        for i in range(len(m.link_names)):
            poses[(point, i)] = base @ _mat(frames[i])
    poses['beta'] = base @ _mat(np.asarray(m.body_frame.beta(rt)))
    return poses


def _fd_body_velocities(m, r, r_dot, xi_b, eps=FD_EPS):
    plus = _fd_poses(m, r, r_dot, xi_b, eps)
    minus = _fd_poses(m, r, r_dot, xi_b, -eps)
    return {k: _log(_inv(minus[k]) @ plus[k]) / (2.0 * eps) for k in plus}


def fd_base_from_beta(m, r, r_dot, xi_beta):
    """
    Return xi_b for which beta's finite-difference body velocity is xi_beta.

    beta's body velocity is affine in xi_b; its offset and columns are found by
    finite differences and the 3x3 system solved.
    """
    c = _fd_body_velocities(m, r, r_dot, np.zeros(3))['beta']
    A = np.stack([_fd_body_velocities(m, r, r_dot, e)['beta'] - c for e in np.eye(3)], axis=1)
    return np.linalg.solve(A, np.asarray(xi_beta, dtype=float) - c)


def expected_fd(m, r, r_dot, xi=None):
    """
    Return topic -> (v_x, v_y, omega) by finite differences of the forward kinematics.

    The body velocity of frame p is log(p(-eps)^-1 p(eps)) / (2 eps), with
    p(t) = exp(t xi_b) FK(r + t r_dot) (mobile) or FK(r + t r_dot) (fixed).
    With twist.input_frame = body, xi is beta's velocity and xi_b is solved for.
    """
    xi_b = np.zeros(3)
    if m.mobile:
        xi = np.zeros(3) if xi is None else np.asarray(xi, dtype=float)
        xi_b = fd_base_from_beta(m, r, r_dot, xi) if m.input_frame == 'body' else xi
    v = _fd_body_velocities(m, r, r_dot, xi_b)
    out = {topic: v[(point, i)] for topic, _, point, i in m.link_frames()}
    out['body_frame/twist'] = v['beta']
    return out


def twist_of(msg):
    """Return (v_x, v_y, omega) of a TwistStamped."""
    return np.array([msg.twist.linear.x, msg.twist.linear.y, msg.twist.angular.z])


def check_outputs(m, outputs, r, r_dot, xi=None, stamp=None):
    """
    Assert that outputs (topic -> TwistStamped) match the core and finite differences.

    Also checks frame ids, the stamp (when given), zero unused components and
    finiteness, and that there is an output on every expected topic.
    """
    core = expected_core(m, r, r_dot, xi)
    fd = expected_fd(m, r, r_dot, xi)
    ids = m.frame_ids()
    assert set(outputs) == set(core), f'outputs on {sorted(outputs)}, expected {sorted(core)}'
    for topic, msg in outputs.items():
        got = twist_of(msg)
        assert msg.header.frame_id == ids[topic], topic
        if stamp is not None:
            assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == \
                (stamp.sec, stamp.nanosec), topic
        assert np.all(np.isfinite(got)), (topic, got)
        assert (msg.twist.linear.z, msg.twist.angular.x, msg.twist.angular.y) == (0, 0, 0)
        np.testing.assert_allclose(got, core[topic], rtol=0, atol=CORE_TOLERANCE,
                                   err_msg=f'{topic} vs the core')
        np.testing.assert_allclose(got, fd[topic], rtol=FD_TOLERANCE, atol=FD_TOLERANCE,
                                   err_msg=f'{topic} vs finite differences')


# -- world outputs and Jacobians ------------------------------------------------

def body_frame_of(config):
    """Return the body frame of a Config (its body_frame section's) or of a support Model."""
    return getattr(config.body_frame, 'frame', config.body_frame)


def world_poses(config, G, r, r_dot, xi_b, s):
    """
    Return matrices of every (point, link) and of beta in the world at time s.

    The base moves as W_b(s) = G beta(r)^-1 exp(s xi_b) (so that beta(0) = G),
    the shape as r + s r_dot; FK from the chain, placed by the odometry pose G.
    ``config`` is anything with ``.chain`` and ``.body_frame`` (a Config, or
    support.model.Model in the node tests).
    """
    chain, bf = config.chain, body_frame_of(config)
    r_s = np.asarray(r) + s * np.asarray(r_dot)
    W_b = ref.mat(G) @ ref.inv(ref.mat(bf.beta(r))) @ ref.expm(ref.hat(s * np.asarray(xi_b)))
    frames = chain.forward_kinematics(r_s)
    out = {(point, i): W_b @ ref.mat(getattr(frames, 'fgh'[k])[i])
           for k, point in enumerate(POINTS) for i in range(chain.N)}
    out['beta'] = W_b @ ref.mat(bf.beta(r_s))
    return out


def fd_representations(config, G, r, r_dot, xi_b):
    """Return key -> (spatial, world_aligned) by central differences of world poses."""
    P0 = world_poses(config, G, r, r_dot, xi_b, 0.0)
    plus = world_poses(config, G, r, r_dot, xi_b, FD_EPS)
    minus = world_poses(config, G, r, r_dot, xi_b, -FD_EPS)
    out = {}
    for key in P0:
        spatial = (ref.vee(ref.log_near_identity(plus[key] @ ref.inv(P0[key])))
                   - ref.vee(ref.log_near_identity(minus[key] @ ref.inv(P0[key])))) / (2 * FD_EPS)
        diff = ref.xyt(plus[key]) - ref.xyt(minus[key])
        diff[2] = math.remainder(diff[2], 2.0 * math.pi)
        out[key] = (spatial, diff / (2 * FD_EPS))
    return out


def fd_jacobians(config, r):
    """Return key -> body-velocity Jacobian by central differences of FK, column by column."""
    chain = config.chain
    columns = []
    for c in range(chain.n_columns):
        unit = np.eye(chain.n_columns)[c]
        xi_b, r_dot = (unit[:3], unit[3:]) if chain.mobile else (np.zeros(3), unit)
        plus = world_poses(config, np.zeros(3), r, r_dot, xi_b, FD_EPS)
        minus = world_poses(config, np.zeros(3), r, r_dot, xi_b, -FD_EPS)
        columns.append({k: ref.vee(ref.log_near_identity(ref.inv(minus[k]) @ plus[k]))
                        / (2 * FD_EPS) for k in plus})
    return {k: np.stack([col[k] for col in columns], axis=-1) for k in columns[0]}


# -- the connection in a body frame ----------------------------------------------

def fd_connection_in_body_frame(body_frame, r, A, eps=1e-3):
    """
    Return A_beta (xi_beta = -A_beta r_dot) by finite differences of beta's world pose.

    Column k: the base moves along exp(t xi_b) with xi_b = -A e_k (the local
    connection in g_b) while the shape moves along r + t e_k; beta's body
    velocity -A_beta e_k is log(W(-h)^-1 W(h)) / (2 h) with W(t) = exp(t xi_b)
    beta(r + t e_k), Richardson-extrapolated over h = eps, eps / 2 (error
    O(eps^4), ~1e-12 here).  Nothing of the core but ``body_frame.beta``.

    :param A: the local connection in g_b at r ``(3, n)``
    :return: ``(3, n)``
    """
    r = np.asarray(r, dtype=float)
    A = np.asarray(A, dtype=float)

    def velocity(k, h):
        e_k = np.eye(r.size)[k]
        W_plus = ref.expm(ref.hat(-h * A @ e_k)) @ ref.mat(body_frame.beta(r + h * e_k))
        W_minus = ref.expm(ref.hat(h * A @ e_k)) @ ref.mat(body_frame.beta(r - h * e_k))
        return ref.vee(ref.log_near_identity(ref.inv(W_minus) @ W_plus, terms=12)) / (2 * h)

    columns = [(4.0 * velocity(k, eps / 2) - velocity(k, eps)) / 3.0 for k in range(r.size)]
    return -np.stack(columns, axis=-1)

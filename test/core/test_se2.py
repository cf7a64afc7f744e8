"""
SE(2) tested by the identities that define it, against plain-matrix references.

Every expected value is computed from homogeneous matrices in the test (numpy
inverse, products, a scaling-and-squaring matrix exponential), never from
planar_kinematics.core.se2 itself.  Samples are random (seeded) plus near-singular
ones: theta = 0 exactly, ~1e-7, at the Taylor switch 1e-4, and near +-pi.
"""

import numpy as np
from planar_kinematics.core import se2
import pytest

from support import reference_kinematics as ref

TOL = 1e-12

# Angles where closed forms need care: 0, tiny, both sides of the core's 1e-4
# series switch, and near +-pi (wrapping in log and from_matrix).
SPECIAL_ANGLES = [0.0, 1e-7, -1e-7, 1e-12, 1e-4 * (1 - 1e-9), 1e-4 * (1 + 1e-9), -1e-4,
                  np.pi - 1e-7, -np.pi + 1e-7, np.pi - 1e-12, 2.0, -2.5]


def _samples(seed, count=40, scale=3.0):
    rng = np.random.default_rng(seed)
    random = np.column_stack([rng.uniform(-scale, scale, (count, 2)),
                              rng.uniform(-np.pi, np.pi, count)])
    special = np.column_stack([rng.uniform(-scale, scale, (len(SPECIAL_ANGLES), 2)),
                               SPECIAL_ANGLES])
    return np.concatenate([random, special])


POSES = _samples(1)
POSES_2 = _samples(2)
TWISTS = _samples(3)
TWISTS_2 = _samples(4)


def _wrap(theta):
    return np.angle(np.exp(1j * np.asarray(theta)))


def _same_angle(a, b, tol=TOL):
    return np.all(np.abs(_wrap(np.asarray(a) - np.asarray(b))) < tol)


def _xyt_rate(fn, t_eps=1e-6):
    """Return d/dt (x, y, theta) of matrices fn(t) at t = 0, angle differenced modulo 2 pi."""
    plus, minus = ref.xyt(fn(t_eps)), ref.xyt(fn(-t_eps))
    diff = plus - minus
    diff[..., 2] = _wrap(diff[..., 2])
    return diff / (2.0 * t_eps)


# -- matrices, composition, inverse ---------------------------------------------


def test_matrix_matches_reference_and_is_rigid():
    G = se2.matrix(POSES)
    np.testing.assert_allclose(G, ref.mat(POSES), atol=TOL)
    R = G[..., :2, :2]
    np.testing.assert_allclose(R @ np.swapaxes(R, -1, -2), np.broadcast_to(np.eye(2), R.shape),
                               atol=TOL)
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=TOL)
    # The x axis of g points along theta, and the origin of g sits at (x, y).
    np.testing.assert_allclose(G[..., :2, 0], np.column_stack([np.cos(POSES[:, 2]),
                                                               np.sin(POSES[:, 2])]), atol=TOL)
    np.testing.assert_allclose(G[..., :2, 2], POSES[:, :2], atol=TOL)


def test_from_matrix_round_trip():
    back = se2.from_matrix(ref.mat(POSES))
    np.testing.assert_allclose(back[:, :2], POSES[:, :2], atol=TOL)
    assert _same_angle(back[:, 2], POSES[:, 2])
    assert np.all(back[:, 2] > -np.pi) and np.all(back[:, 2] <= np.pi)
    np.testing.assert_allclose(se2.matrix(se2.from_matrix(ref.mat(POSES))), ref.mat(POSES),
                               atol=TOL)
    # Unwrapped angles come back wrapped: 3 pi / 2 is -pi / 2.
    np.testing.assert_allclose(se2.from_matrix(ref.mat([1.0, 2.0, 1.5 * np.pi])),
                               [1.0, 2.0, -0.5 * np.pi], atol=TOL)


def test_compose_is_the_matrix_product():
    np.testing.assert_allclose(se2.matrix(se2.compose(POSES, POSES_2)),
                               ref.mat(POSES) @ ref.mat(POSES_2), atol=1e-11)
    # Hand-checked: (1, 0, pi/2) (2, 0, 0) = (1, 2, pi/2).
    np.testing.assert_allclose(se2.compose([1.0, 0.0, np.pi / 2], [2.0, 0.0, 0.0]),
                               [1.0, 2.0, np.pi / 2], atol=TOL)


def test_compose_does_not_wrap_angles():
    np.testing.assert_allclose(se2.compose([0.0, 0.0, 3.0], [0.0, 0.0, 3.0])[2], 6.0)
    np.testing.assert_allclose(se2.compose([0.0, 0.0, -3.0], [0.0, 0.0, -3.0])[2], -6.0)


def test_inverse_and_relative_are_matrix_inverses():
    np.testing.assert_allclose(se2.matrix(se2.inverse(POSES)), np.linalg.inv(ref.mat(POSES)),
                               atol=1e-11)
    # relative(a, b) = b^-1 a (the notes' a_{,b}).
    np.testing.assert_allclose(se2.matrix(se2.relative(POSES, POSES_2)),
                               np.linalg.inv(ref.mat(POSES_2)) @ ref.mat(POSES), atol=1e-11)
    np.testing.assert_allclose(se2.compose(POSES, se2.inverse(POSES)),
                               np.zeros_like(POSES), atol=1e-12)


# -- Lie algebra ----------------------------------------------------------------------


def test_hat_vee():
    np.testing.assert_allclose(se2.hat(TWISTS), ref.hat(TWISTS), atol=0.0)
    np.testing.assert_allclose(se2.vee(se2.hat(TWISTS)), TWISTS, atol=0.0)
    X = ref.hat(TWISTS_2)
    np.testing.assert_allclose(se2.hat(se2.vee(X)), X, atol=0.0)
    # hat(xi) applied to a point p is the velocity v + omega z x p.
    p = np.array([0.3, -1.7, 1.0])
    w = TWISTS[:, 2]
    expected = np.column_stack([TWISTS[:, 0] - w * p[1], TWISTS[:, 1] + w * p[0],
                                np.zeros_like(w)])
    np.testing.assert_allclose(se2.hat(TWISTS) @ p, expected, atol=TOL)


def test_exp_matches_matrix_exponential():
    np.testing.assert_allclose(se2.matrix(se2.exp(TWISTS)), ref.expm(ref.hat(TWISTS)),
                               atol=1e-12)


def test_exp_closed_form_on_pure_rotation_and_translation():
    # A quarter turn at unit speed about the origin, and a straight translation.
    np.testing.assert_allclose(se2.exp([0.0, 0.0, np.pi / 2]), [0.0, 0.0, np.pi / 2], atol=TOL)
    np.testing.assert_allclose(se2.exp([2.0, -1.0, 0.0]), [2.0, -1.0, 0.0], atol=0.0)
    # Unit forward speed while turning pi: a half circle of radius 1 / pi.
    np.testing.assert_allclose(se2.exp([1.0, 0.0, np.pi]), [0.0, 2.0 / np.pi, np.pi], atol=TOL)


@pytest.mark.parametrize('t', [1e-3, 2e-4, 1e-4 * (1 + 1e-9), 1e-4 * (1 - 1e-9), 5e-5, 1e-6,
                               1e-8, -3e-5, -2e-4, 0.0])
def test_exp_and_log_are_accurate_near_the_series_switch(t):
    # Unit forward speed while turning at rate t: exp = (sin t / t, (1 - cos t) / t, t),
    # the reference written with 1 - cos t = 2 sin^2(t / 2), which has no cancellation.
    # A relative check on the small lateral component sees errors that the absolute
    # tolerances above cannot: (1 - cos t) / t evaluated directly just above a series
    # switch would lose ~eps / t^2 relative (3e-9 at t = 1e-4).
    a = np.sinc(t / np.pi)
    b = 2.0 * np.sin(t / 2) ** 2 / t if t else 0.0
    np.testing.assert_allclose(se2.exp([1.0, 0.0, t]), [a, b, t], rtol=1e-12, atol=1e-300)
    np.testing.assert_allclose(se2.log([a, b, t]), [1.0, 0.0, t], rtol=1e-12, atol=1e-18)


def test_exp_of_log_is_identity():
    logs = se2.log(POSES)
    np.testing.assert_allclose(ref.expm(ref.hat(logs)), ref.mat(POSES), atol=1e-11)
    np.testing.assert_allclose(se2.matrix(se2.exp(logs)), ref.mat(POSES), atol=1e-11)
    assert np.all(logs[:, 2] > -np.pi) and np.all(logs[:, 2] <= np.pi)


def test_log_of_exp_is_identity_inside_the_injectivity_radius():
    twists = TWISTS[np.abs(TWISTS[:, 2]) < np.pi]
    np.testing.assert_allclose(se2.log(se2.exp(twists)), twists, atol=1e-9)
    # Near-singular omegas with an exactly represented check.
    for w in [0.0, 1e-7, -1e-7, 1e-4, np.pi - 1e-6]:
        xi = np.array([0.4, -0.9, w])
        np.testing.assert_allclose(se2.log(se2.exp(xi)), xi, atol=1e-9)


def test_log_at_pi():
    # theta = +-pi is the same element; log picks omega = +pi for both.
    for theta in (np.pi, -np.pi):
        g = np.array([0.5, -0.25, theta])
        xi = se2.log(g)
        assert xi[2] == pytest.approx(np.pi, abs=1e-15)
        np.testing.assert_allclose(ref.expm(ref.hat(xi)), ref.mat(g), atol=1e-12)


def test_log_wraps_unwrapped_angles():
    g = np.array([0.3, 0.2, 2 * np.pi + 0.5])
    xi = se2.log(g)
    assert xi[2] == pytest.approx(0.5)
    np.testing.assert_allclose(ref.expm(ref.hat(xi)), ref.mat(g), atol=1e-12)


# -- adjoint ---------------------------------------------------------------------------


def test_adjoint_conjugates_exp():
    # g exp(xi) g^-1 = exp(Ad_g xi), all on matrices.
    G = ref.mat(POSES)
    lhs = G @ ref.expm(ref.hat(TWISTS)) @ np.linalg.inv(G)
    rhs = ref.expm(ref.hat(np.einsum('...ij,...j->...i', se2.Ad(POSES), TWISTS)))
    np.testing.assert_allclose(lhs, rhs, atol=1e-10)
    # And its infinitesimal form hat(Ad_g xi) = g hat(xi) g^-1.
    np.testing.assert_allclose(np.einsum('...ij,...j->...i', se2.Ad(POSES), TWISTS),
                               ref.Ad_of(G, TWISTS), atol=1e-12)


def test_adjoint_is_a_homomorphism():
    np.testing.assert_allclose(se2.Ad(se2.compose(POSES, POSES_2)),
                               se2.Ad(POSES) @ se2.Ad(POSES_2), atol=1e-11)


def test_adjoint_inverse():
    eye = np.broadcast_to(np.eye(3), (len(POSES), 3, 3))
    np.testing.assert_allclose(se2.Ad_inv(POSES), np.linalg.inv(se2.Ad(POSES)), atol=1e-11)
    np.testing.assert_allclose(se2.Ad_inv(POSES), se2.Ad(se2.inverse(POSES)), atol=1e-11)
    np.testing.assert_allclose(se2.Ad_inv(POSES) @ se2.Ad(POSES), eye, atol=1e-12)
    np.testing.assert_allclose(np.einsum('...ij,...j->...i', se2.Ad_inv(POSES), TWISTS),
                               ref.Ad_inv_of(ref.mat(POSES), TWISTS), atol=1e-12)


def test_adjoint_inverse_printed_in_the_notes():
    # The notes' Ad_g^-1: [[c, s, x s - y c], [-s, c, x c + y s], [0, 0, 1]].
    x, y, t = 1.25, -0.5, 0.7
    c, s = np.cos(t), np.sin(t)
    printed = np.array([[c, s, x * s - y * c], [-s, c, x * c + y * s], [0.0, 0.0, 1.0]])
    np.testing.assert_allclose(se2.Ad_inv([x, y, t]), printed, atol=TOL)


def test_small_ad_is_the_derivative_of_Ad():
    # ad_xi = d/dt Ad_{exp(t xi)} at t = 0, both through the core and on matrices.
    eps = 1e-6
    fd_core = (se2.Ad(se2.exp(eps * TWISTS)) - se2.Ad(se2.exp(-eps * TWISTS))) / (2 * eps)
    np.testing.assert_allclose(se2.ad(TWISTS), fd_core, atol=1e-8)
    eta = TWISTS_2
    fd_ref = (ref.Ad_of(ref.expm(ref.hat(eps * TWISTS)), eta)
              - ref.Ad_of(ref.expm(ref.hat(-eps * TWISTS)), eta)) / (2 * eps)
    np.testing.assert_allclose(np.einsum('...ij,...j->...i', se2.ad(TWISTS), eta), fd_ref,
                               atol=1e-8)
    # And it is the matrix commutator.
    X, Y = ref.hat(TWISTS), ref.hat(eta)
    np.testing.assert_allclose(np.einsum('...ij,...j->...i', se2.ad(TWISTS), eta),
                               ref.vee(X @ Y - Y @ X), atol=1e-12)


def test_Ad_apply_and_Ad_inv_apply_equal_the_matrices():
    np.testing.assert_allclose(se2.Ad_apply(POSES, TWISTS),
                               np.einsum('...ij,...j->...i', se2.Ad(POSES), TWISTS), atol=1e-12)
    np.testing.assert_allclose(se2.Ad_inv_apply(POSES, TWISTS),
                               ref.Ad_inv_of(ref.mat(POSES), TWISTS), atol=1e-12)
    # Broadcasting: one pose against many twists and many poses against one twist.
    np.testing.assert_allclose(se2.Ad_inv_apply(POSES[3], TWISTS),
                               ref.Ad_inv_of(ref.mat(POSES[3]), TWISTS), atol=1e-12)
    np.testing.assert_allclose(se2.Ad_apply(POSES, TWISTS[5]),
                               ref.Ad_of(ref.mat(POSES), TWISTS[5]), atol=1e-12)


# -- lifted actions ------------------------------------------------------------------


def test_lifted_action_products():
    eye = np.broadcast_to(np.eye(3), (len(POSES), 3, 3))
    np.testing.assert_allclose(se2.T_gR_ginv(POSES) @ se2.T_eL_g(POSES), se2.Ad(POSES),
                               atol=1e-12)
    np.testing.assert_allclose(se2.T_gL_ginv(POSES) @ se2.T_eR_g(POSES), se2.Ad_inv(POSES),
                               atol=1e-12)
    np.testing.assert_allclose(se2.T_eL_g(POSES) @ se2.T_gL_ginv(POSES), eye, atol=1e-12)
    np.testing.assert_allclose(se2.T_eR_g(POSES) @ se2.T_gR_ginv(POSES), eye, atol=1e-12)


def test_left_lifted_action_is_the_derivative_of_g_exp():
    # T_e L_g xi = d/dt coordinates of g exp(t xi): body velocity -> g_dot.
    G, X = ref.mat(POSES), ref.hat(TWISTS)
    rate = _xyt_rate(lambda t: G @ ref.expm(t * X))
    np.testing.assert_allclose(np.einsum('...ij,...j->...i', se2.T_eL_g(POSES), TWISTS), rate,
                               atol=1e-8)
    np.testing.assert_allclose(np.einsum('...ij,...j->...i', se2.T_gL_ginv(POSES), rate),
                               TWISTS, atol=1e-8)


def test_right_lifted_action_is_the_derivative_of_exp_g():
    # T_e R_g xi = d/dt coordinates of exp(t xi) g: spatial velocity -> g_dot.
    G, X = ref.mat(POSES), ref.hat(TWISTS)
    rate = _xyt_rate(lambda t: ref.expm(t * X) @ G)
    np.testing.assert_allclose(np.einsum('...ij,...j->...i', se2.T_eR_g(POSES), TWISTS), rate,
                               atol=1e-8)
    np.testing.assert_allclose(np.einsum('...ij,...j->...i', se2.T_gR_ginv(POSES), rate),
                               TWISTS, atol=1e-8)


# -- batching -----------------------------------------------------------------------


BATCH_FUNCTIONS_POSE = ['matrix', 'inverse', 'log', 'T_eL_g', 'T_gL_ginv', 'T_eR_g',
                        'T_gR_ginv', 'Ad', 'Ad_inv']


@pytest.mark.parametrize('name', BATCH_FUNCTIONS_POSE + ['exp', 'hat', 'ad'])
def test_unary_functions_batch_over_leading_axes(name):
    rng = np.random.default_rng(5)
    x = np.concatenate([rng.uniform(-2, 2, (6, 4, 2)), rng.uniform(-3, 3, (6, 4, 1))], axis=-1)
    fn = getattr(se2, name)
    batched = fn(x)
    single = np.array([[fn(x[i, k]) for k in range(4)] for i in range(6)])
    assert batched.shape == single.shape
    assert batched.shape[:2] == (6, 4)
    np.testing.assert_allclose(batched, single, atol=1e-14)


@pytest.mark.parametrize('name', ['compose', 'relative', 'Ad_apply', 'Ad_inv_apply'])
def test_binary_functions_batch_and_broadcast(name):
    rng = np.random.default_rng(6)
    a = np.concatenate([rng.uniform(-2, 2, (6, 4, 2)), rng.uniform(-3, 3, (6, 4, 1))], axis=-1)
    b = np.concatenate([rng.uniform(-2, 2, (6, 4, 2)), rng.uniform(-3, 3, (6, 4, 1))], axis=-1)
    fn = getattr(se2, name)
    batched = fn(a, b)
    assert batched.shape == (6, 4, 3)
    single = np.array([[fn(a[i, k], b[i, k]) for k in range(4)] for i in range(6)])
    np.testing.assert_allclose(batched, single, atol=1e-14)
    # (M, K, 3) against (K, 3) and against a single (3,).
    np.testing.assert_allclose(fn(a, b[0]), np.array([[fn(a[i, k], b[0, k]) for k in range(4)]
                                                      for i in range(6)]), atol=1e-14)
    np.testing.assert_allclose(fn(a, b[0, 0]), np.array([[fn(a[i, k], b[0, 0])
                                                          for k in range(4)]
                                                         for i in range(6)]), atol=1e-14)


def test_from_matrix_and_vee_batch():
    rng = np.random.default_rng(7)
    p = np.concatenate([rng.uniform(-2, 2, (5, 3, 2)), rng.uniform(-3, 3, (5, 3, 1))], axis=-1)
    G = ref.mat(p)
    assert se2.from_matrix(G).shape == (5, 3, 3)
    np.testing.assert_allclose(se2.from_matrix(G)[..., :2], p[..., :2], atol=1e-14)
    assert se2.vee(ref.hat(p)).shape == (5, 3, 3)
    np.testing.assert_allclose(se2.vee(ref.hat(p)), p, atol=0.0)

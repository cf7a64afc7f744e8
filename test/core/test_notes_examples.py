"""
The worked examples of Hatton & Choset, ch. 2, with their matrices in closed form.

Each expected matrix is written out here and checked twice: the core must
reproduce it, and the closed form itself must match central finite differences
of a plain-numpy forward kinematics written in this file, so a typo in the
notes (or here) cannot pass as a convention.  Where the printed matrices are
wrong, the correction is stated next to the corrected closed form, and a test
shows that the printed version disagrees with the finite differences.

Frame names: the notes' early examples call the proximal frame of link i g_i;
from the mobile examples on, f_i is proximal and g_i medial, as in the core.
"""

import numpy as np
from planar_kinematics.core.body_frame import BodyFrame
from planar_kinematics.core.chain import Chain
import pytest

from support import reference_kinematics as ref

FD_TOL = 1e-6
TOL = 1e-12

# Sample configurations away from zero and from each other's symmetries.
ANGLES = [(0.7, -0.4), (-1.9, 2.3), (2.9, 0.15)]


def _M(x, y, t):
    return ref.mat([x, y, t])


def _rot(t):
    """Return blockdiag(R(t), 1): the left lifted action T_e L_g of a pose at angle t."""
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _body_fd(fk, q):
    """Return the body-velocity Jacobian of a scalar-loop FK fk(q) -> matrix, by FD."""
    q = np.asarray(q, dtype=float)
    return ref.body_fd(lambda Q: np.stack([fk(row) for row in Q]), q)


def _coord_fd(fk, q):
    """Return d/dq of a scalar-loop FK's coordinates fk(q) -> (x, y, theta), by FD."""
    q = np.asarray(q, dtype=float)
    return ref.coordinate_fd(lambda Q: np.stack([fk(row) for row in Q]), q)


# -- fixed two-link arm ("Two-link Jacobian", "The Second Link") ---------------------


def _two_link_h2(q, l1, l2):
    # The notes' h_2(q), printed as coordinates.
    a1, a2 = q
    return np.array([l1 * np.cos(a1) + l2 * np.cos(a1 + a2),
                     l1 * np.sin(a1) + l2 * np.sin(a1 + a2), a1 + a2])


def _two_link_h2_dot(l1, l2, a1, a2):
    # The notes' printed world-coordinate Jacobian of h_2 (correct as printed).
    s1, c1, s12, c12 = np.sin(a1), np.cos(a1), np.sin(a1 + a2), np.cos(a1 + a2)
    return np.array([[-(l1 * s1 + l2 * s12), -l2 * s12],
                     [l1 * c1 + l2 * c12, l2 * c12],
                     [1.0, 1.0]])


@pytest.mark.parametrize('a1, a2', ANGLES)
def test_two_link_arm_h2(a1, a2):
    l1, l2 = 1.3, 0.8
    chain = Chain.from_description(['link1', 'link2'], [l1, l2], ['alpha1', 'alpha2'],
                                   base='fixed')
    printed = _two_link_h2_dot(l1, l2, a1, a2)
    np.testing.assert_allclose(_coord_fd(lambda q: _two_link_h2(q, l1, l2), [a1, a2]), printed,
                               atol=FD_TOL)
    J_body = chain.jacobians([a1, a2]).h[1]
    # The core gives body velocities; g_dot = T_e L_{h_2} xi with h_2 at angle a1 + a2.
    np.testing.assert_allclose(_rot(a1 + a2) @ J_body, printed, atol=TOL)
    # The body Jacobian in closed form: R(-(a1 + a2)) applied to the printed columns.
    closed = np.array([[l1 * np.sin(a2), 0.0], [l1 * np.cos(a2) + l2, l2], [1.0, 1.0]])
    np.testing.assert_allclose(J_body, closed, atol=TOL)
    np.testing.assert_allclose(_body_fd(lambda q: ref.mat(_two_link_h2(q, l1, l2)), [a1, a2]),
                               closed, atol=FD_TOL)
    np.testing.assert_allclose(chain.forward_kinematics([a1, a2]).h[1],
                               _two_link_h2([a1, a2], l1, l2), atol=TOL)


@pytest.mark.parametrize('a1, a2', ANGLES)
def test_two_link_arm_intermediate_frames(a1, a2):
    # The notes' h_1_dot = (-l1 s1, l1 c1, 1) a1_dot and
    # g_2_dot = [[-l1 s1, 0], [l1 c1, 0], [1, 1]] (g_2 = proximal frame of link 2 = core f_2).
    l1, l2 = 1.3, 0.8
    chain = Chain.from_description(['link1', 'link2'], [l1, l2], ['alpha1', 'alpha2'],
                                   base='fixed')
    J = chain.jacobians([a1, a2])
    s1, c1 = np.sin(a1), np.cos(a1)
    np.testing.assert_allclose(_rot(a1) @ J.h[0], [[-l1 * s1, 0.0], [l1 * c1, 0.0], [1.0, 0.0]],
                               atol=TOL)
    np.testing.assert_allclose(_rot(a1 + a2) @ J.f[1],
                               [[-l1 * s1, 0.0], [l1 * c1, 0.0], [1.0, 1.0]], atol=TOL)


# -- RP arm ("RP Example") -----------------------------------------------------------


def _rp_frames(q, l1, l2):
    # Revolute alpha at the origin, then prismatic delta: returns (g1, h1, g2, h2) with
    # the notes' g_i the proximal frames.
    alpha, delta = q
    g1 = _M(0.0, 0.0, alpha)
    h1 = g1 @ _M(l1, 0.0, 0.0)
    g2 = h1 @ _M(delta, 0.0, 0.0)
    h2 = g2 @ _M(l2, 0.0, 0.0)
    return g1, h1, g2, h2


@pytest.mark.parametrize('alpha, delta', [(0.6, 0.3), (-2.2, 0.9), (3.0, -0.2)])
def test_rp_arm(alpha, delta):
    l1, l2 = 0.9, 1.4
    chain = Chain.from_description(['link1', 'link2'], [l1, l2], ['alpha', 'delta'],
                                   ['revolute', 'prismatic'], base='fixed')
    J = chain.jacobians([alpha, delta])
    # Columns (alpha_dot, delta_dot), exactly as printed in the notes.
    expected = {
        'g1': (J.f[0], [[0.0, 0.0], [0.0, 0.0], [1.0, 0.0]]),
        'h1': (J.h[0], [[0.0, 0.0], [l1, 0.0], [1.0, 0.0]]),
        'g2': (J.f[1], [[0.0, 1.0], [l1 + delta, 0.0], [1.0, 0.0]]),
        'h2': (J.h[1], [[0.0, 1.0], [l1 + delta + l2, 0.0], [1.0, 0.0]]),
    }
    for k, (name, (core, closed)) in enumerate(expected.items()):
        np.testing.assert_allclose(core, closed, atol=TOL, err_msg=name)
        fd = _body_fd(lambda q: _rp_frames(q, l1, l2)[k], [alpha, delta])
        np.testing.assert_allclose(fd, closed, atol=FD_TOL, err_msg=name)
    # h_2 = pose (l1 + delta + l2) along alpha.
    L = l1 + delta + l2
    np.testing.assert_allclose(chain.forward_kinematics([alpha, delta]).h[1],
                               [L * np.cos(alpha), L * np.sin(alpha), alpha], atol=TOL)
    # xi_h2 = (delta_dot, (l1 + delta + l2) alpha_dot, alpha_dot).
    a_dot, d_dot = 0.7, -0.35
    np.testing.assert_allclose(chain.body_velocities([alpha, delta], [a_dot, d_dot]).h[1],
                               [d_dot, L * a_dot, a_dot], atol=TOL)


# -- three-link swimmer, middle link as body frame ("The Middle Link", "The Jacobians") ---


def _swimmer_frames(g2, shape, lengths):
    """
    Return the world matrices of (f1, g1, h1, f2, g2, h2, f3, g3, h3).

    g2 is the world matrix of the middle link's medial frame, shape = (alpha1, alpha2);
    joint k turns link k + 1 by +alpha_k relative to link k.
    """
    a1, a2 = shape
    l1, l2, l3 = lengths
    f2, h2 = g2 @ _M(-l2 / 2, 0.0, 0.0), g2 @ _M(l2 / 2, 0.0, 0.0)
    h1 = f2 @ _M(0.0, 0.0, -a1)
    g1, f1 = h1 @ _M(-l1 / 2, 0.0, 0.0), h1 @ _M(-l1, 0.0, 0.0)
    f3 = h2 @ _M(0.0, 0.0, a2)
    g3, h3 = f3 @ _M(l3 / 2, 0.0, 0.0), f3 @ _M(l3, 0.0, 0.0)
    return f1, g1, h1, f2, g2, h2, f3, g3, h3


def _swimmer_closed_forms(lengths, a1, a2):
    """Return the body Jacobians (3 x 5, columns xi_x, xi_y, xi_theta, a1_dot, a2_dot)."""
    l1, l2, l3 = lengths
    c1, s1, c2, s2 = np.cos(a1), np.sin(a1), np.cos(a2), np.sin(a2)
    return {
        # xi_f2 and xi_h2 as printed.
        'f2': np.array([[1.0, 0.0, 0.0, 0.0, 0.0],
                        [0.0, 1.0, -l2 / 2, 0.0, 0.0],
                        [0.0, 0.0, 1.0, 0.0, 0.0]]),
        'g2': np.hstack([np.eye(3), np.zeros((3, 2))]),
        'h2': np.array([[1.0, 0.0, 0.0, 0.0, 0.0],
                        [0.0, 1.0, l2 / 2, 0.0, 0.0],
                        [0.0, 0.0, 1.0, 0.0, 0.0]]),
        # xi_h1 as printed (before the Ad^-1 to g_1 that introduces the typo).
        'h1': np.array([[c1, -s1, (l2 / 2) * s1, 0.0, 0.0],
                        [s1, c1, -(l2 / 2) * c1, 0.0, 0.0],
                        [0.0, 0.0, 1.0, -1.0, 0.0]]),
        # J_g1 CORRECTED: the printed third column is (-(l2/2) s1, (l2/2) c1 - l1/2, 1);
        # the l2/2 terms have the wrong sign (the printed xi_g1 writes xi_y + xi_theta l2/2
        # where the xi_h1 line above it, correctly, has xi_y - xi_theta l2/2).  Check at
        # a1 = 0: turning about g_2 moves g_1, (l1 + l2)/2 behind it, at -(l1 + l2)/2 in y.
        'g1': np.array([[c1, -s1, (l2 / 2) * s1, 0.0, 0.0],
                        [s1, c1, -(l2 / 2) * c1 - l1 / 2, l1 / 2, 0.0],
                        [0.0, 0.0, 1.0, -1.0, 0.0]]),
        # xi_f3 as printed.
        'f3': np.array([[c2, s2, (l2 / 2) * s2, 0.0, 0.0],
                        [-s2, c2, (l2 / 2) * c2, 0.0, 0.0],
                        [0.0, 0.0, 1.0, 0.0, 1.0]]),
        # J_g3 CORRECTED: the printed last row is (0, 0, 1, 1, 0); link 3 turns with
        # alpha2_dot, not alpha1_dot, so it is (0, 0, 1, 0, 1), as the printed xi_f3 and
        # xi_g3 = (..., xi_theta + alpha2_dot) say.
        'g3': np.array([[c2, s2, (l2 / 2) * s2, 0.0, 0.0],
                        [-s2, c2, (l2 / 2) * c2 + l3 / 2, 0.0, l3 / 2],
                        [0.0, 0.0, 1.0, 0.0, 1.0]]),
    }


def _swimmer_printed(lengths, a1, a2):
    """Return J_g1 and J_g3 exactly as printed in the notes (typos included)."""
    l1, l2, l3 = lengths
    c1, s1, c2, s2 = np.cos(a1), np.sin(a1), np.cos(a2), np.sin(a2)
    return {
        'g1': np.array([[c1, -s1, -(l2 / 2) * s1, 0.0, 0.0],
                        [s1, c1, (l2 / 2) * c1 - l1 / 2, l1 / 2, 0.0],
                        [0.0, 0.0, 1.0, -1.0, 0.0]]),
        'g3': np.array([[c2, s2, (l2 / 2) * s2, 0.0, 0.0],
                        [-s2, c2, (l2 / 2) * c2 + l3 / 2, 0.0, l3 / 2],
                        [0.0, 0.0, 1.0, 1.0, 0.0]]),
    }


SWIMMER_LENGTHS = (1.1, 0.7, 1.6)
SWIMMER_FRAME_INDEX = {'f1': 0, 'g1': 1, 'h1': 2, 'f2': 3, 'g2': 4, 'h2': 5, 'f3': 6, 'g3': 7,
                       'h3': 8}


def _swimmer_chain():
    return Chain.from_description(['link1', 'link2', 'link3'], SWIMMER_LENGTHS,
                                  ['alpha1', 'alpha2'], base='mobile', base_link='link2')


@pytest.mark.parametrize('a1, a2', ANGLES)
def test_swimmer_closed_forms_match_finite_differences(a1, a2):
    # The middle link's world pose, away from the identity: body Jacobians must not see it.
    W = _M(0.4, -1.2, 2.2)
    closed = _swimmer_closed_forms(SWIMMER_LENGTHS, a1, a2)
    eps = ref.EPS
    for name, J in closed.items():
        k = SWIMMER_FRAME_INDEX[name]
        # Shape columns: vary (alpha1, alpha2) with g_2 held.
        fd = _body_fd(lambda r: _swimmer_frames(W, r, SWIMMER_LENGTHS)[k], [a1, a2])
        np.testing.assert_allclose(fd, J[:, 3:], atol=FD_TOL, err_msg=name)
        # xi columns: move g_2 along W exp(t e_j), shape held.
        for j in range(3):
            step = ref.hat(eps * np.eye(3)[j])
            plus = _swimmer_frames(W @ ref.expm(step), [a1, a2], SWIMMER_LENGTHS)[k]
            minus = _swimmer_frames(W @ ref.expm(-step), [a1, a2], SWIMMER_LENGTHS)[k]
            column = ref.vee(ref.log_near_identity(np.linalg.inv(minus) @ plus)) / (2 * eps)
            np.testing.assert_allclose(column, J[:, j], atol=FD_TOL, err_msg=f'{name} {j}')


@pytest.mark.parametrize('a1, a2', ANGLES)
def test_swimmer_core_matches_closed_forms(a1, a2):
    J = _swimmer_chain().jacobians([a1, a2])
    closed = _swimmer_closed_forms(SWIMMER_LENGTHS, a1, a2)
    index = {'f': 0, 'g': 1, 'h': 2}
    for name, expected in closed.items():
        frame, link = name[0], int(name[1]) - 1
        np.testing.assert_allclose(J[index[frame]][link], expected, atol=TOL, err_msg=name)


@pytest.mark.parametrize('a1, a2', ANGLES)
def test_swimmer_printed_jacobians_have_exactly_the_stated_typos(a1, a2):
    printed = _swimmer_printed(SWIMMER_LENGTHS, a1, a2)
    closed = _swimmer_closed_forms(SWIMMER_LENGTHS, a1, a2)
    # J_g1: only the third column is off.
    differs = ~np.isclose(printed['g1'], closed['g1'], atol=1e-9)
    assert differs[:2, 2].all() and not np.delete(differs, 2, axis=1).any()
    # J_g3: only the last row is off (alpha1 and alpha2 columns swapped).
    differs = ~np.isclose(printed['g3'], closed['g3'], atol=1e-9)
    assert differs[2, 3:].all() and not differs[:2].any() and not differs[2, :3].any()
    np.testing.assert_allclose(printed['g3'][2, [0, 1, 2, 4, 3]], closed['g3'][2])


def test_swimmer_body_velocities_as_printed_expressions():
    # The notes' xi_g3 (middle entry) and corrected xi_g1 as expressions in xi and r_dot.
    l1, l2, l3 = SWIMMER_LENGTHS
    a1, a2, a1_dot, a2_dot = 0.5, -0.9, 0.3, -0.6
    xx, xy, xt = 0.25, -0.4, 0.8
    xi = _swimmer_chain().body_velocities([a1, a2], [a1_dot, a2_dot], [xx, xy, xt])
    c1, s1, c2, s2 = np.cos(a1), np.sin(a1), np.cos(a2), np.sin(a2)
    np.testing.assert_allclose(xi.g[2], [xx * c2 + (xy + xt * l2 / 2) * s2,
                                         -xx * s2 + (xy + xt * l2 / 2) * c2
                                         + (l3 / 2) * (xt + a2_dot),
                                         xt + a2_dot], atol=TOL)
    np.testing.assert_allclose(xi.g[0], [xx * c1 - (xy - xt * l2 / 2) * s1,
                                         xx * s1 + (xy - xt * l2 / 2) * c1
                                         - (l1 / 2) * (xt - a1_dot),
                                         xt - a1_dot], atol=TOL)


# -- mobile two-link (Weekly summary, BME 790; notes "Choice of Body Frame") ------------


@pytest.mark.parametrize('alpha, theta', [(0.6, 1.1), (-2.4, -0.7), (2.8, 2.0)])
def test_mobile_two_link(alpha, theta):
    """
    Check g_2 of the mobile two-link system with base g = g_1 = (x, y, alpha), r = theta.

    Printed: g_{2,g_1} = [[c, -s, l/2 + (l/2) c], [s, c, l/2 + (l/2) s], [0, 0, 1]].
    CORRECTED: the y entry is (l/2) sin theta (link 1 has no lateral extent), so
    g_{2,g_1} = (l1/2 + (l2/2) cos theta, (l2/2) sin theta, theta), and the printed
    world Jacobian's (sin a + cos a), (cos a - sin a) terms, which carry that typo,
    become sin a and cos a:
    [[1, 0, -(l/2) sin a - (l/2) sin(a + t), -(l/2) sin(a + t)],
     [0, 1, (l/2) cos a + (l/2) cos(a + t), (l/2) cos(a + t)], [0, 0, 1, 1]].
    """
    l1 = l2 = 1.2
    x, y = 0.3, -0.8
    chain = Chain.from_description(['link1', 'link2'], [l1, l2], ['theta'], base_link='link1')
    g_2_g1 = chain.forward_kinematics([theta]).g[1]
    np.testing.assert_allclose(g_2_g1, [l1 / 2 + (l2 / 2) * np.cos(theta),
                                        (l2 / 2) * np.sin(theta), theta], atol=TOL)

    def g2_world(q):
        x, y, a, t = q
        return np.array([x + (l1 / 2) * np.cos(a) + (l2 / 2) * np.cos(a + t),
                         y + (l1 / 2) * np.sin(a) + (l2 / 2) * np.sin(a + t), a + t])

    sa, ca = np.sin(alpha), np.cos(alpha)
    sat, cat = np.sin(alpha + theta), np.cos(alpha + theta)
    world = np.array([[1.0, 0.0, -(l1 / 2) * sa - (l2 / 2) * sat, -(l2 / 2) * sat],
                      [0.0, 1.0, (l1 / 2) * ca + (l2 / 2) * cat, (l2 / 2) * cat],
                      [0.0, 0.0, 1.0, 1.0]])
    np.testing.assert_allclose(_coord_fd(g2_world, [x, y, alpha, theta]), world, atol=FD_TOL)
    # Core: xi_g2 = J [xi_b; theta_dot], xi_b = T_g1 L_g1^-1 (x_dot, y_dot, alpha_dot),
    # g2_dot = T_e L_g2 xi_g2.
    J = chain.jacobians([theta]).g[1]
    to_body = np.eye(4)
    to_body[:3, :3] = _rot(alpha).T
    np.testing.assert_allclose(_rot(alpha + theta) @ J @ to_body, world, atol=TOL)


@pytest.mark.parametrize('theta', [0.9, -1.7, 2.6])
def test_mobile_two_link_mean_frame(theta):
    """
    Check the summary's generalized frame g_c, the com_mean of two equal links.

    Printed: g_{2,g_c} = ((l/2) cos(theta/2), 0, -theta/2).  CORRECTED: the angle is
    +theta/2 (link 2 is turned by +theta from link 1, and g_c halfway between them);
    -theta/2 is the angle of g_{1,g_c} = (-(l/2) cos(theta/2), 0, -theta/2).
    """
    L = 1.2
    chain = Chain.from_description(['link1', 'link2'], [L, L], ['theta'], base_link='link1')
    beta = BodyFrame.from_description(chain, 'com_mean').beta([theta])
    g = chain.forward_kinematics([theta]).g
    g_2_gc = np.linalg.inv(ref.mat(beta)) @ ref.mat(g[1])
    g_1_gc = np.linalg.inv(ref.mat(beta)) @ ref.mat(g[0])
    np.testing.assert_allclose(g_2_gc, ref.mat([(L / 2) * np.cos(theta / 2), 0.0, theta / 2]),
                               atol=TOL)
    np.testing.assert_allclose(g_1_gc, ref.mat([-(L / 2) * np.cos(theta / 2), 0.0,
                                                -theta / 2]), atol=TOL)

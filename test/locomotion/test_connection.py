"""
The local connection of a drag-dominated swimmer (planar_kinematics.locomotion.connection).

Expected values come from outside the module under test: a brute-force
resistive-force-theory integral along every link (Gauss-Legendre quadrature of
the force density, world-frame point velocities by complex-step differentiation
of a forward kinematics written here from the chain conventions), the
three-link swimmer's reflection and reversal symmetries, scaling laws, the
balance identity, and a direct wrench balance in the body frame beta.
"""

from hypothesis import given
import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.body_frame import BodyFrame
from planar_kinematics.core.chain import Chain
from planar_kinematics.locomotion.connection import (Connection, connection_in_body_frame, Drag,
                                                     drag_matrices, link_drag_matrix,
                                                     local_connection, net_wrench_matrix,
                                                     physics_of, power, power_metric)
import pytest

from support.strategies import chains, close as _close, PROPERTY_SETTINGS


def _chain(lengths, types=None, base_link=None, **kwargs):
    N = len(lengths)
    return Chain.from_description([f'l{i}' for i in range(N)], lengths,
                                  [f'j{i}' for i in range(N - 1)], joint_types=types,
                                  base_link=base_link, **kwargs)


def swimmers(max_links):
    """Draw chains that swim (mobile, at least one joint): every example reaches the checks."""
    return chains(max_links=max_links, min_links=2, bases=('mobile',))


SWIMMER = _chain([1.0, 1.0, 1.0])
RNG = np.random.default_rng(11)


# -- an independent world-frame RFT force balance --------------------------------

def _compose(a, b):
    # Pose product on (possibly complex) (x, y, theta) tuples.
    c, s = np.cos(a[2]), np.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2])


def _proximal_frames(lengths, types, b, base_pose, r):
    """Return every link's proximal frame f_i, the base link's medial frame at base_pose."""
    N = len(lengths)
    f = [None] * N
    f[b] = _compose(base_pose, (-0.5 * lengths[b], 0.0, 0.0))

    def joint(j, sign):
        return (0.0, 0.0, sign * r[j]) if types[j] == 'revolute' else (sign * r[j], 0.0, 0.0)

    for i in range(b + 1, N):
        f[i] = _compose(_compose(f[i - 1], (lengths[i - 1], 0.0, 0.0)), joint(i - 1, 1.0))
    for i in range(b - 1, -1, -1):
        # h_i = f_{i+1} joint_i^-1 (a pure rotation or a pure slide inverts by negation).
        f[i] = _compose(_compose(f[i + 1], joint(i, -1.0)), (-lengths[i], 0.0, 0.0))
    return f


def _link_quadrature(lengths, types, b, r, c, k, i, points=6):
    """Return link i's wrench matrix by integrating -c[(V.t)t + k(V.n)n] along it, in g_b."""
    n = len(lengths) - 1
    s_nodes, s_weights = np.polynomial.legendre.leggauss(points)
    L = lengths[i]
    s = 0.5 * L * (s_nodes + 1.0)                               # along f_i's x axis
    weights = 0.5 * L * s_weights
    x, y, t = _proximal_frames(lengths, types, b, (0.0, 0.0, 0.0), r)[i]
    px, py = x + np.cos(t) * s, y + np.sin(t) * s
    tx, ty = np.cos(t), np.sin(t)
    step = 1e-30
    Omega = np.zeros((3, 3 + n))
    for column in range(3 + n):
        q_dot = np.zeros(3 + n)
        q_dot[column] = 1.0
        # g_b starts at the identity (= world), where d/dt of its (x, y, theta) is xi_b;
        # the complex step gives the world velocity of each point to rounding.
        xc, yc, tc = _proximal_frames(lengths, types, b, tuple(1j * step * q_dot[:3]),
                                      r + 1j * step * q_dot[3:])[i]
        vx = np.imag(xc + np.cos(tc) * s) / step
        vy = np.imag(yc + np.sin(tc) * s) / step
        along, across = vx * tx + vy * ty, -vx * ty + vy * tx
        Fx = -c * (along * tx - k * across * ty)
        Fy = -c * (along * ty + k * across * tx)
        Omega[:, column] = [weights @ Fx, weights @ Fy, weights @ (px * Fy - py * Fx)]
    return Omega


def _quadrature_wrench_matrix(chain, drag, r):
    lengths, types = list(chain.link_lengths), list(chain.joint_types)
    return sum(_link_quadrature(lengths, types, chain.base_link, r, drag.coefficient[i],
                                drag.ratio[i], i) for i in range(chain.N))


@pytest.mark.parametrize('lengths, types, b', [
    ([1.0, 1.0, 1.0], None, 1),
    ([0.4, 1.3, 0.7, 0.9], ['revolute', 'prismatic', 'revolute'], 2),
    ([0.5, 0.8, 0.3, 1.1, 0.6], None, 0),
    ([0.9, 0.6], ['prismatic'], 1),
])
def test_wrench_matrix_equals_a_quadrature_of_the_force_density(lengths, types, b):
    chain = _chain(lengths, types, base_link=b)
    drag = Drag.from_description(chain, 1.7, [2.0, 3.0, 1.5, 2.5, 0.8][:chain.N])
    for _ in range(3):
        r = RNG.uniform(-1.2, 1.2, chain.n)
        expected = _quadrature_wrench_matrix(chain, drag, r)
        np.testing.assert_allclose(net_wrench_matrix(chain, drag, r), expected, atol=1e-12)
        A = np.linalg.solve(expected[:, :3], expected[:, 3:])
        np.testing.assert_allclose(local_connection(chain, drag, r), A, atol=1e-12)
        np.testing.assert_allclose(Connection(chain, drag).local_connection(r), A, atol=1e-12)


# -- identities and symmetries ---------------------------------------------------

@PROPERTY_SETTINGS
@given(swimmers(max_links=12))
def test_the_connection_balances_the_wrench_and_the_fast_path_equals_the_model(case):
    desc, r, r_dot, _ = case
    chain = Chain.from_description(**desc)
    drag = Drag.from_description(chain, 0.7, 2.5)
    A = local_connection(chain, drag, r)
    Omega = net_wrench_matrix(chain, drag, r)
    _close(Omega @ np.concatenate([-A @ r_dot, r_dot]), np.zeros(3), 1e-10)
    fast = Connection(chain, drag)
    A_fast, M_fast = fast.metric(r)
    _close(A_fast, A, 1e-10)
    M = power_metric(chain, drag, r, A)
    _close(M_fast, M, 1e-10)
    _close(M, np.swapaxes(M, -1, -2), 1e-12)
    # P = r_dot^T M r_dot is the drag power of the links' own velocities, and >= 0.
    xi_links = chain.body_velocities(r, r_dot, -A @ r_dot, points=('medial',)).g
    P = power(chain, drag, xi_links)
    _close(P, r_dot @ M @ r_dot, 1e-10)
    assert P >= -1e-12


def test_three_link_swimmer_reflection_and_reversal_symmetries():
    drag = Drag.from_description(SWIMMER)
    P = np.diag([1.0, -1.0, -1.0])       # reflection about the body's x axis
    Q = np.diag([-1.0, 1.0, -1.0])       # reflection composed with a half turn (tail <-> head)
    swap = np.array([[0.0, 1.0], [1.0, 0.0]])
    for r in RNG.uniform(-1.5, 1.5, (5, 2)):
        A = local_connection(SWIMMER, drag, r)
        # Mirrored shape -r: xi' = P xi, so A(-r) = -P A(r).
        np.testing.assert_allclose(local_connection(SWIMMER, drag, -r), -P @ A, atol=1e-14)
        # Swapped shape (alpha_2, alpha_1): A(swap r) = Q A(r) swap.
        np.testing.assert_allclose(local_connection(SWIMMER, drag, swap @ r), Q @ A @ swap,
                                   atol=1e-14)
    A0 = local_connection(SWIMMER, drag, [0.0, 0.0])
    np.testing.assert_allclose(A0[0], [0.0, 0.0], atol=1e-15)      # straight: no surge
    assert abs(A0[1, 0]) > 0.1 and abs(A0[2, 0]) > 0.1


def test_straight_three_link_swimmer_by_hand():
    # At r = 0 the links lie on the x axis at x in [-3/2, -1/2], [-1/2, 1/2], [1/2, 3/2]
    # with g_b at the origin (c = 1).  A rate a of joint 1 (at x = -1/2), with link 2
    # held, turns link 1 by -a about the joint: lateral velocity -a (x + 1/2) on
    # [-3/2, -1/2].  Body motion (v_y, omega) of g_b gives lateral velocity
    # v_y + omega x on all three links: force -3 k v_y and moment about the origin
    # -k omega int_{-3/2}^{3/2} x^2 dx = -9/4 k omega; no longitudinal velocity at all.
    k = 2.0
    drag = Drag.from_description(SWIMMER, 1.0, k)
    x = np.linspace(-1.5, -0.5, 200001)
    v = -(x + 0.5)
    force, moment = np.trapezoid(-k * v, x), np.trapezoid(x * (-k * v), x)
    # Balance: -3 k v_y + force = 0 and -9/4 k omega + moment = 0, and xi = -A[:, 0].
    v_y, omega = force / (3.0 * k), moment / (2.25 * k)
    A0 = local_connection(SWIMMER, drag, [0.0, 0.0])
    np.testing.assert_allclose(-A0[:, 0], [0.0, v_y, omega], rtol=1e-8, atol=1e-15)


def test_scaling_with_length_and_drag_coefficient():
    lengths = np.array([0.6, 1.1, 0.8, 0.5])
    chain = _chain(lengths)
    big = _chain(3.0 * lengths)
    drag = Drag.from_description(chain, 1.0, 2.0)
    R = RNG.uniform(-1.0, 1.0, (4, chain.n))
    A, A_big = local_connection(chain, drag, R), local_connection(big, drag, R)
    np.testing.assert_allclose(A_big[..., :2, :], 3.0 * A[..., :2, :], atol=1e-13)
    np.testing.assert_allclose(A_big[..., 2, :], A[..., 2, :], atol=1e-13)
    # A does not depend on c; M scales with c and with length^3.
    thick = Drag.from_description(chain, 4.5, 2.0)
    np.testing.assert_allclose(local_connection(chain, thick, R), A, atol=1e-13)
    M = power_metric(chain, drag, R)
    np.testing.assert_allclose(power_metric(chain, thick, R), 4.5 * M, rtol=1e-12)
    np.testing.assert_allclose(power_metric(big, drag, R), 27.0 * M, rtol=1e-12)


def test_a_large_drag_ratio_approaches_links_that_cannot_slip_sideways():
    # k -> infinity: xi minimises the links' lateral slip sum_i int (v_y,i + omega_i s)^2 ds
    # = sum_i L_i v_y,i^2 + L_i^3 / 12 omega_i^2 (least squares over xi, r_dot given),
    # close to the wheeled snake (v_y,i = 0 at every midpoint, three constraints).
    r, r_dot = np.array([0.4, -0.3]), np.array([0.5, 0.8])
    J = SWIMMER.jacobians(r).g                                   # (3, 3, 5)
    L = SWIMMER.link_lengths[:, None]
    rows = np.concatenate([np.sqrt(L) * J[:, 1, :], np.sqrt(L ** 3 / 12.0) * J[:, 2, :]])
    xi_slip = np.linalg.lstsq(rows[:, :3], -rows[:, 3:] @ r_dot, rcond=None)[0]
    xi_wheeled = np.linalg.solve(J[:, 1, :3], -J[:, 1, 3:] @ r_dot)
    errors = []
    for k in (2.0, 1e3, 1e6):
        drag = Drag.from_description(SWIMMER, 1.0, k)
        errors.append(np.max(np.abs(-local_connection(SWIMMER, drag, r) @ r_dot - xi_slip)))
    assert errors[0] > 0.1 and errors[1] < 0.1 and errors[2] < 1e-4  # O(1 / k)
    assert np.max(np.abs(xi_slip - xi_wheeled)) < 0.05 * np.max(np.abs(xi_wheeled))


# -- body frames -------------------------------------------------------------------

@pytest.mark.parametrize('kind, link, point, offset', [
    ('com_mean', '', 'medial', (0.0, 0.0, 0.0)),
    ('centered', '', 'medial', (0.1, -0.2, 0.3)),
    ('link', 'l0', 'distal', (0.0, 0.0, 0.0)),
    ('link', 'l3', 'proximal', (0.2, 0.1, -1.0)),
    ('principal_axes', '', 'medial', (0.1, 0.2, -0.5)),
])
def test_connection_in_a_body_frame_equals_a_direct_balance_in_that_frame(kind, link, point,
                                                                          offset):
    chain = _chain([0.6, 1.1, 0.8, 0.5], ['revolute', 'revolute', 'prismatic'], base_link=1)
    drag = Drag.from_description(chain, 1.3, [2.0, 1.5, 3.0, 2.0])
    bf = BodyFrame.from_description(chain, kind, link=link, point=point, offset=offset)
    D = drag_matrices(chain, drag)
    for r in RNG.uniform(-1.0, 1.0, (3, chain.n)):
        A_b = local_connection(chain, drag, r)
        A_beta = connection_in_body_frame(bf, r, A_b)
        # Direct: unknowns xi_beta; xi_b = Ad_beta xi_beta - v_beta (the notes' eq. 2.63
        # inverted), each link's wrench moved to beta by (Ad^-1_{g_i,beta})^T, balanced.
        beta = bf.beta(r)
        J_beta = bf.jacobian(r)                          # xi_beta = J_beta [xi_b; r_dot]
        Ad_beta = np.linalg.inv(J_beta[:, :3])
        to_base = np.block([[Ad_beta, -Ad_beta @ J_beta[:, 3:]],
                            [np.zeros((chain.n, 3)), np.eye(chain.n)]])
        J = chain.jacobians(r).g @ to_base               # [xi_beta; r_dot] -> xi_i
        g_in_beta = se2.relative(chain.forward_kinematics(r).g, beta)
        Omega_beta = np.sum(np.swapaxes(se2.Ad_inv(g_in_beta), -1, -2) @ (-D) @ J, axis=0)
        direct = np.linalg.solve(Omega_beta[:, :3], Omega_beta[:, 3:])
        np.testing.assert_allclose(A_beta, direct, atol=1e-12)
        # And xi_beta of the core's body-frame velocity with xi_b = -A r_dot.
        r_dot = RNG.standard_normal(chain.n)
        np.testing.assert_allclose(-A_beta @ r_dot, bf.xi_beta(r, r_dot, -A_b @ r_dot),
                                   atol=1e-12)
        fast = Connection(chain, drag).in_body_frame(bf, r)
        np.testing.assert_allclose(fast, A_beta, atol=1e-12)


def test_batched_connection_equals_one_configuration_at_a_time():
    chain = _chain([0.3, 0.5, 0.4, 0.6, 0.2, 0.7])
    drag = Drag.from_description(chain)
    fast = Connection(chain, drag)
    R = RNG.uniform(-1.0, 1.0, (2, 3, chain.n))
    A, M = fast.metric(R)
    assert A.shape == (2, 3, 3, chain.n) and M.shape == (2, 3, chain.n, chain.n)
    for index in np.ndindex(2, 3):
        np.testing.assert_allclose(A[index], local_connection(chain, drag, R[index]),
                                   atol=1e-13)
        np.testing.assert_allclose(M[index], power_metric(chain, drag, R[index]), atol=1e-13)


# -- parameters ----------------------------------------------------------------------

def test_link_drag_matrix_closed_form():
    np.testing.assert_allclose(link_drag_matrix(2.0, 3.0, 0.5),
                               np.diag([6.0, 3.0, 3.0 * 0.5 * 8.0 / 12.0]), atol=0.0)


@pytest.mark.parametrize('c, k, message', [
    (0.0, 2.0, 'physics.drag_coefficient = 0.0: must be positive'),
    (-1.0, 2.0, 'physics.drag_coefficient = -1.0: must be positive'),
    (1.0, float('nan'), 'physics.drag_ratio = nan: must be positive and finite'),
    (1.0, float('inf'), 'physics.drag_ratio = inf'),
    (1.0, [2.0, 0.0, 2.0], 'physics.drag_ratio[1] = 0.0'),
    (1.0, [2.0, 2.0], 'physics.drag_ratio has 2 values: expected one number or one per link'),
    ('x', 2.0, "physics.drag_coefficient = 'x': expected a number"),
    (True, 2.0, 'physics.drag_coefficient = True'),
])
def test_drag_parameters_are_validated(c, k, message):
    with pytest.raises(ValueError, match=message.replace('[', r'\[').replace(']', r'\]')):
        Drag.from_description(SWIMMER, c, k)


def test_per_link_drag_overrides():
    drag = Drag.from_description(SWIMMER, [1.0, 2.0, 3.0], 2.0)
    np.testing.assert_allclose(drag.coefficient, [1.0, 2.0, 3.0])
    np.testing.assert_allclose(drag.ratio, [2.0, 2.0, 2.0])


@pytest.mark.parametrize('lengths, k', [
    ([1.0, 1.0, 1.0], 1e308),          # k L^3 / 12 fine, the adjugate's products overflow
    ([1e-300, 1e-300, 1e-300], 2.0),   # L^3 underflows: Omega_xi is singular
])
def test_a_connection_that_is_not_finite_even_when_straight_is_refused(lengths, k):
    # Each was accepted, and every update of the node was then dropped as non-finite.
    chain = _chain(lengths)
    with pytest.raises(ValueError, match='local connection is not finite even at the straight'):
        Connection(chain, Drag.from_description(chain, 1.0, k))


@pytest.mark.parametrize('model', ['stokes', 'Viscous', '', None, 3])
def test_physics_of_an_unknown_model_is_one_line_naming_the_models(model):
    # Called directly (the gait tools, a library user), not only behind build_config's check.
    with pytest.raises(ValueError) as error:
        physics_of(SWIMMER, model)
    text = str(error.value)
    assert text.startswith(f'physics.model = {model!r}: must be one of ') and '\n' not in text
    assert all(name in text for name in ('viscous', 'floating', 'perfect_fluid', 'wheeled'))


def test_a_fixed_chain_has_no_connection():
    arm = Chain.from_description(['a', 'b'], [1.0, 1.0], ['j1', 'j2'], base='fixed')
    drag = Drag.from_description(arm)
    with pytest.raises(ValueError, match='needs chain.base mobile'):
        local_connection(arm, drag, [0.1, 0.2])
    with pytest.raises(ValueError, match='needs chain.base mobile'):
        Connection(arm, drag)


@PROPERTY_SETTINGS
@given(swimmers(max_links=40))
def test_one_configuration_path_equals_the_model(case):
    desc, r, _, _ = case
    chain = Chain.from_description(**desc)
    drag = Drag.from_description(chain, list(np.linspace(0.5, 2.0, chain.N)), 2.5)
    fast = Connection(chain, drag)
    _close(np.array(fast.local_connection_one(r.tolist())), local_connection(chain, drag, r),
           1e-9)

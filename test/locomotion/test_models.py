"""
The floating, perfect_fluid and wheeled models against independent references.

- floating: pinocchio's CRBA (the joint-space inertia of a planar floating base,
  computed by its own recursion, not as a sum of Jacobians) is the locked inertia
  M(r); along a gait integrated with the reconstruction equation the links' total
  momentum, from finite differences of their world poses, stays zero;
- perfect_fluid: M symmetric positive definite, rho -> 0 is floating, a single
  ellipse's added mass is Lamb's closed form (and a panel method's);
- wheeled: every wheeled medial frame has no lateral velocity, and the three-link
  kinematic snake's A is the one sympy derives from the constraint equations;
- every model: the fast path equals the readable formulation.
"""

import math

from hypothesis import assume, given, strategies as st
import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.body_frame import BodyFrame
from planar_kinematics.core.chain import Chain
from planar_kinematics.locomotion import inertial, wheeled
from planar_kinematics.locomotion.connection import physics_of, SingularShape
from planar_kinematics.locomotion.gait import ellipse
from planar_kinematics.locomotion.swim import swim
from planar_kinematics.pipeline.config.parameters import build_config
import pytest

from support import reference_kinematics as ref
from support.chains import UNEQUAL_SWIMMER
from support.strategies import chains, PROPERTY_SETTINGS

pin = pytest.importorskip('pinocchio')
from support.pinocchio_inertia import crba, pinocchio_model  # noqa: E402,I100 (pinocchio)


@pytest.mark.parametrize('N, b, seed', [(2, 0, 1), (3, 1, 2), (4, 1, 3), (5, 4, 4), (6, 2, 5),
                                        (1, 0, 6)])
def test_floating_locked_inertia_is_pinocchios_crba(N, b, seed):
    rng = np.random.default_rng(seed)
    desc = ref.random_chain(rng, N, 'mobile', base_link=b)
    chain = Chain.from_description(**desc)
    inertias = rng.uniform(0.01, 0.5, N)
    physics = physics_of(chain, 'floating', link_inertias=inertias.tolist())
    model, joints = pinocchio_model(desc, inertias)
    for _ in range(3):
        r = ref.random_joints(rng, desc['joint_types'])
        expected = crba(model, joints, r)
        M = inertial.locked_inertia(chain, physics, r)
        np.testing.assert_allclose(M, expected, atol=1e-12 * np.abs(expected).max())
        if chain.n:
            # And the fast path's A and M_r equal the readable formulation on it.
            A_ref = np.linalg.solve(expected[:3, :3], expected[:3, 3:])
            connection = physics.connection(chain)
            A, M_r = connection.metric(r)
            np.testing.assert_allclose(A, A_ref, atol=1e-12 * max(1.0, np.abs(A_ref).max()))
            np.testing.assert_allclose(
                connection.local_connection_one(r.tolist()), A_ref,
                atol=1e-12 * max(1.0, np.abs(A_ref).max()))
            M_r_ref = expected[3:, 3:] - expected[3:, :3] @ A_ref
            np.testing.assert_allclose(M_r, M_r_ref, atol=1e-12 * np.abs(M_r_ref).max())


def test_default_link_inertia_is_a_thin_rod():
    chain = Chain.from_description(['a', 'b'], [0.6, 1.2], ['j'], link_masses=[2.0, 3.0])
    physics = physics_of(chain, 'floating')
    np.testing.assert_allclose(physics.inertias, [2.0 * 0.36 / 12, 3.0 * 1.44 / 12])


FLOATER = dict(UNEQUAL_SWIMMER, **{
    'chain.link_masses': [1.0, 2.0, 1.5],
    'chain.link_inertias': [0.05, 0.2, 0.08],
    'physics.model': 'floating',
})


def _link_tensors(config):
    """
    Return each link's (T_xx, T_yy, T_thth) in its medial frame ``(N, 3)``: mass, added mass.

    The added mass is Lamb's, written here again (not the model's function).
    """
    physics, lengths = config.physics.model, config.chain.link_lengths
    m, inertia = physics.masses, physics.inertias
    rho = physics.fluid_density
    a = lengths / 2
    b = physics.aspect_ratio * a
    return np.stack([m + rho * np.pi * b * b, m + rho * np.pi * a * a,
                     inertia + rho * np.pi * (a * a - b * b) ** 2 / 8], axis=-1)


def _momentum_from_world_poses(config, result, steps):
    """
    Return the total linear and angular momentum (about the world origin) at step midpoints.

    Link velocities are central differences of the integrated world poses of their
    medial points (the centres of mass): independent of A.  Each link's momentum is its
    tensor times its body velocity, turned into the world, with the moment of its
    linear part about the origin; in an ideal fluid this is the links' and the fluid's.
    """
    T = _link_tensors(config)                                     # (N, 3)
    poses = result.links                                          # (K + 1, N, 3)
    dt = np.diff(result.t)[:, None]
    middle = 0.5 * (poses[1:] + poses[:-1])
    v = np.diff(poses[..., :2], axis=0) / dt[..., None]           # (K, N, 2) world
    omega = np.diff(np.unwrap(poses[..., 2], axis=0), axis=0) / dt
    c, s = np.cos(middle[..., 2]), np.sin(middle[..., 2])
    v_x, v_y = c * v[..., 0] + s * v[..., 1], -s * v[..., 0] + c * v[..., 1]   # body frame
    p_x, p_y = T[:, 0] * v_x, T[:, 1] * v_y
    world_x, world_y = c * p_x - s * p_y, s * p_x + c * p_y
    x, y = middle[..., 0], middle[..., 1]
    linear = np.stack([world_x.sum(axis=1), world_y.sum(axis=1)], axis=-1)
    angular = np.sum(T[:, 2] * omega + x * world_y - y * world_x, axis=1)
    scale = np.sum(np.abs(world_x) + np.abs(world_y), axis=1).max()
    scale_angular = np.sum(np.abs(T[:, 2] * omega) + np.abs(x * world_y) + np.abs(y * world_x),
                           axis=1).max()
    return linear, angular, scale, scale_angular


FLUID = {'physics.model': 'perfect_fluid', 'physics.fluid_density': 3.0,
         'physics.link_aspect_ratio': [0.2, 0.5, 0.3]}


@pytest.mark.parametrize('extra', [{}, FLUID])
def test_inertial_chains_keep_zero_momentum_along_a_gait_and_turn_round(extra):
    config = build_config(dict(FLOATER, **extra))
    gait = ellipse(2, (0.9, 0.6), (0.5, 0.3), 0.0, 0.5)
    steps = 4000
    result = swim(config, gait, cycles=2, steps=steps)
    linear, angular, scale, scale_angular = _momentum_from_world_poses(config, result, steps)
    # Finite differences of a second-order integration: O(dt^2) of the momentum scale.
    assert np.abs(linear).max() < 1e-5 * scale
    assert np.abs(angular).max() < 1e-5 * scale_angular
    # The point of the model: a shape loop at zero momentum turns the body round,
    # while its centre of mass stays put.  (Not a loop centred on the straight shape:
    # A_theta(-r) = A_theta(r) for this chain, and such a loop's rotation cancels.)
    turn = result.displacements[:, 2]
    assert np.all(np.abs(turn) > 1e-2)
    np.testing.assert_allclose(turn[0], turn[1], rtol=1e-6)
    if config.physics.name == 'floating':
        masses = config.physics.model.masses
        com = np.sum(masses[:, None] * result.links[..., :2], axis=1) / np.sum(masses)
        assert np.abs(com - com[0]).max() < 1e-6


def test_momentum_check_catches_a_wrong_connection(monkeypatch):
    # The same check with A's rotation row halved: the momentum is no longer zero.
    config = build_config(FLOATER)
    connection = config.physics.connection
    original = type(connection).metric

    def wrong(self, r):
        A, M = original(self, r)
        A = A.copy()
        A[..., 2, :] *= 0.5
        return A, M
    monkeypatch.setattr(type(connection), 'metric', wrong)
    result = swim(config, ellipse(2, (0.9, 0.6), (0.5, 0.3), 0.0, 0.5), cycles=1, steps=2000)
    linear, angular, scale, scale_angular = _momentum_from_world_poses(config, result, 2000)
    assert np.abs(angular).max() > 1e-2 * scale_angular


# -- perfect_fluid -----------------------------------------------------------

def _random_fluid_chain(rng, N, b):
    desc = ref.random_chain(rng, N, 'mobile', base_link=b)
    return Chain.from_description(**desc), rng.uniform(0.05, 1.0, N)


@pytest.mark.parametrize('N, b, seed', [(2, 1, 11), (3, 1, 12), (5, 2, 13), (7, 0, 14)])
def test_perfect_fluid_locked_inertia_is_symmetric_positive_definite(N, b, seed):
    rng = np.random.default_rng(seed)
    chain, ratio = _random_fluid_chain(rng, N, b)
    physics = physics_of(chain, 'perfect_fluid', fluid_density=7.0,
                         link_aspect_ratio=ratio.tolist())
    r = ref.random_joints(rng, chain.joint_types, size=(20,))
    M = inertial.locked_inertia(chain, physics, r)
    np.testing.assert_allclose(M, np.swapaxes(M, -1, -2), atol=1e-12 * np.abs(M).max())
    assert np.all(np.linalg.eigvalsh(M) > 0.0)
    A, M_r = physics.connection(chain).metric(r)
    np.testing.assert_allclose(A, inertial.local_connection(chain, physics, r), atol=1e-12)
    np.testing.assert_allclose(M_r, inertial.shape_metric(chain, physics, r),
                               atol=1e-12 * np.abs(M_r).max())
    assert np.all(np.linalg.eigvalsh(M_r) > 0.0)


def test_perfect_fluid_tends_to_floating_as_the_density_vanishes():
    rng = np.random.default_rng(21)
    chain, ratio = _random_fluid_chain(rng, 4, 1)
    r = ref.random_joints(rng, chain.joint_types, size=(10,))
    floating = physics_of(chain, 'floating').connection(chain).metric(r)
    for density in (1e-6, 1e-9):
        fluid = physics_of(chain, 'perfect_fluid', fluid_density=density,
                           link_aspect_ratio=ratio.tolist()).connection(chain).metric(r)
        for got, want in zip(fluid, floating):
            # The added mass is linear in rho: the difference shrinks with it.
            assert np.abs(got - want).max() < 100 * density * max(1.0, np.abs(want).max())
    heavy = physics_of(chain, 'perfect_fluid', fluid_density=1.0,
                       link_aspect_ratio=ratio.tolist()).connection(chain).metric(r)
    assert np.abs(heavy[0] - floating[0]).max() > 1e-3


def _panel_added_mass(a, b, density, panels=400):
    """
    Return the added mass (m_11, m_22, m_66) of an ellipse by a source-panel method.

    The Neumann problem d phi_k / dn = n_k (n_3 = x n_y - y n_x) outside the ellipse is
    solved with constant-strength source panels; m_kk = -rho int phi_k n_k ds with n the
    body's outward normal (the fluid's kinetic energy, 1/2 m_kk for unit velocity).
    Independent of Lamb's closed form; first order in the panel size.
    """
    s = np.linspace(0.0, 2.0 * np.pi, panels + 1)
    ends = np.stack([a * np.cos(s), b * np.sin(s)], axis=-1)
    start, stop = ends[:-1], ends[1:]
    mid = 0.5 * (start + stop)
    tangent = stop - start
    length = np.hypot(tangent[:, 0], tangent[:, 1])
    tangent /= length[:, None]
    normal = np.stack([tangent[:, 1], -tangent[:, 0]], axis=-1)     # outward (ccw boundary)
    # Influence of panel j (unit strength) at midpoint i: potential and normal velocity,
    # by Gauss-Legendre quadrature along the panel (the self term analytically).
    nodes, weights = np.polynomial.legendre.leggauss(8)
    points = (0.5 * (start + stop))[None, :, :] + 0.5 * nodes[:, None, None] * (
        stop - start)[None, :, :]                                   # (8, P, 2)
    d = mid[None, :, None, :] - points[:, None, :, :]               # (8, i, j, 2)
    rho2 = np.sum(d * d, axis=-1)
    w = 0.5 * weights[:, None, None] * length[None, None, :]
    with np.errstate(divide='ignore', invalid='ignore'):
        phi = np.sum(w * np.log(np.sqrt(rho2)) / (2 * np.pi), axis=0)
        grad = np.sum(w[..., None] * d / rho2[..., None] / (2 * np.pi), axis=0)
    normal_velocity = np.einsum('ijk,ik->ij', grad, normal)
    half = length / 2
    idx = np.arange(panels)
    normal_velocity[idx, idx] = 0.5
    phi[idx, idx] = (2 * half * (np.log(half) - 1.0)) / (2 * np.pi)
    rhs = np.stack([normal[:, 0], normal[:, 1],
                    mid[:, 0] * normal[:, 1] - mid[:, 1] * normal[:, 0]], axis=-1)
    sigma = np.linalg.solve(normal_velocity, rhs)
    potential = phi @ sigma                                         # (P, 3)
    return -density * np.sum(potential * rhs * length[:, None], axis=0)


def test_one_ellipse_has_lambs_added_mass():
    # A one-link chain: M is the link's own inertia plus its added mass, no joint.
    a, b, rho, m, inertia = 0.75, 0.3, 3.0, 1.2, 0.07
    chain = Chain.from_description(['fish'], [2 * a], [], link_masses=[m])
    physics = physics_of(chain, 'perfect_fluid', link_inertias=[inertia], fluid_density=rho,
                         link_aspect_ratio=b / a)
    M = inertial.locked_inertia(chain, physics, np.zeros(0))
    lamb = np.diag([m + rho * math.pi * b * b, m + rho * math.pi * a * a,
                    inertia + rho * math.pi * (a * a - b * b) ** 2 / 8])
    np.testing.assert_allclose(M, lamb, rtol=1e-15, atol=1e-15)
    panels = _panel_added_mass(a, b, rho)
    np.testing.assert_allclose(np.diag(M) - [m, m, inertia], panels, rtol=2e-2)


def test_the_panel_method_would_catch_sysplotters_rotational_term():
    a, b, rho = 0.75, 0.3, 3.0
    panels = _panel_added_mass(a, b, rho)
    sysplotter = rho * (a * a - b * b) ** 2
    assert abs(sysplotter - panels[2]) > 0.5 * panels[2]


# -- wheeled -----------------------------------------------------------------

def _snake(lengths=(1.0, 1.0, 1.0), base_link=1):
    return Chain.from_description(['tail', 'middle', 'head'], list(lengths),
                                  ['alpha1', 'alpha2'], base_link=base_link)


@pytest.mark.parametrize('N, wheels, seed', [(3, ['l0', 'l1', 'l2'], 31),
                                             (5, ['l0', 'l2', 'l4'], 32),
                                             (6, ['l5', 'l1', 'l3'], 33)])
def test_wheeled_medial_frames_do_not_slip(N, wheels, seed):
    rng = np.random.default_rng(seed)
    # Two prismatic joints would keep three links parallel: always singular.
    desc = ref.random_chain(rng, N, 'mobile', all_types='revolute' if N == 3 else None)
    desc['link_names'] = [f'l{i}' for i in range(N)]
    chain = Chain.from_description(**desc)
    physics = physics_of(chain, 'wheeled', wheels=wheels)
    connection = physics.connection(chain)
    checked = 0
    for _ in range(40):
        r = ref.random_joints(rng, desc['joint_types'])
        r_dot = rng.normal(size=chain.n)
        try:
            rows = connection.local_connection_one(r.tolist())
        except SingularShape:
            continue
        A = np.array(rows)
        xi_b = -A @ r_dot
        lateral = chain.body_velocities(r, r_dot, xi_b).g[list(physics.links), 1]
        scale = np.abs(chain.body_velocities(r, r_dot, xi_b).g).max()
        assert np.abs(lateral).max() <= 1e-12 * max(1.0, scale)
        np.testing.assert_allclose(connection.local_connection(r), A,
                                   atol=1e-12 * max(1.0, np.abs(A).max()))
        np.testing.assert_allclose(wheeled.local_connection(chain, physics, r), A,
                                   atol=1e-12 * max(1.0, np.abs(A).max()))
        checked += 1
    assert checked > 20


def _sympy_snake_connection(lengths):
    """
    Return A(alpha1, alpha2) of the three-link kinematic snake, derived by sympy.

    Base: the middle link's medial frame at (x, y, theta) in the world.  The link
    headings are theta - alpha1, theta, theta + alpha2; each medial point's world
    velocity is the time derivative of its position, and a wheel there cannot
    move across its link.  Solve the three constraints for the body velocity.
    """
    sp = pytest.importorskip('sympy')
    t = sp.symbols('t')
    L1, L2, L3 = (sp.Rational(str(v)) for v in lengths)
    x, y, theta, a1, a2 = (sp.Function(name)(t) for name in ('x', 'y', 'theta', 'a1', 'a2'))

    def along(angle, length):
        return sp.Matrix([sp.cos(angle), sp.sin(angle)]) * length

    g2 = sp.Matrix([x, y])
    g1 = g2 - along(theta, L2 / 2) - along(theta - a1, L1 / 2)
    g3 = g2 + along(theta, L2 / 2) + along(theta + a2, L3 / 2)
    v_x, v_y, omega, r1, r2 = sp.symbols('v_x v_y omega r1 r2')
    R = sp.Matrix([[sp.cos(theta), -sp.sin(theta)], [sp.sin(theta), sp.cos(theta)]])
    world = R * sp.Matrix([v_x, v_y])
    rates = {sp.Derivative(x, t): world[0], sp.Derivative(y, t): world[1],
             sp.Derivative(theta, t): omega, sp.Derivative(a1, t): r1,
             sp.Derivative(a2, t): r2}
    constraints = []
    for g, heading in ((g1, theta - a1), (g2, theta), (g3, theta + a2)):
        velocity = g.diff(t).subs(rates)
        constraints.append(sp.simplify(-sp.sin(heading) * velocity[0]
                                       + sp.cos(heading) * velocity[1]))
    solution = sp.solve(constraints, [v_x, v_y, omega], dict=True)[0]
    A = sp.Matrix([[-sp.diff(solution[v], rate) for rate in (r1, r2)]
                   for v in (v_x, v_y, omega)])
    alpha1, alpha2 = sp.symbols('alpha1 alpha2')
    A = sp.simplify(A.subs({a1: alpha1, a2: alpha2, theta: 0}))
    return A, sp.lambdify((alpha1, alpha2), A, 'numpy')


@pytest.mark.parametrize('lengths', [(1.0, 1.0, 1.0), (0.5, 0.8, 0.6)])
def test_kinematic_snake_connection_is_the_sympy_closed_form(lengths):
    symbolic, closed_form = _sympy_snake_connection(lengths)
    chain = _snake(lengths)
    connection = physics_of(chain, 'wheeled', wheels=['tail', 'middle', 'head']).connection(
        chain)
    rng = np.random.default_rng(41)
    for r in rng.uniform(-1.5, 1.5, size=(30, 2)):
        try:
            rows = connection.local_connection_one(r.tolist())
        except SingularShape:
            continue
        expected = np.array(closed_form(*r), dtype=float)
        np.testing.assert_allclose(rows, expected, rtol=1e-10,
                                   atol=1e-12 * max(1.0, np.abs(expected).max()))
    if lengths == (1.0, 1.0, 1.0):
        # The classical result for equal links: the rotation row, (sin a1 - sin a2 ...) /
        # D with D vanishing on a1 = a2 (the axles meet in one point: the snake on a circle).
        import sympy as sp
        alpha1, alpha2 = sp.symbols('alpha1 alpha2')
        denominator = sp.denom(sp.together(symbolic[2, 0]))
        assert sp.simplify(denominator.subs(alpha2, alpha1)) == 0


def test_singular_snake_shapes_are_refused_with_their_condition_number():
    chain = _snake()
    connection = physics_of(chain, 'wheeled', wheels=['tail', 'middle', 'head']).connection(
        chain)
    for r in ([0.0, 0.0], [0.4, 0.4], [0.3 + 1e-9, 0.3]):
        with pytest.raises(SingularShape, match=r'condition number (inf|[0-9.e+]+) > 1e\+06'):
            connection.local_connection_one(r)
        A = connection.local_connection(np.array(r))
        assert np.all(np.isnan(A))
    # The condition number of the fast path is numpy's of the same scaled matrix.
    r = np.array([[0.7, -0.2], [0.3, 0.31], [1.0, 0.2]])
    _, condition = connection.local_connection_and_condition(r)
    physics = connection.wheels
    expected = wheeled.condition_number(chain, wheeled.constraint_matrix(chain, physics, r)[
        ..., :3])
    np.testing.assert_allclose(condition, expected, rtol=1e-8)


# -- every model: the body frame -----------------------------------------------

@pytest.mark.parametrize('model, options', [
    ('floating', {}),
    ('perfect_fluid', {'fluid_density': 2.0, 'link_aspect_ratio': [0.2, 0.5, 1.0]}),
    ('wheeled', {'wheels': ['tail', 'middle', 'head']}),
])
def test_connection_in_a_body_frame_gives_the_body_frames_velocity(model, options):
    # xi_beta = -A_beta r_dot must be the velocity of beta(r) by finite differences of
    # its world pose along the motion xi_b = -A r_dot.
    chain = _snake((0.5, 0.8, 0.6))
    connection = physics_of(chain, model, **options).connection(chain)
    frame = BodyFrame.from_description(chain, 'com_mean')
    r, r_dot, eps = np.array([0.7, -0.3]), np.array([0.4, 0.9]), 1e-5

    def world_beta(s, steps=8):
        # beta's world pose after time s from g_b = identity: the reconstruction equation
        # g_b' = g_b xi_b by midpoint exponentials (error O(s h^2), far below the FD's).
        g_b, h = np.zeros(3), s / steps
        for k in range(steps):
            r_mid = r + (k + 0.5) * h * r_dot
            xi_b = -np.array(connection.local_connection_one(r_mid.tolist())) @ r_dot
            g_b = se2.compose(g_b, se2.exp(xi_b * h))
        return se2.compose(g_b, frame.beta(r + s * r_dot))
    # relative(a, b) = b^-1 a: beta(-eps)^-1 beta(eps) = exp(2 eps xi_beta) + O(eps^3).
    xi_fd = se2.log(se2.relative(world_beta(eps), world_beta(-eps))) / (2 * eps)
    A_beta = connection.in_body_frame(frame, r)
    np.testing.assert_allclose(-A_beta @ r_dot, xi_fd, atol=1e-8)


# -- every model: the fast path is the readable formulation on random chains -----

@PROPERTY_SETTINGS
@given(chains(max_links=12), st.sampled_from(['floating', 'perfect_fluid', 'wheeled']),
       st.integers(0, 2 ** 32 - 1))
def test_fast_paths_equal_the_readable_models(drawn, model, seed):
    desc, r, _, _ = drawn
    least = 3 if model == 'wheeled' else 1
    assume(desc['base'] == 'mobile' and len(desc['link_names']) >= least)
    chain = Chain.from_description(**desc)
    rng = np.random.default_rng(seed)
    N = chain.N
    if model == 'wheeled':
        wheels = sorted(rng.choice(N, 3, replace=False).tolist())
        physics = physics_of(chain, model, wheels=[chain.link_names[i] for i in wheels])
        readable = wheeled.local_connection
    else:
        physics = physics_of(chain, model, link_inertias=rng.uniform(0.01, 1.0, N).tolist(),
                             fluid_density=float(rng.uniform(0.1, 50.0)),
                             link_aspect_ratio=rng.uniform(0.05, 1.0, N).tolist())
        readable = inertial.local_connection
    connection = physics.connection(chain)
    if model == 'wheeled':
        try:
            one = np.array(connection.local_connection_one(r.tolist()))
        except SingularShape:
            assume(False)
    else:
        one = np.array(connection.local_connection_one(r.tolist()))
    expected = readable(chain, physics, r)
    scale = max(1.0, np.abs(expected).max(initial=0.0))
    condition = 1.0
    if model == 'wheeled':
        condition = float(wheeled.condition_number(
            chain, wheeled.constraint_matrix(chain, physics, r)[:, :3]))
    tolerance = 1e-13 * scale * condition
    np.testing.assert_allclose(one, expected, atol=tolerance)
    np.testing.assert_allclose(connection.local_connection(r), expected, atol=tolerance)
    if model != 'wheeled':
        _, M_r = connection.metric(r)
        np.testing.assert_allclose(M_r, inertial.shape_metric(chain, physics, r),
                                   atol=1e-12 * max(1.0, np.abs(M_r).max(initial=0.0)))

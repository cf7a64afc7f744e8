"""
Constraint curvature (planar_kinematics.locomotion.curvature).

Expected values come from outside the code under test: central finite
differences of the fast connection (``Connection``) and of A_beta, the commutator
of hat matrices written here, and Stokes' theorem: the net displacement of a
small circle integrated with the reconstruction equation (locomotion.swim)
against the curvature integrated over the disc it encloses.
"""

import numpy as np
from planar_kinematics.locomotion.connection import Connection, connection_in_body_frame, MODELS
from planar_kinematics.locomotion.curvature import constraint_curvature, lie_bracket
from planar_kinematics.locomotion.gait import ellipse
from planar_kinematics.locomotion.swim import swim
from planar_kinematics.pipeline.config.parameters import build_config
import pytest

from support.reference_kinematics import hat, vee
from support.swimmers import swimmer_config, swimmer_values

RNG = np.random.default_rng(18)
H = 1e-6      # central differences: truncation ~ H^2, rounding ~ 1e-16 / H


def _central(fn, r, n):
    """Return [d fn / d r_j for j] stacked on axis -3 (fn returns (..., 3, n))."""
    columns = []
    for j in range(n):
        e = np.zeros(n)
        e[j] = H
        columns.append((fn(r + e) - fn(r - e)) / (2.0 * H))
    return np.stack(columns, axis=-3)


CHAINS = [((1.0, 1.0, 1.0), 1, None), ((0.7, 1.3, 0.9, 1.1, 0.6), 2, None),
          ((0.7, 1.3, 0.9, 1.1, 0.6), 0, None), ((0.8, 1.2, 1.0, 0.9), 3, None),
          ((0.8, 1.2, 1.0, 0.9), 1, ['revolute', 'prismatic', 'revolute'])]


@pytest.mark.parametrize('lengths, base_link, types', CHAINS)
def test_connection_derivative_is_the_derivative_of_the_connection(lengths, base_link, types):
    config = swimmer_config(lengths, base_link, types=types)
    n = config.chain.n
    r = RNG.uniform(-1.2, 1.2, (5, n))
    fast = Connection(config.chain, config.physics.drag)
    A, dA = fast.derivative(r)[:2]
    np.testing.assert_allclose(A, fast.local_connection(r), atol=1e-14)
    expected = _central(fast.local_connection, r, n)
    np.testing.assert_allclose(dA, expected, atol=1e-8 * np.abs(expected).max())


def test_lie_bracket_is_the_commutator_of_hat_matrices():
    for a, b in RNG.normal(size=(10, 2, 3)):
        expected = vee(hat(a) @ hat(b) - hat(b) @ hat(a))
        np.testing.assert_allclose(lie_bracket(a, b), expected, atol=1e-15)
    np.testing.assert_allclose(lie_bracket([1.0, 2.0, 3.0], [4.0, 5.0, 6.0]),
                               [6 * 2 - 3 * 5, 3 * 4 - 6 * 1, 0.0])


@pytest.mark.parametrize('kind', ['centered', 'com_mean', 'link'])
@pytest.mark.parametrize('lengths, base_link, types', CHAINS[:2])
def test_curvature_is_the_formula_applied_to_A_beta(kind, lengths, base_link, types):
    """D(-A_beta)_ij = -(dA_j/dr_i - dA_i/dr_j) + [A_i, A_j], all in beta."""
    config = swimmer_config(lengths, base_link, kind, types)
    n = config.chain.n
    r = RNG.uniform(-1.2, 1.2, (4, n))
    fast = Connection(config.chain, config.physics.drag)

    def A_beta(r):
        return connection_in_body_frame(config.body_frame.frame, r, fast.local_connection(r))

    A, F = constraint_curvature(config, r)
    np.testing.assert_allclose(A, A_beta(r), atol=1e-13)
    dA = _central(A_beta, r, n)                           # (..., i, 3, j): dA_j / dr_i
    expected = np.zeros_like(F)
    for i in range(n):
        for j in range(n):
            expected[..., :, i, j] = (-(dA[..., i, :, j] - dA[..., j, :, i])
                                      + lie_bracket(A[..., :, i], A[..., :, j]))
    np.testing.assert_allclose(F, expected, atol=1e-8 * np.abs(expected).max())
    np.testing.assert_allclose(F, -np.swapaxes(F, -1, -2), atol=1e-15)


def test_curvature_in_a_min_perturbation_frame_is_the_formula_within_a_cell():
    """The tabulated frame: exact for its interpolant inside the cells (faces avoided)."""
    config = swimmer_config(kind='min_perturbation')
    r = np.random.default_rng(9).uniform(-0.9, 0.9, (6, 2))
    fast = Connection(config.chain, config.physics.drag)

    def A_beta(r):
        return connection_in_body_frame(config.body_frame.frame, r, fast.local_connection(r))

    A, F = constraint_curvature(config, r)
    dA = _central(A_beta, r, 2)
    expected = -(dA[..., 0, :, 1] - dA[..., 1, :, 0]) + lie_bracket(A[..., :, 0], A[..., :, 1])
    np.testing.assert_allclose(F[..., :, 0, 1], expected, atol=1e-7)


def _disc_integral(config, centre, radius):
    """Integrate the (r1 -> r2) height functions over a disc: Gauss-Legendre x uniform angle."""
    x, w = np.polynomial.legendre.leggauss(8)
    rho, w_rho = radius * (x + 1.0) / 2.0, w * radius / 2.0
    phi = np.linspace(0.0, 2.0 * np.pi, 32, endpoint=False)
    R, P = np.meshgrid(rho, phi, indexing='ij')
    r = np.stack([centre[0] + R * np.cos(P), centre[1] + R * np.sin(P)], axis=-1)
    _, F = constraint_curvature(config, r)
    return np.einsum('ija,ij,i->a', F[..., :, 0, 1], R, w_rho) * (2.0 * np.pi / len(phi))


INERTIAL = pytest.mark.skipif('floating' not in MODELS, reason='no floating model here')


@pytest.mark.parametrize('model, steps', [('viscous', 400), pytest.param(
    'floating', 4000, marks=INERTIAL)])
@pytest.mark.parametrize('kind', ['centered', 'com_mean'])
def test_small_loop_displacement_is_the_curvature_over_the_disc(kind, model, steps):
    """
    Stokes: a circle of radius 0.02 traced r1 -> r2 moves beta by the disc's curvature.

    The floating chain's translations per loop are ~1e-8 (its centre of mass stays put),
    differences of much larger motions: 4000 steps keep the integration error below 1 %.
    """
    values = swimmer_values((1.0, 0.8, 1.2), kind=kind)
    values['physics.model'] = model
    config = build_config(values)
    rng = np.random.default_rng(7)
    for centre in rng.uniform(-1.5, 1.5, (10, 2)):
        loop = ellipse(2, (0.02, 0.02), list(centre))     # counter-clockwise in (r1, r2)
        moved = swim(config, loop, steps=steps).displacements[0]
        stokes = _disc_integral(config, centre, 0.02)
        assert np.linalg.norm(moved - stokes) <= 0.02 * np.linalg.norm(moved), (centre, moved,
                                                                                stokes)

"""
The virtual chassis (planar_kinematics.core.principal_axes) against independent routes.

beta against an SVD of the mass-weighted medial points from the reference forward
kinematics (matrix products written in the tests' support), its spatial Jacobian
against central differences of beta, theta's continuity along random smooth shape
paths clear of the undefined sets, and both undefined cases: a regular polygon
(isotropic moment) and a U (ends across the major axis).
"""

import math

import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.body_frame import body_velocities, BodyFrame, UndefinedFrame
from planar_kinematics.core.chain import Chain
from planar_kinematics.core.principal_axes import (chassis, ISOTROPY_LIMIT, PrincipalAxes,
                                                   SIGN_LIMIT)
import pytest
from scipy.optimize import brentq
from support.reference_kinematics import expm, frames, hat, inv, log_near_identity, mat, vee, xyt

RNG = np.random.default_rng(20)


def _chain(lengths, masses=None, base_link=None):
    N = len(lengths)
    return Chain.from_description([f'l{i}' for i in range(N)], list(lengths),
                                  [f'j{i}' for i in range(N - 1)], link_masses=masses,
                                  base_link=base_link)


def _svd_beta(chain, r):
    """Return (x, y, theta) from an SVD of sqrt(w) (p_i - c), with the tail-to-head sign."""
    _, g, _ = frames(chain.link_lengths, chain.joint_types, 'mobile', chain.base_link, None, r)
    p = g[..., :2, 2]                                                # (N, 2)
    w = chain.link_masses / chain.link_masses.sum()
    c = w @ p
    _, _, Vt = np.linalg.svd(np.sqrt(w)[:, None] * (p - c))
    axis = Vt[0] if Vt[0] @ (p[-1] - p[0]) > 0 else -Vt[0]
    return np.array([c[0], c[1], math.atan2(axis[1], axis[0])])


CHAINS = [((1.0, 1.0, 1.0), None, 1), ((0.5, 0.8, 1.1, 0.7, 0.9), (1.0, 2.0, 0.5, 1.5, 1.0), 2),
          ((0.3,) * 10, None, 0)]


@pytest.mark.parametrize('lengths, masses, base_link', CHAINS)
def test_beta_is_the_svd_of_the_medial_points(lengths, masses, base_link):
    chain = _chain(lengths, masses, base_link)
    axes = PrincipalAxes(chain)
    checked = 0
    for r in RNG.uniform(-1.0, 1.0, (30, chain.n)):
        if not axes.defined(r):
            continue
        beta, expected = axes.beta(r), _svd_beta(chain, r)
        np.testing.assert_allclose(beta[:2], expected[:2], atol=1e-12)
        assert abs(math.remainder(beta[2] - expected[2], 2 * math.pi)) < 1e-9
        checked += 1
    assert checked >= 20


@pytest.mark.parametrize('lengths, masses, base_link', CHAINS)
def test_spatial_jacobian_is_the_derivative_of_beta(lengths, masses, base_link):
    """The derivative d beta / d r = T_e R_beta S (as in BodyFrame): central differences."""
    chain = _chain(lengths, masses, base_link)
    axes = PrincipalAxes(chain)
    r = RNG.uniform(-1.0, 1.0, (8, chain.n))
    r = r[axes.defined(r)]
    beta, S = axes.spatial_jacobian(r)
    np.testing.assert_allclose(beta, axes.beta(r), atol=1e-15)
    h = 1e-6
    for j in range(chain.n):
        e = np.zeros(chain.n)
        e[j] = h
        difference = axes.beta(r + e) - axes.beta(r - e)
        difference[:, 2] = np.remainder(difference[:, 2] + math.pi, 2 * math.pi) - math.pi
        d = difference / (2 * h)
        np.testing.assert_allclose((se2.T_eR_g(beta) @ S)[..., j], d, atol=1e-7)


def test_theta_is_continuous_along_paths_clear_of_the_undefined_shapes():
    chain = _chain((0.5, 0.8, 1.1, 0.7, 0.9), (1.0, 2.0, 0.5, 1.5, 1.0), 2)
    axes = PrincipalAxes(chain)
    t = np.linspace(0.0, 1.0, 2001)
    paths = 0
    for _ in range(20):
        a, phase = RNG.uniform(-1.0, 1.0, (2, 3, chain.n))
        r = sum(a[k] * np.sin(2 * np.pi * (k + 1) * t[:, None] + phase[k]) for k in range(3))
        isotropy, sign = axes.conditioning(r)
        if isotropy.min() < 10 * ISOTROPY_LIMIT or sign.min() < 10 * SIGN_LIMIT:
            continue
        theta = axes.beta(r)[:, 2]
        steps = np.abs(np.remainder(np.diff(theta) + np.pi, 2 * np.pi) - np.pi)
        assert steps.max() < 0.05, steps.max()
        paths += 1
    assert paths >= 5


def test_a_regular_polygon_has_no_orientation():
    """Six equal links turned by 2 pi / 6 each close into a hexagon: isotropic moment."""
    chain = _chain((1.0,) * 6, None, 2)
    axes = PrincipalAxes(chain)
    hexagon = np.full(chain.n, 2 * np.pi / 6)
    isotropy, _ = axes.conditioning(hexagon)
    assert isotropy < 1e-12 and not axes.defined(hexagon)
    near = hexagon + 1e-5 * RNG.normal(size=chain.n)
    assert not axes.defined(near)
    assert axes.defined(hexagon * 0.5)


def test_a_u_has_no_sign():
    """Long arms along x joined across: the ends' difference is perpendicular to the major axis."""
    chain = _chain((3.0, 1.0, 3.0), (1.0, 1.0, 1.0), 1)
    axes = PrincipalAxes(chain)
    u_shape = np.array([np.pi / 2, np.pi / 2])
    isotropy, sign = axes.conditioning(u_shape)
    assert isotropy > 0.1 and sign < 1e-12 and not axes.defined(u_shape)
    assert not axes.defined(u_shape + [1e-5, -1e-5])
    assert axes.defined(u_shape + [0.2, -0.1])


def test_a_rigid_motion_of_the_points_is_the_chassis_spatial_velocity():
    """Point velocities v + i omega p_i of a rigid motion give the spatial velocity (v, omega)."""
    weights = np.array([0.1, 0.3, 0.2, 0.4])
    p = RNG.normal(size=(5, 4)) + 1j * RNG.normal(size=(5, 4))
    v = RNG.normal(size=5) + 1j * RNG.normal(size=5)
    omega = RNG.normal(size=5)
    *_, v_beta, omega_beta = chassis(p, weights, v[:, None] + 1j * omega[:, None] * p)
    np.testing.assert_allclose(omega_beta, omega, atol=1e-12)
    np.testing.assert_allclose(v_beta, v, atol=1e-12)


# -- as body_frame.type principal_axes ------------------------------------------------

OFFSET = (0.05, 0.1, -0.4)


def _frame(chain, offset=(0.0, 0.0, 0.0)):
    return BodyFrame.from_description(chain, 'principal_axes', offset=offset)


@pytest.mark.parametrize('lengths, masses, base_link', CHAINS)
def test_the_body_frame_kind_is_the_svd_frame_with_its_offset(lengths, masses, base_link):
    """The kind's beta (batch and per-message paths) is the SVD frame composed with the offset."""
    chain = _chain(lengths, masses, base_link)
    frame, axes = _frame(chain, OFFSET), PrincipalAxes(chain)
    checked = 0
    for r in RNG.uniform(-1.0, 1.0, (12, chain.n)):
        if not axes.defined(r):
            continue
        expected = xyt(mat(_svd_beta(chain, r)) @ mat(OFFSET))
        state = frame.state(r.tolist(), [0.0] * chain.n)
        for beta in (frame.beta(r), state.beta_pose()):
            np.testing.assert_allclose(beta[:2], expected[:2], atol=1e-12)
            assert abs(math.remainder(beta[2] - expected[2], 2 * math.pi)) < 1e-9
        checked += 1
    assert checked >= 8


@pytest.mark.parametrize('input_frame', ['base', 'body'])
@pytest.mark.parametrize('lengths, masses, base_link', CHAINS)
def test_xi_beta_is_the_rate_of_beta_along_the_motion(lengths, masses, base_link, input_frame):
    """
    World beta(t) = exp(t xi_b) b(r + t r_dot), b from the SVD: xi_beta by central differences.

    With input_frame body the input is that xi_beta, and the links' twists must be
    those of the base input xi_b.
    """
    chain = _chain(lengths, masses, base_link)
    frame, axes = _frame(chain, OFFSET), PrincipalAxes(chain)
    h = 1e-5
    checked = 0
    for _ in range(6):
        r, r_dot, xi_b = RNG.uniform(-1, 1, chain.n), RNG.normal(size=chain.n), RNG.normal(size=3)
        if not axes.defined(r):
            continue

        def world(t):
            return (expm(hat(xi_b * t)) @ mat(_svd_beta(chain, r + t * r_dot))
                    @ mat(OFFSET))

        expected = vee(log_near_identity(inv(world(-h)) @ world(h))) / (2 * h)
        links_base, xi_beta = frame.update(r.tolist(), r_dot.tolist(), xi_b.tolist())
        np.testing.assert_allclose(xi_beta, expected, atol=1e-8)
        _, batch = body_velocities(frame, r, r_dot, xi_b)
        np.testing.assert_allclose(batch, expected, atol=1e-8)
        if input_frame == 'body':
            links, xi_out = frame.update(r.tolist(), r_dot.tolist(), expected.tolist(), 'body')
            np.testing.assert_allclose(xi_out, expected, atol=1e-12)
            np.testing.assert_allclose(links['medial'], links_base['medial'], atol=1e-7)
            np.testing.assert_allclose(
                frame.xi_b_from_xi_beta(r, r_dot, expected), xi_b, atol=1e-7)
        checked += 1
    assert checked >= 3


def test_theta_of_the_kind_is_continuous_along_paths_clear_of_the_undefined_shapes():
    """The per-message path along random smooth paths: steps of theta (mod 2 pi) stay small."""
    chain = _chain((0.5, 0.8, 1.1, 0.7, 0.9), (1.0, 2.0, 0.5, 1.5, 1.0), 2)
    frame, axes = _frame(chain, OFFSET), PrincipalAxes(chain)
    t = np.linspace(0.0, 1.0, 1001)
    paths = 0
    for _ in range(20):
        a, phase = RNG.uniform(-1.0, 1.0, (2, 2, chain.n))
        r = sum(a[k] * np.sin(2 * np.pi * (k + 1) * t[:, None] + phase[k]) for k in range(2))
        isotropy, sign = axes.conditioning(r)
        if isotropy.min() < 10 * ISOTROPY_LIMIT or sign.min() < 10 * SIGN_LIMIT:
            continue
        theta = [frame.state(q, [0.0] * chain.n).beta[1] for q in r.tolist()]
        steps = np.abs(np.remainder(np.diff(theta) + np.pi, 2 * np.pi) - np.pi)
        assert steps.max() < 0.05, steps.max()
        paths += 1
    assert paths >= 5


def _svd_conditioning(chain, r):
    """Return (|Q| / tr S, |s| / length) from an SVD of sqrt(w) (p_i - c): (s1^2 - s2^2) / sum."""
    _, g, _ = frames(chain.link_lengths, chain.joint_types, 'mobile', chain.base_link, None,
                     np.asarray(r, dtype=float))
    p = g[..., :2, 2]
    w = chain.link_masses / chain.link_masses.sum()
    _, sigma, Vt = np.linalg.svd(np.sqrt(w)[:, None] * (p - w @ p))
    return ((sigma[0] ** 2 - sigma[1] ** 2) / (sigma @ sigma),
            abs(Vt[0] @ (p[-1] - p[0])) / chain.link_lengths.sum())


def _shape_at(chain, start, direction, which, target):
    """Return start + eps direction where the SVD's conditioning number `which` is target."""
    def gap(eps):
        return _svd_conditioning(chain, start + eps * np.asarray(direction))[which] - target
    eps = brentq(gap, 0.0, 0.1, xtol=1e-15, rtol=1e-15)
    return (start + eps * np.asarray(direction)).tolist()


@pytest.mark.parametrize('scale', [0.1, 1.0, 10.0])
def test_the_kind_refuses_both_undefined_shapes_and_their_neighbourhoods(scale):
    """At a regular hexagon and a U, and up to their limits (ratios: at every chain length)."""
    hexagon_chain, hexagon = _chain(np.full(6, scale), None, 2), [2 * np.pi / 6] * 5
    u_chain, u = _chain(np.array([3.0, 1.0, 3.0]) * scale, (1.0, 1.0, 1.0), 1), [np.pi / 2] * 2
    with pytest.raises(UndefinedFrame, match='principal_axes is undefined.*isotropic'):
        _frame(hexagon_chain).state(hexagon, [0.1] * 5)
    with pytest.raises(UndefinedFrame, match='projection on the major axis vanishes'):
        _frame(u_chain).state(u, [0.1, 0.1], (0.1, 0.0, 0.2))
    # The neighbourhoods end at the limits: 1e-6 inside refused, 1e-6 outside defined, both
    # on the per-message path (state, update) and the batch one (defined).
    cases = [(hexagon_chain, hexagon, [1.0, -1.0, 0.0, 0.0, 0.0], 0, ISOTROPY_LIMIT, 'isotropic'),
             (u_chain, u, [1.0, -1.0], 1, SIGN_LIMIT, 'projection on the major axis vanishes')]
    for chain, start, direction, which, limit, words in cases:
        frame, axes = _frame(chain), PrincipalAxes(chain)
        above = _shape_at(chain, np.array(start), direction, which, limit * (1.0 + 1e-6))
        below = _shape_at(chain, np.array(start), direction, which, limit * (1.0 - 1e-6))
        length = chain.link_lengths.sum()
        try:
            _, xi_beta = frame.update(above, [0.1] * chain.n)
        except UndefinedFrame as error:
            raise AssertionError(f'length {length:g}: refused 1e-6 outside the limit: {error}')
        assert np.all(np.isfinite(xi_beta)) and axes.defined(np.array(above))
        with pytest.raises(UndefinedFrame, match=words):
            frame.state(below, [0.1] * chain.n)
        assert not axes.defined(np.array(below)), f'length {length:g}: defined inside the limit'
    # Clear of them, the same chains give finite twists; other kinds are defined at a U.
    _, xi_beta = _frame(hexagon_chain).update([0.5] * 5, [0.1] * 5)
    assert np.all(np.isfinite(xi_beta))
    _, xi_beta = _frame(u_chain).update([np.pi / 2 + 0.2, np.pi / 2 - 0.1], [0.1, 0.1])
    assert np.all(np.isfinite(xi_beta))
    BodyFrame.from_description(u_chain, 'com_mean').state(u, [0.1, 0.1])

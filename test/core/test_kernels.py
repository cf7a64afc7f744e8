"""
The fast kernels (planar_kinematics.core.kernels) equal the readable formulation in chain.py.

On random chains of 1 to 40 links (both sides of the triangle-table limit of
32 links): the forward kinematics by composition of link transforms against
the table-based complex kernel, and the iterative Jacobians (the notes' eq.
2.37) times the rates against the single-configuration kernel
(``propagate``) and the batch path of :meth:`Chain.body_velocities`.
"""

import pathlib

from hypothesis import given
import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.body_frame import body_velocities, BodyFrame
from planar_kinematics.core.chain import Chain
from planar_kinematics.core.kernels import heading, TRIANGLE_MAX_LINKS
from planar_kinematics.locomotion.connection import Connection, Drag, local_connection
import pytest

from support.strategies import chains, close as _close, PROPERTY_SETTINGS


@PROPERTY_SETTINGS
@given(chains())
def test_composed_frames_equal_kernel_forward_kinematics(case):
    desc, r, _, _ = case
    chain = Chain.from_description(**desc)
    readable, fast = chain.compose_frames(r), chain.forward_kinematics(r)
    for a, b in zip(fast, readable):
        _close(a, b, 1e-10)


@PROPERTY_SETTINGS
@given(chains())
def test_propagate_equals_iterative_jacobians(case):
    desc, r, r_dot, xi_b = case
    chain = Chain.from_description(**desc)
    q_dot = np.concatenate([xi_b, r_dot]) if chain.mobile else r_dot
    e, z, theta, v, omega = chain.propagate(r.tolist(), r_dot.tolist(), xi_b.tolist())
    xi_g = np.stack([np.real(v), np.imag(v), omega], axis=-1)
    _close(xi_g, chain.jacobians(r).g @ q_dot, 1e-9)
    g = chain.compose_frames(r).g
    _close(np.stack([np.real(z), np.imag(z), theta], axis=-1), g, 1e-9)
    _close(np.array(e), np.exp(1j * g[:, 2]), 1e-9)


@PROPERTY_SETTINGS
@given(chains())
def test_propagated_means_are_the_mass_weighted_means_of_the_composed_medial_frames(case):
    # The readable side: g_i composed link by link, its velocity J_g q_dot turned
    # into base coordinates; the weights m_i / sum m from the description.
    desc, r, r_dot, xi_b = case
    chain = Chain.from_description(**desc)
    q_dot = np.concatenate([xi_b, r_dot]) if chain.mobile else r_dot
    g = chain.compose_frames(r).g                                   # (N, 3)
    xi_g = chain.jacobians(r).g @ q_dot                             # (N, 3)
    w = np.asarray(desc['link_masses'], dtype=float)
    w = w / w.sum()
    e = np.exp(1j * g[:, 2])
    expected = (w @ (g[:, 0] + 1j * g[:, 1]), w @ g[:, 2], w @ xi_g[:, 2],
                w @ (e * (xi_g[:, 0] + 1j * xi_g[:, 1])))
    means = chain.kernels.propagate(r.tolist(), r_dot.tolist(), xi_b.tolist(), means=True)[5]
    _close(np.array(means), np.array(expected), 1e-9)
    assert chain.kernels.propagate(r.tolist(), r_dot.tolist(), xi_b.tolist())[5] is None


def test_the_kernels_name_no_kind_of_body_frame():
    # A body frame asks for what it needs (uses_means); the kernels serve any.
    from planar_kinematics.core import body_frame, kernels
    source = pathlib.Path(kernels.__file__).read_text(encoding='utf-8')
    # Every kind's name but 'link', a word the kernels use for links.
    kinds = (set(body_frame.START_FRAMES) | {body_frame.MIN_PERTURBATION}) - {body_frame.LINK}
    # Every frame kind's class: those that say whether they read the means.
    classes = {name for name, value in vars(body_frame).items()
               if isinstance(value, type) and hasattr(value, 'uses_means')} | {'ShapeTable'}
    assert len(classes) == 5, classes
    named = sorted(word for word in kinds | classes
                   if word in source or word.replace('_', ' ') in source)
    assert not named, f'core/kernels.py names kinds of body frame: {named}'


@PROPERTY_SETTINGS
@given(chains())
def test_batch_body_velocities_equal_iterative_jacobians(case):
    desc, r, r_dot, xi_b = case
    chain = Chain.from_description(**desc)
    rng = np.random.default_rng(chain.N)
    R = r + 0.3 * rng.standard_normal((4, chain.n))
    R_dot = r_dot + rng.standard_normal((4, chain.n))
    Xi = xi_b + rng.standard_normal((4, 3))
    Q_dot = np.concatenate([Xi, R_dot], axis=-1) if chain.mobile else R_dot
    J = chain.jacobians(R)
    for a, b in zip(chain.body_velocities(R, R_dot, Xi), J):
        _close(a, (b @ Q_dot[:, None, :, None])[..., 0], 1e-9)


def test_both_sides_of_the_triangle_limit_agree_with_composition():
    for N in (TRIANGLE_MAX_LINKS, TRIANGLE_MAX_LINKS + 1):
        chain = Chain.from_description([f'l{i}' for i in range(N)], np.linspace(0.2, 0.4, N),
                                       [f'j{i}' for i in range(N - 1)])
        r = np.random.default_rng(N).uniform(-0.5, 0.5, (3, N - 1))
        for a, b in zip(chain.forward_kinematics(r), chain.compose_frames(r)):
            np.testing.assert_allclose(a, b, atol=1e-10)


@pytest.mark.parametrize('layout', ['seeds', 'joint_origins'])
@pytest.mark.parametrize('base', ['mobile', 'fixed'])
@pytest.mark.parametrize('N', [TRIANGLE_MAX_LINKS, TRIANGLE_MAX_LINKS + 1])
def test_both_sides_of_the_triangle_limit_agree_on_the_screw_path(N, base, layout):
    # The screw path (half angles, i g and the joint screws, their sums over joints) has
    # a triangle-table branch and a cumulative-sum branch: the batch body velocities and
    # the fast connection against the iterative Jacobians and the readable connection;
    # on the seeds' layout and with joints anywhere in the plane, slides at angles.
    n = N - 1 if base == 'mobile' else N
    rng = np.random.default_rng(N)
    lengths, layout_fields = np.linspace(0.2, 0.4, N), {}
    if layout == 'joint_origins':
        turns = rng.uniform(-3, 3, (2, N - 1))
        layout_fields = {'prismatic_angles': rng.uniform(-3, 3, n), 'joint_origins': np.stack(
            [lengths[:-1] * np.cos(turns[0]), lengths[:-1] * np.sin(turns[0]), turns[1]], -1)}
    chain = Chain.from_description(
        [f'l{i}' for i in range(N)], lengths, [f'j{i}' for i in range(n)],
        joint_types=['prismatic' if k % 3 == 1 else 'revolute' for k in range(n)],
        base=base, base_link=f'l{N // 3}' if base == 'mobile' else None,
        base_pose=[0.3, -0.2, 0.7], **layout_fields)
    r, r_dot = rng.uniform(-0.5, 0.5, (3, n)), rng.normal(size=(3, n))
    xi_b = rng.normal(size=(3, 3))
    body_frame = BodyFrame.from_description(chain, 'com_mean')
    links, beta = body_velocities(body_frame, r, r_dot, xi_b)
    q_dot = np.concatenate([xi_b, r_dot], axis=-1) if chain.mobile else r_dot
    for fast, J in zip(links, chain.jacobians(r)):
        np.testing.assert_allclose(fast, (J @ q_dot[:, None, :, None])[..., 0], atol=1e-10)
    for k in range(3):
        _, expected = body_frame.update(r[k].tolist(), r_dot[k].tolist(), xi_b[k].tolist(),
                                        points=())
        np.testing.assert_allclose(beta[k], expected, atol=1e-10)
    if chain.mobile:
        drag = Drag.from_description(chain, 1.0, 2.5)
        np.testing.assert_allclose(Connection(chain, drag).local_connection(r),
                                   local_connection(chain, drag, r), atol=1e-10)


def test_heading_is_exp_i_theta_near_pi_and_zero():
    theta = np.array([0.0, 1e-9, -1e-7, 1.0, np.pi - 1e-9, -np.pi + 1e-9, 3.0, -3.0, 10.0])
    np.testing.assert_allclose(heading(theta), np.exp(1j * theta), atol=2e-15)


def test_composed_frames_of_a_hand_example():
    # Two links (1 m, 2 m), a fixed base at (1, 0, pi/2), joints 0.5 and -0.25.
    chain = Chain.from_description(['a', 'b'], [1.0, 2.0], ['j1', 'j2'], base='fixed',
                                   base_pose=[1.0, 0.0, np.pi / 2])
    frames = chain.compose_frames([0.5, -0.25])
    t1 = np.pi / 2 + 0.5
    h1 = np.array([1.0 + np.cos(t1), np.sin(t1), t1])
    np.testing.assert_allclose(frames.h[0], h1, atol=1e-14)
    t2 = t1 - 0.25
    np.testing.assert_allclose(frames.g[1], h1 + [np.cos(t2), np.sin(t2), -0.25], atol=1e-14)
    np.testing.assert_allclose(se2.relative(frames.h[1], frames.f[1]), [2.0, 0.0, 0.0],
                               atol=1e-14)

"""
Generalized body frames beta(r) against a reference beta and finite differences.

The reference beta is built in this file from the reference forward kinematics
(matrix products, see reference_kinematics.py) and plain angle sums, following
the kinds' definitions: a link frame; the middle link's medial frame (odd N) or
the middle joint's frame h_k turned by alpha_k / 2 or slid by delta_k / 2
(even N); the mass-weighted mean of medial positions and unwrapped angles.
"""

import math
import zlib

import numpy as np
from planar_kinematics.core.body_frame import body_velocities, BodyFrame, ShapeTable
from planar_kinematics.core.chain import Chain
import pytest

from support import reference_kinematics as ref

FD_TOL = 1e-6
TOL = 1e-10
OFFSET = np.array([0.3, -0.45, 0.8])


def _link_angles(desc, r):
    """Return the unwrapped angle of every link (..., N) by summing joint angles."""
    N, types = len(desc['link_lengths']), desc['joint_types']
    r = np.asarray(r, dtype=float)
    angles = [None] * N

    def turn(j):
        return r[..., j] if types[j] == 'revolute' else 0.0 * r[..., j]

    if desc['base'] == 'fixed':
        angle = desc['base_pose'][2]
        for i in range(N):
            angle = angle + turn(i)
            angles[i] = angle
    else:
        b = desc['base_link']
        angles[b] = np.zeros(r.shape[:-1])
        for i in range(b + 1, N):
            angles[i] = angles[i - 1] + turn(i - 1)
        for i in range(b - 1, -1, -1):
            angles[i] = angles[i + 1] - turn(i)
    return np.stack(np.broadcast_arrays(*angles), axis=-1)


def _reference_beta(desc, kind, link, point, offset, r):
    """Return beta(r) as (matrices (..., 3, 3), unwrapped coordinates (..., 3))."""
    f, g, h = ref.chain_frames(desc, r)
    N = len(desc['link_lengths'])
    angles = _link_angles(desc, r)
    if kind == 'link':
        M = {'proximal': f, 'medial': g, 'distal': h}[point][..., link, :, :]
        theta = angles[..., link]
    elif kind == 'centered' and N % 2 == 1:
        M, theta = g[..., N // 2, :, :], angles[..., N // 2]
    elif kind == 'centered':
        k = N // 2 - 1                                   # links k and k + 1 meet at h_k
        j = k if desc['base'] == 'mobile' else k + 1     # the joint between them
        M = h[..., k, :, :] @ ref.joint(desc['joint_types'][j], 0.5 * r[..., j])
        theta = 0.5 * (angles[..., k] + angles[..., k + 1])
    else:
        w = np.asarray(desc['link_masses'], dtype=float)
        w = w / w.sum()
        x, y = g[..., 0, 2] @ w, g[..., 1, 2] @ w
        theta = angles @ w
        M = ref.mat(np.stack([x, y, theta], axis=-1))
    M = M @ ref.mat(offset)
    coords = np.stack([M[..., 0, 2], M[..., 1, 2], theta + offset[2]], axis=-1)
    # The matrix and the unwrapped angle must describe the same rotation.
    np.testing.assert_allclose(M[..., :2, 0], np.stack([np.cos(coords[..., 2]),
                                                        np.sin(coords[..., 2])], -1), atol=1e-12)
    return M, coords


def _kind_cases():
    cases = []
    for base in ('mobile', 'fixed'):
        for with_offset in (False, True):
            for point in ('proximal', 'medial', 'distal'):
                cases.append((base, 5, 'link', point, None, with_offset))
            cases.append((base, 1, 'link', 'distal', None, with_offset))
            for N in (1, 3, 5, 2, 4, 6):
                middle = (None,) if N % 2 else ('revolute', 'prismatic')
                for middle_type in middle:
                    cases.append((base, N, 'centered', 'medial', middle_type, with_offset))
            for N in (1, 2, 4, 7):
                cases.append((base, N, 'com_mean', 'medial', None, with_offset))
    return cases


CASES = _kind_cases()
IDS = [f'{b}-N{N}-{k}-{p}-{m or "any"}-{"offset" if o else "plain"}'
       for b, N, k, p, m, o in CASES]


def _setup(base, N, kind, point, middle_type, with_offset, seed=None):
    if seed is None:
        seed = zlib.crc32(repr((base, N, kind, point, middle_type, with_offset)).encode())
    rng = np.random.default_rng(seed)
    desc = ref.random_chain(rng, N, base)
    if middle_type is not None:
        j = N // 2 - 1 if base == 'mobile' else N // 2
        desc['joint_types'][j] = middle_type
    chain = Chain.from_description(**desc)
    link = int(rng.integers(0, N)) if kind == 'link' else ''
    offset = OFFSET if with_offset else np.zeros(3)
    bf = BodyFrame.from_description(chain, kind, link=link if kind != 'link' else
                                    desc['link_names'][link], point=point, offset=offset)
    r = ref.random_joints(rng, desc['joint_types'])
    r_dot = rng.normal(size=chain.n)
    xi_b = rng.normal(size=3)

    def reference(R):
        return _reference_beta(desc, kind, link, point, offset, R)

    return rng, desc, chain, bf, r, r_dot, xi_b, reference


@pytest.mark.parametrize('case', CASES, ids=IDS)
def test_beta_matches_reference(case):
    _, _, _, bf, r, _, _, reference = _setup(*case)
    _, coords = reference(r)
    np.testing.assert_allclose(bf.beta(r), coords, atol=TOL)


@pytest.mark.parametrize('case', CASES, ids=IDS)
def test_d_beta_d_r_matches_finite_differences(case):
    _, _, chain, bf, r, _, _, reference = _setup(*case)
    D = bf.d_beta_d_r(r)
    assert D.shape == (3, chain.n)
    if chain.n:
        np.testing.assert_allclose(D, ref.coordinate_fd(lambda R: reference(R)[1], r),
                                   atol=FD_TOL)


@pytest.mark.parametrize('case', CASES, ids=IDS)
def test_jacobian_matches_finite_differences(case):
    base = case[0]
    _, _, chain, bf, r, _, _, reference = _setup(*case)
    J = bf.jacobian(r)
    col0 = 3 if base == 'mobile' else 0
    assert J.shape == (3, col0 + chain.n)
    if chain.n:
        np.testing.assert_allclose(J[:, col0:], ref.body_fd(lambda R: reference(R)[0], r),
                                   atol=FD_TOL)
    if base == 'mobile':
        P = reference(r)[0]
        np.testing.assert_allclose(J[:, :3], ref.base_fd(lambda: P), atol=FD_TOL)


@pytest.mark.parametrize('case', CASES, ids=IDS)
def test_xi_beta_equals_jacobian_times_rates_and_inverts(case):
    base = case[0]
    _, _, chain, bf, r, r_dot, xi_b, _ = _setup(*case)
    q_dot = np.concatenate([xi_b, r_dot]) if base == 'mobile' else r_dot
    xi_beta = bf.xi_beta(r, r_dot, xi_b)
    np.testing.assert_allclose(xi_beta, bf.jacobian(r) @ q_dot, atol=TOL)
    links, xi_beta_2 = body_velocities(bf, r, r_dot, xi_b)
    np.testing.assert_allclose(xi_beta_2, xi_beta, atol=TOL)
    expected_links = chain.body_velocities(r, r_dot, xi_b)
    for got, want in zip(links, expected_links):
        np.testing.assert_allclose(got, want, atol=TOL)
    if base == 'mobile':
        np.testing.assert_allclose(bf.xi_b_from_xi_beta(r, r_dot, xi_beta), xi_b, atol=TOL)
        # Input given as beta's own body velocity: same link twists, same xi_beta back.
        links_b, xi_beta_b = body_velocities(bf, r, r_dot, xi_beta, input_frame='body')
        np.testing.assert_allclose(xi_beta_b, xi_beta, atol=TOL)
        for got, want in zip(links_b, expected_links):
            np.testing.assert_allclose(got, want, atol=TOL)


def test_batch_equals_per_configuration():
    for case in [('mobile', 4, 'centered', 'medial', 'prismatic', True),
                 ('mobile', 5, 'com_mean', 'medial', None, False),
                 ('fixed', 6, 'link', 'distal', None, True)]:
        rng, desc, chain, bf, _, _, _, _ = _setup(*case, seed=3)
        M = 20
        R = ref.random_joints(rng, desc['joint_types'], size=(M,))
        R_dot = rng.normal(size=(M, chain.n))
        XI = rng.normal(size=(M, 3))
        beta, D, J = bf.beta(R), bf.d_beta_d_r(R), bf.jacobian(R)
        xi_beta = bf.xi_beta(R, R_dot, XI)
        back = bf.xi_b_from_xi_beta(R, R_dot, xi_beta)
        links, _ = body_velocities(bf, R, R_dot, xi_beta, input_frame='body')
        for m in range(M):
            np.testing.assert_allclose(beta[m], bf.beta(R[m]), atol=1e-14)
            np.testing.assert_allclose(D[m], bf.d_beta_d_r(R[m]), atol=1e-14)
            np.testing.assert_allclose(J[m], bf.jacobian(R[m]), atol=1e-14)
            np.testing.assert_allclose(xi_beta[m], bf.xi_beta(R[m], R_dot[m], XI[m]),
                                       atol=1e-13)
            np.testing.assert_allclose(back[m], bf.xi_b_from_xi_beta(R[m], R_dot[m],
                                                                     xi_beta[m]), atol=1e-13)
            np.testing.assert_allclose(links.g[m], body_velocities(
                bf, R[m], R_dot[m], xi_beta[m], input_frame='body')[0].g, atol=1e-13)


# -- geometric checks from first principles ---------------------------------------------


def test_com_mean_position_is_the_weighted_mean_of_medial_points():
    # Fixed 3-link arm, forward kinematics by hand in scalar Python.
    lengths, masses = [0.8, 1.3, 0.6], [2.0, 1.0, 3.0]
    base_pose, alphas = (0.4, -0.2, 0.3), [0.7, -1.1, 0.4]
    chain = Chain.from_description(['a', 'b', 'c'], lengths, ['j1', 'j2', 'j3'],
                                   link_masses=masses, base='fixed', base_pose=base_pose)
    bf = BodyFrame.from_description(chain, 'com_mean')
    x, y, theta = base_pose
    sx = sy = st = 0.0
    for length, mass, alpha in zip(lengths, masses, alphas):
        theta += alpha
        sx += mass * (x + 0.5 * length * math.cos(theta))
        sy += mass * (y + 0.5 * length * math.sin(theta))
        st += mass * theta
        x += length * math.cos(theta)
        y += length * math.sin(theta)
    total = sum(masses)
    np.testing.assert_allclose(bf.beta(alphas), [sx / total, sy / total, st / total],
                               atol=1e-12)


def test_com_mean_weights_default_to_length():
    chain = Chain.from_description(['a', 'b'], [1.0, 3.0], ['j1'], base_link='a')
    bf = BodyFrame.from_description(chain, 'com_mean')
    alpha = 0.9
    # g_1 = (0, 0, 0), g_2 = (1/2 + 3/2 cos a, 3/2 sin a, a); weights 1/4, 3/4.
    expected = [0.75 * (0.5 + 1.5 * math.cos(alpha)), 0.75 * 1.5 * math.sin(alpha),
                0.75 * alpha]
    np.testing.assert_allclose(bf.beta([alpha]), expected, atol=1e-12)


def test_com_mean_angle_is_not_wrapped():
    # Link angles 2.8, 3.3, 3.8 (the last one past pi): the mean is 3.3, not a wrapped mix.
    chain = Chain.from_description(['a', 'b', 'c'], [1.0, 1.0, 1.0], ['j1', 'j2', 'j3'],
                                   base='fixed')
    theta = BodyFrame.from_description(chain, 'com_mean').beta([2.8, 0.5, 0.5])[2]
    assert theta == pytest.approx(3.3, abs=1e-12)
    assert theta > np.pi
    # Mobile, base link a: link angles 0, 3, 6, masses 1, 1, 4: mean 27 / 6 = 4.5.
    chain = Chain.from_description(['a', 'b', 'c'], [1.0, 1.0, 1.0], ['j1', 'j2'],
                                   link_masses=[1.0, 1.0, 4.0], base_link='a')
    theta = BodyFrame.from_description(chain, 'com_mean').beta([3.0, 3.0])[2]
    assert theta == pytest.approx(4.5, abs=1e-12)


def test_centered_even_chain_is_the_middle_joint_turned_halfway():
    # Two links, base link a: h_1 = (l1/2, 0, 0) relative to g_1, the joint at alpha.
    l1, l2, alpha = 1.2, 0.7, 1.9
    chain = Chain.from_description(['a', 'b'], [l1, l2], ['j1'], base_link='a')
    bf = BodyFrame.from_description(chain, 'centered')
    np.testing.assert_allclose(bf.beta([alpha]), [l1 / 2, 0.0, alpha / 2], atol=1e-14)
    # Base link b: g_2 at the origin, f_2 = (-l2/2, 0, 0), h_1 = f_2 (0, 0, -alpha),
    # beta = h_1 (0, 0, alpha/2).
    chain = Chain.from_description(['a', 'b'], [l1, l2], ['j1'], base_link='b')
    bf = BodyFrame.from_description(chain, 'centered')
    np.testing.assert_allclose(bf.beta([alpha]), [-l2 / 2, 0.0, -alpha / 2], atol=1e-14)
    # Prismatic middle joint: the frame slides by half the extension, no turn.
    chain = Chain.from_description(['a', 'b'], [l1, l2], ['j1'], ['prismatic'], base_link='a')
    bf = BodyFrame.from_description(chain, 'centered')
    np.testing.assert_allclose(bf.beta([0.4]), [l1 / 2 + 0.2, 0.0, 0.0], atol=1e-14)
    # Four links, fixed at the origin, all joints turning: the joint between links 2 and 3.
    lengths, alphas = [0.5, 0.9, 1.1, 0.4], [0.3, -0.8, 1.4, 0.2]
    chain = Chain.from_description(list('abcd'), lengths, ['j1', 'j2', 'j3', 'j4'],
                                   base='fixed')
    bf = BodyFrame.from_description(chain, 'centered')
    t1, t2 = 0.3, 0.3 - 0.8
    hx = 0.5 * math.cos(t1) + 0.9 * math.cos(t2)
    hy = 0.5 * math.sin(t1) + 0.9 * math.sin(t2)
    np.testing.assert_allclose(bf.beta(alphas), [hx, hy, t2 + 1.4 / 2], atol=1e-14)


def test_centered_odd_chain_is_the_middle_medial_frame():
    chain = Chain.from_description(list('abc'), [1.0, 2.0, 3.0], ['j1', 'j2'], base_link='a')
    bf = BodyFrame.from_description(chain, 'centered')
    a1, a2 = 0.6, -1.3
    # g_2 = g_1 (1/2, 0, 0) (0, 0, a1) (1, 0, 0).
    np.testing.assert_allclose(bf.beta([a1, a2]), [0.5 + math.cos(a1), math.sin(a1), a1],
                               atol=1e-14)


def test_offset_is_composed_on_the_right():
    chain = Chain.from_description(list('abc'), [1.0, 2.0, 3.0], ['j1', 'j2'])
    plain = BodyFrame.from_description(chain, 'link', link='c', point='distal')
    moved = BodyFrame.from_description(chain, 'link', link='c', point='distal',
                                       offset=(0.0, 1.0, np.pi / 2))
    r = [0.4, -0.9]
    x, y, t = plain.beta(r)
    np.testing.assert_allclose(moved.beta(r), [x - math.sin(t), y + math.cos(t), t + np.pi / 2],
                               atol=1e-14)


# -- validation -------------------------------------------------------------------------


INVALID = {
    'kind': ({'kind': 'centroid'}, r"body_frame\.type = 'centroid'"),
    'point': ({'kind': 'link', 'link': 'a', 'point': 'tip'}, r"body_frame\.point = 'tip'"),
    'empty link': ({'kind': 'link'}, r'body_frame\.link is empty'),
    'unknown link': ({'kind': 'link', 'link': 'z'},
                     r"body_frame\.link = 'z' is not in chain\.link_names"),
    'link index': ({'kind': 'link', 'link': 3}, r'body_frame\.link = 3 is not in'),
    'short offset': ({'offset': (0.0, 1.0)}, r'body_frame\.offset has 2 values, expected 3'),
    'nan offset': ({'offset': (0.0, 1.0, np.nan)}, r'body_frame\.offset\[2\] = nan'),
}


@pytest.mark.parametrize('name', list(INVALID))
def test_invalid_body_frames_name_the_field_and_value(name):
    chain = Chain.from_description(list('abc'), [1.0, 2.0, 3.0], ['j1', 'j2'])
    kwargs, pattern = INVALID[name]
    with pytest.raises(ValueError, match=pattern):
        BodyFrame.from_description(chain, **kwargs)


def test_link_given_by_index_or_name():
    chain = Chain.from_description(list('abc'), [1.0, 2.0, 3.0], ['j1', 'j2'])
    r = [0.2, 0.3]
    by_name = BodyFrame.from_description(chain, 'link', link='c', point='proximal')
    by_index = BodyFrame.from_description(chain, 'link', link=2, point='proximal')
    np.testing.assert_allclose(by_name.beta(r), by_index.beta(r), atol=0.0)


def _fd_body_velocity(matrix_fn, r, r_dot, xi_b, mobile):
    """Return J [xi_b; r_dot] with J from finite differences of reference matrices (..., 3)."""
    xi = np.zeros(np.shape(matrix_fn(r[None]))[1:-2] + (3,))
    if len(r):
        xi = xi + ref.body_fd(matrix_fn, r) @ r_dot
    if mobile:
        P = matrix_fn(r[None])[0]
        xi = xi + ref.base_fd(lambda: P) @ xi_b
    return xi


@pytest.mark.parametrize('case', CASES, ids=IDS)
def test_single_configuration_update_matches_finite_differences(case):
    # BodyFrame.update is the node's per-message path (plain Python, Chain.propagate):
    # every link twist and xi_beta against finite differences of the reference FK.
    base = case[0]
    _, desc, chain, bf, r, r_dot, xi_b, reference = _setup(*case)
    mobile = base == 'mobile'
    links, xi_beta = bf.update(r.tolist(), r_dot.tolist(), xi_b.tolist())
    frames = {'proximal': 0, 'medial': 1, 'distal': 2}
    for point, k in frames.items():
        expected = _fd_body_velocity(lambda R: ref.chain_frames(desc, R)[k], r, r_dot, xi_b,
                                     mobile)
        np.testing.assert_allclose(np.array(links[point]), expected, atol=FD_TOL)
    expected_beta = _fd_body_velocity(lambda R: reference(R)[0], r, r_dot, xi_b, mobile)
    np.testing.assert_allclose(xi_beta, expected_beta, atol=FD_TOL)
    if mobile:
        # Given beta's own velocity instead, the same twists come out.
        links_b, xi_beta_b = bf.update(r.tolist(), r_dot.tolist(), list(xi_beta), 'body',
                                       ('medial',))
        np.testing.assert_allclose(xi_beta_b, xi_beta, atol=TOL)
        np.testing.assert_allclose(links_b['medial'], links['medial'], atol=TOL)
        assert set(links_b) == {'medial'}


def test_single_configuration_update_rejects_an_unknown_input_frame():
    chain = Chain.from_description(['a', 'b'], [1.0, 1.0], ['j'])
    with pytest.raises(ValueError, match="input_frame = 'world'"):
        BodyFrame.from_description(chain).update([0.1], [0.2], [0.0, 0.0, 0.0], 'world')


def test_com_mean_weights_of_huge_masses_are_their_ratios():
    # Finite masses whose sum overflows: the weights were all 0 (m / inf), so com_mean
    # silently sat at the origin of the base link's frame with zero velocity.
    lengths, joints = [0.4, 0.7, 0.5], ['j1', 'j2']
    r, r_dot = [0.3, -0.6], [0.5, 0.2]
    frames = [BodyFrame.from_description(
        Chain.from_description(['a', 'b', 'c'], lengths, joints, link_masses=masses),
        'com_mean') for masses in ([1e308, 1e308, 5e307], [2.0, 2.0, 1.0])]
    np.testing.assert_allclose(frames[0].weights, [0.4, 0.4, 0.2], rtol=1e-15)
    np.testing.assert_allclose(frames[0].beta(r), frames[1].beta(r), rtol=1e-14, atol=1e-15)
    expected = body_velocities(frames[1], r, r_dot, [0.1, 0.2, 0.3])[1]
    assert np.abs(expected).max() > 0.1
    np.testing.assert_allclose(body_velocities(frames[0], r, r_dot, [0.1, 0.2, 0.3])[1],
                               expected, rtol=1e-14, atol=1e-15)


@pytest.mark.parametrize('extent, points', [(1.0, 9), (0.7, 5), (2.5, 11)])
def test_shape_table_is_exact_for_affine_e_up_to_both_edges_of_its_grid(extent, points):
    """Multilinear interpolation of E(r) = a + B r is E itself, the edges +-range included."""
    rng = np.random.default_rng(points)
    a, B = rng.normal(size=3), rng.normal(size=(3, 2))
    nodes = np.linspace(-extent, extent, points)
    grid = np.stack(np.meshgrid(nodes, nodes, indexing='ij'), axis=-1)   # (points, points, 2)
    table = ShapeTable(extent, a + grid @ B.T)
    shapes = np.array([[extent, extent], [-extent, -extent], [extent, -extent],
                       [-extent, extent], [extent, 0.3 * extent], [0.1, -extent],
                       [0.37 * extent, -0.81 * extent]])
    E, dE = table.evaluate(shapes)
    assert np.all(np.isfinite(E)), f'NaN on the grid: {shapes[~np.isfinite(E).all(-1)]}'
    np.testing.assert_allclose(E, a + shapes @ B.T, rtol=0, atol=1e-12)
    np.testing.assert_allclose(dE, np.broadcast_to(B, dE.shape), rtol=0, atol=1e-12)
    for r, E_r, dE_r in zip(shapes.tolist(), E, dE):   # the per-message path agrees
        one, d_one = table.evaluate_one(r)
        np.testing.assert_allclose(one, E_r, rtol=0, atol=1e-12)
        np.testing.assert_allclose(d_one, dE_r, rtol=0, atol=1e-12)
    outside = [[extent * (1.0 + 1e-6), 0.0], [0.0, -extent * (1.0 + 1e-6)]]
    assert np.isnan(table.evaluate(outside)[0]).all()
    for r in outside:
        with pytest.raises(ValueError, match='outside the min_perturbation grid'):
            table.evaluate_one(r)

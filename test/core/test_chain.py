"""
Chain forward kinematics and Jacobians against finite differences and a reference.

The reference forward kinematics (reference_kinematics.frames) multiplies link
and joint matrices one at a time; every Jacobian column is compared with a
central difference of it, and every xi_b column with a finite difference of
the world pose W exp(t xi_b) P(r).  Chains are random (seeded): N = 1..8,
revolute and prismatic joints, every base link, mobile and fixed.
"""

import itertools

import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.chain import Chain
import pytest

from support import reference_kinematics as ref

FD_TOL = 1e-6
TOL = 1e-10
FRAMES = 'fgh'


def _mobile_cases():
    for N in range(1, 9):
        for b in range(N):
            yield ('mobile', N, b, 100 * N + b)


def _fixed_cases():
    for N in range(1, 9):
        yield ('fixed', N, 0, 1000 + N)


CASES = list(_mobile_cases()) + list(_fixed_cases())
CASE_IDS = [f'{base}-N{N}-b{b}' for base, N, b, _ in CASES]


def _build(base, N, b, seed, all_types=None):
    rng = np.random.default_rng(seed)
    desc = ref.random_chain(rng, N, base, all_types=all_types, base_link=b)
    chain = Chain.from_description(**desc)
    r = ref.random_joints(rng, desc['joint_types'])
    return rng, desc, chain, r


def _poses_to_matrices(frames):
    return tuple(ref.mat(p) for p in frames)


# -- forward kinematics ---------------------------------------------------------


@pytest.mark.parametrize('base, N, b, seed', CASES, ids=CASE_IDS)
def test_forward_kinematics_matches_reference(base, N, b, seed):
    _, desc, chain, r = _build(base, N, b, seed)
    core = _poses_to_matrices(chain.forward_kinematics(r))
    expected = ref.chain_frames(desc, r)
    for name, got, want in zip(FRAMES, core, expected):
        np.testing.assert_allclose(got, want, atol=TOL, err_msg=f'frame {name}')
    if base == 'mobile':
        np.testing.assert_allclose(chain.forward_kinematics(r).g[b], [0.0, 0.0, 0.0], atol=0.0)


def test_forward_kinematics_hand_example():
    # Fixed, base at (1, 2, pi/2): revolute 0.5, prismatic 0.25, lengths 1 and 2.
    chain = Chain.from_description(['a', 'b'], [1.0, 2.0], ['q1', 'q2'],
                                   ['revolute', 'prismatic'], base='fixed',
                                   base_pose=[1.0, 2.0, np.pi / 2])
    frames = chain.forward_kinematics([0.5, 0.25])
    t = np.pi / 2 + 0.5
    u = np.array([np.cos(t), np.sin(t)])
    np.testing.assert_allclose(frames.f[0], [1.0, 2.0, t], atol=TOL)
    np.testing.assert_allclose(frames.h[0], [*(np.array([1.0, 2.0]) + u), t], atol=TOL)
    np.testing.assert_allclose(frames.f[1], [*(np.array([1.0, 2.0]) + 1.25 * u), t], atol=TOL)
    np.testing.assert_allclose(frames.g[1], [*(np.array([1.0, 2.0]) + 2.25 * u), t], atol=TOL)
    np.testing.assert_allclose(frames.h[1], [*(np.array([1.0, 2.0]) + 3.25 * u), t], atol=TOL)


def test_forward_kinematics_angles_are_cumulative_and_unwrapped():
    chain = Chain.from_description(['a', 'b', 'c'], [1.0, 1.0, 1.0], ['j1', 'j2', 'j3'],
                                   base='fixed', base_pose=[0.0, 0.0, 3.0])
    np.testing.assert_allclose(chain.forward_kinematics([0.0, 3.0, 3.0]).g[:, 2],
                               [3.0, 6.0, 9.0])
    mobile = Chain.from_description(['a', 'b', 'c'], [1.0, 1.0, 1.0], ['j1', 'j2'],
                                    base_link='c')
    np.testing.assert_allclose(mobile.forward_kinematics([3.0, 3.0]).g[:, 2], [-6.0, -3.0, 0.0])


# -- Jacobians ------------------------------------------------------------------


@pytest.mark.parametrize('base, N, b, seed', CASES, ids=CASE_IDS)
def test_shape_columns_match_finite_differences(base, N, b, seed):
    _, desc, chain, r = _build(base, N, b, seed)
    J = chain.jacobians(r)
    col0 = 3 if base == 'mobile' else 0
    if chain.n == 0:
        assert J.g.shape == (1, 3, 3)
        return
    for k, name in enumerate(FRAMES):
        fd = ref.body_fd(lambda R: ref.chain_frames(desc, R)[k], r)         # (N, 3, n)
        np.testing.assert_allclose(J._asdict()[name][..., col0:], fd, atol=FD_TOL,
                                   err_msg=f'frame {name}')
        # The same difference through the core's own FK and log, as the notes write it.
        e = np.eye(chain.n) * ref.EPS
        plus = chain.forward_kinematics(r + e)._asdict()[name]
        minus = chain.forward_kinematics(r - e)._asdict()[name]
        fd_core = np.moveaxis(se2.log(se2.relative(plus, minus)) / (2 * ref.EPS), 0, -1)
        np.testing.assert_allclose(J._asdict()[name][..., col0:], fd_core, atol=FD_TOL)


@pytest.mark.parametrize('base, N, b, seed', [c for c in CASES if c[0] == 'mobile'],
                         ids=[i for i, c in zip(CASE_IDS, CASES) if c[0] == 'mobile'])
def test_base_columns_match_finite_differences_and_Ad_inv(base, N, b, seed):
    _, desc, chain, r = _build(base, N, b, seed)
    J = chain.jacobians(r)
    for k, name in enumerate(FRAMES):
        P = ref.chain_frames(desc, r)[k]                                     # (N, 3, 3)
        np.testing.assert_allclose(J._asdict()[name][..., :3], ref.base_fd(lambda: P),
                                   atol=FD_TOL, err_msg=f'frame {name}')
        Ad_inv = np.stack([ref.Ad_inv_of(P, e) for e in np.eye(3)], axis=-1)
        np.testing.assert_allclose(J._asdict()[name][..., :3], Ad_inv, atol=TOL)


def test_fixed_chain_jacobian_does_not_depend_on_base_pose():
    rng = np.random.default_rng(17)
    desc = ref.random_chain(rng, 5, 'fixed')
    r = ref.random_joints(rng, desc['joint_types'])
    J = Chain.from_description(**desc).jacobians(r)
    desc['base_pose'] = np.array([-3.0, 4.0, -2.0])
    J2 = Chain.from_description(**desc).jacobians(r)
    for a, c in zip(J, J2):
        np.testing.assert_allclose(a, c, atol=1e-12)


@pytest.mark.parametrize('base, N, b, seed', CASES, ids=CASE_IDS)
def test_body_velocities_equal_jacobian_times_rates(base, N, b, seed):
    rng, _, chain, r = _build(base, N, b, seed)
    r_dot = rng.normal(size=chain.n)
    xi_b = rng.normal(size=3)
    q_dot = np.concatenate([xi_b, r_dot]) if base == 'mobile' else r_dot
    J = chain.jacobians(r)
    xi = chain.body_velocities(r, r_dot, xi_b)
    for name in FRAMES:
        np.testing.assert_allclose(xi._asdict()[name], J._asdict()[name] @ q_dot, atol=TOL,
                                   err_msg=f'frame {name}')


@pytest.mark.parametrize('base, N, b, seed', CASES[::3], ids=CASE_IDS[::3])
def test_spatial_jacobians_match_finite_differences(base, N, b, seed):
    # V_i = (d/dt P_i) P_i^-1 in base coordinates, the same for every frame on link i.
    rng, desc, chain, r = _build(base, N, b, seed)
    if chain.n == 0:
        return
    S = chain.spatial_jacobians(r)                                          # (N, 3, n)
    e = np.eye(chain.n) * ref.EPS
    for k in range(3):
        plus = ref.chain_frames(desc, r + e)[k]
        minus = ref.chain_frames(desc, r - e)[k]
        fd = ref.vee(ref.log_near_identity(plus @ ref.inv(minus))) / (2 * ref.EPS)
        np.testing.assert_allclose(S, np.moveaxis(fd, 0, -1), atol=FD_TOL)
    r_dot = rng.normal(size=chain.n)
    np.testing.assert_allclose(chain.spatial_velocities(chain.forward_kinematics(r), r_dot),
                               S @ r_dot, atol=TOL)


# -- batching ---------------------------------------------------------------------


@pytest.mark.parametrize('base, N, b', [('mobile', 1, 0), ('mobile', 4, 1), ('mobile', 7, 6),
                                        ('fixed', 1, 0), ('fixed', 6, 0)])
def test_batch_equals_per_configuration(base, N, b):
    rng = np.random.default_rng(N * 7 + b)
    desc = ref.random_chain(rng, N, base, base_link=b)
    chain = Chain.from_description(**desc)
    M = 50
    R = ref.random_joints(rng, desc['joint_types'], size=(M,))
    R_dot = rng.normal(size=(M, chain.n))
    XI = rng.normal(size=(M, 3))
    frames, J = chain.forward_kinematics(R), chain.jacobians(R)
    xi = chain.body_velocities(R, R_dot, XI)
    assert J.g.shape == (M, N, 3, chain.n_columns)
    assert frames.h.shape == xi.f.shape == (M, N, 3)
    for m in range(M):
        for name in FRAMES:
            np.testing.assert_allclose(frames._asdict()[name][m],
                                       chain.forward_kinematics(R[m])._asdict()[name],
                                       atol=1e-14)
            np.testing.assert_allclose(J._asdict()[name][m],
                                       chain.jacobians(R[m])._asdict()[name], atol=1e-14)
            np.testing.assert_allclose(xi._asdict()[name][m],
                                       chain.body_velocities(R[m], R_dot[m],
                                                             XI[m])._asdict()[name],
                                       atol=1e-14)
    # Two leading axes.
    J2 = chain.jacobians(R.reshape(5, 10, chain.n))
    np.testing.assert_allclose(J2.h.reshape(J.h.shape), J.h, atol=1e-14)


# -- shape modes --------------------------------------------------------------------


@pytest.mark.parametrize('base, N, b, m', [('mobile', 2, 0, 1), ('mobile', 5, 2, 2),
                                           ('mobile', 8, 7, 3), ('fixed', 3, 0, 1),
                                           ('fixed', 6, 0, 4)])
def test_mode_jacobians_match_finite_differences_in_s(base, N, b, m):
    rng = np.random.default_rng(31 * N + m)
    desc = ref.random_chain(rng, N, base, base_link=b)
    n = N - 1 if base == 'mobile' else N
    B = rng.uniform(-1.0, 1.0, size=(n, m))
    desc['modes'] = B
    chain = Chain.from_description(**desc)
    s = rng.uniform(-1.0, 1.0, size=m)
    np.testing.assert_allclose(chain.joints_from_modes(s), B @ s, atol=1e-14)
    J = chain.mode_jacobians(s)
    col0 = 3 if base == 'mobile' else 0
    assert J.g.shape == (N, 3, col0 + m)
    for k, name in enumerate(FRAMES):
        fd = ref.body_fd(lambda S: ref.chain_frames(desc, S @ B.T)[k], s)
        np.testing.assert_allclose(J._asdict()[name][..., col0:], fd, atol=FD_TOL)
        if base == 'mobile':
            P = ref.chain_frames(desc, B @ s)[k]
            np.testing.assert_allclose(J._asdict()[name][..., :3], ref.base_fd(lambda: P),
                                       atol=FD_TOL)
    # Batched modes.
    S = rng.uniform(-1.0, 1.0, size=(4, m))
    np.testing.assert_allclose(chain.mode_jacobians(S).h[2], chain.mode_jacobians(S[2]).h,
                               atol=1e-14)


def test_single_column_modes_and_missing_modes():
    chain = Chain.from_description(['a', 'b', 'c'], [1.0, 1.0, 1.0], ['j1', 'j2'],
                                   modes=[1.0, -1.0])
    assert chain.modes.shape == (2, 1)
    np.testing.assert_allclose(chain.joints_from_modes([0.3]), [0.3, -0.3])
    plain = Chain.from_description(['a', 'b'], [1.0, 1.0], ['j1'])
    with pytest.raises(ValueError, match='no shape modes'):
        plain.mode_jacobians([0.1])
    with pytest.raises(ValueError, match='no shape modes'):
        plain.joints_from_modes([0.1])


# -- description and validation -----------------------------------------------------


def test_defaults():
    chain = Chain.from_description(['a', 'b', 'c', 'd'], [1.0, 2.0, 3.0, 4.0],
                                   ['j1', 'j2', 'j3'])
    assert chain.mobile and chain.n == 3 and chain.N == 4
    assert chain.joint_types == ('revolute',) * 3
    assert chain.base_link == 1                      # ceil(N / 2) in 1-based numbering
    np.testing.assert_allclose(chain.link_masses, [1.0, 2.0, 3.0, 4.0])
    assert Chain.from_description(['a', 'b', 'c'], [1, 1, 1], ['j1', 'j2']).base_link == 1
    assert Chain.from_description(['a', 'b', 'c'], [1, 1, 1], ['j1', 'j2'],
                                  base_link='c').base_link == 2
    assert Chain.from_description(['a', 'b', 'c'], [1, 1, 1], ['j1', 'j2'],
                                  base_link=0).base_link == 0
    assert Chain.from_description(['a', 'b', 'c'], [1, 1, 1], ['j1', 'j2'], joint_types=[],
                                  link_masses=[], base_link='').base_link == 1


NAMES, LENGTHS, JOINTS = ['a', 'b', 'c'], [1.0, 0.5, 2.0], ['j1', 'j2']

INVALID = {
    'negative length': ({'link_lengths': [1.0, -0.6, 2.0]},
                        r'chain\.link_lengths\[1\] = -0\.6: .*positive'),
    'zero length': ({'link_lengths': [1.0, 0.5, 0.0]}, r'chain\.link_lengths\[2\] = 0\.0'),
    'nan length': ({'link_lengths': [np.nan, 0.5, 2.0]},
                   r'chain\.link_lengths\[0\] = nan: must be finite'),
    'inf length': ({'link_lengths': [1.0, np.inf, 2.0]},
                   r'chain\.link_lengths\[1\] = inf: must be finite'),
    'text length': ({'link_lengths': [1.0, 'long', 2.0]},
                    r"chain\.link_lengths = \[1\.0, 'long', 2\.0\]: expected a list of numbers"),
    'too few lengths': ({'link_lengths': [1.0, 0.5]},
                        r'chain\.link_lengths has 2 values, expected 3'),
    'negative mass': ({'link_masses': [1.0, -2.0, 1.0]},
                      r'chain\.link_masses\[1\] = -2\.0: .*positive'),
    'zero total mass': ({'link_masses': [0.0, 0.0, 0.0]},
                        r'chain\.link_masses = \[0\.0, 0\.0, 0\.0\]: every link massless'),
    'nan mass': ({'link_masses': [1.0, 2.0, np.nan]}, r'chain\.link_masses\[2\] = nan'),
    'too many masses': ({'link_masses': [1.0, 1.0, 1.0, 1.0]},
                        r'chain\.link_masses has 4 values, expected 3'),
    'unknown joint type': ({'joint_types': ['revolute', 'helical']},
                           r"chain\.joint_types\[1\] = 'helical': must be revolute or prismatic"),
    'too few joint types': ({'joint_types': ['revolute']},
                            r'chain\.joint_types has 1 entries, expected 2'),
    'duplicate link name': ({'link_names': ['a', 'b', 'a']},
                            r"chain\.link_names\[2\] = 'a' is a duplicate"),
    'empty link name': ({'link_names': ['a', '  ', 'c']}, r'chain\.link_names\[1\] is empty'),
    'no links': ({'link_names': [], 'link_lengths': [], 'joint_names': []},
                 r'chain\.link_names is empty'),
    'non-string link name': ({'link_names': ['a', 2, 'c']},
                             r"chain\.link_names = \['a', 2, 'c'\]: expected a list of strings"),
    'duplicate joint name': ({'joint_names': ['j1', 'j1']},
                             r"chain\.joint_names\[1\] = 'j1' is a duplicate"),
    'empty joint name': ({'joint_names': ['', 'j2']}, r'chain\.joint_names\[0\] is empty'),
    'base link name': ({'base_link': 'tail'},
                       r"chain\.base_link = 'tail' is not in chain\.link_names"),
    'base link index': ({'base_link': 3}, r'chain\.base_link = 3: no such link index'),
    'negative base link index': ({'base_link': -1}, r'chain\.base_link = -1: no such link'),
    'mobile joint count': ({'joint_names': ['j1', 'j2', 'j3']},
                           r'chain\.joint_names has 3 names: a mobile chain of 3 links needs '
                           r'N - 1 = 2'),
    'fixed joint count': ({'base': 'fixed'},
                          r'chain\.joint_names has 2 names: a fixed chain of 3 links needs N = 3'),
    'unknown base': ({'base': 'floating'}, r"chain\.base = 'floating': must be mobile or fixed"),
    'short base pose': ({'base_pose': [0.0, 1.0]}, r'chain\.base_pose has 2 values, expected 3'),
    'nan base pose': ({'base_pose': [0.0, np.nan, 1.0]}, r'chain\.base_pose\[1\] = nan'),
    'modes rows': ({'modes': np.ones((3, 2))}, r'modes has shape \(3, 2\), expected \(2, m\)'),
    'modes rank': ({'modes': np.ones((2, 2, 1))},
                   r'modes has shape \(2, 2, 1\), expected \(2, m\)'),
    'modes non-finite': ({'modes': [[1.0], [np.inf]]}, r'modes contains a non-finite value'),
}


@pytest.mark.parametrize('name', list(INVALID))
def test_invalid_descriptions_name_the_field_and_value(name):
    changes, pattern = INVALID[name]
    kwargs = {'link_names': NAMES, 'link_lengths': LENGTHS, 'joint_names': JOINTS}
    kwargs.update(changes)
    with pytest.raises(ValueError, match=pattern):
        Chain.from_description(**kwargs)


# Values of the wrong type, as a ROS parameter of the wrong type (a double where a
# double array is expected) or a missing list would arrive: still a ValueError that
# names the field and the value, not a TypeError from len() or numpy's own message.
WRONG_TYPE = {
    'scalar masses': ({'link_masses': 2.0},
                      r'chain\.link_masses = 2\.0: expected a list of numbers'),
    'scalar lengths': ({'link_lengths': 1.0},
                       r'chain\.link_lengths = 1\.0: expected a list of numbers'),
    'nested lengths': ({'link_lengths': [[1.0, 0.5, 2.0]]},
                       r'chain\.link_lengths = \[\[1\.0, 0\.5, 2\.0\]\]: expected a list'),
    'missing joint names': ({'joint_names': None},
                            r'chain\.joint_names = None: expected a list of strings'),
    'missing link names': ({'link_names': None},
                           r'chain\.link_names = None: expected a list of strings'),
    'joint names as one string': ({'joint_names': 'ab'},
                                  r"chain\.joint_names = 'ab': expected a list of strings"),
    'joint types as one string': ({'joint_types': 'revolute'},
                                  r"chain\.joint_types = 'revolute': expected a list"),
    'text in modes': ({'modes': [['x', 1.0], [1.0, 1.0]]},
                      r"modes = \[\['x', 1\.0\], \[1\.0, 1\.0\]\]: expected an \(n, m\) "
                      r'matrix of numbers'),
}


@pytest.mark.parametrize('name', list(WRONG_TYPE))
def test_values_of_the_wrong_type_raise_value_error(name):
    changes, pattern = WRONG_TYPE[name]
    kwargs = {'link_names': NAMES, 'link_lengths': LENGTHS, 'joint_names': JOINTS}
    kwargs.update(changes)
    with pytest.raises(ValueError, match=pattern):
        Chain.from_description(**kwargs)


def test_every_valid_type_combination_builds():
    for types in itertools.product(['revolute', 'prismatic'], repeat=2):
        chain = Chain.from_description(NAMES, LENGTHS, JOINTS, list(types))
        assert chain.joint_types == types

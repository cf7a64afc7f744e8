"""
physics.model table: a measured connection from a file, through the node's pipeline.

The reference for sysplotter's granular swimmer is GeometricSystemPlotter's own
``four_way_symmetry`` run in Octave (test/data/README.md says how); the frame
conversion is held against the viscous model; bad tables are refused in one line and
shapes off the grid are dropped whole, never a NaN.
"""

import math

import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.body_frame import BodyFrame
from planar_kinematics.core.chain import Chain
from planar_kinematics.locomotion.table import Connection, read_table
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.runtime.update import non_finite, OUTSIDE_GRID, Pipeline, PUBLISHED
import pytest
from support.granular import GRANULAR, MAT, MODES, NAMES, reference_rows

GRANULAR = dict(GRANULAR, **{'publish.connection': True, 'odometry.enabled': True})


@pytest.fixture(autouse=True)
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv('PLANAR_KINEMATICS_CACHE', str(tmp_path))


@pytest.mark.parametrize('mode', sorted(MODES))
def test_the_node_gives_sysplotters_four_way_symmetry(mode):
    rows = reference_rows(mode)
    pipeline = Pipeline(build_config(dict(GRANULAR, **{
        'physics.table_symmetry': MODES[mode]})))
    for k, (_, a1, a2, adot1, adot2, *expected) in enumerate(rows):
        update = pipeline.joint_state(1.0 + 0.01 * k, NAMES, [a1, a2], [adot1, adot2])
        assert update.outcome == PUBLISHED, update.reason
        A = np.asarray(update.connection)
        np.testing.assert_allclose(A.ravel(), expected[:6], rtol=0.0, atol=1e-9)
        np.testing.assert_allclose(update.beta, expected[6:], rtol=0.0, atol=1e-9)


def test_the_symmetry_modes_differ_on_the_granular_data():
    # Otherwise the test above would not tell the modes apart.
    xi = {mode: reference_rows(mode)[:, 11:] for mode in MODES}
    assert np.abs(xi[1] - xi[2]).max() > 1e-3 and np.abs(xi[2] - xi[3]).max() > 1e-3


def test_shapes_off_the_grid_are_dropped_whole_and_nothing_is_nan():
    pipeline = Pipeline(build_config(dict(GRANULAR, **{'physics.table_symmetry': 'three_link'})))
    first = pipeline.joint_state(1.0, NAMES, [0.5, 0.5], [1.0, -1.0])
    assert first.outcome == PUBLISHED
    pose = pipeline.world.odometry.pose.copy() if hasattr(pipeline.world.odometry, 'pose') \
        else None
    for k, r in enumerate([[2.6, 0.0], [0.0, -2.5000001], [1e9, 0.0], [-3.0, 3.0]]):
        update = pipeline.joint_state(1.01 + 0.01 * k, NAMES, r, [1.0, 1.0])
        assert update.outcome == OUTSIDE_GRID
        assert 'outside the grid of physics.connection_table' in update.reason
        assert '[-2.5, 2.5], [-2.5, 2.5]' in update.reason and '\n' not in update.reason
        assert update.beta is None and update.connection is None
    if pose is not None:
        np.testing.assert_array_equal(pipeline.world.odometry.pose, pose)
    back = pipeline.joint_state(1.1, NAMES, [2.5, -2.5], [1.0, 1.0])   # the boundary is in
    assert back.outcome == PUBLISHED and non_finite(back) is None
    assert all(math.isfinite(x) for row in back.connection for x in row)


def _write(path, **arrays):
    np.savez(path, **arrays)
    return str(path)


def _good(n=2, points=5, frame='centered'):
    axes = {f'r{k + 1}': np.linspace(-1.0, 1.0, points) for k in range(n)}
    return dict(axes, A=np.zeros((3, n) + (points,) * n), frame=np.array(frame))


def _bad_tables(tmp_path):
    good = _good()
    nan = good['A'].copy()
    nan[1, 0, 2, 3] = np.nan
    cases = {
        'no_A': ({k: v for k, v in good.items() if k != 'A'}, r"has no 'A'"),
        'no_frame': ({k: v for k, v in good.items() if k != 'frame'}, r"has no 'frame'"),
        'decreasing': (dict(good, r2=np.linspace(1.0, -1.0, 5)), r'r2 must be an increasing'),
        'repeated': (dict(good, r1=np.array([-1.0, 0.0, 0.0, 0.5, 1.0])),
                     r'r1 must be an increasing'),
        'nan': (dict(good, A=nan), r'A is not finite everywhere'),
        'shape': (dict(good, A=np.zeros((3, 2, 5, 4))),
                  r'A has shape \(3, 2, 5, 4\): expected \(3, 2, 5, 5\)'),
        'frame': (dict(good, frame=np.array('wobbly')), r"frame = 'wobbly': must be one of"),
        'joints': (_good(n=3), r'the table has 3 joint axes, the chain 2 joints'),
        'residual': (dict(good, residual=-np.ones((3, 2, 5, 5))), r'residual .* negative'),
    }
    return {name: (_write(tmp_path / f'{name}.npz', **arrays), words)
            for name, (arrays, words) in cases.items()}


@pytest.mark.parametrize('name', ['no_A', 'no_frame', 'decreasing', 'repeated', 'nan', 'shape',
                                  'frame', 'joints', 'residual'])
def test_bad_tables_are_refused_in_one_line_naming_the_key(tmp_path, name):
    path, words = _bad_tables(tmp_path)[name]
    with pytest.raises(ValueError, match=r'physics\.connection_table = .*' + words) as error:
        build_config(dict(GRANULAR, **{'physics.connection_table': path,
                                       'physics.table_length_scale': 1.0}))
    assert '\n' not in str(error.value)


@pytest.mark.parametrize('extra, words', [
    ({'physics.connection_table': ''}, r'physics\.connection_table is empty'),
    ({'physics.connection_table': '/nonexistent/table.npz'},
     r'physics\.connection_table = .*cannot be read'),
    ({'physics.connection_table': 'table.csv'}, r'must be a \.npz .* or \.mat'),
    ({'physics.table_symmetry': 'radial'}, r"physics\.table_symmetry = 'radial': must be one"),
    ({'physics.table_interpolation': 'nearest'},
     r"physics\.table_interpolation = 'nearest': must be one of linear, cubic"),
    ({'physics.table_length_scale': 0.0}, r'physics\.table_length_scale = 0\.0: must be'),
    ({'publish.kinetic_energy': True},
     r'publish\.kinetic_energy = true: .*physics\.model = table has no kinetic energy'),
    ({'publish.power': True}, r'publish\.power = true: .*physics\.model = table has no power'),
])
def test_bad_table_parameters_are_refused_in_one_line(extra, words):
    with pytest.raises(ValueError, match=words) as error:
        build_config(dict(GRANULAR, **extra))
    assert '\n' not in str(error.value)


def test_a_mat_file_without_a_field_is_refused(tmp_path):
    from scipy.io import loadmat, savemat
    contents = {k: v for k, v in loadmat(MAT).items() if not k.startswith('__')}
    del contents['Ay2']
    savemat(tmp_path / 'broken.mat', contents)
    with pytest.raises(ValueError, match=r"physics\.connection_table = .*has no 'Ay2'"):
        build_config(dict(GRANULAR, **{'physics.connection_table': str(tmp_path / 'broken.mat')}))


def test_three_link_symmetry_needs_a_symmetric_grid(tmp_path):
    good = _good()
    path = _write(tmp_path / 'lopsided.npz', **dict(good, r1=np.linspace(-1.0, 2.0, 5)))
    with pytest.raises(ValueError, match=r'physics\.table_symmetry = three_link: the grid'):
        build_config(dict(GRANULAR, **{'physics.connection_table': path,
                                       'physics.table_symmetry': 'three_link'}))


def _viscous_table(tmp_path, frame, points=9, extent=1.2, metric=False):
    """Tabulate the viscous swimmer's A in ``frame`` (and its power metric) on a grid."""
    viscous = build_config(dict(GRANULAR, **{'physics.model': 'viscous',
                                             'body_frame.type': frame}))
    axis = np.linspace(-extent, extent, points)
    r = np.stack(np.meshgrid(axis, axis, indexing='ij'), axis=-1)          # (P, P, 2)
    A, M = viscous.physics.connection.metric(r)
    A_frame = viscous.physics.connection.in_body_frame(viscous.body_frame.frame, r)  # (P, P, 3, 2)
    arrays = {'r1': axis, 'r2': axis, 'A': np.moveaxis(A_frame, (-2, -1), (0, 1)),
              'frame': np.array(frame)}
    if metric:
        arrays['metric'] = np.moveaxis(M, (-2, -1), (0, 1))
    return _write(tmp_path / f'viscous_{frame}.npz', **arrays), axis


@pytest.mark.parametrize('table_frame, node_frame', [('com_mean', 'centered'),
                                                     ('centered', 'com_mean'),
                                                     ('com_mean', 'principal_axes')])
def test_a_table_moves_between_frames_as_the_analytic_model(tmp_path, table_frame, node_frame):
    # At grid nodes the interpolant is the node: the table's node must give what the
    # viscous model gives in the node's frame, moved through g_b.
    path, axis = _viscous_table(tmp_path, table_frame, metric=True)
    common = {'body_frame.type': node_frame, 'publish.power': True,
              'publish.frames': ['proximal', 'medial', 'distal']}
    viscous = Pipeline(build_config(dict(GRANULAR, **common, **{'physics.model': 'viscous'})))
    table = Pipeline(build_config(dict(GRANULAR, **common, **{
        'physics.connection_table': path, 'physics.table_length_scale': 1.0})))
    rng = np.random.default_rng(3)
    for k in range(30):
        r = list(rng.choice(axis, size=2))
        r_dot = list(rng.normal(size=2))
        expected = viscous.joint_state(1.0 + 0.01 * k, NAMES, r, r_dot)
        got = table.joint_state(1.0 + 0.01 * k, NAMES, r, r_dot)
        assert got.outcome == PUBLISHED == expected.outcome, got.reason
        np.testing.assert_allclose(got.beta, expected.beta, rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(got.connection, expected.connection, rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(got.power, expected.power, rtol=1e-12)
        for mine, theirs in zip(got.links, expected.links):
            np.testing.assert_allclose(mine, theirs, rtol=0.0, atol=1e-12)
    assert got.world is not None   # the odometry integrated the table's xi


@pytest.mark.parametrize('chain', [
    {'chain.link_names': ['a', 'b', 'c', 'd'], 'chain.link_lengths': [0.3, 0.5, 0.2, 0.4],
     'chain.joint_names': ['j1', 'j2', 'j3'], 'chain.base_link': 'd'},     # centered: a joint
    {'chain.joint_types': ['prismatic', 'revolute'], 'chain.base_link': 'head'},
    # Joint origins off x: the slide is off the segment heading (YAML only).
    {'chain.joint_types': ['prismatic', 'revolute'], 'chain.link_lengths': [0.4],
     'chain.joint_origins': [0.3, 0.1, 0.2, 0.35, -0.15, 0.3]},
])
@pytest.mark.parametrize('table_frame, node_frame', [('centered', 'com_mean'),
                                                     ('com_mean', 'centered')])
def test_frames_of_other_chains_and_joints(tmp_path, chain, table_frame, node_frame):
    # Nodes only: the table's per-message frame change against the viscous model's.
    base = dict(GRANULAR, **chain)
    n = len(base['chain.joint_names'])
    viscous_table = build_config(dict(base, **{'physics.model': 'viscous',
                                               'body_frame.type': table_frame}))
    axis = np.linspace(-0.6, 0.6, 3)
    r = np.stack(np.meshgrid(*[axis] * n, indexing='ij'), axis=-1)
    A = viscous_table.physics.connection.in_body_frame(viscous_table.body_frame.frame, r)
    path = _write(tmp_path / 'table.npz', **{f'r{k + 1}': axis for k in range(n)},
                  A=np.moveaxis(A, (-2, -1), (0, 1)), frame=np.array(table_frame))
    node = {'body_frame.type': node_frame, 'publish.frames': ['medial']}
    viscous = Pipeline(build_config(dict(base, **node, **{'physics.model': 'viscous'})))
    table = Pipeline(build_config(dict(base, **node, **{'physics.connection_table': path,
                                                        'physics.table_length_scale': 1.0})))
    rng = np.random.default_rng(6)
    names = base['chain.joint_names']
    for k in range(20):
        shape, rates = list(rng.choice(axis, size=n)), list(rng.normal(size=n))
        expected = viscous.joint_state(1.0 + 0.01 * k, names, shape, rates)
        got = table.joint_state(1.0 + 0.01 * k, names, shape, rates)
        assert got.outcome == PUBLISHED, got.reason
        np.testing.assert_allclose(got.beta, expected.beta, rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(got.connection, expected.connection, rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(got.links.g, expected.links.g, rtol=0.0,
                                   atol=1e-12)


def test_the_per_message_and_batch_paths_agree(tmp_path):
    path, axis = _viscous_table(tmp_path, 'com_mean', points=7)
    for interpolation in ('linear', 'cubic'):
        config = build_config(dict(GRANULAR, **{
            'physics.connection_table': path, 'physics.table_length_scale': 1.0,
            'physics.table_interpolation': interpolation}))
        r = np.random.default_rng(4).uniform(-1.2, 1.2, size=(50, 2))
        batch = config.physics.connection.local_connection(r)
        one = np.array([config.physics.connection.local_connection_one(list(q)) for q in r])
        np.testing.assert_allclose(one, batch, rtol=0.0, atol=1e-13)
        assert np.all(np.isnan(config.physics.connection.local_connection(np.array([1.3, 0.0]))))


@pytest.mark.parametrize('frame', ['centered', 'com_mean'])
def test_slides_off_the_heading_against_finite_differences(tmp_path, frame):
    # A_b = Ad_F A_F + S_F with S_F's column j F's spatial velocity for joint j at unit
    # rate, by central differences of F's pose; slides at an angle and off-x origins.
    chain = Chain.from_description(
        ['a', 'b', 'c', 'd'], [1.0], ['j1', 'j2', 'j3'], ['prismatic', 'revolute', 'prismatic'],
        base='mobile', prismatic_angles=[0.4, 0.0, 0.3],
        joint_origins=[1.0, 0.3, 0.2, 0.8, -0.2, 0.5, 0.5, 0.1, 0.1])
    axis = np.linspace(-1.0, 1.0, 5)
    A_F = np.random.default_rng(2).normal(size=(3, 3, 5, 5, 5))
    path = _write(tmp_path / 't.npz', r1=axis, r2=axis, r3=axis, A=A_F, frame=np.array(frame))
    connection = Connection(chain, read_table(path))
    F = BodyFrame.from_description(chain, kind=frame)
    r, eps = np.array([0.3, -0.2, 0.4]), 1e-6
    pose = F.beta(r)
    S = np.zeros((3, 3))
    for j in range(3):
        step = eps * np.eye(3)[j]
        d = (F.beta(r + step) - F.beta(r - step)) / (2.0 * eps)
        v = complex(d[0], d[1]) - 1j * d[2] * complex(pose[0], pose[1])
        S[:, j] = v.real, v.imag, d[2]
    expected = se2.Ad(pose) @ connection.nodes(r)[:9].reshape(3, 3) + S
    np.testing.assert_allclose(connection.local_connection(r), expected, rtol=0.0, atol=1e-8)
    np.testing.assert_allclose(connection.local_connection_one(list(r)), expected, rtol=0.0,
                               atol=1e-8)


def test_cubic_interpolation_reproduces_cubic_polynomials(tmp_path):
    # The not-a-knot spline is exact on cubics; multilinear interpolation is not.
    axes = [np.linspace(-1.0, 1.0, 6), np.array([-2.0, -1.2, -0.1, 0.4, 1.5, 2.0]),
            np.linspace(0.0, 1.0, 5)]
    grid = np.meshgrid(*axes, indexing='ij')

    def cubic(x, y, z):
        columns = np.stack([x ** 3 - y * z, y ** 2 * x + 1.0, z ** 3 * y])
        return np.stack([factor * columns for factor in (1.0, -2.0, 0.5)])   # (3, 3, ...)

    path = _write(tmp_path / 'cubic.npz', r1=axes[0], r2=axes[1], r3=axes[2],
                  A=cubic(*grid), frame=np.array('centered'))
    chain = build_config({'chain.link_names': ['a', 'b', 'c', 'd'],
                          'chain.link_lengths': [0.3] * 4,
                          'chain.joint_names': ['j1', 'j2', 'j3']}).chain
    rng = np.random.default_rng(8)
    points = np.column_stack([rng.uniform(-1, 1, 20), rng.uniform(-2, 2, 20),
                              rng.uniform(0, 1, 20)])
    expected = np.moveaxis(cubic(*points.T), -1, 0).reshape(20, -1)
    errors = {}
    for interpolation in ('cubic', 'linear'):
        connection = Connection(chain, read_table(path, interpolation=interpolation))
        got = np.array([connection.nodes_one(list(q))[:9] for q in points])
        errors[interpolation] = np.abs(got - expected).max()
    assert errors['cubic'] < 1e-12 < 1e-3 < errors['linear']


def test_a_four_joint_table_on_21_points_per_axis_loads_and_answers(tmp_path):
    axis = np.linspace(-1.0, 1.0, 21)
    A = np.random.default_rng(1).normal(size=(3, 4) + (21,) * 4)
    path = _write(tmp_path / 'five_link.npz', r1=axis, r2=axis, r3=axis, r4=axis, A=A,
                  frame=np.array('com_mean'))
    config = build_config({'chain.link_names': [f'l{k}' for k in range(5)],
                           'chain.link_lengths': [0.2] * 5,
                           'chain.joint_names': [f'j{k}' for k in range(4)],
                           'twist.source': 'connection', 'physics.model': 'table',
                           'physics.connection_table': path})
    # At a node the interpolant is that node.
    index = (3, 20, 0, 11)
    r = [axis[k] for k in index]
    np.testing.assert_allclose(config.physics.connection.nodes_one(r)[:12],
                               A[(slice(None), slice(None)) + index].ravel(), rtol=0, atol=1e-15)
    update = Pipeline(config).joint_state(1.0, config.chain.joint_names, r, [0.1] * 4)
    assert update.outcome == PUBLISHED and non_finite(update) is None


def test_the_residual_gives_the_twist_covariance_the_node_publishes(tmp_path):
    # xi_beta is linear in the table's entries and in the rates: its covariance is
    # sum_kj sd_kj^2 (d xi / d A_kj)(...)^T + sum_j var_j (d xi / d r_dot_j)(...)^T, the
    # derivatives taken here from the node's own xi on tables shifted entry by entry
    # (exact differences of a linear map), not from the covariance code.
    path, axis = _viscous_table(tmp_path, 'com_mean', points=5)
    with np.load(path) as data:
        arrays = {name: data[name] for name in data.files}
    sd = np.array([[0.01, 0.02], [0.03, 0.005], [0.2, 0.1]])
    residual = np.broadcast_to(sd[:, :, None, None], arrays['A'].shape)
    variance = [0.04, 0.09]
    common = {'body_frame.type': 'centered', 'publish.frames': ['medial'],
              'physics.table_length_scale': 1.0, 'twist.covariance': True,
              'joint_states.velocity_variance': variance}

    def xi_of(A, r, r_dot, extra=None):
        table = _write(tmp_path / 'shifted.npz', **dict(arrays, A=A, **(extra or {})))
        pipeline = Pipeline(build_config(dict(GRANULAR, **common, **{
            'physics.connection_table': table})))
        return pipeline.joint_state(1.0, NAMES, r, r_dot)

    r, r_dot = [axis[1], axis[3]], [0.7, -1.3]
    published = xi_of(arrays['A'], r, r_dot, {'residual': residual})
    assert published.outcome == PUBLISHED, published.reason
    base = np.array(published.beta)
    expected = np.zeros((3, 3))
    for k in range(3):
        for j in range(2):
            shifted = arrays['A'].copy()
            shifted[k, j] += 1.0
            d = np.array(xi_of(shifted, r, r_dot, {'residual': residual}).beta) - base
            expected += sd[k, j] ** 2 * np.outer(d, d)
    for j in range(2):
        rates = list(r_dot)
        rates[j] += 1.0
        d = np.array(xi_of(arrays['A'], r, rates, {'residual': residual}).beta) - base
        expected += variance[j] * np.outer(d, d)
    np.testing.assert_allclose(published.covariances.sigma_beta, expected, rtol=1e-9,
                               atol=1e-15)
    # And the links' twists carry theirs (positive semi-definite, not all zero).
    sigma = np.asarray(published.covariances.sigma_links.g)
    assert np.all(np.linalg.eigvalsh(sigma) > -1e-15) and sigma.max() > 0.0


def test_one_interpolation_and_one_frame_change_per_message(tmp_path, monkeypatch):
    # With twist.covariance the residual's covariance reuses the message's A_b and its
    # interpolation; the covariance is the same as computed afresh.
    path, axis = _viscous_table(tmp_path, 'com_mean', points=5)
    with np.load(path) as data:
        arrays = dict({name: data[name] for name in data.files},
                      residual=np.full((3, 2, 5, 5), 0.01))
    table = _write(tmp_path / 'residual.npz', **arrays)
    config = build_config(dict(GRANULAR, **{
        'physics.connection_table': table, 'physics.table_length_scale': 1.0,
        'twist.covariance': True, 'joint_states.velocity_variance': [0.04, 0.09]}))
    connection, calls = config.physics.connection, []
    for name in ('contains', '_to_base_one'):
        method = getattr(connection, name)
        monkeypatch.setattr(connection, name,
                            lambda *a, m=method, k=name: calls.append(k) or m(*a))
    pipeline = Pipeline(config)
    r, r_dot = [0.3, -0.45], [0.7, -1.3]
    got = pipeline.joint_state(1.0, NAMES, r, r_dot)
    assert got.outcome == PUBLISHED, got.reason
    assert sorted(calls) == ['_to_base_one', 'contains']   # contains: each interpolation
    state = config.body_frame.frame.state(r, r_dot)
    fresh = Connection(config.chain, read_table(table)).input_covariance(state, [0.04, 0.09])
    np.testing.assert_array_equal(connection.input_covariance(state, [0.04, 0.09]), fresh)


def test_without_a_residual_the_connection_covariance_is_refused(tmp_path):
    path, _ = _viscous_table(tmp_path, 'com_mean', points=3)
    with pytest.raises(ValueError, match=r'twist\.covariance = true: needs twist\.source topic'
                                         r'.*but for a physics\.model table with a residual'):
        build_config(dict(GRANULAR, **{'physics.connection_table': path,
                                       'twist.covariance': True}))


def test_a_tabulated_viscous_swimmer_swims_as_the_viscous_model(tmp_path):
    from planar_kinematics.locomotion.gait import serpenoid
    from planar_kinematics.locomotion.swim import swim
    path, _ = _viscous_table(tmp_path, 'com_mean', points=41, extent=1.0, metric=True)
    frame = {'body_frame.type': 'centered'}
    viscous = build_config(dict(GRANULAR, **frame, **{'physics.model': 'viscous'}))
    results = {}
    for interpolation in ('linear', 'cubic'):
        table = build_config(dict(GRANULAR, **frame, **{
            'physics.connection_table': path, 'physics.table_length_scale': 1.0,
            'physics.table_interpolation': interpolation}))
        gait = serpenoid(table.chain.joint_names, amplitude=0.8)
        results[interpolation] = swim(table, gait, steps=500)
    expected = swim(viscous, serpenoid(viscous.chain.joint_names, amplitude=0.8), steps=500)
    scale = np.abs(expected.displacements[0]).max()
    errors = {name: np.abs(result.displacements[0] - expected.displacements[0]).max() / scale
              for name, result in results.items()}
    assert errors['linear'] < 1e-3 and errors['cubic'] < 1e-6, errors   # 3.4e-4, 8.6e-9
    assert results['cubic'].mean_power == pytest.approx(expected.mean_power, rel=1e-4)


def test_a_gait_off_the_grid_is_refused_in_one_line():
    from planar_kinematics.locomotion.gait import serpenoid
    from planar_kinematics.locomotion.swim import swim
    config = build_config(GRANULAR)
    with pytest.raises(ValueError, match=r'the gait leaves the grid of physics\.connection_table '
                                         r'\(\[-2\.5, 2\.5\], \[-2\.5, 2\.5\]\) at r = \[') as e:
        swim(config, serpenoid(config.chain.joint_names, amplitude=2.6))
    assert '\n' not in str(e.value)


def test_grid_points_without_samples_are_marked_and_their_cells_dropped(tmp_path):
    # A fit that had no data near a grid point says so: samples 0 there and A NaN.
    path, axis = _viscous_table(tmp_path, 'com_mean', points=5)
    with np.load(path) as data:
        arrays = {name: data[name] for name in data.files}
    samples = np.full((5, 5), 12.0)
    samples[4, 4] = 0.0                                     # the corner (1.2, 1.2)
    A = arrays['A'].copy()
    A[..., 4, 4] = np.nan
    marked = _write(tmp_path / 'marked.npz', **dict(arrays, A=A, samples=samples))
    pipeline = Pipeline(build_config(dict(GRANULAR, **{
        'physics.connection_table': marked, 'physics.table_length_scale': 1.0})))
    dropped = pipeline.joint_state(1.0, NAMES, [1.0, 1.1], [0.5, 0.5])     # the corner's cell
    assert dropped.outcome == OUTSIDE_GRID and 'has no estimate' in dropped.reason
    assert 'samples 0' in dropped.reason and '\n' not in dropped.reason
    kept = pipeline.joint_state(1.01, NAMES, [0.2, 1.1], [0.5, 0.5])
    assert kept.outcome == PUBLISHED and non_finite(kept) is None
    # planar_kinematics_fit keeps its file finite: the nearest estimate filled in where
    # samples is 0.  samples 0 still means no estimate there.
    filled = _write(tmp_path / 'filled.npz', **dict(arrays, samples=samples))
    pipeline = Pipeline(build_config(dict(GRANULAR, **{
        'physics.connection_table': filled, 'physics.table_length_scale': 1.0})))
    dropped = pipeline.joint_state(1.0, NAMES, [1.0, 1.1], [0.5, 0.5])
    assert dropped.outcome == OUTSIDE_GRID and 'has no estimate' in dropped.reason
    assert pipeline.joint_state(1.01, NAMES, [0.2, 1.1], [0.5, 0.5]).outcome == PUBLISHED
    # NaN where there are samples, or inf anywhere, is still refused; so is a spline.
    for bad, words in ((dict(arrays, A=A), r'A is not finite everywhere'),
                       (dict(arrays, A=np.where(np.isnan(A), np.inf, A), samples=samples),
                        r'A is not finite everywhere where samples > 0'),
                       (dict(arrays, samples=-samples), r'samples is negative')):
        with pytest.raises(ValueError, match=words):
            build_config(dict(GRANULAR, **{'physics.connection_table': _write(
                tmp_path / 'bad.npz', **bad), 'physics.table_length_scale': 1.0}))
    with pytest.raises(ValueError, match=r'physics\.table_interpolation = cubic: .*marks grid'):
        build_config(dict(GRANULAR, **{'physics.connection_table': marked,
                                       'physics.table_interpolation': 'cubic'}))


def test_a_min_perturbation_frame_on_a_table_stays_on_its_grid():
    params = dict(GRANULAR, **{'body_frame.type': 'min_perturbation',
                               'body_frame.min_perturbation.from': 'centered',
                               'body_frame.min_perturbation.points': 7})
    config = build_config(dict(params, **{'body_frame.min_perturbation.range': 2.0}))
    update = Pipeline(config).joint_state(1.0, NAMES, [0.4, -0.3], [0.2, 0.1])
    assert update.outcome == PUBLISHED and non_finite(update) is None
    with pytest.raises(ValueError, match=r'body_frame\.min_perturbation\.range = 3: beyond the '
                                         r'grid of physics\.connection_table \(\[-2\.5, 2\.5\]'):
        build_config(dict(params, **{'body_frame.min_perturbation.range': 3.0}))

"""
The minimum-perturbation body frame (planar_kinematics.locomotion.min_perturbation).

The finite-element solvers against fields with known minimisers; the frame
against com_mean and centered in the integral norm it minimises (on a finer,
independent quadrature), convergence under grid refinement, the tabulated frame's
velocities against each other and against finite differences of beta, the cache
and the checks.
"""

import numpy as np
from planar_kinematics.core.body_frame import BodyFrame, ShapeTable
from planar_kinematics.core.chain import Chain
from planar_kinematics.locomotion import min_perturbation as mp
from planar_kinematics.locomotion.connection import Connection, Drag, physics_of
import pytest

SWIMMER = Chain.from_description(['a', 'b', 'c'], [1.0, 1.0, 1.0], ['j1', 'j2'])
DRAG = Drag.from_description(SWIMMER)


@pytest.fixture(autouse=True)
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv('PLANAR_KINEMATICS_CACHE', str(tmp_path / 'cache'))
    return tmp_path / 'cache'


def _norms(frame, extent=1.0, points=61, drag=DRAG):
    """Return int |A_beta row|^2 over the region, rows x, y, theta, on a fine grid."""
    grid = mp.Grid(SWIMMER.n, extent, points)
    A = Connection(SWIMMER, drag).in_body_frame(frame, grid.quadrature)
    return np.array([grid.integral(np.sum(A[:, k, :] ** 2, axis=-1)) for k in range(3)])


def test_theta_solver_recovers_a_potential():
    # A_theta = grad phi: the minimiser is phi - phi(0), to the discretisation error.
    def phi(r):
        return np.sin(1.3 * r[..., 0]) * r[..., 1] + 0.4 * r[..., 0] ** 2 + 0.7 * r[..., 1]

    def grad(r):
        return np.stack([1.3 * np.cos(1.3 * r[..., 0]) * r[..., 1] + 0.8 * r[..., 0],
                         np.sin(1.3 * r[..., 0]) + 0.7], axis=-1)

    errors = []
    for points in (9, 17, 33):
        grid = mp.Grid(2, 1.0, points)
        e = mp.solve_theta(grid, grad(grid.quadrature))
        nodes = grid.node_coordinates()
        errors.append(np.max(np.abs(e - (phi(nodes) - phi(np.zeros(2))))))
    assert errors[-1] < 2e-3
    assert errors[1] < 0.4 * errors[0] and errors[2] < 0.4 * errors[1]   # ~h^2


def test_translation_solver_recovers_a_known_minimiser():
    # Pick E* and A_theta; A_x, A_y making the residual vanish at E* have E* as minimiser.
    def E_star(r):
        return np.stack([0.3 * r[..., 0] * r[..., 1] - 0.2 * r[..., 1],
                         0.5 * np.cos(r[..., 0]) + 0.1 * r[..., 1] ** 2], axis=-1)

    def grad_E_star(r):
        x, y = r[..., 0], r[..., 1]
        d_ex = np.stack([0.3 * y, 0.3 * x - 0.2], axis=-1)
        d_ey = np.stack([-0.5 * np.sin(x), 0.2 * y], axis=-1)
        return d_ex, d_ey

    errors = []
    for points in (9, 17, 33):
        grid = mp.Grid(2, 1.0, points)
        q = grid.quadrature
        A_theta = np.stack([0.6 + 0.3 * q[:, 1], -0.4 + 0.2 * q[:, 0]], axis=-1)
        E = E_star(q)
        d_ex, d_ey = grad_E_star(q)
        A_x = d_ex + E[:, 1:2] * A_theta
        A_y = d_ey - E[:, 0:1] * A_theta
        e_x, e_y = mp.solve_translation(grid, A_x, A_y, A_theta)
        expected = E_star(grid.node_coordinates())
        errors.append(max(np.max(np.abs(e_x - expected[:, 0])),
                          np.max(np.abs(e_y - expected[:, 1]))))
    # O(h^2), with a large constant: a constant shift is penalised only through A_theta.
    assert errors[-1] < 0.03
    assert errors[1] < 0.4 * errors[0] and errors[2] < 0.4 * errors[1]


@pytest.mark.parametrize('start', ['com_mean', 'centered'])
def test_min_perturbation_is_smaller_than_its_start_frame_in_the_minimised_norm(start):
    frame = mp.min_perturbation_frame(SWIMMER, DRAG, start, extent=1.0, points=31)
    start_frame = BodyFrame.from_description(SWIMMER, start)
    optimised, original = _norms(frame), _norms(start_frame)
    assert optimised[2] < 0.05 * original[2]                # the theta row, minimised first
    assert optimised[:2].sum() < original[:2].sum()         # then the translation rows
    assert optimised.sum() < 0.2 * original.sum()
    com_mean = _norms(BodyFrame.from_description(SWIMMER, 'com_mean'))
    assert optimised.sum() < com_mean.sum()


def test_min_perturbation_converges_as_the_grid_is_refined():
    probes = np.array([[0.0, 0.0], [0.3, -0.5], [-0.7, 0.2], [0.9, 0.9]])
    E, norms = [], []
    for points in (9, 17, 33, 65):
        table = mp.compute_table(SWIMMER, DRAG, 'com_mean', 1.0, points)
        E.append(table.evaluate(probes)[0])
        frame = BodyFrame.from_description(SWIMMER, 'min_perturbation', table=table)
        norms.append(_norms(frame, points=41).sum())
    changes = [np.max(np.abs(b - a)) for a, b in zip(E, E[1:])]
    assert changes[2] < 0.5 * changes[1] < 0.25 * changes[0]
    assert changes[2] < 1e-3
    # The minimised norm decreases as the (nested) Q1 spaces grow and settles at second
    # order: each halving of h shrinks its change about 4 times.
    steps = np.diff(norms)
    assert np.all(steps < 0.0), norms
    assert abs(steps[2]) < 0.35 * abs(steps[1]) < 0.35 ** 2 * abs(steps[0]), steps
    assert abs(steps[0]) > 1e-3 * norms[3]
    np.testing.assert_allclose(E[-1][0, 2], 0.0, atol=1e-12)        # E_theta(0) = 0


@pytest.mark.parametrize('start, base_link', [('com_mean', 'b'), ('centered', 'a')])
def test_tabulated_frame_velocities_agree_across_paths_and_with_finite_differences(
        start, base_link):
    # beta_0 away from g_b (z != 0), so that the batch path's -i E_dot_theta z term of
    # v_beta counts (centered on the middle link of a swimmer based there has z = 0).
    chain = Chain.from_description(['a', 'b', 'c'], [1.0, 1.0, 1.0], ['j1', 'j2'],
                                   base_link=base_link)
    frame = mp.min_perturbation_frame(chain, Drag.from_description(chain), start, 1.0, 41,
                                      offset=(0.1, -0.05, 0.2))
    rng = np.random.default_rng(3)
    for _ in range(4):
        r, r_dot, xi_b = rng.uniform(-0.9, 0.9, 2), rng.normal(size=2), rng.normal(size=3)
        q_dot = np.concatenate([xi_b, r_dot])
        _, xi_one = frame.update(r.tolist(), r_dot.tolist(), xi_b.tolist(), points=())
        np.testing.assert_allclose(xi_one, frame.xi_beta(r, r_dot, xi_b), atol=1e-12)
        np.testing.assert_allclose(frame.jacobian(r) @ q_dot, xi_one, atol=1e-12)
        np.testing.assert_allclose(frame.xi_b_from_xi_beta(r, r_dot, xi_one), xi_b, atol=1e-12)
        _, xi_back = frame.update(r.tolist(), r_dot.tolist(), list(xi_one), 'body', points=())
        np.testing.assert_allclose(xi_back, xi_one, atol=1e-12)
        # d beta / d r is the derivative of the interpolated beta that TF publishes (was
        # an interpolated gradient table, 2 % of |d beta / d r| off): central differences
        # inside the cell agree to their own error.
        eps = 1e-7
        fd = np.stack([(frame.beta(r + eps * e) - frame.beta(r - eps * e)) / (2 * eps)
                       for e in np.eye(2)], axis=-1)
        np.testing.assert_allclose(frame.d_beta_d_r(r), fd, atol=1e-7)


def test_shapes_outside_the_grid():
    frame = mp.min_perturbation_frame(SWIMMER, DRAG, extent=0.5, points=11)
    assert frame.table.contains([0.5, -0.5]) and not frame.table.contains([0.51, 0.0])
    with pytest.raises(ValueError, match=r'outside the min_perturbation grid \(\+-0.5'):
        frame.update([0.6, 0.0], [0.0, 0.0])
    xi = frame.xi_beta(np.array([[0.1, 0.1], [0.7, 0.0]]), np.ones((2, 2)), np.zeros(3))
    assert np.all(np.isfinite(xi[0])) and np.all(np.isnan(xi[1]))


def test_table_is_cached_by_chain_and_grid(cache, monkeypatch):
    first = mp.min_perturbation_frame(SWIMMER, DRAG, extent=0.8, points=15)
    assert len(list(cache.glob('min_perturbation_*.npz'))) == 1

    def fail(*args):
        raise AssertionError('recomputed a cached table')

    monkeypatch.setattr(mp, 'compute_table', fail)
    again = mp.min_perturbation_frame(SWIMMER, DRAG, extent=0.8, points=15)
    np.testing.assert_array_equal(again.table.values, first.table.values)
    monkeypatch.undo()
    monkeypatch.setenv('PLANAR_KINEMATICS_CACHE', str(cache))
    other = Chain.from_description(['a', 'b', 'c'], [1.0, 1.2, 1.0], ['j1', 'j2'])
    mp.min_perturbation_frame(other, Drag.from_description(other), extent=0.8, points=15)
    mp.min_perturbation_frame(SWIMMER, DRAG, extent=0.8, points=17)
    assert len(list(cache.glob('min_perturbation_*.npz'))) == 3


def test_min_perturbation_cache_key_includes_drag_ratio(cache, tmp_path, monkeypatch):
    # The drag ratio changes A, so E: a table cached for k = 2 must not serve k = 8 (it was
    # reused silently, 0.11 off in E, and persisted in ~/.ros across restarts).
    slender = mp.min_perturbation_frame(SWIMMER, DRAG, extent=0.8, points=15)
    snake = Drag.from_description(SWIMMER, drag_ratio=8.0)
    again = mp.min_perturbation_frame(SWIMMER, snake, extent=0.8, points=15)
    assert len(list(cache.glob('min_perturbation_*.npz'))) == 2
    # Expected: the same description solved in an empty cache.
    monkeypatch.setenv('PLANAR_KINEMATICS_CACHE', str(tmp_path / 'empty'))
    fresh = mp.min_perturbation_frame(SWIMMER, snake, extent=0.8, points=15)
    np.testing.assert_array_equal(again.table.values, fresh.table.values)
    # And it is the better frame for k = 8 in the norm it minimises (finer quadrature).
    assert _norms(again, 0.8, drag=snake).sum() < _norms(slender, 0.8, drag=snake).sum()


def test_min_perturbation_cache_key_includes_the_com_offsets(cache, tmp_path, monkeypatch):
    # Offsets change a momentum model's A, so E: chains that differ only in their centres
    # of mass must not share a table.
    centred = physics_of(SWIMMER, 'floating')
    offset = physics_of(SWIMMER, 'floating', com_offsets=[[0.2, 0.1], [0.0, 0.0], [-0.1, 0.15]])
    first = mp.min_perturbation_frame(SWIMMER, centred, extent=0.8, points=15)
    again = mp.min_perturbation_frame(SWIMMER, offset, extent=0.8, points=15)
    assert len(list(cache.glob('min_perturbation_*.npz'))) == 2, 'one table for both chains'
    # Expected: the same description solved in an empty cache, and not the centred table.
    monkeypatch.setenv('PLANAR_KINEMATICS_CACHE', str(tmp_path / 'empty'))
    fresh = mp.min_perturbation_frame(SWIMMER, offset, extent=0.8, points=15)
    np.testing.assert_array_equal(again.table.values, fresh.table.values)
    assert np.abs(fresh.table.values - first.table.values).max() > 1e-3


def test_an_unwritable_cache_is_skipped_with_a_message(tmp_path, monkeypatch):
    blocker = tmp_path / 'file'
    blocker.write_text('not a directory')
    monkeypatch.setenv('PLANAR_KINEMATICS_CACHE', str(blocker / 'cache'))
    lines = []
    frame = mp.min_perturbation_frame(SWIMMER, DRAG, extent=0.5, points=9, log=lines.append)
    assert frame.table.points == 9 and 'cannot cache the table' in lines[0]


@pytest.mark.parametrize('chain, start, extent, points, message', [
    (SWIMMER, 'link', 1.0, 31, 'body_frame.min_perturbation.from'),
    (SWIMMER, 'com_mean', 0.0, 31, 'body_frame.min_perturbation.range = 0.0'),
    (SWIMMER, 'com_mean', float('nan'), 31, 'body_frame.min_perturbation.range = nan'),
    (SWIMMER, 'com_mean', 1.0, 2, 'body_frame.min_perturbation.points = 2'),
    (SWIMMER, 'com_mean', 1.0, 31.5, 'body_frame.min_perturbation.points = 31.5'),
    (Chain.from_description([f'l{i}' for i in range(5)], [1.0] * 5,
                            [f'j{i}' for i in range(4)]), 'com_mean', 1.0, 11,
     'needs 1 to 3 shape variables, this chain has 4'),
    (Chain.from_description(['a', 'b'], [1.0, 1.0], ['j1', 'j2'], base='fixed'), 'com_mean',
     1.0, 11, 'needs chain.base mobile'),
])
def test_min_perturbation_description_is_checked(chain, start, extent, points, message):
    with pytest.raises(ValueError, match=message):
        mp.validate(chain, start, extent, points)


def test_shape_table_interpolates_multilinear_data_exactly():
    # E linear in r is reproduced exactly between nodes, and so is its gradient (the
    # interpolant's derivative; no gradient is tabulated).
    extent, points = 0.7, 5
    axis = np.linspace(-extent, extent, points)
    R = np.stack(np.meshgrid(axis, axis, axis, indexing='ij'), axis=-1)
    W = np.array([[0.2, -0.1, 0.3], [0.5, 0.0, -0.4], [0.1, 0.2, 0.3]])
    values = R @ W.T
    table = ShapeTable(extent, values)
    r = np.array([0.13, -0.61, 0.42])
    E, dE = table.evaluate(r)
    np.testing.assert_allclose(E, W @ r, atol=1e-14)
    np.testing.assert_allclose(dE, W, atol=1e-14)
    E_one, dE_one = table.evaluate_one(r.tolist())
    np.testing.assert_allclose(E_one, W @ r, atol=1e-14)
    np.testing.assert_allclose(dE_one, W, atol=1e-14)


def test_three_shape_variables_and_the_iterative_solver(monkeypatch):
    four = Chain.from_description(['a', 'b', 'c', 'd'], [1.0, 0.8, 0.8, 1.0], ['j1', 'j2', 'j3'])
    drag = Drag.from_description(four)
    direct = mp.compute_table(four, drag, 'centered', 0.8, 7)
    monkeypatch.setattr(mp, 'DIRECT_MAX_UNKNOWNS', 0)      # conjugate gradients everywhere
    iterative = mp.compute_table(four, drag, 'centered', 0.8, 7)
    np.testing.assert_allclose(iterative.values, direct.values, atol=1e-7)
    frame = BodyFrame.from_description(four, 'min_perturbation', table=direct, start='centered')
    grid = mp.Grid(3, 0.8, 9)
    connection = Connection(four, drag)
    start = BodyFrame.from_description(four, 'centered')
    norms = [grid.integral(np.sum(connection.in_body_frame(f, grid.quadrature) ** 2,
                                  axis=(-1, -2))) for f in (frame, start)]
    assert norms[0] < norms[1]


def test_a_grid_too_wide_to_give_a_finite_frame_is_refused(cache):
    # Finite but huge: the grid spacing overflows and the table was all NaN, accepted, so
    # every update of the node and the bag tool was dropped as non-finite.
    with pytest.raises(ValueError, match='body_frame.min_perturbation.range = 1e.308'):
        mp.min_perturbation_frame(SWIMMER, DRAG, extent=1e308, points=5)
    assert not list(cache.glob('min_perturbation_*.npz'))


def test_a_non_finite_cached_table_is_recomputed(cache):
    frame = mp.min_perturbation_frame(SWIMMER, DRAG, extent=0.5, points=9)
    (path,) = cache.glob('min_perturbation_*.npz')
    values = frame.table.values.copy()
    values[3, 4, 1] = np.nan
    np.savez(path, extent=0.5, values=values)
    again = mp.min_perturbation_frame(SWIMMER, DRAG, extent=0.5, points=9)
    np.testing.assert_array_equal(again.table.values, frame.table.values)

"""
Curvature and gait optimisation on every physics model.

Viscous, floating, perfect_fluid, wheeled and a measured table.

Expected values come from outside the code under test: central finite differences of
each model's own A_beta (``connection.in_body_frame``, the node's path), the se(2)
bracket as the commutator of hat matrices (support.reference_kinematics), the
analytic viscous model a table was sampled from, and loops whose winding is known by
construction (a circle, a figure eight, the fourth harmonic).
"""

import numpy as np
from planar_kinematics.core.threads import single_threaded_blas
from planar_kinematics.locomotion import optimize as optimal
from planar_kinematics.locomotion.connection import CONDITION_LIMIT
from planar_kinematics.locomotion.curvature import constraint_curvature, height_functions
from planar_kinematics.pipeline.config.parameters import build_config
import pytest
from support.reference_kinematics import hat, vee
from support.swimmers import swimmer_values

LENGTHS = (1.0, 0.8, 1.2)
H = 1e-6


def _bracket(a, b):
    """Return [a, b] of twists ``(..., 3)`` from the hat matrices' commutator."""
    out = np.zeros(np.broadcast(a, b).shape)
    for index in np.ndindex(out.shape[:-1]):
        X, Y = hat(a[index]), hat(b[index])
        out[index] = vee(X @ Y - Y @ X)
    return out


def _values(model, kind='com_mean', lengths=LENGTHS):
    values = swimmer_values(lengths, kind=kind)
    values['physics.model'] = model
    if model == 'wheeled':
        values['physics.wheels'] = ['l0', 'l1', 'l2']
    return values


def _table(tmp_path, interpolation, points=9, extent=1.2, frame='com_mean', metric=False):
    """Return the values of a table sampled from the viscous model in ``frame``."""
    viscous = build_config(_values('viscous', frame))
    axis = np.linspace(-extent, extent, points)
    r = np.stack(np.meshgrid(axis, axis, indexing='ij'), axis=-1)
    A_F = viscous.physics.connection.in_body_frame(viscous.body_frame.frame, r)   # (P, P, 3, 2)
    arrays = {'r1': axis, 'r2': axis, 'A': np.moveaxis(A_F, (-2, -1), (0, 1)),
              'frame': np.array(frame)}
    if metric:
        arrays['metric'] = np.moveaxis(viscous.physics.connection.metric(r)[1], (-2, -1), (0, 1))
    path = tmp_path / f'table_{interpolation}_{points}.npz'
    np.savez(path, **arrays)
    values = _values('table', 'centered')
    values.update({'physics.connection_table': str(path),
                   'physics.table_interpolation': interpolation})
    return values, axis


def _fd_curvature(config, r):
    """Return D(-A_beta)_01 from central differences of the model's A_beta and the hat bracket."""
    def A_beta(r):
        return config.physics.connection.in_body_frame(config.body_frame.frame, r)

    dA = [(A_beta(r + H * e) - A_beta(r - H * e)) / (2 * H) for e in np.eye(2)]
    A = A_beta(r)
    return A, -(dA[0][..., :, 1] - dA[1][..., :, 0]) + _bracket(A[..., :, 0], A[..., :, 1])


def _off_faces(r, axis, margin=1e-4):
    """Keep the shapes at least ``margin`` from every cell face of ``axis``."""
    distance = np.min(np.abs(r[..., None] - axis), axis=-1).min(axis=-1)
    return r[distance > margin]


@pytest.mark.parametrize('model', ['viscous', 'floating', 'perfect_fluid', 'wheeled',
                                   'table_linear', 'table_cubic'])
def test_every_models_curvature_is_the_formula_on_its_own_connection(tmp_path, model):
    rng = np.random.default_rng(28)
    if model.startswith('table'):
        values, axis = _table(tmp_path, model.split('_')[1])
        r = _off_faces(rng.uniform(-1.1, 1.1, (12, 2)), axis)
    else:
        values = _values(model)
        r = rng.uniform(-1.2, 1.2, (8, 2))
        if model == 'wheeled':     # off the singular line alpha1 ~ alpha2
            r[:, 1] = r[:, 0] + rng.choice([-1.0, 1.0], 8) * rng.uniform(0.4, 1.0, 8)
    config = build_config(values)
    A, F = constraint_curvature(config, r)
    A_fd, expected = _fd_curvature(config, r)
    np.testing.assert_allclose(A, A_fd, rtol=0, atol=1e-13 * np.abs(A_fd).max())
    np.testing.assert_allclose(F[..., :, 0, 1], expected, rtol=0,
                               atol=1e-7 * np.abs(expected).max())
    np.testing.assert_allclose(F, -np.swapaxes(F, -1, -2), atol=1e-15)


@pytest.mark.parametrize('interpolation, points', [('linear', 161), ('cubic', 41)])
def test_a_tables_curvature_is_the_sampled_models_within_its_interpolation_error(
        tmp_path, interpolation, points):
    """
    The tolerance is the interpolation error of A itself, divided by the grid step.

    Linear: A's error at a cell's centre is ~h^2 |A''| / 8 and its derivative's within
    the cell ~h |A''| / 2, so 8 / h times A's worst error bounds the curvature's; a
    cubic spline loses one power of h per derivative as well.
    """
    values, axis = _table(tmp_path, interpolation, points, frame='com_mean')
    h = axis[1] - axis[0]
    table = build_config(values)
    analytic = build_config(_values('viscous', 'centered'))
    centres = axis[:-1] + h / 2
    mid = np.stack(np.meshgrid(centres, centres, indexing='ij'), axis=-1)[::4, ::4]
    A_table, _ = constraint_curvature(table, mid)
    A_true, _ = constraint_curvature(analytic, mid)
    tolerance = 8.0 / h * np.abs(A_table - A_true).max()
    r = _off_faces(np.random.default_rng(3).uniform(-1.1, 1.1, (40, 2)), axis, 1e-6)
    _, F_table = constraint_curvature(table, r)
    _, F_true = constraint_curvature(analytic, r)
    error = np.abs(F_table - F_true).max()
    assert 0.0 < error <= tolerance, (error, tolerance)
    assert tolerance < 0.05 * np.abs(F_true).max(), tolerance


def test_the_wheeled_height_functions_are_nan_on_the_singular_set_and_finite_elsewhere():
    config = build_config(_values('wheeled', 'com_mean', (1.0, 1.0, 1.0)))
    heights = height_functions(config, 1.5, 31)
    r = np.stack(np.meshgrid(heights.r1, heights.r2, indexing='ij'), axis=-1)
    _, condition, _ = config.physics.connection.solve(r)
    singular = ~(condition <= CONDITION_LIMIT)
    # Equal links: singular where alpha1 = alpha2, the grid's diagonal.
    assert singular[np.diag_indices(31)].all() and singular.sum() == 31
    for values in (heights.ccf, heights.A.reshape(6, 31, 31)):
        assert np.all(np.isnan(values[:, singular]))
        assert np.all(np.isfinite(values[:, ~singular]))


# -- the optimiser on every model -------------------------------------------------

def _granular():
    from support.granular import GRANULAR
    return dict(GRANULAR, **{'chain.base_link': 'middle'})


@pytest.mark.parametrize('model', ['viscous', 'floating', 'perfect_fluid', 'wheeled', 'table'])
def test_every_model_optimises_to_a_simple_loop(model):
    """One harmonic, one start: the optimum beats its start, is finite and one simple loop."""
    values = _granular() if model == 'table' else _values(model)
    config = build_config(values)
    direction = 'theta' if model == 'floating' else 'x'
    result = optimal.optimize(config, 'displacement', direction, harmonics=1, keep=1)
    problem = optimal.Problem(config, 1)
    start = max(optimal._finite_value(problem, p, 'displacement', direction)
                for p in optimal.starts(problem.basis, optimal.DEFAULT_RANGE))
    assert np.all(np.isfinite(result.displacement)) and np.isfinite(result.cost)
    assert result.value >= start > 0.0, (result.value, start)
    assert abs(result.loop.turning) == 1 and result.loop.crossings == 0, result.loop
    assert result.warnings == ()
    if model == 'wheeled':
        p = problem.basis.parameters(result.gait)
        B, _ = problem.basis.matrices(np.linspace(0.0, 2 * np.pi, 400))
        margin, _ = config.physics.connection.singular_margin(B @ p)
        # imposed at the constraint phases: between them it may dip a little
        assert np.all(np.abs(margin) >= 0.9 * optimal.SINGULAR_MARGIN)
        assert len(set(np.sign(margin))) == 1


@single_threaded_blas
@pytest.mark.parametrize('model', ['wheeled', 'table'])
def test_cycle_gradients_of_the_wheeled_and_table_models(tmp_path, model):
    """Central differences of the optimiser's own cycle (a cubic table: smooth in p)."""
    if model == 'table':
        values = _table(tmp_path, 'cubic', 13, 2.0, metric=True)[0]
        scale, centre = 0.3, 0.0
    else:
        values, scale, centre = _values('wheeled'), 0.15, 0.8
    problem = optimal.Problem(build_config(values), harmonics=2, steps=48)
    p = np.random.default_rng(5).normal(scale=scale, size=problem.basis.size)
    p[0], p[1] = centre, -centre         # the wheeled loop off alpha1 = alpha2
    cycle = problem.cycle(p)
    for i in range(len(p)):
        e = np.zeros(len(p))
        e[i] = 1e-6
        plus, minus = problem.cycle(p + e, gradient=False), problem.cycle(p - e, gradient=False)
        np.testing.assert_allclose(cycle.d_displacement[:, i],
                                   (plus.displacement - minus.displacement) / 2e-6, atol=1e-7)
        assert cycle.d_cost[i] == pytest.approx((plus.cost - minus.cost) / 2e-6, abs=1e-7)
        assert cycle.d_action[i] == pytest.approx((plus.action - minus.action) / 2e-6,
                                                  abs=1e-6)


# -- loops a robot can run --------------------------------------------------------

def _loop(cos, sin, mean=(0.0, 0.0)):
    basis = optimal.Basis(2, len(cos[0]))
    return basis, np.concatenate([mean, np.ravel(cos), np.ravel(sin)])


@pytest.mark.parametrize('cos, sin, turning, crossings', [
    ([[1.0, 0.0], [0.0, 0.0]], [[0.0, 0.0], [1.0, 0.0]], 1, 0),           # a circle
    ([[0.0, 0.0], [1.0, 0.0]], [[1.0, 0.0], [0.0, 0.0]], -1, 0),          # the other way
    ([[1.0, 0.0], [0.0, 0.0]], [[0.0, 0.0], [0.0, 1.0]], 0, 1),           # a figure eight
    ([[0.1, 0.0, 0.0, 1.0], [0.0] * 4], [[0.0] * 4, [0.0, 0.0, 0.0, 1.0]], 4, 15)])
def test_the_loop_check_counts_windings_and_crossings(cos, sin, turning, crossings):
    loop = optimal.loop_check(*_loop(cos, sin))
    assert (loop.turning, loop.crossings) == (turning, crossings)


def test_a_loop_that_winds_four_times_is_flagged_and_the_optimum_winds_once():
    """The README's old displacement gait (4th harmonic dominant) against today's."""
    basis, p = _loop([[-0.015, -0.006, -0.004, -0.936], [-0.021, -0.012, -0.011, -1.745]],
                     [[0.007, 0.004, 0.002, -1.460], [0.003, 0.001, -0.001, 0.116]])
    loop = optimal.loop_check(basis, p)
    assert abs(loop.turning) == 4 and loop.crossings > 0
    lines = optimal.violations(loop, 135.0, 22.4, max_power=5.0)
    assert len(lines) == 2 and 'winds -4 time(s)' in lines[0] and 'max_power 5' in lines[1]
    config = build_config(swimmer_values(kind='com_mean'))
    result = optimal.optimize(config, 'displacement', 'x', harmonics=4, keep=1)
    assert abs(result.loop.turning) == 1 and result.loop.crossings == 0
    assert result.warnings == ()


def test_the_power_and_length_bounds_hold():
    config = build_config(swimmer_values(kind='com_mean'))
    free = optimal.optimize(config, 'displacement', 'x', harmonics=2, keep=1)
    bounded = optimal.optimize(config, 'displacement', 'x', harmonics=2, keep=1,
                               max_power=0.5 * free.mean_power,
                               max_length=0.8 * free.cost)
    assert bounded.mean_power <= 0.5 * free.mean_power * (1 + 1e-6)
    assert bounded.cost <= 0.8 * free.cost * (1 + 1e-6)
    assert 0.0 < bounded.displacement[0] < free.displacement[0]
    assert bounded.warnings == ()
    wheeled = build_config(_values('wheeled'))
    with pytest.raises(ValueError, match='^max_power = 1: physics.model wheeled has no power'):
        optimal.optimize(wheeled, max_power=1.0)


def test_a_longer_chains_loop_is_checked_in_its_principal_plane():
    """Three joints: a travelling wave is one simple loop; its fourth harmonic winds four times."""
    psi = 2 * np.pi / 3
    cos = [[np.cos(j * psi)] for j in range(3)]
    sin = [[np.sin(j * psi)] for j in range(3)]
    basis = optimal.Basis(3, 1)
    loop = optimal.loop_check(basis, np.concatenate([np.zeros(3), np.ravel(cos), np.ravel(sin)]))
    assert abs(loop.turning) == 1 and loop.crossings == 0
    basis = optimal.Basis(3, 4)
    wound = np.zeros(basis.size)
    for j in range(3):
        wound[3 + 4 * j + 3], wound[3 + 12 + 4 * j + 3] = np.cos(j * psi), np.sin(j * psi)
        wound[3 + 4 * j] = 0.1 * np.cos(j * psi)
    loop = optimal.loop_check(basis, wound)
    assert abs(loop.turning) == 4 and loop.crossings > 0

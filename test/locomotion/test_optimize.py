"""
Gait optimisation (planar_kinematics.locomotion.optimize) and Fourier gait files.

Expected values come from outside the optimiser: central finite differences of
its own cycle (for the gradients), a brute-force search over ellipses and circles
integrated here on the fast connection in beta, and scipy's adaptive Runge-Kutta
on the reconstruction equation with the readable connection and power metric,
fed by a Fourier series evaluated here from the YAML file.

The optimiser's objective uses optimize.STEPS integration steps (relative error
~ 1e-3 against the exact cycle); the comparisons that need the exact cycle use
the reported values (Richardson on REPORT_STEPS, ~ 1e-10) or 2048 steps.
"""

import itertools
import math

import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.threads import single_threaded_blas
from planar_kinematics.locomotion import optimize as optimal
from planar_kinematics.locomotion.connection import (Connection, connection_in_body_frame,
                                                     local_connection, MODELS, power_metric)
from planar_kinematics.locomotion.errors import ArgumentError
from planar_kinematics.locomotion.gait import fourier_gait_from_document, read_gait_file
from planar_kinematics.locomotion.swim import swim
from planar_kinematics.offline import gait_tool
from planar_kinematics.pipeline.config.driver_config import gait_from_values
from planar_kinematics.pipeline.config.parameters import build_config
import pytest
from scipy.integrate import quad, solve_ivp
from support.model import write_params
from support.reference_kinematics import expm, hat, inv, log_near_identity, vee
from support.swimmers import swimmer_config, swimmer_values
import yaml

R = optimal.DEFAULT_RANGE
KEYS = ['joint_names', 'period', 'mean', 'cos', 'sin', 'objective', 'direction',
        'displacement', 'cost', 'efficiency', 'params']


def test_right_jacobian_is_the_derivative_of_the_exponential():
    rng = np.random.default_rng(4)
    for eta in [*rng.normal(size=(5, 3)), np.array([0.3, -0.2, 1e-7]), np.zeros(3)]:
        h = 1e-6
        columns = []
        for a in range(3):
            e = np.zeros(3)
            e[a] = h
            step = inv(expm(hat(eta))) @ expm(hat(eta + e))
            back = inv(expm(hat(eta))) @ expm(hat(eta - e))
            columns.append((vee(log_near_identity(step)) - vee(log_near_identity(back)))
                           / (2 * h))
        np.testing.assert_allclose(optimal.right_jacobian(eta), np.array(columns).T,
                                   atol=1e-8)


@pytest.mark.parametrize('lengths, base_link, kind', [
    ((1.0, 1.0, 1.0), 1, 'centered'), ((1.0, 1.0, 1.0), 1, 'com_mean'),
    ((0.6, 1.0, 0.8, 1.2), 3, 'link'), ((1.0, 1.0, 1.0), 1, 'min_perturbation')])
def test_cycle_gradients_are_the_derivatives_of_the_cycle(lengths, base_link, kind):
    config = swimmer_config(lengths, base_link, kind)
    problem = optimal.Problem(config, harmonics=2, steps=48)
    # scale 0.2: r(0) stays on a min_perturbation table (range 1), away from its faces
    p = np.random.default_rng(5).normal(scale=0.2, size=problem.basis.size)
    cycle = problem.cycle(p)
    h = 1e-6
    d_displacement, d_cost = [], []
    for i in range(len(p)):
        e = np.zeros(len(p))
        e[i] = h
        plus, minus = problem.cycle(p + e, gradient=False), problem.cycle(p - e, gradient=False)
        d_displacement.append((plus.displacement - minus.displacement) / (2 * h))
        d_cost.append((plus.cost - minus.cost) / (2 * h))
    np.testing.assert_allclose(cycle.d_displacement, np.array(d_displacement).T, atol=1e-8)
    np.testing.assert_allclose(cycle.d_cost, d_cost, atol=1e-8)


# -- the three-link viscous swimmer: equal links, drag ratio 2, centered frame --------

@pytest.fixture(scope='module')
def optimised(tmp_path_factory):
    """Run planar_kinematics_gait optimize for displacement and efficiency along x."""
    folder = tmp_path_factory.mktemp('gaits')
    params = write_params(folder / 'swimmer.yaml', swimmer_values())
    files = {}
    for objective in optimal.OBJECTIVES:
        files[objective] = folder / f'{objective}.yaml'
        assert gait_tool.main(['optimize', '--params', str(params), '--objective', objective,
                               '--direction', 'x', '--out', str(files[objective])]) == 0
    return swimmer_config(), files


@single_threaded_blas
def _ellipses(config, e, steps):
    """
    Return beta's displacement (E, 3) and metric length (E,) of a batch of ellipses.

    r1 = c1 + a1 cos phi, r2 = c2 + a2 cos(phi - psi) for rows (c1, c2, a1, a2, psi) of e.
    """
    connection = Connection(config.chain, config.physics.drag)
    phi = 2 * np.pi * (np.arange(steps) + 0.5) / steps
    c1, c2, a1, a2, psi = (x[:, None] for x in np.asarray(e).T)
    r = np.stack([c1 + a1 * np.cos(phi), c2 + a2 * np.cos(phi - psi)], axis=-1)
    r_prime = np.stack([-a1 * np.sin(phi) + 0 * c2, -a2 * np.sin(phi - psi)], axis=-1)
    A, M = connection.metric(r)
    A_beta = connection_in_body_frame(config.body_frame.frame, r, A)
    steps_exp = se2.exp(-(A_beta @ r_prime[..., None])[..., 0] * (2 * np.pi / steps))
    g = np.zeros((len(e), 3))
    for k in range(steps):
        g = se2.compose(g, steps_exp[:, k])
    speed = np.sqrt(np.einsum('eki,ekij,ekj->ek', r_prime, M, r_prime))
    return g, speed.sum(axis=-1) * (2 * np.pi / steps)


def _feasible(e):
    return e[(np.abs(e[:, 0]) + e[:, 2] <= R) & (np.abs(e[:, 1]) + e[:, 3] <= R)
             & (e[:, 2] > 0) & (e[:, 3] > 0)]


def _brute_force(config, score, circles=False):
    """Return the best (c1, c2, a1, a2, psi) by a grid search, then three finer grids."""
    axis = np.linspace(-R / 2, R / 2, 5)
    radii = np.linspace(0.2 * R, R, 5)
    if circles:
        grid = [(c1, c2, a, a, psi) for c1, c2, a in itertools.product(axis, axis, radii)
                for psi in (-np.pi / 2, np.pi / 2)]
    else:
        grid = itertools.product(axis, axis, radii, radii,
                                 np.linspace(-np.pi, np.pi, 12, endpoint=False))
    candidates = _feasible(np.array(list(grid)))
    best = candidates[np.argmax(score(*_ellipses(config, candidates, 64)))]
    for level in range(3):
        span = np.array([R / 4, R / 4, R / 4, R / 4, np.pi / 6]) / 2 ** level
        steps = [np.linspace(-s, s, 5) for s in span]
        if circles:
            local = np.array([best + (d1, d2, d3, d3, 0.0)
                              for d1, d2, d3 in itertools.product(*steps[:3])])
        else:
            local = np.array([best + d for d in itertools.product(*steps)])
        local = _feasible(local)
        best = local[np.argmax(score(*_ellipses(config, local, 64)))]
    return score(*_ellipses(config, best[None], 2048))[0]


def test_the_displacement_gait_beats_the_best_circle_and_ellipse(optimised):
    config, files = optimised
    written = yaml.safe_load(files['displacement'].read_text())
    ellipse = _brute_force(config, lambda g, cost: g[:, 0])
    circle = _brute_force(config, lambda g, cost: g[:, 0], circles=True)
    assert written['displacement'][0] > max(ellipse, circle) > 0.0, (written, ellipse, circle)


def test_the_efficiency_gait_beats_the_best_ellipse_on_efficiency(optimised):
    config, files = optimised
    written = yaml.safe_load(files['efficiency'].read_text())
    ellipse = _brute_force(config, lambda g, cost: g[:, 0] / cost)
    assert written['efficiency'] > ellipse > 0.0, (written, ellipse)


@pytest.mark.parametrize('objective', optimal.OBJECTIVES)
def test_no_small_perturbation_improves_the_optimum(optimised, objective):
    """Local optimality on the optimiser's own objective (STEPS), within the range."""
    config, files = optimised
    gait = read_gait_file(files[objective])
    problem = optimal.Problem(config, gait.harmonics)
    p = problem.basis.parameters(gait)

    def value(p):
        return optimal.objective_value(problem.cycle(p, gradient=False), objective, 'x',
                                       gradient=False)

    best = value(p)
    rng = np.random.default_rng(8)
    for scale in (1e-4, 1e-3, 1e-2):
        for _ in range(10):
            q = optimal.within_range(problem.basis, p + rng.normal(scale=scale, size=p.size), R)
            assert value(q) <= best + 1e-8, (scale, value(q) - best)


@pytest.mark.parametrize('objective', optimal.OBJECTIVES)
def test_the_written_gait_file_integrates_to_the_reported_displacement(optimised, objective):
    """solve_ivp on the file's Fourier series with the readable connection: to 1e-6."""
    config, files = optimised
    document = yaml.safe_load(files[objective].read_text())
    assert list(document) == KEYS
    mean, cos, sin = (np.array(document[key]) for key in ('mean', 'cos', 'sin'))
    k = np.arange(1, cos.shape[1] + 1)
    omega = 2 * np.pi / document['period']

    def shape(t):
        c, s = np.cos(k * omega * t), np.sin(k * omega * t)
        return mean + cos @ c + sin @ s, omega * (sin @ (k * c) - cos @ (k * s))

    chain, drag, body_frame = config.chain, config.physics.drag, config.body_frame.frame

    def rate(t, g):
        r, r_dot = shape(t)
        v_x, v_y, w = -connection_in_body_frame(body_frame, r, local_connection(
            chain, drag, r)) @ r_dot
        c, s = math.cos(g[2]), math.sin(g[2])
        return [c * v_x - s * v_y, s * v_x + c * v_y, w]

    solution = solve_ivp(rate, (0.0, document['period']), [0.0, 0.0, 0.0], method='DOP853',
                         rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(document['displacement'], solution.y[:, -1], atol=1e-6)

    def speed(t):
        r, r_dot = shape(t)
        return math.sqrt(r_dot @ power_metric(chain, drag, r) @ r_dot)

    cost, _ = quad(speed, 0.0, document['period'], limit=200, epsabs=1e-10, epsrel=1e-10)
    assert document['cost'] == pytest.approx(cost, rel=1e-6)
    assert document['efficiency'] == pytest.approx(document['displacement'][0] / cost, rel=1e-6)
    assert (document['objective'], document['direction']) == (objective, 'x')
    # |r_j| <= R at every point of the cycle (a dense check).
    t = np.linspace(0.0, document['period'], 20001)
    peak = max(np.abs(shape(time)[0]).max() for time in t)
    assert peak <= R + 1e-9


def test_other_frames_and_chains_optimise():
    """A four-link chain in a link frame, rotation: the optimiser runs and improves its start."""
    config = swimmer_config((0.6, 1.0, 0.8, 1.2), 3, 'link')
    result = optimal.optimize(config, 'displacement', 'theta', harmonics=1, keep=1)
    problem = optimal.Problem(config, 1)
    start = max(optimal.objective_value(problem.cycle(p, gradient=False), 'displacement',
                                        'theta', gradient=False)
                for p in optimal.starts(problem.basis, R))
    assert result.value >= start
    assert result.displacement[2] == pytest.approx(result.value, rel=1e-2)
    assert optimal.peak(problem.basis, problem.basis.parameters(result.gait)) <= R + 1e-12


def test_a_range_beyond_the_min_perturbation_table_is_refused():
    config = swimmer_config(kind='min_perturbation')
    # The library names its parameters; the command line spells them as flags.
    with pytest.raises(ArgumentError, match='joint_range = 2.094.*body_frame.min_perturbation.'
                       'range 1') as caught:
        optimal.optimize(config)
    assert caught.value.spelled('--range').startswith('--range 2.094')
    assert 'a smaller --range' in caught.value.spelled('--range')
    for name, value in (('objective', 'speed'), ('direction', 'z'), ('harmonics', 0),
                        ('joint_range', -1.0)):
        with pytest.raises(ArgumentError, match=f'^{name} = ') as caught:
            optimal.optimize(config, **{name: value})
        assert caught.value.name == name and '--' not in str(caught.value)


@pytest.mark.parametrize('change, words', [
    ({'period': 0.0}, 'period'), ({'cos': [[0.1], [0.2, 0.3]]}, 'cos'),
    ({'mean': [0.0]}, 'mean'), ({'sin': [[0.1, 0.2]]}, 'sin'),
    ({'joint_names': None}, 'joint_names'), ({'cos': [[0.1, math.nan], [0.1, 0.2]]}, 'cos')])
def test_a_bad_gait_file_is_refused_in_one_line(change, words):
    document = {'joint_names': ['j1', 'j2'], 'period': 2.0, 'mean': [0.0, 0.0],
                'cos': [[0.1, 0.2], [0.3, 0.4]], 'sin': [[0.0, 0.1], [0.2, 0.0]]}
    document.update(change)
    with pytest.raises(ValueError, match=words) as error:
        fourier_gait_from_document(document, 'gait.yaml')
    assert '\n' not in str(error.value) and 'gait.yaml' in str(error.value)


def test_the_driver_plays_the_gait_file_at_its_period_or_a_given_one(optimised):
    config, files = optimised
    loop = read_gait_file(files['displacement'])
    gait = gait_from_values({'joint_names': ['j0', 'j1'], 'cycles': 2.0}, loop)
    assert gait is loop
    t = np.linspace(0.0, loop.period, 7)
    r, r_dot = gait.joints(t)
    np.testing.assert_allclose(r, loop.joints(t)[0])
    np.testing.assert_allclose(r[0], r[-1], atol=1e-12)
    # the rate is the derivative of the shape
    h = 1e-6
    np.testing.assert_allclose(r_dot, (gait.joints(t + h)[0] - gait.joints(t - h)[0]) / (2 * h),
                               atol=1e-6)
    faster = loop.with_period(0.5)
    np.testing.assert_allclose(faster.joints(t / 4.0)[0], r, atol=1e-12)
    with pytest.raises(ValueError, match='joint_names'):
        gait_from_values({'joint_names': ['a', 'b']}, loop)


@pytest.mark.skipif('floating' not in MODELS, reason='no floating model here')
@pytest.mark.parametrize('model, kind', [('floating', 'centered'), ('perfect_fluid', 'com_mean')])
def test_inertial_models_optimise_with_exact_gradients(model, kind):
    """The kinetic-energy metric and momentum connection: gradients and an integration by swim."""
    values = swimmer_values(kind=kind)
    values['physics.model'] = model
    config = build_config(values)
    problem = optimal.Problem(config, harmonics=2, steps=48)
    p = np.random.default_rng(6).normal(scale=0.4, size=problem.basis.size)
    cycle, h = problem.cycle(p), 1e-6
    for i in range(len(p)):
        e = np.zeros(len(p))
        e[i] = h
        plus, minus = problem.cycle(p + e, gradient=False), problem.cycle(p - e, gradient=False)
        np.testing.assert_allclose(cycle.d_displacement[:, i],
                                   (plus.displacement - minus.displacement) / (2 * h), atol=1e-8)
        assert cycle.d_cost[i] == pytest.approx((plus.cost - minus.cost) / (2 * h), abs=1e-8)
    result = optimal.optimize(config, 'efficiency', 'theta', harmonics=2, keep=1)
    swum = swim(config, result.gait, steps=4000)
    np.testing.assert_allclose(result.displacement, swum.displacements[0], atol=1e-6)
    assert result.cost == pytest.approx(swum.cost, rel=1e-6)

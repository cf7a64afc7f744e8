"""
Gait cycles offline: gait.py's ellipse, swim.py's reconstruction integral, planar_kinematics_gait.

The integral is checked against scipy's adaptive Runge-Kutta on the
reconstruction equation written in coordinates (x_dot = R(theta) v, theta_dot =
omega), with xi_beta from the readable local connection and beta's connection by
finite differences of beta's world pose (support.oracles).
"""

import math
import subprocess
import sys

import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.locomotion import gait as gaits
from planar_kinematics.locomotion.connection import local_connection
from planar_kinematics.locomotion.swim import swim
from planar_kinematics.offline.displacement import displacements_per_cycle
from planar_kinematics.pipeline.config.parameters import build_config, config_from_file
import pytest
from scipy.integrate import quad, solve_ivp
from support.chains import THREE_LINK
from support.model import Model, read_params_file, write_params
from support.oracles import fd_connection_in_body_frame
from support.tools import CONFIG, input_records, read_bag, REPO, run_tool, write_bag, xi_of

SWIMMER = {
    'chain.link_names': ['a', 'b', 'c', 'd'],
    'chain.link_lengths': [0.3, 0.5, 0.4, 0.35],
    'chain.joint_names': ['j1', 'j2', 'j3'],
    'physics.drag_ratio': 2.5,
    'body_frame.type': 'centered',
}


def _reference(config, gait, cycles):
    """Return beta's world pose after ``cycles`` cycles by solve_ivp at tight tolerances."""
    chain, drag, bf = config.chain, config.physics.drag, config.body_frame.frame

    def rate(t, g):
        r, r_dot = gait.joints(t)
        A_beta = fd_connection_in_body_frame(bf, r, local_connection(chain, drag, r))
        v_x, v_y, omega = -A_beta @ r_dot
        c, s = math.cos(g[2]), math.sin(g[2])
        return [c * v_x - s * v_y, s * v_x + c * v_y, omega]

    solution = solve_ivp(rate, (0.0, cycles / gait.frequency), [0.0, 0.0, 0.0],
                         method='DOP853', rtol=1e-11, atol=1e-12)
    return solution.y[:, -1]


@pytest.mark.parametrize('make', [
    lambda n: gaits.serpenoid([f'j{k + 1}' for k in range(n)], 0.7, 0.8, 1.2),
    lambda n: gaits.ellipse(n, (0.6, 0.3), [0.1] * n, 0.4, 0.5),
])
def test_swim_equals_an_adaptive_integration_of_the_reconstruction_equation(make):
    config = build_config(SWIMMER)
    gait = make(config.chain.n)
    reference = _reference(config, gait, 2)
    coarse = swim(config, gait, cycles=2, steps=400)
    result = swim(config, gait, cycles=2, steps=2000)
    np.testing.assert_allclose(result.beta[-1], reference, atol=3e-7)
    # Second order: five times the steps, about 25 times smaller an error.
    errors = [np.max(np.abs(x.beta[-1] - reference)) for x in (coarse, result)]
    assert errors[1] < errors[0] / 15.0
    # Displacements per cycle compose to the whole motion.
    whole = se2.compose(result.displacements[0], result.displacements[1])
    np.testing.assert_allclose(whole, result.beta[-1], atol=1e-12)
    # The links in the world: beta (world) beta(r)^-1 g_i(r).
    g = config.chain.forward_kinematics(result.r[-1]).g
    beta_b = config.body_frame.frame.beta(result.r[-1])
    expected = se2.compose(se2.compose(result.beta[-1], se2.inverse(beta_b)), g)
    np.testing.assert_allclose(result.links[-1], expected, atol=1e-12)


def test_mean_power_is_the_time_average_of_r_dot_m_r_dot():
    config = build_config(dict(SWIMMER, **{'physics.drag_coefficient': 3.0}))
    chain = config.chain
    # 0.5 Hz over two cycles: 4 s, so that a sum over the steps is not their mean.
    gait = gaits.serpenoid(chain.joint_names, 0.5, 0.5, 1.0)
    cycles, seconds = 2, 4.0
    # From the definition: (1 / T) int_0^T P dt, P the drag power of the links' own
    # velocities, sum_i xi_i^T D_i xi_i with D_i = c diag(L, k L, k L^3 / 12) written here.
    c, k, L = 3.0, SWIMMER['physics.drag_ratio'], np.array(SWIMMER['chain.link_lengths'])
    d = c * np.stack([L, k * L, k * L ** 3 / 12.0], axis=-1)           # (N, 3)

    def power_at(t):
        r, r_dot = gait.joints(t)
        xi_b = -local_connection(chain, config.physics.drag, r) @ r_dot
        xi = chain.body_velocities(r, r_dot, xi_b, points=('medial',)).g   # (N, 3)
        return float(np.sum(d * xi * xi))

    expected = quad(power_at, 0.0, seconds, limit=200, epsabs=0.0, epsrel=1e-10)[0] / seconds
    result = swim(config, gait, cycles=cycles, steps=200)
    assert result.t[-1] == pytest.approx(seconds)
    assert result.mean_power == pytest.approx(expected, rel=1e-6)
    # P is linear in c.
    third = swim(build_config(SWIMMER), gait, cycles=cycles, steps=200).mean_power
    assert third == pytest.approx(result.mean_power / 3.0, rel=1e-12)


def test_ellipse_gait_traces_its_ellipse():
    gait = gaits.ellipse(3, (0.5, 0.2), [0.1, -0.1, 0.3], math.pi / 2, 2.0)
    r, r_dot = gait.joints(np.array([0.0, 0.125]))
    np.testing.assert_allclose(r[0], [0.1, 0.4, 0.3], atol=1e-15)       # tilted a axis
    np.testing.assert_allclose(r[1], [-0.1, -0.1, 0.3], atol=1e-15)     # quarter turn: -b
    eps = 1e-6
    fd = (gait.joints(0.3 + eps)[0] - gait.joints(0.3 - eps)[0]) / (2 * eps)
    np.testing.assert_allclose(gait.joints(0.3)[1], fd, atol=1e-8)
    with pytest.raises(ValueError, match='needs at least two shape variables'):
        gaits.ellipse(1)
    with pytest.raises(ValueError, match='center has 2 values, expected 3'):
        gaits.ellipse(3, center=[0.0, 0.0])


def test_demo_displacements_follow_the_odometry_hold_rule():
    # Odometry samples of a constant twist: the displacement over one period is exp(T xi).
    xi = np.array([0.3, 0.1, 0.5])
    t = np.arange(0.0, 2.01, 0.02)
    poses = se2.exp(t[:, None] * xi)
    odometry = (t, poses, np.broadcast_to(xi, poses.shape))
    d = displacements_per_cycle(odometry, 0.005, 1.0, 2)
    assert d.shape == (2, 3)       # the second cycle ends 0.005 s after the last stamp
    np.testing.assert_allclose(d, np.broadcast_to(se2.exp(xi), (2, 3)), atol=1e-12)


def _tool(*args):
    return subprocess.run([sys.executable, '-m', 'planar_kinematics.offline.gait_tool', *args],
                          cwd=REPO, capture_output=True, text=True, timeout=120)


def test_gait_tool_prints_displacement_and_power_and_plots(tmp_path):
    png = tmp_path / 'swim.png'
    result = _tool('--params', str(CONFIG / 'swimmer_viscous.yaml'), '--cycles', '2',
                   '--steps', '300', '--output', str(png))
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert 'net displacement per cycle' in result.stdout
    cycles = [line for line in lines if line.startswith('  cycle ')]
    assert len(cycles) == 2 and all('x = +0.107' in line for line in cycles), result.stdout
    assert any(line.startswith('mean power: 1.21') for line in lines), result.stdout
    assert png.stat().st_size > 10000
    ellipse = _tool('--params', str(CONFIG / 'swimmer_viscous.yaml'), '--gait', 'ellipse',
                    '--axes', '0.8', '0.8', '--steps', '300')
    # (cos, sin) in (alpha_1, alpha_2) is the serpenoid's loop run backwards.
    assert ellipse.returncode == 0 and 'x = -0.107' in ellipse.stdout, ellipse.stdout


@pytest.mark.parametrize('args, message', [
    (['--params', str(CONFIG / 'rp_arm.yaml')], 'a fixed chain does not swim'),
    (['--params', 'missing.yaml'], 'cannot read params file'),
    (['--params', str(CONFIG / 'swimmer_viscous.yaml'), '--frequency', '0'],
     'frequency = 0: must be positive'),
    # Was a numpy MemoryError traceback (1.46 TiB asked for).
    (['--params', str(CONFIG / 'swimmer_viscous.yaml'), '--cycles', '100000000'],
     'exceeds 1000000 integration steps'),
])
def test_gait_tool_errors_are_one_line(args, message):
    result = _tool(*args)
    assert result.returncode == 1 and message in result.stderr, result.stderr
    assert 'Traceback' not in result.stderr


@pytest.mark.parametrize('args, extra, message', [
    # Finite but huge: the power overflowed to inf, the heading to 1e99 rad (printed).
    (['--amplitude', '1e200'], {}, 'the gait is not finite'),
    (['--gait', 'ellipse', '--axes', '1e160', '1'], {}, 'the gait is not finite'),
    # A 1e308 m offset: matplotlib raised OverflowError with a traceback while plotting;
    # now the parameters refuse it (beyond 1e100).
    ([], {'body_frame.offset': [1e308, 0.0, 1e308]}, 'body_frame.offset[0] = 1e+308: beyond'),
    # The period overflows: times are inf.
    (['--frequency', '1e-308', '--cycles', '2'], {}, 'the gait is not finite'),
])
def test_gait_tool_refuses_huge_results_in_one_line(tmp_path, args, extra, message):
    path = write_params(tmp_path / 'params.yaml',
                        dict(read_params_file(CONFIG / 'swimmer_viscous.yaml'), **extra))
    result = _tool('--params', str(path), '--steps', '16', '--output', str(tmp_path / 'a.png'),
                   *args)
    assert result.returncode == 1 and message in result.stderr, result.stderr
    assert result.stderr.count('\n') == 1 and 'Traceback' not in result.stderr, result.stderr
    assert 'nan' not in result.stdout and 'inf' not in result.stdout, result.stdout


def test_bag_tool_replays_a_swimmer_without_body_twist(tmp_path):
    # twist.source connection: the bag has joint states only, as the demo records it.
    params = CONFIG / 'swimmer_viscous.yaml'
    model = Model.from_file(params)
    times = np.arange(5) * 0.02 + 1.0
    r = np.stack([0.5 * np.sin(2 * times), 0.5 * np.cos(2 * times)], axis=-1)
    r_dot = np.stack([np.cos(2 * times), -np.sin(2 * times)], axis=-1)
    source = write_bag(tmp_path / 'in', input_records(model, times, r, r_dot))
    result = run_tool('planar_kinematics_bag', '--params', params, source, tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    config = build_config(THREE_LINK)
    beta = read_bag(tmp_path / 'out')['/body_frame/twist']
    assert len(beta) == 5
    for k, (_, _, msg) in enumerate(beta):
        A = local_connection(config.chain, config.physics.drag, r[k])
        A_beta = fd_connection_in_body_frame(config.body_frame.frame, r[k], A)
        np.testing.assert_allclose(xi_of(msg), -A_beta @ r_dot[k], atol=1e-12)


@pytest.mark.parametrize('extra', [{}, {'body_frame.type': 'min_perturbation',
                                        'body_frame.min_perturbation.points': 11}])
def test_bag_tool_runs_swimmer_configs_without_odometry_per_message(tmp_path, extra):
    # Without odometry the bag tool would batch; the connection and a tabulated frame
    # are not in its lockstep path, so it must fall back to the node's pipeline.
    path = write_params(tmp_path / 'params.yaml',
                        dict(THREE_LINK, **{'twist.source': 'connection'}, **extra))
    config = config_from_file(path)
    model = Model.from_file(CONFIG / 'swimmer_viscous.yaml')
    times = np.arange(4) * 0.02 + 1.0
    r = np.stack([0.5 * np.sin(2 * times), 0.5 * np.cos(2 * times)], axis=-1)
    r_dot = np.stack([np.cos(2 * times), -np.sin(2 * times)], axis=-1)
    source = write_bag(tmp_path / 'in', input_records(model, times, r, r_dot))
    result = run_tool('planar_kinematics_bag', '--params', path, source, tmp_path / 'out')
    assert result.returncode == 0, result.stderr
    beta = read_bag(tmp_path / 'out')['/body_frame/twist']
    assert len(beta) == 4
    for k, (_, _, msg) in enumerate(beta):
        A = local_connection(config.chain, config.physics.drag, r[k])
        A_beta = fd_connection_in_body_frame(config.body_frame.frame, r[k], A)
        np.testing.assert_allclose(xi_of(msg), -A_beta @ r_dot[k], atol=1e-12)

"""
planar_kinematics_plot connection: the height-function figure and its .npz data.

The data are checked against an independent route: central finite differences of
A_beta from the fast connection at grid nodes, in the formula
D(-A)_12 = -(dA_2/dr_1 - dA_1/dr_2) + [A_1, A_2].  The bag usage of the tool is
checked to still work beside the subcommand.
"""

import numpy as np
from planar_kinematics.locomotion.connection import (CONDITION_LIMIT, Connection,
                                                     connection_in_body_frame)
from planar_kinematics.locomotion.curvature import lie_bracket
from planar_kinematics.locomotion.gait import FourierGait, write_gait_file
from planar_kinematics.offline import plot_tool
from planar_kinematics.pipeline.config.parameters import build_config, config_from_file
import pytest
from support.model import write_params
from support.swimmers import swimmer_values
from support.tools import CONFIG, png_size, run_tool

TOOL = 'planar_kinematics_plot'


def _expected_ccf(config, r, pair=(0, 1)):
    """Return (A_beta, D(-A_beta)_12) at r from finite differences of the fast connection."""
    connection = Connection(config.chain, config.physics.drag)

    def A_beta(r):
        return connection_in_body_frame(config.body_frame.frame, r, connection.local_connection(r))

    h, (i, j) = 1e-6, pair
    e_i, e_j = np.zeros(len(r)), np.zeros(len(r))
    e_i[i], e_j[j] = h, h
    dA_i = (A_beta(r + e_i) - A_beta(r - e_i)) / (2 * h)
    dA_j = (A_beta(r + e_j) - A_beta(r - e_j)) / (2 * h)
    A = A_beta(r)
    return A[:, [i, j]], -(dA_i[:, j] - dA_j[:, i]) + lie_bracket(A[:, i], A[:, j])


def _run(capsys, *args):
    """Run the tool in-process; return (status, stdout, stderr)."""
    try:
        status = plot_tool.main([str(a) for a in args])
    except SystemExit as exit_:   # argparse
        status = exit_.code
    out, err = capsys.readouterr()
    return status, out, err


@pytest.mark.parametrize('kind, console_script', [('com_mean', True), ('centered', False)])
def test_data_holds_the_grid_the_height_functions_and_the_connection(
        tmp_path, capsys, kind, console_script):
    values = swimmer_values(kind=kind)
    params = write_params(tmp_path / 'swimmer.yaml', values)
    args = ('connection', '--params', params, '--range', '1.5', '--points', '21', '--output',
            tmp_path / 'h.png', '--data', tmp_path / 'h.npz')
    if console_script:
        result = run_tool(TOOL, *args)
        status, out, err = result.returncode, result.stdout, result.stderr
    else:
        status, out, err = _run(capsys, *args)
    assert status == 0, err
    assert 'h.png and' in out
    data = np.load(tmp_path / 'h.npz')
    assert sorted(data.files) == ['A', 'blank', 'ccf', 'frame', 'r1', 'r2', 'slice']
    assert not data['blank'].any()
    np.testing.assert_allclose(data['r1'], np.linspace(-1.5, 1.5, 21))
    np.testing.assert_allclose(data['r2'], np.linspace(-1.5, 1.5, 21))
    assert data['ccf'].shape == (3, 21, 21) and data['A'].shape == (3, 2, 21, 21)
    assert str(data['frame']) == kind and data['slice'].shape == (0,)
    config = build_config(values)
    for a, b in [(0, 0), (3, 17), (20, 9), (12, 12)]:
        r = np.array([data['r1'][a], data['r2'][b]])
        A, ccf = _expected_ccf(config, r)
        np.testing.assert_allclose(data['A'][:, :, a, b], A, atol=1e-12)
        np.testing.assert_allclose(data['ccf'][:, a, b], ccf, atol=1e-8)
    width, height = png_size(tmp_path / 'h.png')
    assert width == 1500 and height == 500


def test_a_longer_chain_is_sliced_and_a_gait_is_drawn(tmp_path, capsys):
    values = swimmer_values((0.6, 1.0, 0.8, 1.2), base_link=1, kind='com_mean')
    params = write_params(tmp_path / 'snake.yaml', values)
    gait = FourierGait(('j0', 'j1', 'j2'), 2.0, np.array([0.1, 0.0, 0.3]),
                       np.array([[0.5], [0.0], [0.2]]), np.array([[0.0], [0.5], [0.0]]))
    write_gait_file(tmp_path / 'gait.yaml', gait)
    status, _, err = _run(capsys, 'connection', '--params', params, '--points', '11',
                          '--slice', '0.4', '--gait', tmp_path / 'gait.yaml', '--output',
                          tmp_path / 'h.png', '--data', tmp_path / 'h.npz')
    assert status == 0, err
    data = np.load(tmp_path / 'h.npz')
    np.testing.assert_allclose(data['slice'], [0.4])
    config = build_config(values)
    r = np.array([data['r1'][2], data['r2'][7], 0.4])
    np.testing.assert_allclose(data['ccf'][:, 2, 7], _expected_ccf(config, r)[1], atol=1e-8)
    assert (tmp_path / 'h.png').stat().st_size > 50_000


@pytest.mark.parametrize('extra, words', [
    (['--slice', '0.1'], ['--slice', 'expected 0']),
    (['--points', '1'], ['--points']),
    (['--gait', 'missing.yaml'], ['missing.yaml']),
    (['--range', 'inf'], ['--range'])])
def test_bad_options_are_refused_in_one_line(tmp_path, capsys, extra, words):
    params = write_params(tmp_path / 'swimmer.yaml', swimmer_values())
    status, _, err = _run(capsys, 'connection', '--params', params, '--output',
                          tmp_path / 'h.png', *extra)
    assert status != 0 and 'Traceback' not in err
    line = err.strip().splitlines()[-1]     # argparse's usage lines come before it
    assert all(word in line for word in words), line
    assert not (tmp_path / 'h.png').exists(), line


def test_a_fixed_chain_and_a_gait_of_other_joints_are_refused(tmp_path, capsys):
    status, _, err = _run(capsys, 'connection', '--params', CONFIG / 'rp_arm.yaml', '--output',
                          tmp_path / 'h.png')
    assert status == 1 and len(err.strip().splitlines()) == 1 and 'fixed' in err
    gait = FourierGait(('a', 'b'), 1.0, np.zeros(2), np.ones((2, 1)), np.zeros((2, 1)))
    write_gait_file(tmp_path / 'gait.yaml', gait)
    status, _, err = _run(capsys, 'connection', '--params', write_params(
        tmp_path / 's.yaml', swimmer_values()), '--gait', tmp_path / 'gait.yaml', '--output',
        tmp_path / 'h.png')
    assert status == 1 and len(err.strip().splitlines()) == 1
    assert '--gait' in err and 'joint_names' in err


def test_output_is_spelled_alike_on_both_commands_and_out_is_deprecated(tmp_path, capsys):
    params = write_params(tmp_path / 'swimmer.yaml', swimmer_values())
    status, _, err = _run(capsys, 'connection', '--params', params, '--points', '5', '--out',
                          tmp_path / 'old.png')
    assert status == 0 and (tmp_path / 'old.png').exists(), err
    assert err.strip() == ('planar_kinematics_plot connection: warning: --out is deprecated: '
                           'use --output')
    status, _, err = _run(capsys, 'connection', '--params', params, '--points', '5',
                          '--output', tmp_path / 'new.png')
    assert status == 0 and (tmp_path / 'new.png').exists() and err == ''
    # The main command takes --output and, deprecated, --out.
    status, _, err = _run(capsys, '--params', params, '--bag', tmp_path / 'none', '--out',
                          tmp_path / 'bag.png')
    assert status == 1 and 'warning: --out is deprecated: use --output' in err, err
    assert 'the following arguments are required' not in err


@pytest.mark.parametrize('name', ['kinematic_snake', 'granular_swimmer', 'floating_three_link',
                                  'ideal_fluid_swimmer', 'swimmer_viscous'])
def test_every_model_plots_and_the_wheeled_singular_set_is_blank(tmp_path, capsys, name):
    """Every physics.model plots; the wheeled singular shapes are blank, the data NaN-free."""
    params = CONFIG / f'{name}.yaml'
    status, out, err = _run(capsys, 'connection', '--params', params, '--range', '1.5',
                            '--points', '21', '--output', tmp_path / 'h.png', '--data',
                            tmp_path / 'h.npz')
    assert status == 0 and err == '', err
    data = np.load(tmp_path / 'h.npz')
    assert np.all(np.isfinite(data['ccf'])) and np.all(np.isfinite(data['A']))
    config = config_from_file(params)
    r = np.stack(np.meshgrid(data['r1'], data['r2'], indexing='ij'), axis=-1)
    if name != 'kinematic_snake':
        assert not data['blank'].any() and 'blank' not in out
        return
    # The equal-link snake is singular on alpha1 = alpha2: the grid's diagonal.
    _, condition, _ = config.physics.connection.solve(r)
    singular = ~(condition <= CONDITION_LIMIT)
    assert singular.sum() == 21 and singular[np.diag_indices(21)].all()
    np.testing.assert_array_equal(data['blank'], singular)
    assert np.all(data['ccf'][:, singular] == 0.0)
    assert '21 of 441 grid points blank (singular shapes of physics.model wheeled' in out
    k = (3, 17)                          # off the singular set: the formula's value
    np.testing.assert_allclose(data['ccf'][:, k[0], k[1]], _expected_wheeled_ccf(config, r[k]),
                               rtol=1e-7, atol=1e-9)


def _expected_wheeled_ccf(config, r):
    """Return D(-A_beta)_12 from central differences of the wheeled model's A_beta."""
    def A_beta(r):
        return config.physics.connection.in_body_frame(config.body_frame.frame, r)

    h = 1e-6
    dA = [(A_beta(r + h * e) - A_beta(r - h * e)) / (2 * h) for e in np.eye(2)]
    A = A_beta(r)
    return -(dA[0][:, 1] - dA[1][:, 0]) + lie_bracket(A[:, 0], A[:, 1])


def test_help_lists_the_connection_command(capsys):
    status, out, _ = _run(capsys, '--help')
    assert status == 0 and 'connection' in out and '--output' in out, out

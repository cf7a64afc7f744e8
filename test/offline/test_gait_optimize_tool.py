"""
planar_kinematics_gait optimize and --gait-file, and the demo's --gait-file refusals.

The tool's printout is checked against the file it writes, and playing that file
with ``--gait-file`` (swim.py's integral, a different discretisation in time and
in beta) against the displacement the optimiser reported.
"""

import argparse
import re

import numpy as np

from planar_kinematics import demo
from planar_kinematics.locomotion import optimize as optimal
from planar_kinematics.locomotion.gait import FourierGait, write_gait_file
from planar_kinematics.offline import gait_tool
from planar_kinematics.pipeline.config.parameters import build_config
import pytest
from support.model import write_params
from support.swimmers import swimmer_values
from support.tools import REPO, run_tool
import yaml

NUMBER = r'([-+]?\d+\.\d+)'


def test_optimize_prints_the_results_and_the_file_plays_them(tmp_path):
    params = write_params(tmp_path / 'swimmer.yaml', swimmer_values(kind='com_mean'))
    result = run_tool('planar_kinematics_gait', 'optimize', '--params', params, '--objective',
                      'efficiency', '--direction', 'x', '--harmonics', '2', '--period', '4',
                      '--out', tmp_path / 'gait.yaml')
    assert result.returncode == 0, result.stderr
    document = yaml.safe_load((tmp_path / 'gait.yaml').read_text())
    assert document['period'] == 4.0
    assert all(len(row) == 2 for row in document['cos'] + document['sin'])
    assert document['params'] == str(params)
    printed = re.search(rf'x = {NUMBER} m, y = {NUMBER} m, theta = {NUMBER} rad',
                        result.stdout)
    assert [float(v) for v in printed.groups()] == pytest.approx(document['displacement'],
                                                                 abs=6e-6)
    assert f'efficiency: {document["efficiency"]:.6g}' in result.stdout
    assert re.search(r'iterations: \d+ \(SLSQP, tolerance 1e-12\); wall time: \d+\.\d+ s',
                     result.stdout), result.stdout
    played = run_tool('planar_kinematics_gait', '--params', params, '--gait-file',
                      tmp_path / 'gait.yaml', '--steps', '4000')
    assert played.returncode == 0, played.stderr
    cycle = re.search(rf'cycle 1: x = {NUMBER} m, y = {NUMBER} m, theta = {NUMBER} rad',
                      played.stdout)
    assert [float(v) for v in cycle.groups()] == pytest.approx(document['displacement'],
                                                               abs=6e-6)


@pytest.mark.parametrize('extra, words', [
    (['--harmonics', '0'], '--harmonics'), (['--range', '4'], '--range'),
    (['--period', '0'], '--period')])
def test_optimize_refuses_bad_options_in_one_line(tmp_path, capsys, extra, words):
    params = write_params(tmp_path / 'swimmer.yaml', swimmer_values())
    try:
        status = gait_tool.main(['optimize', '--params', str(params), '--out',
                                 str(tmp_path / 'gait.yaml'), *extra])
    except SystemExit as exit_:
        status = exit_.code
    err = capsys.readouterr().err
    assert status != 0 and 'Traceback' not in err
    assert words in err.strip().splitlines()[-1]
    assert not (tmp_path / 'gait.yaml').exists()


def test_gait_file_of_other_joints_is_refused_by_the_tool_and_the_demo(tmp_path, capsys):
    params = write_params(tmp_path / 'swimmer.yaml', swimmer_values())
    gait = FourierGait(('a', 'b'), 2.0, [0.0, 0.0], [[0.5], [0.0]], [[0.0], [0.5]])
    write_gait_file(tmp_path / 'gait.yaml', gait)
    assert gait_tool.main(['--params', str(params), '--gait-file',
                           str(tmp_path / 'gait.yaml')]) == 1
    assert demo.main(['--params', str(params), '--gait-file', str(tmp_path / 'gait.yaml'),
                      '--output-dir', str(tmp_path / 'demo')]) == 1
    assert demo.main(['--params', str(params), '--gait-file', str(tmp_path / 'none.yaml'),
                      '--output-dir', str(tmp_path / 'demo')]) == 1
    lines = [line for line in capsys.readouterr().err.splitlines() if 'error' in line]
    assert len(lines) == 3 and all('gait' in line for line in lines), lines
    assert 'joint_names' in lines[1] and 'none.yaml' in lines[2]


def _limited_swimmer_urdf():
    """Return a three-link swimmer URDF with joint limits; joint 2 turns about -z."""
    def link(name):
        return (f'<link name="{name}"><collision><origin xyz="0.5 0 0"/><geometry>'
                '<box size="1.0 0.05 0.05"/></geometry></collision></link>')

    def joint(name, parent, child, axis, lower, upper):
        return (f'<joint name="{name}" type="revolute"><parent link="{parent}"/>'
                f'<child link="{child}"/><origin xyz="1.0 0 0"/><axis xyz="{axis}"/>'
                f'<limit lower="{lower}" upper="{upper}" effort="1" velocity="1"/></joint>')
    return ('<?xml version="1.0"?><robot name="swimmer">' + link('l0') + link('l1')
            + link('l2') + joint('j0', 'l0', 'l1', '0 0 1', -0.6, 0.9)
            + joint('j1', 'l1', 'l2', '0 0 -1', -1.2, 0.5) + '</robot>')


def test_urdf_joint_limits_in_the_chain_sign():
    from planar_kinematics.pipeline.description import urdf
    description = urdf.chain_description(_limited_swimmer_urdf())
    # j1 turns about -z, so alpha = -q: its limits [-1.2, 0.5] become [-0.5, 1.2].
    assert description.joint_limits == ((-0.6, 0.9), (-0.5, 1.2))


def test_optimize_defaults_to_the_largest_range_within_the_urdf_limits(tmp_path, capsys):
    values = {'chain.description': 'urdf', 'robot_description': _limited_swimmer_urdf(),
              'chain.base': 'mobile', 'chain.base_link': 'l1', 'body_frame.type': 'centered',
              'twist.source': 'connection', 'physics.model': 'viscous'}
    params = write_params(tmp_path / 'limited.yaml', values)
    out = tmp_path / 'gait.yaml'
    assert gait_tool.main(['optimize', '--params', str(params), '--harmonics', '2',
                           '--out', str(out)]) == 0
    printed = capsys.readouterr().out
    # min over the joints of min(-lower, upper) in the chain's sign: min(0.6, 0.9, 0.5, 1.2).
    assert '|r_j| <= 0.5 rad (the URDF joint limits)' in printed, printed
    gait = yaml.safe_load(out.read_text())
    phi = np.linspace(0.0, 2.0 * np.pi, 4097)
    k = np.arange(1, len(gait['cos'][0]) + 1)
    for j, (lower, upper) in enumerate([(-0.6, 0.9), (-0.5, 1.2)]):
        r = (gait['mean'][j] + np.cos(np.outer(phi, k)) @ np.array(gait['cos'][j])
             + np.sin(np.outer(phi, k)) @ np.array(gait['sin'][j]))
        assert np.all(np.abs(r) <= 0.5 + 1e-9) and lower - 1e-9 < r.min() and r.max() < upper, j
    # The optimum uses the range it is given: some joint reaches its bound.
    assert max(np.abs(gait['mean'][j]) + np.abs(gait['cos'][j]).sum()
               + np.abs(gait['sin'][j]).sum() for j in range(2)) > 0.45


def test_urdf_limits_that_exclude_the_straight_shape_are_refused(tmp_path, capsys):
    text = _limited_swimmer_urdf().replace('lower="-0.6" upper="0.9"', 'lower="0.1" upper="0.9"')
    values = {'chain.description': 'urdf', 'robot_description': text, 'chain.base': 'mobile',
              'chain.base_link': 'l1', 'twist.source': 'connection'}
    params = write_params(tmp_path / 'limited.yaml', values)
    assert gait_tool.main(['optimize', '--params', str(params), '--out',
                           str(tmp_path / 'g.yaml')]) == 1
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) == 1 and "joint 'j0'" in error[0] and '--range' in error[0], error


def test_the_granular_swimmers_best_gait_is_the_one_in_the_docs_and_plays(tmp_path):
    """The docs' command on sysplotter's measured swimmer, then the gait file replayed."""
    out = tmp_path / 'granular_gait.yaml'
    result = run_tool('planar_kinematics_gait', 'optimize', '--params',
                      'config/granular_swimmer.yaml', '--objective', 'displacement',
                      '--direction', 'x', '--out', out)
    assert result.returncode == 0 and 'warning' not in result.stderr, result.stderr
    assert 'optimised displacement along x (physics.model table)' in result.stdout
    assert 'Euclidean shape-space metric' in result.stdout
    assert re.search(r'loop: winds [+-]1 time\(s\), 0 self-crossing\(s\)', result.stdout)
    assert re.search(r'rotation per cycle: [-+]\d\.\d{6} rad', result.stdout)
    document = yaml.safe_load(out.read_text())
    docs = yaml.safe_load((REPO / 'docs' / 'granular_gait.yaml').read_text())
    assert document['objective'] == docs['objective'] == 'displacement'
    np.testing.assert_allclose(document['displacement'], docs['displacement'], atol=1e-9)
    assert document['displacement'][0] > 0.1     # m per cycle, a body 1 m long
    played = run_tool('planar_kinematics_gait', '--params', 'config/granular_swimmer.yaml',
                      '--gait-file', out, '--steps', '4000')
    assert played.returncode == 0, played.stderr
    cycle = re.search(rf'cycle 1: x = {NUMBER} m, y = {NUMBER} m, theta = {NUMBER} rad',
                      played.stdout)
    assert [float(v) for v in cycle.groups()] == pytest.approx(document['displacement'],
                                                               abs=2e-5)


def test_a_result_that_breaks_a_constraint_is_flagged_in_one_line_each(capsys):
    """The warnings name the flags (--max-power), one line each, after the figures."""
    loop = optimal.Loop(-4, 15)
    lines = optimal.violations(loop, 135.0, 22.4, max_power=5.0, max_length=10.0)
    gait = FourierGait(('j0', 'j1'), 2.0, [0.0, 0.0], [[0.5], [0.0]], [[0.0], [0.5]])
    result = optimal.Result(gait, 'displacement', 'x', np.array([1.22, -0.02, -0.18]), 22.4,
                            0.054, 1.22, 10, 0.1, 'ok', 'power metric', 135.0, loop,
                            tuple(lines))
    args = argparse.Namespace(harmonics=1, period=2.0)
    gait_tool.print_optimum(build_config(swimmer_values()), result, args, 2.0, '--range')
    out, err = capsys.readouterr()
    assert 'rotation per cycle: -0.180000 rad (-10.3132 deg)' in out
    assert 'mean power at period 2 s: 135 W' in out and 'loop: winds -4 time(s), 15' in out
    warnings = err.strip().splitlines()
    assert len(warnings) == 3 and all(w.startswith('planar_kinematics_gait: warning: ')
                                      for w in warnings)
    assert 'winds -4 time(s) and crosses itself 15 time(s)' in warnings[0]
    assert 'exceeds --max-power 5 W' in warnings[1] and '--max-length 10' in warnings[2]

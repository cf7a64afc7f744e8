"""
planar_kinematics_gait optimize and --gait-file, and the demo's --gait-file refusals.

The tool's printout is checked against the file it writes, and playing that file
with ``--gait-file`` (swim.py's integral, a different discretisation in time and
in beta) against the displacement the optimiser reported.
"""

import re

from planar_kinematics import demo
from planar_kinematics.locomotion.gait import FourierGait, write_gait_file
from planar_kinematics.offline import gait_tool
import pytest
from support.swimmers import params_file, swimmer_values
from support.tools import run_tool
import yaml

NUMBER = r'([-+]?\d+\.\d+)'


def test_optimize_prints_the_results_and_the_file_plays_them(tmp_path):
    params = params_file(tmp_path / 'swimmer.yaml', swimmer_values(kind='com_mean'))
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
    params = params_file(tmp_path / 'swimmer.yaml', swimmer_values())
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
    params = params_file(tmp_path / 'swimmer.yaml', swimmer_values())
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

"""gait_driver --gait-file [--period]: the option split off before rclpy sees the arguments."""

import numpy as np
from planar_kinematics.locomotion.gait import FourierGait, write_gait_file
from planar_kinematics.ros import gait_driver
from planar_kinematics.ros.gait_driver import gait_file_options
import pytest


@pytest.fixture
def gait_file(tmp_path):
    gait = FourierGait(('j0', 'j1'), 2.0, np.array([0.1, -0.1]), np.array([[0.5], [0.0]]),
                       np.array([[0.0], [0.5]]))
    write_gait_file(tmp_path / 'gait.yaml', gait)
    return tmp_path / 'gait.yaml'


def test_the_options_are_removed_and_the_ros_arguments_kept(gait_file):
    ros = ['--ros-args', '--params-file', 'p.yaml', '-p', 'period:=1.0']
    loop, rest = gait_file_options(['gait_driver', '--gait-file', str(gait_file), '--period',
                                    '0.5', *ros])
    assert rest == ['gait_driver', *ros]
    assert loop.period == 0.5 and loop.joint_names == ('j0', 'j1')
    np.testing.assert_allclose(loop.joints(0.125)[0], [0.1, 0.4])
    loop, rest = gait_file_options(['gait_driver', '--gait-file', str(gait_file)])
    assert loop.period == 2.0 and rest == ['gait_driver']
    assert gait_file_options(['gait_driver', *ros]) == (None, ['gait_driver', *ros])


@pytest.mark.parametrize('argv, words', [
    (['--gait-file'], '--gait-file: expected one argument'),
    (['--gait-file', 'missing.yaml'], 'missing.yaml'),
    (['--period', '1.0'], '--period is for --gait-file'),
    (['--gait-file', 'GAIT', '--period', 'soon'], "--period: invalid float value: 'soon'"),
    (['--gait-file', 'GAIT', '--period', '-1'], 'period = -1')])
def test_bad_options_are_one_line_errors(gait_file, argv, words):
    argv = [str(gait_file) if a == 'GAIT' else a for a in argv]
    with pytest.raises(ValueError, match=words.replace('(', r'\(')) as error:
        gait_file_options(['gait_driver', *argv])
    assert '\n' not in str(error.value)


@pytest.mark.parametrize('text, words', [
    (b'\xff\xfe not text', 'not UTF-8 text'),
    (b'period: !!float soon\n', 'not YAML'),
    (b'period: 2020-13-45\n', 'not YAML')], ids=['bytes', 'tag', 'date'])
def test_an_unreadable_gait_file_is_one_fatal_line(tmp_path, capsys, text, words):
    # PyYAML raises a bare ValueError (UnicodeDecodeError, float('soon'), a 13th month) for
    # these: main reports the package's refusals only, so read_gait_file must refuse them.
    path = tmp_path / 'gait.yaml'
    path.write_bytes(text)
    assert gait_driver.main(['gait_driver', '--gait-file', str(path)]) == 1
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 1 and lines[0].startswith('[FATAL] [gait_driver]: '), lines
    assert f'{path}: {words}' in lines[0], lines

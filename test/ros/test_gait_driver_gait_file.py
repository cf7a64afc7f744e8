"""gait_driver --gait-file [--period]: the option split off before rclpy sees the arguments."""

import numpy as np
from planar_kinematics.locomotion.gait import FourierGait, write_gait_file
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

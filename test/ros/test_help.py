"""``--help`` of the executables prints the help and exits 0, never a fatal start-up line."""

import pytest
from support.tools import run_tool


@pytest.mark.parametrize('name, words', [
    ('kinematics_node', ['usage: kinematics_node', 'chain.link_names', 'docs/parameters.md']),
    ('gait_driver', ['usage: gait_driver', '--gait-file', '--period']),
    ('planar_kinematics_bag', ['usage: planar_kinematics_bag', '--table']),
    ('planar_kinematics_plot', ['usage: planar_kinematics_plot', 'connection', '--output']),
    ('planar_kinematics_gait', ['usage: planar_kinematics_gait', 'optimize', '--gait-file'])])
def test_help_is_help(name, words):
    result = run_tool(name, '--help', timeout=60)
    assert result.returncode == 0, result.stdout + result.stderr
    assert 'FATAL' not in result.stdout + result.stderr and result.stderr == '', result.stderr
    for word in words:
        assert word in result.stdout, result.stdout


@pytest.mark.parametrize('name', ['kinematics_node', 'gait_driver'])
@pytest.mark.parametrize('argument', ['--bogus', '-p', '--params-file=x.yaml'])
def test_an_option_the_node_does_not_have_is_one_fatal_line(name, argument):
    # Before --ros-args: a misspelt option, or a ROS argument without --ros-args.
    result = run_tool(name, argument, timeout=60)
    assert result.returncode == 1, result.stdout + result.stderr
    lines = (result.stdout + result.stderr).splitlines()
    assert len(lines) == 1 and '[FATAL]' in lines[0], lines
    assert f'unrecognized arguments: {argument}' in lines[0] and '--ros-args' in lines[0]
    assert 'Traceback' not in result.stderr

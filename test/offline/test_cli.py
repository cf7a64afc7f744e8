"""
The tools' shell: what the package refuses is one line and status 1; anything else is a bug.

An unexpected exception inside a verb (a bare ValueError from a bug, numpy's, ...)
must not reach the user as if it refused their input: it is said to be an internal
error, after its traceback, with status 1.
"""

from planar_kinematics.locomotion.errors import GaitError
from planar_kinematics.offline import cli
from planar_kinematics.offline.bags import BagError
from planar_kinematics.pipeline.errors import ConfigError
import pytest


class Raising(cli.Verb):
    """A verb that raises what it is given."""

    def __init__(self, error):
        self.error = error

    def main(self, args):
        raise self.error


def run(error, capsys):
    status = cli.Tool('tool', 'A test tool.', [Raising(error)])([])
    return status, capsys.readouterr().err.splitlines()


@pytest.mark.parametrize('error', [
    ConfigError('p.yaml: chain.link_lengths[1] = -0.5: must be positive'),
    GaitError('g.yaml: period is missing'), BagError('b: no such bag'),
    cli.CommandError('--jobs 0: at least 1'), FileNotFoundError(2, 'No such file', 'x.npz')],
    ids=['config', 'gait', 'bag', 'command', 'os'])
def test_a_refusal_is_one_line_and_status_one(capsys, error):
    status, lines = run(error, capsys)
    assert status == 1
    assert lines == [f'tool: error: {error}']


@pytest.mark.parametrize('error', [ValueError('math domain error'),
                                   ZeroDivisionError('float division by zero')],
                         ids=['value', 'zero_division'])
def test_an_unexpected_error_is_a_bug_not_a_refusal(capsys, error):
    status, lines = run(error, capsys)
    assert status == 1
    assert lines[0] == 'Traceback (most recent call last):'
    assert lines[-1] == (f'tool: internal error (a bug, please report it with the input): '
                         f'{type(error).__name__}: {error}')
    assert not any(line.startswith('tool: error:') for line in lines), lines


@pytest.mark.parametrize('text, words', [
    (b'\xff\xfe not text', 'not UTF-8 text'),
    (b'period: !!float soon\n', 'not YAML: could not convert string to float'),
    (b'period: 2020-13-45\n', 'not YAML: month must be in 1..12')],
    ids=['bytes', 'tag', 'date'])
def test_an_unreadable_gait_file_is_a_command_error(tmp_path, text, words):
    path = tmp_path / 'gait.yaml'
    path.write_bytes(text)
    with pytest.raises(cli.CommandError) as raised:
        cli.gait_file_for(path, ['j0', 'j1'])
    assert str(raised.value).startswith(f'--gait-file {path}: {path}: {words}')

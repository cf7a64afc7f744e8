"""
The process runtime's start-up: what the package refuses is one fatal line; a bug is a bug.

:func:`planar_kinematics.ros.runtime.run` reports a
:class:`~planar_kinematics.errors.PlanarKinematicsError` from the node's constructor
as ``invalid parameters: ...``; a bare ValueError there (numpy's, math's: a bug) is an
internal error with its traceback, not the user's parameters.
"""

import subprocess
import sys

import pytest
from support.tools import ros_env

EXIT_TIMEOUT = 20.0   # s for a process that fails at start-up


@pytest.mark.ros
@pytest.mark.parametrize('raised, invalid', [
    ('ValueError("math domain error")', False),
    ('ConfigError("twist.timeout = -1: math domain error")', True)], ids=['bug', 'refusal'])
def test_only_a_refusal_in_the_constructor_is_reported_as_invalid_parameters(raised, invalid):
    code = (
        'import sys\n'
        'from planar_kinematics.pipeline.errors import ConfigError\n'
        'from planar_kinematics.ros.runtime import run\n'
        'def broken():\n'
        f'    raise {raised}\n'
        'sys.exit(run(broken, "broken", ["broken"]))\n')
    result = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                            timeout=EXIT_TIMEOUT, env=ros_env(), stdin=subprocess.DEVNULL)
    text = result.stdout + result.stderr
    assert result.returncode == 1, text
    assert 'math domain error' in text, text
    assert ('invalid parameters' in text) is invalid, text
    assert ('Traceback' in text and 'internal error' in text) is not invalid, text
    if invalid:
        lines = [line for line in text.splitlines() if line.strip()]
        assert len(lines) == 1 and lines[0].startswith('[FATAL]'), text
        assert lines[0].endswith('[broken]: invalid parameters: twist.timeout = -1: math '
                                 'domain error'), text

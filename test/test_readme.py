"""
The README's commands: its Python snippet runs, and what it names exists.

The snippet's output is checked against finite differences elsewhere (its
functions are the core's); here it must run and give the shapes it promises.
"""

import pathlib
import re
import subprocess
import sys

from planar_kinematics.pipeline.parameters import PARAMETERS

ROOT = pathlib.Path(__file__).resolve().parents[1]
README = (ROOT / 'README.md').read_text()


def _blocks(language):
    return re.findall(rf'```{language}\n(.*?)```', README, flags=re.S)


def test_python_snippet_runs():
    (snippet,) = _blocks('python')
    code = snippet + ('\nassert len(links["medial"]) == 3 and len(xi_beta) == 3'
                      '\nassert J.shape == (3, 3, 5)\n')
    result = subprocess.run([sys.executable, '-c', code], cwd=ROOT, capture_output=True,
                            text=True, timeout=60)
    assert result.returncode == 0, result.stderr


def test_named_files_and_executables_exist():
    setup = (ROOT / 'setup.py').read_text()
    for path in re.findall(r'\b((?:config|benchmarks|launch|docs)/[\w.]+\.(?:yaml|py|xml|png))',
                           README):
        assert (ROOT / path).exists(), path
    for executable in ('kinematics_node', 'gait_driver', 'planar_kinematics_bag',
                       'planar_kinematics_plot'):
        assert f'{executable} = ' in setup, executable
    for target in ('demo', 'test'):
        assert re.search(rf'^{target}:', (ROOT / 'Makefile').read_text(), flags=re.M), target


def test_parameter_table_lists_every_declared_parameter():
    documented = set(re.findall(r'^\| `([\w.]+)` \|', README, flags=re.M))
    assert set(PARAMETERS) <= documented, set(PARAMETERS) - documented

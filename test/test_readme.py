"""
Every command of README.md and docs/*.md runs as written, from a fresh clone after make demo.

The stand-in for that clone is a temporary directory with the repository's
files (symlinked; docs/ copied, since a command may write there), its .venv,
and a ``demo_output/`` that the demo itself wrote (``python -m
planar_kinematics.demo``, the module ``make demo`` runs, for a quarter of a
second of the gait).  Every fenced ``bash`` command runs there with
``bash -c``, with .venv/bin first on PATH as ``source .venv/bin/activate``
puts it; the commands that cannot run here are in :data:`NOT_RUN` with the
reason.  A command ends with status 0 and leaves the files it names as
outputs; a node (``kinematics_node``, ``gait_driver``) runs until it has
logged that it started, then Ctrl-C ends it with status 0.  Python blocks run
with the stand-in as working directory; YAML blocks that are params files of
the node name only declared parameters, and a block the text says to save
(``save it as `my_chain.yaml```) is saved there before the commands run.
"""

import os
import pathlib
import re
import shutil
import signal
import subprocess
import sys
import time

from planar_kinematics.pipeline.config.parameters import (config_from_file, load_params_file,
                                                          PARAMETERS, ROS_NODE_PARAMETERS,
                                                          unknown_parameters)
import pytest
from support.tools import ros_env
import yaml

ROOT = pathlib.Path(__file__).resolve().parents[1]
DOCUMENTS = [ROOT / 'README.md', *sorted((ROOT / 'docs').glob('*.md'))]

# (pattern, reason): a command matching the pattern is not run here.
NOT_RUN = [
    (r'^(\w+=\S+ )*make (demo|test)\b',
     'make creates or updates .venv (the test run is already inside it) and runs the live '
     'demo or the whole suite: test/demo/test_demo.py runs the demo module make demo runs, this '
     'test makes its bag with it, and make test is the run this test belongs to'),
    (r'^ros2 ', 'the ros2 CLI is not on PyPI: test/ros/test_install.py starts the installed '
                'executable as ros2 run does, test/ros/test_launch_file.py checks the launch '
                'file, test/offline/test_recording.py records a bag with rosbags'),
    (r'~/ros2_ws|^colcon |install/setup\.bash',
     'a colcon workspace in ~/ros2_ws: test/ros/test_install.py builds one in a temporary '
     'directory with the colcon of .venv'),
    (r'^source ', 'changes the calling shell only: the commands here run with .venv/bin '
                  'first on PATH, as source .venv/bin/activate puts it'),
    (r'^(sudo )?(pip|apt|apt-get) install ',
     'installs packages from the network: make test installs colcon from '
     'requirements-test.txt'),
    (r' --scheduler tcp://',
     'needs the LocalCluster that the Python block before it starts and keeps running: '
     'test/offline/test_corpus.py starts that block from docs/offline.md and runs this '
     'command as written against it'),
    (r'^\.venv/bin/python benchmarks/',
     'minutes of CPU on a shared machine: test/test_benchmarks_smoke.py runs every '
     'benchmark with tiny sizes'),
]
# Executables that run until stopped.
NODES = ('kinematics_node', 'gait_driver')
# Assertions added to a Python block (keyed by a line of it) on what it promises.
PYTHON_CHECKS = {
    "config = config_from_file('config/three_link_swimmer.yaml')":
        '\nassert len(links["medial"]) == 3 and len(xi_beta) == 3'
        '\nassert J.shape == (3, 3, 5)\n',
}
DEMO = ('--cycles', '0.5', '--frequency', '4')   # 0.125 s of the gait


def blocks(language, documents=DOCUMENTS):
    """Return (document name, block text) of every fenced block in ``language``."""
    return [(path.name, block) for path in documents
            for block in re.findall(rf'^```{language}\n(.*?)^```',
                                    path.read_text(encoding='utf-8'), flags=re.S | re.M)]


def commands(text):
    """Return the commands of a shell block: continuation lines joined, comments dropped."""
    joined = re.sub(r'\\\n\s*', ' ', text)
    lines = (re.sub(r'(^|\s)#.*$', '', line).strip() for line in joined.splitlines())
    return [line for line in lines if line]


def shell_commands():
    """Return (document, command) of every fenced bash command in README.md and docs/."""
    return [(name, command) for name, block in blocks('bash') for command in commands(block)]


def reason_not_run(command):
    """Return why ``command`` is not run here, or None when it is."""
    for pattern, reason in NOT_RUN:
        if re.search(pattern, command):
            return reason
    return None


def saved_files():
    """Return {file name: text} of the blocks the documents say to save."""
    found = {}
    for path in DOCUMENTS:
        text = path.read_text(encoding='utf-8')
        for name, body in re.findall(r'save it as `([\w.]+)`:\s*```\w+\n(.*?)^```', text,
                                     flags=re.S | re.M):
            found[name] = body
    return found


def _environment(root):
    env = ros_env()
    env['PATH'] = f'{root / ".venv" / "bin"}{os.pathsep}{env.get("PATH", "")}'
    env['VIRTUAL_ENV'] = str(root / '.venv')
    # min_perturbation tables and ROS logs stay inside the stand-in.
    env['ROS_HOME'] = str(root / '.ros')
    return env


@pytest.fixture(scope='module')
def clone(tmp_path_factory):
    """Return a stand-in for a fresh clone after ``make demo``."""
    root = tmp_path_factory.mktemp('clone')
    for path in ROOT.iterdir():
        if path.name in ('.git', 'demo_output', 'docs') or path.name.startswith('.pytest'):
            continue
        (root / path.name).symlink_to(path.resolve() if path.name == '.venv' else path)
    shutil.copytree(ROOT / 'docs', root / 'docs')
    result = subprocess.run(
        [sys.executable, '-m', 'planar_kinematics.demo', *DEMO], cwd=root,
        env=_environment(root), capture_output=True, text=True, timeout=180,
        stdin=subprocess.DEVNULL)
    assert result.returncode == 0, result.stdout + result.stderr
    assert (root / 'demo_output' / 'latest' / 'bag' / 'metadata.yaml').is_file(), result.stdout
    for name, body in saved_files().items():   # the README's blocks, as a user saves them
        (root / name).write_text(body, encoding='utf-8')
    return root


def _run_node(command, root):
    """Start a node command, wait until it logs that it runs, Ctrl-C it; return its output."""
    log = root / 'node.log'
    with open(log, 'w', encoding='utf-8') as out:
        process = subprocess.Popen(['bash', '-c', f'exec {command}'], cwd=root,
                                   env=_environment(root), stdout=out,
                                   stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        try:
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline and process.poll() is None:
                if '[INFO]' in log.read_text(encoding='utf-8'):
                    break
                time.sleep(0.1)
            assert process.poll() is None, f'{command}\n{log.read_text(encoding="utf-8")}'
            time.sleep(1.0)   # it keeps running with what it was given
            process.send_signal(signal.SIGINT)
            code = process.wait(timeout=20)
        finally:
            if process.poll() is None:
                process.kill()
                process.wait(timeout=10)
    output = log.read_text(encoding='utf-8')
    assert code == 0, f'{command}: exit {code}\n{output}'
    return output


def _outputs(argv):
    """Return the paths a command names as its outputs."""
    named = [argv[k + 1] for k, word in enumerate(argv[:-1])
             if word in ('--output', '--output-dir')]
    if argv[0].endswith('planar_kinematics_bag') and '--output-dir' not in argv:
        named.append(argv[-1])
    return named


RUN = [(name, command) for name, command in shell_commands() if not reason_not_run(command)]


@pytest.mark.ros
@pytest.mark.parametrize('document, command', RUN, ids=[c for _, c in RUN])
def test_command_runs_as_written(clone, document, command):
    argv = command.split()
    if pathlib.Path(argv[0]).name in NODES:
        output = _run_node(command, clone)
    else:
        result = subprocess.run(['bash', '-c', command], cwd=clone, env=_environment(clone),
                                capture_output=True, text=True, timeout=300,
                                stdin=subprocess.DEVNULL)
        output = result.stdout + result.stderr
        assert result.returncode == 0, f'{document}: {command}\n{output}'
    assert 'Traceback' not in output and 'ERROR' not in output and 'FATAL' not in output, \
        f'{document}: {command}\n{output}'
    if ' optimize ' in command:     # a documented gait is one a robot can run
        assert 'warning:' not in output, f'{document}: {command}\n{output}'
    for path in _outputs(argv):
        assert (clone / path).exists(), f'{document}: {command} did not write {path}'


def test_every_command_is_run_or_listed_with_its_reason():
    listed = [(name, command, reason_not_run(command)) for name, command in shell_commands()]
    run = [command for _, command, reason in listed if reason is None]
    # What the commands test covers: the offline section with the demo's own bag, the
    # console scripts of the venv, the generator of docs/parameters.md.
    assert any('demo_output/latest/bag' in command and 'planar_kinematics_bag' in command
               for command in run), run
    assert any('planar_kinematics_plot' in command for command in run), run
    assert any(command.startswith('.venv/bin/kinematics_node') for command in run), run
    assert '.venv/bin/python docs/generate_parameters.py' in run
    skipped = {command for _, command, reason in listed if reason}
    assert {'make demo', 'make test'} <= skipped, skipped
    # Every not-run command is one the patterns were written for.
    for command in skipped:
        assert re.match(r'(\w+=\S+ )*(make|ros2|cd ~/ros2_ws|source|pip|sudo|\.venv/bin/python '
                        r'benchmarks/)', command) or ' --scheduler tcp://' in command, command


def test_offline_commands_use_the_params_file_the_demo_records_with():
    # The demo's bag has no /body_twist: it is recorded with swimmer_viscous.yaml.
    from planar_kinematics import demo
    assert demo.build_parser().parse_args([]).output_dir == 'demo_output'
    assert demo.CONFIG_NAME == 'swimmer_viscous.yaml'
    for _, command in shell_commands():
        if 'demo_output/' in command:
            assert '--params config/swimmer_viscous.yaml' in command, command


def test_tool_commands_name_console_scripts_of_the_venv():
    setup = (ROOT / 'setup.py').read_text(encoding='utf-8')
    for _, command in shell_commands():
        first = command.split()[0]
        if first.startswith('.venv/bin/') and not first.endswith('/python'):
            assert f'{pathlib.Path(first).name} = ' in setup, command


# A block that starts a Dask cluster for the shell command after it: test_corpus.py runs both.
CLUSTER_BLOCK = 'LocalCluster('
# Files Python blocks read that a documented command writes (keyed by a word of that
# command): made by it first when the commands test has not (a run of the blocks alone).
MADE_BY = {'run.parquet': '--table run.parquet'}


@pytest.mark.parametrize('document, snippet', blocks('python'))
def test_python_blocks_run(clone, document, snippet):
    if CLUSTER_BLOCK in snippet:
        pytest.skip('starts the cluster of the --scheduler command: '
                    'test/offline/test_corpus.py runs the two together')
    for name, word in MADE_BY.items():
        if f"'{name}'" in snippet and not (clone / name).exists():
            command = next(c for _, c in shell_commands() if word in c)
            made = subprocess.run(['bash', '-c', command], cwd=clone, env=_environment(clone),
                                  capture_output=True, text=True, timeout=300,
                                  stdin=subprocess.DEVNULL)
            assert made.returncode == 0, f'{command}\n{made.stderr}'
    checks = ''.join(check for line, check in PYTHON_CHECKS.items() if line in snippet)
    result = subprocess.run([sys.executable, '-c', snippet + checks], cwd=clone,
                            env=_environment(clone), capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, f'{document}\n{result.stderr}'


def test_python_checks_apply_to_a_block():
    snippets = [snippet for _, snippet in blocks('python')]
    for line in PYTHON_CHECKS:
        assert any(line in snippet for snippet in snippets), line


@pytest.mark.parametrize('document, text', blocks('yaml'))
def test_yaml_blocks_that_configure_the_node_name_declared_parameters(tmp_path, document, text):
    tree = yaml.safe_load(text)
    assert isinstance(tree, dict), text
    if not {'planar_kinematics', '/**'} & set(tree):
        return   # another node's file (robot_localization's)
    path = tmp_path / 'params.yaml'
    path.write_text(text, encoding='utf-8')   # the README block's own text is under test
    values = load_params_file(str(path))
    assert values, text
    declared = list(PARAMETERS) + list(ROS_NODE_PARAMETERS)
    assert not unknown_parameters(list(values), declared), text


def test_saved_params_file_gives_a_valid_config(tmp_path):
    files = saved_files()
    assert 'my_chain.yaml' in files, 'README.md: no "save it as `my_chain.yaml`" block'
    path = tmp_path / 'my_chain.yaml'
    path.write_text(files['my_chain.yaml'], encoding='utf-8')   # the README block as saved
    config = config_from_file(str(path), warn=pytest.fail)
    assert config.chain.N == 3


def test_named_files_and_executables_exist():
    setup = (ROOT / 'setup.py').read_text(encoding='utf-8')
    for path in DOCUMENTS:
        text = path.read_text(encoding='utf-8')
        for name in re.findall(r'\b((?:config|benchmarks|launch|docs|interfaces)/[\w./-]+\.'
                               r'(?:yaml|py|xml|png|cmake|md))', text):
            assert (ROOT / name).exists(), f'{path.name}: {name}'
    for executable in ('kinematics_node', 'gait_driver', 'planar_kinematics_bag',
                       'planar_kinematics_plot', 'planar_kinematics_gait',
                       'planar_kinematics_fit'):
        assert f'{executable} = ' in setup, executable
    for target in ('demo', 'test'):
        assert re.search(rf'^{target}:', (ROOT / 'Makefile').read_text(), flags=re.M), target

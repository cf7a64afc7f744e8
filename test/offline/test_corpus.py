"""
The bag tool on a Dask cluster: a real LocalCluster on loopback with two worker processes.

The cluster's outputs are compared byte for byte with those of ``--jobs 2``
(local processes), a corrupt bag among good ones is reported and leaves no
output, a worker killed while it converts still ends with every good bag
written once, and the documented cluster command runs against a LocalCluster
started as docs/offline.md says.  The cluster is one per module (it takes
seconds to start) and is always closed.
"""

import os
from pathlib import Path
import re
import signal
import subprocess
import sys
import time

import pytest
from support.model import Model
from support.tools import (BIN, CONFIG, demo_like_bag, input_records, REPO, ros_env, run_tool,
                           smooth_inputs, wait_for, write_bag)

distributed = pytest.importorskip('distributed')

TOOL = 'planar_kinematics_bag'
SWIMMER = CONFIG / 'three_link_swimmer.yaml'


@pytest.fixture(scope='module')
def cluster():
    """Return a LocalCluster of two worker processes on loopback, closed after the module."""
    local = distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                                     host='127.0.0.1', dashboard_address=None)
    try:
        yield local
    finally:
        local.close()


def swimmer_bags(directory, count, messages, seed=40):
    """Write ``count`` input bags of the swimmer (joint states and body twists); return them."""
    model = Model.from_file(SWIMMER)
    bags = []
    for k in range(count):
        times, r, r_dot, xi = smooth_inputs(2, messages, seed=seed + k)
        bags.append(write_bag(directory / f'run{k}', input_records(model, times, r, r_dot, xi)))
    return bags


def files_of(directory):
    """Return {relative path: bytes} of every file under ``directory``."""
    return {str(path.relative_to(directory)): path.read_bytes()
            for path in sorted(Path(directory).rglob('*')) if path.is_file()}


def strays(directory):
    """Return the temporary outputs left in ``directory``."""
    return [path.name for path in Path(directory).iterdir() if '.partial-' in path.name]


def test_cluster_equals_local_processes(tmp_path, cluster):
    bags = swimmer_bags(tmp_path, 4, 60)
    local = run_tool(TOOL, '--params', SWIMMER, *bags, '--output-dir', tmp_path / 'local',
                     '--format', 'both', '--jobs', '2')
    assert local.returncode == 0, local.stderr
    remote = run_tool(TOOL, '--params', SWIMMER, *bags, '--output-dir', tmp_path / 'remote',
                      '--format', 'both', '--scheduler', cluster.scheduler_address)
    assert remote.returncode == 0, remote.stderr
    assert 'Traceback' not in remote.stderr
    expected = files_of(tmp_path / 'local')
    assert sorted(expected) == sorted(
        [f'run{k}/run{k}.mcap' for k in range(4)] + [f'run{k}/metadata.yaml' for k in range(4)]
        + [f'run{k}.parquet' for k in range(4)])
    assert files_of(tmp_path / 'remote') == expected
    assert f'{TOOL}: 4 of 4 bags done, all written' in remote.stdout


def corrupt_bag(path, messages):
    """
    Write a swimmer bag whose last joint state is not CDR: it fails after a chunk is written.

    The tool writes its output a chunk of 1024 updates at a time, so with more
    messages than that before the bad one, a failure leaves a partial bag
    unless the output is staged.
    """
    model = Model.from_file(SWIMMER)
    times, r, r_dot, xi = smooth_inputs(2, messages, seed=90)
    records = input_records(model, times, r, r_dot, xi)
    joint_type = next(msgtype for topic, msgtype, _, _ in records if topic == '/joint_states')
    garbage = ('/joint_states', joint_type, times[-1] + 0.1, b'\x00\x01\x00\x00garbage')
    return write_bag(path, list(records) + [garbage])


def test_corrupt_bag_is_reported_and_leaves_no_output(tmp_path, cluster):
    bags = swimmer_bags(tmp_path, 3, 400)
    broken = corrupt_bag(tmp_path / 'broken', 1500)
    out = tmp_path / 'out'
    result = run_tool(TOOL, '--params', SWIMMER, bags[0], broken, bags[1], bags[2],
                      '--output-dir', out, '--format', 'both',
                      '--scheduler', cluster.scheduler_address)
    assert result.returncode == 1, result.stdout + result.stderr
    assert 'Traceback' not in result.stderr
    errors = [line for line in result.stderr.splitlines() if 'error' in line]
    assert len(errors) == 1, result.stderr
    assert f'error: {broken}: /joint_states' in errors[0] and 'not a valid' in errors[0], errors
    assert 'broken: 1' not in result.stdout   # it did not complete
    assert sorted(path.name for path in out.iterdir()) == sorted(
        [f'run{k}' for k in range(3)] + [f'run{k}.parquet' for k in range(3)])
    assert f'{TOOL}: 4 of 4 bags done, some failed' in result.stdout


def test_worker_killed_mid_run_still_writes_every_bag_once(tmp_path, cluster):
    bags = swimmer_bags(tmp_path, 4, 3000)
    out = tmp_path / 'out'
    client = distributed.Client(cluster.scheduler_address, set_as_default=False)
    try:
        pids = client.run(os.getpid)   # worker address -> pid
        tool = subprocess.Popen(
            [str(BIN / TOOL), '--params', str(SWIMMER), *map(str, bags), '--output-dir',
             str(out), '--scheduler', cluster.scheduler_address], env=ros_env(),
            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
            cwd=REPO)
        try:
            # A worker is writing a bag (its staging directory exists): kill that worker.
            busy = wait_for(lambda: out.is_dir() and strays(out) and any(
                client.processing().values()), timeout=60, interval=0.02)
            assert busy, 'no task started'
            address = next(a for a, keys in client.processing().items() if keys)
            os.kill(pids[address], signal.SIGKILL)
            killed_at = time.monotonic()
            stdout, stderr = tool.communicate(timeout=180)
        finally:
            if tool.poll() is None:
                tool.kill()
                tool.wait()
        # The kill took: that worker is gone (its nanny started another).
        assert pids[address] not in client.run(os.getpid).values()
    finally:
        client.close()
    assert tool.returncode == 0, stdout + stderr
    assert time.monotonic() - killed_at < 180
    assert sorted(path.name for path in out.iterdir()) == [f'run{k}' for k in range(4)]
    for k in range(4):
        name = f'run{k}'
        # Once: one summary and one 'wrote' line per bag, however often its task ran.
        assert len(re.findall(rf'^wrote {re.escape(str(out / name))}( \(by an earlier '
                              r'attempt of this task\))?$', stdout, flags=re.M)) == 1, stdout
        assert sorted(p.name for p in (out / name).iterdir()) == sorted(
            [f'{name}.mcap', 'metadata.yaml'])
    # The same bytes as a run with nothing killed (--jobs 1, in the tool's process).
    reference = run_tool(TOOL, '--params', SWIMMER, *bags, '--output-dir',
                         tmp_path / 'reference')
    assert reference.returncode == 0, reference.stderr
    assert files_of(out) == files_of(tmp_path / 'reference')


def test_scheduler_without_dask_names_the_extra(tmp_path):
    bags = swimmer_bags(tmp_path, 1, 5)
    code = ('import sys; sys.modules["distributed"] = None; '
            'from planar_kinematics.offline.bag_tool import main; sys.exit(main(sys.argv[1:]))')
    result = subprocess.run([sys.executable, '-c', code, '--params', str(SWIMMER), str(bags[0]),
                             '--output-dir', str(tmp_path / 'out'), '--scheduler',
                             'tcp://127.0.0.1:8786'], env=ros_env(), capture_output=True,
                            text=True, timeout=60, stdin=subprocess.DEVNULL)
    assert result.returncode == 1
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "install the 'cluster' extra" in lines[0], result.stderr
    assert not (tmp_path / 'out' / 'run0').exists()


def test_unreachable_scheduler_is_one_line(tmp_path):
    bags = swimmer_bags(tmp_path, 1, 5)
    result = run_tool(TOOL, '--params', SWIMMER, bags[0], '--output-dir', tmp_path / 'out',
                      '--scheduler', 'tcp://127.0.0.1:9')
    assert result.returncode == 1
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and '--scheduler tcp://127.0.0.1:9' in lines[0], result.stderr
    assert 'Traceback' not in result.stderr


# -- the documented command --------------------------------------------------------------

def documented_cluster():
    """Return (docs/offline.md's Python block that starts a LocalCluster, its bash command)."""
    text = (REPO / 'docs' / 'offline.md').read_text(encoding='utf-8')
    python = [block for block in re.findall(r'^```python\n(.*?)^```', text, flags=re.S | re.M)
              if 'LocalCluster(' in block]
    bash = [line.strip() for block in re.findall(r'^```bash\n(.*?)^```', text,
                                                 flags=re.S | re.M)
            for line in block.splitlines() if '--scheduler' in line]
    assert len(python) == 1 and len(bash) == 1, (python, bash)
    return python[0], bash[0]


def test_documented_cluster_command_runs_as_written(tmp_path):
    """
    Start the LocalCluster of docs/offline.md's block, then run its cluster command.

    Run as written in a stand-in of the clone (config/, .venv and two runs
    of the demo's bag layout, demo_output/run_*/bag), with one change: port
    8786 becomes a free one in both, so that parallel test runs do not collide.
    """
    block, command = documented_cluster()
    assert 'scheduler_port=8786' in block and 'tcp://127.0.0.1:8786' in command
    port = free_port()
    block = block.replace('8786', str(port))
    command = command.replace('8786', str(port))
    for name in ('config', '.venv'):
        (tmp_path / name).symlink_to(REPO / name)
    for k, run in enumerate(('run_1', 'run_2')):
        (tmp_path / 'demo_output' / run).mkdir(parents=True)
        demo_like_bag(tmp_path / 'demo_output' / run / 'bag', seed=50 + k, count=30)
    starter = subprocess.Popen([sys.executable, '-c', block + '\nprint("ready", flush=True)'
                                '\ninput()\ncluster.close()\n'], cwd=tmp_path, env=ros_env(),
                               stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert starter.stdout.readline().strip() == f'tcp://127.0.0.1:{port}'
        assert starter.stdout.readline().strip() == 'ready'
        result = subprocess.run(['bash', '-c', command], cwd=tmp_path, env=ros_env(),
                                capture_output=True, text=True, timeout=120,
                                stdin=subprocess.DEVNULL)
    finally:
        starter.communicate('\n', timeout=60)
    assert result.returncode == 0, result.stdout + result.stderr
    assert 'Traceback' not in result.stderr
    outputs = [command.split()[k + 1] for k, word in enumerate(command.split())
               if word == '--output-dir']
    assert outputs, command
    written = sorted(path.name for path in (tmp_path / outputs[0]).iterdir())
    assert len(written) >= 2 and not strays(tmp_path / outputs[0]), written
    assert '2 of 2 bags done, all written' in result.stdout, result.stdout


def free_port():
    """Return a TCP port free on loopback now."""
    import socket
    with socket.socket() as sock:
        sock.bind(('127.0.0.1', 0))
        return sock.getsockname()[1]


# -- staging and attempts, without a cluster ----------------------------------------------

def test_staged_output_appears_only_when_complete(tmp_path):
    from planar_kinematics.offline.convert import staged
    target = tmp_path / 'out'
    with pytest.raises(RuntimeError):
        with staged(target) as path:
            path.mkdir()
            (path / 'half.mcap').write_bytes(b'partial')
            assert not target.exists()
            raise RuntimeError('killed')
    assert list(tmp_path.iterdir()) == []
    with staged(target) as path:
        path.write_bytes(b'whole')
    assert [p.name for p in tmp_path.iterdir()] == ['out'] and target.read_bytes() == b'whole'


def test_a_second_attempt_writes_only_what_the_first_did_not(tmp_path):
    import argparse
    from planar_kinematics.offline.convert import run_task, Target
    bags = swimmer_bags(tmp_path, 1, 20)
    options = argparse.Namespace(joint_states='/joint_states', body_twist='/body_twist',
                                 storage='mcap', progress=False)
    first = run_tool(TOOL, '--params', SWIMMER, bags[0], tmp_path / 'first')
    assert first.returncode == 0, first.stderr
    (tmp_path / 'out').mkdir()
    (tmp_path / 'first').rename(tmp_path / 'out' / 'bag')   # the first attempt's bag
    before = files_of(tmp_path / 'out' / 'bag')
    target = Target(tmp_path / 'out' / 'bag', tmp_path / 'out' / 'bag.parquet')
    result = run_task(str(SWIMMER), bags[0], target, options)
    assert result.error is None, result
    assert f'wrote {target.bag} (by an earlier attempt of this task)' in result.stdout
    assert f'wrote {target.table}\n' in result.stdout
    assert files_of(tmp_path / 'out' / 'bag') == before and target.table.is_file()
    again = run_task(str(SWIMMER), bags[0], target, options)
    assert again.error is None and 'joint states' not in again.stdout   # nothing to do

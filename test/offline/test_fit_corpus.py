"""
planar_kinematics_fit over a corpus: --scheduler (a LocalCluster on loopback) and --jobs.

Each bag is reduced to its sufficient statistics in its own task and the sums
are taken in bag order, so the cluster's table is the local run's, bit for bit.
"""

import subprocess
import sys

import numpy as np
from planar_kinematics.pipeline.config.parameters import config_from_file
import pytest
from support.recordings import recording
from support.tools import assert_clean_error, CONFIG, REPO, ros_env

distributed = pytest.importorskip('distributed')

PARAMS = CONFIG / 'swimmer_viscous.yaml'


def run_fit(*args):
    """Run planar_kinematics_fit from this checkout; return the CompletedProcess."""
    return subprocess.run([sys.executable, '-m', 'planar_kinematics.offline.fit_tool',
                           *map(str, args)], env=ros_env(), stdin=subprocess.DEVNULL,
                          capture_output=True, text=True, timeout=300, cwd=REPO)


def test_cluster_equals_local_processes_and_one_process(tmp_path):
    config = config_from_file(PARAMS)
    bags = [recording(tmp_path / f'run{k}', config, 20.0, -0.97, 0.97, seed=30 + k)
            for k in range(3)]
    common = ('--params', PARAMS, *bags, '--pose-topic', '/mocap/pose', '--range', 1,
              '--points', 5)
    one = run_fit(*common, '--out', tmp_path / 'one.npz')
    assert one.returncode == 0, one.stderr
    jobs = run_fit(*common, '--out', tmp_path / 'jobs.npz', '--jobs', 2)
    assert jobs.returncode == 0, jobs.stderr
    cluster = distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                                       host='127.0.0.1', dashboard_address=None)
    try:
        remote = run_fit(*common, '--out', tmp_path / 'remote.npz', '--scheduler',
                         cluster.scheduler_address)
    finally:
        cluster.close()
    assert remote.returncode == 0, remote.stderr
    assert 'Traceback' not in remote.stderr
    with np.load(tmp_path / 'one.npz') as expected:
        for name in ('jobs', 'remote'):
            with np.load(tmp_path / f'{name}.npz') as table:
                assert sorted(table.files) == sorted(expected.files)
                for key in expected.files:
                    assert np.array_equal(table[key], expected[key]), (name, key)
    assert one.stdout.splitlines()[:2] == remote.stdout.splitlines()[:2]


def test_no_scheduler_there_is_one_line(tmp_path):
    config = config_from_file(PARAMS)
    bag = recording(tmp_path / 'run', config, 5.0, -0.97, 0.97, seed=1)
    result = run_fit('--params', PARAMS, bag, '--pose-topic', '/mocap/pose', '--range', 1,
                     '--points', 5, '--out', tmp_path / 't.npz', '--scheduler',
                     'tcp://127.0.0.1:9')
    assert_clean_error(result, '--scheduler tcp://127.0.0.1:9')
    assert not (tmp_path / 't.npz').exists()

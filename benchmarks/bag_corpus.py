"""
Throughput of planar_kinematics_bag over a corpus of 8 bags on a Dask cluster of 1 and 2 workers.

Writes 8 input bags of the notes' three-link swimmer (config/three_link_swimmer.yaml:
nine link frames and beta, ten twist topics), M joint states with velocities at
100 Hz and a body twist before each, then runs the tool's command line
(``bag_tool.main``, ``--scheduler``) on a ``LocalCluster`` on loopback with 1,
then 2, worker processes of one thread, and for reference with ``--jobs 1``
in this process.  Each cluster is started and warmed up (every worker has
imported the tool, built the message types and read the params file) before
the clock starts; the time is the wall time of the
whole run, bags written.  On a shared machine the absolute figures vary with
the load: the ratio 2 workers / 1 worker, measured in one run, is the figure.

The last line is ``bag corpus 8 bags x <M> joint states: 1 worker <b> bags/s,
2 workers <b> bags/s, 2/1: <ratio>``.

Run from the package root::

    .venv/bin/python benchmarks/bag_corpus.py [--messages 3000]
    .venv/bin/python benchmarks/bag_corpus.py --quick          # smoke test
"""

import argparse
import contextlib
import io
import os
from pathlib import Path
import shutil
import sys
import tempfile
import time

import numpy as np
from planar_kinematics.offline import bag_tool
from planar_kinematics.offline.bags import add_connection, typestore, writing

ROOT = Path(__file__).resolve().parents[1]
PARAMS = ROOT / 'config' / 'three_link_swimmer.yaml'
BAGS = 8


def write_input(path, messages, seed):
    """Write a swimmer bag: a body twist, then a joint state (alpha1, alpha2), at 100 Hz."""
    store = typestore()
    types = store.types
    rng = np.random.default_rng(seed)
    a, w, p = rng.uniform(0.3, 0.9, 2), rng.uniform(1.0, 4.0, 2), rng.uniform(-3, 3, 2)
    with writing(path) as writer:
        joints = add_connection(writer, '/joint_states', 'sensor_msgs/msg/JointState')
        twists = add_connection(writer, '/body_twist', 'geometry_msgs/msg/TwistStamped')
        vector = types['geometry_msgs/msg/Vector3']
        for k in range(messages):
            t = 100.0 + k / 100.0
            ns = int(round(t * 1e9))
            header = types['std_msgs/msg/Header'](
                stamp=types['builtin_interfaces/msg/Time'](sec=ns // 10**9, nanosec=ns % 10**9),
                frame_id='')
            twist = types['geometry_msgs/msg/TwistStamped'](
                header=header, twist=types['geometry_msgs/msg/Twist'](
                    linear=vector(x=0.3, y=0.01 * np.sin(t), z=0.0),
                    angular=vector(x=0.0, y=0.0, z=0.2 * np.cos(t))))
            writer.write(twists, ns, store.serialize_cdr(twist, 'geometry_msgs/msg/TwistStamped'))
            state = types['sensor_msgs/msg/JointState'](
                header=header, name=['alpha1', 'alpha2'],
                position=a * np.sin(w * (t - 100.0) + p),
                velocity=a * w * np.cos(w * (t - 100.0) + p), effort=np.zeros(0))
            writer.write(joints, ns + 1000, store.serialize_cdr(state,
                                                                'sensor_msgs/msg/JointState'))


def warm_up():
    """Import the tool, build the typestore and read the params file (in a worker)."""
    from planar_kinematics.offline.bags import typestore
    from planar_kinematics.pipeline.config.parameters import config_from_file
    typestore()
    config_from_file(str(PARAMS), warn=lambda text: None)


def timed(argv):
    """Run the tool's command line quietly; return its wall time in seconds."""
    start = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()):
        code = bag_tool.main(argv)
    elapsed = time.perf_counter() - start
    if code != 0:
        raise SystemExit(f'bag_corpus: the tool exited {code}')
    return elapsed


def on_cluster(workers, inputs, output):
    """Run the 8 bags on a LocalCluster of ``workers`` processes; return the wall time."""
    from dask.distributed import Client, LocalCluster
    with LocalCluster(n_workers=workers, processes=True, threads_per_worker=1,
                      host='127.0.0.1', dashboard_address=None) as cluster, \
            Client(cluster) as client:
        # Warm up: every worker has imported the tool, built the message types and read
        # the params file once before the clock starts (a long-lived cluster has).
        client.run(warm_up)
        return timed(['--params', str(PARAMS), *map(str, inputs), '--output-dir', str(output),
                      '--scheduler', cluster.scheduler_address, '--no-progress'])


def main():
    """Write the corpus, time it on 1 and 2 workers, print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--messages', type=int, default=3000,
                        help='joint states per bag (default: %(default)s)')
    parser.add_argument('--quick', action='store_true', help='tiny bags: a smoke test')
    args = parser.parse_args()
    messages = 50 if args.quick else args.messages
    directory = Path(tempfile.mkdtemp(prefix='bag_corpus_'))
    try:
        inputs = [directory / f'in{k}' for k in range(BAGS)]
        for k, path in enumerate(inputs):
            write_input(path, messages, seed=k)
        local = timed(['--params', str(PARAMS), *map(str, inputs), '--output-dir',
                       str(directory / 'local'), '--jobs', '1', '--no-progress'])
        times = {w: on_cluster(w, inputs, directory / f'cluster{w}') for w in (1, 2)}
    finally:
        shutil.rmtree(directory, ignore_errors=True)
    total = BAGS * messages
    print(f'machine: {os.cpu_count()} cores, shared with other work: compare ratios, '
          'not absolute figures')
    print(f'--jobs 1 in this process: {local:.2f} s, {BAGS / local:.2f} bags/s, '
          f'{total / local:.0f} joint states/s')
    for w, seconds in times.items():
        print(f'Dask LocalCluster, {w} worker(s): {seconds:.2f} s, {BAGS / seconds:.2f} bags/s, '
              f'{total / seconds:.0f} joint states/s')
    print(f'bag corpus {BAGS} bags x {messages} joint states: 1 worker {BAGS / times[1]:.2f} '
          f'bags/s, 2 workers {BAGS / times[2]:.2f} bags/s, 2/1: {times[1] / times[2]:.2f}')


if __name__ == '__main__':
    sys.exit(main())

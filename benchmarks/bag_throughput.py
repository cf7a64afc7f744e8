"""
CPU of planar_kinematics_bag against a plain rosbags read-decode-write floor.

One run writes an input bag of a 10-link snake (medial frames + com_mean body
frame: 11 twist topics): M joint states with velocities at 1 kHz and a body
twist before each, then times, alternately and in this process (CPU seconds,
``time.process_time``):

- the tool: ``planar_kinematics_bag``'s conversion of that bag into a new
  mcap bag (the same function the command line runs, without its start-up);
- the floor: what a plain rosbags script does to write the same number of
  TwistStamped with no kinematics: read and deserialize every message, and
  for each joint state build the 11 TwistStamped (its stamp, the topic's frame
  id, zero twist), ``serialize_cdr`` them and write them;
- for reference, a raw floor: read and deserialize every message and write
  the 11 outputs as bytes serialized once before the timing (no building).

The tool runs the node's per-message ``Pipeline`` on every message.  The
other design the issue allowed, one batched kernel, is measured where it
differs: on the same messages decoded beforehand, the per-message Pipeline
against the core's batch kernel ``body_velocities`` over all joint states at
once (which a batched tool would still need the per-message input tracking
beside); their difference bounds what batching could save.

The figures are medians over the repetitions; the target is tool / floor <=
1.2.  With ``--load`` every core but one runs a busy process meanwhile.  The
last line is ``bag tool/floor CPU N=10, <M> joint states: <ratio> (<load>)``.

Run from the package root::

    .venv/bin/python benchmarks/bag_throughput.py [--messages 20000] [--load]
    .venv/bin/python benchmarks/bag_throughput.py --quick          # smoke test
"""

import argparse
import os
from pathlib import Path
import shutil
import statistics
import sys
import tempfile
import time

import numpy as np
from planar_kinematics.core.body_frame import body_velocities
from planar_kinematics.offline import bag_tool, convert
from planar_kinematics.offline.bags import (add_connection, output_topics, reading, TWIST_STAMPED,
                                            twist_stamped, typestore, writing)
from planar_kinematics.pipeline.config.parameters import config_from_file
from planar_kinematics.pipeline.runtime.update import Pipeline
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from load import busy_cores, busy_count, describe  # noqa: E402, I100

JOINT_STATE = 'sensor_msgs/msg/JointState'
TARGET = 1.2


def write_params(N, directory):
    """Write the params file of an N-link snake (medial frames + com_mean body frame)."""
    params = {'/**': {'ros__parameters': {
        'chain': {'link_names': [f'link{i + 1}' for i in range(N)],
                  'link_lengths': [0.1] * N,
                  'joint_names': [f'joint{k + 1}' for k in range(N - 1)]},
        'body_frame': {'type': 'com_mean'},
        'publish': {'frames': ['medial']}}}}
    path = Path(directory) / f'snake_{N}.yaml'
    path.write_text(yaml.safe_dump(params), encoding='utf-8')
    return path


def write_input(path, n, M, rate=1000.0):
    """Write M joint states (with velocities) and M body twists at ``rate`` Hz."""
    store = typestore()
    types = store.types
    t = 1000.0 + np.arange(M) / rate
    phase = 2.0 * np.pi * 0.5 * t[:, None] - 0.7 * np.arange(n)
    r, r_dot = 0.6 * np.sin(phase), 0.6 * np.pi * np.cos(phase)
    names = [f'joint{k + 1}' for k in range(n)]
    with writing(path) as writer:
        joints = add_connection(writer, '/joint_states', JOINT_STATE)
        twists = add_connection(writer, '/body_twist', TWIST_STAMPED)
        for k in range(M):
            ns = int(round(t[k] * 1e9))
            sec, nanosec = divmod(ns, 1_000_000_000)
            twist = twist_stamped(sec, nanosec, 'base', (0.2, 0.0, 0.1 * np.sin(t[k])))
            writer.write(twists, ns, store.serialize_cdr(twist, TWIST_STAMPED))
            msg = types[JOINT_STATE](
                header=types['std_msgs/msg/Header'](
                    stamp=types['builtin_interfaces/msg/Time'](sec=sec, nanosec=nanosec),
                    frame_id=''),
                name=names, position=r[k], velocity=r_dot[k], effort=np.zeros(0))
            writer.write(joints, ns + 1000, store.serialize_cdr(msg, JOINT_STATE))


def floor(config, source, output, prebuilt=False):
    """Read and decode every message; write len(topics) TwistStamped per joint state."""
    store = typestore()
    topics = output_topics(config)
    serialize, deserialize = store.serialize_cdr, store.deserialize_cdr
    fixed = [bytes(serialize(twist_stamped(0, 0, topic.frame_id, (0.0, 0.0, 0.0)),
                             TWIST_STAMPED)) for topic in topics]
    with reading(source) as reader, writing(output) as writer:
        connections = [add_connection(writer, topic.topic, TWIST_STAMPED) for topic in topics]
        for connection, timestamp, data in reader.messages():
            msg = deserialize(data, connection.msgtype)
            if connection.msgtype != JOINT_STATE:
                continue
            stamp = msg.header.stamp
            for topic, out, data in zip(topics, connections, fixed):
                if not prebuilt:
                    data = serialize(twist_stamped(stamp.sec, stamp.nanosec, topic.frame_id,
                                                   (0.0, 0.0, 0.0)), TWIST_STAMPED)
                writer.write(out, timestamp, data)


def tool(config, source, output):
    """Run planar_kinematics_bag's conversion of one bag."""
    options = bag_tool.build_parser().parse_args(['--params', 'unused', str(source),
                                                  str(output), '--no-progress'])
    with open(os.devnull, 'w') as quiet:
        convert.convert(config, source, output, options, stdout=quiet)


def decoded(source):
    """Return the bag's messages decoded: [(is a twist, t, payload)] in bag order."""
    store, out = typestore(), []
    with reading(source) as reader:
        for connection, _, data in reader.messages():
            msg = store.deserialize_cdr(data, connection.msgtype)
            t = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
            if connection.msgtype == JOINT_STATE:
                out.append((False, t, (list(msg.name), msg.position, msg.velocity)))
            else:
                out.append((True, t, (msg.twist.linear.x, msg.twist.linear.y,
                                      msg.twist.angular.z)))
    return out


def per_message(config, messages):
    """Run the node's Pipeline on decoded messages, one by one."""
    pipeline = Pipeline(config)
    for is_twist, t, payload in messages:
        if is_twist:
            pipeline.body_twist(t, payload)
        else:
            pipeline.joint_state(t, *payload)


def batched(config, messages):
    """Run the core's batch kernel on all joint states at once (each with the last twist)."""
    xi, rows = (0.0, 0.0, 0.0), []
    for is_twist, _, payload in messages:
        if is_twist:
            xi = payload
        else:
            rows.append((payload[1], payload[2], xi))
    r, r_dot, xi = (np.array(column, dtype=float) for column in zip(*rows))
    body_velocities(config.body_frame.frame, r, r_dot, xi, config.twist.input_frame,
                    config.publish.frames)


def cpu_of(function, *args):
    """Return the CPU seconds of one call."""
    start = time.process_time()
    function(*args)
    return time.process_time() - start


def main(argv=None):
    """Measure and print the figures; the last line gives the ratio."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--messages', type=int, default=20_000, help='joint states (M)')
    parser.add_argument('--links', type=int, default=10)
    parser.add_argument('--repeat', type=int, default=3, help='timed runs of each')
    parser.add_argument('--load', action='store_true',
                        help='measure beside one busy process per core but one')
    parser.add_argument('--quick', action='store_true', help='M = 600, one run (smoke test)')
    args = parser.parse_args(argv)
    M, repeat = (600, 1) if args.quick else (args.messages, args.repeat)
    with tempfile.TemporaryDirectory() as directory:
        directory = Path(directory)
        config = config_from_file(write_params(args.links, directory))
        source = directory / 'input'
        write_input(source, config.chain.n, M)
        topics = len(output_topics(config))
        with busy_cores(busy_count() if args.load else 0) as load:
            print(f'N={args.links}, {M} joint states + {M} body twists at 1 kHz -> {M} x '
                  f'{topics} TwistStamped; {describe(load)}; median of {repeat} runs')
            subjects = {'tool': tool, 'floor': floor,
                        'raw floor': lambda c, s, o: floor(c, s, o, prebuilt=True)}
            kinematics = {'pipeline': per_message, 'batch': batched}
            messages = decoded(source)
            cpu = {name: [] for name in [*subjects, *kinematics]}
            for k in range(repeat):
                for name, function in subjects.items():
                    output = directory / f'out_{k}_{name.replace(" ", "_")}'
                    cpu[name].append(cpu_of(function, config, source, output))
                    shutil.rmtree(output)
                for name, function in kinematics.items():
                    cpu[name].append(cpu_of(function, config, messages))
    medians = {name: statistics.median(values) for name, values in cpu.items()}
    pipeline, batch = medians.pop('pipeline'), medians.pop('batch')
    print(f'{"":10} {"CPU s":>8} {"joint states/s":>15} {"us/joint state":>15}')
    for name, seconds in medians.items():
        print(f'{name:10} {seconds:8.3f} {M / seconds:15.0f} {1e6 * seconds / M:15.1f}')
    ratio = medians['tool'] / medians['floor']
    print(f'tool/raw floor: {medians["tool"] / medians["raw floor"]:.2f} (reference)')
    print(f'kinematics of decoded messages: per-message Pipeline {1e6 * pipeline / M:.1f} '
          f'us/joint state, batch kernel body_velocities {1e6 * batch / M:.1f} us/joint state: '
          f'batching could save at most {100 * (pipeline - batch) / medians["tool"]:.0f} % of '
          "the tool's CPU (it would still track inputs per message)")
    print(f'target tool/floor <= {TARGET:g}: {"met" if ratio <= TARGET else "MISSED"}')
    if args.quick:
        print('--quick: 600 joint states, one run; the figures are not meaningful')
    print(f'bag tool/floor CPU N={args.links}, {M} joint states: {ratio:.2f} ({describe(load)})')
    return 0


if __name__ == '__main__':
    sys.exit(main())

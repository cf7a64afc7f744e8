"""
Many robots on one graph: K namespaced kinematics_node processes driven at once.

Node k runs as ``kinematics_node --ros-args -r __ns:=/robot<k> -p
frame_prefix:=robot<k>/`` on a 10-link snake (medial frames + body frame);
one driver publishes each namespace's joint_states (with velocities) and
body_twist at a fixed rate (default 200 Hz), plus decoy joint states on the
root namespace, and subscribes to every output topic of every namespace as
raw CDR (the stamp and frame id are read from the bytes).  Per node it
reports: answered fraction (body_frame/twist answers of its inputs), latency
p50/p99 from the input's stamp to the receipt of the answer, CPU per update
(/proc of the node).  Cross-talk is checked on every output message: its frame
id must carry the node's prefix, and its stamp must be one sent to that
node's namespace (not another's, not the root's decoys).  Every stamp sent is
unique across namespaces.  Targets: >= 99 % answered for every node, no
cross-talk.  With ``--load`` every core but one runs a busy process meanwhile.

Run: ``.venv/bin/python benchmarks/fleet.py [--nodes 8] [--rate 200] [--duration 10]
[--load]``.  The last line is ``fleet K=<K> at <rate> Hz: answered min <%>;
p99 max <ms> ms; cross-talk: <count> (<load>)``.
"""

import argparse
import math
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from geometry_msgs.msg import TwistStamped  # noqa: E402, I100
from load import busy_cores, busy_count, describe  # noqa: E402
import numpy as np  # noqa: E402
from planar_kinematics.pipeline.config.parameters import config_from_file  # noqa: E402
import rclpy  # noqa: E402
from rclpy.experimental import EventsExecutor  # noqa: E402
from rclpy.qos import qos_profile_sensor_data  # noqa: E402
from ros_driver import (cpu_seconds, drive, snake_params, subject_command,  # noqa: E402
                        use_loopback)
from sensor_msgs.msg import JointState  # noqa: E402

WARMUP = 2.0


def parse_header(data):
    """Return ((sec, nanosec), frame_id) of a serialized stamped message (CDR, little endian)."""
    sec = int.from_bytes(data[4:8], 'little', signed=True)
    nanosec = int.from_bytes(data[8:12], 'little')
    length = int.from_bytes(data[12:16], 'little')
    return (sec, nanosec), bytes(data[16:16 + length - 1]).decode('utf-8', 'replace')


class Robot:
    """The driver's side of one namespace: publishers, output counters, sent stamps."""

    def __init__(self, driver, index, config):
        self.name = f'robot{index}'
        self.prefix = f'{self.name}/'
        ns = f'/{self.name}'
        node = driver.node
        self.js_pub = node.create_publisher(JointState, f'{ns}/joint_states',
                                            qos_profile_sensor_data)
        self.twist_pub = node.create_publisher(TwistStamped, f'{ns}/body_twist',
                                               qos_profile_sensor_data)
        self.sent = {}
        self.answers = {}
        self.outputs = 0
        self.beta_topic = f'{ns}/body_frame/twist'
        for _, _, frame in config.link_topics():
            node.create_subscription(TwistStamped, f'{ns}/link_twists/{frame}',
                                     lambda data: driver.on_output(self, data, False), 10,
                                     raw=True)
        node.create_subscription(TwistStamped, self.beta_topic,
                                 lambda data: driver.on_output(self, data, True), 10, raw=True)

    def matched(self):
        """Return True when this namespace's joint_states has a subscriber."""
        return self.js_pub.get_subscription_count() > 0


class Driver:
    """Feeds every namespace at a fixed rate and checks every output."""

    def __init__(self, config, K, context):
        self.node = rclpy.create_node('fleet_driver', context=context)
        self.joint_names = list(config.chain.joint_names)
        self.robots = [Robot(self, k, config) for k in range(K)]
        self.decoy = self.node.create_publisher(JointState, '/joint_states',
                                                qos_profile_sensor_data)
        self.owner = {}          # stamp -> the robot it was sent to (None: the root decoy)
        self.cross_talk = []
        self.count = 0
        self.ns_tick = 0

    def on_output(self, robot, data, beta):
        """Check one output of ``robot``'s node: its prefix and whose input it answers."""
        receipt = time.time()
        stamp, frame_id = parse_header(data)
        robot.outputs += 1
        owner = self.owner.get(stamp, 'unknown')
        if not frame_id.startswith(robot.prefix) or owner is not robot:
            self.cross_talk.append((robot.name, frame_id, stamp, 'no input' if owner == 'unknown'
                                    else 'the root decoy' if owner is None else owner.name))
        if beta and owner is robot:
            robot.answers.setdefault(stamp, receipt)

    def matched(self):
        """Return True when every node is up (publishes) and someone takes every input."""
        return all(robot.matched() for robot in self.robots[:-1]) and all(
            self.node.count_publishers(robot.beta_topic) > 0 for robot in self.robots)

    def _stamp(self, now):
        # Unique stamps: the time in microseconds plus a nanosecond counter below it.
        self.ns_tick = (self.ns_tick + 1) % 1000
        ns = int(now * 1e6) * 1000 + self.ns_tick
        return divmod(ns, 1_000_000_000)

    def send(self):
        """Publish one joint state to every namespace (a body twist every tenth) and a decoy."""
        now = time.time()
        k = np.arange(len(self.joint_names))
        position = (0.5 * np.sin(2.0 * now + 0.7 * k)).tolist()
        velocity = (np.cos(2.0 * now + 0.7 * k)).tolist()
        for robot in [*self.robots, None]:
            stamp = self._stamp(now)
            msg = JointState()
            msg.header.stamp.sec, msg.header.stamp.nanosec = stamp
            msg.name = self.joint_names
            msg.position, msg.velocity = position, velocity
            self.owner[stamp] = robot
            if robot is None:
                self.decoy.publish(msg)
                continue
            if self.count % 10 == 0:
                twist = TwistStamped()
                twist.header.stamp = msg.header.stamp
                twist.twist.linear.x = 0.1
                robot.twist_pub.publish(twist)
            robot.js_pub.publish(msg)
            robot.sent[stamp] = now
        self.count += 1


def run_fleet(K, rate, duration, warmup, directory, miswire=False):
    """
    Start K nodes, drive them, and return (per-robot figures, cross-talk list).

    :param miswire: start the last node with robot0's frame prefix and joint_states
        (a fleet the cross-talk check must catch)
    """
    params = snake_params(10, directory)
    config = config_from_file(params)
    processes = []
    logs = []
    for k in range(K):
        log = tempfile.TemporaryFile()
        command = subject_command('node', params) + ['-r', f'__ns:=/robot{k}',
                                                     '-p', f'frame_prefix:=robot{k}/']
        if miswire and k == K - 1 and K > 1:
            command += ['-p', 'frame_prefix:=robot0/', '-r', 'joint_states:=/robot0/joint_states']
        processes.append(subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT))
        logs.append(log)
    context = rclpy.Context()
    rclpy.init(context=context)
    executor = EventsExecutor(context=context)
    driver = Driver(config, K, context)
    executor.add_node(driver.node)
    try:
        deadline = time.time() + 30.0 + 5.0 * K
        while not driver.matched():
            for process, log in zip(processes, logs):
                if process.poll() is not None or time.time() > deadline:
                    log.seek(0)
                    raise RuntimeError(f'a node did not come up:\n{log.read().decode()}')
            executor.spin_once(timeout_sec=0.1)
        for phase, length in (('warmup', warmup), ('measure', duration)):
            if phase == 'measure':
                for robot in driver.robots:
                    robot.sent.clear()
                    robot.answers.clear()
                    robot.outputs = 0
                cpu_0 = [cpu_seconds(p.pid) for p in processes]
            drive(executor, driver.send, rate, length)
        cpu_1 = [cpu_seconds(p.pid) for p in processes]
        drain = time.perf_counter() + 0.5
        while time.perf_counter() < drain:
            executor.spin_once(timeout_sec=0.05)
        figures = []
        for robot, c0, c1 in zip(driver.robots, cpu_0, cpu_1):
            sent = dict(robot.sent)
            latencies = [robot.answers[key] - t for key, t in sent.items()
                         if key in robot.answers]
            figures.append({
                'name': robot.name, 'updates': len(sent), 'outputs': robot.outputs,
                'answered': len(latencies) / max(1, len(sent)),
                'p50': 1e3 * float(np.percentile(latencies, 50)) if latencies else math.nan,
                'p99': 1e3 * float(np.percentile(latencies, 99)) if latencies else math.nan,
                'cpu_per_update': (c1 - c0) / max(1, len(sent))})
        return figures, list(driver.cross_talk)
    finally:
        executor.remove_node(driver.node)
        driver.node.destroy_node()
        rclpy.shutdown(context=context)
        for process in processes:
            process.send_signal(2)
        for process in processes:
            try:
                process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
        for log in logs:
            log.close()


def main():
    """Run the fleet and print per-node figures and the cross-talk check."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--nodes', type=int, default=8, help='K namespaced nodes')
    parser.add_argument('--rate', type=float, default=200.0, help='input rate per node, Hz')
    parser.add_argument('--duration', type=float, default=10.0, help='measured seconds')
    parser.add_argument('--warmup', type=float, default=WARMUP, help='unmeasured seconds first')
    parser.add_argument('--domain', type=int, default=75)
    parser.add_argument('--load', action='store_true',
                        help='measure beside one busy process per core but one')
    parser.add_argument('--miswire', action='store_true',
                        help="give the last node robot0's prefix and inputs (checks the check)")
    args = parser.parse_args()
    use_loopback(args.domain)
    with tempfile.TemporaryDirectory() as directory, \
            busy_cores(busy_count() if args.load else 0) as load:
        print(f'{args.nodes} nodes x {args.rate:g} Hz, 10-link snake, {args.duration:g} s; '
              f'{describe(load)}')
        figures, cross_talk = run_fleet(args.nodes, args.rate, args.duration, args.warmup,
                                        directory, args.miswire)
    print(f'{"node":8} {"inputs":>7} {"outputs":>8} {"answered":>9} {"p50 ms":>7} '
          f'{"p99 ms":>7} {"CPU us/update":>14}')
    for f in figures:
        print(f'{f["name"]:8} {f["updates"]:7d} {f["outputs"]:8d} {100 * f["answered"]:8.2f}% '
              f'{f["p50"]:7.2f} {f["p99"]:7.2f} {1e6 * f["cpu_per_update"]:14.1f}')
    for name, frame_id, stamp, owner in cross_talk[:5]:
        print(f'CROSS-TALK: {name} published frame {frame_id!r} for an input of {owner} '
              f'(stamp {stamp[0]}.{stamp[1]:09d})')
    answered = min(f['answered'] for f in figures)
    p99 = max(f['p99'] for f in figures)
    print(f'targets: answered >= 99% ({"met" if answered >= 0.99 else "MISSED"}), '
          f'no cross-talk ({"met" if not cross_talk else "MISSED"})')
    print(f'fleet K={args.nodes} at {args.rate:g} Hz: answered min {100 * answered:.2f}%; '
          f'p99 max {p99:.2f} ms; cross-talk: {len(cross_talk)} ({describe(load)})')


if __name__ == '__main__':
    main()

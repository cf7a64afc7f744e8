"""
Shared driver of the node benchmarks: start a subject process, feed it, measure it.

The driver publishes JointState (with velocities) at a fixed rate and a body
twist, subscribes to every output topic of the subject, and reads the
subject's CPU time and RSS from /proc.  DDS stays on loopback: the subject
and this process get ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST and the domain
chosen by the calling script.
"""

import contextlib
import math
import os
import subprocess
import sys
import tempfile
import time

from geometry_msgs.msg import TwistStamped
import numpy as np
from planar_kinematics.pipeline.config.parameters import config_from_file
import rclpy
from rclpy.experimental import EventsExecutor
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import JointState
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
CLOCK_TICKS = os.sysconf('SC_CLK_TCK')


def use_loopback(domain_id):
    """Keep DDS on loopback, in a domain of this benchmark's own."""
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    os.environ.setdefault('ROS_DOMAIN_ID', str(domain_id))


def snake_params(N, directory, input_depth=None, tag=''):
    """
    Write a params file of an N-link snake (medial frames + body frame).

    :param input_depth: the joint_states subscription's history depth (a
        ``qos_overrides`` entry), or None for the node's default
    """
    names = [f'link{i + 1}' for i in range(N)]
    params = {'/**': {'ros__parameters': {
        'chain': {'link_names': names, 'link_lengths': [0.1] * N,
                  'joint_names': [f'joint{k + 1}' for k in range(N - 1)]},
        'body_frame': {'type': 'com_mean'},
        'publish': {'frames': ['medial']},
        'twist': {'timeout': 1.0}}}}
    if input_depth is not None:
        params['/**']['ros__parameters']['qos_overrides'] = {
            '/joint_states': {'subscription': {'depth': input_depth}}}
    path = os.path.join(directory, f'snake_{N}{tag}.yaml')
    with open(path, 'w') as stream:
        yaml.safe_dump(params, stream)
    return path


def drive(executor, send, rate, length):
    """Call send() at rate Hz for length seconds, spinning executor in between (no bursts)."""
    period = 1.0 / rate
    start = time.perf_counter()
    next_send = start
    while time.perf_counter() - start < length:
        now = time.perf_counter()
        if now >= next_send:
            send()
            next_send += period
            if now - next_send > 0.1:   # fell far behind: do not burst
                next_send = now + period
        executor.spin_once(timeout_sec=max(0.0, next_send - time.perf_counter()))


def cpu_seconds(pid):
    """Return user + system CPU seconds of a process (/proc/<pid>/stat)."""
    with open(f'/proc/{pid}/stat') as stream:
        fields = stream.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / CLOCK_TICKS


def rss_mib(pid):
    """Return the resident set size of a process in MiB (/proc/<pid>/status)."""
    with open(f'/proc/{pid}/status') as stream:
        for line in stream:
            if line.startswith('VmRSS:'):
                return int(line.split()[1]) / 1024.0
    return math.nan


def subject_command(subject, params_file):
    """
    Return the command line of a subject.

    'node' (kinematics_node as installed), 'relay' (relay.py), 'relay:floor'
    (relay.py --floor), or 'node:<executor>' (the node on another rclpy
    executor, node_variant.py).
    """
    if subject == 'node':
        executable = os.path.join(os.path.dirname(sys.executable), 'kinematics_node')
        command = [executable] if os.path.exists(executable) else [
            sys.executable, '-m', 'planar_kinematics.ros.node']
    elif subject.startswith('node:'):
        command = [sys.executable, os.path.join(HERE, 'node_variant.py'),
                   subject.split(':', 1)[1]]
    else:
        command = [sys.executable, os.path.join(HERE, 'relay.py')] + (
            ['--floor'] if subject == 'relay:floor' else [])
    return command + ['--ros-args', '--params-file', params_file]


class Driver:
    """Feeds joint states at a fixed rate and records what comes back."""

    def __init__(self, config, rate, context):
        self.node = rclpy.create_node('benchmark_driver', context=context)
        self.joint_names = list(config.chain.joint_names)
        self.rate = rate
        self.js_pub = self.node.create_publisher(JointState, 'joint_states',
                                                 qos_profile_sensor_data)
        self.twist_pub = self.node.create_publisher(TwistStamped, 'body_twist',
                                                    qos_profile_sensor_data)
        self.topics = [f'link_twists/{frame}' for _, _, frame in config.link_topics()]
        self.received = 0
        for topic in self.topics:
            self.node.create_subscription(TwistStamped, topic, self._on_link, 10, raw=True)
        self.node.create_subscription(TwistStamped, 'body_frame/twist', self._on_beta, 10)
        self.answer_times = {}
        self.sent = {}
        self.count = 0

    def _on_link(self, _):
        self.received += 1

    def _on_beta(self, msg):
        key = (msg.header.stamp.sec, msg.header.stamp.nanosec)
        self.answer_times[key] = time.time()

    def matched(self):
        """Return True when the subject subscribes and publishes."""
        return (self.node.count_subscribers('joint_states') > 0
                and self.node.count_publishers('body_frame/twist') > 0)

    def send(self):
        """Publish one joint state (and a body twist every tenth)."""
        t = time.time()
        stamp = self.node.get_clock().now().to_msg()
        k = np.arange(len(self.joint_names))
        if self.count % 10 == 0:
            twist = TwistStamped()
            twist.header.stamp = stamp
            twist.twist.linear.x = 0.1
            self.twist_pub.publish(twist)
        msg = JointState()
        msg.header.stamp = stamp
        msg.name = self.joint_names
        msg.position = (0.5 * np.sin(2.0 * t + 0.7 * k)).tolist()
        msg.velocity = (1.0 * np.cos(2.0 * t + 0.7 * k)).tolist()
        self.js_pub.publish(msg)
        self.sent[(stamp.sec, stamp.nanosec)] = t
        self.count += 1


@contextlib.contextmanager
def running(subject, params_file, make_driver):
    """
    Start ``subject`` on a params file and a driver node beside it; stop both afterwards.

    :param make_driver: a callable taking the rclpy Context, returning a driver with
        ``node`` and ``matched()``
    :return: (the subject's process, the EventsExecutor, the driver) once matched
    """
    log = tempfile.TemporaryFile()
    process = subprocess.Popen(subject_command(subject, params_file), env=dict(os.environ),
                               stdout=log, stderr=subprocess.STDOUT)
    context = rclpy.Context()
    rclpy.init(context=context)
    executor = EventsExecutor(context=context)
    driver = make_driver(context)
    executor.add_node(driver.node)
    try:
        deadline = time.time() + 20.0
        while not driver.matched():
            if process.poll() is not None or time.time() > deadline:
                log.seek(0)
                raise RuntimeError(f'{subject} did not come up:\n{log.read().decode()}')
            executor.spin_once(timeout_sec=0.1)
        yield process, executor, driver
    finally:
        executor.remove_node(driver.node)
        driver.node.destroy_node()
        rclpy.shutdown(context=context)
        process.send_signal(2)
        try:
            process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
        log.close()


def measure(subject, params_file, rate, duration, warmup=2.0, domain_id=None):
    """
    Run one subject under load and return its figures.

    :return: dict with cpu_per_update (s), answered (fraction), p50, p99 and
        p999 latency (ms), rss_start and rss_end (MiB), updates
    """
    config = config_from_file(params_file)
    with running(subject, params_file, lambda context: Driver(config, rate, context)) as (
            process, executor, driver):
        phases = {'warmup': warmup, 'measure': duration}
        figures = {}
        for phase, length in phases.items():
            if phase == 'measure':
                driver.sent.clear()
                driver.answer_times.clear()
                cpu_0, rss_0, t_0 = cpu_seconds(process.pid), rss_mib(process.pid), time.time()
            drive(executor, driver.send, rate, length)
        cpu_1, rss_1 = cpu_seconds(process.pid), rss_mib(process.pid)
        elapsed = time.time() - t_0
        drain = time.perf_counter() + 0.5
        while time.perf_counter() < drain:
            executor.spin_once(timeout_sec=0.05)
        sent = dict(driver.sent)
        latencies = [driver.answer_times[key] - t for key, t in sent.items()
                     if key in driver.answer_times]
        figures = {
            'updates': len(sent),
            'rate': len(sent) / elapsed,
            'cpu_per_update': (cpu_1 - cpu_0) / max(1, len(sent)),
            'answered': len(latencies) / max(1, len(sent)),
            'p50': 1e3 * float(np.percentile(latencies, 50)) if latencies else math.nan,
            'p99': 1e3 * float(np.percentile(latencies, 99)) if latencies else math.nan,
            'p999': 1e3 * float(np.percentile(latencies, 99.9)) if latencies else math.nan,
            'rss_start': rss_0,
            'rss_end': rss_1,
        }
        return figures


# -- odometry under load (node_cost.py --odometry) ----------------------------------

def swimmer_params(directory, qos=None, tag=''):
    """
    Write config/swimmer_viscous.yaml (connection, odometry on) with a joint_states QoS.

    :param qos: None for the node's default, else (reliability, depth) as a
        ``qos_overrides`` entry, e.g. ('best_effort', 5) for the sensor-data profile
    """
    with open(os.path.join(HERE, '..', 'config', 'swimmer_viscous.yaml')) as stream:
        params = yaml.safe_load(stream)
    if qos is not None:
        reliability, depth = qos
        params['/**']['ros__parameters']['qos_overrides'] = {'/joint_states': {'subscription': {
            'reliability': reliability, 'depth': depth}}}
    path = os.path.join(directory, f'swimmer{tag}.yaml')
    with open(path, 'w') as stream:
        yaml.safe_dump(params, stream)
    return path


class OdometryDriver:
    """Publishes a serpenoid gait, reliable, and records /odom and /diagnostics."""

    def __init__(self, config, rate, context):
        from diagnostic_msgs.msg import DiagnosticArray
        from nav_msgs.msg import Odometry
        from planar_kinematics.locomotion.gait import serpenoid
        from rclpy.qos import QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy
        self.node = rclpy.create_node('odometry_driver', context=context)
        self.names = list(config.chain.joint_names)
        self.gait = serpenoid(self.names, frequency=1.0)
        qos = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=1000,
                         reliability=QoSReliabilityPolicy.RELIABLE)
        self.publisher = self.node.create_publisher(JointState, 'joint_states', qos)
        self.odometry = {}
        self.reports = []
        self.node.create_subscription(Odometry, 'odom', self._on_odometry, qos)
        self.node.create_subscription(DiagnosticArray, '/diagnostics',
                                      lambda m: self.reports.append(m.status[0]), 100)
        self.rate = rate
        self.sent = []   # (t, r, r_dot) of every message sent
        self.start = 100.0

    def _on_odometry(self, msg):
        stamp = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        self.odometry[round(stamp, 6)] = (p.x, p.y, 2.0 * math.atan2(q.z, q.w))

    def matched(self):
        """Return True when the node subscribes and publishes odometry."""
        return (self.node.count_subscribers('joint_states') > 0
                and self.node.count_publishers('odom') > 0)

    def send(self):
        """Publish the next sample of the gait, stamped on a fixed grid."""
        k = len(self.sent)
        t = self.start + k / self.rate
        r, r_dot = self.gait.joints(np.array([k / self.rate]))
        msg = JointState()
        msg.header.stamp.sec = int(t)
        msg.header.stamp.nanosec = int(round((t - int(t)) * 1e9))
        msg.name = self.names
        msg.position = r[0].tolist()
        msg.velocity = r_dot[0].tolist()
        self.publisher.publish(msg)
        self.sent.append((msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec,
                          msg.position, msg.velocity))


def measure_odometry(params_file, rate, duration, drain=5.0):
    """
    Run the node with odometry on, fed a gait at rate Hz; return answered, gaps, odometry error.

    The reference is the offline :class:`~planar_kinematics.pipeline.runtime.update.Pipeline`
    fed every message sent: what the node would publish had it lost none.  The
    error is the distance between the node's last odometry and the reference's
    at the same stamp.

    :return: dict with sent, answered (fraction), gaps and missed (the node's
        /diagnostics), error (m), reference distance travelled (m)
    """
    from planar_kinematics.pipeline.runtime.update import Pipeline
    config = config_from_file(params_file)
    with running('node', params_file, lambda context: OdometryDriver(config, rate, context)) as (
            process, executor, driver):
        time.sleep(0.5)   # discovery of the reliable endpoints settles
        drive(executor, driver.send, rate, duration)
        last = round(driver.sent[-1][0], 6)
        end = time.perf_counter() + drain
        while time.perf_counter() < end and last not in driver.odometry:
            executor.spin_once(timeout_sec=0.05)
        end = time.perf_counter() + 1.5   # one more /diagnostics report
        while time.perf_counter() < end:
            executor.spin_once(timeout_sec=0.05)
        reference = Pipeline(config)
        poses = {}
        for t, r, r_dot in driver.sent:
            reference.joint_state(t, config.chain.joint_names, r, r_dot)
            poses[round(t, 6)] = reference.world.odometry.pose.copy()
        answered = [t for t in poses if t in driver.odometry]
        error = math.nan
        if answered:
            t = max(answered)
            error = float(np.hypot(*(np.array(driver.odometry[t][:2]) - poses[t][:2])))
        values = {kv.key: kv.value for kv in driver.reports[-1].values} if driver.reports else {}
        return {'sent': len(driver.sent), 'answered': len(answered) / len(driver.sent),
                'gaps': int(values.get('joint_states gaps', 0)),
                'missed': int(values.get('joint_states missed in gaps', 0)),
                'error': error, 'distance': float(np.hypot(*poses[last][:2]))}

"""
Helpers of the demo and tool tests: environment, subprocesses, bags written by hand.

Importing this module confines DDS to this host (ROS_AUTOMATIC_DISCOVERY_RANGE
forced to LOCALHOST) and keeps ROS_DOMAIN_ID when it is set (conftest sets one
for the test run), else picks one, so every process the tests start stays
off the network.  The expected values of these tests come from
:class:`support.model.Model` (``Model.from_file`` of a config file).
"""

import math
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

import numpy as np
from rosbags.rosbag2 import Reader, StoragePlugin, Writer
from rosbags.typesys import get_typestore, Stores

os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
if not os.environ.get('ROS_DOMAIN_ID'):
    os.environ['ROS_DOMAIN_ID'] = str(1 + os.getpid() % 100)

REPO = Path(__file__).resolve().parents[2]
CONFIG = REPO / 'config'
BIN = Path(sys.executable).parent
TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
JOINT_STATE = 'sensor_msgs/msg/JointState'
TWIST_STAMPED = 'geometry_msgs/msg/TwistStamped'


def ros_env(**extra):
    """Return a subprocess environment: DDS on loopback, this run's domain, no colour."""
    env = dict(os.environ)
    env.update(ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST', ROS_STATIC_PEERS='',
               ROS_DOMAIN_ID=os.environ['ROS_DOMAIN_ID'], PYTHONUNBUFFERED='1',
               RCUTILS_COLORIZED_OUTPUT='0', RCUTILS_LOGGING_BUFFERED_STREAM='0')
    env.update(extra)
    return env


def run_tool(name, *args, timeout=120, cwd=None):
    """Run the console script ``name`` (next to this Python); return CompletedProcess."""
    return subprocess.run([str(BIN / name), *map(str, args)], env=ros_env(),
                          stdin=subprocess.DEVNULL, capture_output=True, text=True,
                          timeout=timeout, cwd=cwd or REPO)


def assert_clean_error(result, *words):
    """Assert a non-zero exit with a one-line message holding ``words`` and no traceback."""
    assert result.returncode != 0, result.stdout + result.stderr
    assert 'Traceback' not in result.stderr, result.stderr
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, result.stderr
    for word in words:
        assert word in lines[0], lines[0]
    return lines[0]


# -- bags ---------------------------------------------------------------------------

def split(t):
    """Return (sec, nanosec) of t seconds."""
    ns = int(round(t * 1e9))
    return ns // 1_000_000_000, ns % 1_000_000_000


def joint_state(t, names, positions, velocities=()):
    """Return a rosbags JointState."""
    types = TYPESTORE.types
    sec, nanosec = split(t)
    return types[JOINT_STATE](
        header=types['std_msgs/msg/Header'](
            stamp=types['builtin_interfaces/msg/Time'](sec=sec, nanosec=nanosec), frame_id=''),
        name=list(names), position=np.asarray(positions, dtype=float),
        velocity=np.asarray(velocities, dtype=float), effort=np.zeros(0))


def twist_stamped(t, xi, frame_id='base'):
    """Return a rosbags TwistStamped of (v_x, v_y, omega)."""
    types = TYPESTORE.types
    sec, nanosec = split(t)
    vector = types['geometry_msgs/msg/Vector3']
    return types[TWIST_STAMPED](
        header=types['std_msgs/msg/Header'](
            stamp=types['builtin_interfaces/msg/Time'](sec=sec, nanosec=nanosec),
            frame_id=frame_id),
        twist=types['geometry_msgs/msg/Twist'](linear=vector(x=xi[0], y=xi[1], z=0.0),
                                               angular=vector(x=0.0, y=0.0, z=xi[2])))


def write_bag(path, records, storage='mcap'):
    """
    Write (topic, msgtype, bag time in s, rosbags message) records into a new rosbag2.

    A record whose message is bytes is written as they are (a payload no reader decodes).

    :param storage: 'mcap' or 'sqlite3'
    """
    plugin = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}[storage]
    writer = Writer(path, version=9, storage_plugin=plugin)
    writer.open()
    connections = {}
    for topic, msgtype, t, msg in records:
        if topic not in connections:
            connections[topic] = writer.add_connection(topic, msgtype, typestore=TYPESTORE)
        data = msg if isinstance(msg, bytes) else TYPESTORE.serialize_cdr(msg, msgtype)
        writer.write(connections[topic], int(round(t * 1e9)), data)
    writer.close()
    return path


def read_bag(path):
    """Return topic -> list of (bag time ns, msgtype, message), deserialized by rosbags."""
    out = {}
    with Reader(path) as reader:
        for connection, timestamp, data in reader.messages():
            out.setdefault(connection.topic, []).append(
                (timestamp, connection.msgtype,
                 TYPESTORE.deserialize_cdr(data, connection.msgtype)))
    return out


def xi_of(msg):
    """Return (v_x, v_y, omega) of a TwistStamped (rosbags or rclpy)."""
    return np.array([msg.twist.linear.x, msg.twist.linear.y, msg.twist.angular.z])


def stamp_of(msg):
    """Return (sec, nanosec) of a stamped message."""
    return msg.header.stamp.sec, msg.header.stamp.nanosec


def smooth_inputs(n, count, rate=50.0, start=100.0, seed=1):
    """
    Return (times, r, r_dot, xi): a smooth, non-serpenoid joint trajectory and twists.

    r_j(t) = a_j sin(w_j t + p_j) + b_j t, with its analytical rate; xi varies too.
    """
    rng = np.random.default_rng(seed)
    a, w, p, b = (rng.uniform(0.3, 0.9, n), rng.uniform(1.0, 4.0, n),
                  rng.uniform(-math.pi, math.pi, n), rng.uniform(-0.2, 0.2, n))
    times = start + np.arange(count) / rate
    tau = (times - start)[:, None]
    r = a * np.sin(w * tau + p) + b * tau
    r_dot = a * w * np.cos(w * tau + p) + b
    xi = np.stack([0.3 + 0.1 * np.sin(tau[:, 0]), 0.05 * np.cos(2 * tau[:, 0]),
                   0.2 * np.sin(3 * tau[:, 0])], axis=-1)
    return times, r, r_dot, xi


def input_records(model, times, r, r_dot=None, xi=None, joint_topic='/joint_states',
                  twist_topic='/body_twist', twist_until=None):
    """
    Return bag records: per sample a twist (mobile) just before its joint state.

    :param r_dot: None to leave JointState.velocity empty
    :param twist_until: send twists only at times <= this
    """
    records = []
    for k, t in enumerate(times):
        if model.mobile and xi is not None and (twist_until is None or t <= twist_until):
            records.append((twist_topic, TWIST_STAMPED, t, twist_stamped(t, xi[k])))
        records.append((joint_topic, JOINT_STATE, t + 1e-6,
                        joint_state(t, model.joint_names, r[k],
                                    () if r_dot is None else r_dot[k])))
    return records


# -- PNG files --------------------------------------------------------------------------

def png_size(path):
    """Return (width, height) of a PNG, checking its signature and IHDR chunk."""
    data = Path(path).read_bytes()
    assert data[:8] == b'\x89PNG\r\n\x1a\n', f'{path} is not a PNG'
    assert data[12:16] == b'IHDR'
    return int.from_bytes(data[16:20], 'big'), int.from_bytes(data[20:24], 'big')


# -- processes ------------------------------------------------------------------------

class Processes:
    """Subprocesses started by one test, all stopped (SIGINT, then kill) in teardown."""

    def __init__(self, directory):
        self.directory = Path(directory)
        self.started = []

    def start(self, argv, label, **kwargs):
        """Start ``argv`` with output in ``<label>.out``; return the Popen."""
        log = open(self.directory / f'{label}.out', 'wb')
        process = subprocess.Popen([str(a) for a in argv], env=kwargs.pop('env', ros_env()),
                                   stdin=subprocess.DEVNULL, stdout=log,
                                   stderr=subprocess.STDOUT, cwd=kwargs.pop('cwd', REPO),
                                   **kwargs)
        process.log_file, process.log_path = log, self.directory / f'{label}.out'
        self.started.append(process)
        return process

    @staticmethod
    def output(process):
        """Return what the process wrote so far."""
        process.log_file.flush()
        return process.log_path.read_text(encoding='utf-8', errors='replace')

    def stop_all(self):
        """Stop every process still running and reap it; close the logs."""
        for process in self.started:
            for sig, wait in ((signal.SIGINT, 5.0), (signal.SIGKILL, 5.0)):
                if process.poll() is not None:
                    break
                try:
                    process.send_signal(sig)
                    process.wait(timeout=wait)
                except subprocess.TimeoutExpired:
                    pass
            process.log_file.close()


def kill_pids(pids):
    """SIGKILL each pid that still exists (teardown of grandchildren)."""
    for pid in pids:
        try:
            os.kill(pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass


def children_of(pid):
    """Return the pids whose parent is ``pid`` (from /proc)."""
    found = []
    for entry in os.listdir('/proc'):
        if not entry.isdigit():
            continue
        try:
            with open(f'/proc/{entry}/stat', encoding='utf-8') as stream:
                stat = stream.read()
        except OSError:
            continue
        # The command name is in parentheses and may hold spaces: split after it.
        fields = stat[stat.rindex(')') + 2:].split()
        if int(fields[1]) == pid:
            found.append(int(entry))
    return found


def alive(pid):
    """Return whether ``pid`` exists and is not a zombie."""
    try:
        with open(f'/proc/{pid}/stat', encoding='utf-8') as stream:
            stat = stream.read()
    except OSError:
        return False
    return stat[stat.rindex(')') + 2] != 'Z'


def wait_for(predicate, timeout, interval=0.05):
    """Poll ``predicate`` until true or ``timeout``; return its last value."""
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            return bool(predicate())
        time.sleep(interval)
    return True


def demo_like_bag(path, seed=30, count=20):
    """
    Write a bag laid out as ``make demo`` records it; return (path, times, r, r_dot).

    The swimmer's joint states (alpha1, alpha2) without /body_twist (the demo's
    twist.source is connection) and the node's recorded beta twist.
    """
    from support.model import Model   # support.model does not import this module
    model = Model.from_file(CONFIG / 'three_link_swimmer.yaml')
    times, r, r_dot, xi = smooth_inputs(2, count, seed=seed)
    records = input_records(model, times, r, r_dot)
    records += [('/body_frame/twist', TWIST_STAMPED, t + 2e-6, twist_stamped(t, xi[k], 'body'))
                for k, t in enumerate(times)]
    return write_bag(path, records), times, r, r_dot

"""
``make demo``: the three-link swimmer on a serpenoid gait, live, recorded and plotted.

Starts ``kinematics_node`` with config/swimmer_viscous.yaml (``twist.source:
connection``: the swimmer's body velocity follows from its shape, xi = -A(r) r_dot,
and the odometry integrates it) and ``gait_driver`` with the same params file,
shows the body velocities the node publishes in a live table, records the
node's inputs and outputs into a rosbag2 and plots them with the world path of
beta and the links; it prints the net displacement per cycle from the node's
odometry beside the offline model's (planar_kinematics.locomotion.swim); it ends by itself
after ``--cycles`` gait cycles::

    python -m planar_kinematics.demo [--cycles 2] [--params config/snake_10.yaml]

DDS stays on this machine (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST) in a domain
of its own unless the environment already sets them.
"""

import argparse
from datetime import datetime
import importlib
import math
import os
from pathlib import Path
import shutil
import signal
import subprocess
import sys
import time

from geometry_msgs.msg import TwistStamped
import numpy as np
from planar_kinematics.core import se2, world
from planar_kinematics.core.chain import POINTS
from planar_kinematics.locomotion.gait import (gait_from_values, NODE_NAME as GAIT_NODE,
                                               read_gait_file)
from planar_kinematics.locomotion.swim import describe_displacement, swim
from planar_kinematics.offline import bags
from planar_kinematics.offline.plotting import COMPONENTS, plot_run, plotted_topics
from planar_kinematics.pipeline.parameters import config_from_file, load_params_file, NODE_NAME
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy
from rclpy.serialization import deserialize_message
from rclpy.signals import SignalHandlerOptions
from rosbags.rosbag2 import WriterError
from sensor_msgs.msg import JointState

PROG = 'planar_kinematics.demo'
CONFIG_NAME = 'swimmer_viscous.yaml'
# config/swimmer_viscous.yaml, for when neither the source tree nor an
# installed share directory is at hand (test/test_demo.py checks they agree).
EMBEDDED_CONFIG = """\
/**:
  ros__parameters:
    chain:
      link_names: [link1, link2, link3]
      link_lengths: [1.0, 1.0, 1.0]
      joint_names: [alpha1, alpha2]
      joint_types: [revolute, revolute]
      base: mobile
      base_link: link2
    body_frame:
      type: com_mean
      name: body
    twist:
      source: connection
    physics:
      model: viscous
      drag_coefficient: 1.0
      drag_ratio: 2.0
    odometry:
      enabled: true
      world_frame: odom
    publish:
      frames: [proximal, medial, distal]
      connection: true
      power: true
"""
RECORD_QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=100,
                        reliability=QoSReliabilityPolicy.RELIABLE,
                        durability=QoSDurabilityPolicy.VOLATILE)
STARTUP_TIMEOUT = 20.0   # s for the node to come up and the gait to start
LINGER = 0.4             # s to keep recording after the gait ends
IGNORED_TOPICS = ('/rosout', '/parameter_events')
SETTLE = 0.3             # s more of discovery once the node's twist topics show
PLAIN_PERIOD = 0.5       # s between two lines when stdout is not a terminal
TTY_PERIOD = 0.1         # s between two redraws of the table on a terminal


class DemoError(Exception):
    """Something the user should read in one line; the demo exits with status 1."""


def ros_environment(environ=os.environ):
    """
    Keep DDS on this host in a domain of its own, unless the user chose otherwise.

    :return: a line describing the setting, for the user
    """
    notes = []
    if not environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE'):
        environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
        notes.append('localhost only')
    else:
        notes.append(f'discovery range {environ["ROS_AUTOMATIC_DISCOVERY_RANGE"]}')
    if not environ.get('ROS_DOMAIN_ID'):
        # Valid ids on Linux are 0..101; 0 is everyone's default, so pick 1..101.
        environ['ROS_DOMAIN_ID'] = str(1 + os.getpid() % 101)
        notes.append(f'ROS_DOMAIN_ID={environ["ROS_DOMAIN_ID"]} (picked; set it to choose)')
    else:
        notes.append(f'ROS_DOMAIN_ID={environ["ROS_DOMAIN_ID"]}')
    return ', '.join(notes)


def find_config(name=CONFIG_NAME):
    """
    Return the path of an installed or source-tree config file, or None.

    Looks in the source tree next to this package (a checkout or an editable
    install), then in the package's share directory (colcon or pip install).
    """
    source = Path(__file__).resolve().parent.parent / 'config' / name
    if source.is_file():
        return source
    candidates = [Path(sys.prefix) / 'share' / 'planar_kinematics' / 'config' / name]
    try:
        from ament_index_python.packages import get_package_share_directory
        candidates.insert(0, Path(get_package_share_directory('planar_kinematics'))
                          / 'config' / name)
    except (ImportError, LookupError, OSError, ValueError):
        pass   # no ament index (AMENT_PREFIX_PATH unset) or the package is not in it
    return next((path for path in candidates if path.is_file()), None)


def command(executable, module):
    """Return the command of a console script next to this Python, else ``python -m``."""
    script = Path(sys.executable).parent / executable
    if script.is_file() and os.access(script, os.X_OK):
        return [str(script)]
    return [sys.executable, '-m', module]


class Child:
    """A child process with its output in a log file, stopped by SIGINT, then harder."""

    def __init__(self, name, argv, log_path):
        self.name = name
        self.log_path = log_path
        self._log = open(log_path, 'w', encoding='utf-8')
        env = {**os.environ, 'PYTHONUNBUFFERED': '1', 'RCUTILS_COLORIZED_OUTPUT': '0'}
        # A session of its own: Ctrl-C reaches the demo only, which stops the child.
        self.process = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=self._log,
                                        stderr=subprocess.STDOUT, env=env,
                                        start_new_session=True)

    def running(self):
        """Return whether the process is still running."""
        return self.process.poll() is None

    def log_tail(self, lines=5):
        """Return the last lines of the child's log, indented."""
        self._log.flush()
        try:
            text = Path(self.log_path).read_text(encoding='utf-8', errors='replace')
        except OSError:
            return ''
        return '\n'.join('    ' + line for line in text.strip().splitlines()[-lines:])

    def stop(self):
        """Stop the process (SIGINT, then SIGTERM, then SIGKILL) and reap it."""
        for sig, wait in ((signal.SIGINT, 5.0), (signal.SIGTERM, 2.0), (signal.SIGKILL, 5.0)):
            if self.process.poll() is not None:
                break
            try:
                self.process.send_signal(sig)
                self.process.wait(timeout=wait)
            except subprocess.TimeoutExpired:
                continue
            except ProcessLookupError:
                break
        self._log.close()
        return self.process.returncode


class Recorder(Node):
    """Writes every message of the topics it is given, as received (raw CDR), into a rosbag2."""

    def __init__(self, writer, **kwargs):
        """
        Record into ``writer``; add topics with :meth:`record`.

        :param writer: an open :class:`rosbags.rosbag2.Writer`
        """
        super().__init__('planar_kinematics_demo', **kwargs)
        self.writer = writer
        self.latest = {}
        self.counts = {}
        self.subscriptions_by_topic = {}
        self.first_joint_state = None
        self.first_stamp = None   # s: header stamp of the first joint state

    def record(self, topic, type_name):
        """
        Subscribe to ``topic`` of ROS type ``type_name`` (e.g. sensor_msgs/msg/JointState).

        :return: False when the type is unknown here (not recorded)
        """
        if topic in self.counts:
            return True
        package, _, name = type_name.split('/')
        try:
            message_type = getattr(importlib.import_module(f'{package}.msg'), name)
            connection = bags.add_connection(self.writer, topic, type_name)
        except (ImportError, AttributeError, KeyError, WriterError):
            return False
        self.counts[topic] = 0
        self.subscriptions_by_topic[topic] = self.create_subscription(
            message_type, topic, self._recorder(topic, connection), RECORD_QOS, raw=True)
        return True

    def _recorder(self, topic, connection):
        def record(data):
            now = self.get_clock().now().nanoseconds
            self.writer.write(connection, now, data)
            self.counts[topic] += 1
            self.latest[topic] = data
            if topic == '/joint_states' and self.first_joint_state is None:
                self.first_joint_state = now
                stamp = deserialize_message(data, JointState).header.stamp
                self.first_stamp = stamp.sec + 1e-9 * stamp.nanosec
        return record

    def node_publications(self, node_name):
        """Return {topic: type} of what ``node_name`` publishes, as discovered so far."""
        try:
            found = self.get_publisher_names_and_types_by_node(node_name, '/')
        except RuntimeError:   # NodeNameNonExistentError: not discovered yet
            return {}
        return {topic: types[0] for topic, types in found
                if types and topic not in IGNORED_TOPICS}

    def twist(self, topic):
        """Return the latest (v_x, v_y, omega) received on ``topic``, or None."""
        sample = self.sample(topic)
        return None if sample is None else sample[1]

    def sample(self, topic):
        """
        Return the latest sample on ``topic``: (time, (v_x, v_y, omega)), or None.

        The time is the header stamp in seconds after the first joint state's.
        """
        data = self.latest.get(topic)
        if data is None:
            return None
        message = deserialize_message(data, TwistStamped)
        twist, stamp = message.twist, message.header.stamp
        t = stamp.sec + 1e-9 * stamp.nanosec - (self.first_stamp or 0.0)
        return t, (twist.linear.x, twist.linear.y, twist.angular.z)


def _number(value):
    return '      -' if value is None else f'{value:+7.3f}'


def _time(sample):
    return '      -' if sample is None else f'{sample[0]:7.2f}'


OMEGA = '\u03c9'
UNITS = '(' + ', '.join(label for _, label in COMPONENTS) + ')'


class LiveTable:
    """The body velocities being published: a table redrawn in place, or plain lines."""

    def __init__(self, config, recorder, duration, period, stream=sys.stdout):
        self.config = config
        self.recorder = recorder
        self.duration = duration
        self.period = period
        self.stream = stream
        self.tty = stream.isatty() and os.environ.get('TERM', '') != 'dumb'
        self.interval = TTY_PERIOD if self.tty else PLAIN_PERIOD
        self._next = 0.0
        self._drawn = 0
        self._last_line = None
        self.topics = bags.output_topics(config)
        self.twist_topics = [t.topic for t in self.topics]

    def _status(self):
        recorder = self.recorder
        received = sum(recorder.counts.get(t, 0) for t in self.twist_topics)
        if recorder.first_joint_state is None:
            return f'waiting for the gait... twists received: {received}'
        t = (recorder.get_clock().now().nanoseconds - recorder.first_joint_state) * 1e-9
        t = min(t, self.duration)
        return (f't = {t:5.2f} s of {self.duration:.2f} s (cycle {t / self.period:4.2f} of '
                f'{self.duration / self.period:g})   twists received: {received}')

    def _kind(self):
        """Return what the numbers are: body velocities, or the representation chosen."""
        representation = self.config.representation
        return ('body velocities' if representation == 'body'
                else f'{representation} velocities')

    def table(self):
        """
        Return the lines of the table: one row per link, one column group per point.

        A header names the frames and the components with their units; each row
        ends with the time of the samples it shows (header stamp, s after the
        first joint state).
        """
        points = list(self.config.publish_frames)
        by_key = {(t.point, t.link): t.topic for t in self.topics}
        cells = ' '.join(f'{"v_x":>7} {"v_y":>7} {OMEGA:>7}' for _ in points)
        names = [f'{p + " frames":^23}' for p in points]
        width = max(len(n) for n in self.config.chain.link_names + ('beta',)) + 2
        lines = [self._status(),
                 f'{self._kind()} of the {", ".join(points)} frames and of beta, '
                 f"{UNITS}; t: the stamp of each row's samples",
                 ' ' * width + ' '.join(names),
                 f'{"link":<{width}}' + cells + f' {"t [s]":>7}']
        for i, name in enumerate(self.config.chain.link_names):
            row, first = [], None
            for point in points:
                sample = self.recorder.sample(by_key[(POINTS.index(point), i)])
                first = first or sample
                xi = None if sample is None else sample[1]
                row.append(' '.join(_number(v) for v in (xi or (None,) * 3)))
            lines.append(f'{name:<{width}}' + ' '.join(row) + ' ' + _time(first))
        sample = self.recorder.sample(bags.BETA_TOPIC)
        xi = None if sample is None else sample[1]
        beta = ' '.join(_number(v) for v in (xi or (None,) * 3))
        lines.append(f'{"beta":<{width}}' + f'{beta:<{len(cells)}} ' + _time(sample)
                     + f'   ({self.config.body_frame.kind}, frame {self.config.body_frame_name})')
        return lines

    def header(self):
        """Return the header line of the plain output: frames, components, units."""
        topics = plotted_topics(self.config)
        point = next((t.point for t in topics if t.point is not None), None)
        frames = f'{POINTS[point]} frames' if point is not None else 'no link frames'
        return (f'{self._kind()}, {frames} and beta: <frame> v_x v_y {OMEGA} {UNITS}; '
                'sample at: the stamp of the samples shown')

    def line(self):
        """Return one plain line: beta and every plotted link frame, with its sample time."""
        parts = []
        for topic in plotted_topics(self.config):
            sample = self.recorder.sample(topic.topic)
            xi = None if sample is None else sample[1]
            label = 'beta' if topic.link is None else topic.frame_id
            parts.append(f'{label} ' + ' '.join(_number(v).strip() for v in
                                                (xi or (None,) * 3)))
        sample = self.recorder.sample(bags.BETA_TOPIC)
        return (self._status().split('   ')[0] + f' | sample at {_time(sample).strip()} s | '
                + ' | '.join(parts))

    def refresh(self, force=False):
        """Redraw if it is time (or ``force``)."""
        now = time.monotonic()
        if not force and now < self._next:
            return
        self._next = now + self.interval
        if not self.tty:
            started = self.recorder.latest.get(bags.BETA_TOPIC) is not None
            line = self.line() if started else None
            if line is not None and line != self._last_line:
                if self._last_line is None:
                    print(self.header(), file=self.stream)
                print(line, file=self.stream, flush=True)
                self._last_line = line
            return
        lines = self.table()
        if self._drawn:
            self.stream.write(f'\x1b[{self._drawn}F')
        self.stream.write(''.join(f'\x1b[2K{line}\n' for line in lines))
        self.stream.flush()
        self._drawn = len(lines)


def _executable(name):
    """Return how to call a console script: its name if on PATH, else its path (the venv's)."""
    if shutil.which(name):
        return name
    return _relative(Path(sys.executable).parent / name)


def _relative(path):
    try:
        return str(Path(path).resolve().relative_to(Path.cwd()))
    except ValueError:
        return str(path)


def build_parser():
    """Return the command-line parser."""
    parser = argparse.ArgumentParser(
        prog=PROG, description='Drive a chain with a serpenoid gait through kinematics_node, '
        'show the body velocities live, record them to a rosbag2 and plot them.')
    parser.add_argument('--cycles', type=float, default=2.0,
                        help='gait cycles to run (default: %(default)s)')
    parser.add_argument('--frequency', type=float, default=None,
                        help="gait frequency in Hz (default: 0.5, or the gait file's period)")
    parser.add_argument('--gait-file', default=None, metavar='GAIT.yaml',
                        help='drive a Fourier gait file (planar_kinematics_gait optimize) '
                        'instead of the serpenoid')
    parser.add_argument('--params', '--config', dest='params', default=None,
                        metavar='PARAMS.yaml',
                        help=f"the chain's params file (default: config/{CONFIG_NAME})")
    parser.add_argument('--output-dir', default='demo_output', metavar='DIR',
                        help='where the run directory goes (default: %(default)s)')
    parser.add_argument('--storage', choices=('mcap', 'sqlite3'), default='mcap',
                        help='rosbag2 storage (default: %(default)s)')
    return parser


def _raise_interrupt(signum, frame):
    raise KeyboardInterrupt


def _wait(executor, children, until, timeout, what, table=None):
    """Spin until ``until()``; fail when a child dies or ``timeout`` passes."""
    deadline = time.monotonic() + timeout
    while not until():
        for child in children:
            if not child.running() and child.process.returncode != 0:
                raise DemoError(f'{child.name} exited with status {child.process.returncode} '
                                f'(log {_relative(child.log_path)}):\n{child.log_tail()}')
        if time.monotonic() > deadline:
            raise DemoError(f'timed out after {timeout:g} s waiting for {what}')
        executor.spin_once(timeout_sec=0.02)
        if table is not None:
            table.refresh()


def run(args, out=sys.stdout):
    """
    Run the demo; return the exit status.

    :raises DemoError: for a problem the user should read
    :raises KeyboardInterrupt: on Ctrl-C (after stopping the children)
    """
    args.loop = None
    if getattr(args, 'gait_file', None) is not None:
        try:
            args.loop = read_gait_file(args.gait_file)
        except (ValueError, OSError) as error:
            raise DemoError(f'--gait-file {args.gait_file}: {error}') from None
        if args.frequency is None:
            args.frequency = args.loop.frequency
    if args.frequency is None:
        args.frequency = 0.5
    if not args.cycles > 0.0 or not args.frequency > 0.0:
        raise DemoError('--cycles and --frequency must be positive')
    if args.loop is not None:
        args.loop = args.loop.with_period(1.0 / args.frequency)
    print(f'{PROG}: DDS {ros_environment()}', file=out)
    output_dir = Path(args.output_dir)
    run_dir = output_dir / datetime.now().strftime('run_%Y%m%d-%H%M%S')
    suffix = 1
    while run_dir.exists():
        suffix += 1
        run_dir = output_dir / datetime.now().strftime(f'run_%Y%m%d-%H%M%S_{suffix}')
    run_dir.mkdir(parents=True)
    if args.params is not None:
        config_path = Path(args.params)
    else:
        config_path = find_config()
        if config_path is None:
            config_path = run_dir / CONFIG_NAME
            config_path.write_text(EMBEDDED_CONFIG, encoding='utf-8')
            print(f'{PROG}: config/{CONFIG_NAME} not found, using the built-in copy',
                  file=out)
    try:
        config = config_from_file(config_path)
    except ValueError as error:
        raise DemoError(str(error)) from None
    if args.loop is not None and list(args.loop.joint_names) != list(config.chain.joint_names):
        raise DemoError(f'--gait-file {args.gait_file}: joint_names '
                        f'{list(args.loop.joint_names)} are not chain.joint_names '
                        f'{list(config.chain.joint_names)} of {config_path}')
    period = 1.0 / args.frequency
    duration = args.cycles * period
    bag_path, png_path = run_dir / 'bag', run_dir / 'body_velocities.png'
    chain = config.chain
    print(f'{PROG}: {chain.base} chain {list(chain.link_names)} from {_relative(config_path)}; '
          f'{args.cycles:g} gait cycle{"" if args.cycles == 1 else "s"} at '
          f'{args.frequency:g} Hz ({duration:g} s)', file=out)

    children, recorder, interrupted = [], None, False
    context = Context()
    rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
    executor = SingleThreadedExecutor(context=context)
    try:
        with bags.writing(bag_path, args.storage) as writer:
            recorder = Recorder(writer, context=context)
            executor.add_node(recorder)
            _record(args, config_path, run_dir, executor, recorder, children, duration,
                    LiveTable(config, recorder, duration, period, out))
    except KeyboardInterrupt:
        interrupted = True
    finally:
        # A second Ctrl-C must not leave the children running.
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            for child in reversed(children):
                child.stop()
            if recorder is not None:
                recorder.destroy_node()
            executor.shutdown()
            rclpy.try_shutdown(context=context)
        finally:
            signal.signal(signal.SIGINT, previous)
    if interrupted:
        print(f'\n{PROG}: interrupted; kinematics_node and gait_driver stopped', file=out)
    received = 0 if recorder is None else sum(
        recorder.counts.get(t.topic, 0) for t in bags.output_topics(config))
    if received == 0:
        if interrupted:
            return 130
        raise DemoError(f'kinematics_node published nothing (logs in {_relative(run_dir)})')
    print(f'{PROG}: recorded {sum(recorder.counts.values())} messages on '
          f'{len(recorder.counts)} topics', file=out)
    try:
        run = bags.read_run(bag_path, config)
        odometry = read_odometry(bag_path) if config.odometry_enabled else None
        plot_run(png_path, config, run, period=period,
                 title=f'{config_path.name}: '
                 f'{"serpenoid gait" if args.loop is None else Path(args.gait_file).name} '
                 f'at {args.frequency:g} Hz',
                 world=odometry)
    except (bags.BagError, ValueError) as error:
        raise DemoError(f'cannot plot {_relative(bag_path)}: {error}') from None
    if odometry is not None and run.joints is not None:
        print_displacements(config, run.joints.t[0], odometry, args, out, config_path)
    latest = output_dir / 'latest'
    try:
        if latest.is_symlink():
            latest.unlink()
        if not latest.exists():
            latest.symlink_to(run_dir.name, target_is_directory=True)
    except OSError:
        pass
    print(f'  bag:  {_relative(bag_path)}  (rosbag2, {args.storage}: all the node published, '
          'and its inputs)', file=out)
    print(f'  plot: {_relative(png_path)}', file=out)
    print(f'  logs: {_relative(run_dir)}/kinematics_node.log, gait_driver.log', file=out)
    print(f'replay offline: {_executable("planar_kinematics_bag")} '
          f'--params {_relative(config_path)} '
          f'{_relative(bag_path)} {_relative(run_dir / "replayed")}', file=out)
    return 130 if interrupted else 0


def _record(args, config_path, run_dir, executor, recorder, children, duration, table):
    """Start the node and the driver; record until the gait has ended."""
    params = ['--ros-args', '--params-file', str(config_path)]
    # Both at once, so that their start-up and discovery overlap.  The gait
    # waits for two subscribers of joint_states, the node and the recorder, and
    # the recorder subscribes to joint_states last: nothing is missed.
    # TF on, so that the bag has /tf (beta -> every link frame) for RViz or tf2 offline.
    children.append(Child('kinematics_node',
                          command('kinematics_node', 'planar_kinematics.ros.node') + params
                          + ['-p', 'tf.enabled:=true'],
                          run_dir / 'kinematics_node.log'))
    children.append(Child(
        'gait_driver', command('gait_driver', 'planar_kinematics.ros.gait_driver')
        + ([] if args.loop is None else ['--gait-file', str(args.gait_file), '--period',
                                         repr(args.loop.period)]) + params
        + ['-p', f'cycles:={args.cycles!r}', '-p', f'frequency:={args.frequency!r}',
           '-p', 'wait_for_subscribers:=2'],
        run_dir / 'gait_driver.log'))
    driver = children[-1]
    twists = {topic.topic for topic in bags.output_topics(table.config)}
    _wait(executor, children, lambda: twists <= set(recorder.node_publications(NODE_NAME)),
          STARTUP_TIMEOUT, 'kinematics_node to start')
    settle = time.monotonic() + SETTLE
    _wait(executor, children, lambda: time.monotonic() > settle, 2 * SETTLE, 'discovery')
    for topic, type_name in sorted(recorder.node_publications(NODE_NAME).items()):
        if not recorder.record(topic, type_name):
            print(f'{PROG}: not recording {topic}: type {type_name} unknown here',
                  file=table.stream)
    if table.config.chain.mobile and table.config.twist_source == 'topic':
        recorder.record('/body_twist', bags.TWIST_STAMPED)
    recorder.record('/joint_states', bags.JOINT_STATE)
    _wait(executor, children, lambda: not driver.running(), duration + STARTUP_TIMEOUT,
          'the gait to end', table)
    if driver.process.returncode != 0:
        raise DemoError(f'gait_driver exited with status {driver.process.returncode}:\n'
                        f'{driver.log_tail()}')
    linger = time.monotonic() + LINGER
    _wait(executor, children, lambda: time.monotonic() > linger, 2 * LINGER, 'the last messages')
    table.refresh(force=True)


def read_odometry(bag_path):
    """
    Return the node's odometry in a bag, or None.

    :return: (stamps ``(K,)``, poses of beta ``(K, 3)`` with theta unwrapped, the body
        velocities ``(K, 3)`` the odometry holds from each stamp to the next)
    """
    t, poses, xis = [], [], []
    with bags.reading(bag_path) as reader:
        connections = [c for c in reader.connections if c.topic == '/odom']
        for connection, timestamp, data in (reader.messages(connections=connections)
                                            if connections else ()):
            msg = bags.deserialize(connection, timestamp, data)
            pose, twist = msg.pose.pose, msg.twist.twist
            t.append(bags.stamp_seconds(msg.header.stamp))
            poses.append((pose.position.x, pose.position.y,
                          2.0 * math.atan2(pose.orientation.z, pose.orientation.w)))
            xis.append((twist.linear.x, twist.linear.y, twist.angular.z))
    if not t:
        return None
    order = np.argsort(t, kind='stable')
    poses = np.array(poses)[order]
    poses[:, 2] = np.unwrap(poses[:, 2])
    return np.array(t)[order], poses, np.array(xis)[order]


def displacements_per_cycle(odometry, t0, period, cycles):
    """
    Return g(t0 + k T)^-1 g(t0 + (k + 1) T) for each whole cycle the odometry covers.

    Between stamps the pose follows the odometry's own rule: the velocity of a
    stamp held up to the next one, g(t) = g_k exp(xi_k (t - t_k)); a cycle may end
    up to two sample intervals after the last stamp (the gait's last tick).
    """
    t, poses, xis = odometry
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    ends = t0 + period * np.arange(int(np.floor(cycles + 1e-9)) + 1)
    ends = ends[(ends >= t[0]) & (ends <= t[-1] + 2.0 * dt + 1e-9)]
    k = np.clip(np.searchsorted(t, ends, side='right') - 1, 0, len(t) - 1)
    g = world.integrate(poses[k], xis[k], ends - t[k])
    return se2.relative(g[1:], g[:-1])


def print_displacements(config, t0, odometry, args, out, config_path=None):
    """
    Print the net displacement per cycle: the node's odometry and the offline model's.

    The model plays the gait the driver played: its parameters (amplitude, phase,
    offset) from the params file's sections for the driver, the frequency from args.
    """
    period = 1.0 / args.frequency
    live = displacements_per_cycle(odometry, t0, period, args.cycles)
    if not len(live):
        return
    length = float(np.sum(config.chain.link_lengths))
    print(f'{PROG}: net displacement per cycle (in beta at the start of the cycle):', file=out)
    for k, d in enumerate(live):
        print(f'  cycle {k + 1} (odometry):  {describe_displacement(d, length)}', file=out)
    if config.twist_source == 'connection':
        try:
            values = load_params_file(config_path, GAIT_NODE) if config_path else {}
        except ValueError:   # no section for the driver: its defaults
            values = {}
        gait = getattr(args, 'loop', None) or gait_from_values(
            {**values, 'joint_names': list(config.chain.joint_names),
             'frequency': args.frequency, 'cycles': 0.0, 'duration': 0.0})
        model = swim(config, gait, cycles=1).displacements[0]
        print(f'  model (planar_kinematics_gait): {describe_displacement(model, length)}',
              file=out)


def main(argv=None):
    """Run the demo; exit 0 when done, 1 on an error, 130 on Ctrl-C."""
    args = build_parser().parse_args(argv)
    signal.signal(signal.SIGTERM, _raise_interrupt)
    try:
        return run(args)
    except DemoError as error:
        print(f'{PROG}: error: {error}', file=sys.stderr)
        return 1
    except bags.BagError as error:
        print(f'{PROG}: error: {error}', file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        # Only after the children were stopped (while plotting, say).
        print(f'\n{PROG}: interrupted', file=sys.stderr)
        return 130


if __name__ == '__main__':
    sys.exit(main())

"""
The demo's run: plan it from the command line, start the node and the driver, record, report.

:func:`plan` turns the options into a :class:`Plan` (the params file, the gait,
how long, where), :func:`record` runs the children and the recorder until the
gait has ended, and :func:`report` plots the bag and prints the displacement
per cycle (:mod:`planar_kinematics.offline.displacement`).
"""

from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
import shutil
import signal
import sys
import time

from planar_kinematics.demo.live_table import LiveTable
from planar_kinematics.demo.processes import (Child, command, console_script, DemoError, relative,
                                              ros_environment, wait)
from planar_kinematics.demo.recorder import Recorder
from planar_kinematics.errors import PlanarKinematicsError
from planar_kinematics.offline import bags, cli, recorded
from planar_kinematics.offline.displacement import displacement_lines, driver_gait, read_odometry
from planar_kinematics.offline.plotting import plot_run
from planar_kinematics.pipeline.config.parameters import (config_from_file, load_params_file,
                                                          NODE_NAME)
from planar_kinematics.pipeline.errors import ConfigError
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

PROG = 'planar_kinematics.demo'
CONFIG_NAME = 'swimmer_viscous.yaml'
# config/swimmer_viscous.yaml, for when neither the source tree nor an
# installed share directory is at hand (test/demo/test_demo.py checks they agree).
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
STARTUP_TIMEOUT = 20.0   # s for the node to come up and the gait to start
LINGER = 0.4             # s to keep recording after the node answered the gait's end
ANSWER_TIMEOUT = 3.0     # s to wait for the node to answer the last joint state
SETTLE = 0.3             # s more of discovery once the node's twist topics show
# The node's parameters the demo sets on its command line, beside the params file's.
NODE_OVERRIDES = {'tf.enabled': True}   # the bag gets /tf (beta -> every link frame)


def find_config(name=CONFIG_NAME):
    """
    Return the path of an installed or source-tree config file, or None.

    Looks in the source tree next to this package (a checkout or an editable
    install), then in the package's share directory (colcon or pip install).
    """
    source = Path(__file__).resolve().parents[2] / 'config' / name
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


@dataclass(frozen=True)
class Plan:
    """What one run does: its params file and chain, its gait, how long, where it writes."""

    config_path: Path
    config: object           # the node's Config of config_path
    gait_file: object        # the --gait-file path, or None for the serpenoid
    loop: object             # its FourierGait at the run's period, or None
    frequency: float         # Hz
    cycles: float
    run_dir: Path
    storage: str

    @property
    def period(self):
        """Return the gait period, s."""
        return 1.0 / self.frequency

    @property
    def duration(self):
        """Return how long the gait runs, s."""
        return self.cycles * self.period

    @property
    def bag_path(self):
        """Return the path of the run's bag."""
        return self.run_dir / 'bag'

    @property
    def png_path(self):
        """Return the path of the run's plot."""
        return self.run_dir / 'body_velocities.png'


def _frequency(args, loop):
    """Return the run's frequency: --frequency, else the gait file's, else 0.5 Hz."""
    frequency = args.frequency
    if frequency is None:
        frequency = loop.frequency if loop is not None else 0.5
    if not args.cycles > 0.0 or not frequency > 0.0:
        raise DemoError('--cycles and --frequency must be positive')
    return frequency


def _new_run_dir(output_dir):
    """Create and return ``output_dir/run_<date>-<time>[_<k>]``, a directory of its own."""
    run_dir = output_dir / datetime.now().strftime('run_%Y%m%d-%H%M%S')
    suffix = 1
    while run_dir.exists():
        suffix += 1
        run_dir = output_dir / datetime.now().strftime(f'run_%Y%m%d-%H%M%S_{suffix}')
    run_dir.mkdir(parents=True)
    return run_dir


def _config(args, run_dir, out):
    """Return (the params file, its Config): --params, else the installed swimmer's."""
    config_path = Path(args.params) if args.params is not None else find_config()
    if config_path is None:
        config_path = run_dir / CONFIG_NAME
        config_path.write_text(EMBEDDED_CONFIG, encoding='utf-8')
        print(f'{PROG}: config/{CONFIG_NAME} not found, using the built-in copy', file=out)
    try:
        return config_path, config_from_file(config_path)
    except ConfigError as error:
        raise DemoError(str(error)) from None


def plan(args, out=sys.stdout):
    """
    Return the :class:`Plan` of the parsed options; create the run's directory.

    :raises DemoError: for an option or a params file the user should fix (and then
        no run directory is left)
    """
    run_dir = _new_run_dir(Path(args.output_dir))
    try:
        config_path, config = _config(args, run_dir, out)
        loop = None if args.gait_file is None else cli.gait_file_for(
            args.gait_file, config.chain.joint_names, params=config_path)
        frequency = _frequency(args, loop)
    except cli.CommandError:
        shutil.rmtree(run_dir, ignore_errors=True)
        raise
    return Plan(config_path=config_path, config=config, gait_file=args.gait_file,
                loop=None if loop is None else loop.with_period(1.0 / frequency),
                frequency=frequency, cycles=args.cycles, run_dir=run_dir, storage=args.storage)


def children(plan):
    """Return (name, argv, log path) of the kinematics node and the gait driver."""
    params = ['--ros-args', '--params-file', str(plan.config_path)]
    node = (command('kinematics_node', 'planar_kinematics.ros.node') + params
            + [arg for name, value in NODE_OVERRIDES.items()
               for arg in ('-p', f'{name}:={str(value).lower()}')])
    # The gait waits for two subscribers of joint_states, the node and the recorder,
    # and the recorder subscribes to joint_states last: nothing is missed.
    driver = (command('gait_driver', 'planar_kinematics.ros.gait_driver')
              + ([] if plan.loop is None else ['--gait-file', str(plan.gait_file), '--period',
                                               repr(plan.loop.period)]) + params
              + ['-p', f'cycles:={plan.cycles!r}', '-p', f'frequency:={plan.frequency!r}',
                 '-p', 'wait_for_subscribers:=2'])
    return [('kinematics_node', node, plan.run_dir / 'kinematics_node.log'),
            ('gait_driver', driver, plan.run_dir / 'gait_driver.log')]


def record(plan, executor, recorder, started, table):
    """
    Start the node and the driver (into ``started``); record until the gait has ended.

    Both start at once, so that their start-up and discovery overlap.
    """
    for name, argv, log in children(plan):
        started.append(Child(name, argv, log))
    driver = started[-1]
    twists = {topic.topic for topic in bags.output_topics(plan.config)}
    wait(executor, started, lambda: twists <= set(recorder.node_publications(NODE_NAME)),
         STARTUP_TIMEOUT, 'kinematics_node to start')
    settle = time.monotonic() + SETTLE
    wait(executor, started, lambda: time.monotonic() > settle, 2 * SETTLE, 'discovery')
    for topic, type_name in sorted(recorder.node_publications(NODE_NAME).items()):
        if not recorder.record(topic, type_name):
            print(f'{PROG}: not recording {topic}: type {type_name} unknown here',
                  file=table.stream)
    # The recorder subscribes to joint_states, which starts the gait, only once it sees the
    # node's publishers of what it records, and SETTLE later: the node's side of that
    # discovery may lag, and what a volatile publisher sends before it matched is lost.
    wait(executor, started, recorder.matched, STARTUP_TIMEOUT, "the node's topics to match")
    settle = time.monotonic() + SETTLE
    wait(executor, started, lambda: time.monotonic() > settle, 2 * SETTLE, 'discovery')
    if plan.config.chain.mobile and plan.config.twist.source == 'topic':
        recorder.record('/body_twist', bags.TWIST_STAMPED)
    recorder.record('/joint_states', bags.JOINT_STATE)
    wait(executor, started, lambda: not driver.running(), plan.duration + STARTUP_TIMEOUT,
         'the gait to end', table)
    if driver.process.returncode != 0:
        raise DemoError(f'gait_driver exited with status {driver.process.returncode}:\n'
                        f'{driver.log_tail()}')
    # The node's first answers can come late on a busy machine: until it has answered every
    # joint state (or ANSWER_TIMEOUT), then LINGER more.
    deadline = time.monotonic() + ANSWER_TIMEOUT
    wait(executor, started, lambda: recorder.answered() or time.monotonic() > deadline,
         2 * ANSWER_TIMEOUT, 'the last answers')
    linger = time.monotonic() + LINGER
    wait(executor, started, lambda: time.monotonic() > linger, 2 * LINGER, 'the last messages')
    table.refresh(force=True)


def _stop(started, recorder, executor, context):
    """Stop the children and the recorder; a second Ctrl-C must not leave them running."""
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        for child in reversed(started):
            child.stop()
        if recorder is not None:
            recorder.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown(context=context)
    finally:
        signal.signal(signal.SIGINT, previous)


def session(plan, out=sys.stdout):
    """
    Record one run into its bag, the parameters in its metadata.

    :return: (the :class:`Recorder` or None, whether Ctrl-C ended it)
    """
    started, recorder, interrupted = [], None, False
    context = Context()
    rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
    executor = SingleThreadedExecutor(context=context)
    try:
        with bags.writing(plan.bag_path, plan.storage) as writer:
            recorded.record(writer, load_params_file(plan.config_path, NODE_NAME),
                            relative(plan.config_path), NODE_OVERRIDES)
            recorder = Recorder(writer, context=context)
            executor.add_node(recorder)
            record(plan, executor, recorder, started,
                   LiveTable(plan.config, recorder, plan.duration, plan.period, out))
    except KeyboardInterrupt:
        interrupted = True
    finally:
        _stop(started, recorder, executor, context)
    return recorder, interrupted


def report(plan, recorder, out=sys.stdout):
    """Plot the bag, print the displacement per cycle and where everything is."""
    config = plan.config
    print(f'{PROG}: recorded {sum(recorder.counts.values())} messages on '
          f'{len(recorder.counts)} topics', file=out)
    try:
        run = bags.read_run(plan.bag_path, config)
        odometry = read_odometry(plan.bag_path) if config.odometry.enabled else None
        gait = 'serpenoid gait' if plan.loop is None else Path(plan.gait_file).name
        plot_run(plan.png_path, config, run, period=plan.period, world=odometry,
                 title=f'{plan.config_path.name}: {gait} at {plan.frequency:g} Hz')
    except PlanarKinematicsError as error:   # a BagError, nothing to plot, ...
        raise DemoError(f'cannot plot {relative(plan.bag_path)}: {error}') from None
    if odometry is not None and run.joints is not None:
        gait = plan.loop or driver_gait(config, plan.config_path, plan.frequency)
        for line in displacement_lines(config, odometry, run.joints.t[0], plan.period,
                                       plan.cycles, gait):
            print(line if line.startswith(' ') else f'{PROG}: {line}', file=out)
    _link_latest(plan.run_dir)
    print(f'  bag:  {relative(plan.bag_path)}  (rosbag2, {plan.storage}: all the node '
          'published, and its inputs)', file=out)
    print(f'  plot: {relative(plan.png_path)}', file=out)
    print(f'  logs: {relative(plan.run_dir)}/kinematics_node.log, gait_driver.log', file=out)
    print(f'replay offline: {console_script("planar_kinematics_bag")} '
          f'--params {relative(plan.config_path)} '
          f'{relative(plan.bag_path)} {relative(plan.run_dir / "replayed")}', file=out)


def _link_latest(run_dir):
    """Point ``<output dir>/latest`` at ``run_dir``, where links can be made."""
    latest = run_dir.parent / 'latest'
    try:
        if latest.is_symlink():
            latest.unlink()
        if not latest.exists():
            latest.symlink_to(run_dir.name, target_is_directory=True)
    except OSError:
        pass


def run(args, out=sys.stdout):
    """
    Run the demo; return the exit status.

    :raises DemoError: for a problem the user should read
    :raises KeyboardInterrupt: on Ctrl-C (after stopping the children)
    """
    the_plan = plan(args, out)
    print(f'{PROG}: DDS {ros_environment()}', file=out)
    chain = the_plan.config.chain
    print(f'{PROG}: {chain.base} chain {list(chain.link_names)} from '
          f'{relative(the_plan.config_path)}; {the_plan.cycles:g} gait '
          f'cycle{"" if the_plan.cycles == 1 else "s"} at {the_plan.frequency:g} Hz '
          f'({the_plan.duration:g} s)', file=out)
    recorder, interrupted = session(the_plan, out)
    if interrupted:
        print(f'\n{PROG}: interrupted; kinematics_node and gait_driver stopped', file=out)
    received = 0 if recorder is None else sum(
        recorder.counts.get(t.topic, 0) for t in bags.output_topics(the_plan.config))
    if received == 0:
        if interrupted:
            return 130
        raise DemoError(f'kinematics_node published nothing (logs in '
                        f'{relative(the_plan.run_dir)})')
    report(the_plan, recorder, out)
    return 130 if interrupted else 0


def _raise_interrupt(signum, frame):
    raise KeyboardInterrupt


class DemoVerb(cli.Verb):
    """The demo's command line."""

    errors = (bags.BagError,)

    def add_arguments(self, parser):
        """Add the gait, the params file and where the run goes."""
        parser.add_argument('--cycles', type=float, default=2.0,
                            help='gait cycles to run (default: %(default)s)')
        parser.add_argument('--frequency', type=float, default=None,
                            help="gait frequency in Hz (default: 0.5, or the gait file's "
                            'period)')
        parser.add_argument('--gait-file', default=None, metavar='GAIT.yaml',
                            help='drive a Fourier gait file (planar_kinematics_gait optimize) '
                            'instead of the serpenoid')
        cli.add_params(parser, text=f"the chain's params file (default: config/{CONFIG_NAME})",
                       required=False, default=None)
        parser.add_argument('--config', dest='params', default=None, metavar='PARAMS.yaml',
                            help='the same as --params')
        parser.add_argument('--output-dir', default='demo_output', metavar='DIR',
                            help='where the run directory goes (default: %(default)s)')
        cli.add_storage(parser)

    def main(self, args):
        """Run the demo; 130 on Ctrl-C."""
        signal.signal(signal.SIGTERM, _raise_interrupt)
        try:
            return run(args)
        except KeyboardInterrupt:
            # Only after the children were stopped (while plotting, say).
            print(f'\n{PROG}: interrupted', file=sys.stderr)
            return 130


main = cli.Tool(PROG, 'Drive a chain with a serpenoid gait through kinematics_node, show the '
                'body velocities live, record them to a rosbag2 and plot them.', [DemoVerb()])
build_parser = main.build_parser

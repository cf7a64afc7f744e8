"""
The gait driver node: a serpenoid gait on joint_states, a constant twist on body_twist.

A thin adapter over :mod:`planar_kinematics.locomotion.gait`.  Run it with the chain's
params file so that it drives the chain's joints::

    gait_driver --ros-args --params-file config/three_link_swimmer.yaml -p cycles:=2

It reads the sections of its params files keyed ``gait_driver:`` and ``/**:``
(rcl's own rules) and, for every parameter those and ``-p`` leave unset, the
section of the kinematics node in the same namespace (``planar_kinematics:``),
so that one file serves both nodes as ``launch/kinematics.launch.xml`` passes
it.

``--gait-file GAIT.yaml [--period SECONDS]`` (before ``--ros-args``) plays a Fourier gait
file, as ``planar_kinematics_gait optimize`` writes it, at its own period or the given one.
The driver's own options (rate, when to stop, when to start, the body twist) are
:class:`~planar_kinematics.pipeline.config.driver_config.DriverOptions`; the gait is any
:class:`~planar_kinematics.locomotion.gait.Gait`.  Both are read from the parameters
declared in :data:`~planar_kinematics.pipeline.config.schema.GAIT_DRIVER_PARAMETERS`.
"""

import sys

from geometry_msgs.msg import TwistStamped
from planar_kinematics.errors import PlanarKinematicsError
from planar_kinematics.locomotion.gait import read_gait_file
from planar_kinematics.pipeline.config.driver_config import driver_options, gait_from_values
from planar_kinematics.pipeline.config.params_file import read_params_file, section_values
from planar_kinematics.pipeline.config.ros_args import ros_arguments
from planar_kinematics.pipeline.config.schema import GAIT_DRIVER_NAME as NODE_NAME
from planar_kinematics.pipeline.config.schema import GAIT_DRIVER_PARAMETERS as PARAMETERS
from planar_kinematics.pipeline.config.schema import NODE_NAME as KINEMATICS_NODE_NAME
from planar_kinematics.ros.errors import OptionError
from planar_kinematics.ros.runtime import node_options, OptionsParser, run
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy
from sensor_msgs.msg import JointState

UNKNOWN_NODE = '_NODE_NAME_UNKNOWN_'   # rmw's name of a node not discovered yet
ACK_TIMEOUT = 2.0    # s the driver waits, at the gait's end, for its messages to be taken
QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=10,
                 reliability=QoSReliabilityPolicy.RELIABLE,
                 durability=QoSDurabilityPolicy.VOLATILE)


class GaitDriver(Node):
    """Publishes a gait's r(t) and r_dot(t) on joint_states at a fixed rate."""

    def __init__(self, params_files=(), loop=None, **kwargs):
        """
        Declare the parameters, validate the gait, create the publishers and the timer.

        :param params_files: the ``--params-file`` paths of the command line, whose
            ``planar_kinematics:`` sections fill what rcl's overrides leave unset
        :param loop: a Fourier gait (``--gait-file``) to play instead of the serpenoid, or None
        """
        super().__init__(NODE_NAME, **kwargs)
        # An override (params files, -p) wins over the kinematics node's section.
        fallback = self._kinematics_sections(params_files)
        for name, spec in PARAMETERS.items():
            self.declare_parameter(name, fallback.get(name, spec.default), ParameterDescriptor(
                description=spec.text, additional_constraints=spec.constraints,
                dynamic_typing=True, read_only=True))
        values = {name: self.get_parameter(name).value for name in PARAMETERS}
        self.gait = gait_from_values(values, loop)
        self.options = options = driver_options(values, self.gait)
        self.done = False
        self._start = None
        self._waiting_logged = False
        self._joint_state = JointState(name=list(self.gait.joint_names))
        self._joint_publisher = self.create_publisher(JointState, 'joint_states', QOS)
        self._twist_publisher = None
        if options.publish_twist:
            self._twist = TwistStamped()
            (self._twist.twist.linear.x, self._twist.twist.linear.y,
             self._twist.twist.angular.z) = options.body_twist
            self._twist_publisher = self.create_publisher(TwistStamped, 'body_twist', QOS)
        self._timer = self.create_timer(1.0 / options.rate, self._tick)
        self.get_logger().info(f'{self.gait.describe()}, '
                               f'{options.describe(self.gait.frequency)}')

    def _kinematics_sections(self, params_files):
        """Return the kinematics node's params-file values of this node's parameters."""
        fqn = self.get_namespace().rstrip('/') + '/' + KINEMATICS_NODE_NAME
        sections = [section for path in params_files for section in read_params_file(path)]
        return {name: value for name, value in (section_values(sections, fqn) or {}).items()
                if name in PARAMETERS}

    def _subscribed_by(self, wanted):
        """
        Return whether ``wanted`` nodes subscribe to joint_states, each matched.

        Nodes, not subscriptions: kinematics_node adds a second, best-effort one to a
        silent reliable input (its stall watch), which must not start the gait alone.
        """
        if self._joint_publisher.get_subscription_count() < wanted:
            return False
        infos = self.get_subscriptions_info_by_topic(self._joint_publisher.topic_name)
        # A subscription whose node is not discovered yet has no name: it is not counted.
        return len({(info.node_namespace, info.node_name) for info in infos
                    if info.node_name != UNKNOWN_NODE}) >= wanted

    def _tick(self):
        now = self.get_clock().now()
        if self._start is None:
            wanted = self.options.wait_for_subscribers
            if wanted and not self._subscribed_by(wanted):
                if not self._waiting_logged:
                    self._waiting_logged = True
                    self.get_logger().info(f'waiting for {wanted} subscriber(s) of joint_states')
                return
            self._start = now
        t = (now - self._start).nanoseconds * 1e-9
        end_time = self.options.end_time
        if end_time is not None and t > end_time + 1e-9:
            if not self.done:
                self.get_logger().info(f'gait finished after {end_time:g} s')
                # Before the process ends: a subscriber still matching the publisher (a
                # short gait just after discovery) gets what was published, not nothing.
                for publisher in (self._joint_publisher, self._twist_publisher):
                    if publisher is not None:
                        publisher.wait_for_all_acked(Duration(seconds=ACK_TIMEOUT))
            self.done = True
            return
        r, r_dot = self.gait.joints(t)
        stamp = now.to_msg()
        # The twist first, so that the kinematics node has it when the joints arrive.
        if self._twist_publisher is not None:
            self._twist.header.stamp = stamp
            self._twist_publisher.publish(self._twist)
        self._joint_state.header.stamp = stamp
        self._joint_state.position = r.tolist()
        self._joint_state.velocity = r_dot.tolist()
        self._joint_publisher.publish(self._joint_state)


def options_parser():
    """Return the parser of the options before ``--ros-args``."""
    parser = OptionsParser(
        prog=NODE_NAME, allow_abbrev=False,
        usage=f'{NODE_NAME} [-h] [--gait-file GAIT.yaml [--period SECONDS]] '
        '[--ros-args --params-file PARAMS.yaml -p NAME:=VALUE ...]',
        description='Publish a gait on joint_states (and a constant body twist on body_twist '
        'for a mobile chain), for kinematics_node.',
        epilog='Its parameters (amplitude, frequency, phase, offset, rate, cycles, duration, '
        'joint_names, body_twist, wait_for_subscribers) are ROS parameters: see '
        'docs/parameters.md.')
    parser.add_argument('--gait-file', metavar='GAIT.yaml', default=None,
                        help='play this Fourier gait file (planar_kinematics_gait optimize) '
                        'instead of the serpenoid')
    parser.add_argument('--period', metavar='SECONDS', type=float, default=None,
                        help='with --gait-file: play it in SECONDS per cycle (default: the '
                        "file's period)")
    return parser


def gait_file_options(argv):
    """
    Return (FourierGait or None, argv without ``--gait-file FILE`` and ``--period S``).

    Only the arguments before ``--ros-args`` are looked at; ``--help`` prints the
    help and exits.

    :raises OptionError: naming the option, for a bad option or an unreadable file
    :raises GaitError: naming the file, for a gait file refused
    """
    options, rest = node_options(options_parser(), argv)
    if options.gait_file is None:
        if options.period is not None:
            raise OptionError('--period is for --gait-file (the serpenoid has frequency)')
        return None, rest
    try:
        loop = read_gait_file(options.gait_file)
    except OSError as error:
        raise OptionError(f'--gait-file {options.gait_file}: cannot read it: '
                          f'{error.strerror}') from None
    if options.period is not None:
        loop = loop.with_period(options.period)
    return loop, rest


def main(args=None):
    """Run the driver until the gait ends, Ctrl-C or shutdown; exit 1 on bad parameters."""
    try:
        loop, args = gait_file_options(sys.argv if args is None else args)
    except PlanarKinematicsError as error:
        print(f'[FATAL] [{NODE_NAME}]: {error}', file=sys.stderr)
        return 1
    files = ros_arguments(args).params_files
    return run(lambda: GaitDriver(params_files=files, loop=loop), NODE_NAME, args,
               also=(KINEMATICS_NODE_NAME,))


if __name__ == '__main__':
    sys.exit(main())

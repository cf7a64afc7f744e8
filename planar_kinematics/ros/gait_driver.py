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
"""

import sys

from geometry_msgs.msg import TwistStamped
from planar_kinematics.locomotion.gait import (gait_from_values, NODE_NAME, PARAMETERS,
                                               read_gait_file)
from planar_kinematics.pipeline.params_file import read_params_file, section_values
from planar_kinematics.pipeline.ros_args import ros_arguments
from planar_kinematics.pipeline.schema import NODE_NAME as KINEMATICS_NODE_NAME
from planar_kinematics.ros.runtime import run
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy
from sensor_msgs.msg import JointState

QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=10,
                 reliability=QoSReliabilityPolicy.RELIABLE,
                 durability=QoSDurabilityPolicy.VOLATILE)


class GaitDriver(Node):
    """Publishes alpha_k(t) = A sin(omega t + k phi) with its rates, at a fixed rate."""

    def __init__(self, params_files=(), loop=None, **kwargs):
        """
        Declare the parameters, validate the gait, create the publishers and the timer.

        :param params_files: the ``--params-file`` paths of the command line, whose
            ``planar_kinematics:`` sections fill what rcl's overrides leave unset
        :param loop: a Fourier gait (``--gait-file``) to play instead of the serpenoid, or None
        """
        super().__init__(NODE_NAME, **kwargs)
        self._read_kinematics_sections(params_files)
        for name, (default, description) in PARAMETERS.items():
            self.declare_parameter(name, default, ParameterDescriptor(
                description=description, dynamic_typing=True, read_only=True))
        self.gait = gait_from_values(
            {name: self.get_parameter(name).value for name in PARAMETERS}, loop)
        self.done = False
        self._start = None
        self._waiting_logged = False
        self._joint_state = JointState(name=list(self.gait.joint_names))
        self._joint_publisher = self.create_publisher(JointState, 'joint_states', QOS)
        self._twist_publisher = None
        if self.gait.publish_twist:
            self._twist = TwistStamped()
            (self._twist.twist.linear.x, self._twist.twist.linear.y,
             self._twist.twist.angular.z) = self.gait.body_twist
            self._twist_publisher = self.create_publisher(TwistStamped, 'body_twist', QOS)
        self._timer = self.create_timer(1.0 / self.gait.rate, self._tick)
        self.get_logger().info(self.gait.describe())

    def _read_kinematics_sections(self, params_files):
        """Add the kinematics node's params-file values to the overrides rcl left unset."""
        fqn = self.get_namespace().rstrip('/') + '/' + KINEMATICS_NODE_NAME
        sections = [section for path in params_files for section in read_params_file(path)]
        overrides = self._parameter_overrides   # declare_parameter reads this dict
        for name, value in (section_values(sections, fqn) or {}).items():
            if name in PARAMETERS and name not in overrides:
                overrides[name] = Parameter(name, value=value)

    def _tick(self):
        now = self.get_clock().now()
        if self._start is None:
            wanted = self.gait.wait_for_subscribers
            if self._joint_publisher.get_subscription_count() < wanted:
                if not self._waiting_logged:
                    self._waiting_logged = True
                    self.get_logger().info(f'waiting for {wanted} subscriber(s) of joint_states')
                return
            self._start = now
        t = (now - self._start).nanoseconds * 1e-9
        if self.gait.end_time is not None and t > self.gait.end_time + 1e-9:
            if not self.done:
                self.get_logger().info(f'gait finished after {self.gait.end_time:g} s')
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


def gait_file_options(argv):
    """
    Return (FourierGait or None, argv without ``--gait-file FILE`` and ``--period S``).

    Only the arguments before ``--ros-args`` are looked at.

    :raises ValueError: naming the option, for a missing value or a bad file
    """
    argv = list(argv)
    end = argv.index('--ros-args') if '--ros-args' in argv else len(argv)
    options, rest = {}, argv[:1]
    k = 1
    while k < end:
        if argv[k] in ('--gait-file', '--period'):
            if k + 1 >= end:
                raise ValueError(f'{argv[k]} needs a value')
            options[argv[k]] = argv[k + 1]
            k += 2
        else:
            rest.append(argv[k])
            k += 1
    rest += argv[end:]
    if '--gait-file' not in options:
        if '--period' in options:
            raise ValueError('--period is for --gait-file (the serpenoid has frequency)')
        return None, rest
    try:
        loop = read_gait_file(options['--gait-file'])
    except OSError as error:
        raise ValueError(f'--gait-file {options["--gait-file"]}: cannot read it: '
                         f'{error.strerror}') from None
    if '--period' in options:
        try:
            period = float(options['--period'])
        except ValueError:
            raise ValueError(f'--period {options["--period"]!r}: expected seconds') from None
        loop = loop.with_period(period)
    return loop, rest


def main(args=None):
    """Run the driver until the gait ends, Ctrl-C or shutdown; exit 1 on bad parameters."""
    try:
        loop, args = gait_file_options(sys.argv if args is None else args)
    except ValueError as error:
        print(f'[FATAL] [{NODE_NAME}]: {error}', file=sys.stderr)
        return 1
    files = ros_arguments(args).params_files
    return run(lambda: GaitDriver(params_files=files, loop=loop), NODE_NAME, args,
               also=(KINEMATICS_NODE_NAME,))


if __name__ == '__main__':
    sys.exit(main())

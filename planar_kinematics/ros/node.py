"""
The ROS 2 node: joint states and body twist in, a TwistStamped per link frame out.

Wiring only: parameters -> :func:`~planar_kinematics.pipeline.config.parameters.build_config`,
messages -> :class:`~planar_kinematics.pipeline.runtime.update.Pipeline` (the per-message
computation the offline tools share), its updates -> the publishers of
:data:`~planar_kinematics.ros.outputs.OUTPUTS` (one table of every output: topic,
type, QoS, when enabled, what fills it).  Beside it: the parameters are declared
and read by :mod:`planar_kinematics.ros.declarations`, the raw subscriptions and their
stall watch are :mod:`planar_kinematics.ros.subscriptions`, the output publishers
:mod:`planar_kinematics.ros.publishers`, the warnings and events' lines
:mod:`planar_kinematics.ros.events`; every configuration decision is
:class:`~planar_kinematics.pipeline.runtime.manager.ConfigManager`'s.  The process runtime
(spin, signals, start-up errors) is :mod:`planar_kinematics.ros.runtime`.
"""

import sys
import time

from geometry_msgs.msg import TwistStamped, TwistWithCovarianceStamped
from planar_kinematics.pipeline import wire
from planar_kinematics.pipeline.config.schema import NODE_NAME
from planar_kinematics.pipeline.runtime.health import Health, NO_CHAIN_YET
from planar_kinematics.pipeline.runtime.inputs import (lossless_inputs, subscribed_inputs,
                                                       TIME_JUMP_TOLERANCE)
from planar_kinematics.pipeline.runtime.manager import chain_text, ConfigManager
from planar_kinematics.pipeline.runtime.update import Pipeline, PUBLISHED
from planar_kinematics.ros import declarations, messages, outputs
from planar_kinematics.ros.errors import OptionError
from planar_kinematics.ros.events import clock_jump_text, log, not_published, Throttle
from planar_kinematics.ros.publishers import Publishers
from planar_kinematics.ros.runtime import node_options, OptionsParser, run
from planar_kinematics.ros.subscriptions import (deserialize, Inputs, joint_state_fields,
                                                 twist_fields)
from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType, JumpThreshold
from rclpy.duration import Duration
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from std_srvs.srv import Trigger

WARN_PERIOD = 2.0  # seconds between two warnings of one kind
TABLE_POLL_PERIOD = 0.05  # s between two looks at a min_perturbation table being computed
SILENCE_CHECK_PERIOD = 0.1  # s between two looks for a stalled reliable input (health.py)


def _steady():
    return Clock(clock_type=ClockType.STEADY_TIME)


class KinematicsNode(Node):
    """Publishes the body velocity of every link frame and of the body frame beta."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        declarations.declare(self)
        self._throttle = Throttle(self.get_logger(), time.monotonic, WARN_PERIOD)
        self._warned_components = False
        self._config = None
        self._pipeline = None
        self._outputs = Publishers(self, self._on_diagnostics)
        self._health = Health(time.monotonic())
        self._table_timer = None
        # Every configuration decision (parameters, robot_description, tables): manager.py.
        self._manager = ConfigManager(log=self.get_logger().warning)
        values = declarations.values(self)
        try:
            # Chosen once: rclpy keeps a subscription's QoS override parameters from its
            # first creation, so a later parameter change cannot change them.
            self._inputs = Inputs(self, self._health, lossless_inputs(
                values['odometry.enabled'] is True, values['twist.source']),
                {'joint_states': self._on_joint_state, 'body_twist': self._on_body_twist,
                 'robot_description': self._on_robot_description},
                self._throttle.warn)
            self._inputs.description(values)
            self._carry(self._manager.start(values, self._log))
        except Exception:
            # Destroyed now, not whenever the collector frees its cycles (inputs, publishers):
            # until then rcl sends this node name's log lines through its /rosout publisher.
            self.destroy_node()
            raise
        self.add_on_set_parameters_callback(self._on_set_parameters)
        # Serialized: the fields the pipeline needs are read from the bytes (pipeline/wire.py).
        self._joint_state_reader = wire.JointStateReader()
        self._inputs.subscribe('joint_states', JointState)
        if self._inputs.lossless:
            self.create_timer(SILENCE_CHECK_PERIOD, self._inputs.check, clock=_steady())
        self._reset_service = self.create_service(Trigger, 'odometry/reset',
                                                  self._on_odometry_reset)
        # A /clock that goes back (use_sim_time) is seen before the next JointState.
        self._jump_handle = self.get_clock().create_jump_callback(
            JumpThreshold(min_forward=None,
                          min_backward=Duration(seconds=-TIME_JUMP_TOLERANCE),
                          on_clock_change=True),
            post_callback=self._on_clock_jump)
        if self._config is None:
            self.get_logger().info('chain.description urdf: waiting for robot_description on '
                                   f'{self.resolve_topic_name("robot_description")}')
        else:
            self._log_chain()

    def _log_chain(self):
        self.get_logger().info(chain_text(self._config))
        declarations.warn_unknown(self)

    # -- configuration ---------------------------------------------------

    def _on_set_parameters(self, changes):
        decision = self._manager.parameters(declarations.changed(changes),
                                            declarations.values(self, changes))
        if decision.accepted and declarations.declared(changes):
            self._inputs.description(declarations.values(self, changes))
        self._carry(decision)
        return SetParametersResult(successful=decision.accepted, reason=decision.reason)

    def _carry(self, decision):
        """Carry out a :class:`~planar_kinematics.pipeline.runtime.manager.Decision`."""
        if decision.description is not None:
            self._health.description(decision.description)
        if decision.config is not None:
            self._apply(decision.config)
        for level, text in decision.logs:
            self._log(level, text)
        if decision.first_chain:
            declarations.warn_unknown(self)
        if decision.revert:
            self.set_parameters(declarations.parameters_of(decision.revert))
        if self._manager.computing and self._table_timer is None:
            self._table_timer = self.create_timer(TABLE_POLL_PERIOD, self._on_table_poll,
                                                  clock=_steady())

    def _log(self, level, text):
        log(self.get_logger(), level, text)

    def _on_table_poll(self):
        """Look at the table being computed (in the executor's thread, as every callback)."""
        decision = self._manager.table_poll(declarations.values(self))
        if not self._manager.computing:
            self.destroy_timer(self._table_timer)
            self._table_timer = None
        if decision is not None:
            self._carry(decision)

    def _apply(self, config):
        """Switch to a validated config: topics, twist subscription, input state."""
        self._outputs.apply(config)
        twist_type = TwistWithCovarianceStamped if config.twist.covariance else TwistStamped
        # twist.source connection: xi comes from the shape, no body_twist subscription.
        wants_twist = 'body_twist' in subscribed_inputs(config)
        self._inputs.body_twist(twist_type if wants_twist else None)
        lossless = self._inputs.lossless
        if lossless_inputs(config.odometry.enabled, config.twist.source) != lossless:
            self._throttle.warn('qos', 'odometry.enabled or twist.source changed which inputs '
                                'must not be lost, but the input QoS chosen at start-up stays '
                                'until the node restarts (lossless: '
                                f'{sorted(lossless) or "none"})')
        self._health.configure(wants_twist, config.joint_states.timeout, config.twist.timeout)
        self._pipeline = Pipeline(config, previous=self._pipeline)
        self._config = config

    # -- the chain from the URDF (chain.description urdf) -----------------

    def _on_robot_description(self, data):
        """Apply a new URDF from the topic like a validated parameter change."""
        self._health.description('received')
        msg = deserialize(data, String, 'robot_description',
                          lambda now, kind, reason: self._health.description('refused'),
                          self._throttle.warn)
        if msg is None:
            return
        self._carry(self._manager.description(msg.data, declarations.values(self)))

    # -- messages --------------------------------------------------------

    def _time_of(self, sec, nanosec):
        """Return (seconds, :class:`~planar_kinematics.ros.outputs.Stamp`); 0 takes the clock."""
        if sec == 0 and nanosec == 0:
            now = self.get_clock().now()
            sec, nanosec = divmod(now.nanoseconds, 1_000_000_000)
            return now.nanoseconds * 1e-9, outputs.Stamp(sec, nanosec)
        return sec + 1e-9 * nanosec, outputs.Stamp(sec, nanosec)

    def _on_clock_jump(self, jump):
        """Reset the inputs and odometry when the clock goes back or changes source."""
        if self._pipeline is None:
            return   # waiting for robot_description: no inputs yet
        now = self.get_clock().now().nanoseconds * 1e-9
        self._pipeline.time_jumped(now)
        self.get_logger().warning(clock_jump_text(jump))

    def _on_body_twist(self, msg_type, data):
        self._health.body_twists_received += 1
        msg = twist_fields(msg_type, data, self._health, self._throttle.warn)
        if msg is None:
            return
        v_x, v_y, linear_z, angular_x, angular_y, omega = msg.twist
        rejected = self._pipeline.body_twist(self._time_of(msg.sec, msg.nanosec)[0],
                                             (v_x, v_y, omega), msg.covariance)
        self._health.body_twist(time.monotonic(), None if rejected is None
                                else f'body_twist/{rejected.kind}')
        if rejected is not None:
            self._throttle.warn('body_twist', f'body_twist dropped: {rejected.reason}')
        elif not self._warned_components and (linear_z or angular_x or angular_y):
            self._warned_components = True
            self.get_logger().warning(
                'body_twist has non-zero linear.z, angular.x or angular.y: a planar chain '
                'uses only linear.x, linear.y and angular.z; the others are ignored')

    def _on_joint_state(self, data):
        self._health.joint_states_received += 1   # each path below counts its outcome
        if self._pipeline is None:
            self._health.joint_state(time.monotonic(), NO_CHAIN_YET)
            self._throttle.warn('robot_description', 'joint_states ignored: waiting for '
                                'robot_description (chain.description urdf)')
            return
        msg = joint_state_fields(self._joint_state_reader, data, self._health,
                                 self._throttle.warn)
        if msg is None:
            return
        t, stamp = self._time_of(msg.sec, msg.nanosec)
        start = time.perf_counter()
        update = self._pipeline.joint_state(t, msg.name, msg.position, msg.velocity)
        self._health.joint_state(time.monotonic(), not_published(update),
                                 time.perf_counter() - start, update.reason)
        for event in update.events:
            self._throttle.event(event, self._health)
        if update.outcome == PUBLISHED:
            sent = self._outputs.publish(stamp, update)
            self._health.published_message(time.monotonic(), t, sent)

    # -- /diagnostics (diagnostics.enabled), odometry/reset ---------------------

    def _on_diagnostics(self):
        report = self._health.report(time.monotonic())
        self._outputs.diagnostics(messages.diagnostic_array(
            self.get_clock().now().to_msg(), f'{self.get_name()}: kinematics',
            self._config.frame_prefix.strip('/'), report))

    def _on_odometry_reset(self, request, response):
        """Serve odometry/reset (std_srvs/Trigger): back to the identity."""
        world_outputs = None if self._pipeline is None else self._pipeline.world
        odometry = None if world_outputs is None else world_outputs.odometry
        if odometry is None:
            response.success = False
            response.message = 'odometry.enabled is false: nothing to reset'
        else:
            odometry.reset()
            response.success = True
            response.message = ('odometry reset to the identity: the next joint state starts '
                                'the integration again')
            self.get_logger().info(response.message)
        return response


def options_parser():
    """Return the parser of kinematics_node's command line before ``--ros-args``: its help."""
    return OptionsParser(
        prog='kinematics_node', allow_abbrev=False,
        usage='kinematics_node [-h] --ros-args --params-file PARAMS.yaml [-p NAME:=VALUE ...]',
        description='Publish the body velocity of every link frame of a planar chain and of its '
        'body frame (link_twists/<frame>, body_frame/twist) from joint_states, and, for a '
        'mobile chain, body_twist or (twist.source: connection) its physics model.',
        epilog='Its parameters are ROS parameters: a params file needs at least '
        'chain.link_names, chain.link_lengths and chain.joint_names (e.g. '
        'config/three_link_swimmer.yaml); every parameter: docs/parameters.md.')


def main(args=None):
    """Run kinematics_node until Ctrl-C or shutdown; exit 1 on a start-up error."""
    argv = sys.argv if args is None else args
    try:
        node_options(options_parser(), argv)   # --help prints the help and exits
    except OptionError as error:
        print(f'[FATAL] [{NODE_NAME}]: {error}', file=sys.stderr)
        return 1
    return run(KinematicsNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())

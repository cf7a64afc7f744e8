"""
The ROS 2 node: joint states and body twist in, a TwistStamped per link frame out.

Wiring only: parameters -> :func:`~planar_kinematics.pipeline.config.parameters.build_config`,
messages -> :class:`~planar_kinematics.pipeline.runtime.update.Pipeline` (the per-message
computation the offline tools share), its updates -> the publishers of
:data:`~planar_kinematics.ros.outputs.OUTPUTS` (one table of every output: topic,
type, QoS, when enabled, what fills it).  The process runtime (spin, signals,
start-up errors) is :mod:`planar_kinematics.ros.runtime`.
"""

import functools
import math
import sys
import time

from geometry_msgs.msg import TwistStamped, TwistWithCovarianceStamped
from planar_kinematics.pipeline import wire
from planar_kinematics.pipeline.config.params_file import unknown_parameters
from planar_kinematics.pipeline.config.schema import NODE_NAME, PARAMETERS
from planar_kinematics.pipeline.runtime.health import (Health, LISTEN, NO_CHAIN_YET, StallWatch,
                                                       SUBSCRIBE_AGAIN)
from planar_kinematics.pipeline.runtime.inputs import (lossless_inputs, subscribed_inputs,
                                                       TIME_JUMP_TOLERANCE)
from planar_kinematics.pipeline.runtime.manager import (chain_text, ConfigManager, INFO, UNSET,
                                                        wants_description, WARNING)
from planar_kinematics.pipeline.runtime.update import Pipeline, PUBLISHED
from planar_kinematics.ros import messages, outputs
from planar_kinematics.ros.events import EVENTS, not_published, throttle_kind
from planar_kinematics.ros.qos import incompatible_qos_text, input_qos
from planar_kinematics.ros.runtime import node_options, OptionsParser, parameter_overrides, run
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.clock import Clock, ClockChange, ClockType, JumpThreshold
from rclpy.duration import Duration
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import (qos_profile_sensor_data, QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile,
                       QoSReliabilityPolicy)
from rclpy.qos_overriding_options import QoSOverridingOptions
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from std_srvs.srv import Trigger

# As robot_state_publisher publishes robot_description: latched for late joiners.
DESCRIPTION_QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=1,
                             reliability=QoSReliabilityPolicy.RELIABLE,
                             durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)
DIAGNOSTICS_PERIOD = 1.0  # s between two /diagnostics, on the steady clock
WARN_PERIOD = 2.0  # seconds between two warnings of one kind
TABLE_POLL_PERIOD = 0.05  # s between two looks at a min_perturbation table being computed
SILENCE_CHECK_PERIOD = 0.1  # s between two looks for a stalled reliable input (health.py)


def _fields_of(msg):
    """Return the :data:`~planar_kinematics.pipeline.wire.JointStateFields` of a JointState."""
    return wire.JointStateFields(msg.header.stamp.sec, msg.header.stamp.nanosec, msg.name,
                                 msg.position, msg.velocity)


def _twist_fields_of(msg):
    """Return the :data:`~planar_kinematics.pipeline.wire.TwistFields` of a body twist."""
    twist, covariance = msg.twist, None
    if isinstance(msg, TwistWithCovarianceStamped):
        twist, covariance = twist.twist, list(twist.covariance)
    linear, angular = twist.linear, twist.angular
    return wire.TwistFields(msg.header.stamp.sec, msg.header.stamp.nanosec,
                            (linear.x, linear.y, linear.z, angular.x, angular.y, angular.z),
                            covariance)


class KinematicsNode(Node):
    """Publishes the body velocity of every link frame and of the body frame beta."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        self._declare_parameters()
        self._last_warning = {}
        self._warned_components = False
        self._config = None
        self._pipeline = None
        self._output_publishers = {}   # topic -> (outputs.Output, publisher)
        self._per_update = []
        self._diagnostics_timer = None
        self._twist_subscription = None
        self._warned_tf = False
        self._health = Health(time.monotonic())
        self._stall_watches = {}   # reliable input -> its StallWatch (health.py)
        self._listeners = {}       # reliable input -> its best-effort listener while silent
        self._description_subscription = None
        self._table_timer = None
        # Every configuration decision (parameters, robot_description, tables): manager.py.
        self._manager = ConfigManager(log=self.get_logger().warning)
        values = self._parameter_values()
        # Chosen once: rclpy keeps a subscription's QoS override parameters from its first
        # creation, so a later parameter change cannot change them.
        self._lossless = lossless_inputs(values['odometry.enabled'] is True,
                                         values['twist.source'])
        self._input_qos = {topic: input_qos(topic in self._lossless)
                           for topic in ('joint_states', 'body_twist')}
        self._subscribe_description(values)
        self._carry(self._manager.start(values, self._log))
        self.add_on_set_parameters_callback(self._on_set_parameters)
        # Serialized: the fields the pipeline needs are read from the bytes (pipeline/wire.py).
        self._joint_state_reader = wire.JointStateReader()
        self._joint_subscription = self._subscribe_input(JointState, 'joint_states',
                                                         self._on_joint_state, raw=True)
        if self._lossless:
            self.create_timer(SILENCE_CHECK_PERIOD, self._on_silence_check,
                              clock=Clock(clock_type=ClockType.STEADY_TIME))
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
        self._warn_unknown_parameters()

    # -- configuration ---------------------------------------------------

    def _declare_parameters(self):
        """
        Declare PARAMETERS, each holding a value of its own type from the start.

        Dynamic typing lets a value of a wrong type through to build_config, which
        names the parameter; but a number where a double is expected is stored as
        a double (1 -> 1.0, [1, 2] -> [1.0, 2.0], by a pre-set callback, so also
        when set later), and a required or derived default is an empty value of
        its type ([] for chain.link_masses: the lengths), never NOT_SET (``[]`` in a
        params file, which rcl gives as NOT_SET, is an empty list of the parameter's
        type).
        """
        # Each takes its override (params files, -p, parameter_overrides) or its default;
        # set again below, through the pre-set callback that types them.
        declared = [self.declare_parameter(name, _default(name).value, ParameterDescriptor(
            description=spec.text, additional_constraints=spec.constraints,
            dynamic_typing=True)) for name, spec in PARAMETERS.items()]
        self.add_pre_set_parameters_callback(_typed)
        self.set_parameters([_empty(p) if p.type_ == Parameter.Type.NOT_SET else p
                             for p in declared])

    def _warn_unknown_parameters(self):
        """Warn once for every override of this node that names no declared parameter."""
        declared = self.list_parameters([], 0).names
        for text in unknown_parameters(parameter_overrides(self), declared):
            self.get_logger().warning(text)

    def _parameter_values(self, changes=()):
        values = {name: self.get_parameter(name).value for name in PARAMETERS}
        values.update((p.name, p.value) for p in changes)
        return values

    def _on_set_parameters(self, changes):
        decision = self._manager.parameters(
            {p.name: UNSET if p.type_ == Parameter.Type.NOT_SET else p.value for p in changes},
            self._parameter_values(changes))
        if decision.accepted and any(p.name in PARAMETERS for p in changes):
            self._subscribe_description(self._parameter_values(changes))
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
            self._warn_unknown_parameters()
        if decision.revert:
            self.set_parameters([Parameter(name, value=value)
                                 for name, value in decision.revert.items()])
        if self._manager.computing and self._table_timer is None:
            self._table_timer = self.create_timer(
                TABLE_POLL_PERIOD, self._on_table_poll,
                clock=Clock(clock_type=ClockType.STEADY_TIME))

    def _log(self, level, text):
        # One call per level: rclpy's logger refuses a second severity from one line.
        if level == INFO:
            self.get_logger().info(text)
        elif level == WARNING:
            self.get_logger().warning(text)
        else:
            self.get_logger().error(text)

    def _on_table_poll(self):
        """Look at the table being computed (in the executor's thread, as every callback)."""
        decision = self._manager.table_poll(self._parameter_values())
        if not self._manager.computing:
            self.destroy_timer(self._table_timer)
            self._table_timer = None
        if decision is not None:
            self._carry(decision)

    def _apply(self, config):
        """Switch to a validated config: topics, twist subscription, input state."""
        self._apply_outputs(config)
        twist_type = TwistWithCovarianceStamped if config.twist.covariance else TwistStamped
        # twist.source connection: xi comes from the shape, no body_twist subscription.
        wants_twist = 'body_twist' in subscribed_inputs(config)
        if self._twist_subscription is not None and (
                not wants_twist or self._twist_subscription.msg_type is not twist_type):
            self.destroy_subscription(self._twist_subscription)
            self._twist_subscription = None
        if wants_twist and self._twist_subscription is None:
            # The type goes with the subscription: bytes it queued before a change that
            # replaced it are still read as what they are.
            self._twist_subscription = self._subscribe_input(
                twist_type, 'body_twist', functools.partial(self._on_body_twist, twist_type),
                raw=True)
        if lossless_inputs(config.odometry.enabled, config.twist.source) != self._lossless:
            self._warn('qos', 'odometry.enabled or twist.source changed which inputs must not '
                              'be lost, but the input QoS chosen at start-up stays until the '
                              f'node restarts (lossless: {sorted(self._lossless) or "none"})')
        self._health.configure('body_twist' in subscribed_inputs(config),
                               config.joint_states.timeout, config.twist.timeout)
        self._pipeline = Pipeline(config, previous=self._pipeline)
        self._config = config

    def _apply_outputs(self, config):
        """Create the publishers of the outputs a config enables, destroy the others."""
        wanted = outputs.enabled(config)
        topics = {topic: output for topic, output, _, _ in wanted}
        for topic in list(self._output_publishers):
            if topics.get(topic) is not self._output_publishers[topic][0]:
                self.destroy_publisher(self._output_publishers.pop(topic)[1])
        for topic, output in topics.items():
            if topic not in self._output_publishers:
                self._output_publishers[topic] = (output, self.create_publisher(
                    output.msg_type, topic, output.qos))
        # (publisher, message, slot, output) per topic published on each update.
        self._per_update = [(self._output_publishers[topic][1], message, slot, output)
                            for topic, output, message, slot in wanted
                            if output.fill is not None]
        if config.tf.enabled and messages.TFMessage is None and not self._warned_tf:
            self._warned_tf = True   # once: later parameter changes do not repeat it
            self.get_logger().warning(
                'tf.enabled = true but tf2_msgs is not installed: not broadcasting /tf '
                '(a ROS install has it; without one, make venv builds it from interfaces/)')
        diagnostics = self._output_publishers.get('/diagnostics')
        if diagnostics is None and self._diagnostics_timer is not None:
            self.destroy_timer(self._diagnostics_timer)
            self._diagnostics_timer = None
        elif diagnostics is not None and self._diagnostics_timer is None:
            # Steady: the report goes on when a simulated /clock stops, as it should then.
            self._diagnostics_timer = self.create_timer(
                DIAGNOSTICS_PERIOD, self._on_diagnostics,
                clock=Clock(clock_type=ClockType.STEADY_TIME))

    def _subscribe_input(self, msg_type, topic, callback, raw=False):
        """Subscribe an input with its QoS (ros/qos.py), overridable, warning on a mismatch."""
        def incompatible(_):
            self._warn(f'qos/{topic}', incompatible_qos_text(topic, subscription.qos_profile))
        subscription = self.create_subscription(
            msg_type, topic, callback, self._input_qos[topic],
            qos_overriding_options=QoSOverridingOptions.with_default_policies(),
            event_callbacks=SubscriptionEventCallbacks(incompatible_qos=incompatible), raw=raw)
        if topic in self._lossless:
            if topic in self._listeners:   # the previous subscription's
                self.destroy_subscription(self._listeners.pop(topic))
            self._stall_watches[topic] = StallWatch(
                time.monotonic(), self._health.joint_timeout if topic == 'joint_states'
                else self._health.twist_timeout)
        return subscription

    def _on_silence_check(self):
        """Listen to a silent reliable input; subscribe it again if stalled (health.py)."""
        now = time.monotonic()
        for topic, subscription, last in (
                ('joint_states', self._joint_subscription, self._health.last_joint_state),
                ('body_twist', self._twist_subscription,
                 self._health.last_body_twist_arrival)):
            watch = self._stall_watches.get(topic)
            if subscription is None and topic in self._listeners:   # body_twist not wanted
                self.destroy_subscription(self._listeners.pop(topic))
            if subscription is None or watch is None:
                continue
            listener = self._listeners.get(topic)
            action = watch.check(now, last, subscription.get_publisher_count(),
                                 0 if listener is None else listener.get_publisher_count(),
                                 self._health.joint_timeout if topic == 'joint_states'
                                 else self._health.twist_timeout)
            if action == LISTEN:
                self._listeners[topic] = self.create_subscription(
                    subscription.msg_type, topic, lambda _, watch=watch: watch.listened(
                        time.monotonic()), qos_profile_sensor_data, raw=True)
            elif action is not None:
                self.destroy_subscription(self._listeners.pop(topic))
            if action == SUBSCRIBE_AGAIN:
                self._subscribe_again(topic, subscription, last)

    def _subscribe_again(self, topic, subscription, last):
        """Replace a stalled reliable input's subscription by a new one, with a warning."""
        publishers = subscription.get_publisher_count()
        self.destroy_subscription(subscription)
        msg_type = subscription.msg_type
        if topic == 'joint_states':
            self._joint_subscription = self._subscribe_input(
                msg_type, topic, self._on_joint_state, raw=True)
        else:
            self._twist_subscription = self._subscribe_input(
                msg_type, topic, functools.partial(self._on_body_twist, msg_type), raw=True)
        self._health.resubscribed[topic] += 1
        silent = 'ever' if last is None else f'for {time.monotonic() - last:.1f} s'
        self._warn(f'stalled/{topic}', (
            f'{topic}: heard on the topic but nothing reached the reliable subscription '
            f'{silent} from its {publishers} publisher(s): subscribed again (a reliable stream '
            'stalls behind a message DDS cannot deliver, e.g. one of 0 bytes)'))

    # -- the chain from the URDF (chain.description urdf) -----------------

    def _subscribe_description(self, values):
        """Subscribe to robot_description with chain.description urdf, else unsubscribe."""
        wanted = wants_description(values)
        if wanted and self._description_subscription is None:
            self._description_subscription = self.create_subscription(
                String, 'robot_description', self._on_robot_description, DESCRIPTION_QOS,
                raw=True)
        elif not wanted and self._description_subscription is not None:
            self.destroy_subscription(self._description_subscription)
            self._description_subscription = None

    def _on_robot_description(self, data):
        """Apply a new URDF from the topic like a validated parameter change."""
        self._health.description('received')
        msg = self._deserialize(data, String, 'robot_description',
                                lambda now, kind, reason: self._health.description('refused'))
        if msg is None:
            return
        self._carry(self._manager.description(msg.data, self._parameter_values()))

    # -- messages --------------------------------------------------------

    def _warn(self, kind, text):
        if self._may_warn(kind):
            self.get_logger().warning(text)

    def _may_warn(self, kind):
        """Return True (and count it) when a warning of this kind is not throttled now."""
        now = time.monotonic()
        if now - self._last_warning.get(kind, -math.inf) >= WARN_PERIOD:
            self._last_warning[kind] = now
            return True
        return False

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
        if jump.clock_change in (ClockChange.ROS_TIME_ACTIVATED,
                                 ClockChange.ROS_TIME_DEACTIVATED):
            self.get_logger().warning(f'clock changed ({jump.clock_change.name}): inputs and '
                                      'odometry reset')
        else:
            self.get_logger().warning(f'time jumped back by {-jump.delta.nanoseconds * 1e-9:.3f}'
                                      ' s (clock): inputs and odometry reset')

    def _on_body_twist(self, msg_type, data):
        self._health.body_twists_received += 1
        msg = wire.read_twist(data, msg_type is TwistWithCovarianceStamped)
        if msg is None:   # not the layout wire.py reads (another encapsulation): rclpy's way
            msg = self._deserialize(data, msg_type, 'body_twist', self._health.body_twist)
            if msg is None:
                return
            msg = _twist_fields_of(msg)
        v_x, v_y, linear_z, angular_x, angular_y, omega = msg.twist
        rejected = self._pipeline.body_twist(self._time_of(msg.sec, msg.nanosec)[0],
                                             (v_x, v_y, omega), msg.covariance)
        self._health.body_twist(time.monotonic(), None if rejected is None
                                else f'body_twist/{rejected.kind}')
        if rejected is not None:
            self._warn('body_twist', f'body_twist dropped: {rejected.reason}')
        elif not self._warned_components and (linear_z or angular_x or angular_y):
            self._warned_components = True
            self.get_logger().warning(
                'body_twist has non-zero linear.z, angular.x or angular.y: a planar chain '
                'uses only linear.x, linear.y and angular.z; the others are ignored')

    def _deserialize(self, data, msg_type, topic, count):
        """
        Return the message of serialized bytes, or None (warned, counted) if they are none.

        :param count: the Health method counting a message of the topic, with a drop kind
        """
        try:
            return deserialize_message(data, msg_type)
        except Exception as error:   # rclpy raises RMWError (Fast CDR's), others other kinds
            text = (f'a message of {len(data)} bytes is not a '
                    f'{msg_type.__module__.split(".")[0]}/{msg_type.__name__} '
                    f'({str(error).splitlines()[0]})')
            count(time.monotonic(), f'{topic}/undecodable', reason=text)
            self._warn(f'{topic}/undecodable', f'{topic}: {text}; dropped')
            return None

    def _on_joint_state(self, data):
        self._health.joint_states_received += 1   # each path below counts its outcome
        if self._pipeline is None:
            self._health.joint_state(time.monotonic(), NO_CHAIN_YET)
            self._warn('robot_description', 'joint_states ignored: waiting for '
                                            'robot_description (chain.description urdf)')
            return
        msg = self._joint_state_reader.read(data)
        if msg is None:   # not the layout wire.py reads (another encapsulation): rclpy's way
            msg = self._deserialize(data, JointState, 'joint_states', self._health.joint_state)
            if msg is None:
                return
            msg = _fields_of(msg)
        t, stamp = self._time_of(msg.sec, msg.nanosec)
        start = time.perf_counter()
        update = self._pipeline.joint_state(t, msg.name, msg.position, msg.velocity)
        self._health.joint_state(time.monotonic(), not_published(update),
                                 time.perf_counter() - start, update.reason)
        for event in update.events:
            self._on_event(event)
        if update.outcome != PUBLISHED:
            return
        filled = [(publisher, output, output.fill(message, stamp, update, slot))
                  for publisher, message, slot, output in self._per_update]
        # Published back to back: the middleware's threads wake for the burst, not each one.
        sent = 0
        for publisher, output, message in filled:
            if message is not None:
                publisher.publish(message)
                sent += 1
                if output.published is not None:
                    output.published(message)
        self._health.published_message(time.monotonic(), t, sent)

    def _on_event(self, event):
        """Count an update's event and log its line, throttled (ros/events.py)."""
        rule = EVENTS.get(event.kind)
        if rule is None:
            return
        if rule.count is not None:
            rule.count(self._health, event)
        if not self._may_warn(throttle_kind(rule, event)):   # throttled: not even formatted
            return
        if rule.info is not None and rule.info(event):
            self.get_logger().info(rule.text(event))
        else:
            self.get_logger().warning(rule.text(event))

    # -- /diagnostics (diagnostics.enabled) ----------------------------------

    def _on_diagnostics(self):
        report = self._health.report(time.monotonic())
        self._output_publishers['/diagnostics'][1].publish(messages.diagnostic_array(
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


_ROS_TYPES = {'bool': Parameter.Type.BOOL, 'double': Parameter.Type.DOUBLE,
              'integer': Parameter.Type.INTEGER, 'string': Parameter.Type.STRING,
              'double[]': Parameter.Type.DOUBLE_ARRAY, 'string[]': Parameter.Type.STRING_ARRAY}
_ARRAYS = {Parameter.Type.BYTE_ARRAY, Parameter.Type.BOOL_ARRAY, Parameter.Type.INTEGER_ARRAY,
           Parameter.Type.DOUBLE_ARRAY, Parameter.Type.STRING_ARRAY}


def _default(name):
    """Return a parameter's default as a typed Parameter (None: an empty list)."""
    spec = PARAMETERS[name]
    return Parameter(name, _ROS_TYPES[spec.kind], [] if spec.default is None else spec.default)


def _empty(parameter):
    """Return an empty list of a parameter's type (rcl's NOT_SET of ``[]`` in a params file)."""
    kind = PARAMETERS[parameter.name].kind
    return Parameter(parameter.name, _ROS_TYPES[kind] if kind.endswith('[]')
                     else Parameter.Type.STRING_ARRAY, [])   # not a list: build_config names it


def _typed(parameters):
    """
    Pre-set callback: numbers where doubles are expected become doubles.

    An integer (list) for a double (list) parameter, and an empty list of any
    type (or none: rcl gives ``[]`` in a params file as NOT_SET) for a list
    parameter, are stored with the parameter's own type.  Anything else is left
    for build_config to accept or name.
    """
    out = []
    for p in parameters:
        kind = PARAMETERS[p.name].kind if p.name in PARAMETERS else None
        if kind == 'double' and p.type_ == Parameter.Type.INTEGER:
            p = Parameter(p.name, Parameter.Type.DOUBLE, float(p.value))
        elif kind == 'double[]' and p.type_ == Parameter.Type.INTEGER_ARRAY:
            p = Parameter(p.name, Parameter.Type.DOUBLE_ARRAY, [float(v) for v in p.value])
        elif kind is not None and kind.endswith('[]') and p.type_ in _ARRAYS and not len(
                p.value):
            p = Parameter(p.name, _ROS_TYPES[kind], [])
        out.append(p)
    return out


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
    except ValueError as error:
        print(f'[FATAL] [{NODE_NAME}]: {error}', file=sys.stderr)
        return 1
    return run(KinematicsNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())

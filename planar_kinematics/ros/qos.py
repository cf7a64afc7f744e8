"""
The QoS of the node's inputs: lossless where a lost message corrupts the state.

Which inputs those are is the pipeline's rule
(:func:`~planar_kinematics.pipeline.runtime.inputs.lossless_inputs`): with odometry on,
joint_states and body_twist; with ``twist.source: connection``, joint_states.
They are subscribed reliable with a deep queue (:data:`LOSSLESS_DEPTH`), so that
a busy CPU delays them instead of dropping them (benchmarks/node_cost.py
``--load`` measures it); the others keep the sensor-data profile (best effort,
depth 5: only the latest counts).  ``qos_overrides./<topic>.subscription.*``
still overrides either (:func:`check_overrides` refuses a value rclpy cannot take,
before a subscription is made).  A reliable subscription does not match a best-effort
publisher: :func:`incompatible_qos_text` says so, and what to change.
"""

import copy

from planar_kinematics.pipeline.errors import ConfigError
from rclpy.parameter import Parameter
from rclpy.qos import (HistoryPolicy, qos_profile_sensor_data, QoSDurabilityPolicy,
                       QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy, ReliabilityPolicy)

LOSSLESS_DEPTH = 1000   # messages: 1 s of joint_states at 1 kHz, 20 s at the demo's 50 Hz
LOSSLESS_INPUT_QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=LOSSLESS_DEPTH,
                                reliability=QoSReliabilityPolicy.RELIABLE,
                                durability=QoSDurabilityPolicy.VOLATILE)


# The policies the inputs' overrides may set (QoSOverridingOptions.with_default_policies):
# each a string naming one of its policy's values, or a depth.
OVERRIDE_POLICIES = {'history': HistoryPolicy, 'reliability': ReliabilityPolicy}
MAX_DEPTH = 2 ** 31 - 1   # what rclpy's QoS profile passes on to rcl


def check_overrides(overrides):
    """
    Refuse a ``qos_overrides.<topic>.subscription.*`` value rclpy would fail on, in one line.

    rclpy reads the overrides only when it makes a subscription, and then fails
    with a traceback (a RuntimeError for an unknown policy name, an RCLError for
    a negative depth, a type error); at run time that subscription may be made
    in a parameter callback.  So they are checked once, at start-up.

    :param overrides: parameter name -> rclpy Parameter, as given to the node
    :raises ConfigError: naming the parameter, its value and what it may be
    """
    for name, parameter in overrides.items():
        words = name.split('.')
        if words[0] != 'qos_overrides' or words[-2:-1] != ['subscription']:
            continue
        policy, value = words[-1], parameter.value
        if policy == 'depth':
            if parameter.type_ != Parameter.Type.INTEGER or not 0 <= value <= MAX_DEPTH:
                raise ConfigError(f'{name} = {value!r}: must be a whole number of messages, '
                                  f'0 to {MAX_DEPTH}')
        elif policy in OVERRIDE_POLICIES:
            names = [m.lower() for m in OVERRIDE_POLICIES[policy].__members__ if m != 'UNKNOWN']
            if parameter.type_ != Parameter.Type.STRING or value.lower() not in names:
                raise ConfigError(f'{name} = {value!r}: must be one of {", ".join(names)}')


def input_qos(lossless):
    """
    Return the subscription QoS of an input: reliable and deep when ``lossless``.

    A copy of its own: rclpy writes a subscription's QoS overrides into the profile
    it is given, which would change rclpy's qos_profile_sensor_data for every later
    subscription in the process.
    """
    return copy.copy(LOSSLESS_INPUT_QOS if lossless else qos_profile_sensor_data)


def incompatible_qos_text(topic, profile):
    """Return the warning for a publisher on ``topic`` whose QoS cannot match ``profile``."""
    if profile.reliability == QoSReliabilityPolicy.RELIABLE:
        return (f'{topic}: a publisher with an incompatible QoS (best effort?) cannot connect: '
                'this input is subscribed reliable, since with odometry.enabled or '
                'twist.source connection a lost message corrupts the state; publish it '
                f'reliable, or set qos_overrides./{topic}.subscription.reliability: '
                'best_effort (messages may then be lost under load)')
    return (f'{topic}: a publisher with an incompatible QoS cannot connect (subscribed '
            f'{profile.reliability.name.lower()}, {profile.durability.name.lower()})')

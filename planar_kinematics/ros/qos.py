"""
The QoS of the node's inputs: lossless where a lost message corrupts the state.

Which inputs those are is the pipeline's rule
(:func:`~planar_kinematics.pipeline.runtime.inputs.lossless_inputs`): with odometry on,
joint_states and body_twist; with ``twist.source: connection``, joint_states.
They are subscribed reliable with a deep queue (:data:`LOSSLESS_DEPTH`), so that
a busy CPU delays them instead of dropping them (benchmarks/node_cost.py
``--load`` measures it); the others keep the sensor-data profile (best effort,
depth 5: only the latest counts).  ``qos_overrides./<topic>.subscription.*``
still overrides either.  A reliable subscription does not match a best-effort
publisher: :func:`incompatible_qos_text` says so, and what to change.
"""

from rclpy.qos import (qos_profile_sensor_data, QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile,
                       QoSReliabilityPolicy)

LOSSLESS_DEPTH = 1000   # messages: 1 s of joint_states at 1 kHz, 20 s at the demo's 50 Hz
LOSSLESS_INPUT_QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=LOSSLESS_DEPTH,
                                reliability=QoSReliabilityPolicy.RELIABLE,
                                durability=QoSDurabilityPolicy.VOLATILE)


def input_qos(lossless):
    """Return the subscription QoS of an input: reliable and deep when ``lossless``."""
    return LOSSLESS_INPUT_QOS if lossless else qos_profile_sensor_data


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

"""
The node's output publishers: the topics of :data:`~planar_kinematics.ros.outputs.OUTPUTS`.

:class:`Publishers` keeps one publisher per topic a configuration enables
(created and destroyed as configurations change), publishes each update's
messages back to back, and keeps the /diagnostics timer while that topic is
enabled.
"""

from planar_kinematics.ros import messages, outputs
from rclpy.clock import Clock, ClockType


class Publishers:
    """The publishers of the outputs a configuration enables, and the /diagnostics timer."""

    def __init__(self, node, on_diagnostics):
        self._node = node
        self._on_diagnostics = on_diagnostics
        self.by_topic = {}    # topic -> (outputs.Output, publisher)
        self._per_update = []
        self._diagnostics_timer = None
        self._diagnostics_period = None
        self._warned_tf = False

    def apply(self, config):
        """Create the publishers of the outputs a config enables, destroy the others."""
        node = self._node
        wanted = outputs.enabled(config)
        topics = {topic: output for topic, output, _, _ in wanted}
        for topic in list(self.by_topic):
            if topics.get(topic) is not self.by_topic[topic][0]:
                node.destroy_publisher(self.by_topic.pop(topic)[1])
        for topic, output in topics.items():
            if topic not in self.by_topic:
                self.by_topic[topic] = (output, node.create_publisher(
                    output.msg_type, topic, output.qos))
        # (publisher, message, slot, output) per topic published on each update.
        self._per_update = [(self.by_topic[topic][1], message, slot, output)
                            for topic, output, message, slot in wanted
                            if output.fill is not None]
        if config.tf.enabled and messages.TFMessage is None and not self._warned_tf:
            self._warned_tf = True   # once: later parameter changes do not repeat it
            node.get_logger().warning(
                'tf.enabled = true but tf2_msgs is not installed: not broadcasting /tf '
                '(a ROS install has it; without one, make venv builds it from interfaces/)')
        self._apply_diagnostics(config.diagnostics.period)

    def _apply_diagnostics(self, period):
        diagnostics = self.by_topic.get('/diagnostics')
        if self._diagnostics_timer is not None and (
                diagnostics is None or period != self._diagnostics_period):
            self._node.destroy_timer(self._diagnostics_timer)
            self._diagnostics_timer = None
        if diagnostics is not None and self._diagnostics_timer is None:
            # Steady: the report goes on when a simulated /clock stops, as it should then.
            self._diagnostics_timer = self._node.create_timer(
                period, self._on_diagnostics, clock=Clock(clock_type=ClockType.STEADY_TIME))
            self._diagnostics_period = period

    def publish(self, stamp, update):
        """Publish a published update on every enabled topic; return how many messages went."""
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
        return sent

    def diagnostics(self, message):
        """Publish a /diagnostics message."""
        self.by_topic['/diagnostics'][1].publish(message)

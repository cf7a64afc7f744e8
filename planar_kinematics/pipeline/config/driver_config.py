"""
The gait driver's parameters read into its gait and :class:`DriverOptions`.

Pure Python (no rclpy), as :mod:`planar_kinematics.pipeline.config.parameters` is for the
kinematics node: each value is read by its declaration in
:data:`~planar_kinematics.pipeline.config.schema.GAIT_DRIVER_PARAMETERS`, then the
cross-checks.  Every check raises a
:class:`~planar_kinematics.pipeline.errors.ConfigError` whose message starts with
the parameter's name.
"""

from dataclasses import dataclass

from planar_kinematics.locomotion.gait import check_joint_names, serpenoid
from planar_kinematics.pipeline.config.schema import GAIT_DRIVER_PARAMETERS, read_all, TOPIC
from planar_kinematics.pipeline.errors import ConfigError


@dataclass(frozen=True)
class DriverOptions:
    """How the driver plays a gait: its rate, when it ends and starts, the body twist."""

    rate: float                  # Hz at which joint_states is published
    end_time: object             # seconds after the start, or None: run until stopped
    body_twist: tuple            # (v_x, v_y, omega) published on body_twist
    publish_twist: bool          # whether body_twist is published at all
    wait_for_subscribers: int    # joint_states subscribers to wait for before starting

    def describe(self, frequency):
        """Return the options' part of the driver's one-line summary, for a gait at frequency."""
        end = 'until stopped' if self.end_time is None else (
            f'for {self.end_time:g} s ({self.end_time * frequency:g} cycles)')
        twist = f', body_twist {self.body_twist}' if self.publish_twist else ''
        return f'at {self.rate:g} Hz {end}{twist}'


def gait_from_values(values, loop=None):
    """
    Return the gait the driver's parameter values name: their serpenoid, or ``loop``.

    :param values: parameter name -> value; missing names take their defaults
    :param loop: a :class:`~planar_kinematics.locomotion.gait.FourierGait` to play (the
        driver's gait file) at its own period; then amplitude, frequency, phase and
        offset are not used
    :return: :class:`~planar_kinematics.locomotion.gait.Serpenoid`, or ``loop`` once its
        joints are checked
    :raises ConfigError: whose message names the parameter and the problem
    """
    read = read_all(GAIT_DRIVER_PARAMETERS, values)
    joint_names = read['joint_names'] or read['chain.joint_names']
    if joint_names is None:
        raise ConfigError('joint_names is empty and there is no chain.joint_names: pass the '
                          "chain's params file (--ros-args --params-file "
                          "config/three_link_swimmer.yaml) or -p joint_names:=\"['a', 'b']\"")
    if loop is not None:
        check_joint_names(loop, joint_names, 'the driven joints (joint_names or '
                          'chain.joint_names)')
        return loop
    offset = read['offset']
    return serpenoid(joint_names, read['amplitude'], read['frequency'], read['phase'],
                     offset if isinstance(offset, tuple) else (offset,))


def driver_options(values, gait):
    """
    Validate the driver's own parameter values against the gait it plays.

    :param values: parameter name -> value; missing names take their defaults
    :param gait: the :class:`~planar_kinematics.locomotion.gait.Gait` (its frequency
        turns ``cycles`` into an end time)
    :raises ConfigError: whose message names the parameter and the problem
    """
    read = read_all(GAIT_DRIVER_PARAMETERS, values)
    cycles, duration = read['cycles'], read['duration']
    if cycles > 0.0 and duration > 0.0:
        raise ConfigError(f'cycles = {cycles:g} and duration = {duration:g}: set one of them, '
                          'not both (0 means run until stopped)')
    end_time = (cycles / gait.frequency if cycles > 0.0
                else (duration if duration > 0.0 else None))
    return DriverOptions(rate=read['rate'], end_time=end_time, body_twist=read['body_twist'],
                         publish_twist=read['chain.base'] == 'mobile'
                         and read['twist.source'] == TOPIC,
                         wait_for_subscribers=read['wait_for_subscribers'])

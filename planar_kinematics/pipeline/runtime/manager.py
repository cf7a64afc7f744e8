"""
The node's configuration, decided without rclpy: what to serve and what to refuse.

:class:`ConfigManager` turns the node's events (its start, a parameter change,
a robot_description message, a min_perturbation table computed aside) into
:class:`Decision` values: accept or refuse with a reason, the config to switch
to, the lines to log, the parameters to put back.  The node passes rclpy's
events in and carries the decisions out (a SetParametersResult, the
robot_description subscription, a new Pipeline, log lines), nothing more.

A config that needs a table not in the cache is accepted at once (every check
ran before the table was asked for) and served once the table is computed in a
worker thread
(:func:`~planar_kinematics.pipeline.runtime.min_perturbation_tables.compute_aside`); the
current config serves meanwhile.  A later request replaces an earlier one; one
for the same table waits for the computation under way.  A table that turns
out unusable refuses its request then: a parameter change is put back, a
robot_description is refused in its own line.
"""

import array
from dataclasses import dataclass, field

from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.config.schema import PARAMETERS, TOPIC
from planar_kinematics.pipeline.errors import ConfigError
from planar_kinematics.pipeline.runtime import min_perturbation_tables

UNSET = object()   # a parameter change that unsets the parameter (rclpy's NOT_SET)
INFO, WARNING, ERROR = 'info', 'warning', 'error'   # the levels of Decision.logs


@dataclass
class Decision:
    """
    What the node does with one event: accept or refuse, switch, log, put back.

    ``accepted`` and ``reason`` answer a parameter change; ``config`` (with its
    parameter ``values``) is the configuration to switch to now, or None;
    ``logs`` the (level, text) lines to log, in order; ``revert`` the parameters
    (name -> value) to set back to the served configuration's; ``description``
    the robot_description's count for the diagnostics ('accepted', 'refused',
    'ignored') or None; ``first_chain`` whether ``config`` is the first chain
    served (the node's start-up line, its warnings on unknown parameters).
    """

    accepted: bool = True
    reason: str = ''
    config: object = None
    values: dict = None
    logs: list = field(default_factory=list)
    revert: dict = None
    description: str = None
    first_chain: bool = False


@dataclass
class _Pending:
    """A config waiting for its table: what to build then, and what to say either way."""

    key: object
    values: dict
    robot_description: object
    ready: object     # config -> list of (level, text)
    refused: object   # (ConfigError, current values) -> Decision


def chain_text(config):
    """Return the node's line about the chain it serves."""
    chain = config.chain
    return (f'{chain.base} chain of {chain.N} links {list(chain.link_names)}, body frame '
            f'{config.body_frame.frame.kind}, publishing {len(config.link_topics())} link twists'
            + (f', xi from the local connection ({config.physics.name} model)'
               if config.twist.source != TOPIC else ''))


def wants_description(values):
    """Whether these parameter values read the chain from the robot_description topic."""
    return values['chain.description'] == 'urdf'


def _plain(value):
    """Return a parameter value comparable with ==: lists and array.arrays as lists."""
    return list(value) if isinstance(value, (list, tuple, array.array)) else value


class ConfigManager:
    """The configuration being served, the robot_description, the table computed aside."""

    def __init__(self, log):
        """
        Serve nothing yet.

        :param log: called with a line when a table cannot be cached, from any thread
        """
        self._log = log
        self.config = None              # the config being served, or None
        self.values = None              # its parameter values
        self.robot_description = None   # the latest robot_description from the topic
        self._pending = None            # a _Pending config waiting for its table
        self._job = None                # (cache key, Future) of the table being computed

    @property
    def computing(self):
        """Whether a table is being computed (the node polls :meth:`table_poll` meanwhile)."""
        return self._job is not None

    def waits_for_description(self, values):
        """Whether these values need a robot_description that has not come yet."""
        return (wants_description(values) and not str(values['robot_description']).strip()
                and self.robot_description is None)

    @property
    def latest_description(self):
        """Return the newest robot_description: the one waiting for its table, else the served."""
        if self._pending is not None and self._pending.robot_description is not None:
            return self._pending.robot_description
        return self.robot_description

    def _build(self, values, robot_description, source=min_perturbation_tables.cached_only):
        return build_config(values, robot_description, tables=source, log=self._log)

    def _switch(self, config, values, decision):
        """Serve a validated config: any table still computing is for a superseded one."""
        previous = () if self.config is None else self.config.notices
        # Its notices first, once, when a config brings them.
        decision.logs[:0] = [(INFO, line) for line in config.notices if line not in previous]
        self._pending = None
        self.config, self.values = config, values
        decision.config, decision.values = config, values
        return decision

    def start(self, values, say):
        """
        Decide the start-up config, computing its table here: nothing to serve meanwhile.

        :param say: called with (level, text) of a line to log before the table is computed
        :raises ConfigError: the parameters' problem, for the node's fatal line
        """
        if self.waits_for_description(values):
            return Decision()
        try:
            config = self._build(values, None)
        except min_perturbation_tables.TableNeeded as needed:
            say(INFO, f'{needed}: computing it before the first update')
            config = build_config(values, None, log=self._log)
        return self._switch(config, values, Decision())

    def parameters(self, changes, values):
        """
        Decide a parameter change.

        :param changes: changed name -> new value (:data:`UNSET` when unset)
        :param values: every parameter's value with the changes
        """
        if not any(name in PARAMETERS for name in changes):
            return Decision()
        for name, value in changes.items():
            if name in PARAMETERS and value is UNSET:
                # rclpy would undeclare it; an empty list restores a derived default.
                return Decision(False, f'{name} cannot be unset; set it to [] or a value '
                                       'instead')
        if self.waits_for_description(values):
            return Decision()   # nothing to check the chain against yet: checked on arrival
        changed = [(INFO, 'parameters changed: ' + ', '.join(changes))]
        # A description still waiting for its table is the newest: a change builds on it.
        latest = self.latest_description
        try:
            config = self._build(values, latest)
        except ConfigError as error:
            return Decision(False, str(error))
        except min_perturbation_tables.TableNeeded as needed:
            return self._defer(needed, values, latest, lambda config: changed, self._revert)
        self.robot_description = latest
        decision = self._switch(config, values, Decision())
        decision.logs.extend(changed)
        return decision

    def _revert(self, error, current):
        """Put back the parameters of the config being served after a refused table."""
        decision = Decision(logs=[(ERROR, f'{error}: keeping the current configuration and '
                                          'its parameters')])
        if self.values is not None:
            decision.revert = {name: self.values[name] for name in PARAMETERS
                               if _plain(current[name]) != _plain(self.values[name])}
        return decision

    def description(self, text, values):
        """
        Decide a robot_description from the topic, like a validated parameter change.

        :param text: the URDF of the message
        :param values: the parameters' values now
        """
        if text == self.latest_description or not wants_description(values) or str(
                values['robot_description']).strip():
            self.robot_description = text   # unchanged, or the parameter is in use: kept
            return Decision(description='ignored')
        first = self.config is None
        keeping = 'keeping the previous chain' if not first else 'still waiting for a valid one'

        def refused(error, current=None):
            return Decision(logs=[(WARNING, f'robot_description refused, {keeping}: {error}')])

        def ready(config):
            self.robot_description = text
            return [(INFO, chain_text(config))] if first else [
                (INFO, f'robot_description changed: chain of {config.chain.N} links '
                       f'{list(config.chain.link_names)}')]

        try:
            config = self._build(values, text)
        except ConfigError as error:
            decision = refused(error)
            decision.description = 'refused'
            return decision
        except min_perturbation_tables.TableNeeded as needed:
            decision = self._defer(needed, values, text, ready, refused)
            decision.description = 'accepted'
            return decision
        decision = self._switch(config, values, Decision(description='accepted',
                                                         first_chain=first))
        decision.logs.extend(ready(config))
        return decision

    def _defer(self, needed, values, robot_description, ready, refused):
        """Start computing a table (unless it is under way); accept the request meanwhile."""
        self._pending = _Pending(needed.key, values, robot_description, ready, refused)
        if self._job is not None and self._job[0] == needed.key:
            return Decision()
        self._job = (needed.key, min_perturbation_tables.compute_aside(needed, self._log))
        return Decision(logs=[(INFO, f'{needed}: computing it; serving the current '
                                     'configuration until it is ready')])

    def table_poll(self, current):
        """
        Decide what a table computed aside gives, once it is done.

        :param current: the parameters' values now (to put back those of a refused change)
        :return: a :class:`Decision`, or None while the table is being computed
        """
        key, future = self._job
        if not future.done():
            return None
        self._job = None
        pending = self._pending
        if pending is None or pending.key != key:
            return Decision()   # superseded by a config that needed no table
        self._pending = None
        try:
            table = future.result()
            config = self._build(pending.values, pending.robot_description,
                                 lambda *arguments: table)
        except ConfigError as error:
            return pending.refused(error, current)
        if pending.robot_description is not None:
            self.robot_description = pending.robot_description   # the one now served
        decision = self._switch(config, pending.values, Decision(
            first_chain=pending.robot_description is not None and self.config is None))
        decision.logs.append((INFO, 'min_perturbation table ready: switched to the new '
                                    'configuration'))
        decision.logs.extend(pending.ready(config))
        return decision

"""
The pipeline's errors: a refused configuration or robot description, a rejected message.

:class:`ConfigError` and :class:`DescriptionError` are ``ValueError`` subclasses:
callers that catch ``ValueError`` still catch them.  Whatever a configuration is
refused for, :func:`~planar_kinematics.pipeline.config.parameters.build_config` raises a
:class:`ConfigError` (:func:`refused_as_config`).  :class:`Rejected` is the
per-message path's: raised only when a message is not published, and turned into
an :class:`~planar_kinematics.pipeline.runtime.update.Update` in one place,
:meth:`~planar_kinematics.pipeline.runtime.update.Pipeline.joint_state`.
"""

import functools

from planar_kinematics.errors import PlanarKinematicsError

DROPPED = 'dropped'   # the message itself was bad: its kind says what was wrong


class PipelineError(PlanarKinematicsError):
    """An error of the pipeline layer."""


class ConfigError(PipelineError, ValueError):
    """A parameter, a params file or a combination of parameters refused, in one line."""


class DescriptionError(ConfigError):
    """A robot_description (URDF) refused, naming the joint or link."""


class Rejected(PipelineError):
    """
    A message not published: its outcome and the one-line reason.

    :param outcome: e.g. :data:`DROPPED`, or one of
        :mod:`~planar_kinematics.pipeline.runtime.update`'s outcomes
    :param reason: the text the node logs
    :param kind: of a :data:`DROPPED` message, what was wrong (``'position'``,
        ``'stamp'``, ``'covariance'``, ...): the node counts and throttles by it
    """

    def __init__(self, outcome, reason, kind=None):
        """Keep the parts; the exception's text is the reason."""
        super().__init__(reason)
        self.outcome, self.reason, self.kind = outcome, reason, kind


def refused_as_config(function):
    """
    Wrap ``function`` so that every ``ValueError`` it lets out is a :class:`ConfigError`.

    The layers below refuse in their own terms (a chain's
    :class:`~planar_kinematics.core.errors.ChainError`, a physics model's
    :class:`~planar_kinematics.locomotion.errors.ModelError`); whoever asks for a
    configuration means "this configuration is refused", whatever refused it.  The
    text stays the same; the lower layer's error is the ``__cause__``.
    """
    @functools.wraps(function)
    def refusing(*args, **kwargs):
        try:
            return function(*args, **kwargs)
        except ConfigError:
            raise
        except ValueError as error:
            raise ConfigError(str(error)) from error
    return refusing

"""
The offline tools' errors: the base of the bag, fit, cluster and shell errors; a refused input.

:class:`~planar_kinematics.offline.bags.BagError`,
:class:`~planar_kinematics.offline.fit.FitError`,
:class:`~planar_kinematics.offline.corpus.ClusterError` and the shell's
:class:`~planar_kinematics.offline.cli.CommandError` and
:class:`~planar_kinematics.offline.cli.UsageError` stay in their modules and derive
from :class:`OfflineError`.  The shell (:func:`~planar_kinematics.offline.cli.shell`)
turns every :class:`~planar_kinematics.errors.PlanarKinematicsError` into one line and
exit status 1; any other exception is a bug, reported as one.
"""

from planar_kinematics.errors import PlanarKinematicsError


class OfflineError(PlanarKinematicsError):
    """An error of the offline tools' layer."""


class InputError(OfflineError, ValueError):
    """An input the tools cannot work with (a bag given twice, nothing to plot), in one line."""

"""
The inertials of a URDF's chain links, in each chain link's plane frame.

Pure Python and numpy (no rclpy), for :mod:`~planar_kinematics.pipeline.description.urdf`.
A chain link's plane frame is the lift of its proximal frame f_i (z along the
plane's axis n, :mod:`~planar_kinematics.pipeline.description.urdf_plane`), so izz is the
moment about n and (x, y) are in f_i.  A URDF link without ``<inertial>`` is
massless, as URDF, pinocchio and Gazebo take it.
"""

from dataclasses import dataclass
import math

import numpy as np

from planar_kinematics.pipeline.description.urdf_tree import compose, pose, show
from planar_kinematics.pipeline.errors import DescriptionError

TOLERANCE = 1e-6
# |ixz|, |iyz| of an inertia tensor (in its chain link's axes) above this fraction of its
# largest moment: its principal axes are turned out of the plane.  Loose enough for the
# small products CAD exporters print from round-off; a tilt by 0.1 rad of a body whose
# moments differ by half the largest gives products of about 0.05 of it.
PRODUCT_TOLERANCE = 1e-3


@dataclass(frozen=True)
class Inertial:
    """
    One URDF link's ``<inertial>`` in its chain link's plane frame.

    ``com`` is (x, y, z) in that frame; ``tensor`` the inertia about that centre
    of mass in its axes, kg m^2, a tuple of three rows; ``leaf``: the link hangs
    off the spine (a sensor), rather than being merged along it.
    """

    link: str
    mass: float
    com: tuple
    tensor: tuple
    leaf: bool


def inertial(link, frame, leaf):
    """Return the :class:`Inertial` of a link at frame (R, p) in its chain link, or None."""
    found = link.inertial
    if found is None or found.mass is None:
        return None
    R, p = compose(frame, pose(found, f'link {link.name!r}: inertial'))
    tensor = found.inertia
    values = [0.0] * 6 if tensor is None else [
        float(getattr(tensor, k) or 0.0) for k in ('ixx', 'ixy', 'ixz', 'iyy', 'iyz', 'izz')]
    ixx, ixy, ixz, iyy, iyz, izz = values
    local = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    if not all(math.isfinite(v) for v in values):
        rotated = np.full((3, 3), math.nan)
    else:
        rotated = R @ local @ R.T   # about the centre of mass, in the chain link's axes
    return Inertial(link=link.name, mass=float(found.mass), com=tuple(p),
                    tensor=tuple(tuple(row) for row in rotated), leaf=leaf)


def check(record):
    """Refuse a negative or non-finite mass or tensor, naming the URDF link."""
    if not math.isfinite(record.mass) or record.mass < 0.0:
        raise DescriptionError(f'link {record.link!r}: inertial mass = {record.mass} kg: must be '
                               '>= 0')
    if not all(math.isfinite(v) for row in record.tensor for v in row):
        raise DescriptionError(f'link {record.link!r}: <inertia> ixx .. izz must be finite')
    if record.tensor[2][2] < -TOLERANCE * max(abs(v) for row in record.tensor for v in row):
        raise DescriptionError(f'link {record.link!r}: inertial izz = {record.tensor[2][2]} '
                               "kg m^2 (in its chain link's axes): must be >= 0")


def total(records):
    """
    Return (mass, centre of mass (x, y), izz about it) of rigidly joined inertials.

    The parallel-axis theorem moves each izz from its own centre of mass to the
    common one: izz = sum(izz_k + m_k |c_k - c|^2) over the plane.  Massless
    records (or none) give mass 0 at the frame's origin.
    """
    mass = sum(r.mass for r in records)
    if mass <= 0.0:
        return 0.0, (0.0, 0.0), sum(r.tensor[2][2] for r in records)
    cx = sum(r.mass * r.com[0] for r in records) / mass
    cy = sum(r.mass * r.com[1] for r in records) / mass
    izz = sum(r.tensor[2][2] + r.mass * ((r.com[0] - cx) ** 2 + (r.com[1] - cy) ** 2)
              for r in records)
    return mass, (cx, cy), izz


def spine_inertials(names, inertials):
    """
    Return (masses, centres of mass, izz) of the chain links' spine links, or Nones.

    A chain link none of whose URDF links has an ``<inertial>`` is massless.
    None of them with one: Nones (the chain's default masses, proportional to
    length); all of them massless: refused, since no body frame can weigh them.
    """
    spine = [[r for r in records if not r.leaf] for records in inertials]
    if not any(spine):
        return None, None, None
    masses, coms, inertias = [], [], []
    for records in spine:
        for record in records:
            check(record)
        mass, com, izz = total(records)
        masses.append(mass)
        coms.append(com)
        inertias.append(izz)
    if sum(masses) <= 0.0:
        raise DescriptionError(f'links {list(names)}: every <inertial> mass is 0 kg: the chain '
                               'needs a positive total mass (give one in the URDF)')
    return tuple(masses), tuple(coms), tuple(inertias)


@dataclass(frozen=True)
class MomentumInertials:
    """
    Each chain link's rigid body under a momentum model, leaves included.

    ``link_masses`` kg; ``link_inertias`` izz about the centre of mass, kg m^2;
    ``link_coms`` (x, y) in f_i and ``com_offsets`` (x, y) relative to the
    medial point, in g_i (the notes' medial frame, where the models put M_i).
    """

    link_masses: tuple
    link_inertias: tuple
    link_coms: tuple
    com_offsets: tuple = None


def _check_tilt(record, name, model):
    T = record.tensor
    scale = max(abs(T[0][0]), abs(T[1][1]), abs(T[2][2]))
    if max(abs(T[0][2]), abs(T[1][2])) > PRODUCT_TOLERANCE * scale:
        raise DescriptionError(
            f'link {record.link!r}: <inertial> principal axes are turned out of the '
            f'plane (ixz = {show(T[0][2])}, iyz = {show(T[1][2])} kg m^2 in the axes '
            f'of link {name!r}): physics.model {model} needs z to be a principal axis')


def momentum_inertials(link_names, inertials, model):
    """
    Return the chain links' inertials for a momentum model, or refuse what it cannot use.

    Every URDF link fixed to a chain link moves with it, so leaves (sensors,
    batteries) add their mass and inertia here.  The planar models use izz
    about the plane's axis: an inertia tensor whose principal axes are turned
    out of the plane (ixz or iyz in the chain link's axes beyond
    :data:`PRODUCT_TOLERANCE` of its largest moment) is refused.  A chain link
    without mass (no ``<inertial>``) or izz is taken: the model refuses only a
    singular locked inertia (:class:`~planar_kinematics.locomotion.inertial.Inertia`).

    :param link_names: the chain links' names
    :param inertials: per chain link its :class:`Inertial` records
    :param model: the ``physics.model`` (for the messages)
    :return: :class:`MomentumInertials`
    :raises DescriptionError: one line naming the link and ``physics.model``
    """
    masses, inertias, coms = [], [], []
    for name, records in zip(link_names, inertials):
        for record in records:
            check(record)
            _check_tilt(record, name, model)
        mass, com, izz = total(records)
        if izz < 0.0:
            raise DescriptionError(f'link {name!r}: inertial izz about its centre of mass = '
                                   f'{show(izz)} kg m^2: physics.model {model} needs it >= 0')
        masses.append(mass)
        inertias.append(izz)
        coms.append(com)
    return MomentumInertials(link_masses=tuple(masses), link_inertias=tuple(inertias),
                             link_coms=tuple(coms))

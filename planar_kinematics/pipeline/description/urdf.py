"""
The planar serial chain of a URDF, in the terms of the ``chain.*`` parameters.

Pure Python, numpy and lxml (no rclpy): :func:`chain_description` reads a URDF
as published (str or bytes, any XML declaration) and returns a
:class:`UrdfChain`: the keyword arguments of
:meth:`~planar_kinematics.core.chain.Chain.from_description`, a sign per
joint, each chain link's inertial and the 3-D pose of each chain link's URDF
frame on the plane.  The pieces: :mod:`~.urdf_tree` (parsing, the tree, origin
poses), :mod:`~.urdf_plane` (the plane, projection and lift) and
:mod:`~.urdf_inertial` (masses and inertias).

How a URDF maps onto the chain (chain.py's conventions):

- The spine: from the root link, the joints through which movable joints
  follow (a branch, two such joints from one link, is refused).  The plane is
  perpendicular to the common axis n of its revolute joints (±z, ±y, ±x or
  tilted, in the root's frame at zero position); a revolute joint whose axis
  composes to -n has sign -1 (alpha = -q).  Prismatic joints slide in the
  plane (a chain joint, any direction) or along n (an **axial** joint: a
  SCARA's quill, not a chain joint; its rate moves the frames after it along n).
- Links joined by fixed or axial joints form one rigid **chain link** (in the
  plane): its name and URDF frame are those of its first URDF link (the root,
  or the child of a chain joint).  Its proximal frame f_i is that frame
  projected onto the plane (:mod:`~.urdf_plane`); offsets along n (heights,
  stacked modules, a KDL dummy root at z = 0.05) only change the frame's lift.
- Joint origins: joint i's frame in f_i is the projection of its child's frame
  at zero, any planar pose (``joint_origins``; omitted when every one is
  (l_i, 0, 0)); link i's length is its distance from f_i.  The last link's is
  ``end_link_length``, else the farthest x of its geometry in f_N (collision,
  else visual: box, cylinder, sphere), else unknown (a mesh, or none): then
  ``end_length_known`` is False and its medial and distal frames wait for the
  parameter (the length given to the chain is a placeholder).
- ``chain.base`` mobile: the root's chain link is link 1.  Fixed: the root and
  the links fixed to it are the ground, whose projected frame is the chain's
  fixed frame; joint 1's pose in it is ``base_pose``.
- Mimic joints (``<mimic>``) are chain or axial joints whose value the node
  fills from their leader, q = multiplier q_leader + offset, as
  robot_state_publisher does; they are not read from joint_states.
- Inertials (:mod:`~.urdf_inertial`): a URDF link without ``<inertial>`` is
  massless.
- Link names are kept as they are, so that frame ids equal the URDF's (and
  robot_state_publisher's) TF frames; xacro-expanded names with ``/``
  (``snake/link_1``) are accepted.

Refusals are a :class:`~planar_kinematics.pipeline.errors.DescriptionError` (a
``ValueError``) of one line naming the joint or link, the
decisive reason first: the text, the tree (one tree, serial), every joint's
type and axis (parallel revolute axes; prismatic ones in the plane or along
its axis), the last length and the masses.
"""

from dataclasses import dataclass, replace
import math

import numpy as np

from planar_kinematics.core.chain import FIXED, MOBILE
from planar_kinematics.pipeline.description import urdf_inertial, urdf_plane, urdf_tree
# The inertials' names, for the importers of this module.
from planar_kinematics.pipeline.description.urdf_inertial import (Inertial,  # noqa: F401
                                                                  MomentumInertials,
                                                                  PRODUCT_TOLERANCE)
from planar_kinematics.pipeline.description.urdf_plane import AXIAL, TOLERANCE
from planar_kinematics.pipeline.description.urdf_tree import compose
from planar_kinematics.pipeline.errors import DescriptionError

# The names of the chain's own medial and distal frames with a URDF: <link>_medial,
# <link>_distal; the URDF link's own name is its URDF frame.
MEDIAL_SUFFIX = '_medial'
DISTAL_SUFFIX = '_distal'
# The length given to the chain for a last link without one (end_length_known False):
# nothing published depends on it, and what would is refused (parameters.py).
PLACEHOLDER_LENGTH = 1.0
# Below this an origin's y and turn, or a prismatic angle, count as the seeds' zero: far
# below what a published twist is held to (1e-9), unlike TOLERANCE, which decides
# whether axes are parallel.
EXACT = 1e-12


@dataclass(frozen=True)
class LinkFrame:
    """
    A URDF link's frame on its chain link: C, its pose in the lift of f_i.

    ``rotation`` (3 rows of 3) and ``position`` (3,) are C = (R, p); ``axial``
    the axial joints between the root and this link, (name, sign) each: the
    frame moves along the plane's axis at the sum of sign q_dot.
    """

    name: str
    link: int
    rotation: tuple
    position: tuple
    axial: tuple = ()


@dataclass(frozen=True)
class Mimic:
    """A ``<mimic>`` joint: q = multiplier q_leader + offset."""

    joint: str
    leader: str
    multiplier: float
    offset: float


@dataclass(frozen=True)
class UrdfChain:
    """
    A chain description read from a URDF.

    ``link_masses``, ``link_coms`` and ``link_inertias`` are None when no
    chain link has an inertial; ``link_coms`` is (x, y) in each chain link's
    frame f_i, ``link_inertias`` izz about that centre of mass (kg m^2);
    ``merged_links`` per chain link its URDF links, the first one (whose name
    the chain link keeps) first, merged spine links next, leaves last;
    ``inertials`` per chain link its :class:`Inertial` records, leaves
    included; ``joint_signs`` is +1.0 or -1.0 per joint (-1: the URDF joint
    turns or slides the other way); ``joint_limits`` per joint its (lower,
    upper) ``<limit>`` in the chain's sign, or None; ``joint_origins`` per
    joint between links its pose (x, y, theta) in f_i, or None when all are
    on x; ``prismatic_angles`` per joint, or None when all are 0;
    ``base_pose`` (fixed) joint 1's pose in the ground's frame; ``frames`` per
    chain link its URDF frame's :class:`LinkFrame`; ``root_frame`` the root's
    (fixed: on the ground, link -1); ``axial_joints`` (name, sign) of every
    axial joint; ``mimics`` the :class:`Mimic` joints; ``urdf_links`` every
    URDF link's name; ``axis`` n in the root link.
    """

    robot_name: str
    link_names: tuple
    link_lengths: tuple
    link_masses: tuple
    joint_names: tuple
    joint_types: tuple
    joint_signs: tuple
    link_coms: tuple = None
    link_inertias: tuple = None
    merged_links: tuple = ()
    inertials: tuple = ()
    joint_limits: tuple = ()
    joint_origins: tuple = None
    prismatic_angles: tuple = None
    base_pose: tuple = (0.0, 0.0, 0.0)
    end_length_known: bool = True
    frames: tuple = ()
    root_frame: LinkFrame = None
    axial_joints: tuple = ()
    mimics: tuple = ()
    urdf_links: tuple = ()
    axis: tuple = (0.0, 0.0, 1.0)

    def segment_angles(self):
        """Return phi_i per link, the angle of the joint-to-joint segment in f_i (0: last)."""
        if self.joint_origins is None:
            return (0.0,) * len(self.link_names)
        return tuple(math.atan2(y, x) for x, y, _ in self.joint_origins) + (0.0,)

    @property
    def com_offsets(self):
        """Return each centre of mass relative to its medial point, (x, y) in g_i, or None."""
        if self.link_coms is None:
            return None
        return offsets_in_g(self.link_coms, self.link_lengths, self.segment_angles())

    def chain_keywords(self):
        """Return the description as keyword arguments of Chain.from_description."""
        # With joint origins the chain takes l_i = hypot(x_i, y_i) from them, to the last
        # bit: only the last length is given.
        lengths = self.link_lengths if self.joint_origins is None else self.link_lengths[-1:]
        keywords = {
            'link_names': list(self.link_names), 'link_lengths': list(lengths),
            'link_masses': None if self.link_masses is None else list(self.link_masses),
            'joint_names': list(self.joint_names), 'joint_types': list(self.joint_types)}
        if self.joint_origins is not None:
            keywords['joint_origins'] = [list(o) for o in self.joint_origins]
        if self.prismatic_angles is not None:
            keywords['prismatic_angles'] = list(self.prismatic_angles)
        return keywords


def offsets_in_g(coms, lengths, angles):
    """Return centres of mass (x, y) in f_i as offsets from the medial point, in g_i."""
    out = []
    for (x, y), length, phi in zip(coms, lengths, angles):
        c, s = math.cos(phi), math.sin(phi)
        out.append((c * x + s * y - 0.5 * length, -s * x + c * y))
    return tuple(out)


def _limits(joint, sign):
    """
    Return a movable joint's (lower, upper) position limits in the chain's sign, or None.

    None for a continuous joint or one without a finite ``<limit>``; a joint
    turning the other way (sign -1: alpha = -q) has its limits negated and swapped.
    """
    limit = joint.limit
    if joint.type == 'continuous' or limit is None or limit.lower is None or limit.upper is None:
        return None
    lower, upper = float(limit.lower), float(limit.upper)
    if not (math.isfinite(lower) and math.isfinite(upper)) or lower >= upper:
        return None
    return (lower, upper) if sign > 0.0 else (-upper, -lower)


class _Body:
    """URDF links rigidly joined in the plane: one chain link, or the fixed base's ground."""

    def __init__(self, first, axial):
        self.first = first
        self.axial = axial        # the axial joints before it: (name, sign)
        self.spine = [first]
        self.leaves = []
        self.exit = None          # the urdf_plane.Movable after the body
        self.planar = None        # f_i at zero, in the plane frame
        self.frames = {}          # URDF link -> C, (R, p) in the lift of f_i

    def add_leaves(self, children, spine_joints):
        """Add the links fixed to the body off the spine, in URDF order."""
        def below(name):
            for joint in children.get(name, ()):
                if joint.name not in spine_joints:
                    self.leaves.append(joint.child)
                    below(joint.child)

        for name in self.spine:
            below(name)


def _bodies(spine, root, poses, P):
    """Split the spine at its chain joints: (bodies, axial Movables) in order."""
    bodies, axial, passed = [_Body(root, ())], [], []
    for joint in spine:
        if joint.type == 'fixed':
            bodies[-1].spine.append(joint.child)
            continue
        planar = urdf_plane.project(P, poses[joint.child])[0]
        movable = urdf_plane.classify(joint, poses, P, planar)
        if movable.kind == AXIAL:
            axial.append(movable)
            passed.append((joint.name, movable.sign))
            bodies[-1].spine.append(joint.child)
            continue
        bodies[-1].exit = movable
        bodies.append(_Body(joint.child, tuple(passed)))
    return bodies, axial


def _place(bodies, poses, P):
    """Set every body's f_i at zero and the pose C of each of its URDF links on it."""
    for body in bodies:
        body.planar = urdf_plane.project(P, poses[body.first])[0]
        for name in body.spine + body.leaves:
            body.frames[name] = urdf_plane.on_link(P, body.planar, poses[name])


def _geometry(link):
    """Return a link's collision elements with a geometry, else its visual ones."""
    return [e for e in list(link.collisions or []) or list(link.visuals or [])
            if e.geometry is not None]


def _extent(link, frame):
    """Return the farthest x of a link's geometry in f_i (frame: the link's C), or None."""
    far = -math.inf
    for element in _geometry(link):
        geometry = element.geometry
        R, p = compose(frame, urdf_tree.pose(element, f'link {link.name!r}: geometry'))
        row = R[0]   # the x components of the geometry's own axes
        kind = type(geometry).__name__
        if kind == 'Box':
            half = 0.5 * sum(abs(r) * float(s) for r, s in zip(row, geometry.size))
        elif kind == 'Cylinder':
            # The axis is the local z; the disc spans the local x-y plane.
            half = (0.5 * float(geometry.length) * abs(row[2])
                    + float(geometry.radius) * math.hypot(row[0], row[1]))
        elif kind == 'Sphere':
            half = float(geometry.radius)
        else:
            return None   # a mesh: its extent is in a file the node does not read
        far = max(far, p[0] + half)
    return far if math.isfinite(far) and far > TOLERANCE else None


def _last_length(body, links):
    """Return the last chain link's length from its geometry, or None."""
    first = links[body.first]
    if _geometry(first):
        return _extent(first, body.frames[body.first])
    found = [_extent(links[name], body.frames[name])
             for name in body.spine[1:] + body.leaves if _geometry(links[name])]
    found = [far for far in found if far is not None]
    return max(found) if found else None


def _link_frame(body, name, link):
    R, p = body.frames[name]
    return LinkFrame(name=name, link=link, rotation=tuple(tuple(row) for row in R),
                     position=tuple(p), axial=body.axial)


def _mimics(robot, movable):
    """Return the :class:`Mimic` of every movable spine joint with a ``<mimic>``."""
    names = {joint.name for joint in robot.joints}
    out = []
    for joint in movable:
        mimic = getattr(joint, 'mimic', None)
        if mimic is None:
            continue
        if mimic.joint not in names:
            raise DescriptionError(f'joint {joint.name!r}: <mimic joint={mimic.joint!r}> names no '
                                   'joint of the URDF')
        multiplier = 1.0 if mimic.multiplier is None else float(mimic.multiplier)
        offset = 0.0 if mimic.offset is None else float(mimic.offset)
        urdf_tree.finite(f'joint {joint.name!r}: <mimic> multiplier, offset',
                         [multiplier, offset])
        out.append(Mimic(joint.name, mimic.joint, multiplier, offset))
    return tuple(out)


def _geometry_in_plane(bodies, base):
    """Return (ground or None, chain bodies, joint origins, base pose) of placed bodies."""
    ground, chain = (bodies[0], bodies[1:]) if base == FIXED else (None, bodies)
    origins = [urdf_plane.planar_relative(a.planar, b.planar)
               for a, b in zip(chain[:-1], chain[1:])]
    # A joint at its parent's origin makes a link of length 0, exactly (rounding of the
    # projection, within EXACT, is no length): its medial and distal frames are its URDF
    # frame, not turned by an atan2 of rounding.  Any longer offset is the URDF's own.
    origins = [(0.0, 0.0, float(o[2])) if math.hypot(o[0], o[1]) <= EXACT else o
               for o in origins]
    base_pose = (0.0, 0.0, 0.0)
    if ground is not None:
        base_pose = tuple(float(v) for v in urdf_plane.planar_relative(
            ground.planar, chain[0].planar))
    return ground, chain, origins, base_pose


def _lengths(origins, last):
    """
    Return the link lengths and joint origins (None when every one is on x).

    Lengths are hypot(x, y) of the origins (the chain derives them again).
    """
    on_x = all(abs(y) <= EXACT and abs(theta) <= EXACT and x > TOLERANCE
               for x, y, theta in origins)
    if on_x:
        return [float(o[0]) for o in origins] + [last], None
    return ([math.hypot(o[0], o[1]) for o in origins] + [last],
            tuple(tuple(float(v) for v in o) for o in origins))


def chain_description(text, base=MOBILE, end_link_length=0.0, momentum=None):
    """
    Extract the planar serial chain of a URDF, merging links joined by fixed joints.

    :param text: the URDF (XML) as str or bytes, xacro already expanded
    :param base: ``'mobile'`` (the root is link 1) or ``'fixed'`` (the root is
        the ground, the first movable joint is joint 1)
    :param end_link_length: the last link's length in metres; 0: from its geometry
    :param momentum: None, or the momentum model (``physics.model``) the chain is
        for: then leaves count in ``link_masses``, ``link_coms`` and
        ``link_inertias``, and the inertials are checked for that model
    :return: :class:`UrdfChain`
    :raises DescriptionError: one line naming the joint or link that is not planar or
        not serial, or why the text is not a URDF; the decisive reason first
    """
    if base not in (MOBILE, FIXED):
        raise DescriptionError(f'chain.base = {base!r}: must be mobile or fixed')
    robot = urdf_tree.parse(text)
    links, children, root = urdf_tree.tree(robot)
    spine = urdf_tree.spine(children, root)
    movable = [joint for joint in spine if joint.type != 'fixed']
    poses = urdf_tree.zero_poses(children, root)
    # 1. What the joints are: every movable joint's type and axis, before any origin.
    n = urdf_plane.common_axis(movable, poses, root) if movable else np.eye(3)[2]
    P = urdf_plane.plane_frame(n)
    bodies, axial = _bodies(spine, root, poses, P)
    if base == FIXED and len(bodies) < 2:
        raise DescriptionError(f'robot_description ({robot.name!r}) has no movable joint in the '
                               'plane: a fixed chain needs at least one')
    spine_names = {joint.name for joint in spine}
    for body in bodies:
        body.add_leaves(children, spine_names)
    _place(bodies, poses, P)
    # 2. In the plane: the joint origins, lengths, the last length.
    ground, chain, origins, base_pose = _geometry_in_plane(bodies, base)
    last = float(end_link_length) if end_link_length and end_link_length > 0.0 else \
        _last_length(chain[-1], links)
    lengths, joint_origins = _lengths(origins, PLACEHOLDER_LENGTH if last is None else last)
    joints = [body.exit for body in (bodies[:-1])]
    angles = tuple(float(m.angle) for m in joints)
    description = UrdfChain(
        robot_name=robot.name, link_names=tuple(b.first for b in chain),
        link_lengths=tuple(lengths), link_masses=None,
        joint_names=tuple(m.joint.name for m in joints),
        joint_types=tuple(m.kind for m in joints), joint_signs=tuple(m.sign for m in joints),
        merged_links=tuple(tuple(b.spine + b.leaves) for b in chain),
        joint_limits=tuple(_limits(m.joint, m.sign) for m in joints),
        joint_origins=joint_origins,
        prismatic_angles=angles if any(abs(a) > EXACT for a in angles) else None,
        base_pose=base_pose, end_length_known=last is not None,
        frames=tuple(_link_frame(b, b.first, i) for i, b in enumerate(chain)),
        root_frame=_link_frame(bodies[0], root, -1 if ground is not None else 0),
        axial_joints=tuple((m.joint.name, m.sign) for m in axial),
        mimics=_mimics(robot, movable), urdf_links=tuple(links), axis=tuple(n))
    # 3. Inertials, in each chain link's plane frame.
    return _with_inertials(description, chain, links, momentum)


def _with_inertials(description, chain, links, momentum):
    inertials = []
    for body in chain:
        records = [urdf_inertial.inertial(links[name], body.frames[name],
                                          leaf=name in body.leaves)
                   for name in body.spine + body.leaves]
        inertials.append(tuple(r for r in records if r is not None))
    description = replace(description, inertials=tuple(inertials))
    if momentum:
        rigid = momentum_inertials(description, momentum)
        return replace(description, link_masses=rigid.link_masses,
                       link_coms=rigid.link_coms, link_inertias=rigid.link_inertias)
    masses, coms, inertias = urdf_inertial.spine_inertials(description.link_names,
                                                           inertials)
    return replace(description, link_masses=masses, link_coms=coms, link_inertias=inertias)


def momentum_inertials(description, model):
    """
    Return a :class:`UrdfChain`'s inertials for a momentum model, leaves included.

    See :func:`~.urdf_inertial.momentum_inertials`; ``com_offsets`` are in g_i.
    """
    rigid = urdf_inertial.momentum_inertials(description.link_names, description.inertials,
                                             model)
    return replace(rigid, com_offsets=offsets_in_g(
        rigid.link_coms, description.link_lengths, description.segment_angles()))


def frame_names(description, point):
    """Return the frame name of each chain link's point: the URDF link, or a suffixed one."""
    suffix = {'proximal': '', 'medial': MEDIAL_SUFFIX, 'distal': DISTAL_SUFFIX}[point]
    return [name + suffix for name in description.link_names]

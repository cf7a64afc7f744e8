"""
The planar serial chain of a URDF, in the terms of the ``chain.*`` parameters.

Pure Python and numpy (no rclpy): :func:`chain_description` reads a URDF
string with ``urdf_parser_py`` and returns a :class:`UrdfChain`, the keyword
arguments of :meth:`~planar_kinematics.core.chain.Chain.from_description`
plus a sign per joint and each chain link's inertial.  Poses of URDF links
inside a chain link are (R, p): rotation (3, 3) and position (3,) in the chain
link's frame, R = Rz(yaw) Ry(pitch) Rx(roll) as URDF composes rpy.

How a URDF maps onto the chain (chain.py's conventions):

- The spine: from the root link, the joints through which movable joints
  follow (a branch, two such joints from one link, is refused).  Links
  joined by fixed joints of the spine form one rigid **chain link**: its frame
  and name are those of its first URDF link (the root, or the child of a
  movable joint), so that its frame id is robot_state_publisher's TF frame of
  that link.  The links merged into it (a KDL-style dummy root and the real
  tail link, a camera mount between two modules) have no frame of the node's
  own: robot_state_publisher publishes them from their fixed joints, under the
  chain link's frame.  ``UrdfChain.merged_links`` lists them.
- A chain link's URDF frame is its proximal frame f_i: a child link's frame
  sits at the joint that moves it, and the root link's frame is taken as its
  tail end.  Links run root to leaf, tail to head.
- ``chain.base`` mobile: the root's chain link is link 1.  ``chain.base``
  fixed: the root link and the links fixed to it are the ground; the first
  movable joint is joint 1 and its child's chain link is link 1; joint 1's pose
  stays ``chain.base_pose`` (the fixed root offset only has to keep z vertical).
- Joints: revolute and continuous about +-z become ``revolute``, prismatic
  along +-x ``prismatic``.  A -z (or -x) axis turns the other way: its sign is
  -1 and the node negates that joint's position and velocity from JointState
  (alpha = -q).
- Link lengths: the next movable joint's frame, composed through the chain
  link's fixed joints, must lie on the chain link's x axis (y = z = 0, x > 0)
  unrotated (the chain is straight at zero); l_i is its x.  Fixed offsets off
  the axis or rotations in the plane are fine when they cancel on the way to
  the next joint (the composition is exact); otherwise the next joint is
  refused, naming the fixed joints on the way.  The last link has no joint
  after it: its length is ``end_link_length`` when positive, else the farthest
  x of its first URDF link's geometry in its frame (collision elements, else
  visual elements; box, cylinder and sphere, under their origin's rotation; a
  mesh needs the parameter), or, when that link has none, of the links fixed
  to it.
- Inertials: each URDF link's ``<inertial>`` gives a mass, a centre of mass
  and an inertia tensor about it.  A chain link sums those of its merged
  links: ``link_masses``, ``link_coms`` (x, y in f_i) and ``link_inertias``
  (izz about the chain link's centre of mass, by the parallel-axis theorem),
  all chain links or none (none: the chain's default masses, proportional to
  length).  Links fixed to a chain link off the spine (leaves: sensors, a
  battery, tool frames) are left out of these, as before; under a momentum
  model (:func:`momentum_inertials`) they move with their chain link and add
  their mass and inertia to it.
- Link names are kept as they are, so that frame ids equal the URDF's (and
  robot_state_publisher's) TF frames; xacro-expanded names with ``/``
  (``snake/link_1``) are accepted, since each ``/``-separated part is a valid
  topic-name token; other characters are refused by the parameter check.

Refusals are a ``ValueError`` of one line naming the joint or link, and name
the decisive reason first: the structure (one tree, serial), then for every
joint of the spine its type and axis, then that the chain lies in one plane
(z axes vertical, no z offsets), then the in-plane geometry (joints on each
link's x axis, straight at zero, positive lengths), then the last length and
the masses.  A URDF whose joints turn about other axes is told so, not that
its origins are misplaced.
"""

from dataclasses import dataclass, replace
import math

import numpy as np

from planar_kinematics.core.chain import FIXED, MOBILE, PRISMATIC, REVOLUTE

TOLERANCE = 1e-6  # metres or radians: how far a planar quantity may be from exact
# |ixz|, |iyz| of an inertia tensor (in its chain link's axes) above this fraction of its
# largest moment: its principal axes are turned out of the plane.  Loose enough for the
# small products CAD exporters print from round-off; a tilt by 0.1 rad of a body whose
# moments differ by half the largest gives products of about 0.05 of it.
PRODUCT_TOLERANCE = 1e-3
JOINT_TYPES = {'revolute': REVOLUTE, 'continuous': REVOLUTE, 'prismatic': PRISMATIC}
# Models whose connection comes from the momentum of the links: they need
# every chain link's mass, centre of mass and izz, leaves included.
MOMENTUM_MODELS = ('floating', 'perfect_fluid')


@dataclass(frozen=True)
class Inertial:
    """
    One URDF link's ``<inertial>`` in its chain link's frame f_i.

    ``com`` is (x, y, z) in f_i; ``tensor`` the inertia about that centre of
    mass in f_i's axes, kg m^2, a tuple of three rows; ``leaf``: the link hangs
    off the spine (a sensor), rather than being merged along it.
    """

    link: str
    mass: float
    com: tuple
    tensor: tuple
    leaf: bool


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
    upper) ``<limit>`` in the chain's sign, or None (continuous, or no limit).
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

    @property
    def com_offsets(self):
        """Return each centre of mass relative to its medial point, (x, y) in g_i, or None."""
        if self.link_coms is None:
            return None
        return tuple((x - 0.5 * length, y)
                     for (x, y), length in zip(self.link_coms, self.link_lengths))

    def chain_keywords(self):
        """Return the description as keyword arguments of Chain.from_description."""
        return {'link_names': list(self.link_names), 'link_lengths': list(self.link_lengths),
                'link_masses': None if self.link_masses is None else list(self.link_masses),
                'joint_names': list(self.joint_names), 'joint_types': list(self.joint_types)}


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


def _parse(text):
    """Return the urdf_parser_py Robot of text; its warnings become ValueErrors."""
    try:
        from urdf_parser_py import urdf
        from urdf_parser_py.xml_reflection import core
    except ImportError:   # pragma: no cover - a dependency of the package
        raise ValueError('robot_description: urdf_parser_py is not installed (pip package '
                         'urdfdom-py)') from None
    if not isinstance(text, str) or not text.strip():
        raise ValueError('robot_description is empty')
    messages = []
    previous = core.on_error
    # The parser reports unknown tags through this hook (stderr by default);
    # they are harmless for kinematics, so collect and ignore them.
    core.on_error = messages.append
    try:
        return urdf.URDF.from_xml_string(text)
    except Exception as error:   # lxml syntax errors, ParseError, AssertionError
        first = str(error).strip().splitlines()
        detail = ' '.join(line.strip() for line in first) if first else type(error).__name__
        raise ValueError(f'robot_description is not a valid URDF: {detail}') from None
    finally:
        core.on_error = previous


def _rotation(rpy):
    """Return the URDF rotation R = Rz(yaw) Ry(pitch) Rx(roll), (3, 3)."""
    roll, pitch, yaw = rpy
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _origin(element):
    origin = element.origin
    if origin is None:
        return [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    xyz = [float(v) for v in (origin.xyz or (0.0, 0.0, 0.0))]
    rpy = [float(v) for v in (origin.rpy or (0.0, 0.0, 0.0))]
    return xyz, rpy


def _finite(what, values):
    if not all(math.isfinite(v) for v in values):
        raise ValueError(f'{what} = {values}: must be finite')


def _pose(element, what):
    """Return the (R, p) of an element's origin in its parent's frame."""
    xyz, rpy = _origin(element)
    _finite(f'{what}: origin xyz', xyz)
    _finite(f'{what}: origin rpy', rpy)
    return _rotation(rpy), np.array(xyz)


def _compose(outer, inner):
    R, p = outer
    return R @ inner[0], p + R @ inner[1]


IDENTITY = (np.eye(3), np.zeros(3))


def _keeps_z_vertical(R):
    return abs(R[2][2] - 1.0) <= TOLERANCE


def _show(value):
    """Return a composed number as a reader wrote it (0.02, not 0.019999999999999997)."""
    return repr(round(float(value), 9) + 0.0)


def _joint_type_and_sign(joint):
    """Return (chain joint type, sign) of a movable joint, or refuse it."""
    if joint.type not in JOINT_TYPES:
        raise ValueError(f'joint {joint.name!r}: type {joint.type!r} is not planar serial '
                         '(revolute or continuous about z, or prismatic along x)')
    axis = joint.axis
    shown = 'absent, so (1, 0, 0)' if axis is None else tuple(float(a) for a in axis)
    axis = [1.0, 0.0, 0.0] if axis is None else [float(a) for a in axis]
    _finite(f'joint {joint.name!r}: axis', axis)
    norm = math.sqrt(sum(a * a for a in axis))
    if norm == 0.0:
        raise ValueError(f'joint {joint.name!r}: axis is zero')
    a = [v / norm for v in axis]
    kind = JOINT_TYPES[joint.type]
    along = 2 if kind == REVOLUTE else 0
    if any(abs(a[k]) > TOLERANCE for k in range(3) if k != along):
        need = 'about +-z (0 0 1)' if kind == REVOLUTE else 'along +-x (1 0 0)'
        raise ValueError(f'joint {joint.name!r}: {joint.type} axis {shown} is not planar: '
                         f'must be {need}')
    return kind, 1.0 if a[along] > 0.0 else -1.0


def _geometry(link):
    """Return a link's collision elements with a geometry, else its visual ones."""
    return [e for e in list(link.collisions or []) or list(link.visuals or [])
            if e.geometry is not None]


def _extent(link, pose, name):
    """
    Return the farthest x of a link's geometry in its chain link's frame, or refuse.

    :param pose: (R, p) of the link in its chain link's frame
    :param name: the chain link's name, for the messages
    """
    far = -math.inf
    for element in _geometry(link):
        geometry = element.geometry
        R, p = _compose(pose, _pose(element, f'link {link.name!r}: geometry'))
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
            raise ValueError(f'link {link.name!r}: the length of link {name!r} comes from '
                             f'its geometry, which is a {kind.lower()}: set '
                             'chain.end_link_length')
        far = max(far, p[0] + half)
    if not math.isfinite(far) or far <= TOLERANCE:
        raise ValueError(f'link {name!r}: its geometry ends at x = {_show(far)} m, not ahead '
                         'of its joint: set chain.end_link_length')
    return far


def _inertial(link, pose, leaf):
    """Return the :class:`Inertial` of a link at pose in its chain link, or None."""
    inertial = link.inertial
    if inertial is None or inertial.mass is None:
        return None
    R, p = _compose(pose, _pose(inertial, f'link {link.name!r}: inertial'))
    tensor = inertial.inertia
    values = [0.0] * 6 if tensor is None else [
        float(getattr(tensor, k) or 0.0) for k in ('ixx', 'ixy', 'ixz', 'iyy', 'iyz', 'izz')]
    ixx, ixy, ixz, iyy, iyz, izz = values
    local = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    if not all(math.isfinite(v) for v in values):
        rotated = np.full((3, 3), math.nan)
    else:
        rotated = R @ local @ R.T   # about the centre of mass, in the chain link's axes
    return Inertial(link=link.name, mass=float(inertial.mass), com=tuple(p),
                    tensor=tuple(tuple(row) for row in rotated), leaf=leaf)


def _check_inertial(record):
    if not math.isfinite(record.mass) or record.mass < 0.0:
        raise ValueError(f'link {record.link!r}: inertial mass = {record.mass} kg: must be '
                         'positive')
    if not all(math.isfinite(v) for row in record.tensor for v in row):
        raise ValueError(f'link {record.link!r}: <inertia> ixx .. izz must be finite')
    if record.tensor[2][2] < -TOLERANCE * max(abs(v) for row in record.tensor for v in row):
        raise ValueError(f'link {record.link!r}: inertial izz = {record.tensor[2][2]} kg m^2 '
                         "(in its chain link's axes): must be >= 0")


def _sum(records):
    """
    Return (mass, centre of mass (x, y), izz about it) of rigidly joined inertials.

    The parallel-axis theorem moves each izz from its own centre of mass to the
    common one: izz = sum(izz_k + m_k |c_k - c|^2) over the plane.
    """
    mass = sum(r.mass for r in records)
    cx = sum(r.mass * r.com[0] for r in records) / mass
    cy = sum(r.mass * r.com[1] for r in records) / mass
    izz = sum(r.tensor[2][2] + r.mass * ((r.com[0] - cx) ** 2 + (r.com[1] - cy) ** 2)
              for r in records)
    return mass, (cx, cy), izz


def _tree(robot):
    """
    Check that a URDF is one tree of uniquely named links and joints.

    :return: (link name -> link, link name -> its child joints, the root link's name)
    """
    links = {}
    for link in robot.links:
        if link.name in links:
            raise ValueError(f'link {link.name!r} is defined twice')
        links[link.name] = link
    children, parent_of, seen = {}, {}, set()
    for joint in robot.joints:
        if joint.name in seen:
            raise ValueError(f'joint {joint.name!r} is defined twice')
        seen.add(joint.name)
        for role, name in (('parent', joint.parent), ('child', joint.child)):
            if name not in links:
                raise ValueError(f'joint {joint.name!r}: {role} link {name!r} is not defined')
        if joint.child in parent_of:
            raise ValueError(f'link {joint.child!r} has two parent joints, '
                             f'{parent_of[joint.child].name!r} and {joint.name!r}: not a tree')
        parent_of[joint.child] = joint
        children.setdefault(joint.parent, []).append(joint)
    roots = [name for name in links if name not in parent_of]
    if len(roots) != 1:
        what = 'no root link (a cycle)' if not roots else f'several root links {roots}'
        raise ValueError(f'robot_description has {what}: needs one tree')
    reached, stack = set(), [roots[0]]
    while stack:
        name = stack.pop()
        reached.add(name)
        stack.extend(j.child for j in children.get(name, ()) if j.child not in reached)
    if len(reached) != len(links):
        stray = sorted(set(links) - reached)
        raise ValueError(f'links {stray} are not connected to the root link {roots[0]!r} '
                         '(a cycle)')
    return links, children, roots[0]


def _spine(children, root):
    """Return the joints from the root through which movable joints follow, in order."""
    def movable_below(joint):
        if joint.type != 'fixed':
            return True
        return any(movable_below(j) for j in children.get(joint.child, ()))

    spine, link = [], root
    while True:
        onward = [j for j in children.get(link, ()) if movable_below(j)]
        if len(onward) > 1:
            names = ', '.join(repr(j.name) for j in onward)
            raise ValueError(f'link {link!r} branches: joints {names} each lead to '
                             'movable joints (the chain must be serial)')
        if not onward:
            return spine
        spine.append(onward[0])
        link = onward[0].child


class _Body:
    """URDF links rigidly joined along the spine: one chain link, or the fixed base's ground."""

    def __init__(self, first):
        self.first = first
        self.poses = {first: IDENTITY}   # URDF link -> (R, p) in the first link's frame
        self.spine = [first]
        self.fixed = []                  # the spine's fixed joints inside the body
        self.leaves = []
        self.exit = None                 # the movable joint after the body
        self.exit_pose = None            # its frame at zero in the first link's frame

    def through(self):
        """Return ' through fixed joint ...' for messages, or ''."""
        if not self.fixed:
            return ''
        joints = ', '.join(repr(name) for name in self.fixed)
        return f' through fixed joint{"s" if len(self.fixed) > 1 else ""} {joints}'

    def add_leaves(self, children, spine_joints):
        """Add the links fixed to the body off the spine, with their poses, in URDF order."""
        def below(name):
            for joint in children.get(name, ()):
                if joint.name not in spine_joints:
                    self.poses[joint.child] = _compose(
                        self.poses[name], _pose(joint, f'joint {joint.name!r}'))
                    self.leaves.append(joint.child)
                    below(joint.child)

        for name in self.spine:
            below(name)


def _bodies(spine, root, base):
    """Split the spine into rigid bodies at its movable joints: (ground or None, chain links)."""
    bodies, current = [], _Body(root)
    for joint in spine:
        pose = _compose(current.poses[joint.parent], _pose(joint, f'joint {joint.name!r}'))
        if joint.type == 'fixed':
            current.poses[joint.child] = pose
            current.spine.append(joint.child)
            current.fixed.append(joint.name)
        else:
            current.exit, current.exit_pose = joint, pose
            bodies.append(current)
            current = _Body(joint.child)
    bodies.append(current)
    if base == FIXED:
        return bodies[0], bodies[1:]
    return None, bodies


def _check_plane(body):
    """Check that the joint after a chain link keeps z vertical and lies at z = 0."""
    joint, (R, p), name = body.exit, body.exit_pose, body.first
    if not _keeps_z_vertical(R):
        if body.fixed:
            raise ValueError(f'joint {joint.name!r}: its frame in link {name!r}'
                             f'{body.through()} tilts the z axis out of the plane')
        raise ValueError(f'joint {joint.name!r}: origin rpy = {_origin(joint)[1]} tilts the z '
                         'axis out of the plane')
    if abs(p[2]) > TOLERANCE:
        raise ValueError(f'joint {joint.name!r}: origin z = {_show(p[2])} m: not on the x axis '
                         f'of link {name!r}{body.through()} (the chain lies in one plane)')


def _check_length(body):
    """Check that the joint after a chain link lies on its x axis, unrotated; return its x."""
    joint, (R, p), name = body.exit, body.exit_pose, body.first
    if abs(p[1]) > TOLERANCE:
        raise ValueError(f'joint {joint.name!r}: origin y = {_show(p[1])} m: not on the x axis '
                         f'of link {name!r}{body.through()} (a planar serial chain has its '
                         'joints along each link)')
    if abs(R[1][0]) > TOLERANCE or R[0][0] < 0.0:
        if body.fixed:
            turn = _show(math.atan2(R[1][0], R[0][0]))
            raise ValueError(f'joint {joint.name!r}: its frame in link {name!r}'
                             f'{body.through()} is turned by {turn} rad: link {joint.child!r} '
                             'must be straight at zero position (put the angle into the joint '
                             'value)')
        raise ValueError(f'joint {joint.name!r}: origin rpy = {_origin(joint)[1]} turns link '
                         f'{joint.child!r} at zero position: the chain needs straight joints '
                         'at zero (put the angle into the joint value)')
    if p[0] <= TOLERANCE:
        raise ValueError(f'joint {joint.name!r}: origin x = {_show(p[0])} m: must be positive, '
                         f'the length of link {name!r}{body.through()} (links run along +x, '
                         'tail to head)')
    return float(p[0])


def _last_length(body, links):
    """Return the last chain link's length from its geometry, or refuse."""
    first = links[body.first]
    if _geometry(first):
        return _extent(first, IDENTITY, body.first)
    others = [name for name in body.spine[1:] + body.leaves if _geometry(links[name])]
    if not others:
        raise ValueError(f'link {body.first!r} is the last link and has no geometry to give '
                         'its length: set chain.end_link_length')
    return max(_extent(links[name], body.poses[name], body.first) for name in others)


def _spine_inertials(bodies, inertials):
    """Return (masses, centres of mass, izz) of the chain links' spine links, or Nones."""
    spine = [[r for r in records if not r.leaf] for records in inertials]
    if not any(spine):
        return None, None, None
    masses, coms, inertias = [], [], []
    for body, records in zip(bodies, spine):
        if not records:
            also = ' (nor any link merged into it)' if len(body.spine) > 1 else ''
            raise ValueError(f'link {body.first!r} has no <inertial> mass{also} while other '
                             'chain links have: give every chain link a mass, or none')
        for record in records:
            _check_inertial(record)
        total = sum(r.mass for r in records)
        if total <= 0.0:
            if len(records) == 1:
                raise ValueError(f'link {records[0].link!r}: inertial mass = {total} kg: must '
                                 'be positive')
            merged = ', '.join(repr(r.link) for r in records)
            raise ValueError(f'link {body.first!r}: the inertial masses of links {merged} sum '
                             f'to {total} kg: must be positive')
        mass, com, izz = _sum(records)
        masses.append(mass)
        coms.append(com)
        inertias.append(izz)
    return tuple(masses), tuple(coms), tuple(inertias)


def chain_description(text, base=MOBILE, end_link_length=0.0, momentum=None):
    """
    Extract the planar serial chain of a URDF, merging links joined by fixed joints.

    :param text: the URDF (XML) as a string, xacro already expanded
    :param base: ``'mobile'`` (the root is link 1) or ``'fixed'`` (the root is
        the ground, the first movable joint is joint 1)
    :param end_link_length: the last link's length in metres; 0: from its geometry
    :param momentum: None, or the momentum model (``physics.model``) the chain is
        for: then leaves count in ``link_masses``, ``link_coms`` and
        ``link_inertias``, and :func:`momentum_inertials` refuses what the model
        cannot use
    :return: :class:`UrdfChain`
    :raises ValueError: one line naming the joint or link that is not planar or
        not serial, or why the text is not a URDF; the decisive reason first
    """
    if base not in (MOBILE, FIXED):
        raise ValueError(f'chain.base = {base!r}: must be mobile or fixed')
    robot = _parse(text)
    links, children, root = _tree(robot)
    spine = _spine(children, root)
    movable = [joint for joint in spine if joint.type != 'fixed']
    # 1. What the joints are: every movable joint of the spine, before any origin.
    kinds = [_joint_type_and_sign(joint) for joint in movable]
    if base == FIXED and not movable:
        raise ValueError(f'robot_description ({robot.name!r}) has no movable joint: a '
                         'fixed chain needs at least one')
    ground, bodies = _bodies(spine, root, base)
    # 2. One plane: every joint axis vertical, every chain joint at z = 0.
    if ground is not None and not _keeps_z_vertical(ground.exit_pose[0]):
        joint = ground.exit
        if ground.fixed:
            raise ValueError(f'joint {joint.name!r}: its axis in the root link {root!r}'
                             f'{ground.through()} is tilted out of the plane')
        raise ValueError(f'joint {joint.name!r}: origin tilts its axis out of the plane')
    for body in bodies[:-1]:
        _check_plane(body)
    # 3. In the plane: joints on each link's x axis, straight at zero, ahead of the last.
    lengths = [_check_length(body) for body in bodies[:-1]]
    # 4. The last link's length (from the links fixed to it, when it has no geometry).
    spine_names = {joint.name for joint in spine}
    for body in bodies:
        body.add_leaves(children, spine_names)
    if end_link_length and end_link_length > 0.0:
        lengths.append(float(end_link_length))
    else:
        lengths.append(_last_length(bodies[-1], links))
    # 5. Inertials, in each chain link's frame.
    inertials = []
    for body in bodies:
        records = [_inertial(links[name], body.poses[name], leaf=name in body.leaves)
                   for name in body.spine + body.leaves]
        inertials.append(tuple(r for r in records if r is not None))
    masses, coms, inertias = (None, None, None) if momentum else _spine_inertials(
        bodies, inertials)
    description = UrdfChain(robot_name=robot.name, link_names=tuple(b.first for b in bodies),
                            link_lengths=tuple(lengths), link_masses=masses,
                            joint_names=tuple(j.name for j in movable),
                            joint_types=tuple(kind for kind, _ in kinds),
                            joint_signs=tuple(sign for _, sign in kinds),
                            link_coms=coms, link_inertias=inertias,
                            merged_links=tuple(tuple(b.spine + b.leaves) for b in bodies),
                            joint_limits=tuple(_limits(joint, sign) for joint, (_, sign)
                                               in zip(movable, kinds)),
                            inertials=tuple(inertials))
    if momentum:
        rigid = momentum_inertials(description, momentum)
        description = replace(description, link_masses=rigid.link_masses,
                              link_coms=rigid.link_coms, link_inertias=rigid.link_inertias)
    return description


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
    com_offsets: tuple


def momentum_inertials(description, model):
    """
    Return the chain links' inertials for a momentum model, or refuse what it cannot use.

    Every URDF link fixed to a chain link moves with it, so leaves (sensors,
    batteries) add their mass and inertia here, unlike in
    ``UrdfChain.link_masses``.  The planar models use izz about the vertical:
    an inertia tensor whose principal axes are turned out of the plane (ixz or
    iyz in the chain link's axes beyond :data:`PRODUCT_TOLERANCE` of its
    largest moment, e.g. from an rpy that tilts z) is a URDF written for
    another up axis, and is refused.

    :param description: :class:`UrdfChain`
    :param model: the ``physics.model`` (for the messages)
    :return: :class:`MomentumInertials`
    :raises ValueError: one line naming the link and ``physics.model``
    """
    masses, inertias, coms = [], [], []
    for name, records in zip(description.link_names, description.inertials):
        if not records or sum(r.mass for r in records) <= 0.0:
            raise ValueError(f'link {name!r} has no <inertial> (nor any link fixed to it): '
                             f"physics.model {model} needs every chain link's mass and "
                             'inertia')
        for record in records:
            _check_inertial(record)
            T = record.tensor
            scale = max(abs(T[0][0]), abs(T[1][1]), abs(T[2][2]))
            if max(abs(T[0][2]), abs(T[1][2])) > PRODUCT_TOLERANCE * scale:
                raise ValueError(
                    f'link {record.link!r}: <inertial> principal axes are turned out of the '
                    f'plane (ixz = {_show(T[0][2])}, iyz = {_show(T[1][2])} kg m^2 in the axes '
                    f'of link {name!r}): physics.model {model} needs z to be a principal axis')
        mass, com, izz = _sum(records)
        if izz <= 0.0:
            raise ValueError(f'link {name!r}: inertial izz about its centre of mass = '
                             f'{_show(izz)} kg m^2: physics.model {model} needs it positive')
        masses.append(mass)
        inertias.append(izz)
        coms.append(com)
    offsets = tuple((x - 0.5 * length, y)
                    for (x, y), length in zip(coms, description.link_lengths))
    return MomentumInertials(link_masses=tuple(masses), link_inertias=tuple(inertias),
                             link_coms=tuple(coms), com_offsets=offsets)

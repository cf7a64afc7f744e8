"""
The planar serial chain of a URDF, in the terms of the ``chain.*`` parameters.

Pure Python (no rclpy): :func:`chain_description` reads a URDF string with
``urdf_parser_py`` and returns the keyword arguments of
:meth:`~planar_kinematics.core.chain.Chain.from_description`, plus a sign per joint.

How a URDF maps onto the chain (chain.py's conventions):

- Every URDF link frame of a chain link is that link's proximal frame f_i: a
  child link's frame sits at the joint that moves it, and the root link's frame
  is taken as its tail end.  Links run root to leaf, tail to head.
- ``chain.base`` mobile: the URDF root link is link 1.  ``chain.base`` fixed:
  the URDF root link (and any links fixed to it on the way) is the ground; the
  first movable joint is joint 1 and its child link 1; joint 1's pose stays
  ``chain.base_pose`` (its URDF origin only has to keep z vertical).
- Joints: revolute and continuous about +-z become ``revolute``, prismatic along
  +-x ``prismatic``.  A -z (or -x) axis turns the other way: its sign is -1 and
  the node negates that joint's position and velocity from JointState
  (alpha = -q).  The origin of every joint after link 1's must lie on the parent
  link's x axis (y = z = 0, x > 0) with no rotation: the chain's joints are
  straight at zero.
- Link lengths: l_i is the x of the origin of the joint after link i, the
  distance between consecutive joint frames.  The last link has no joint after
  it: its length is ``end_link_length`` when positive, else the farthest x of
  its geometry in its own frame (collision elements, else visual elements; box,
  cylinder and sphere, under their origin's rotation; a mesh needs the
  parameter).
- Masses: ``<inertial><mass>`` of each chain link, all or none (none: the
  chain's default, proportional to length).  Links fixed to a chain link
  (sensors) are ignored, mass included.
- Link names are kept as they are, so that frame ids equal the URDF's (and
  robot_state_publisher's) TF frames; xacro-expanded names with ``/``
  (``snake/link_1``) are accepted, since each ``/``-separated part is a valid
  topic-name token; other characters are refused by the parameter check.

Anything that is not planar or not serial (a branch, a y or z offset, a
rotated joint origin, an axis off +-z, a floating or planar joint, a cycle) is
refused with a ``ValueError`` of one line naming the joint or link.  The
decisive reason comes first: the tree, then every chain joint's type and axis
(planarity), and only then the origins and lengths.
"""

from dataclasses import dataclass
import math

from planar_kinematics.core.chain import FIXED, MOBILE, PRISMATIC, REVOLUTE

TOLERANCE = 1e-6  # metres or radians: how far a planar quantity may be from exact
JOINT_TYPES = {'revolute': REVOLUTE, 'continuous': REVOLUTE, 'prismatic': PRISMATIC}


@dataclass(frozen=True)
class UrdfChain:
    """
    A chain description read from a URDF.

    ``link_masses`` is None when no link has an inertial; ``joint_signs`` is
    +1.0 or -1.0 per joint (-1: the URDF joint turns or slides the other way).
    """

    robot_name: str
    link_names: tuple
    link_lengths: tuple
    link_masses: tuple
    joint_names: tuple
    joint_types: tuple
    joint_signs: tuple

    def chain_keywords(self):
        """Return the description as keyword arguments of Chain.from_description."""
        return {'link_names': list(self.link_names), 'link_lengths': list(self.link_lengths),
                'link_masses': None if self.link_masses is None else list(self.link_masses),
                'joint_names': list(self.joint_names), 'joint_types': list(self.joint_types)}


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
    """Return the URDF rotation R = Rz(yaw) Ry(pitch) Rx(roll) as a list of rows."""
    roll, pitch, yaw = rpy
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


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


def _keeps_z_vertical(R):
    return abs(R[2][2] - 1.0) <= TOLERANCE


def _check_chain_origin(joint, parent):
    """Check that a joint sits on its parent link's x axis, unrotated; return its x."""
    xyz, rpy = _origin(joint)
    _finite(f'joint {joint.name!r}: origin xyz', xyz)
    _finite(f'joint {joint.name!r}: origin rpy', rpy)
    x, y, z = xyz
    if abs(y) > TOLERANCE:
        raise ValueError(f'joint {joint.name!r}: origin y = {y} m: not on the x axis of link '
                         f'{parent!r} (a planar serial chain has its joints along each link)')
    if abs(z) > TOLERANCE:
        raise ValueError(f'joint {joint.name!r}: origin z = {z} m: not on the x axis of link '
                         f'{parent!r} (the chain lies in one plane)')
    R = _rotation(rpy)
    if not _keeps_z_vertical(R):
        raise ValueError(f'joint {joint.name!r}: origin rpy = {rpy} tilts the z axis out of '
                         'the plane')
    if abs(R[1][0]) > TOLERANCE or R[0][0] < 0.0:
        raise ValueError(f'joint {joint.name!r}: origin rpy = {rpy} turns link '
                         f'{joint.child!r} at zero position: the chain needs straight joints '
                         'at zero (put the angle into the joint value)')
    if x <= TOLERANCE:
        raise ValueError(f'joint {joint.name!r}: origin x = {x} m: must be positive, the '
                         f'length of link {parent!r} (links run along +x, tail to head)')
    return x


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


def _extent(link):
    """Return the farthest x of a link's geometry in its frame, or refuse."""
    elements = [e for e in list(link.collisions or []) or list(link.visuals or [])
                if e.geometry is not None]
    far = -math.inf
    for element in elements:
        geometry = element.geometry
        xyz, rpy = _origin(element)
        _finite(f'link {link.name!r}: geometry origin', xyz + rpy)
        row = _rotation(rpy)[0]   # the x components of the geometry's own axes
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
            raise ValueError(f'link {link.name!r}: its length comes from its geometry, which '
                             f'is a {kind.lower()}: set chain.end_link_length')
        far = max(far, xyz[0] + half)
    if not elements:
        raise ValueError(f'link {link.name!r} is the last link and has no geometry to give '
                         'its length: set chain.end_link_length')
    if not math.isfinite(far) or far <= TOLERANCE:
        raise ValueError(f'link {link.name!r}: its geometry ends at x = {far} m, not ahead of '
                         'its joint: set chain.end_link_length')
    return far


def _masses(links, names):
    """Return the <inertial> masses of the named links, or None when none has one."""
    masses = []
    for name in names:
        inertial = links[name].inertial
        masses.append(None if inertial is None or inertial.mass is None
                      else float(inertial.mass))
    if all(m is None for m in masses):
        return None
    for name, m in zip(names, masses):
        if m is None:
            raise ValueError(f'link {name!r} has no <inertial> mass while other chain '
                             'links have: give every chain link a mass, or none')
        if not math.isfinite(m) or m <= 0.0:
            raise ValueError(f'link {name!r}: inertial mass = {m} kg: must be positive')
    return tuple(masses)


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


def chain_description(text, base=MOBILE, end_link_length=0.0):
    """
    Extract the planar serial chain of a URDF.

    :param text: the URDF (XML) as a string, xacro already expanded
    :param base: ``'mobile'`` (the root is link 1) or ``'fixed'`` (the root is
        the ground, the first movable joint is joint 1)
    :param end_link_length: the last link's length in metres; 0: from its geometry
    :return: :class:`UrdfChain`
    :raises ValueError: one line naming the joint or link that is not planar or
        not serial, or why the text is not a URDF
    """
    if base not in (MOBILE, FIXED):
        raise ValueError(f'chain.base = {base!r}: must be mobile or fixed')
    robot = _parse(text)
    links, children, root = _tree(robot)

    def movable_below(joint):
        # Does the subtree through this joint hold a movable joint?
        if joint.type != 'fixed':
            return True
        return any(movable_below(j) for j in children.get(joint.child, ()))

    def continuing(link_name):
        # The one joint through which the chain goes on from this link, or None.
        onward = [j for j in children.get(link_name, ()) if movable_below(j)]
        if len(onward) > 1:
            names = ', '.join(repr(j.name) for j in onward)
            raise ValueError(f'link {link_name!r} branches: joints {names} each lead to '
                             'movable joints (the chain must be serial)')
        return onward[0] if onward else None

    link = root
    joint = continuing(link)
    if base == FIXED:
        # The root and the links fixed to it are the ground.
        while joint is not None and joint.type == 'fixed':
            if not _keeps_z_vertical(_rotation(_origin(joint)[1])):
                raise ValueError(f'joint {joint.name!r}: origin tilts the z axis of the ground '
                                 'out of the plane')
            link, joint = joint.child, continuing(joint.child)
        if joint is None:
            raise ValueError(f'robot_description ({robot.name!r}) has no movable joint: a '
                             'fixed chain needs at least one')
        kind, sign = _joint_type_and_sign(joint)
        if not _keeps_z_vertical(_rotation(_origin(joint)[1])):
            raise ValueError(f'joint {joint.name!r}: origin tilts its axis out of the plane')
        link_names, joint_names, types, signs = [joint.child], [joint.name], [kind], [sign]
        link, joint = joint.child, continuing(joint.child)
    else:
        link_names, joint_names, types, signs = [link], [], [], []
    # The whole chain's joint types and axes first, then its origins (lengths): a
    # non-planar axis anywhere is the decisive reason, and an origin error of an
    # earlier joint would hide it (urdf2casadi's snake: z and y axes, origins 0).
    chain_joints = []
    while joint is not None:
        if joint.type == 'fixed':
            raise ValueError(f'joint {joint.name!r} is fixed but movable joints follow it: '
                             'merge its links into one (only fixed leaves, e.g. sensor '
                             'frames, are ignored)')
        chain_joints.append((link, joint, *_joint_type_and_sign(joint)))
        link = joint.child
        joint = continuing(link)
    lengths = []
    for parent, joint, kind, sign in chain_joints:
        lengths.append(_check_chain_origin(joint, parent))
        link_names.append(joint.child)
        joint_names.append(joint.name)
        types.append(kind)
        signs.append(sign)
    if end_link_length and end_link_length > 0.0:
        lengths.append(float(end_link_length))
    else:
        lengths.append(_extent(links[link]))
    return UrdfChain(robot_name=robot.name, link_names=tuple(link_names),
                     link_lengths=tuple(lengths), link_masses=_masses(links, link_names),
                     joint_names=tuple(joint_names), joint_types=tuple(types),
                     joint_signs=tuple(signs))

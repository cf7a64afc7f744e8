"""
A URDF read into its tree of links and joints, with the poses of its origins.

Pure Python, numpy and lxml (no rclpy), for :mod:`~planar_kinematics.pipeline.description.urdf`.
A pose is (R, p): rotation (3, 3) and position (3,) of a frame in its parent's
frame, R = Rz(yaw) Ry(pitch) Rx(roll) as URDF composes rpy.  The text is parsed
as bytes by lxml with entities left unresolved and no network, so that an XML
declaration with an encoding is read as written, an entity bomb is refused by
libxml2 and an external entity is never fetched.
"""

import math

import numpy as np

from planar_kinematics.pipeline.errors import DescriptionError

IDENTITY = (np.eye(3), np.zeros(3))


def parse(text):
    """Return the urdf_parser_py Robot of a URDF text (str or bytes), or DescriptionError."""
    try:
        from lxml import etree
        from urdf_parser_py import urdf
        from urdf_parser_py.xml_reflection import core
    except ImportError:   # pragma: no cover - dependencies of the package
        raise DescriptionError('robot_description: urdf_parser_py is not installed (pip package '
                               'urdfdom-py)') from None
    if isinstance(text, str):
        # A str from ROS is Unicode already: read it as UTF-8, whatever the declaration says.
        data, encoding = text.encode('utf-8'), 'utf-8'
    elif isinstance(text, (bytes, bytearray)):
        data, encoding = bytes(text), None
    else:
        raise DescriptionError(f'robot_description = {type(text).__name__}: expected a string')
    if not data.strip():
        raise DescriptionError('robot_description is empty')
    messages = []
    previous = core.on_error
    # The parser reports unknown tags through this hook (stderr by default);
    # they are harmless for kinematics, so collect and ignore them.
    core.on_error = messages.append
    try:
        parser = etree.XMLParser(encoding=encoding, resolve_entities=False, no_network=True,
                                 load_dtd=False, huge_tree=False)
        node = etree.fromstring(data, parser)
        path = core.Path(urdf.URDF.XML_REFL.tag, tree=etree.ElementTree(node))
        return urdf.URDF.from_xml(node, path)
    except Exception as error:   # lxml syntax errors, ParseError, AssertionError
        first = str(error).strip().splitlines()
        detail = ' '.join(line.strip() for line in first) if first else type(error).__name__
        raise DescriptionError(f'robot_description is not a valid URDF: {detail}') from None
    finally:
        core.on_error = previous


def rotation(rpy):
    """Return the URDF rotation R = Rz(yaw) Ry(pitch) Rx(roll), (3, 3)."""
    roll, pitch, yaw = rpy
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def origin(element):
    """Return the xyz and rpy lists of an element's pose; zeros when it has none."""
    found = element.origin
    if found is None:
        return [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    xyz = [float(v) for v in (found.xyz or (0.0, 0.0, 0.0))]
    rpy = [float(v) for v in (found.rpy or (0.0, 0.0, 0.0))]
    return xyz, rpy


def finite(what, values):
    """Refuse a list with a non-finite number, naming it."""
    if not all(math.isfinite(v) for v in values):
        raise DescriptionError(f'{what} = {values}: must be finite')


def pose(element, what):
    """Return the (R, p) of an element's origin in its parent's frame."""
    xyz, rpy = origin(element)
    finite(f'{what}: origin xyz', xyz)
    finite(f'{what}: origin rpy', rpy)
    return rotation(rpy), np.array(xyz)


def compose(outer, inner):
    """Return outer inner, both (R, p)."""
    R, p = outer
    return R @ inner[0], p + R @ inner[1]


def relative(outer, inner):
    """Return outer^-1 inner, both (R, p)."""
    R, p = outer
    return R.T @ inner[0], R.T @ (inner[1] - p)


def show(value):
    """Return a composed number as a reader wrote it (0.02, not 0.019999999999999997)."""
    return repr(round(float(value), 9) + 0.0)


def tree(robot):
    """
    Check that a URDF is one tree of uniquely named links and joints.

    :return: (link name -> link, link name -> its child joints, the root link's name)
    """
    links = {}
    for link in robot.links:
        if link.name in links:
            raise DescriptionError(f'link {link.name!r} is defined twice')
        links[link.name] = link
    children, parent_of, seen = {}, {}, set()
    for joint in robot.joints:
        if joint.name in seen:
            raise DescriptionError(f'joint {joint.name!r} is defined twice')
        seen.add(joint.name)
        for role, name in (('parent', joint.parent), ('child', joint.child)):
            if name not in links:
                raise DescriptionError(f'joint {joint.name!r}: {role} link {name!r} is not '
                                       'defined')
        if joint.child in parent_of:
            raise DescriptionError(f'link {joint.child!r} has two parent joints, '
                                   f'{parent_of[joint.child].name!r} and {joint.name!r}: not a '
                                   'tree')
        parent_of[joint.child] = joint
        children.setdefault(joint.parent, []).append(joint)
    roots = [name for name in links if name not in parent_of]
    if len(roots) != 1:
        what = 'no root link (a cycle)' if not roots else f'several root links {roots}'
        raise DescriptionError(f'robot_description has {what}: needs one tree')
    _check_connected(links, children, roots[0])
    return links, children, roots[0]


def _check_connected(links, children, root):
    reached, stack = set(), [root]
    while stack:
        name = stack.pop()
        reached.add(name)
        stack.extend(j.child for j in children.get(name, ()) if j.child not in reached)
    if len(reached) != len(links):
        stray = sorted(set(links) - reached)
        raise DescriptionError(f'links {stray} are not connected to the root link {root!r} '
                               '(a cycle)')


def spine(children, root):
    """Return the joints from the root through which movable joints follow, in order."""
    def movable_below(joint):
        if joint.type != 'fixed':
            return True
        return any(movable_below(j) for j in children.get(joint.child, ()))

    joints, link = [], root
    while True:
        onward = [j for j in children.get(link, ()) if movable_below(j)]
        if len(onward) > 1:
            names = ', '.join(repr(j.name) for j in onward)
            raise DescriptionError(f'link {link!r} branches: joints {names} each lead to '
                                   'movable joints (the chain must be serial)')
        if not onward:
            return joints
        joints.append(onward[0])
        link = onward[0].child


def zero_poses(children, root):
    """Return every link's (R, p) in the root link's frame with every joint at zero."""
    poses, stack = {root: IDENTITY}, [root]
    while stack:
        name = stack.pop()
        for joint in children.get(name, ()):
            poses[joint.child] = compose(poses[name], pose(joint, f'joint {joint.name!r}'))
            stack.append(joint.child)
    return poses


def axis(joint):
    """Return a movable joint's unit axis in its own frame and the axis as written."""
    written = joint.axis
    shown = 'absent, so (1, 0, 0)' if written is None else tuple(float(a) for a in written)
    values = [1.0, 0.0, 0.0] if written is None else [float(a) for a in written]
    finite(f'joint {joint.name!r}: axis', values)
    norm = math.sqrt(sum(a * a for a in values))
    if norm == 0.0:
        raise DescriptionError(f'joint {joint.name!r}: axis is zero')
    return np.array(values) / norm, shown

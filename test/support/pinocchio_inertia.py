"""
The locked inertia of a planar chain by pinocchio's CRBA: an independent reference.

Also :func:`joint_model`, the pinocchio joint of a chain joint, which
test/core/test_pinocchio.py's kinematic tree uses too.

A tree rooted at the base link's medial frame g_b (a JointModelPlanar: q = [x, y,
cos, sin], v = its LOCAL twist = xi_b), as test/core/test_pinocchio.py builds it,
each link a rigid body at its medial point.  CRBA computes M by its own recursion,
not as a sum of Jacobians.
"""

import numpy as np
import pinocchio as pin


def _se3(x, y=0.0):
    return pin.SE3(np.eye(3), np.array([x, y, 0.0]))


def joint_model(kind, proximal):
    """Return the pinocchio joint of a chain joint: distally RZ / PX, proximally reversed."""
    if kind == 'revolute':
        return pin.JointModelRevoluteUnaligned(0.0, 0.0, -1.0) if proximal else \
            pin.JointModelRZ()
    return pin.JointModelPrismaticUnaligned(np.array([-1.0, 0.0, 0.0])) if proximal else \
        pin.JointModelPX()


def _body(mass, inertia, x):
    # Only I_zz moves in the plane; I_xx = I_yy = I_zz keep the 3-D tensor physical.
    return pin.Inertia(mass, np.array([x, 0.0, 0.0]), np.eye(3) * inertia)


def pinocchio_model(desc, inertias):
    """
    Return (model, joint ids): a planar floating root at g_b, each link a rigid body.

    As test/core/test_pinocchio.py: links distal of the base hang on RZ / PX joints at
    their f_i, proximal ones on joints about -z / along -x at their h_i; each link's
    body sits at its medial point.
    """
    lengths, types, masses = desc['link_lengths'], desc['joint_types'], desc['link_masses']
    N, b = len(lengths), desc['base_link']
    model = pin.Model()
    joints = {}
    root = model.addJoint(0, pin.JointModelPlanar(), pin.SE3.Identity(), 'base')
    model.appendBodyToJoint(root, _body(masses[b], inertias[b], 0.0), pin.SE3.Identity())
    parent, x = root, lengths[b] / 2
    for i in range(b + 1, N):
        parent = model.addJoint(parent, joint_model(types[i - 1], False), _se3(x),
                                f'joint_{i - 1}')
        joints[i - 1] = parent
        model.appendBodyToJoint(parent, _body(masses[i], inertias[i], lengths[i] / 2),
                                pin.SE3.Identity())
        x = lengths[i]
    parent, x = root, -lengths[b] / 2
    for i in range(b - 1, -1, -1):
        parent = model.addJoint(parent, joint_model(types[i], True), _se3(x), f'joint_{i}')
        joints[i] = parent
        model.appendBodyToJoint(parent, _body(masses[i], inertias[i], -lengths[i] / 2),
                                pin.SE3.Identity())
        x = -lengths[i]
    return model, joints


def crba(model, joints, r):
    """Return pinocchio's joint-space inertia in the chain's order [xi_b; r_dot]."""
    data = model.createData()
    q = pin.neutral(model)
    order = [0, 1, 2]
    for k in sorted(joints):
        q[model.joints[joints[k]].idx_q] = r[k]
        order.append(model.joints[joints[k]].idx_v)
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    return M[np.ix_(order, order)]

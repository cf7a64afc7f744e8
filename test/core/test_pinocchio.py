"""
Cross-check the core against pinocchio on random planar chains.

The pinocchio model is a tree rooted at the base link's medial frame g_b (a
JointModelPlanar, q = [x, y, cos, sin], v = its LOCAL twist = xi_b) or, for a
fixed chain, at joint 1 placed at base_pose.  Links distal of the base hang on
JointModelRZ / JointModelPX joints whose frames are the links' f_i; links
proximal of the base hang on revolute/prismatic joints about -z / along -x
whose frames are their h_i, because there the tree runs from link k + 1 to link
k and f_{k+1} = h_k J(r_k) means h_k = f_{k+1} J(r_k)^-1.  Every f, g and h is an
operational frame.  Pinocchio's LOCAL frame velocities, frame placements and
LOCAL frame Jacobians must equal the core's body velocities, poses (moved to
the world by g_b's pose) and Jacobians.
"""

import numpy as np
from planar_kinematics.core.chain import Chain
import pytest

from support import reference_kinematics as ref

pin = pytest.importorskip('pinocchio')
from support.pinocchio_inertia import joint_model  # noqa: E402,I100 (pinocchio)

TOL = 1e-10


def _se3(x, y, theta=0.0):
    c, s = np.cos(theta), np.sin(theta)
    return pin.SE3(np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]),
                   np.array([x, y, 0.0]))


def build_model(desc):
    """
    Return (model, frame_ids, joint_ids): frame_ids[(name, i)] for name in f, g, h.

    joint_ids[k] is the pinocchio joint carrying the chain's joint k; its q and v
    are r_k and r_dot_k (no sign: the proximal joints' axes are negated instead).
    """
    lengths, types = desc['link_lengths'], desc['joint_types']
    N = len(lengths)
    model = pin.Model()
    frame_ids, joint_ids = {}, {}

    def add_frames(i, joint, offsets):
        for name, x in zip('fgh', offsets):
            frame = pin.Frame(f'{name}_{i}', joint, _se3(x, 0.0), pin.FrameType.OP_FRAME)
            frame_ids[(name, i)] = model.addFrame(frame)

    def add_distal(first, parent, x_of_h):
        # Joint k = link k - 1's h_k: the joint frame is f_{k+1} on the next link.
        for i in range(first, N):
            k = i - 1 if desc['base'] == 'mobile' else i
            parent = model.addJoint(parent, joint_model(types[k], False), _se3(x_of_h, 0.0),
                                    f'joint_{k}')
            joint_ids[k] = parent
            add_frames(i, parent, (0.0, lengths[i] / 2, lengths[i]))
            x_of_h = lengths[i]

    if desc['base'] == 'fixed':
        x, y, theta = desc['base_pose']
        joint = model.addJoint(0, joint_model(types[0], False), _se3(x, y, theta), 'joint_0')
        joint_ids[0] = joint
        add_frames(0, joint, (0.0, lengths[0] / 2, lengths[0]))
        add_distal(1, joint, lengths[0])
        return model, frame_ids, joint_ids
    b = desc['base_link']
    root = model.addJoint(0, pin.JointModelPlanar(), pin.SE3.Identity(), 'base')
    add_frames(b, root, (-lengths[b] / 2, 0.0, lengths[b] / 2))
    add_distal(b + 1, root, lengths[b] / 2)
    # Proximal links: joint k sits at f_{k+1}; its frame is h_k.
    parent, x_of_f = root, -lengths[b] / 2
    for i in range(b - 1, -1, -1):
        parent = model.addJoint(parent, joint_model(types[i], True), _se3(x_of_f, 0.0),
                                f'joint_{i}')
        joint_ids[i] = parent
        add_frames(i, parent, (-lengths[i], -lengths[i] / 2, 0.0))
        x_of_f = -lengths[i]
    return model, frame_ids, joint_ids


def _pin_vectors(model, desc, joint_ids, world_pose, r, r_dot, xi_b):
    """Return pinocchio (q, v) and the (nv, 3 + n or n) map from core rates to v."""
    q, v = np.zeros(model.nq), np.zeros(model.nv)
    mobile = desc['base'] == 'mobile'
    col0 = 3 if mobile else 0
    P = np.zeros((model.nv, col0 + len(r)))
    if mobile:
        x, y, theta = world_pose
        q[:4] = [x, y, np.cos(theta), np.sin(theta)]
        v[:3] = xi_b
        P[:3, :3] = np.eye(3)
    for k, joint in joint_ids.items():
        iq, iv = model.joints[joint].idx_q, model.joints[joint].idx_v
        q[iq], v[iv] = r[k], r_dot[k]
        P[iv, col0 + k] = 1.0
    return q, v, P


def _cases():
    cases = []
    for N in range(1, 9):
        for b in range(N):
            cases.append(('mobile', N, b, 7 * N + b))
        cases.append(('fixed', N, 0, 500 + N))
    return cases


@pytest.mark.parametrize('base, N, b, seed', _cases())
def test_core_matches_pinocchio(base, N, b, seed):
    rng = np.random.default_rng(seed)
    desc = ref.random_chain(rng, N, base, base_link=b)
    chain = Chain.from_description(**desc)
    model, frame_ids, joint_ids = build_model(desc)
    assert model.nv == chain.n_columns
    data = model.createData()
    world_pose = np.array([1.5, -0.7, 2.4])          # world pose of g_b (mobile)
    r = ref.random_joints(rng, desc['joint_types'])
    r_dot, xi_b = rng.normal(size=chain.n), rng.normal(size=3)
    q, v, P = _pin_vectors(model, desc, joint_ids, world_pose, r, r_dot, xi_b)
    pin.forwardKinematics(model, data, q, v)
    pin.updateFramePlacements(model, data)
    pin.computeJointJacobians(model, data, q)

    frames = chain.forward_kinematics(r)
    twists = chain.body_velocities(r, r_dot, xi_b)
    J = chain.jacobians(r)
    W = ref.mat(world_pose) if chain.mobile else np.eye(3)
    for (name, i), fid in frame_ids.items():
        where = f'{name}_{i}'
        # Placement: the planar part of oMf, and nothing out of the plane.
        oMf = data.oMf[fid]
        expected = W @ ref.mat(frames._asdict()[name][i])
        np.testing.assert_allclose(oMf.rotation[:2, :2], expected[:2, :2], atol=TOL,
                                   err_msg=where)
        np.testing.assert_allclose(oMf.translation[:2], expected[:2, 2], atol=TOL,
                                   err_msg=where)
        assert abs(oMf.translation[2]) < TOL
        # Body velocity = LOCAL frame velocity (v_x, v_y, omega_z).
        motion = pin.getFrameVelocity(model, data, fid, pin.LOCAL)
        np.testing.assert_allclose([motion.linear[0], motion.linear[1], motion.angular[2]],
                                   twists._asdict()[name][i], atol=TOL, err_msg=where)
        np.testing.assert_allclose([motion.linear[2], motion.angular[0], motion.angular[1]],
                                   0.0, atol=TOL)
        # Jacobian: LOCAL frame Jacobian rows (v_x, v_y, omega_z), columns mapped to v.
        # (pinocchio returns a 6-vector, not 6 x 1, when nv = 1.)
        J_pin = np.reshape(pin.getFrameJacobian(model, data, fid, pin.LOCAL),
                           (6, model.nv))[[0, 1, 5]]
        np.testing.assert_allclose(J_pin @ P, J._asdict()[name][i], atol=TOL, err_msg=where)

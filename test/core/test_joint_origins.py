"""
Chains whose joints lie anywhere in the plane (``joint_origins``, ``prismatic_angles``).

The readable formulation (Chain.compose_frames, Chain.jacobians) is held to
pinocchio's own URDF parser on a URDF written from the description: link i's
URDF frame is f_i, joint i's ``<origin>`` is P_i (xyz, rpy yaw), a prismatic
joint's ``<axis>`` is (cos a, sin a, 0), and g_i, h_i are operational frames at
(0, 0, phi_i)(l_i/2 or l_i, 0, 0) in f_i, with phi_i and l_i worked out here
from the origins.  The Jacobians are also held to finite differences of the
poses, and the fast kernels to the readable formulation.  Every body frame
kind, on such chains: its per-message path equals its batch path, its pose the
one written here from the composed frames, and xi_beta the finite difference
of that pose.
"""

import math

from hypothesis import given, strategies as st
import numpy as np
from planar_kinematics.core import se2
from planar_kinematics.core.body_frame import body_velocities, BodyFrame, UndefinedFrame
from planar_kinematics.core.chain import Chain
from planar_kinematics.core.covariance import linear_maps
from planar_kinematics.core.world import poses_in_beta
import pytest

from support import reference_kinematics as ref
from support.strategies import close, layouts, PROPERTY_SETTINGS

pin = pytest.importorskip('pinocchio')

TOL = 1e-9


def chain_urdf(desc):
    """Return a URDF string of a chain description with joint origins (fixed: root 'world')."""
    N = len(desc['link_names'])
    fixed = desc['base'] == 'fixed'
    parts = ['<?xml version="1.0"?>', '<robot name="chain">']
    parts += [f'<link name="link_{i}"/>' for i in range(N)]
    if fixed:
        parts.append('<link name="world"/>')

    def joint(k, parent, child, pose):
        kind = desc['joint_types'][k]
        if kind == 'revolute':
            axis = '0 0 1'
        else:
            a = desc['prismatic_angles'][k]
            axis = f'{math.cos(a)!r} {math.sin(a)!r} 0'
        x, y, theta = (float(v) for v in pose)
        parts.append(f'<joint name="joint_{k}" type="{kind}"><parent link="{parent}"/>'
                     f'<child link="{child}"/><origin xyz="{x!r} {y!r} 0" rpy="0 0 {theta!r}"/>'
                     f'<axis xyz="{axis}"/><limit lower="-100" upper="100" effort="1" '
                     'velocity="1"/></joint>')

    if fixed:
        joint(0, 'world', 'link_0', desc['base_pose'])
    for i in range(N - 1):
        joint(i + 1 if fixed else i, f'link_{i}', f'link_{i + 1}', desc['joint_origins'][i])
    parts.append('</robot>')
    return ''.join(parts)


def segment(desc, i):
    """Return (phi_i, l_i) from the origins: the joint-to-joint segment in f_i."""
    if i == len(desc['link_names']) - 1:
        return 0.0, desc['link_lengths'][-1]
    x, y, _ = desc['joint_origins'][i]
    return math.atan2(y, x), math.hypot(x, y)


def build_model(desc):
    """Return (model, {(name, i): frame id}) with f_i the URDF link frames, g_i, h_i added."""
    xml = chain_urdf(desc)
    if desc['base'] == 'mobile':
        model = pin.buildModelFromXML(xml, pin.JointModelPlanar())
    else:
        model = pin.buildModelFromXML(xml)
    frames = {}
    for i in range(len(desc['link_names'])):
        body = model.frames[model.getFrameId(f'link_{i}')]
        frames[('f', i)] = model.getFrameId(f'link_{i}')
        phi, length = segment(desc, i)
        for name, x in (('g', 0.5 * length), ('h', length)):
            along = pin.SE3(pin.utils.rpyToMatrix(0.0, 0.0, phi),
                            np.array([x * math.cos(phi), x * math.sin(phi), 0.0]))
            frame = pin.Frame(f'{name}_{i}', body.parentJoint, body.placement * along,
                              pin.FrameType.OP_FRAME)
            frames[(name, i)] = model.addFrame(frame)
    return model, frames


def planar(M6):
    """Return the rows (v_x, v_y, omega_z) of a 6-row LOCAL quantity."""
    return np.reshape(M6, (6, -1))[[0, 1, 5]]


def pinocchio_state(model, desc, frames, r, r_dot, xi_b, rng):
    """Return (data, M): pinocchio evaluated with g_b moving at xi_b; v = M [xi_b; r_dot]."""
    n = len(r)
    q, v = pin.neutral(model), np.zeros(model.nv)
    index = [(model.joints[model.getJointId(f'joint_{k}')].idx_q,
              model.joints[model.getJointId(f'joint_{k}')].idx_v) for k in range(n)]
    for k, (iq, _) in enumerate(index):
        q[iq] = r[k]
    mobile = desc['base'] == 'mobile'
    M = np.zeros((model.nv, n + (3 if mobile else 0)))
    col0 = 3 if mobile else 0
    for k, (_, iv) in enumerate(index):
        M[iv, col0 + k] = 1.0
    data = model.createData()
    if mobile:
        x, y, theta = rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-3, 3)
        q[:4] = [x, y, math.cos(theta), math.sin(theta)]
        # The planar root moves f_0; pick its twist so that g_b's LOCAL twist is xi_b.
        pin.computeJointJacobians(model, data, q)
        J_gb = planar(pin.getFrameJacobian(model, data, frames[('g', desc['base_link'])],
                                           pin.LOCAL))
        A_inv = np.linalg.inv(J_gb[:, :3])
        M[:3, :3] = A_inv
        M[:3, 3:] = -A_inv @ J_gb[:, 3:] @ M[3:, 3:]
    v = M @ (np.concatenate([xi_b, r_dot]) if mobile else r_dot)
    pin.forwardKinematics(model, data, q, v)
    pin.updateFramePlacements(model, data)
    pin.computeJointJacobians(model, data, q)
    return data, M


def pose_matrix(se3):
    """Return the planar 3x3 of a pinocchio SE3 that lies in the plane."""
    assert abs(se3.translation[2]) < TOL and abs(se3.rotation[2, 2] - 1.0) < TOL
    M = np.eye(3)
    M[:2, :2], M[:2, 2] = se3.rotation[:2, :2], se3.translation[:2]
    return M


@PROPERTY_SETTINGS
@given(layouts(max_links=8))
def test_readable_formulation_matches_pinocchio_urdf(case):
    desc, r, r_dot, xi_b = case
    chain = Chain.from_description(**desc)
    model, frame_ids = build_model(desc)
    data, M = pinocchio_state(model, desc, frame_ids, r, r_dot, xi_b,
                              np.random.default_rng(len(r)))
    poses, J = chain.compose_frames(r), chain.jacobians(r)
    rates = np.concatenate([xi_b, r_dot]) if chain.mobile else r_dot
    W = np.eye(3)
    if chain.mobile:
        W = pose_matrix(data.oMf[frame_ids[('g', chain.base_link)]])
    for (name, i), fid in frame_ids.items():
        where = f'{name}_{i}'
        expected = W @ ref.mat(poses._asdict()[name][i])
        np.testing.assert_allclose(pose_matrix(data.oMf[fid]), expected, atol=TOL,
                                   err_msg=where)
        J_pin = planar(pin.getFrameJacobian(model, data, fid, pin.LOCAL)) @ M
        np.testing.assert_allclose(J._asdict()[name][i], J_pin, atol=TOL, err_msg=where)
        motion = pin.getFrameVelocity(model, data, fid, pin.LOCAL).vector
        np.testing.assert_allclose(motion[[2, 3, 4]], 0.0, atol=TOL)
        np.testing.assert_allclose(J._asdict()[name][i] @ rates, motion[[0, 1, 5]], atol=TOL,
                                   err_msg=where)


@PROPERTY_SETTINGS
@given(layouts(max_links=8, min_links=2))
def test_jacobians_are_finite_differences_of_the_composed_poses(case):
    desc, r, _, _ = case
    chain = Chain.from_description(**desc)
    J = chain.jacobians(r)
    for k, name in enumerate('fgh'):
        def matrices(R, k=k):
            return ref.mat(chain.compose_frames(R)[k])
        shape = ref.body_fd(matrices, r)                      # (N, 3, n)
        col0 = 3 if chain.mobile else 0
        close(J[k][..., col0:], shape, 1e-6)
        if chain.mobile:
            base = ref.base_fd(lambda k=k: ref.mat(chain.compose_frames(r)[k]))
            close(J[k][..., :3], base, 1e-6)


@PROPERTY_SETTINGS
@given(layouts())
def test_kernels_equal_the_readable_formulation(case):
    desc, r, r_dot, xi_b = case
    chain = Chain.from_description(**desc)
    for fast, readable in zip(chain.forward_kinematics(r), chain.compose_frames(r)):
        close(fast, readable, 1e-9)
    rates = np.concatenate([xi_b, r_dot]) if chain.mobile else r_dot
    J = chain.jacobians(r)
    for fast, J_k in zip(chain.body_velocities(r, r_dot, xi_b), J):
        close(fast, J_k @ rates, 1e-9)
    e, z, theta, v, omega = chain.propagate(r.tolist(), r_dot.tolist(), xi_b.tolist())
    g = chain.compose_frames(r).g
    close(np.stack([np.real(z), np.imag(z), theta], axis=-1), g, 1e-9)
    close(np.stack([np.real(v), np.imag(v), omega], axis=-1), J.g @ rates, 1e-9)


def test_origins_validate_in_one_line_and_may_give_the_lengths():
    names, joints = ['a', 'b', 'c'], ['j1', 'j2']
    origins = [(0.3, 0.4, 0.1), (1.0, -1.0, 0.0)]
    derived = Chain.from_description(names, [0.25], joints, joint_origins=origins)
    np.testing.assert_array_equal(derived.link_lengths, [0.5, math.sqrt(2.0), 0.25])
    flat = Chain.from_description(names, [0.5, math.sqrt(2.0), 0.25], joints,
                                  joint_origins=np.ravel(origins))
    np.testing.assert_array_equal(flat.joint_origins, origins)
    with pytest.raises(ValueError, match=r'^chain.link_lengths\[1\] = 1.5 but '
                       r'chain.joint_origins\[1\] puts the next joint at 1.414'):
        Chain.from_description(names, [0.5, 1.5, 0.25], joints, joint_origins=origins)
    with pytest.raises(ValueError, match=r'^chain.joint_origins has shape \(1, 3\): a chain '
                       'of 3 links needs 2 poses'):
        Chain.from_description(names, [0.25], joints, joint_origins=origins[:1])
    coincident = Chain.from_description(names, [0.0, 1.0, 0.25], joints,
                                        joint_origins=[(0, 0, 0.1), (1, 0, 0)])
    np.testing.assert_array_equal(coincident.link_lengths, [0.0, 1.0, 0.25])
    with pytest.raises(ValueError, match=r'^chain.link_lengths\[2\] = 0.0: must be positive'):
        Chain.from_description(names, [0.0, 1.0, 0.0], joints,
                               joint_origins=[(0, 0, 0.1), (1, 0, 0)])
    with pytest.raises(ValueError, match=r'^chain.joint_origins\[1\] = \(1.0, nan, 0.0\): '
                       'must be finite'):
        Chain.from_description(names, [0.25], joints, joint_origins=[(1, 0, 0), (1, np.nan, 0)])
    with pytest.raises(ValueError, match=r'^chain.prismatic_angles has 1 values, expected 2'):
        Chain.from_description(names, [1, 1, 1], joints, prismatic_angles=[0.1])


def test_the_seeds_origins_given_explicitly_are_the_seeds_chain_bit_for_bit():
    rng = np.random.default_rng(3)
    for base in ('mobile', 'fixed'):
        desc = ref.random_chain(rng, 6, base)
        seeds = Chain.from_description(**desc)
        lengths = desc['link_lengths']
        explicit = Chain.from_description(
            **desc, joint_origins=[(x, 0.0, 0.0) for x in lengths[:-1]],
            prismatic_angles=np.zeros(seeds.n))
        r = ref.random_joints(rng, desc['joint_types'], size=(4,))
        r_dot = rng.normal(size=r.shape)
        xi_b = rng.normal(size=(4, 3))
        for method in ('compose_frames', 'forward_kinematics', 'jacobians'):
            for a, b in zip(getattr(seeds, method)(r), getattr(explicit, method)(r)):
                np.testing.assert_array_equal(a, b, err_msg=method)
        for a, b in zip(seeds.body_velocities(r, r_dot, xi_b),
                        explicit.body_velocities(r, r_dot, xi_b)):
            np.testing.assert_array_equal(a, b)
        assert seeds.propagate(r[0].tolist(), r_dot[0].tolist(), xi_b[0].tolist()) == \
            explicit.propagate(r[0].tolist(), r_dot[0].tolist(), xi_b[0].tolist())


def reference_beta(desc, chain, kind, link, point, r):
    """Return beta's pose (..., 3) written from the composed frames (None: no reference)."""
    frames = chain.compose_frames(r)
    N = chain.N
    if kind == 'link':
        return frames._asdict()[{'proximal': 'f', 'medial': 'g', 'distal': 'h'}[point]][
            ..., link, :]
    if kind == 'com_mean':
        w = np.asarray(desc['link_masses']) / np.sum(desc['link_masses'])
        return np.einsum('...ia,i->...a', frames.g, w)
    if kind == 'centered':
        if N % 2:
            return frames.g[..., N // 2, :]
        # The middle joint's frame f_k P_k, moved by half its value.
        k = N // 2 - 1
        j = k if chain.mobile else k + 1
        q = 0.5 * np.asarray(r)[..., j]
        if desc['joint_types'][j] == 'revolute':
            half = np.stack(np.broadcast_arrays(0.0 * q, 0.0 * q, q), axis=-1)
        else:
            a = desc['prismatic_angles'][j]
            half = np.stack([q * math.cos(a), q * math.sin(a), 0.0 * q], axis=-1)
        return se2.compose(se2.compose(frames.f[..., k, :], desc['joint_origins'][k]), half)
    return None


@PROPERTY_SETTINGS
@given(layouts(max_links=9), st.integers(0, 100))
def test_body_frames_on_joints_anywhere(case, pick):
    desc, r, r_dot, xi_b = case
    chain = Chain.from_description(**desc)
    kinds = [('link', point) for point in ('proximal', 'medial', 'distal')]
    for kind, point in kinds + [('centered', ''), ('com_mean', ''), ('principal_axes', '')]:
        check_body_frame(desc, chain, r, r_dot, xi_b, kind, pick % chain.N, point or 'medial')


@pytest.mark.parametrize('base', ['mobile', 'fixed'])
@pytest.mark.parametrize('middle', ['revolute', 'prismatic'])
def test_centered_frame_of_an_even_chain_is_its_middle_joint_frame(base, middle):
    rng = np.random.default_rng(5)
    desc = ref.random_chain(rng, 4, base, all_types='revolute', base_link=1)
    desc['joint_types'][1 if base == 'mobile' else 2] = middle
    desc['joint_origins'] = np.array([(0.3, 0.2, 0.4), (0.5, -0.6, -1.1), (0.2, 0.7, 2.0)])
    desc['link_lengths'] = [desc['link_lengths'][-1]]
    desc['prismatic_angles'] = rng.uniform(-3, 3, len(desc['joint_names']))
    r = ref.random_joints(rng, desc['joint_types'])
    chain = Chain.from_description(**desc)
    desc['link_lengths'] = chain.link_lengths
    desc['link_masses'] = chain.link_masses
    check_body_frame(desc, chain, r, rng.normal(size=chain.n), rng.normal(size=3),
                     'centered', 0, 'medial')


def check_body_frame(desc, chain, r, r_dot, xi_b, kind, link, point):
    """Hold one body frame's paths to each other, to its reference pose and to differences."""
    body_frame = BodyFrame.from_description(chain, kind, link=link, point=point)
    try:
        state = body_frame.state(r.tolist(), r_dot.tolist(), xi_b.tolist())
    except UndefinedFrame:
        return
    links, xi_beta = body_velocities(body_frame, r, r_dot, xi_b)
    rates = np.concatenate([xi_b, r_dot]) if chain.mobile else r_dot
    J = chain.jacobians(r)
    for name, fast, J_k in zip(('proximal', 'medial', 'distal'), links, J):
        close(fast, J_k @ rates, 1e-9)
        close(np.array(state.twists(name)), fast, 1e-9)
        close(state.twist_array(name), fast, 1e-9)
    close(np.array(state.beta_twist()), xi_beta, 1e-9)
    beta = body_frame.beta(r)
    close(np.array(state.beta_pose()), beta, 1e-9)
    expected = reference_beta(desc, chain, kind, link, point, r)
    if expected is not None:
        close(beta, expected, 1e-9)
    # xi_beta: the body velocity of beta(r) (moved by g_b when mobile), by differences.
    shape = ref.body_fd(lambda R: ref.mat(body_frame.beta(R)), r) if chain.n else 0.0
    expected_xi = np.zeros(3) if not chain.n else shape @ r_dot
    if chain.mobile:
        expected_xi = expected_xi + ref.Ad_inv_of(ref.mat(beta), xi_b)
    close(xi_beta, expected_xi, 1e-6)
    # Poses in beta and the linear maps (Jacobians and covariances) of the state.
    in_beta = poses_in_beta(body_frame, r)
    for fast, slow in zip(state.poses_in_beta(), in_beta):
        close(np.array(fast), slow, 1e-9)
    for k, name in enumerate('fgh'):
        p = chain.compose_frames(r)[k]
        relative = se2.relative(p, beta[None, :])
        close(in_beta[k], relative, 1e-9)
    maps = linear_maps(body_frame, state)
    for A, J_k in zip(maps.links, J):
        close(A, J_k, 1e-9)
    close(maps.beta @ rates, xi_beta, 1e-9)

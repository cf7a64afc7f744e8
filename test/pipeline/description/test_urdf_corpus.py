"""
Public URDFs as published: every twist under a URDF frame's name is pinocchio's.

The files under test/data/urdf are kept unedited, with their source in SOURCES.
Each planar one is read by the node's pipeline (``chain.description: urdf``) and
by pinocchio's own URDF parser; at random joint positions and rates (and, for a
mobile chain, a random body twist) the twist published on
``link_twists/<URDF link>`` is held to pinocchio's LOCAL frame velocity of that
link, all six components, to 1e-9.  The non-planar ones are refused in one line,
the reason first.
"""

from pathlib import Path

import re

import numpy as np
from planar_kinematics.pipeline.config.parameters import build_config
from planar_kinematics.pipeline.description.urdf import chain_description
from planar_kinematics.pipeline.runtime.update import Pipeline, PUBLISHED
import pytest
from support import urdf_oracle

DATA = Path(__file__).resolve().parents[2] / 'data' / 'urdf'
# File -> the bases it is read with: fixed (the root is the ground) and mobile (the root
# is link 1, free to move), also for arms whose first joint sits at the root's origin (a
# link of length 0, as the cart of the cart-pole whose pole pivots at the cart's origin).
PLANAR = {
    'bullet_cartpole.urdf': ('fixed', 'mobile'),
    'drake_double_pendulum.urdf': ('fixed', 'mobile'),
    'drake_pendulum.urdf': ('fixed', 'mobile'),
    'erd_asr_twodofs.urdf': ('fixed', 'mobile'),
    'erd_double_pendulum.urdf': ('fixed', 'mobile'),
    'erd_double_pendulum_continuous.urdf': ('fixed', 'mobile'),
    'erd_double_pendulum_simple.urdf': ('fixed', 'mobile'),
    'guozia_scara.urdf': ('fixed', 'mobile'),
    'kunal_rrbot.urdf': ('fixed', 'mobile'),
    'rbe500_scara.urdf': ('fixed', 'mobile'),
    'slither_snake.urdf': ('fixed', 'mobile'),
    'sorydi3_theta_theta.urdf': ('fixed', 'mobile'),
    'trep_rrbot.urdf': ('fixed', 'mobile'),
}
REFUSED = {
    'nonplanar_marneneha_snake.urdf':
        r"^joint 'joint2': continuous axis \(0.0, 0.0, 1.0\) is not parallel to joint "
        r"'joint1''s: not planar",
    'nonplanar_calipso_snake.urdf':
        r"^joint 'rotary2__JOINT': revolute axis \(0.0, 1.0, 0.0\) is not parallel",
    'nonplanar_fszkudlarek_snake.urdf':
        r"^link 'motor_with_onshape_mounting' branches: joints 'revolute_1', 'inner_pad_1', "
        r"'outer_pad_1' each lead to movable joints",
    'nonplanar_gripper_mimic.urdf': r"^link 'base' branches",
    # rpy="1.57 0 0" is not pi/2: its prismatic joint leaves the plane by 0.046 degrees.
    'sorydi3_theta_rho.urdf': r"^joint 'd2': prismatic axis \(0.0, 0.0, 1.0\) is neither in "
                              'the plane nor along its axis',
}


def test_the_corpus_is_every_file_kept():
    files = sorted(p.name for p in DATA.glob('*.urdf'))
    assert files == sorted(set(PLANAR) | set(REFUSED))
    sources = (DATA / 'SOURCES').read_text()
    for name in files:
        assert f'\n{name}\n  repository: https://github.com/' in sources, name
    repositories = {line.split('/')[3] + '/' + line.split('/')[4] for line in
                    sources.splitlines() if line.startswith('  repository:')}
    planar = {block.split('\n')[1] for block in sources.split('\n\n')
              if block.split('\n')[0] in PLANAR}
    assert len(PLANAR) >= 12 and len(planar) >= 8 and len(repositories) >= 8


def _config(text, base, **extra):
    return build_config({'chain.description': 'urdf', 'robot_description': text,
                         'chain.base': base, 'publish.frames': ['proximal'],
                         'body_frame.type': 'link', 'body_frame.point': 'proximal', **extra})


def _random_state(model, rng):
    names = urdf_oracle.movable_joints(model)
    q = {name: float(rng.uniform(-np.pi, np.pi)) for name in names}
    v = {name: float(rng.uniform(-2.0, 2.0)) for name in names}
    return names, q, v


@pytest.mark.parametrize('name, base', [(name, base) for name in sorted(PLANAR)
                                        for base in PLANAR[name]])
def test_every_published_urdf_frame_twist_is_pinocchios(name, base):
    data = (DATA / name).read_bytes()
    text = data.decode('utf-8')
    link = chain_description(data, base).link_names[0]
    config = _config(text, base, **{'body_frame.link': link})
    model = urdf_oracle.model(data, base == 'mobile')
    rng = np.random.default_rng(abs(hash((name, base))) % 2 ** 32)
    for k in range(5):
        names, q, v = _random_state(model, rng)
        pipeline = Pipeline(config)
        if base == 'mobile':
            pipeline.body_twist(1.0, rng.uniform(-1.0, 1.0, 3).tolist())
        update = pipeline.joint_state(1.0, names, [q[n] for n in names],
                                      [v[n] for n in names])
        assert update.outcome == PUBLISHED, update.reason
        ours = dict(zip(config.chain.link_names, update.links.f))
        root = ours[config.chain.link_names[0]] if base == 'mobile' else None
        theirs = urdf_oracle.frame_velocities(model, q, v, list(ours), root)
        for frame, twist in ours.items():
            assert len(twist) == 6
            assert np.allclose(twist, theirs[frame], rtol=0.0, atol=1e-9), (frame, k)


@pytest.mark.parametrize('name', sorted(REFUSED))
def test_non_planar_descriptions_are_refused_in_one_line(name):
    text = (DATA / name).read_bytes().decode('utf-8')
    for base in ('fixed', 'mobile'):
        with pytest.raises(ValueError, match=r'^robot_description \(parameter\): ') as error:
            build_config({'chain.description': 'urdf', 'robot_description': text,
                          'chain.base': base})
        message = str(error.value)
        assert '\n' not in message
        pattern = REFUSED[name]
        if not pattern.startswith(r'^robot_description'):
            pattern = r'^robot_description \(parameter\): ' + pattern[1:]
        assert re.match(pattern, message), message


def _matrix(translation, quaternion):
    x, y, z, w = quaternion
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    M = np.eye(4)
    M[:3, :3], M[:3, 3] = R, translation
    return M


@pytest.mark.parametrize('name', ['trep_rrbot.urdf', 'erd_double_pendulum.urdf',
                                  'slither_snake.urdf'])
def test_tf_to_the_urdf_root_carries_robot_state_publishers_tree_in_3d(name):
    """
    Check that beta -> the URDF root on /tf carries robot_state_publisher's tree.

    Then the URDF's own root -> link (pinocchio, as robot_state_publisher composes
    it) lands each URDF frame where the node puts it.  These files swing about y
    or x, or lie along -y: the plane is tilted against the root's axes, so the
    transform has a height and a roll or pitch.
    """
    from builtin_interfaces.msg import Time
    from planar_kinematics.pipeline.description.urdf_frames import frame_pose
    from planar_kinematics.ros import messages
    data = (DATA / name).read_bytes()
    description = chain_description(data, 'mobile')
    root = description.root_frame.name
    config = build_config({'chain.description': 'urdf', 'robot_description': data.decode(),
                           'tf.enabled': True, 'tf.links': root,
                           'publish.frames': ['proximal'], 'body_frame.type': 'link',
                           'body_frame.link': description.link_names[0]})
    model = urdf_oracle.model(data, False)
    rng = np.random.default_rng(7)
    names, q, v = _random_state(model, rng)
    pipeline = Pipeline(config)
    pipeline.body_twist(1.0, [0.1, 0.2, 0.3])
    update = pipeline.joint_state(1.0, names, [q[n] for n in names], [v[n] for n in names])
    assert update.outcome == PUBLISHED
    message = messages.fill_tf(messages.tf_output(config), Time(sec=1), None, update.poses)
    (transform,) = message.transforms
    assert (transform.header.frame_id, transform.child_frame_id) == ('body', root)
    t, r = transform.transform.translation, transform.transform.rotation
    beta_root = _matrix((t.x, t.y, t.z), (r.x, r.y, r.z, r.w))
    placements = urdf_oracle.placements(model, q, config.chain.link_names)
    for k, frame in enumerate(description.frames):
        ours = _matrix(*frame_pose(frame, update.poses.f[k]))
        assert np.allclose(beta_root @ placements[frame.name], ours, rtol=0, atol=1e-12)


@pytest.mark.parametrize('name', ['erd_double_pendulum.urdf', 'trep_rrbot.urdf',
                                  'drake_double_pendulum.urdf'])
def test_urdf_frame_jacobians_and_covariances_are_pinocchios(name):
    """
    Check jacobians/<URDF link> and its twist's covariance against pinocchio.

    Six rows: pinocchio's LOCAL frame Jacobian, its columns per the chain's alpha
    (a joint turning the other way negated); the covariance of its twist is
    J diag(joint_states.velocity_variance) J^T.
    """
    data = (DATA / name).read_bytes()
    variance = [0.01, 0.04]
    config = _config(data.decode(), 'fixed', **{
        'body_frame.link': chain_description(data, 'fixed').link_names[0],
        'publish.jacobians': True, 'twist.covariance': True,
        'joint_states.velocity_variance': variance})
    model = urdf_oracle.model(data, False)
    names, q, v = _random_state(model, np.random.default_rng(11))
    update = Pipeline(config).joint_state(1.0, names, [q[n] for n in names],
                                          [v[n] for n in names])
    assert update.outcome == PUBLISHED, update.reason
    links = list(config.chain.link_names)
    theirs, column = urdf_oracle.frame_jacobians(model, q, links)
    J_links = update.world.jacobians[0].f            # (N, 6, n)
    signs = np.array(config.description.joint_signs or [1.0] * config.chain.n)
    for k, link in enumerate(links):
        J = theirs[link][:, [column[j] for j in config.chain.joint_names]] * signs
        assert np.allclose(J_links[k], J, rtol=0.0, atol=1e-12), link
        sigma = update.covariances.sigma_links.f[k]
        assert np.allclose(sigma, J @ np.diag(variance) @ J.T, rtol=0.0, atol=1e-12), link


@pytest.mark.parametrize('name', ['erd_double_pendulum.urdf', 'trep_rrbot.urdf',
                                  'rbe500_scara.urdf'])
def test_a_fixed_chain_hangs_beta_under_the_urdf_root_on_tf(name):
    """
    Check that /tf's URDF root -> beta puts every URDF frame where pinocchio does.

    A fixed chain's URDF root is robot_state_publisher's ground: the node publishes
    root -> beta (3-D) and, under beta, only the chain's own frames.  Composed with
    the node's pose of each URDF frame in beta it gives pinocchio's root -> link.
    """
    from builtin_interfaces.msg import Time
    from planar_kinematics.pipeline.description.urdf_frames import frame_pose
    from planar_kinematics.ros import messages
    data = (DATA / name).read_bytes()
    description = chain_description(data, 'fixed')
    root = description.root_frame.name
    config = build_config({'chain.description': 'urdf', 'robot_description': data.decode(),
                           'chain.base': 'fixed', 'tf.enabled': True, 'tf.links': root,
                           'publish.frames': ['proximal', 'medial'],
                           'body_frame.type': 'link', 'body_frame.point': 'proximal',
                           'body_frame.link': description.link_names[-1],
                           'chain.base_pose': [0.3, -0.2, 0.7]})
    model = urdf_oracle.model(data, False)
    names, q, v = _random_state(model, np.random.default_rng(13))
    update = Pipeline(config).joint_state(1.0, names, [q[n] for n in names],
                                          [v[n] for n in names])
    assert update.outcome == PUBLISHED, update.reason
    message = messages.fill_tf(messages.tf_output(config), Time(sec=1), None, update.poses,
                               update.ground)
    ground, *links = message.transforms
    assert (ground.header.frame_id, ground.child_frame_id) == (root, 'body')
    assert {t.child_frame_id for t in links} == {f'{n}_medial' for n in config.chain.link_names
                                                 if config.description.urdf.end_length_known
                                                 or n != config.chain.link_names[-1]}
    t, r = ground.transform.translation, ground.transform.rotation
    root_beta = _matrix((t.x, t.y, t.z), (r.x, r.y, r.z, r.w))
    placements = urdf_oracle.placements(model, q, config.chain.link_names)
    for k, frame in enumerate(description.frames):
        ours = root_beta @ _matrix(*frame_pose(frame, update.poses.f[k]))
        assert np.allclose(ours, placements[frame.name], rtol=0, atol=1e-12), frame.name

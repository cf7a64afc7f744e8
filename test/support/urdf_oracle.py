"""
pinocchio as the reference for the URDF frames' twists: its own URDF parser and frame velocities.

Every joint value is given as URDF means it (q of the URDF, before any sign of
the chain); mimic joints are set from their leaders here, as robot_state_publisher
does.  A mobile chain's root gets a free-flyer whose velocity, in the root's
own frame, is what the node says of the root's URDF frame.
"""

import numpy as np

pin = None


def _pinocchio():
    global pin
    if pin is None:
        import pinocchio
        pin = pinocchio
    return pin


def model(text, mobile):
    """Return pinocchio's model of a URDF (a free-flyer root when mobile)."""
    pin = _pinocchio()
    data = text.decode('utf-8') if isinstance(text, bytes) else text
    if mobile:
        return pin.buildModelFromXML(data, pin.JointModelFreeFlyer())
    return pin.buildModelFromXML(data)


def frame_velocities(model, q_urdf, v_urdf, names, root_twist=None):
    """
    Return {frame name: (v_x, v_y, v_z, w_x, w_y, w_z)} of each named link frame, LOCAL.

    :param q_urdf: joint name -> position (every movable joint of the model)
    :param v_urdf: joint name -> velocity
    :param root_twist: mobile: the root's 6-D body twist (linear, angular)
    """
    pin = _pinocchio()
    data = model.createData()
    q, v = configuration(model, q_urdf), np.zeros(model.nv)
    for j in range(1, model.njoints):
        joint, name = model.joints[j], model.names[j]
        if name == 'root_joint':
            v[joint.idx_v:joint.idx_v + 6] = root_twist
        else:
            v[joint.idx_v] = v_urdf[name]
    pin.forwardKinematics(model, data, q, v)
    pin.updateFramePlacements(model, data)
    out = {}
    for name in names:
        motion = pin.getFrameVelocity(model, data, model.getFrameId(name), pin.LOCAL)
        out[name] = tuple(motion.linear) + tuple(motion.angular)
    return out


def movable_joints(model):
    """Return the names of the model's movable joints (not the free-flyer)."""
    return [model.names[j] for j in range(1, model.njoints) if model.names[j] != 'root_joint']


def placements(model, q_urdf, names):
    """Return {link name: 4 x 4 pose in the root link} at URDF joint positions (fixed root)."""
    pin = _pinocchio()
    data = model.createData()
    pin.framesForwardKinematics(model, data, configuration(model, q_urdf))
    return {name: data.oMf[model.getFrameId(name)].homogeneous for name in names}


def frame_jacobians(model, q_urdf, names):
    """Return {link name: its LOCAL frame Jacobian (6, nv)} and the joints' velocity indices."""
    pin = _pinocchio()
    data = model.createData()
    pin.computeJointJacobians(model, data, configuration(model, q_urdf))
    pin.updateFramePlacements(model, data)
    out = {name: pin.getFrameJacobian(model, data, model.getFrameId(name), pin.LOCAL)
           for name in names}
    columns = {model.names[j]: model.joints[j].idx_v for j in range(1, model.njoints)}
    return out, columns


def configuration(model, q_urdf):
    """Return pinocchio's q of URDF joint positions by name (continuous: cos, sin)."""
    q = _pinocchio().neutral(model)
    for j in range(1, model.njoints):
        joint, name = model.joints[j], model.names[j]
        if name == 'root_joint':
            continue
        if joint.nq == 2:
            q[joint.idx_q:joint.idx_q + 2] = np.cos(q_urdf[name]), np.sin(q_urdf[name])
        else:
            q[joint.idx_q] = q_urdf[name]
    return q

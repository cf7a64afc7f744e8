"""
The latest joint values and body twist, checked message by message.

Pure Python/numpy, shared by the node and the bag tool so that both answer the
same input stream the same way.  A message that is bad in any way is dropped
whole and the reason returned; the state is then as if it never arrived.
Times are seconds (a message's stamp, or the receiver's clock where the stamp
is zero).
"""

import math

import numpy as np


class Dropped(str):
    """Why a message was dropped: the text, with a ``kind`` for throttling warnings."""

    def __new__(cls, kind, text):
        reason = super().__new__(cls, text)
        reason.kind = kind
        return reason


class InputTracker:
    """Latest r, r_dot and xi of one chain, with velocity estimation and staleness."""

    def __init__(self, config, previous=None):
        """
        Start empty, or carry over what ``previous`` knew of same-named joints.

        :param config: :class:`~planar_kinematics.parameters.Config`
        :param previous: an :class:`InputTracker` of an earlier config, or None
        """
        self.config = config
        names = config.chain.joint_names
        self.joint_index = {name: j for j, name in enumerate(names)}
        n = len(names)
        self.r = np.zeros(n)
        self.r_dot = np.zeros(n)
        self.has_r = np.zeros(n, dtype=bool)
        self.has_r_dot = np.zeros(n, dtype=bool)
        self.stamp = np.full(n, -math.inf)
        self.xi = None
        self.xi_time = None
        self.complete = n == 0
        self._saved = None
        if previous is not None:
            for name, j in self.joint_index.items():
                k = previous.joint_index.get(name)
                if k is not None:
                    self.r[j], self.r_dot[j] = previous.r[k], previous.r_dot[k]
                    self.has_r[j], self.has_r_dot[j] = previous.has_r[k], previous.has_r_dot[k]
                    self.stamp[j] = previous.stamp[k]
            self.xi, self.xi_time = previous.xi, previous.xi_time
            self.complete = bool(self.has_r.all() and self.has_r_dot.all())

    def joint_state(self, t, names, positions, velocities):
        """
        Take one JointState; return None, or the reason it was dropped.

        Names not in the chain are ignored.  Without a velocity array the rate
        is estimated from this and the previous stamped position of each joint
        (when joint_states.estimate_velocity), or taken as zero.

        :param t: the message's time in seconds
        :param names: joint names
        :param positions: one per name
        :param velocities: one per name, or empty
        """
        if len(positions) != len(names):
            return Dropped('positions', f'{len(names)} names but {len(positions)} positions: '
                                        'name/position length mismatch')
        if len(velocities) not in (0, len(names)):
            return Dropped('velocities', f'{len(names)} names but {len(velocities)} velocities')
        if len(set(names)) != len(names):
            duplicates = sorted({name for name in names if names.count(name) > 1})
            return Dropped('duplicates', f'duplicate joint names {duplicates}')
        chain_joints = [(self.joint_index[name], k) for k, name in enumerate(names)
                        if name in self.joint_index]
        if not chain_joints:
            return None
        j, k = (np.array(a, dtype=int) for a in zip(*chain_joints))
        r = np.asarray(positions, dtype=float)[k]
        if not np.all(np.isfinite(r)):
            bad = [names[kk] for kk, value in zip(k, r) if not math.isfinite(value)]
            return Dropped('position', f'non-finite position of {bad}')
        if len(velocities):
            r_dot = np.asarray(velocities, dtype=float)[k]
            if not np.all(np.isfinite(r_dot)):
                bad = [names[kk] for kk, value in zip(k, r_dot) if not math.isfinite(value)]
                return Dropped('velocity', f'non-finite velocity of {bad}')
            has_r_dot = np.ones(len(j), dtype=bool)
        elif self.config.estimate_velocity:
            dt = t - self.stamp[j]
            known = self.has_r[j]
            if np.any(known & (dt <= 0.0)):
                bad = [names[kk] for kk, ok in zip(k, known & (dt <= 0.0)) if ok]
                return Dropped('stamp', f'stamp {t:.9f} s is not after the previous one of '
                                        f'{bad}: cannot estimate velocity')
            with np.errstate(over='ignore'):
                r_dot = np.where(known, (r - self.r[j]) / np.where(known, dt, 1.0), 0.0)
            if not np.all(np.isfinite(r_dot)):
                bad = [names[kk] for kk, value in zip(k, r_dot) if not math.isfinite(value)]
                return Dropped('velocity', f'estimated velocity of {bad} overflows')
            has_r_dot = known
        else:
            r_dot = np.zeros(len(j))
            has_r_dot = np.ones(len(j), dtype=bool)
        self._saved = (self.r.copy(), self.r_dot.copy(), self.has_r.copy(),
                       self.has_r_dot.copy(), self.stamp.copy(), self.complete)
        self.r[j], self.stamp[j], self.has_r[j] = r, t, True
        self.r_dot[j] = r_dot
        self.has_r_dot[j] |= has_r_dot
        if not self.complete:
            self.complete = bool(self.has_r.all() and self.has_r_dot.all())
        return None

    def rollback(self):
        """Undo the last accepted joint state (its result was unusable): drop it whole."""
        if self._saved is not None:
            (self.r, self.r_dot, self.has_r, self.has_r_dot, self.stamp,
             self.complete) = self._saved
            self._saved = None

    def missing(self):
        """Return the chain joints that still lack a position or a velocity."""
        return [name for name, j in self.joint_index.items()
                if not (self.has_r[j] and self.has_r_dot[j])]

    def body_twist(self, t, xi):
        """
        Take one body twist (v_x, v_y, omega); return None or why it was dropped.

        :param t: the message's time in seconds
        :param xi: three numbers
        """
        if not all(math.isfinite(v) for v in xi):
            return Dropped('twist', f'non-finite component in {tuple(xi)}; the previous '
                                    'twist stays in use')
        self.xi = np.array(xi, dtype=float)
        self.xi_time = t
        return None

    def twist_at(self, t):
        """Return the twist to use at time t, or None when there is no fresh one."""
        if self.xi is not None and abs(t - self.xi_time) <= self.config.twist_timeout:
            return self.xi
        if self.config.assume_zero:
            return np.zeros(3)
        return None

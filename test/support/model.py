"""
The core objects of one parameter set, built by hand: the tests' one Model.

:class:`Model` maps flat node parameters (``'chain.link_lengths'`` and so on)
onto ``Chain.from_description`` / ``BodyFrame.from_description`` directly, not
through the node's parameter code, with the node's defaults; it is built from a
dict (:meth:`Model.from_params`, the node tests) or from a params file
(:meth:`Model.from_file`, the demo, tool and install tests).  It also names the
output topics and frame ids the node should use.  Also here: reading flat
``/**`` params files, and the tests' one writer of params files.
"""

import os
from pathlib import Path

from planar_kinematics.core.body_frame import BodyFrame
from planar_kinematics.core.chain import Chain
from support.oracles import expected_core, POINTS
import yaml

REPO = Path(__file__).resolve().parents[2]
CONFIG_DIR = str(REPO / 'config')


class Model:
    """The core's chain and body frame of one parameter set, and the node's output topics."""

    def __init__(self, params):
        self.params = dict(params)
        p = self.params
        joint_types = p.get('chain.joint_types') or None
        masses = p.get('chain.link_masses') or None
        self.chain = Chain.from_description(
            link_names=list(p['chain.link_names']),
            link_lengths=list(p['chain.link_lengths']),
            joint_names=list(p['chain.joint_names']),
            joint_types=None if joint_types is None else list(joint_types),
            link_masses=None if masses is None else list(masses),
            base=p.get('chain.base', 'mobile'),
            base_link=p.get('chain.base_link') or None,
            base_pose=list(p.get('chain.base_pose', [0.0, 0.0, 0.0])))
        self.body_frame = BodyFrame.from_description(
            self.chain, kind=p.get('body_frame.type', 'com_mean'),
            link=p.get('body_frame.link', ''), point=p.get('body_frame.point', 'medial'),
            offset=list(p.get('body_frame.offset', [0.0, 0.0, 0.0])))
        self.link_names = list(p['chain.link_names'])
        self.joint_names = list(p['chain.joint_names'])
        self.mobile = p.get('chain.base', 'mobile') == 'mobile'
        self.frames = list(p.get('publish.frames', ['medial']))
        self.prefix = p.get('frame_prefix', '')
        self.body_name = p.get('body_frame.name', 'body')
        self.input_frame = p.get('twist.input_frame', 'base')
        self.timeout = p.get('twist.timeout', 0.5)

    @classmethod
    def from_params(cls, params):
        """Return the model of a dict of flat node parameters."""
        return cls(params)

    @classmethod
    def from_file(cls, path):
        """Return the model of the ``/**`` parameters of a params file."""
        return cls(read_params_file(path))

    def link_frames(self):
        """Return (topic, frame_id, point, link index) of every link twist topic."""
        out = []
        # With chain.description urdf the URDF link's name is its own frame (proximal)
        # and the chain's frames are <link>_medial and <link>_distal.
        urdf = self.params.get('chain.description') == 'urdf'
        for point in self.frames:
            for i, name in enumerate(self.link_names):
                if urdf:
                    frame = name if point == 'proximal' else f'{name}_{point}'
                else:
                    frame = name if point == 'medial' else f'{name}_{point}'
                out.append((f'link_twists/{frame}', self.prefix + frame, point, i))
        return out

    def topics(self):
        """Return every twist output topic (relative names)."""
        return [t for t, _, _, _ in self.link_frames()] + ['body_frame/twist']

    def frame_ids(self):
        """Return topic -> expected header.frame_id (relative topic names)."""
        ids = {t: f for t, f, _, _ in self.link_frames()}
        ids['body_frame/twist'] = self.prefix + self.body_name
        return ids

    def topic_table(self):
        """Return absolute topic -> (frame id, point index or None, link index or None)."""
        out = {f'/{t}': (f, POINTS.index(point), i) for t, f, point, i in self.link_frames()}
        out['/body_frame/twist'] = (self.prefix + self.body_name, None, None)
        return out

    def expected(self, r, r_dot, xi=None):
        """Return absolute topic -> (v_x, v_y, omega) from the core's body_velocities."""
        return {f'/{topic}': v for topic, v in expected_core(self, r, r_dot, xi).items()}


def model(params):
    """Return the :class:`Model` of a dict of flat node parameters."""
    return Model.from_params(params)


def _flatten(tree, prefix=''):
    flat = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            flat.update(_flatten(value, f'{prefix}{key}.'))
        else:
            flat[f'{prefix}{key}'] = value
    return flat


def read_params_file(path):
    """Return the flat ``/**`` parameters of a params file."""
    with open(path, encoding='utf-8') as stream:
        document = yaml.safe_load(stream)
    return _flatten(document['/**']['ros__parameters'])


def read_config(name):
    """Return the flat ``/**`` parameters of config/<name>."""
    return read_params_file(os.path.join(CONFIG_DIR, name))


def write_params(path, params, key='/**', then=()):
    """
    Write a params file with flat dotted parameters under one node key; return its path.

    :param then: further ``(key, params)`` sections, written after the first in
        order; a key may come again (rcl applies a node's sections in turn), which
        one YAML mapping could not hold.
    """
    with open(path, 'w', encoding='utf-8') as stream:
        for section_key, section in [(key, params), *then]:
            yaml.safe_dump({section_key: {'ros__parameters': _nest(section)}}, stream)
    return str(path)


def _nest(params):
    tree = {}
    for name, value in params.items():
        node = tree
        *parents, leaf = name.split('.')
        for part in parents:
            node = node.setdefault(part, {})
        node[leaf] = value
    return tree

"""
Where the offline layer tells a refusal from a bug: a bag's conversion, a bag's metadata.

A conversion task never raises: what the package refuses is the bag's one error line, and
anything else (a bare ValueError from a bug) is a line naming the exception's type.
A bag's metadata that PyYAML cannot build is no recording of parameters, as an
unreadable one is.
"""

import argparse

from planar_kinematics.offline import convert, recorded
from planar_kinematics.offline.bags import BagError
from planar_kinematics.offline.convert import run_task, Target
import pytest
from support.tools import CONFIG

OPTIONS = argparse.Namespace(joint_states='/joint_states', body_twist='/body_twist',
                             storage='mcap', progress=False)


@pytest.mark.parametrize('error, line', [
    (BagError('in.mcap: not a readable rosbag2'), 'in.mcap: not a readable rosbag2'),
    (ValueError('operands could not be broadcast'),
     'in.mcap: ValueError: operands could not be broadcast')], ids=['refusal', 'bug'])
def test_a_conversion_says_a_refusal_plainly_and_names_a_bug(tmp_path, monkeypatch, error, line):
    def failing(*args, **kwargs):
        raise error
    monkeypatch.setattr(convert, 'convert', failing)
    result = run_task(str(CONFIG / 'three_link_swimmer.yaml'), 'in.mcap',
                      Target(tmp_path / 'out', None), OPTIONS)
    assert result.error == f'planar_kinematics_bag: error: {line}'


@pytest.mark.parametrize('text', [b'\xff\xfe', b'rosbag2_bagfile_information: 2020-13-45\n',
                                  b'rosbag2_bagfile_information:\n  custom_data:\n'
                                  b'    planar_kinematics/parameters: "a: !!float soon"\n'],
                         ids=['bytes', 'date', 'tag'])
def test_metadata_yaml_cannot_build_is_no_recording(tmp_path, text):
    (tmp_path / 'metadata.yaml').write_bytes(text)
    assert recorded.recorded(tmp_path) is None

"""
tf2_msgs built from interfaces/: the type hash of Jazzy's, and the build script.

A real RViz or tf2 on the same network only matches a /tf publisher whose
type hash is Jazzy's, so the hash rclpy reports for our TFMessage publisher
must be the one Jazzy's tf2_msgs has (the constant below, from a Jazzy
install's ``share/tf2_msgs/msg/TFMessage.json``).
"""

import json
import os
import shutil
import subprocess
import sys
import time

import pytest
import rclpy
from rclpy.context import Context
from support.tools import REPO, ros_env

JAZZY_TF_MESSAGE_HASH = \
    'RIHS01_e369d0f05a23ae52508854b66f6aa0437f3449d652e8cbf22d5abe85d020f087'
BUILD = os.path.join(REPO, 'interfaces', 'build.py')


def test_tf_message_type_hash_is_jazzys():
    from tf2_msgs.msg import TFMessage
    context = Context()
    rclpy.init(context=context)
    try:
        node = rclpy.create_node('tf2_msgs_hash_probe', context=context)
        node.create_publisher(TFMessage, '/tf', 10)
        deadline = time.monotonic() + 5.0
        infos = []
        while not infos and time.monotonic() < deadline:
            infos = node.get_publishers_info_by_topic('/tf')
            time.sleep(0.02)
        assert infos, 'the /tf publisher never showed in the graph'
        assert infos[0].topic_type == 'tf2_msgs/msg/TFMessage'
        assert str(infos[0].topic_type_hash) == JAZZY_TF_MESSAGE_HASH
        node.destroy_node()
    finally:
        rclpy.shutdown(context=context)


def test_tf_message_has_the_jazzy_fields():
    from geometry_msgs.msg import TransformStamped
    from tf2_msgs.msg import TFMessage
    message = TFMessage(transforms=[TransformStamped(child_frame_id='a')])
    assert message.get_fields_and_field_types() == {
        'transforms': 'sequence<geometry_msgs/TransformStamped>'}
    assert message.transforms[0].child_frame_id == 'a'


def test_build_script_leaves_an_importable_package_alone(tmp_path):
    result = subprocess.run([sys.executable, BUILD, '--prefix', str(tmp_path)], env=ros_env(),
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert result.stdout == '' and os.listdir(tmp_path) == []


@pytest.mark.skipif(shutil.which('cmake') is None, reason='cmake is not installed')
def test_build_script_builds_into_a_prefix(tmp_path):
    """--force builds and installs into another prefix: generated Python, typesupport, hash."""
    result = subprocess.run([sys.executable, BUILD, '--force', '--prefix', str(tmp_path)],
                            env=ros_env(), capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    assert result.stdout.startswith('interfaces: built tf2_msgs into ')
    version = f'python{sys.version_info.major}.{sys.version_info.minor}'
    package = tmp_path / 'lib' / version / 'site-packages' / 'tf2_msgs'
    assert (package / 'msg' / '_tf_message.py').is_file()
    assert any(name.startswith('tf2_msgs_s__rosidl_typesupport_c')
               for name in os.listdir(package))
    assert (tmp_path / 'lib' / 'libtf2_msgs__rosidl_typesupport_fastrtps_c.so').is_file()
    with open(tmp_path / 'share' / 'tf2_msgs' / 'msg' / 'TFMessage.json') as stream:
        hashes = {h['type_name']: h['hash_string'] for h in json.load(stream)['type_hashes']}
    assert hashes['tf2_msgs/msg/TFMessage'] == JAZZY_TF_MESSAGE_HASH

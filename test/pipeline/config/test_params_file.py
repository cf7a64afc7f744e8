"""
A params file or ``-p`` value whose YAML PyYAML cannot build: refused as a file, or a string.

PyYAML raises a bare ValueError for a value it resolves but cannot construct (a 13th
month, ``!!float soon``).  The node and the tools report only the package's refusals
as the user's to fix, so the params file reader turns it into a ConfigError naming the
file, and a ``-p`` value (which rcl reads as a string) is let through as rcl does.
"""

from planar_kinematics.pipeline.config.params_file import read_params_file
from planar_kinematics.pipeline.config.ros_args import check_arguments, ros_arguments
from planar_kinematics.pipeline.errors import ConfigError
import pytest


@pytest.mark.parametrize('value, words', [('2020-13-45', 'month must be in 1..12'),
                                          ('!!float soon', 'could not convert string')],
                         ids=['date', 'tag'])
def test_a_value_yaml_cannot_build_is_a_config_error_naming_the_file(tmp_path, value, words):
    path = tmp_path / 'p.yaml'
    # Hand-written: the unbuildable value's own YAML text (a tag, a date) is the point.
    path.write_text(f'planar_kinematics:\n  ros__parameters:\n    chain.base: {value}\n',
                    encoding='utf-8')
    with pytest.raises(ConfigError) as raised:
        read_params_file(path)
    message = str(raised.value)
    assert message.startswith(f'{path}: a value YAML cannot read (') and words in message
    assert '\n' not in message


def test_a_dash_p_value_yaml_cannot_build_is_left_to_rcl():
    arguments = ros_arguments(['exe', '--ros-args', '-p', 'chain.base:=2020-13-45'])
    assert check_arguments(arguments) == []
    with pytest.raises(ConfigError, match='has no value'):   # still checked otherwise
        check_arguments(ros_arguments(['exe', '--ros-args', '-p', 'chain.base:=']))

"""
The parameters a bag was recorded with, kept in its metadata, and a replay's check against them.

The demo writes the kinematics node's params-file values into the bag's
``metadata.yaml`` ``custom_data`` (rosbag2 format 6 and later;
:meth:`rosbags.rosbag2.Writer.set_custom_data`), under
``planar_kinematics/parameters`` (YAML), with the file's path under
``planar_kinematics/params_file`` and the command line's ``-p`` values under
``planar_kinematics/overrides``.  A replay with another params file is warned
of the parameters that differ (:func:`differences`), defaults filled in on both
sides so that a value left at its default and the default spelled out agree.
"""

from pathlib import Path

from planar_kinematics.pipeline.config.params_file import load_params_file
from planar_kinematics.pipeline.config.schema import NODE_NAME, PARAMETERS
from planar_kinematics.pipeline.errors import ConfigError
import yaml

KEY = 'planar_kinematics/'


def record(writer, values, params_file=None, overrides=None):
    """
    Keep the node's parameter values in the bag's custom_data (written when it closes).

    :param writer: an open :class:`rosbags.rosbag2.Writer`
    :param values: name -> value, as the node's params-file section gives them
    :param overrides: name -> value of the ``-p`` arguments, kept apart
    """
    writer.set_custom_data(KEY + 'parameters', yaml.safe_dump(dict(values), sort_keys=True))
    if params_file is not None:
        writer.set_custom_data(KEY + 'params_file', str(params_file))
    if overrides:
        writer.set_custom_data(KEY + 'overrides', yaml.safe_dump(dict(overrides), sort_keys=True))


def recorded(path):
    """
    Return (parameter values, params file or None) a bag was recorded with, or None.

    They are read from the bag directory's ``metadata.yaml``.  None also when the
    bag has none (a bare .mcap file), cannot be read or keeps no parameters: the
    replay says what is wrong with the bag itself.
    """
    try:
        with open(Path(path) / 'metadata.yaml', encoding='utf-8') as stream:
            metadata = yaml.safe_load(stream)
        custom = metadata['rosbag2_bagfile_information'].get('custom_data') or {}
        values = yaml.safe_load(custom[KEY + 'parameters'])
    except (OSError, yaml.YAMLError, ValueError, TypeError, KeyError, AttributeError):
        return None   # ValueError: not UTF-8, or a value PyYAML cannot build
    return (values, custom.get(KEY + 'params_file')) if isinstance(values, dict) else None


def differences(recorded_values, values):
    """
    Return [(name, recorded value, given value)] of the parameters that differ.

    Both sides take the node's defaults for what they leave unset.
    """
    defaults = {name: spec.default for name, spec in PARAMETERS.items()}
    before, now = {**defaults, **recorded_values}, {**defaults, **values}
    return [(name, before.get(name), now.get(name)) for name in sorted(set(before) | set(now))
            if before.get(name) != now.get(name)]


def check_replay(bag, params_file, warn):
    """
    Warn when ``bag`` was recorded with other parameters than ``params_file`` holds.

    :param warn: called with one line
    """
    found = recorded(bag)
    if found is None:
        return
    recorded_values, recorded_file = found
    try:
        values = load_params_file(params_file, NODE_NAME)
    except ConfigError:
        return   # the replay refuses the params file itself
    changed = differences(recorded_values, values)
    if not changed:
        return
    shown = '; '.join(f'{name}: recorded {old!r}, here {new!r}' for name, old, new in changed[:3])
    more = f' and {len(changed) - 3} more' if len(changed) > 3 else ''
    source = f' ({recorded_file})' if recorded_file else ''
    warn(f'{bag} was recorded with other parameters{source} than {params_file}: '
         f'{shown}{more}')

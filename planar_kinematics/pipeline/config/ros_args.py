"""
The ``--ros-args`` of a command line: params files, ``-p`` values, node name, namespace.

Read before ``rclpy.init`` so that what rcl would refuse with a traceback is
refused with one line, and so that a start-up error can say which params-file
sections there were.  Pure Python, no rclpy.
"""

from dataclasses import dataclass

from planar_kinematics.pipeline.config.params_file import check_value, read_params_file, yaml_value
import yaml


@dataclass
class RosArguments:
    """What the ``--ros-args`` of a command line say about parameters and the node's name."""

    params_files: list
    parameters: list     # (name, value as YAML text) of each -p name:=value
    node_name: str = None
    namespace: str = None


def ros_arguments(argv):
    """
    Return the :class:`RosArguments` of a command line, as rcl will read it.

    Only ``--params-file``, ``-p``/``--param`` and the ``__node``/``__ns``
    remappings matter here; everything else is left to rcl.
    """
    found = RosArguments([], [])
    inside, words = False, iter(argv or ())
    for word in words:
        if word == '--ros-args':
            inside = True
        elif word == '--':
            inside = False
        elif inside and word == '--params-file':
            found.params_files.append(next(words, ''))
        elif inside and word in ('-p', '--param'):
            name, _, value = next(words, '').partition(':=')
            found.parameters.append((name.rpartition(':')[2], value))
        elif inside and word in ('-r', '--remap'):
            rule = next(words, '')
            source, _, target = rule.partition(':=')
            source = source.rpartition(':')[2] if source.count(':') else source
            if source == '__node' or source == '__name':
                found.node_name = target
            elif source == '__ns':
                found.namespace = target
    return found


def check_arguments(arguments):
    """
    Check the params files and ``-p`` values of a command line as rcl would.

    :param arguments: :class:`RosArguments`
    :return: the sections of each params file, (path, [(node key, values)])
    :raises ConfigError: one line, for what rcl would refuse with a traceback
    """
    files = [(path, read_params_file(path)) for path in arguments.params_files]
    for name, text in arguments.parameters:
        try:
            value = yaml_value(text)
        except (yaml.YAMLError, ValueError):
            continue   # rcl takes it as a string
        check_value(name, value)
    return files

"""
ROS 2 params files, read and checked as rcl reads them at ``rclpy.init``.

Pure Python (no rclpy), so that the node, the gait driver, the bag tool and
the plot tool read a params file the same way and give the same verdict on
it: a file rcl would refuse (unreadable, invalid YAML, a list mixing types) is
refused here with one line naming the file, a file with no section for the
node says which sections it has, and a parameter that is not the node's is
warned about with the closest name.
"""

import difflib
import re

from planar_kinematics.pipeline.config.schema import NODE_NAME
from planar_kinematics.pipeline.errors import ConfigError
import yaml


class _Loader(yaml.SafeLoader):
    """YAML as rcl reads it: ``1e3`` is a double (PyYAML's YAML 1.1 wants ``1.0e3``)."""


_Loader.add_implicit_resolver(
    'tag:yaml.org,2002:float',
    re.compile(r'^[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)[eE][-+]?[0-9]+$'),
    list('-+0123456789.'))

_KINDS = ((bool, 'bool'), (int, 'integer'), (float, 'double'), (str, 'string'))


def _kind(value):
    return next((kind for cls, kind in _KINDS if isinstance(value, cls)), None)


def check_value(name, value):
    """
    Refuse a parameter value that rcl refuses, with one line saying how to fix it.

    :raises ConfigError: for no value, a nested list or map in a list, or a list
        whose elements are not all of one type
    """
    if value is None:
        raise ConfigError(f'{name} has no value: give one (rcl refuses an empty entry)')
    if not isinstance(value, list):
        return
    kinds = [_kind(v) for v in value]
    if None in kinds:
        raise ConfigError(f'{name} = {value!r}: the elements of a list must be numbers, '
                          'strings or booleans')
    if len(set(kinds)) > 1:
        if set(kinds) == {'integer', 'double'}:
            k = kinds.index('integer')
            raise ConfigError(f'{name} = {_yaml_list(value)}: write {value[k]}.0 for '
                              f'{value[k]}: rcl needs all elements of a list to have one type')
        raise ConfigError(f'{name} = {_yaml_list(value)} mixes {kinds[0]} and '
                          f'{next(k for k in kinds if k != kinds[0])} elements: rcl needs all '
                          'elements of a list to have one type')


def yaml_value(text):
    """
    Return the value of one ``-p name:=value`` as rcl reads it (YAML, ``1e3`` a double).

    :raises yaml.YAMLError: for text that is not YAML (rcl takes it as a string)
    :raises ValueError: for a value PyYAML cannot build (``2020-13-45``; rcl: a string)
    """
    return yaml.load(text, Loader=_Loader)


def _yaml_list(value):
    return '[' + ', '.join(str(v).lower() if isinstance(v, bool) else str(v)
                           for v in value) + ']'


def _flatten(tree, prefix=''):
    flat = {}
    for key, value in tree.items():
        name = f'{prefix}{key}'
        if isinstance(value, dict):
            flat.update(_flatten(value, name + '.'))
        else:
            flat[name] = value
    return flat


def read_params_file(path):
    """
    Read a ROS 2 params file and check it as rcl would at ``rclpy.init``.

    :param path: a YAML file with ``<node>: ros__parameters: ...``
    :return: list of (node key, parameter name -> value), in file order; a key
        is absolute as rcl makes it (``/planar_kinematics``, ``/**``); nested
        keys are namespaces
    :raises ConfigError: one line, naming the file and the problem
    """
    try:
        with open(path, encoding='utf-8') as stream:
            document = yaml.load(stream, Loader=_Loader)
    except OSError as error:
        raise ConfigError(f'{path}: cannot read params file: '
                          f'{error.strerror or error}') from None
    except UnicodeDecodeError as error:
        raise ConfigError(f'{path}: cannot read params file: not UTF-8 text ({error.reason})'
                          ) from None
    except yaml.YAMLError as error:
        mark = getattr(error, 'problem_mark', None)
        where = f' at line {mark.line + 1}, column {mark.column + 1}' if mark else ''
        problem = getattr(error, 'problem', None) or str(error).splitlines()[0]
        raise ConfigError(f'{path}: invalid YAML: {problem}{where}') from None
    except ValueError as error:   # a value PyYAML cannot build: a date 2020-13-45, !!float x
        raise ConfigError(f'{path}: a value YAML cannot read ({error}): quote it if it is a '
                          'string') from None
    if document is None:
        return []
    if not isinstance(document, dict):
        raise ConfigError(f'{path}: not a ROS 2 params file: expected node names as keys, '
                          f'e.g. "{NODE_NAME}: ros__parameters: ..."')
    sections = []

    def walk(tree, keys):
        for key, value in tree.items():
            if key == 'ros__parameters' and keys:
                if not isinstance(value, dict):
                    raise ConfigError(f'{path}: {"/".join(keys)}: ros__parameters must be a '
                                      'mapping of parameter names to values')
                flat = _flatten(value)
                for name, leaf in flat.items():
                    try:
                        check_value(name, leaf)
                    except ConfigError as error:
                        raise ConfigError(f'{path}: {error}') from None
                node = '/'.join(str(k) for k in keys)
                sections.append((node if node.startswith('/') else '/' + node, flat))
            elif isinstance(value, dict):
                walk(value, keys + [str(key)])
            else:
                raise ConfigError(f'{path}: no ros__parameters above '
                                  f'{"/".join(keys + [str(key)])}: a params file reads '
                                  '"<node name>: ros__parameters: <parameters>"')
    walk(document, [])
    return sections


def applies(key, fqn):
    """
    Return True when a params file's node key applies to a node.

    As rcl/rclpy match: ``/*`` stands for one name token, ``/**`` for any number.

    :param key: absolute node key of a params file (``/**``, ``/robot/*``)
    :param fqn: the node's fully qualified name (``/planar_kinematics``)
    """
    pattern = re.escape(key).replace(r'/\*\*', r'(/\w+)*').replace(r'/\*', r'(/\w+)')
    return re.fullmatch(pattern, fqn) is not None


def no_section_message(paths, keys, node_name=NODE_NAME, fqn=None, also=()):
    """
    Return the one line for params files none of whose sections applies to the node.

    :param also: names of other nodes whose sections the node reads as well
        (the gait driver reads the kinematics node's)
    """
    fqn = fqn or '/' + node_name
    found = ', '.join(f'"{k.lstrip("/") if k.count("/") == 1 and k != "/**" else k}:"'
                      for k in keys) or 'none'
    under = ', '.join(f'"{name}:"' for name in (node_name, *also))
    return (f'{", ".join(str(p) for p in paths)}: no section applies to this node (sections '
            f'found: {found}); the node is named {node_name} ({fqn}): put its parameters '
            f'under {under} or "/**:", then "ros__parameters:"')


def section_values(sections, fqn):
    """
    Return the values of the sections that apply to a node, later over earlier, as rcl does.

    :param sections: (node key, parameter name -> value) in file order, as
        :func:`read_params_file` returns them (several files: concatenated)
    :param fqn: the node's fully qualified name (``/planar_kinematics``)
    :return: parameter name -> value, or None when no section applies
    """
    values, found = {}, False
    for key, flat in sections:
        if applies(key, fqn):
            values.update(flat)
            found = True
    return values if found else None


def load_params_file(path, node_name=NODE_NAME):
    """
    Read a ROS 2 params file the way the node would see it.

    Every section whose key applies to ``/<node_name>`` (``/**``, ``<node_name>``,
    ``/<node_name>``, wildcards) applies, later ones over earlier ones, as in rcl;
    nested keys become dotted names.

    :param path: a YAML file with ``<node>: ros__parameters: ...``
    :return: parameter name -> value
    :raises ConfigError: when the file is unreadable, one rcl would refuse, or one
        with no section for the node
    """
    sections = read_params_file(path)
    values = section_values(sections, '/' + node_name)
    if values is None:
        raise ConfigError(no_section_message([path], [key for key, _ in sections], node_name))
    return values


def unknown_parameters(names, declared):
    """
    Return one warning per name that is not declared, naming the closest declared one.

    :param names: parameter names given to the node (overrides, a params file)
    :param declared: the node's declared parameter names
    """
    declared = sorted(declared)
    warnings = []
    for name in sorted(names):
        if name in declared:
            continue
        close = difflib.get_close_matches(name, declared, n=1, cutoff=0.6)
        hint = f'did you mean {close[0]}?' if close else f'{NODE_NAME} has no such parameter'
        warnings.append(f'unknown parameter {name} is ignored: {hint}')
    return warnings

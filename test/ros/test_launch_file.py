"""
launch/kinematics.launch.xml, checked without ROS launch (not available here).

Well-formed XML with a ``<launch>`` root; every ``$(var X)`` names a declared
argument; every ``$(find-pkg-share planar_kinematics)/PATH`` is a file that
setup.py's data_files install under share/planar_kinematics; every node runs
an executable that setup.py's console_scripts install.
"""

from pathlib import Path
import re
import runpy
import xml.etree.ElementTree as ElementTree

import pytest
import setuptools
from support.tools import REPO

LAUNCH = REPO / 'launch' / 'kinematics.launch.xml'
PACKAGE = 'planar_kinematics'
SUBSTITUTION = re.compile(r'\$\(([a-z-]+) ([^)]*)\)')


@pytest.fixture(scope='module')
def setup_kwargs():
    """Return the keyword arguments setup.py passes to setuptools.setup."""
    captured = {}
    with pytest.MonkeyPatch.context() as patch:
        patch.chdir(REPO)   # setup.py globs relative paths
        patch.setattr(setuptools, 'setup', lambda **kwargs: captured.update(kwargs))
        runpy.run_path(str(REPO / 'setup.py'), run_name='__main__')
    return captured


def installed_share_files(kwargs):
    """Return the paths, relative to share/<package>, that data_files install."""
    files = set()
    for destination, sources in kwargs['data_files']:
        prefix = Path(destination)
        if prefix.parts[:2] != ('share', PACKAGE):
            continue
        for source in sources:
            assert (REPO / source).is_file(), source
            files.add((Path(*prefix.parts[2:]) / Path(source).name).as_posix())
    return files


def attribute_values(root):
    """Yield (element, attribute, value) of every attribute in the tree."""
    for element in root.iter():
        for name, value in element.attrib.items():
            yield element, name, value


def test_launch_file_is_well_formed():
    root = ElementTree.parse(LAUNCH).getroot()
    assert root.tag == 'launch'
    nodes = root.findall('node')
    assert nodes and nodes[0].get('exec') == 'kinematics_node'
    assert all(node.get('pkg') == PACKAGE for node in nodes)
    config = next(arg for arg in root.findall('arg') if arg.get('name') == 'config')
    assert config.get('default') == \
        f'$(find-pkg-share {PACKAGE})/config/three_link_swimmer.yaml'
    assert nodes[0].find('param').get('from') == '$(var config)'


def test_substitutions_refer_to_arguments_and_installed_files(setup_kwargs):
    root = ElementTree.parse(LAUNCH).getroot()
    declared = {arg.get('name') for arg in root.findall('arg')}
    share_files = installed_share_files(setup_kwargs)
    assert 'launch/kinematics.launch.xml' in share_files
    found = 0
    for _, _, value in attribute_values(root):
        for match in SUBSTITUTION.finditer(value):
            kind, argument = match.groups()
            if kind == 'var':
                assert argument in declared, value
            elif kind == 'find-pkg-share':
                assert argument == PACKAGE, value
                rest = value[match.end():]
                assert rest.startswith('/'), value
                assert rest[1:] in share_files, f'{value}: not installed by setup.py'
                found += 1
            else:
                pytest.fail(f'unexpected substitution {match.group(0)}')
    assert found >= 1


def test_nodes_run_installed_console_scripts(setup_kwargs):
    scripts = {entry.split('=')[0].strip()
               for entry in setup_kwargs['entry_points']['console_scripts']}
    assert {'kinematics_node', 'gait_driver', 'planar_kinematics_bag',
            'planar_kinematics_plot'} <= scripts
    root = ElementTree.parse(LAUNCH).getroot()
    for node in root.iter('node'):
        assert node.get('exec') in scripts, node.get('exec')

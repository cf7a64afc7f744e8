"""
The documentation tells the truth about the code: generated tables, names, links, size.

docs/parameters.md's tables are regenerated from the schemas and compared
with the file; every function, test and file README.md and docs/*.md name
exists; every relative link and its anchor resolves; the README stays a front
page.  The commands of the documents run in test_readme.py.
"""

import dataclasses
import importlib
import pathlib
import re
import sys

from planar_kinematics.pipeline.config import schema
import pytest
import yaml

ROOT = pathlib.Path(__file__).resolve().parents[1]
README = ROOT / 'README.md'
DOCUMENTS = [README, *sorted((ROOT / 'docs').glob('*.md'))]
sys.path.insert(0, str(ROOT / 'docs'))
import generate_parameters  # noqa: E402,I100,I202 (docs/ is not a package)


def text_of(path):
    """Return a document's text."""
    return path.read_text(encoding='utf-8')


def generated_rows(key):
    """Return name -> (type, default, validation) cells of one generated table of parameters.md."""
    begin, end = generate_parameters.markers(key)
    block = text_of(generate_parameters.PARAMETERS_MD).split(begin, 1)[1].split(end, 1)[0]
    rows = {}
    for line in block.strip().splitlines()[2:]:
        cells = [cell.strip() for cell in line.strip().strip('|').split(' | ')]
        rows[cells[0].strip('`')] = (cells[1], cells[2], cells[3])
    return rows


# -- docs/parameters.md is generated from the schema ---------------------------------

def test_parameters_md_is_up_to_date():
    text = text_of(generate_parameters.PARAMETERS_MD)
    assert generate_parameters.render(text) == text, (
        'docs/parameters.md is out of date with the parameter schema: regenerate it with '
        f'`{generate_parameters.COMMAND}`')


@pytest.mark.parametrize('key, declaration', [('kinematics_node', schema.PARAMETERS),
                                              ('gait_driver', schema.GAIT_DRIVER_PARAMETERS)])
def test_generated_tables_state_the_declared_defaults_types_and_validation(key, declaration):
    rows = generated_rows(key)
    assert list(rows) == list(declaration)
    for name, spec in declaration.items():
        kind, cell, valid = rows[name]
        assert kind.split(' or ')[0] == spec.type, name
        assert valid == spec.constraints, name
        if spec.default is None:
            assert cell == ('required' if spec.required else 'derived (see meaning)'), name
            continue
        # What the table says is what a params file would have to say to change nothing.
        assert yaml.safe_load(cell.strip('`')) == spec.default, f'{name}: {cell}'
        # ... and a value the declaration's own validators accept.
        spec.read(name, spec.default)


@pytest.mark.parametrize('declaration, name, change', [
    ('PARAMETERS', 'twist.timeout', {'default': 1.0}),
    ('PARAMETERS', 'twist.timeout', {'gt': None, 'ge': 0.1}),
    ('GAIT_DRIVER_PARAMETERS', 'rate', {'le': 500.0}),
    ('GAIT_DRIVER_PARAMETERS', 'chain.base', {'description': 'mobile or fixed'}),
])
def test_a_declaration_change_makes_the_check_fail(monkeypatch, declaration, name, change):
    text = text_of(generate_parameters.PARAMETERS_MD)
    changed = dict(getattr(schema, declaration))
    changed[name] = dataclasses.replace(changed[name], **change)
    monkeypatch.setattr(schema, declaration, changed)
    assert generate_parameters.render(text) != text
    assert generate_parameters.main(['--check']) == 1


def test_missing_markers_are_named():
    with pytest.raises(ValueError, match='BEGIN gait_driver table'):
        generate_parameters.render(text_of(generate_parameters.PARAMETERS_MD).replace(
            '<!-- END gait_driver table -->', ''))


# -- what the documents name exists -------------------------------------------------

def _resolve(dotted):
    """Import the longest module prefix of a dotted name, then get the attributes."""
    parts = dotted.split('.')
    for k in range(len(parts), 0, -1):
        try:
            value = importlib.import_module('.'.join(parts[:k]))
        except ImportError:
            continue
        for attribute in parts[k:]:
            value = getattr(value, attribute)
        return value
    raise ImportError(dotted)


@pytest.mark.parametrize('path', DOCUMENTS, ids=lambda p: p.name)
def test_named_functions_tests_and_files_exist(path):
    text = text_of(path)
    missing = []
    for dotted in sorted(set(re.findall(r'`(planar_kinematics(?:\.\w+)+)`', text))):
        try:
            _resolve(dotted)
        except (ImportError, AttributeError) as error:
            missing.append(f'{dotted} ({error})')
    for file, test in sorted(set(re.findall(r'`(test/[\w/]+\.py)::(\w+)`', text))):
        source = ROOT / file
        if not source.is_file() or not re.search(rf'^\s*def {test}\(', text_of(source), re.M):
            missing.append(f'{file}::{test}')
    for file in sorted(set(re.findall(r'`((?:planar_kinematics|test|benchmarks|config|launch|'
                                      r'interfaces|docs)/[\w/.-]*\w)(?:::\w+)?`', text))):
        if not (ROOT / file).exists():
            missing.append(file)
    assert not missing, f'{path.name} names what does not exist: {missing}'


def _anchors(path):
    """Return GitHub's anchors of a document's headings."""
    anchors = set()
    for heading in re.findall(r'^#+ (.*)$', text_of(path), re.M):
        slug = re.sub(r'[^\w\- ]', '', heading.strip().lower().replace('`', ''))
        anchors.add(slug.replace(' ', '-'))
    return anchors


@pytest.mark.parametrize('path', DOCUMENTS, ids=lambda p: p.name)
def test_relative_links_and_their_anchors_resolve(path):
    broken = []
    for target in re.findall(r'\]\(([^)\s]+)\)', text_of(path)):
        if re.match(r'\w+://', target):
            continue
        file, _, anchor = target.partition('#')
        linked = (path.parent / file).resolve() if file else path
        if not linked.exists():
            broken.append(target)
        elif anchor and linked.suffix == '.md' and anchor not in _anchors(linked):
            broken.append(target)
    assert not broken, f'{path.name}: broken links {broken}'


# -- the README is a front page -----------------------------------------------------

def test_readme_is_a_front_page():
    text = text_of(README)
    assert len(text.splitlines()) <= 250
    assert '](docs/demo_plot.png)' in text
    for path in DOCUMENTS[1:]:
        assert f'](docs/{path.name}' in text, f'README.md does not link docs/{path.name}'
    for heading in ('## Inputs and outputs', '## Two commands', '## In a ROS 2 workspace',
                    '## A minimal params file', '## Layout'):
        assert heading in text, heading
    for words in ('colcon-common-extensions', 'source .venv/bin/activate', 'ros2 run ',
                  'ros2 launch '):
        assert words in text, words


def test_layout_sections_describe_the_tree_as_it_is():
    packages = {p.name for p in (ROOT / 'planar_kinematics').iterdir()
                if (p / '__init__.py').is_file()}
    tests = {p.name for p in (ROOT / 'test').iterdir() if p.is_dir() and p.name != '__pycache__'}
    assert packages <= tests, packages - tests   # test/ mirrors the tree
    for path in (README, ROOT / 'docs' / 'development.md'):
        layout = text_of(path).split('## Layout', 1)[1].split('\n## ', 1)[0]
        named = set(re.findall(r'^ {4}(\w+)/', layout, re.M))
        assert named == packages, f'{path.name}: layout names {named}, the tree has {packages}'
        assert 'test/support/' in layout, path.name
    development = text_of(ROOT / 'docs' / 'development.md').split('## Layout', 1)[1]
    for package in packages:
        for module in (ROOT / 'planar_kinematics' / package).glob('*.py'):
            if module.name != '__init__.py':
                assert module.name in development, f'development.md: {package}/{module.name}'

"""
Comments that stay true: every name a docstring or comment points at exists; none cites an issue.

Read from the sources of ``planar_kinematics/``, ``benchmarks/``, ``test/`` and
``docs/*.py``: their docstrings (module, class, function) and ``#`` comments.

- A reST role (``:mod:``, ``:func:``, ``:meth:``, ``:class:``, ``:data:``,
  ``:attr:``, ``:exc:``) and a dotted ``planar_kinematics.<module>.<name>`` must
  resolve: by import and attribute for a full name; a short one in the module's
  namespace, its package, its enclosing class or any class of the module
  (dataclass and named-tuple fields count), and else as a class or function
  defined anywhere in ``planar_kinematics/`` or in the file itself (a test's
  helpers), with the attribute after it.
- A repository path (``test/...py``, ``docs/...md``, ``config/...yaml``) must exist.
- No comment or docstring cites an issue by number (the word, then a number): a
  reader of the code does not have the tracker; say what the code does and why.
"""

import ast
import builtins
import importlib
import io
from pathlib import Path
import re
import tokenize

ROOT = Path(__file__).resolve().parents[1]
SOURCES = sorted([*(ROOT / 'planar_kinematics').rglob('*.py'),
                  *(ROOT / 'benchmarks').rglob('*.py'), *(ROOT / 'test').rglob('*.py'),
                  *(ROOT / 'docs').glob('*.py')])
ROLE = re.compile(r':(?:mod|func|meth|class|data|attr|exc|obj):`~?([\w.]+)(?:\(\))?`')
DOTTED = re.compile(r'(?<![\w./])planar_kinematics(?:\.\w+)+')
PATH = re.compile(r'(?<![\w./-])((?:test|docs|config|benchmarks|launch)/[\w/.-]*\w\.'
                  r'(?:py|md|yaml|xml))\b')
ISSUE = re.compile(r'\bissues?\s*#?\s*\d+', re.IGNORECASE)


def _texts(path):
    """Yield (line, text, class name or None) of every docstring and comment of a file."""
    source = path.read_text(encoding='utf-8')
    tree = ast.parse(source, str(path))

    def visit(node, cls):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            docstring = ast.get_docstring(node, clean=False)
            if docstring:
                yield node.body[0].lineno, docstring, cls
        for child in ast.iter_child_nodes(node):
            yield from visit(child, child.name if isinstance(child, ast.ClassDef) else cls)
    yield from visit(tree, None)
    for token in tokenize.generate_tokens(io.StringIO(source).readline):
        if token.type == tokenize.COMMENT:
            yield token.start[0], token.string, None


def _module_name(path):
    relative = path.relative_to(ROOT).with_suffix('')
    parts = relative.parts[:-1] if relative.name == '__init__' else relative.parts
    return '.'.join(parts)


def _has(obj, name):
    if hasattr(obj, name):
        return True
    fields = getattr(obj, '__dataclass_fields__', None) or ()
    return name in fields or name in getattr(obj, '__annotations__', {})


def _attribute_path(obj, names):
    for name in names:
        if not _has(obj, name):
            return False
        obj = getattr(obj, name, None)
    return True


def _imported(parts):
    """Return whether ``parts`` is a module followed by attributes of it."""
    if not parts[0]:
        return False   # a relative name: '.urdf.UrdfChain'
    for k in range(len(parts), 0, -1):
        try:
            module = importlib.import_module('.'.join(parts[:k]))
        except ImportError:
            continue
        return _attribute_path(module, parts[k:])
    return False


def resolves(name, module, cls=None):
    """Return whether ``name`` names something, seen from ``module`` (and class ``cls``)."""
    parts = name.split('.')
    if _imported(parts):
        return True
    if module is None:
        return False
    package = (getattr(module, '__package__', None) or '').split('.')
    if package[0] and _imported(package + [part for part in parts if part]):
        return True   # a submodule, or a relative name '.urdf.UrdfChain'
    namespace = vars(module)
    if parts[0] in namespace:
        return _attribute_path(namespace[parts[0]], parts[1:])
    if hasattr(builtins, parts[0]):
        return _attribute_path(getattr(builtins, parts[0]), parts[1:])
    classes = [value for value in namespace.values() if isinstance(value, type)]
    if cls is not None and cls in namespace:
        classes.insert(0, namespace[cls])
    return any(_attribute_path(value, parts) for value in classes)


def _defined(tree):
    """Return {name: set of member names} of the top-level classes, functions, assignments."""
    found = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            members = set()
            for item in ast.walk(node):
                if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                    members.add(item.name)
                elif isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name):
                    members.add(item.target.id)
                elif isinstance(item, ast.Assign):
                    members |= {t.id for t in item.targets if isinstance(t, ast.Name)}
                elif isinstance(item, ast.Attribute) and isinstance(item.ctx, ast.Store):
                    members.add(item.attr)   # self.x = ...
            found[node.name] = members
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            found[node.name] = set()
        elif isinstance(node, ast.Assign):
            found.update({t.id: set() for t in node.targets if isinstance(t, ast.Name)})
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            found.update({(alias.asname or alias.name).split('.')[0]: None
                          for alias in node.names})
    return found


PACKAGE_INDEX = {}
for _path in sorted((ROOT / 'planar_kinematics').rglob('*.py')):
    for _name, _members in _defined(ast.parse(_path.read_text(encoding='utf-8'))).items():
        if _members is not None:
            PACKAGE_INDEX.setdefault(_name, set()).update(_members)


def _indexed(parts, index):
    """Return whether ``parts`` is a name of ``index`` and, at most, one of its members."""
    members = index.get(parts[0], False)
    if members is False:
        return False
    return len(parts) == 1 or members is None or (len(parts) == 2 and parts[1] in members)


def _load(path):
    name = _module_name(path)
    if not name.startswith('planar_kinematics') or name.endswith('__main__'):
        return None   # a script or a test: only full names are checked there
    return importlib.import_module(name)


def stale_references(paths=SOURCES, root=ROOT, load=_load):
    """Return 'path:line: name' for every reference that does not resolve."""
    stale = []
    for path in paths:
        module = load(path)
        own = _defined(ast.parse(path.read_text(encoding='utf-8')))
        for line, text, cls in _texts(path):
            roles = ROLE.findall(text)
            full = [name for name in DOTTED.findall(text) if name not in roles]
            for name in roles:
                parts = name.lstrip('.').split('.')
                if not (resolves(name, module, cls) or _indexed(parts, own)
                        or _indexed(parts, PACKAGE_INDEX)):
                    stale.append(f'{path.relative_to(root)}:{line}: {name}')
            stale += [f'{path.relative_to(root)}:{line}: {name}' for name in full
                      if not resolves(name, None)]
            for name in PATH.findall(text):
                if not (root / name).exists():
                    stale.append(f'{path.relative_to(root)}:{line}: {name} (no such file)')
    return stale


def issue_citations(paths=SOURCES, root=ROOT):
    """Return 'path:line: text' for every docstring or comment that cites an issue number."""
    return [f'{path.relative_to(root)}:{line}: {match.group(0)}'
            for path in paths for line, text, _ in _texts(path)
            for match in ISSUE.finditer(text)]


def test_every_name_a_docstring_or_comment_gives_exists():
    stale = stale_references()
    assert not stale, 'names that do not resolve:\n' + '\n'.join(stale)


def test_no_comment_cites_an_issue_number():
    found = issue_citations()
    assert not found, 'say what and why, not which issue:\n' + '\n'.join(found)


def test_the_checks_can_fail(tmp_path):
    sample = tmp_path / 'planar_kinematics_sample.py'
    sample.write_text('"""\nSee :func:`planar_kinematics.core.se2.exp` and :func:`no_such`.\n\n'
                      'Also planar_kinematics.core.se2.nothing_here, test/none_here.py and\n'
                      'docs/math.md.\n"""\n\n# As issue 12 asked.\n\n\n'
                      'class Thing:\n    """Its :meth:`run` and :meth:`walk`."""\n\n'
                      '    def run(self):\n        """Run (issues 11, 17)."""\n',
                      encoding='utf-8')
    namespace = {}
    exec(compile(sample.read_text(encoding='utf-8'), str(sample), 'exec'), namespace)

    class Module:
        pass
    module = Module()
    module.__dict__.update(namespace)
    (tmp_path / 'docs').mkdir()
    (tmp_path / 'docs' / 'math.md').write_text('', encoding='utf-8')
    stale = stale_references([sample], tmp_path, load=lambda path: module)
    assert [line.split(': ', 1)[1] for line in stale] == [
        'no_such', 'planar_kinematics.core.se2.nothing_here', 'test/none_here.py (no such file)',
        'walk'], stale
    assert [line.split(': ', 1)[1] for line in issue_citations([sample], tmp_path)] == [
        'issues 11', 'issue 12'], issue_citations([sample], tmp_path)

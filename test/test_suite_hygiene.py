"""
The suite's own hygiene: every test asserts something, and no test imports another.

Read from the syntax trees of ``test/**/test_*.py`` and ``test/support/*.py``,
not by running the tests.  A test asserts when its body (nested functions
included) holds an ``assert``, ``pytest.raises`` / ``warns`` / ``fail`` /
``approx``, an ``np.testing`` check, or calls a function or method that
asserts by the same rule (found to a fixed point over the test modules and
``support/``).  Shared helpers belong in ``test/support/``; fixtures in
``conftest.py``; a test module imports neither another test module nor conftest.
"""

import ast
from pathlib import Path

TEST_DIR = Path(__file__).resolve().parent
TEST_FILES = sorted(TEST_DIR.rglob('test_*.py'))
SUPPORT_FILES = sorted((TEST_DIR / 'support').glob('*.py'))
CHECKS = {'raises', 'warns', 'fail', 'approx', 'skip', 'xfail'}


def _tree(path):
    return ast.parse(path.read_text(encoding='utf-8'), str(path))


def _called_name(call):
    func = call.func
    if isinstance(func, ast.Name):
        return func.id
    if isinstance(func, ast.Attribute):
        return func.attr
    return None


def _checks_directly(node):
    for child in ast.walk(node):
        if isinstance(child, ast.Assert):
            return True
        if isinstance(child, ast.Call):
            func = child.func
            if isinstance(func, ast.Attribute):
                text = ast.unparse(func)
                if text.startswith(('np.testing.', 'numpy.testing.')) or (
                        text.startswith('pytest.') and func.attr in CHECKS):
                    return True
    return False


def _calls(node):
    return {_called_name(child) for child in ast.walk(node) if isinstance(child, ast.Call)}


def _functions(trees):
    """Return name -> list of function nodes (module functions and methods)."""
    out = {}
    for tree in trees:
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                out.setdefault(node.name, []).append(node)
    return out


def _aliases(trees):
    """Return (alias, name) of every ``from m import name as alias``."""
    return {(alias.asname, alias.name) for tree in trees for node in ast.walk(tree)
            if isinstance(node, ast.ImportFrom) for alias in node.names if alias.asname}


def _asserting_names(trees):
    """Return the names of the functions and methods that assert, to a fixed point."""
    trees = list(trees)
    functions, aliases = _functions(trees), _aliases(trees)
    asserting = {name for name, nodes in functions.items()
                 if any(_checks_directly(node) for node in nodes)}
    while True:
        more = {name for name, nodes in functions.items() if name not in asserting
                and any(_calls(node) & asserting for node in nodes)}
        more |= {alias for alias, name in aliases if name in asserting} - asserting
        if not more:
            return asserting
        asserting |= more


def _tests_without_assertion():
    trees = {path: _tree(path) for path in TEST_FILES + SUPPORT_FILES}
    asserting = _asserting_names(trees.values())
    missing = []
    for path in TEST_FILES:
        for node in trees[path].body:
            nodes = [node] if isinstance(node, ast.FunctionDef) else (
                [n for n in node.body if isinstance(n, ast.FunctionDef)]
                if isinstance(node, ast.ClassDef) and node.name.startswith('Test') else [])
            for function in nodes:
                if function.name.startswith('test') and not (
                        _checks_directly(function) or _calls(function) & asserting):
                    missing.append(f'{path.relative_to(TEST_DIR)}::{function.name}')
    return missing


def _imports_of_tests(path, root=TEST_DIR):
    found = []
    for node in ast.walk(_tree(path)):
        if isinstance(node, ast.Import):
            modules = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            modules = [node.module]
        else:
            continue
        for module in modules:
            last = module.split('.')[-1]
            if last == 'conftest' or last.startswith('test_'):
                found.append(f'{path.relative_to(root)}:{node.lineno}: imports {module}')
    return found


def test_every_test_asserts_something():
    missing = _tests_without_assertion()
    assert not missing, 'tests without an assertion:\n' + '\n'.join(missing)


def test_no_test_module_imports_another_test_module_or_conftest():
    found = [line for path in TEST_FILES + SUPPORT_FILES for line in _imports_of_tests(path)]
    assert not found, 'move shared helpers into test/support/:\n' + '\n'.join(found)


def test_the_hygiene_checks_can_fail(tmp_path):
    # The scanner itself: a test with no check, and one importing another test module.
    sample = tmp_path / 'test_sample.py'
    sample.write_text('from test_other import helper\n'
                      'import conftest\n\n\n'
                      'def _helper(x):\n    assert x\n\n\n'
                      'def test_checks():\n    _helper(1)\n\n\n'
                      'def test_checks_nothing():\n    print(1)\n', encoding='utf-8')
    tree = _tree(sample)
    asserting = _asserting_names([tree])
    assert '_helper' in asserting and 'test_checks' in asserting
    assert 'test_checks_nothing' not in asserting
    assert [line.split(': ')[-1] for line in _imports_of_tests(sample, tmp_path)] == [
        'imports test_other', 'imports conftest']

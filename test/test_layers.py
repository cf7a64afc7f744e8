"""
The package's layers import downwards only, and no two of its modules import each other.

core < locomotion < pipeline < ros | offline < demo, with planar_kinematics.errors
(the one error base) beneath them all.  ros and offline are siblings: neither
imports the other.  rclpy is imported in ros and demo only.  Every import
counts, a function's deferred import too; a cycle is looked for among the
imports that run when a module is loaded (the module's own top level).
"""

import ast
from pathlib import Path

import planar_kinematics

PACKAGE = Path(planar_kinematics.__file__).parent
LAYER = {'errors': 0, 'core': 1, 'locomotion': 2, 'pipeline': 3, 'ros': 4, 'offline': 4,
         'demo': 5}
RCLPY_LAYERS = ('ros', 'demo')


def module_name(path):
    """Return the dotted name of a module file of the package."""
    parts = path.relative_to(PACKAGE.parent).with_suffix('').parts
    return '.'.join(parts[:-1] if parts[-1] == '__init__' else parts)


MODULES = {module_name(path): path for path in PACKAGE.rglob('*.py')}


def imports(path, top_level_only=False):
    """Yield (line, dotted name) of every import in a module; for names, the module they are in."""
    tree = ast.parse(path.read_text(encoding='utf-8'))
    nodes = tree.body if top_level_only else ast.walk(tree)
    for node in nodes:
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            for alias in node.names:
                full = f'{node.module}.{alias.name}'
                yield node.lineno, full if full in MODULES else node.module


def layer_of(name):
    """Return a package module's layer (the package's own __init__, __main__: the top)."""
    words = name.split('.')
    return words[1] if len(words) > 1 and words[1] in LAYER else None


def test_every_import_runs_downwards_or_within_its_own_layer():
    wrong = []
    for name, path in MODULES.items():
        own = layer_of(name)
        if own is None:
            continue
        for line, target in imports(path):
            where = f'{path.relative_to(PACKAGE.parent)}:{line} imports {target}'
            if target.split('.')[0] == 'rclpy' and own not in RCLPY_LAYERS:
                wrong.append(where)
            other = layer_of(target) if target.startswith('planar_kinematics.') else None
            if other is not None and other != own and LAYER[other] >= LAYER[own]:
                wrong.append(where)
    assert not wrong, 'imports running up a layer or across ros | offline:\n' + '\n'.join(wrong)


def test_no_modules_import_each_other_when_loaded():
    graph = {name: {target for _, target in imports(path, top_level_only=True)
                    if target in MODULES and target != name}
             for name, path in MODULES.items()}
    cycles, state = [], {}

    def visit(name, trail):
        state[name] = 'open'
        for target in sorted(graph[name]):
            if state.get(target) == 'open':
                cycles.append(' -> '.join(trail[trail.index(target):] + [target]))
            elif target not in state:
                visit(target, trail + [target])
        state[name] = 'done'

    for name in sorted(graph):
        if name not in state:
            visit(name, [name])
    assert not cycles, 'import cycles:\n' + '\n'.join(cycles)


def test_the_checks_see_the_package():
    # A walk that found nothing would pass both tests above.
    assert {'planar_kinematics.core.kernels', 'planar_kinematics.ros.node',
            'planar_kinematics.demo.session'} <= set(MODULES)
    assert any(target == 'planar_kinematics.core.kernels'
               for _, target in imports(MODULES['planar_kinematics.core.chain']))


# The per-message hot loop, kept whole where a call per link step costs measured
# time (its docstring gives the figure).
LONG_ON_PURPOSE = {'planar_kinematics.core.kernels:Kernels.propagate'}
MAX_FUNCTION_LINES = 60


def test_no_function_is_over_sixty_lines_but_the_hot_loop_that_says_why():
    long = []
    for name, path in MODULES.items():
        tree = ast.parse(path.read_text(encoding='utf-8'))
        for parent in ast.walk(tree):
            for node in ast.iter_child_nodes(parent):
                if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    continue
                owner = f'{parent.name}.' if isinstance(parent, ast.ClassDef) else ''
                where = f'{name}:{owner}{node.name}'
                lines = node.end_lineno - node.lineno + 1
                if lines > MAX_FUNCTION_LINES and where not in LONG_ON_PURPOSE:
                    long.append(f'{where}: {lines} lines')
    assert not long, long
    kernels = ast.parse(MODULES['planar_kinematics.core.kernels'].read_text(encoding='utf-8'))
    propagate = next(node for node in ast.walk(kernels)
                     if isinstance(node, ast.FunctionDef) and node.name == 'propagate')
    assert 'on purpose' in ast.get_docstring(propagate)

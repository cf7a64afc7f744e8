"""pipeline/'s sub-packages import one way only: description < config < runtime."""

import ast
import importlib
from pathlib import Path
import sys

import planar_kinematics.pipeline

PIPELINE = Path(planar_kinematics.pipeline.__file__).parent
# Shared by every sub-package, importing none of them; then the sub-packages in order.
ORDER = {'errors': 0, 'wire': 0, 'moved': 0, 'description': 1, 'config': 2, 'runtime': 3}
# The old module paths, kept importing with a DeprecationWarning: each is its new module.
MOVED = {'parameters': 'config.parameters', 'schema': 'config.schema',
         'params_file': 'config.params_file', 'ros_args': 'config.ros_args',
         'update': 'runtime.update', 'inputs': 'runtime.inputs', 'health': 'runtime.health',
         'world_outputs': 'runtime.world_outputs', 'tables': 'runtime.min_perturbation_tables',
         'urdf': 'description.urdf'}


def imported(path):
    """Yield the dotted name of every module (or module member) that ``path`` imports."""
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            yield from (f'{node.module}.{alias.name}' for alias in node.names)


def test_sub_packages_import_only_those_before_them_and_nothing_above_pipeline():
    wrong = []
    for path in PIPELINE.rglob('*.py'):
        parts = path.relative_to(PIPELINE).parts
        own = parts[0] if len(parts) > 1 else path.stem
        if own in MOVED or own == '__init__':
            continue
        for name in imported(path):
            words = name.split('.')
            if words[:2] == ['planar_kinematics', 'pipeline'] and len(words) > 2:
                if words[2] != own and ORDER[words[2]] >= ORDER[own]:
                    wrong.append(f'{path.relative_to(PIPELINE)} imports {name}')
            elif words[0] in ('rclpy', 'planar_kinematics') and (
                    words[0] == 'rclpy' or words[1] in ('ros', 'offline', 'demo')):
                wrong.append(f'{path.relative_to(PIPELINE)} imports {name}')
    assert not wrong, wrong


def test_each_old_module_path_warns_and_is_the_module_it_moved_to(recwarn):
    for old, path in MOVED.items():
        sys.modules.pop(f'planar_kinematics.pipeline.{old}', None)
        module = importlib.import_module(f'planar_kinematics.pipeline.{old}')
        new = importlib.import_module(f'planar_kinematics.pipeline.{path}')
        assert module is new
        assert any(f'pipeline.{path}' in str(w.message) for w in recwarn.list
                   if issubclass(w.category, DeprecationWarning)), old


def test_the_warning_names_the_line_that_imports_the_old_path(recwarn):
    # CPython's warn skips importlib's frames: the user's own import line is named.
    sys.modules.pop('planar_kinematics.pipeline.urdf', None)
    exec(compile('import planar_kinematics.pipeline.urdf\n', 'user_script.py', 'exec'), {})
    (warning,) = [w for w in recwarn.list if issubclass(w.category, DeprecationWarning)]
    assert (warning.filename, warning.lineno) == ('user_script.py', 1)

"""
Build the interface packages of interfaces/ into this Python's prefix when they do not import.

ROS 2 Jazzy from PyPI has no tf2_msgs wheel.  The ament_cmake and rosidl wheels
(requirements.txt) build an interface package from its definition with the
installed cmake and C compiler; installed into the venv prefix it imports with
no environment set-up (the wheels put ``<prefix>/lib`` on the library path).
A ROS install (or an earlier run) that already provides the package is left
alone.  Usage: ``<venv>/bin/python interfaces/build.py [--force] [--prefix DIR]``.
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
# package -> a module of it that imports only when its generated code is installed
PACKAGES = {'tf2_msgs': 'from tf2_msgs.msg import TFMessage'}
PROJECT_INCLUDE = os.path.join(HERE, 'drop_missing_includes.cmake')


def importable(statement, cwd):
    """Return whether a fresh interpreter runs ``statement`` (in cwd, not beside interfaces/)."""
    return subprocess.run([sys.executable, '-c', statement], cwd=cwd, capture_output=True,
                          check=False).returncode == 0


def run(command, log, cwd):
    """Run one build step, appending its output to ``log``; return whether it succeeded."""
    # ament's resource index (the typesupports to generate) is searched in
    # AMENT_PREFIX_PATH and the install prefix: add this Python's prefix.
    env = dict(os.environ)
    env['AMENT_PREFIX_PATH'] = os.pathsep.join(
        [sys.prefix] + [p for p in env.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p])
    with open(log, 'a') as out:
        out.write('$ ' + ' '.join(command) + '\n')
        out.flush()
        return subprocess.run(command, cwd=cwd, env=env, stdout=out, stderr=subprocess.STDOUT,
                              check=False).returncode == 0


def build(package, prefix, work):
    """Configure, build and install one package; return None or the failing step's log tail."""
    source = os.path.join(HERE, package)
    build_dir = os.path.join(work, package)
    os.makedirs(build_dir)
    log = os.path.join(build_dir, 'build.log')
    # The wheels' CMake packages are in this Python's prefix, whatever the install prefix.
    search = prefix if prefix == sys.prefix else f'{prefix};{sys.prefix}'
    steps = [
        ['cmake', source, f'-DCMAKE_INSTALL_PREFIX={prefix}', f'-DCMAKE_PREFIX_PATH={search}',
         f'-DPython3_EXECUTABLE={sys.executable}', f'-DCMAKE_PROJECT_INCLUDE={PROJECT_INCLUDE}',
         '-DBUILD_TESTING=OFF', '-DCMAKE_BUILD_TYPE=Release'],
        ['cmake', '--build', '.', '--parallel', str(os.cpu_count() or 1)],
        ['cmake', '--install', '.']]
    for step in steps:
        if not run(step, log, build_dir):
            with open(log) as text:
                return ''.join(text.readlines()[-40:])
    return None


def main(argv=None):
    """Build each package of PACKAGES that does not import; return the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--force', action='store_true', help='build even when it imports')
    parser.add_argument('--prefix', default=sys.prefix,
                        help="install prefix (default: this Python's, %(default)s)")
    args = parser.parse_args(argv)
    missing = [tool for tool in ('cmake', 'cc', 'c++') if shutil.which(tool) is None]
    with tempfile.TemporaryDirectory(prefix='planar_kinematics_interfaces_') as work:
        for package, statement in PACKAGES.items():
            if not args.force and importable(statement, work):
                continue
            if missing:
                print(f'interfaces: cannot build {package}: {" and ".join(missing)} not found '
                      '(install cmake and a C/C++ compiler, e.g. apt-get install cmake g++)',
                      file=sys.stderr)
                return 1
            start = time.monotonic()
            failure = build(package, os.path.abspath(args.prefix), work)
            if failure is not None:
                print(failure, file=sys.stderr)
                print(f'interfaces: building {package} failed (log above)', file=sys.stderr)
                return 1
            print(f'interfaces: built {package} into {args.prefix} in '
                  f'{time.monotonic() - start:.1f} s')
    return 0


if __name__ == '__main__':
    sys.exit(main())

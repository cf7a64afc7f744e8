"""
The demo's child processes: kinematics_node and gait_driver, each with its log, stopped by SIGINT.

Also the DDS environment the demo gives them (:func:`ros_environment`) and how
it calls a console script (:func:`command`).
"""

import os
from pathlib import Path
import shutil
import signal
import subprocess
import sys
import time

from planar_kinematics.offline.cli import CommandError


class DemoError(CommandError):
    """Something the user should read (in one line, or with a child's log); exit status 1."""


def ros_environment(environ=os.environ):
    """
    Keep DDS on this host in a domain of its own, unless the user chose otherwise.

    :return: a line describing the setting, for the user
    """
    notes = []
    if not environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE'):
        environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
        notes.append('localhost only')
    else:
        notes.append(f'discovery range {environ["ROS_AUTOMATIC_DISCOVERY_RANGE"]}')
    if not environ.get('ROS_DOMAIN_ID'):
        # Valid ids on Linux are 0..101; 0 is everyone's default, so pick 1..101.
        environ['ROS_DOMAIN_ID'] = str(1 + os.getpid() % 101)
        notes.append(f'ROS_DOMAIN_ID={environ["ROS_DOMAIN_ID"]} (picked; set it to choose)')
    else:
        notes.append(f'ROS_DOMAIN_ID={environ["ROS_DOMAIN_ID"]}')
    return ', '.join(notes)


def command(executable, module):
    """Return the command of a console script next to this Python, else ``python -m``."""
    script = Path(sys.executable).parent / executable
    if script.is_file() and os.access(script, os.X_OK):
        return [str(script)]
    return [sys.executable, '-m', module]


class Child:
    """A child process with its output in a log file, stopped by SIGINT, then harder."""

    def __init__(self, name, argv, log_path):
        self.name = name
        self.log_path = log_path
        self._log = open(log_path, 'w', encoding='utf-8')
        env = {**os.environ, 'PYTHONUNBUFFERED': '1', 'RCUTILS_COLORIZED_OUTPUT': '0'}
        # A session of its own: Ctrl-C reaches the demo only, which stops the child.
        self.process = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=self._log,
                                        stderr=subprocess.STDOUT, env=env,
                                        start_new_session=True)

    def running(self):
        """Return whether the process is still running."""
        return self.process.poll() is None

    def log_tail(self, lines=5):
        """Return the last lines of the child's log, indented."""
        self._log.flush()
        try:
            text = Path(self.log_path).read_text(encoding='utf-8', errors='replace')
        except OSError:
            return ''
        return '\n'.join('    ' + line for line in text.strip().splitlines()[-lines:])

    def stop(self):
        """Stop the process (SIGINT, then SIGTERM, then SIGKILL) and reap it."""
        for sig, wait in ((signal.SIGINT, 5.0), (signal.SIGTERM, 2.0), (signal.SIGKILL, 5.0)):
            if self.process.poll() is not None:
                break
            try:
                self.process.send_signal(sig)
                self.process.wait(timeout=wait)
            except subprocess.TimeoutExpired:
                continue
            except ProcessLookupError:
                break
        self._log.close()
        return self.process.returncode


def console_script(name):
    """Return how to call a console script: its name if on PATH, else its path (the venv's)."""
    if shutil.which(name):
        return name
    return relative(Path(sys.executable).parent / name)


def relative(path):
    """Return ``path`` relative to the working directory where it is under it, else as is."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd()))
    except ValueError:
        return str(path)


def wait(executor, children, until, timeout, what, table=None):
    """Spin until ``until()``; fail when a child dies or ``timeout`` passes."""
    deadline = time.monotonic() + timeout
    while not until():
        for child in children:
            if not child.running() and child.process.returncode != 0:
                raise DemoError(f'{child.name} exited with status {child.process.returncode} '
                                f'(log {relative(child.log_path)}):\n{child.log_tail()}')
        if time.monotonic() > deadline:
            raise DemoError(f'timed out after {timeout:g} s waiting for {what}')
        executor.spin_once(timeout_sec=0.02)
        if table is not None:
            table.refresh()

"""
The process runtime of the package's nodes: spin, signals, start-up errors.

``run`` is what every executable's ``main`` calls (kinematics_node,
gait_driver): the Jazzy init / spin / destroy / try_shutdown pattern on an
EventsExecutor spun in ``SPIN_STEP`` steps, so that SIGINT and SIGTERM end a
process with status 0 and a user error at start-up with one fatal line and
status 1.
"""

import argparse
import os
import signal
import sys
import tempfile
import threading
import traceback

from planar_kinematics.errors import PlanarKinematicsError
from planar_kinematics.pipeline.config.params_file import applies, no_section_message
from planar_kinematics.pipeline.config.ros_args import check_arguments, ros_arguments
from planar_kinematics.pipeline.errors import ConfigError
from planar_kinematics.ros.errors import OptionError
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor

SPIN_STEP = 0.2  # seconds: longest wait before a signal is noticed


class OptionsParser(argparse.ArgumentParser):
    """The parser of a node's options before ``--ros-args``; its errors are raised."""

    def error(self, message):
        """Raise ``message`` as an :class:`OptionError`, for the node's one fatal line."""
        raise OptionError(message)


def node_options(parser, argv):
    """
    Parse the options before ``--ros-args``; ``--help`` prints the help and exits 0.

    :param argv: the whole command line, the program's name first
    :return: (the parsed options, argv without them: its name, other words, the ROS arguments)
    :raises OptionError: for a bad option (from :class:`OptionsParser`), or an option the
        node does not have (a misspelt ``--gait-fil``, a ROS argument without ``--ros-args``)
    """
    argv = list(argv)
    end = argv.index('--ros-args') if '--ros-args' in argv else len(argv)
    options, others = parser.parse_known_args(argv[1:end])
    unknown = [word for word in others if word.startswith('-')]
    if unknown:
        raise OptionError(f'unrecognized arguments: {" ".join(unknown)} (ROS arguments go '
                          f'after --ros-args; {parser.prog} --help lists the options)')
    return options, argv[:1] + others + argv[end:]


def spin(node):
    """
    Spin a node on the EventsExecutor until shutdown, SIGINT or SIGTERM.

    The EventsExecutor costs about half of the default executor per callback.
    Its spin() stays in C++ and never sees SIGINT, so spin in bounded steps.
    In the main thread, SIGINT and SIGTERM only end the loop (they stay
    ignored afterwards, while the caller tears down): rclpy's own handlers would
    shut the context down under a running callback ("publisher's context is
    invalid") or raise KeyboardInterrupt inside the executor's argument
    conversion (a RuntimeError), so a signal would end in a traceback.
    Returns normally after a signal.
    """
    signalled = []
    previous = {}
    if threading.current_thread() is threading.main_thread():
        for signum in (signal.SIGINT, signal.SIGTERM):
            previous[signum] = signal.signal(signum, lambda signum, _: signalled.append(signum))
    executor = EventsExecutor(context=node.context)
    executor.add_node(node)
    # Looked at after every event: a flag, not Context.ok() (which takes two locks).
    stopped = [] if node.context.ok() else [True]
    node.context.on_shutdown(lambda: stopped.append(True))
    try:
        while not (signalled or stopped or getattr(node, 'done', False)):
            executor.spin_once(timeout_sec=SPIN_STEP)
    except Exception:
        if not (signalled or not node.context.ok()):
            raise
        # Shut down while a callback ran: the process is ending anyway.
    finally:
        executor.remove_node(node)
        if not signalled:
            for signum, handler in previous.items():
                signal.signal(signum, handler)


def parameter_overrides(node):
    """
    Return the parameter overrides rclpy holds for a node: name -> Parameter.

    They are what params files, ``-p`` and the constructor's ``parameter_overrides``
    set for the node.  rclpy's public API gives each declared parameter its
    override (``declare_parameter``) but has no accessor for those that name no
    declared parameter, which the node warns about; so this one function reads
    rclpy's private dict, the one ``declare_parameter`` reads.
    """
    return node._parameter_overrides


def rcl_errors():
    """
    Return rclpy's (RCLError, UnknownROSArgsError): rcl refused the arguments, or is down.

    rclpy raises them from its C extension and exports neither (``rclpy.exceptions``
    has no such class), so this one function imports them from it.
    """
    from rclpy.impl.implementation_singleton import rclpy_implementation
    return rclpy_implementation.RCLError, rclpy_implementation.UnknownROSArgsError


def run(make_node, name, args=None, also=()):
    """
    Run a node the Jazzy way: init, spin until done or shutdown, destroy, try_shutdown.

    Ctrl-C and SIGTERM end it with status 0 and no traceback.  Every user error
    at start-up ends it with one fatal log line and status 1: a params file or
    ``-p`` value rcl would refuse (checked before ``rclpy.init``, which would
    print a traceback), params files with no section for the node (which keys
    they have), a :class:`~planar_kinematics.errors.PlanarKinematicsError` from
    the node's constructor (invalid parameters).  Any other exception, at start-up
    or while spinning, is a bug, not a parameter error: its traceback and status 1.
    A node with a ``done`` attribute stops spinning when it becomes true.

    :param make_node: the node class (or any callable returning a node)
    :param name: the node's name, also the logger name of the fatal line
    :param also: names of other nodes whose params-file sections the node
        reads too (said in the line for files with no section for it)
    :return: the process exit status
    """
    logger = rclpy.logging.get_logger(name)
    arguments = ros_arguments(sys.argv if args is None else args)
    try:
        files = check_arguments(arguments)
    except ConfigError as error:
        logger.fatal(str(error))
        return 1
    rcl_error, unknown_arguments = rcl_errors()
    try:
        _init_quietly(args)
    except (rcl_error, unknown_arguments) as error:
        # What check_arguments did not foresee (a bad --log-level, an unknown argument).
        what = 'unknown ROS arguments ' if isinstance(error, unknown_arguments) else ''
        logger.fatal(f'cannot start: {what}{str(error).splitlines()[0]}')
        return 1
    node, status = None, 0
    try:
        try:
            node = make_node()
        except PlanarKinematicsError as error:
            logger.fatal(_startup_error(error, name, arguments, files, also))
            status = 1
        else:
            spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception as error:
        traceback.print_exc()
        logger.fatal(f'internal error (a bug, please report it with the input): '
                     f'{type(error).__name__}: {error}')
        status = 1
    finally:
        if node is not None:
            node.destroy_node()
        try:
            rclpy.try_shutdown()
        except rcl_error:
            pass   # shut down meanwhile (rclpy's signal handler): the end we wanted
    return status


def _init_quietly(args):
    """
    Call rclpy.init; when it fails, drop rcl's own error line (the exception says it all).

    rcl logs "Failed to parse global arguments" on stderr before raising, which
    would make a second line; what it writes on success is passed on.  Neither
    rcl nor rclpy has a way to silence it (rcutils writes it before any logging
    is set up), so this one function swaps file descriptor 2 around the call.
    """
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            rclpy.init(args=args)
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        sink.seek(0)
        said = sink.read()
    if said:
        sys.stderr.buffer.write(said)
        sys.stderr.flush()


def _startup_error(error, name, arguments, files, also=()):
    """Return the fatal line of a constructor's refusal: a misplaced file, or the error."""
    name = arguments.node_name or name
    namespace = (arguments.namespace or '/').rstrip('/')
    if namespace and not namespace.startswith('/'):
        namespace = '/' + namespace
    fqn = f'{namespace}/{name}'
    read = [fqn] + [f'{namespace}/{other}' for other in also]
    keys = [key for _, sections in files for key, _ in sections]
    if files and not any(applies(key, node) for key in keys for node in read):
        return no_section_message([path for path, _ in files], keys, name, fqn, also)
    return f'invalid parameters: {error}'

"""
Shared set-up of the tests: DDS on loopback in a private domain, hypothesis profiles, fixtures.

At import time, before any test can call ``rclpy.init``, the DDS traffic of
this test run is confined to the loopback interface
(``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``, no static peers) and to a domain
of its own: ``PLANAR_KINEMATICS_TEST_DOMAIN`` when set, otherwise a value in
1..100 derived from the process id, so that two concurrent runs rarely share.
Every subprocess gets the same environment (:func:`support.tools.ros_env`).

Fixtures: ``node_process`` (``kinematics_node`` subprocesses, killed in
teardown), ``processes``, ``ros_context`` and the session-wide
``min_perturbation_cache``.  The plain helpers live in ``test/support/``:
``model`` (the one Model), ``oracles`` (independent expected values),
``harness`` (the probe, spin loops, node subprocesses), ``tools``, ``fuzz``,
``strategies``, ``urdf_builders`` and ``reference_kinematics``.
"""

import os

from hypothesis import settings
import pytest
import rclpy
from rclpy.context import Context
from rclpy.signals import SignalHandlerOptions
from support.harness import Graph, NodeProcess
from support.tools import Processes

# -- network confinement: before anything initialises rclpy ---------------------

os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ['ROS_STATIC_PEERS'] = ''
os.environ['ROS_DOMAIN_ID'] = (os.environ.get('PLANAR_KINEMATICS_TEST_DOMAIN')
                               or str(1 + os.getpid() % 100))
DOMAIN_ID = int(os.environ['ROS_DOMAIN_ID'])


# -- fixtures ----------------------------------------------------------------------

@pytest.fixture
def node_process(tmp_path):
    """Return a function starting ``kinematics_node`` with arguments; kill all in teardown."""
    started = []

    def start(*args, label=None):
        process = NodeProcess(args, tmp_path, label or f'node{len(started)}')
        started.append(process)
        return process

    try:
        yield start
    finally:
        for process in started:
            process.stop()


@pytest.fixture
def processes(tmp_path):
    """Return a :class:`support.tools.Processes`; every process is stopped in teardown."""
    procs = Processes(tmp_path)
    try:
        yield procs
    finally:
        procs.stop_all()


@pytest.fixture
def ros_context():
    """Return an initialised rclpy Context of its own; shut it down in teardown."""
    context = Context()
    rclpy.init(context=context, domain_id=DOMAIN_ID,
               signal_handler_options=SignalHandlerOptions.NO)
    try:
        yield context
    finally:
        rclpy.try_shutdown(context=context)


@pytest.fixture
def graph_of(ros_context):
    """
    Return a factory of :class:`~support.harness.Graph` (node, probe, executor).

    ``graph_of(params=None, topics=(), cli_args=None, sim_time=False, subscribe=None,
    start=True, match=True, **probe)``; every graph it made is torn down after.
    """
    made = []

    def make(*args, **kwargs):
        made.append(Graph(ros_context, *args, **kwargs))
        return made[-1]

    try:
        yield make
    finally:
        for graph in made:
            graph.destroy()


# -- hypothesis profiles -------------------------------------------------------------

# fast (default): 50 fixed examples, the same on every run.  thorough: many more
# examples from a fresh seed each run; a failure prints the falsifying example and
# a @reproduce_failure(...) line that replays it (also --hypothesis-seed=N).
# Chosen by PLANAR_KINEMATICS_HYPOTHESIS (fast or thorough);
# PLANAR_KINEMATICS_HYPOTHESIS_EXAMPLES overrides the thorough count.
HYPOTHESIS_PROFILE = os.environ.get('PLANAR_KINEMATICS_HYPOTHESIS', 'fast')
settings.register_profile('fast', max_examples=50, derandomize=True, database=None)
settings.register_profile(
    'thorough', max_examples=int(os.environ.get('PLANAR_KINEMATICS_HYPOTHESIS_EXAMPLES', 1000)),
    derandomize=False, database=None, print_blob=True)
if HYPOTHESIS_PROFILE not in ('fast', 'thorough'):
    raise pytest.UsageError(f'PLANAR_KINEMATICS_HYPOTHESIS={HYPOTHESIS_PROFILE!r}: '
                            'use fast or thorough')
settings.load_profile(HYPOTHESIS_PROFILE)


def pytest_report_header(config):
    """Name the hypothesis profile in pytest's header."""
    return f'planar_kinematics hypothesis profile: {HYPOTHESIS_PROFILE} ' \
           f'({settings.default.max_examples} examples per property)'


@pytest.fixture(autouse=True, scope='session')
def min_perturbation_cache(tmp_path_factory):
    """Keep min_perturbation tables (and the subprocesses' ones) out of the user's ~/.ros."""
    os.environ['PLANAR_KINEMATICS_CACHE'] = str(tmp_path_factory.mktemp('min_perturbation'))

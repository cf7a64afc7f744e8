"""
The command-line shell of the bag, plot, gait and demo tools: verbs, option types, one error shell.

As ros2cli does it, each command is one :class:`Verb` (``add_arguments(parser)``
and ``main(args)``), and one :class:`Tool` per executable builds the argparse
parser (a main verb's options at the top, the other verbs as subcommands) and
runs the chosen verb inside :func:`shell`: an expected error (one the package
raises on purpose, a :class:`~planar_kinematics.errors.PlanarKinematicsError`, or an
``OSError``) is one line on stderr and exit status 1, Ctrl-C is status 130; any other
exception is a bug, said so after its traceback.  A new tool is a list of verbs::

    main = Tool('planar_kinematics_fit', 'Fit a connection.', [FitVerb()])

The library below names its parameters (``joint_range``); only this layer knows
their flags (``--range``): a :class:`~planar_kinematics.locomotion.errors.ArgumentError`
is spelled with the flag whose ``dest`` is its name.
"""

import argparse
from pathlib import Path
import sys
import traceback

from planar_kinematics.errors import PlanarKinematicsError
from planar_kinematics.locomotion.errors import ArgumentError, GaitError
from planar_kinematics.locomotion.gait import check_joint_names, read_gait_file
from planar_kinematics.offline.errors import OfflineError


class CommandError(OfflineError):
    """Something the user should read in one line; the tool exits with status 1."""


class UsageError(OfflineError):
    """A bad combination of options: argparse's usage message and exit status 2."""


class Parser(argparse.ArgumentParser):
    """An ArgumentParser that remembers each ``dest``'s flag, to spell library errors."""

    def __init__(self, *args, **kwargs):
        """Start with no flags known."""
        self.flags = {}
        self.arguments = []
        super().__init__(*args, **kwargs)

    def add_argument(self, *args, **kwargs):
        """Add an argument as argparse does; remember its first long flag by its dest."""
        action = super().add_argument(*args, **kwargs)
        self.arguments.append(action)
        if action.option_strings:
            self.flags.setdefault(action.dest, action.option_strings[0])
        return action


class Verb:
    """
    One command of a tool.

    :cvar name: the subcommand's word, or None for the tool's main command
    :cvar summary: one line for the tool's ``--help``
    :cvar description: the verb's ``--help`` text (default: ``summary``)
    :cvar errors: exceptions that :func:`shell` turns into one line and status 1, beyond
        :data:`ERRORS`
    """

    name = None
    summary = None
    description = None
    errors = ()

    def add_arguments(self, parser):
        """Add the verb's arguments to its parser."""

    def main(self, args):
        """Run the verb; return the exit status (None means 0)."""
        raise NotImplementedError


# What the tools refuse, as one line: the package's own refusals (CommandError among them)
# and the system's.  A bare ValueError is not here: raised by the package it is a bug.
ERRORS = (PlanarKinematicsError, OSError)
INTERNAL = 'internal error (a bug, please report it with the input)'


def shell(prog, call, errors=(), parser=None):
    """
    Run ``call()`` and turn what it raises into one line on stderr and an exit status.

    :param errors: exception types, beyond :data:`ERRORS`, whose text is the line
    :param parser: a :class:`Parser`: :class:`UsageError` becomes its usage error (exit
        2), and an :class:`ArgumentError` is spelled with its flags
    :return: ``call()``'s status (0 for None), 1 on an error, 130 on Ctrl-C; any other
        exception is a bug: its traceback, a line saying so, and 1
    """
    try:
        status = call()
    except UsageError as error:
        if parser is None:
            raise
        parser.error(str(error))
    except ArgumentError as error:
        flags = {} if parser is None else parser.flags
        spelling = flags.get(error.name)
        print(f'{prog}: error: {error if spelling is None else error.spelled(spelling)}',
              file=sys.stderr)
        return 1
    except (*ERRORS, *errors) as error:
        print(f'{prog}: error: {error}', file=sys.stderr)
        return 1
    except MemoryError:
        print(f'{prog}: error: out of memory', file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    except Exception as error:
        traceback.print_exc()
        print(f'{prog}: {INTERNAL}: {type(error).__name__}: {error}', file=sys.stderr)
        return 1
    return 0 if status is None else status


class Tool:
    """
    One executable: a main verb and/or subcommand verbs, parsed by argparse.

    :param prog: the executable's name
    :param description: the tool's ``--help`` text
    :param verbs: :class:`Verb` instances; at most one has ``name`` None (the command run
        when no subcommand word is given)
    """

    def __init__(self, prog, description, verbs):
        """Keep the verbs; the parser is built on each call."""
        self.prog, self.description, self.verbs = prog, description, list(verbs)
        self.main_verb = next((verb for verb in self.verbs if verb.name is None), None)

    def build_parser(self):
        """Return the tool's parser; the main verb's required options are checked by run."""
        parser = Parser(prog=self.prog, description=self.description)
        parser.set_defaults(verb=self.main_verb, verb_parser=parser)
        if self.main_verb is not None:
            self.main_verb.add_arguments(parser)
        others = [verb for verb in self.verbs if verb.name is not None]
        parser.main_required = []
        if not others:
            return parser
        usage = parser.format_usage().split(':', 1)[1].strip() if self.main_verb else None
        commands = parser.add_subparsers(title='commands', metavar='COMMAND',
                                         dest='command')
        for verb in others:
            sub = commands.add_parser(verb.name, help=verb.summary,
                                      description=verb.description or verb.summary)
            sub.set_defaults(verb=verb, verb_parser=sub)
            verb.add_arguments(sub)
        if usage is not None:
            # A subcommand's words follow the main command's required options, which
            # argparse would demand of it too: they are checked once the verb is known.
            parser.main_required = [action for action in parser.arguments if action.required]
            for action in parser.main_required:
                action.required = False
            parser.usage = (f'{usage}\n       {self.prog} COMMAND ... '
                            f'(COMMAND: {", ".join(verb.name for verb in others)})')
        return parser

    def __call__(self, argv=None):
        """Parse ``argv`` (default: the command line) and run its verb in :func:`shell`."""
        parser = self.build_parser()
        args = parser.parse_args(argv)
        if args.verb is self.main_verb and args.verb_parser is parser:
            missing = [action for action in parser.main_required
                       if getattr(args, action.dest) is None]
            if missing:
                parser.error('the following arguments are required: '
                             + ', '.join('/'.join(action.option_strings) for action in missing))
        if args.verb is None:
            parser.error('give a command')
        verb = args.verb
        return shell(self.prog, lambda: verb.main(args), verb.errors, args.verb_parser)


class Renamed(argparse.Action):
    """Store a value; warn on stderr when an old spelling of the option was used."""

    def __init__(self, option_strings, dest, old=(), **kwargs):
        """:param old: the option strings that are deprecated spellings."""
        super().__init__(option_strings, dest, **kwargs)
        self.old = tuple(old)

    def __call__(self, parser, namespace, values, option_string=None):
        """Store ``values``; on an old spelling, say the new one."""
        if option_string in self.old:
            new = next(s for s in self.option_strings if s not in self.old)
            print(f'{parser.prog}: warning: {option_string} is deprecated: use {new}',
                  file=sys.stderr)
        setattr(namespace, self.dest, values)


def warning(prog):
    """Return a function that prints one ``<prog>: warning: ...`` line on stderr."""
    return lambda text: print(f'{prog}: warning: {text}', file=sys.stderr)


def suffixed(suffix):
    """Return an argparse type: a path that must end in ``suffix`` (any case)."""
    def check(text):
        if Path(text).suffix.lower() != suffix:
            raise argparse.ArgumentTypeError(f'{text}: must end in {suffix}')
        return text
    check.__name__ = suffix.lstrip('.') + '_path'
    return check


png_path = suffixed('.png')


def positive_seconds(text):
    """Return an argparse type's value: seconds, positive and finite."""
    value = float(text)
    if not 0.0 < value < float('inf'):
        raise argparse.ArgumentTypeError(f'{text}: must be positive and finite (seconds)')
    return value


def add_params(parser, text="the node's params file (e.g. config/three_link_swimmer.yaml)",
               required=True, **kwargs):
    """Add ``--params PARAMS.yaml``: the node's params file."""
    return parser.add_argument('--params', required=required, metavar='PARAMS.yaml', help=text,
                               **kwargs)


def add_output_png(parser, required=True, text='PNG to write', old=('--out',)):
    """Add ``--output FILE.png`` (checked to end in .png); ``old`` spellings warn."""
    return parser.add_argument('--output', *old, dest='output', action=Renamed, old=old,
                               required=required, default=None, metavar='FILE.png',
                               type=png_path, help=text + (
                                   f' ({", ".join(old)}: the deprecated spelling)' if old
                                   else ''))


def add_storage(parser, text='rosbag2 storage'):
    """Add ``--storage mcap|sqlite3``."""
    return parser.add_argument('--storage', choices=('mcap', 'sqlite3'), default='mcap',
                               help=f'{text} (default: %(default)s)')


def add_topics(parser, twist_help=''):
    """Add ``--joint-states TOPIC`` and ``--body-twist TOPIC``."""
    parser.add_argument('--joint-states', default='/joint_states', metavar='TOPIC',
                        help='sensor_msgs/msg/JointState topic (default: %(default)s)')
    parser.add_argument('--body-twist', default='/body_twist', metavar='TOPIC',
                        help='geometry_msgs/msg/TwistStamped topic of a mobile chain'
                        f'{twist_help} (default: %(default)s)')


def gait_file_for(path, joint_names, flag='--gait-file', params=None):
    """
    Read a gait file and check that it drives ``joint_names``, in their order.

    :param flag: the option that named the file, for the message
    :param params: the params file the joint names came from, for the message
    :return: :class:`~planar_kinematics.locomotion.gait.FourierGait`
    :raises CommandError: naming the option and the file
    """
    try:
        gait = read_gait_file(path)
    except OSError as error:
        raise CommandError(f'{flag} {path}: cannot read it: {error.strerror}') from None
    except GaitError as error:
        raise CommandError(f'{flag} {path}: {error}') from None
    try:
        check_joint_names(gait, joint_names)
    except GaitError as error:
        raise CommandError(f'{flag} {path}: {error}'
                           + (f' of {params}' if params is not None else '')) from None
    return gait


def mobile_config(config, params, why='a fixed chain does not swim'):
    """Return ``config``, refusing a fixed chain in one line."""
    if not config.chain.mobile:
        raise CommandError(f'{params}: chain.base is fixed: {why}')
    return config

"""The ``virbot`` command (REFERENCE §6, §8): the app, and the headless ``check``, ``run``, ``export``, ``plot``
and ``bench``.

This package parses the arguments and has the handlers, one module per command (``check_command``,
``run_command``, ``export_command``, ``plot_command``, ``open_app``; what they share in ``common``); the work is
the core's, the output formats are ``virbot_tui.output``'s. The headless commands never import Textual, and
each imports only what it uses (rich only for ``plot``), so ``virbot check`` answers fast.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from .. import __version__
from . import check_command, export_command, plot_command, run_command
from .common import EXIT_USAGE, Parser, guarded, say, terminating_signals
from .open_app import open_app

SUBCOMMANDS = ("check", "run", "export", "plot", "bench")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``virbot`` command with ``argv`` (default: the process's arguments); returns the exit code."""
    args = list(sys.argv[1:] if argv is None else argv)
    return guarded(lambda: _dispatch(args), args)


def _dispatch(args: list[str]) -> int:
    try:
        if args and args[0] == "bench":
            from ..bench import main as bench_main

            return bench_main(args[1:])
        return _dispatch_to_parser(args)
    except SystemExit as exit_request:  # argparse's --help, --version and usage errors: return, don't exit
        return exit_request.code if isinstance(exit_request.code, int) else EXIT_USAGE


def _dispatch_to_parser(args: list[str]) -> int:
    parser = _parser()
    # `virbot FILE` and `virbot COMMAND …` share the first argument: a command name or an option is a
    # command, anything else is the FILE to open.
    if args and args[0] not in SUBCOMMANDS and not args[0].startswith("-"):
        if len(args) > 1:
            if not Path(args[0]).exists():  # `virbot chek FILE`: a misspelt command, not a FILE to open
                return _usage_error(parser, _unknown_command(args[0]))
            return _usage_error(parser, f"unrecognized arguments: {' '.join(args[1:])}")
        if _misspelt_command(args[0]):  # `virbot chek`: not a new workspace named chek
            return _usage_error(
                parser, f"{_unknown_command(args[0])}; to start a new workspace of that name: virbot ./{args[0]}"
            )
        return open_app(Path(args[0]))
    if not args:
        return open_app(None)
    if not _own_option(args[0]):  # `virbot --verbose`: argparse would ask for a COMMAND instead
        return _usage_error(parser, _unknown_option(args[0]))
    options = parser.parse_args(args)
    with terminating_signals():
        return options.handler(options)


def _parser() -> argparse.ArgumentParser:
    parser = Parser(
        prog="virbot",
        usage="virbot [FILE]\n       virbot COMMAND [options]",
        description="Offline programming for the Scorbot ER-4PC. With no COMMAND, open the app on the "
        "workspace FILE, or on the bundled demo when no FILE is given.",
        epilog="'virbot COMMAND --help' describes a command. To open a file named like a command, give a "
        "path: virbot ./check",
    )
    parser.add_argument("--version", action="version", version=f"virbot {__version__}")
    commands = parser.add_subparsers(title="commands", metavar="COMMAND", required=True, prog="virbot")
    for command in (check_command, run_command, export_command, plot_command):
        command.add_parser(commands)
    # Never parsed here (the bench parses its own arguments): listed for `virbot --help`.
    commands.add_parser("bench", help="the paper's performance grid: virbot bench [--quick] [--json]")
    return parser


def _misspelt_command(word: str) -> bool:
    """A bare word close to a command's name, with no file of that name: what was meant is the command."""
    from ..core.diagnostics import did_you_mean

    path = Path(word)
    bare = path.name == word and not path.suffix
    return bare and not path.exists() and did_you_mean(word, SUBCOMMANDS, case_sensitive=False) is not None


def _unknown_command(word: str) -> str:
    from ..core.diagnostics import did_you_mean, shown_name

    guess = did_you_mean(word, SUBCOMMANDS, case_sensitive=False)
    hint = f"did you mean '{guess}'?" if guess else f"the commands are {', '.join(SUBCOMMANDS)}"
    return f"unknown command {shown_name(word)}: {hint} (no file {shown_name(word)} to open either)"


# The options of `virbot` itself, before any COMMAND.
_OWN_OPTIONS = ("-h", "--help", "--version")


def _own_option(word: str) -> bool:
    """True unless ``word`` is an option that `virbot` itself does not take (a command's name is not an
    option; argparse takes the start of a long option, `--vers`)."""
    if not word.startswith("-") or word in ("-", *_OWN_OPTIONS):
        return True
    return word.startswith("--") and len(word) > 2 and any(own.startswith(word) for own in _OWN_OPTIONS)


def _unknown_option(word: str) -> str:
    from ..core.diagnostics import did_you_mean, shown_name

    guess = did_you_mean(word, _OWN_OPTIONS[1:])
    hint = f"did you mean '{guess}'?" if guess else "before a COMMAND, virbot takes --help and --version"
    return f"unknown option {shown_name(word)}: {hint}"


def _usage_error(parser: argparse.ArgumentParser, message: str) -> int:
    parser.print_usage(sys.stderr)
    say(message)
    return EXIT_USAGE

"""What every ``virbot`` command shares: the exit codes, the messages on stderr, reading a workspace, and
what stops a command (SIGTERM and SIGHUP unwind as ctrl+c does; a closed pipe, running out of memory and a
bug each end in one line and an exit code)."""

from __future__ import annotations

import argparse
import os
import signal
import sys
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import TYPE_CHECKING, TextIO

from .. import __version__

if TYPE_CHECKING:
    from ..core.diagnostics import Diagnostic
    from ..core.parameters import ParameterRule
    from ..core.workspace import Workspace

EXIT_OK, EXIT_ERRORS, EXIT_USAGE = 0, 1, 2
EXIT_INTERRUPTED = 130


def say(message: str) -> None:
    """``message`` on stderr, as ``virbot: message`` (see :func:`tell`)."""
    tell(f"virbot: {message}")


def tell(line: str) -> None:
    """A line on stderr, its control characters spelt out: it may quote a file name or a value."""
    from ..core.visible import visible

    print(visible(line), file=sys.stderr)


def print_diagnostics(diagnostics: Sequence[Diagnostic], filename: str) -> None:
    for diagnostic in diagnostics:
        print(diagnostic.format(filename), file=sys.stderr)


class CommandFailed(Exception):
    """A command stops here with ``exit_code``, its reason (the message, when there is one) said on stderr by
    :func:`guarded`, the one place that turns errors into exit codes. Not a VirbotError: the core (and
    numpy with it) is imported only by the commands that need it."""

    def __init__(self, message: str | None, exit_code: int) -> None:
        super().__init__(message or "")
        self.message = message
        self.exit_code = exit_code


def load(path: str) -> tuple[Workspace, list[Diagnostic]]:
    """The workspace at ``path`` and its diagnostics. CommandFailed with exit code 2 when the file cannot be
    read, 1 (its errors printed) when it is not a workspace."""
    from ..core.diagnostics import sort_key
    from ..core.workspace import WorkspaceError, load_workspace

    try:
        workspace, diagnostics = load_workspace(path, editable=False)  # read, never edited here
    except WorkspaceError as error:
        raise CommandFailed(str(error), EXIT_USAGE) from None
    if workspace is None:
        print_diagnostics(sorted(diagnostics, key=sort_key), path)
        raise CommandFailed(None, EXIT_ERRORS)
    return workspace, diagnostics


def parameter_type(rule: ParameterRule) -> Callable[[str], object]:
    """An argparse type reading an option as the app reads the parameter ``rule`` (``core.parameters``),
    with the core's message if invalid."""

    def read(text: str) -> object:
        try:
            return rule.check(rule.read(text))
        except ValueError as error:
            raise argparse.ArgumentTypeError(str(error)) from None

    return read


def whole_number(most: int) -> Callable[[str], int]:
    """An argparse type: a whole number from 1 to ``most`` (the benchmarks' counts)."""

    def read(text: str) -> int:
        if not text.strip().isdigit() or not 1 <= int(text) <= most:
            raise argparse.ArgumentTypeError(f"a whole number from 1 to {most:,}, got {text!r}")
        return int(text)

    return read


def output_name(out: str | None) -> str:
    """How a message names ``--out``: stdout for none or '-', an empty name quoted, any other as given."""
    from ..output import STDOUT

    return "stdout" if out in (None, STDOUT) else out or repr(out)


def write_failed(name: str, error: OSError) -> int:
    """Say that writing ``name`` failed, and why: EXIT_ERRORS. A reader that left (BrokenPipeError) is raised
    on instead, for :func:`guarded` to stop quietly, as ``| head`` expects."""
    if isinstance(error, BrokenPipeError):
        raise error
    from ..core.file_targets import reason

    say(f"cannot write {name}: {reason(error)}")
    return EXIT_ERRORS


def writes_over_the_workspace(out: str | None, workspace: str, what: str) -> bool:
    """True, and said, when ``out`` names the workspace file itself (through a symlink too), over which
    ``what`` would be written."""
    from ..output import STDOUT

    # realpath, not Path.resolve: a symlink loop is for the write to name (Path.resolve raises RuntimeError)
    if out in (None, STDOUT, "") or os.path.realpath(out) != os.path.realpath(workspace):
        return False
    say(f"refusing to write {what} over the workspace {workspace}: choose another --out")
    return True


def stdout_closed() -> bool:
    """True, and said, when stdout is closed (``>&-``): a command whose result goes there does not start."""
    if sys.stdout is None:
        say("cannot write stdout: it is closed: redirect it to a file, or to /dev/null to drop the output")
        return True
    return False


class StdoutRefused(Exception):
    """Stdout refused what was printed to it (a full disk, /dev/full): ``error`` says why."""

    def __init__(self, error: OSError) -> None:
        super().__init__(error)
        self.error = error


@contextmanager
def printing() -> Iterator[None]:
    """Print to stdout within: what it refuses, up to the flush at the end, raises StdoutRefused (a reader
    that left still raises BrokenPipeError)."""
    try:
        yield
        if sys.stdout is not None:
            sys.stdout.flush()
    except BrokenPipeError:
        raise
    except OSError as error:
        raise StdoutRefused(error) from None


class Parser(argparse.ArgumentParser):
    """argparse's parser, except that a stdout that refuses --help or --version (a full disk) raises
    StdoutRefused for :func:`guarded` to say, where argparse drops the text and exits 0. Its subparsers are
    of this class too."""

    def _print_message(self, message: str, file: TextIO | None = None) -> None:
        if not message:
            return
        file = file or sys.stderr
        if file is not sys.stdout:
            super()._print_message(message, file)  # stderr: nowhere to say that it failed
            return
        with printing():
            file.write(message)


class Terminated(BaseException):
    """SIGTERM or SIGHUP, raised where the command is, so that it unwinds and cleans up as on ctrl+c."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


@contextmanager
def terminating_signals() -> Iterator[None]:
    """Turn SIGTERM and SIGHUP into Terminated while a headless command runs (a signal ignored when it
    started, as under nohup, stays ignored)."""
    import threading

    if threading.current_thread() is not threading.main_thread():  # only the main thread takes signals
        yield
        return
    watched = [s for s in (signal.SIGTERM, signal.SIGHUP) if signal.getsignal(s) is not signal.SIG_IGN]

    def terminate(signum: int, _frame: object) -> None:
        for other in watched:  # one is enough: a second must not cut the cleanup short
            signal.signal(other, signal.SIG_IGN)
        raise Terminated(signum)

    previous = {s: signal.signal(s, terminate) for s in watched}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


def guarded(command: Callable[[], int], args: Sequence[str]) -> int:
    """Run ``command`` and return its exit code, or the one of what stopped it, said in one line: a
    CommandFailed, a reader that left (quietly), a stdout that refused the output, ctrl+c, SIGTERM or SIGHUP,
    running out of memory, or a bug (with its traceback only when VIRBOT_TRACEBACK is set)."""
    if sys.stderr is None:  # closed (2>&-): print would send the messages to stdout, among the data
        sys.stderr = open(os.devnull, "w")  # noqa: SIM115 - lives as long as the process
    given = sys.stderr
    sys.stderr = _Dropping(given)  # a stderr that refuses the messages must not change the exit code
    try:
        return _guarded(command, args)
    finally:
        if sys.stderr is not None and isinstance(sys.stderr, _Dropping):
            sys.stderr = given


class _Dropping:
    """Stderr, whose messages are dropped from the first it refuses (a full device, a reader that left), as
    they are when it is closed: the command goes on and exits with its own code."""

    def __init__(self, stream: TextIO) -> None:
        self._stream: TextIO | None = stream

    def write(self, text: str) -> int:
        if self._stream is not None:
            try:
                self._stream.write(text)
            except OSError:
                self._stream = None
        return len(text)

    def flush(self) -> None:
        if self._stream is not None:
            try:
                self._stream.flush()
            except OSError:
                self._stream = None

    def __getattr__(self, name: str) -> object:  # isatty, fileno, encoding … of the stream given
        return getattr(self._stream if self._stream is not None else sys.__stderr__, name)


def _guarded(command: Callable[[], int], args: Sequence[str]) -> int:
    try:
        return command()
    except CommandFailed as failure:
        if failure.message:
            say(failure.message)
        return failure.exit_code
    except BrokenPipeError:
        # The reader went away (`virbot run … | head`): stop quietly.
        _drop_stdout()
        return EXIT_ERRORS
    except StdoutRefused as refusal:
        from ..core.file_targets import reason

        _drop_stdout()
        say(f"cannot write stdout: {reason(refusal.error)}")
        return EXIT_ERRORS
    except KeyboardInterrupt:
        say("interrupted")
        return EXIT_INTERRUPTED
    except Terminated as stop:
        say(signal.strsignal(stop.signum).lower())  # "terminated", "hangup"
        return 128 + stop.signum
    except Exception as error:  # a bug, not bad input: still one line, unless asked for the traceback
        if os.environ.get("VIRBOT_TRACEBACK"):
            raise
        from ..core.memory import is_out_of_memory

        if not is_out_of_memory(error):
            from ..core.errors import describe_bug

            say(
                f"internal error: {describe_bug(error)} (a bug in virbot {__version__}: please "
                "report it with the file that caused it; VIRBOT_TRACEBACK=1 shows where it happened)"
            )
            return EXIT_USAGE
    # Out of memory: said once the error and the frames holding what filled the memory are gone.
    from ..core.memory import memory_limits

    say(
        f"out of memory: {args[0] if args else 'virbot'} needed more than it may have ({memory_limits()}); a "
        "smaller file or granularity needs less, and virbot run --strategy fused holds only a chunk of the "
        "path at a time"
    )
    return EXIT_ERRORS


def _drop_stdout() -> None:
    """Send what is left in stdout's buffers nowhere, so that Python's exit-time flush does not complain
    about a stdout that already failed."""
    if sys.stdout is not None:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())

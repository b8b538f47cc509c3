"""The ``virbot`` command (SPEC §6, §8): the app, and the headless ``check``, ``run``, ``export``, ``plot``
and ``bench``.

Only argument parsing and the handlers live here; the work is the core's, the output formats are
``virbot_tui.output``'s. The headless commands never
import Textual, and each imports only what it uses (rich only for ``plot``), so ``virbot check`` answers fast.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING

from . import __version__

if TYPE_CHECKING:
    from .core.check import CheckResult
    from .core.diagnostics import Diagnostic
    from .core.planning import PlanParameters
    from .core.plot import Scene
    from .core.statements import Statement
    from .core.workspace import Workspace
    from .output import Writer

EXIT_OK, EXIT_ERRORS, EXIT_USAGE = 0, 1, 2
EXIT_INTERRUPTED = 130
SUBCOMMANDS = ("check", "run", "export", "plot", "bench")
# `virbot export`'s options that only some formats take (the formats say which: output.exports).
EXPORT_OPTIONS = {"tolerance": "--tolerance", "rate": "--rate", "sim": "--sim", "joint_names": "--joint-names"}
# The workspace parameters `virbot run` overrides, each an option --NAME (with its metavar for numbers).
RUN_PARAMETERS = {
    "strategy": None,
    "granularity": "N",
    "tension": "T",
    "parameterization": None,
    "elbow": None,
    "speed": "MM_PER_S",
    "acceleration": "MM_PER_S2",
}
PLOT_FALLBACK_WIDTH = 100
JOINTS_PLOT_HEIGHT = 32  # five strips of a title, four rows of angle and one of speed, and the time axis


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``virbot`` command with ``argv`` (default: the process's arguments); returns the exit code."""
    args = list(sys.argv[1:] if argv is None else argv)
    try:
        return _dispatch(args)
    except BrokenPipeError:
        # The reader went away (`virbot run … | head`): stop quietly, and keep Python's exit-time flush of
        # stdout from complaining about the closed pipe.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_ERRORS
    except KeyboardInterrupt:
        _say("interrupted")
        return EXIT_INTERRUPTED
    except _Terminated as stop:
        _say(signal.strsignal(stop.signum).lower())  # "terminated", "hangup"
        return 128 + stop.signum
    except Exception as error:  # a bug, not bad input: still one line, unless asked for the traceback
        if os.environ.get("VIRBOT_TRACEBACK"):
            raise
        from .core.memory import is_out_of_memory

        if not is_out_of_memory(error):
            reason = " ".join(str(error).split())
            _say(
                f"internal error: {type(error).__name__}: {reason} (a bug in virbot {__version__}: please "
                "report it with the file that caused it; VIRBOT_TRACEBACK=1 shows where it happened)"
            )
            return EXIT_USAGE
    # Out of memory: said once the error and the frames holding what filled the memory are gone.
    from .core.memory import memory_limits

    _say(
        f"out of memory: {args[0] if args else 'virbot'} needed more than it may have ({memory_limits()}); a "
        "smaller file or granularity needs less, and virbot run --strategy fused holds only a chunk of the "
        "path at a time"
    )
    return EXIT_ERRORS


def _dispatch(args: list[str]) -> int:
    try:
        if args and args[0] == "bench":
            from .bench import main as bench_main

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
            return _usage_error(parser, f"unrecognized arguments: {' '.join(args[1:])}")
        return _open_app(Path(args[0]))
    if not args:
        return _open_app(None)
    options = parser.parse_args(args)
    with _terminating_signals():
        return options.handler(options)


class _Terminated(BaseException):
    """SIGTERM or SIGHUP, raised where the command is, so that it unwinds and cleans up as on ctrl+c."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


@contextmanager
def _terminating_signals() -> Iterator[None]:
    """Turn SIGTERM and SIGHUP into _Terminated while a headless command runs (a signal ignored when it
    started, as under nohup, stays ignored)."""
    import threading

    if threading.current_thread() is not threading.main_thread():  # only the main thread takes signals
        yield
        return
    watched = [s for s in (signal.SIGTERM, signal.SIGHUP) if signal.getsignal(s) is not signal.SIG_IGN]

    def terminate(signum: int, _frame: object) -> None:
        for other in watched:  # one is enough: a second must not cut the cleanup short
            signal.signal(other, signal.SIG_IGN)
        raise _Terminated(signum)

    previous = {s: signal.signal(s, terminate) for s in watched}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


# ---------------------------------------------------------------------------------------------------------
# arguments


def _parser() -> argparse.ArgumentParser:
    from .core.parameters import PARAMETERS
    from .output import SAMPLE_FORMATS

    parser = argparse.ArgumentParser(
        prog="virbot",
        usage="virbot [FILE]\n       virbot COMMAND [options]",
        description="Offline programming for the Scorbot ER-4PC. With no COMMAND, open the app on the "
        "workspace FILE, or on the bundled demo when no FILE is given.",
        epilog="'virbot COMMAND --help' describes a command. To open a file named like a command, give a "
        "path: virbot ./check",
    )
    parser.add_argument("--version", action="version", version=f"virbot {__version__}")
    commands = parser.add_subparsers(title="commands", metavar="COMMAND", required=True, prog="virbot")

    check = commands.add_parser(
        "check",
        help="report the problems of workspace files",
        description="Report every diagnostic of each workspace FILE as "
        "file:line:col: severity[code]: message. Exit status: 0 no errors (warnings allowed), "
        "1 errors, 2 a file could not be read.",
    )
    check.add_argument("files", nargs="+", metavar="FILE", help="workspace files (.toml)")
    check.add_argument(
        "--format",
        choices=("text", "json"),
        default="text",
        help="text (default) or json: a list with an object per file",
    )
    check.set_defaults(handler=_check)

    run = commands.add_parser(
        "run",
        help="plan a program and write its samples",
        description="Plan and validate the program of FILE and write its samples. On errors nothing is "
        "written and an existing output file is left as it was (exit 1). With --strategy fused "
        "the samples are streamed in chunks, so memory stays bounded however long the path; "
        "to stdout they leave as they are planned, so an error found late along the path is "
        "reported after them (still exit 1).",
    )
    run.add_argument("file", metavar="FILE", help="workspace file (.toml)")
    run.add_argument("--out", metavar="PATH", help="where to write the samples; '-' or none: stdout")
    run.add_argument(
        "--format",
        choices=tuple(SAMPLE_FORMATS),
        help="csv (columns sample, line, statement, segment, u, x, y, z, pitch, roll, j1…j5, "
        "gripper, t), json, or npz (numpy arrays pose, joints, line, statement, segment, u, gripper, "
        "status, t); default: from the --out suffix, else csv",
    )
    for name, metavar in RUN_PARAMETERS.items():
        spec = PARAMETERS[name]
        if spec.choices:
            run.add_argument(f"--{name}", choices=spec.choices, help=f"{spec.description} (overrides the file's)")
        else:
            run.add_argument(
                f"--{name}",
                type=_parameter(name),
                metavar=metavar,
                help=f"{spec.description}: {spec.expectation} (overrides the file's)",
            )
    run.set_defaults(handler=_run)

    _add_export_parser(commands)

    plot = commands.add_parser(
        "plot",
        help="draw the path in braille",
        description="Draw the path of FILE's program, its control points (green reachable, red not), the "
        "arm where the program leaves it, the file's obstacles and the table top (z = 0) and, as the file's "
        "parameters ask, the ghost grippers at the control points and the TCP. Colours only on a terminal "
        "or with FORCE_COLOR.",
    )
    plot.add_argument("file", metavar="FILE", help="workspace file (.toml)")
    plot.add_argument(
        "--view",
        choices=("top", "front", "side", "all", "joints"),
        default="all",
        help="top (x-y), front (x-z), side (y-z), all three side by side (default), or joints: the five "
        "joint angles against time with their limits, and each joint's speed in percent of its maximum",
    )
    plot.add_argument(
        "--width",
        type=_positive_integer,
        metavar="W",
        help=f"width in characters, at most 1000 (default: the terminal's, else {PLOT_FALLBACK_WIDTH})",
    )
    plot.add_argument(
        "--height", type=_positive_integer, metavar="H", help="height in lines, 4 … 1000 (default: from the width)"
    )
    plot.set_defaults(handler=_plot)

    # Never parsed here (the bench parses its own arguments): listed for `virbot --help`.
    commands.add_parser("bench", help="the paper's performance grid: virbot bench [--quick] [--json]")
    return parser


def _add_export_parser(commands: argparse._SubParsersAction) -> None:
    from .core.parameters import EXPORT_RATE, EXPORT_TOLERANCE
    from .output.exports import EXPORT_FORMATS, ROS2_JOINT_NAMES

    export = commands.add_parser(
        "export",
        help="write the timed trajectory for ROS 2, Kutzer's ScorBot Toolbox or as fixed-rate CSV",
        description="Plan the program of FILE and write its timed trajectory in a form the software that "
        "drives a real Scorbot takes as it is. On errors in the program, or a program the format refuses, "
        "nothing is written and an existing output file is left as it was (exit 1).",
        epilog="Formats: "
        + "; ".join(f"{name}: {fmt.description}" for name, fmt in EXPORT_FORMATS.items())
        + ". An option that the chosen format does not take is refused.",
    )
    export.add_argument("file", metavar="FILE", help="workspace file (.toml)")
    export.add_argument("--to", required=True, choices=tuple(EXPORT_FORMATS), help="the format")
    export.add_argument("--out", metavar="PATH", help="where to write it; '-' or none: stdout")
    export.add_argument(
        "--tolerance",
        type=_option_reader(EXPORT_TOLERANCE),
        metavar="MM",
        help=f"ros2, kutzer: {EXPORT_TOLERANCE.description}: {EXPORT_TOLERANCE.expectation} "
        f"(default {EXPORT_TOLERANCE.default:g})",
    )
    export.add_argument(
        "--rate",
        type=_option_reader(EXPORT_RATE),
        metavar="HZ",
        help=f"csv: {EXPORT_RATE.description}: {EXPORT_RATE.expectation} (default {EXPORT_RATE.default:g})",
    )
    export.add_argument(
        "--sim", action="store_true", default=None, help="kutzer: a script for the toolbox's simulator instead"
    )
    export.add_argument(
        "--joint-names",
        type=_joint_names,
        metavar="A,B,C,D,E",
        help=f"ros2: the controller's five joints, base first (default {','.join(ROS2_JOINT_NAMES)})",
    )
    export.set_defaults(handler=_export)


def _option_reader(spec) -> Callable[[str], object]:
    """An argparse type reading an option checked as a parameter is (``core.parameters``)."""

    def read(text: str) -> object:
        try:
            return spec.check(spec.read(text))
        except ValueError as error:
            raise argparse.ArgumentTypeError(str(error)) from None

    return read


def _joint_names(text: str) -> tuple[str, ...]:
    import re

    names = tuple(name.strip() for name in text.split(","))
    if len(names) != 5:
        raise argparse.ArgumentTypeError(f"give the five joints' names, base first, got {len(names)}: {text[:80]!r}")
    bad = next((name for name in names if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name)), None)
    if bad is not None:
        raise argparse.ArgumentTypeError(
            f"{bad[:40]!r} is not a joint name: a letter or '_', then letters, digits or '_'"
        )
    if len(set(names)) != 5:
        raise argparse.ArgumentTypeError(f"the five joints need five different names, got {text[:80]!r}")
    return names


def _parameter(name: str) -> Callable[[str], object]:
    """An argparse type reading a workspace parameter as the app does, with the core's message if invalid."""

    def read(text: str) -> object:
        from .core.parameters import validate_parameter

        try:
            return validate_parameter(name, text)
        except ValueError as error:
            raise argparse.ArgumentTypeError(str(error)) from None

    return read


def _positive_integer(text: str) -> int:
    digits = text.strip()
    if not (digits.isascii() and digits.isdigit()) or int(digits[:30]) < 1:
        raise argparse.ArgumentTypeError(f"expected a positive whole number, got {text[:30]!r}")
    if len(digits) > 30:  # far beyond any limit, and never printed whole
        raise argparse.ArgumentTypeError(f"expected a positive whole number, got one of {len(digits)} digits")
    return int(digits)


def _usage_error(parser: argparse.ArgumentParser, message: str) -> int:
    parser.print_usage(sys.stderr)
    _say(message)
    return EXIT_USAGE


def _say(message: str) -> None:
    print(f"virbot: {message}", file=sys.stderr)


# ---------------------------------------------------------------------------------------------------------
# the app


def _open_app(path: Path | None) -> int:
    from .demo import demo_path
    from .tui.app import run_app  # Textual is loaded here, and only here

    if path is not None:
        return run_app(path, bundled_demo=False)
    try:
        demo = demo_path()
    except FileNotFoundError as error:
        _say(str(error))
        return EXIT_USAGE
    return run_app(demo, bundled_demo=True)


# ---------------------------------------------------------------------------------------------------------
# check


def _check(options: argparse.Namespace) -> int:
    from .core.check import check_file
    from .core.planning import format_duration
    from .core.workspace import WorkspaceError

    reports: list[dict] = []
    durations: list[str] = []
    errors = warnings = unreadable = 0
    for name in options.files:
        try:
            result = check_file(name)
        except WorkspaceError as error:
            _say(str(error))
            reports.append({"file": name, "error": str(error), "errors": 1, "warnings": 0, "diagnostics": []})
            unreadable += 1
            continue
        if options.format == "text":
            for diagnostic in result.diagnostics:
                print(diagnostic.format(name))
        file_errors = len(result.errors)
        file_warnings = len(result.diagnostics) - file_errors
        errors += file_errors
        warnings += file_warnings
        # A program with errors does not run: it has no duration.
        duration = result.plan.duration if result.plan is not None and result.ok else None
        if duration is not None and options.format == "text":
            durations.append(f"{name}: the program takes {format_duration(duration)}")
        reports.append(
            {
                "file": name,
                "errors": file_errors,
                "warnings": file_warnings,
                "duration_s": duration,
                "diagnostics": [{"file": name, **d.to_dict()} for d in result.diagnostics],
            }
        )
    if options.format == "json":
        print(json.dumps(reports, indent=2, ensure_ascii=False))
    checked = len(options.files) - unreadable
    summary = []
    if checked:
        found = f"{_count(errors, 'error')}, {_count(warnings, 'warning')}"
        summary.append(f"{found} in {_count(checked, 'file')}")
    if unreadable:
        summary.append(f"{_count(unreadable, 'file')} could not be read")
    sys.stdout.flush()  # the summary comes after the diagnostics when both streams go to one place
    for line in durations:
        print(line, file=sys.stderr)
    print("; ".join(summary), file=sys.stderr)
    return EXIT_USAGE if unreadable else EXIT_ERRORS if errors else EXIT_OK


def _count(number: int, noun: str) -> str:
    return f"{number} {noun}{'' if number == 1 else 's'}"


def _print_diagnostics(diagnostics: Sequence[Diagnostic], filename: str) -> None:
    for diagnostic in diagnostics:
        print(diagnostic.format(filename), file=sys.stderr)


# ---------------------------------------------------------------------------------------------------------
# run


def _load(path: str) -> tuple[Workspace, list[Diagnostic]] | int:
    """The workspace at ``path`` and its diagnostics, or the exit code once the reason was said: 2 when the file
    cannot be read, 1 when it is not a workspace."""
    from .core.diagnostics import sort_key
    from .core.workspace import WorkspaceError, load_workspace

    try:
        workspace, diagnostics = load_workspace(path, editable=False)  # read, never edited here
    except WorkspaceError as error:
        _say(str(error))
        return EXIT_USAGE
    if workspace is None:
        _print_diagnostics(sorted(diagnostics, key=sort_key), path)
        return EXIT_ERRORS
    return workspace, diagnostics


def _run(options: argparse.Namespace) -> int:
    from .core.check import plan_parameters
    from .core.files import reason
    from .core.parameters import ignored_parameter_warning, parameter_warning
    from .core.planning import format_duration
    from .output import SAMPLE_FORMATS, STDOUT, Output, OutputRefused, sample_format_for

    started = time.perf_counter()
    writer_class = SAMPLE_FORMATS[options.format or sample_format_for(options.out)]
    to_stdout = options.out in (None, STDOUT)
    if writer_class.binary and to_stdout and sys.stdout.isatty():
        _say(f"{writer_class.suffix.lstrip('.')} is binary: give --out PATH, or redirect stdout to a file")
        return EXIT_USAGE
    loaded = _load(options.file)
    if isinstance(loaded, int):
        return loaded
    workspace, diagnostics = loaded
    overrides = {name: getattr(options, name) for name in RUN_PARAMETERS}
    for name, value in overrides.items():
        warning = parameter_warning(name, value) if value is not None else None
        if warning:
            _say(f"warning: --{name}: {warning}")
    params = plan_parameters(workspace, **overrides)
    ignored = ignored_parameter_warning({name: getattr(params, name) for name in RUN_PARAMETERS})
    if ignored and any(overrides[name] is not None for name in ("tension", "parameterization")):
        _say(f"warning: --{ignored[0]}: {ignored[1]}")
    if not to_stdout and options.out and Path(options.out).resolve() == Path(options.file).resolve():
        _say(f"refusing to write samples over the workspace {options.file}: choose another --out")
        return EXIT_USAGE
    try:
        output = Output(options.out, writer_class)
    except OSError as error:
        _say(f"cannot write {options.out or repr(options.out)}: {reason(error)}")
        return EXIT_USAGE
    writer = output.writer
    try:
        with output:
            planner = _plan_fused if params.strategy == "fused" else _plan_two_pass
            diagnostics, statements, duration = planner(workspace, diagnostics, params, writer)
            _print_diagnostics(diagnostics, options.file)
            if any(d.is_error for d in diagnostics):
                return EXIT_ERRORS
            summary = {
                "file": options.file,
                "samples": writer.count,
                "path_length_mm": writer.path_length,
                "statements": len(statements),
                "strategy": params.strategy,
                "elbow": params.elbow,
                "granularity": params.granularity,
                "tension": params.tension,
                "parameterization": params.parameterization,
                "speed_mm_s": params.speed,
                "acceleration_mm_s2": params.acceleration,
                "duration_s": duration,
                "seconds": round(time.perf_counter() - started, 3),
            }
            writer.finish([{"file": options.file, **d.to_dict()} for d in diagnostics], summary)
    except OutputRefused as refusal:
        _say(str(refusal))
        return EXIT_ERRORS
    except OSError as error:
        if isinstance(error, BrokenPipeError):  # the reader left: as `| head` does, quietly
            raise
        _say(f"cannot write {output.destination.name}: {reason(error)}")
        return EXIT_ERRORS
    print(
        f"{options.file}: {writer.count:,} samples, {writer.path_length:.1f} mm path, "
        f"{_count(len(statements), 'statement')} taking {format_duration(duration)}, {params.strategy}, "
        f"{time.perf_counter() - started:.2f} s -> {output.destination.name}",
        file=sys.stderr,
    )
    return EXIT_OK


# ---------------------------------------------------------------------------------------------------------
# export


def _export(options: argparse.Namespace) -> int:
    from .core.check import check_workspace
    from .core.files import reason
    from .output import STDOUT
    from .output.exports import EXPORT_FORMATS, CannotOpen, ExportOptions, ExportRefused, export_checked

    started = time.perf_counter()
    takes = EXPORT_FORMATS[options.to].options
    given = {name: getattr(options, name) for name in EXPORT_OPTIONS}
    refused = [EXPORT_OPTIONS[name] for name, value in given.items() if value is not None and name not in takes]
    if refused:
        taken = " and ".join(EXPORT_OPTIONS[name] for name in EXPORT_OPTIONS if name in takes) or "none of them"
        _say(f"export: --to {options.to} does not take {', '.join(refused)} (it takes {taken})")
        return EXIT_USAGE
    to_stdout = options.out in (None, STDOUT)
    if not to_stdout and Path(options.out).resolve() == Path(options.file).resolve():
        _say(f"refusing to write the export over the workspace {options.file}: choose another --out")
        return EXIT_USAGE
    loaded = _load(options.file)
    if isinstance(loaded, int):
        return loaded
    workspace, diagnostics = loaded
    result = check_workspace(workspace, diagnostics, file_positions=True)
    _print_diagnostics(result.diagnostics, options.file)
    if not result.ok:
        return EXIT_ERRORS
    chosen = ExportOptions(options.to, **{name: value for name, value in given.items() if value is not None})
    try:
        done = export_checked(result, chosen, options.out, options.file)
    except ExportRefused as refusal:
        _print_diagnostics(refusal.diagnostics, options.file)
        return EXIT_ERRORS
    except CannotOpen as error:
        _say(f"cannot write {options.out}: {reason(error)}")
        return EXIT_USAGE
    except OSError as error:
        if isinstance(error, BrokenPipeError):  # the reader left: as `| head` does, quietly
            raise
        _say(f"cannot write {options.out or 'stdout'}: {reason(error)}")
        return EXIT_ERRORS
    _print_diagnostics(done.warnings, options.file)
    print(
        f"{options.file}: {done.count:,} {done.noun} ({options.to}), the program taking "
        f"{_duration(result.plan.duration)}, {time.perf_counter() - started:.2f} s -> {done.destination}",
        file=sys.stderr,
    )
    return EXIT_OK


def _duration(seconds: float) -> str:
    from .core.planning import format_duration

    return format_duration(seconds)


def _plan_two_pass(
    workspace: Workspace, diagnostics: list[Diagnostic], params: PlanParameters, writer: Writer
) -> tuple[list[Diagnostic], list[Statement], float]:
    """Validate the whole path, then write it; the diagnostics, the statements and the program's duration."""
    from .core.check import check_workspace

    result = check_workspace(workspace, diagnostics, params=params, file_positions=True)
    if result.ok:
        writer.write(result.plan.samples)
    return result.diagnostics, result.statements, result.plan.duration if result.plan else 0.0


def _plan_fused(
    workspace: Workspace, diagnostics: list[Diagnostic], params: PlanParameters, writer: Writer
) -> tuple[list[Diagnostic], list[Statement], float]:
    """Write chunk by chunk as the path is planned; what is known before the first sample is checked first."""
    from .core.check import in_file, parse_workspace
    from .core.collision import World
    from .core.diagnostics import sort_key
    from .core.planning import plan_stream

    statements, parsed = parse_workspace(workspace)
    stream = plan_stream(statements, workspace.points, params, workspace.robot(), world=World(workspace.obstacles))
    # the file's, the program's and the control points' errors: all found before a single sample
    known_errors = any(d.is_error for d in diagnostics + parsed + stream.diagnostics)
    for chunk in stream:
        # With errors the path is still planned, unwritten, so that its own errors are reported as two-pass
        # reports them.
        if not known_errors:
            writer.write(chunk)
    program_diagnostics = in_file(workspace, parsed + stream.diagnostics)
    return sorted(diagnostics + program_diagnostics, key=sort_key), statements, stream.duration


# ---------------------------------------------------------------------------------------------------------
# plot


def _plot(options: argparse.Namespace) -> int:
    import shutil

    from rich.console import Console
    from rich.segment import Segments

    from .core.check import check_file
    from .core.joints_plot import MIN_JOINTS_HEIGHT, MIN_JOINTS_WIDTH, render_joints
    from .core.plot import MAX_HEIGHT, MAX_WIDTH, MIN_HEIGHT, MIN_WIDTH, VIEW_GAP, legend, render_segments
    from .core.workspace import WorkspaceError

    joints = options.view == "joints"
    views = 3 if options.view == "all" else 1
    narrowest = MIN_JOINTS_WIDTH if joints else views * MIN_WIDTH + VIEW_GAP * (views - 1)
    lowest, drawing = (MIN_JOINTS_HEIGHT, "the five joints") if joints else (MIN_HEIGHT, "a view")
    # Sizes are checked before the file is read: a refused size costs nothing.
    if options.width is not None and options.width > MAX_WIDTH:
        _say(f"plot: --width {options.width} is too wide: give --width {MAX_WIDTH} or less")
        return EXIT_USAGE
    if options.height is not None and options.height > MAX_HEIGHT:
        _say(f"plot: --height {options.height} is too high: give --height {MAX_HEIGHT} or less")
        return EXIT_USAGE
    if options.height is not None and options.height < lowest:
        _say(f"plot: --height {options.height} is too low for {drawing}: give --height {lowest} or more")
        return EXIT_USAGE
    # A terminal wider than the largest plot gets the largest plot.
    width = options.width or min(shutil.get_terminal_size((PLOT_FALLBACK_WIDTH, 24)).columns, MAX_WIDTH)
    if width < narrowest:
        given = f"--width {width}" if options.width else f"the terminal ({width} columns)"
        what = "the joints" if joints else "three views side by side" if views == 3 else "a view"
        instead = ", or one view with --view top, front or side" if views == 3 else ""
        _say(f"plot: {given} is too narrow for {what}: give --width {narrowest} or more{instead}")
        return EXIT_USAGE
    try:
        result = check_file(options.file)
    except WorkspaceError as error:
        _say(str(error))
        return EXIT_USAGE
    _print_diagnostics(result.diagnostics, options.file)
    if result.plan is None:  # not a workspace, or a path too long to hold: nothing to draw
        return EXIT_ERRORS
    console = Console(width=width, highlight=False)
    if joints:
        robot = result.workspace.robot()
        console.print(render_joints(result.plan.samples, robot, width, options.height or JOINTS_PLOT_HEIGHT))
        return EXIT_ERRORS if result.errors else EXIT_OK
    height = options.height or _plot_height(width, views)
    scene = _scene(result)
    # Segments are printed as they are: a Text would cost rich about 100 µs a line to sanitise and wrap.
    console.print(Segments(render_segments(scene, options.view, width, height)), end="")
    console.print(legend(scene, width))
    return EXIT_ERRORS if result.errors else EXIT_OK


def _plot_height(width: int, views: int) -> int:
    """Lines for views side by side in ``width``: a braille dot is about as tall as wide, so about half as
    many lines as a view has columns, plus the title and axis lines; never taller than a screen."""
    view_width = (width - 2 * (views - 1)) // views
    return max(8, min(view_width // 2 + 3, 40))


def _scene(result: CheckResult) -> Scene:
    """The plot of a checked workspace: the path, its control points, the arm at the path's end with its
    gripper open or closed as the program leaves it, the obstacles and the table."""
    import numpy as np

    from .core.plot import Scene, ghost_strokes
    from .core.robot import ER4PC, OK

    plan, parameters = result.plan, result.workspace.parameters
    samples = plan.samples
    # a point visited by several statements is drawn once, red if any of them cannot reach it
    points: dict[str, tuple[np.ndarray, bool]] = {}
    for check in plan.control_points:
        pose, ok = points.get(check.ref.name, (check.pose, True))
        points[check.ref.name] = (pose, ok and check.ok)
    poses = np.array([pose for pose, _ in points.values()]).reshape(-1, 5)
    robot = ER4PC()
    at_end = samples.status[-1] == OK
    arm = robot.fk_frames(samples.joints[-1] if at_end else robot.home_joints)
    return Scene(
        path=samples.pose[:, :3],
        control_points=poses[:, :3],
        control_ok=[ok for _, ok in points.values()],
        labels=list(points),
        arm=arm,
        ghosts=ghost_strokes(poses) if parameters.ghost_gripper and len(poses) else None,
        tcp=arm[-1] if parameters.show_tcp else None,
        obstacles=[(box.low, box.high) for box in result.workspace.obstacles],
        table=True,
        gripper=bool(samples.gripper[-1]) if at_end else None,  # as the program leaves it
    )

"""The ``virbot`` command (SPEC §6): the app, and the headless ``check``, ``run``, ``plot`` and ``bench``.

Only argument parsing and output formats live here; the work is the core's. The headless commands never
import Textual, and each imports only what it uses (rich only for ``plot``), so ``virbot check`` answers fast.
"""

from __future__ import annotations

import argparse
import errno
import json
import os
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, BinaryIO

from . import __version__

if TYPE_CHECKING:
    from .core.check import CheckResult
    from .core.diagnostics import Diagnostic
    from .core.planner import PlanParameters, Samples
    from .core.plot import Scene
    from .core.statements import Statement
    from .core.workspace import Workspace

EXIT_OK, EXIT_ERRORS, EXIT_USAGE = 0, 1, 2
EXIT_INTERRUPTED = 130
SUBCOMMANDS = ("check", "run", "plot", "bench")
SAMPLE_FORMATS = ("csv", "json", "npz")
NPZ_ARRAYS = ("pose", "joints", "line", "statement", "segment", "u", "gripper", "status")
# Rows formatted at once: bounds the memory the Python objects of a row take, whatever the path's length.
ROWS_PER_BATCH = 65_536
# In the order of planner.CSV_COLUMNS: integers as integers, mm and degrees to the micrometre/microdegree.
_CSV_ROW = ",".join(["%d"] * 4 + ["%.10g"] + ["%.6f"] * 10 + ["%d"])  # u = k/g needs 10 digits at g = 100000
_CSV_LINE = _CSV_ROW + "\n"
_JSON_ROW = "[" + _CSV_ROW + "]"
PLOT_FALLBACK_WIDTH = 100
PLOT_VIEW_GAP = 2  # the blank columns render_views leaves between views side by side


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
    except Exception as error:  # a bug, not bad input: still one line, unless asked for the traceback
        if os.environ.get("VIRBOT_TRACEBACK"):
            raise
        reason = " ".join(str(error).split())
        _say(
            f"internal error: {type(error).__name__}: {reason} (a bug in virbot {__version__}: please "
            "report it with the file that caused it; VIRBOT_TRACEBACK=1 shows where it happened)"
        )
        return EXIT_USAGE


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
    return options.handler(options)


# ---------------------------------------------------------------------------------------------------------
# arguments


def _parser() -> argparse.ArgumentParser:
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
        choices=SAMPLE_FORMATS,
        help="csv (columns sample, line, statement, segment, u, x, y, z, pitch, roll, j1…j5, "
        "gripper), json, or npz (numpy arrays pose, joints, line, statement, segment, u, gripper, "
        "status); default: from the --out suffix, else csv",
    )
    run.add_argument(
        "--strategy",
        choices=("two-pass", "fused"),
        help="two-pass: validate the whole path first; fused: stream it in chunks",
    )
    run.add_argument(
        "--granularity",
        type=_parameter("granularity"),
        metavar="N",
        help="samples per segment, 1 … 100000 (overrides the file's)",
    )
    run.add_argument(
        "--tension",
        type=_parameter("tension"),
        metavar="T",
        help="Catmull-Rom tension, 0.5 the standard curve (overrides the file's)",
    )
    run.add_argument("--elbow", choices=("up", "down"), help="elbow for Cartesian poses (overrides the file's)")
    run.set_defaults(handler=_run)

    plot = commands.add_parser(
        "plot",
        help="draw the path in braille",
        description="Draw the path of FILE's program, its control points (green reachable, red not), the "
        "arm where the program leaves it and, as the file's parameters ask, the ghost grippers "
        "at the control points and the TCP. Colours only on a terminal or with FORCE_COLOR.",
    )
    plot.add_argument("file", metavar="FILE", help="workspace file (.toml)")
    plot.add_argument(
        "--view",
        choices=("top", "front", "side", "all"),
        default="all",
        help="top (x-y), front (x-z), side (y-z) or all three side by side (default)",
    )
    plot.add_argument(
        "--width",
        type=_positive_integer,
        metavar="W",
        help=f"width in characters (default: the terminal's, else {PLOT_FALLBACK_WIDTH})",
    )
    plot.add_argument("--height", type=_positive_integer, metavar="H", help="height in lines (default: from the width)")
    plot.set_defaults(handler=_plot)

    # Never parsed here (the bench parses its own arguments): listed for `virbot --help`.
    commands.add_parser("bench", help="the paper's performance grid: virbot bench [--quick] [--json]")
    return parser


def _parameter(name: str) -> Callable[[str], object]:
    """An argparse type reading a workspace parameter as the app does, with the core's message if invalid."""

    def read(text: str) -> object:
        from .core.workspace import validate_parameter

        try:
            return validate_parameter(name, text)
        except ValueError as error:
            raise argparse.ArgumentTypeError(str(error)) from None

    return read


def _positive_integer(text: str) -> int:
    if not text.strip().isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"expected a positive whole number, got {text!r}")
    return int(text)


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
    from .core.workspace import WorkspaceError

    reports: list[dict] = []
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
        reports.append(
            {
                "file": name,
                "errors": file_errors,
                "warnings": file_warnings,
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
    print("; ".join(summary), file=sys.stderr)
    return EXIT_USAGE if unreadable else EXIT_ERRORS if errors else EXIT_OK


def _count(number: int, noun: str) -> str:
    return f"{number} {noun}{'' if number == 1 else 's'}"


def _print_diagnostics(diagnostics: Sequence[Diagnostic], filename: str) -> None:
    for diagnostic in diagnostics:
        print(diagnostic.format(filename), file=sys.stderr)


# ---------------------------------------------------------------------------------------------------------
# run


def _run(options: argparse.Namespace) -> int:
    from .core.check import plan_parameters
    from .core.diagnostics import sort_key
    from .core.workspace import WorkspaceError, load_workspace, parameter_warning

    started = time.perf_counter()
    output_format = options.format or _format_for(options.out)
    to_stdout = options.out in (None, "-")
    if output_format == "npz" and to_stdout and sys.stdout.isatty():
        _say("npz is binary: give --out PATH, or redirect stdout to a file")
        return EXIT_USAGE
    try:
        workspace, diagnostics = load_workspace(options.file)
    except WorkspaceError as error:
        _say(str(error))
        return EXIT_USAGE
    if workspace is None:
        _print_diagnostics(sorted(diagnostics, key=sort_key), options.file)
        return EXIT_ERRORS
    overrides = {name: getattr(options, name) for name in ("elbow", "granularity", "tension", "strategy")}
    for name, value in overrides.items():
        warning = parameter_warning(name, value) if value is not None else None
        if warning:
            _say(f"warning: --{name}: {warning}")
    params = plan_parameters(workspace, **overrides)
    if not to_stdout and Path(options.out).resolve() == Path(options.file).resolve():
        _say(f"refusing to write samples over the workspace {options.file}: choose another --out")
        return EXIT_USAGE
    try:
        destination = _Destination(options.out)
    except OSError as error:
        _say(f"cannot write {options.out}: {error.strerror or error}")
        return EXIT_USAGE
    try:
        with _WRITERS[output_format](destination.handle) as writer:
            planner = _plan_fused if params.strategy == "fused" else _plan_two_pass
            diagnostics, statements = planner(workspace, diagnostics, params, writer)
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
                "seconds": round(time.perf_counter() - started, 3),
            }
            writer.finish([{"file": options.file, **d.to_dict()} for d in diagnostics], summary)
        destination.commit()
    finally:
        destination.discard()
    where = "stdout" if destination.target is None else str(destination.target)
    print(
        f"{options.file}: {writer.count:,} samples, {writer.path_length:.1f} mm path, "
        f"{_count(len(statements), 'statement')}, {params.strategy}, "
        f"{time.perf_counter() - started:.2f} s -> {where}",
        file=sys.stderr,
    )
    return EXIT_OK


def _format_for(out: str | None) -> str:
    suffix = Path(out).suffix.lower().lstrip(".") if out and out != "-" else ""
    return suffix if suffix in SAMPLE_FORMATS else "csv"


def _plan_two_pass(
    workspace: Workspace, diagnostics: list[Diagnostic], params: PlanParameters, writer: _SampleWriter
) -> tuple[list[Diagnostic], list[Statement]]:
    """Validate the whole path, then write it."""
    from .core.check import check_workspace

    result = check_workspace(workspace, diagnostics, params=params, file_positions=True)
    if result.ok:
        writer.write(result.plan.samples)
    return result.diagnostics, result.statements


def _plan_fused(
    workspace: Workspace, diagnostics: list[Diagnostic], params: PlanParameters, writer: _SampleWriter
) -> tuple[list[Diagnostic], list[Statement]]:
    """Write chunk by chunk as the path is planned; what is known before the first sample is checked first."""
    from .core.check import in_file, parse_workspace
    from .core.diagnostics import sort_key
    from .core.planner import plan_stream

    statements, parsed = parse_workspace(workspace)
    stream = plan_stream(statements, workspace.points, params)
    # the file's, the program's and the control points' errors: all found before a single sample
    known_errors = any(d.is_error for d in diagnostics + parsed + stream.diagnostics)
    for chunk in stream:
        # With errors the path is still planned, unwritten, so that its own errors are reported as two-pass
        # reports them.
        if not known_errors:
            writer.write(chunk)
    program_diagnostics = in_file(workspace, parsed + stream.diagnostics)
    return sorted(diagnostics + program_diagnostics, key=sort_key), statements


class _Destination:
    """Stdout, or a temporary file beside the target that replaces the target only on ``commit``."""

    def __init__(self, out: str | None) -> None:
        self.target = None if out in (None, "-") else Path(out)
        self.temporary: Path | None = None
        if self.target is None:
            self.handle: BinaryIO = _buffered_stdout()
            return
        if self.target.is_dir():
            raise IsADirectoryError(errno.EISDIR, "is a directory")
        descriptor, name = tempfile.mkstemp(dir=self.target.parent, prefix=f".{self.target.name}.", suffix=".tmp")
        self.handle = os.fdopen(descriptor, "wb")
        self.temporary = Path(name)

    def commit(self) -> None:
        if self.temporary is None:
            self.handle.flush()
            return
        self.handle.close()
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(self.temporary, 0o666 & ~umask)  # mkstemp's file is private; an output file is not
        os.replace(self.temporary, self.target)
        self.temporary = None

    def discard(self) -> None:
        """Remove the temporary file unless it was committed; the target is left as it was."""
        if self.target is None:
            self.handle.flush()  # what was streamed out before an error was found is out
        elif self.temporary is not None:
            self.handle.close()
            self.temporary.unlink(missing_ok=True)
            self.temporary = None


def _buffered_stdout() -> BinaryIO:
    """Stdout as a buffered binary file. Under ``python -u`` sys.stdout.buffer is a raw file, whose partial
    write to a pipe whose reader has left would silently drop the rest instead of failing."""
    sys.stdout.flush()
    try:
        descriptor = sys.stdout.fileno()
    except (AttributeError, OSError):  # replaced in-process (a capture): not a pipe, no partial writes
        return sys.stdout.buffer
    return open(descriptor, "wb", closefd=False)  # noqa: SIM115 - lives as long as the command


class _SampleWriter:
    """Writes samples as they come, in batches, counting them and measuring the TCP path.

    Nothing reaches the handle before the first sample: a plan rejected before its first sample leaves
    stdout empty.
    """

    def __init__(self, handle: BinaryIO) -> None:
        self.handle = handle
        self.count = 0
        self.path_length = 0.0
        self._last_position = None

    def __enter__(self) -> _SampleWriter:
        return self

    def __exit__(self, *exc_info: object) -> None:
        return None

    def write(self, samples: Samples) -> None:
        import numpy as np

        if len(samples) == 0:
            return
        if self._last_position is not None:  # the step from the previous chunk's last sample
            self.path_length += float(np.linalg.norm(samples.pose[0, :3] - self._last_position))
        self.path_length += samples.path_length()
        self._last_position = samples.pose[-1, :3].copy()
        if self.count == 0:
            self._begin()
        for start in range(0, len(samples), ROWS_PER_BATCH):
            batch = _rows(samples, start, start + ROWS_PER_BATCH)
            self._write_batch(batch, self.count)
            self.count += len(batch)

    def _begin(self) -> None:
        """Write what comes before the first sample."""

    def _write_batch(self, samples: Samples, first_number: int) -> None:
        raise NotImplementedError

    def finish(self, diagnostics: list[dict], summary: dict) -> None:
        """Called once after the last sample, only when the plan has no errors."""
        self.handle.flush()


def _rows(samples: Samples, start: int, stop: int) -> Samples:
    return type(samples)(*(getattr(samples, name)[start:stop] for name in type(samples).__slots__))


def _row_values(samples: Samples, first_number: int) -> zip:
    """Each sample's values in CSV column order, as Python numbers (what %-formatting is fastest on)."""
    columns = [
        range(first_number, first_number + len(samples)),
        samples.line.tolist(),
        samples.statement.tolist(),
        samples.segment.tolist(),
        samples.u.tolist(),
        *samples.pose.T.tolist(),
        *samples.joints.T.tolist(),
        samples.gripper.tolist(),
    ]
    return zip(*columns, strict=True)


class _CsvWriter(_SampleWriter):
    def _begin(self) -> None:
        from .core.planner import CSV_COLUMNS

        self.handle.write((",".join(CSV_COLUMNS) + "\n").encode())

    def _write_batch(self, samples: Samples, first_number: int) -> None:
        self.handle.write("".join(map(_CSV_LINE.__mod__, _row_values(samples, first_number))).encode())


class _JsonWriter(_SampleWriter):
    """``{"columns": […], "samples": [[…], …], "diagnostics": […], "summary": {…}}``, streamed row by row."""

    def _begin(self) -> None:
        from .core.planner import CSV_COLUMNS

        self.handle.write(f'{{"columns": {json.dumps(list(CSV_COLUMNS))},\n"samples": [\n'.encode())

    def _write_batch(self, samples: Samples, first_number: int) -> None:
        separator = ",\n" if first_number else ""
        rows = ",\n".join(map(_JSON_ROW.__mod__, _row_values(samples, first_number)))
        self.handle.write((separator + rows).encode())

    def finish(self, diagnostics: list[dict], summary: dict) -> None:
        tail = (
            f'\n],\n"diagnostics": {json.dumps(diagnostics, ensure_ascii=False)},\n"summary": {json.dumps(summary)}}}\n'
        )
        self.handle.write(tail.encode())
        super().finish(diagnostics, summary)


class _NpzWriter(_SampleWriter):
    """numpy's ``.npz``: one ``.npy`` per array. Each array is spooled to its own temporary file as the
    chunks come (a zip entry must be written in one go), then the archive is assembled from them."""

    def __init__(self, handle: BinaryIO) -> None:
        super().__init__(handle)
        self._spool = tempfile.TemporaryDirectory(prefix="virbot-npz-")
        self._parts = {name: open(Path(self._spool.name, name), "wb") for name in NPZ_ARRAYS}  # noqa: SIM115

    def __exit__(self, *exc_info: object) -> None:
        for part in self._parts.values():
            part.close()
        self._spool.cleanup()

    def _write_batch(self, samples: Samples, first_number: int) -> None:
        import numpy as np

        for name, part in self._parts.items():
            part.write(np.ascontiguousarray(getattr(samples, name)).tobytes())

    def finish(self, diagnostics: list[dict], summary: dict) -> None:
        import shutil
        import zipfile

        import numpy as np

        from .core.planner import Samples

        layout = Samples.empty(0)  # the dtype and the per-sample shape of each array
        with zipfile.ZipFile(self.handle, "w", zipfile.ZIP_STORED, allowZip64=True) as archive:
            for name, part in self._parts.items():
                part.close()
                template = getattr(layout, name)
                header = {
                    "descr": np.lib.format.dtype_to_descr(template.dtype),
                    "fortran_order": False,
                    "shape": (self.count, *template.shape[1:]),
                }
                entry_name = f"{name}.npy"
                with archive.open(entry_name, "w", force_zip64=True) as entry, open(part.name, "rb") as data:
                    np.lib.format.write_array_header_1_0(entry, header)
                    shutil.copyfileobj(data, entry, 1 << 20)
        super().finish(diagnostics, summary)


_WRITERS: dict[str, type[_SampleWriter]] = {"csv": _CsvWriter, "json": _JsonWriter, "npz": _NpzWriter}


# ---------------------------------------------------------------------------------------------------------
# plot


def _plot(options: argparse.Namespace) -> int:
    import shutil

    from rich.console import Console

    from .core.check import check_file
    from .core.plot import MIN_HEIGHT, MIN_WIDTH, legend, render_views
    from .core.workspace import WorkspaceError

    try:
        result = check_file(options.file)
    except WorkspaceError as error:
        _say(str(error))
        return EXIT_USAGE
    _print_diagnostics(result.diagnostics, options.file)
    if result.plan is None:  # not a workspace, or a path too long to hold: nothing to draw
        return EXIT_ERRORS
    width = options.width or shutil.get_terminal_size((PLOT_FALLBACK_WIDTH, 24)).columns
    views = 3 if options.view == "all" else 1
    height = options.height or _plot_height(width, views)
    narrowest = views * MIN_WIDTH + PLOT_VIEW_GAP * (views - 1)
    if width < narrowest:
        given = f"--width {width}" if options.width else f"the terminal ({width} columns)"
        what = "three views side by side" if views == 3 else "a view"
        instead = ", or one view with --view top, front or side" if views == 3 else ""
        _say(f"plot: {given} is too narrow for {what}: give --width {narrowest} or more{instead}")
        return EXIT_USAGE
    if height < MIN_HEIGHT:
        _say(f"plot: --height {height} is too low for a view: give --height {MIN_HEIGHT} or more")
        return EXIT_USAGE
    scene = _scene(result)
    console = Console(width=width, highlight=False)
    console.print(render_views(scene, options.view, width, height))
    console.print(legend(scene, width))
    return EXIT_ERRORS if result.errors else EXIT_OK


def _plot_height(width: int, views: int) -> int:
    """Lines for views side by side in ``width``: a braille dot is about as tall as wide, so about half as
    many lines as a view has columns, plus the title and axis lines; never taller than a screen."""
    view_width = (width - 2 * (views - 1)) // views
    return max(8, min(view_width // 2 + 3, 40))


def _scene(result: CheckResult) -> Scene:
    """The plot of a checked workspace: the path, its control points, the arm at the path's end."""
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
    arm = robot.fk_frames(samples.joints[-1] if samples.status[-1] == OK else robot.home_joints)
    return Scene(
        path=samples.pose[:, :3],
        control_points=poses[:, :3],
        control_ok=[ok for _, ok in points.values()],
        labels=list(points),
        arm=arm,
        ghosts=ghost_strokes(poses) if parameters.ghost_gripper and len(poses) else None,
        tcp=arm[-1] if parameters.show_tcp else None,
    )

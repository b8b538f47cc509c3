"""``virbot run FILE``: plan and validate a program and write its samples (csv, json or npz), two-pass or
streamed chunk by chunk (``--strategy fused``)."""

from __future__ import annotations

import argparse
import os
import stat
import sys
import time
from typing import TYPE_CHECKING

from .common import (
    EXIT_ERRORS,
    EXIT_OK,
    EXIT_USAGE,
    load,
    output_name,
    parameter_type,
    print_diagnostics,
    say,
    tell,
    write_failed,
    writes_over_the_workspace,
)

if TYPE_CHECKING:
    from ..core.diagnostics import Diagnostic
    from ..core.planning import PlanParameters
    from ..core.statements import Statement
    from ..core.workspace import Workspace
    from ..output import Writer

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


def add_parser(commands: argparse._SubParsersAction) -> None:
    from ..core.parameters import PARAMETERS
    from ..output import SAMPLE_FORMATS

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
        rule = PARAMETERS[name]
        if rule.choices:
            run.add_argument(f"--{name}", choices=rule.choices, help=f"{rule.description} (overrides the file's)")
        else:
            run.add_argument(
                f"--{name}",
                type=parameter_type(rule),
                metavar=metavar,
                help=f"{rule.description}: {rule.expectation} (overrides the file's)",
            )
    run.set_defaults(handler=run_program)


def run_program(options: argparse.Namespace) -> int:
    from ..core.check import plan_parameters
    from ..core.diagnostics import counted as count
    from ..core.file_targets import reason, utf8_text
    from ..core.parameters import ignored_parameter_warning, parameter_warning
    from ..core.planning import format_duration
    from ..output import SAMPLE_FORMATS, STDOUT, Output, OutputRefused, sample_format_for

    started = time.perf_counter()
    writer_class = SAMPLE_FORMATS[options.format or sample_format_for(options.out)]
    to_stdout = options.out in (None, STDOUT)
    if writer_class.binary and _on_a_terminal(None if to_stdout else options.out):  # it would garble the screen
        binary = writer_class.suffix.lstrip(".")
        if to_stdout:
            say(f"{binary} is binary: give --out PATH, or redirect stdout to a file")
        else:
            say(f"cannot write {output_name(options.out)}: it is a terminal, and {binary} is binary: give --out a file")
        return EXIT_USAGE
    workspace, diagnostics = load(options.file)
    overrides = {name: getattr(options, name) for name in RUN_PARAMETERS}
    for name, value in overrides.items():
        warning = parameter_warning(name, value) if value is not None else None
        if warning:
            say(f"warning: --{name}: {warning}")
    params = plan_parameters(workspace, **overrides)
    ignored = ignored_parameter_warning({name: getattr(params, name) for name in RUN_PARAMETERS})
    if ignored and any(overrides[name] is not None for name in ("tension", "parameterization")):
        say(f"warning: --{ignored[0]}: {ignored[1]}")
    if writes_over_the_workspace(options.out, options.file, "samples"):
        return EXIT_USAGE
    try:
        output = Output(options.out, writer_class)
    except OSError as error:
        say(f"cannot write {output_name(options.out)}: {reason(error)}")
        return EXIT_USAGE
    writer = output.writer
    try:
        with output:
            planner = _plan_fused if params.strategy == "fused" else _plan_two_pass
            diagnostics, statements, duration = planner(workspace, diagnostics, params, writer)
            print_diagnostics(diagnostics, options.file)
            if any(d.is_error for d in diagnostics):
                return EXIT_ERRORS
            summary = {
                "file": utf8_text(options.file),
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
            writer.finish([{"file": utf8_text(options.file), **d.to_dict()} for d in diagnostics], summary)
    except OutputRefused as refusal:
        say(str(refusal))
        return EXIT_ERRORS
    except OSError as error:
        return write_failed(output.destination.name, error)
    tell(
        f"{options.file}: {count(writer.count, 'sample')}, {writer.path_length:.1f} mm path, "
        f"{count(len(statements), 'statement')} taking {format_duration(duration)}, {params.strategy}, "
        f"{time.perf_counter() - started:.2f} s -> {output.destination.name}",
    )
    return EXIT_OK


def _on_a_terminal(path: str | None) -> bool:
    """Whether stdout (``path`` None) or ``path`` is a terminal (/dev/tty, /dev/stdout in a shell): a character
    device that is one, opened without becoming the process's controlling terminal, and closed; nothing else is
    opened here, not a FIFO, whose reader would see the close as the end."""
    if path is None:
        return sys.stdout is not None and sys.stdout.isatty()
    try:
        if not stat.S_ISCHR(os.stat(path).st_mode):
            return False
        descriptor = os.open(path, os.O_WRONLY | os.O_NOCTTY | os.O_NONBLOCK)
    except OSError:  # missing, say, or not to be opened: the writing says why
        return False
    try:
        return os.isatty(descriptor)
    finally:
        os.close(descriptor)


def _plan_two_pass(
    workspace: Workspace, diagnostics: list[Diagnostic], params: PlanParameters, writer: Writer
) -> tuple[list[Diagnostic], list[Statement], float]:
    """Validate the whole path, then write it; the diagnostics, the statements and the program's duration."""
    from ..core.check import check_workspace

    result = check_workspace(workspace, diagnostics, params=params, file_positions=True)
    if result.ok:
        writer.write(result.plan.samples)
    return result.diagnostics, result.statements, result.plan.duration if result.plan else 0.0


def _plan_fused(
    workspace: Workspace, diagnostics: list[Diagnostic], params: PlanParameters, writer: Writer
) -> tuple[list[Diagnostic], list[Statement], float]:
    """Write chunk by chunk as the path is planned; what is known before the first sample is checked first."""
    from ..core.check import in_file, parse_workspace
    from ..core.collision import World
    from ..core.diagnostics import sort_key
    from ..core.planning import plan_stream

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

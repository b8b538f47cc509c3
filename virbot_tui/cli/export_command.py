"""``virbot export FILE --to FORMAT``: the timed trajectory for ROS 2, Kutzer's ScorBot Toolbox or as
fixed-rate CSV (the formats are ``virbot_tui.output.exports``')."""

from __future__ import annotations

import argparse
import time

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

# `virbot export`'s options that only some formats take (the formats say which: output.exports).
EXPORT_OPTIONS = {
    "tolerance": "--tolerance",
    "rate": "--rate",
    "max_rows": "--max-rows",
    "sim": "--sim",
    "joint_names": "--joint-names",
}


def add_parser(commands: argparse._SubParsersAction) -> None:
    from ..core.parameters import EXPORT_MAX_ROWS, EXPORT_RATE, EXPORT_TOLERANCE
    from ..output.exports import EXPORT_FORMATS, ROS2_JOINT_NAMES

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
        type=parameter_type(EXPORT_TOLERANCE),
        metavar="MM",
        help=f"ros2, kutzer: {EXPORT_TOLERANCE.description}: {EXPORT_TOLERANCE.expectation} "
        f"(default {EXPORT_TOLERANCE.default:g})",
    )
    export.add_argument(
        "--rate",
        type=parameter_type(EXPORT_RATE),
        metavar="HZ",
        help=f"csv: {EXPORT_RATE.description}: {EXPORT_RATE.expectation} (default {EXPORT_RATE.default:g})",
    )
    export.add_argument(
        "--max-rows",
        type=parameter_type(EXPORT_MAX_ROWS),
        metavar="N",
        help=f"csv: {EXPORT_MAX_ROWS.description}: {EXPORT_MAX_ROWS.expectation} (default {EXPORT_MAX_ROWS.default:,})",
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
    export.set_defaults(handler=export_program)


def _joint_names(text: str) -> tuple[str, ...]:
    from ..output.exports import checked_joint_names

    try:
        return checked_joint_names([name.strip() for name in text.split(",")])
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


def export_program(options: argparse.Namespace) -> int:
    from ..core.check import check_workspace
    from ..core.diagnostics import counted
    from ..core.file_targets import reason
    from ..core.planning import format_duration
    from ..output.exports import EXPORT_FORMATS, CannotOpen, ExportOptions, ExportRefused, export_checked

    started = time.perf_counter()
    takes = EXPORT_FORMATS[options.to].options
    given = {name: getattr(options, name) for name in EXPORT_OPTIONS}
    refused = [EXPORT_OPTIONS[name] for name, value in given.items() if value is not None and name not in takes]
    if refused:
        taken = " and ".join(EXPORT_OPTIONS[name] for name in EXPORT_OPTIONS if name in takes) or "none of them"
        say(f"export: --to {options.to} does not take {', '.join(refused)} (it takes {taken})")
        return EXIT_USAGE
    if writes_over_the_workspace(options.out, options.file, "the export"):
        return EXIT_USAGE
    workspace, diagnostics = load(options.file)
    result = check_workspace(workspace, diagnostics, file_positions=True)
    print_diagnostics(result.diagnostics, options.file)
    if not result.ok:
        return EXIT_ERRORS
    chosen = ExportOptions(options.to, **{name: value for name, value in given.items() if value is not None})
    try:
        done = export_checked(result, chosen, options.out, options.file, keep=options.file)
    except ExportRefused as refusal:
        print_diagnostics(refusal.diagnostics, options.file)
        return EXIT_ERRORS
    except CannotOpen as error:
        say(f"cannot write {output_name(options.out)}: {reason(error)}")
        return EXIT_USAGE
    except OSError as error:
        return write_failed(output_name(options.out), error)
    print_diagnostics(done.warnings, options.file)
    tell(
        f"{options.file}: {counted(done.count, done.noun)} ({options.to}), the program taking "
        f"{format_duration(result.plan.duration)}, {time.perf_counter() - started:.2f} s -> {done.destination}",
    )
    return EXIT_OK

"""``virbot check FILE…``: every diagnostic of each workspace file, as text or JSON."""

from __future__ import annotations

import argparse
import json

from .common import EXIT_ERRORS, EXIT_OK, EXIT_USAGE, printing, say, stdout_closed, tell


def add_parser(commands: argparse._SubParsersAction) -> None:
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
    check.set_defaults(handler=check_files)


def check_files(options: argparse.Namespace) -> int:
    from ..core.check import check_file
    from ..core.diagnostics import counted as count
    from ..core.file_targets import utf8_text
    from ..core.planning import format_duration
    from ..core.workspace import WorkspaceError

    if stdout_closed():
        return EXIT_USAGE
    reports: list[dict] = []
    durations: list[str] = []
    errors = warnings = unreadable = 0
    for name in options.files:
        try:
            result = check_file(name)
        except WorkspaceError as error:
            say(str(error))
            # every field of a report (a script reads duration_s of each), and why it could not be read
            unread = {"file": name, "error": str(error), "errors": 1, "warnings": 0, "duration_s": None}
            reports.append({**unread, "diagnostics": []})
            unreadable += 1
            continue
        if options.format == "text":
            with printing():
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
    with printing():  # and flushed: the summary comes after the diagnostics when both streams go to one place
        if options.format == "json":
            print(utf8_text(json.dumps(reports, indent=2, ensure_ascii=False, allow_nan=False)))
    checked = len(options.files) - unreadable
    summary = []
    if checked:
        found = f"{count(errors, 'error')}, {count(warnings, 'warning')}"
        summary.append(f"{found} in {count(checked, 'file')}")
    if unreadable:
        summary.append(f"{count(unreadable, 'file')} could not be read")
    for line in durations:
        tell(line)
    tell("; ".join(summary))
    return EXIT_USAGE if unreadable else EXIT_ERRORS if errors else EXIT_OK

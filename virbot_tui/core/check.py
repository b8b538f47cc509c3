"""Checking a workspace end to end: file, program and path diagnostics, and the plan they came from."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

from .collision import World
from .diagnostics import Diagnostic, Span, sort_key
from .language import parse_program
from .planning import PathTooLong, Plan, PlanParameters, plan
from .robot import RobotModel
from .statements import Statement
from .workspace import Workspace, load_workspace


@dataclass(slots=True)
class CheckResult:
    """What checking a workspace found. ``plan`` is None when the file or the program could not be planned."""

    workspace: Workspace | None
    diagnostics: list[Diagnostic]
    statements: list[Statement] = field(default_factory=list)
    plan: Plan | None = None

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.is_error]

    @property
    def ok(self) -> bool:
        return not self.errors


def plan_parameters(workspace: Workspace, **overrides: object) -> PlanParameters:
    """The planner's parameters from a workspace, with command-line overrides (None means keep)."""
    return replace(workspace.parameters, **{k: v for k, v in overrides.items() if v is not None})


def parse_workspace(workspace: Workspace) -> tuple[list[Statement], list[Diagnostic]]:
    """The program's statements and its diagnostics (the language's, and a warning for an empty program)."""
    # A point the loader rejected is still defined: its own diagnostic says what is wrong with it, so the
    # program's uses of it are not "unknown" (the planner skips the statements that use it).
    defined = workspace.point_names()  # in file order, as the messages list them
    statements, diagnostics = parse_program(
        workspace.program,
        first_line=workspace.program_line,
        first_column=workspace.program_column,
        known_points=defined,
    )
    if not workspace.program.strip():
        diagnostics.append(
            Diagnostic.at(
                Span(workspace.program_line, 1, 2),
                "warning",
                "syntax",
                "the program is empty",
                "write a statement such as 'GS FRONT P1 P2 P3 P4;'",
            )
        )
    return statements, diagnostics


def in_file(workspace: Workspace, program_diagnostics: list[Diagnostic]) -> list[Diagnostic]:
    """The program's diagnostics moved from their place in the program text to their place in the file.

    The two differ only when the program is a basic string with escapes (``program = "GP P1;\\nHOME;"``, as
    TOML libraries write it): the app's editor shows the program text, a text editor opening the file needs
    the file's place.
    """
    positions = workspace.program_positions()

    def moved(diagnostic: Diagnostic) -> Diagnostic:
        span = positions.in_file(Span(diagnostic.line, diagnostic.column, diagnostic.end_column))
        caused = tuple(moved(folded) for folded in diagnostic.caused)
        return replace(diagnostic, line=span.line, column=span.column, end_column=span.end_column, caused=caused)

    return [moved(diagnostic) for diagnostic in program_diagnostics]


def check_workspace(
    workspace: Workspace,
    load_diagnostics: list[Diagnostic] | None = None,
    *,
    params: PlanParameters | None = None,
    robot: RobotModel | None = None,
    file_positions: bool = False,
) -> CheckResult:
    """Parse the program and plan it; every diagnostic of the file, sorted by position.

    The program's diagnostics are placed in the program text as the app's editor shows it, or, with
    ``file_positions``, in the file (see ``in_file``).
    """
    statements, program_diagnostics = parse_workspace(workspace)
    params = params or plan_parameters(workspace)
    result = None
    try:
        result = plan(
            statements, workspace.points, params, robot or workspace.robot(), world=World(workspace.obstacles)
        )
        program_diagnostics += result.diagnostics
    except PathTooLong as exc:
        program_diagnostics.append(
            Diagnostic.at(
                Span(workspace.program_line, 1, 2),
                "error",
                "invalid-parameter",
                str(exc),
                "virbot run --strategy fused holds only a chunk of the path at a time",
            )
        )
    if file_positions:
        program_diagnostics = in_file(workspace, program_diagnostics)
    diagnostics = sorted(list(load_diagnostics or []) + program_diagnostics, key=sort_key)
    return CheckResult(workspace, diagnostics, statements, result)


def check_file(path: Path | str, **overrides: object) -> CheckResult:
    """Load and check a workspace file, every diagnostic at its place in the file. Raises WorkspaceError
    when the file cannot be read at all. The workspace is read, not parsed for editing (see
    ``load_workspace``)."""
    workspace, diagnostics = load_workspace(path, editable=False)
    if workspace is None:
        return CheckResult(None, sorted(diagnostics, key=sort_key))
    return check_workspace(workspace, diagnostics, params=plan_parameters(workspace, **overrides), file_positions=True)

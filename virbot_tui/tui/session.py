"""The app's central state, free of Textual: the open workspace, the typed program, the arm, unsaved changes.

Panes change the workspace only through :meth:`Session.edit`, which first stores what was typed in the
editor (the editor keeps its text here while the user types and the workspace gets it before any other
change or a save), so that an edit never loses or overwrites typing.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Literal, TypeVar

import numpy as np

from ..core import ER4PC, Approach, Diagnostic, GoSmooth, RobotModel
from ..core.language import parse_program
from ..core.workspace import Workspace, WorkspaceError, load_workspace, new_workspace, save_workspace

Result = TypeVar("Result")
UNTITLED = "untitled.toml"
# What can change: parts of the workspace, the pane's approach, what was typed, or the whole file.
Part = Literal["points", "control_points", "parameters", "program", "approach", "typing", "file"]
Listener = Callable[[frozenset[Part]], None]


class OpenFailed(Exception):
    """A file that cannot be used as a workspace: the message says why, ``diagnostics`` where."""

    def __init__(self, message: str, diagnostics: list[Diagnostic] | None = None) -> None:
        super().__init__(message)
        self.diagnostics = diagnostics or []


@dataclass
class Session:
    workspace: Workspace
    file_diagnostics: list[Diagnostic] = field(default_factory=list)
    bundled_demo: bool = False
    robot: RobotModel = field(default_factory=ER4PC)
    posture: np.ndarray = field(init=False)  # the arm's joints, degrees; it starts at HOME
    approach: Approach = Approach.FRONT  # the Control Points pane's approach, for validation and GS
    listener: Listener | None = None  # told at once of every change, so planning starts without a frame's delay
    _typed_program: str | None = None
    _edited: bool = False  # changed through edit() since the last save
    _saved_program: str = field(init=False)

    def __post_init__(self) -> None:
        self.posture = self.robot.home_joints.copy()
        self._saved_program = self.workspace.program

    @property
    def dirty(self) -> bool:
        """Unsaved changes: an edit, or typing that did not end where the saved program was."""
        return self._edited or self.program_text != self._saved_program

    @property
    def display_name(self) -> str:
        return self.workspace.path.name if self.workspace.path else UNTITLED

    @property
    def program_text(self) -> str:
        """The program as the editor has it, typed but maybe not yet stored in the workspace."""
        return self.workspace.program if self._typed_program is None else self._typed_program

    def type_program(self, text: str) -> None:
        """Remember the editor's text (a change of it is a "typing" change)."""
        if text != self.program_text:
            self._typed_program = text
            self.changed("typing")

    def store_program(self) -> None:
        """Write the typed program into the workspace; ValueError when TOML cannot hold it."""
        if self._typed_program is not None:
            self.workspace.set_program(self._typed_program)
            self._typed_program = None

    def edit(self, change: Callable[[Workspace], Result], *parts: Part) -> Result:
        """Apply ``change``, which changes these parts of the workspace; its ValueError (the reason) propagates."""
        self.store_program()
        result = change(self.workspace)
        self._edited = True
        self.changed(*parts)
        return result

    def set_approach(self, approach: Approach) -> None:
        if approach is not self.approach:
            self.approach = approach
            self.changed("approach")

    def changed(self, *parts: Part) -> None:
        if self.listener is not None:
            self.listener(frozenset(parts))

    def planning_snapshot(self) -> Workspace:
        """A copy of what planning reads, safe to hand to a worker thread while the user keeps editing."""
        workspace = self.workspace
        return replace(
            workspace,
            program=self.program_text,
            points=dict(workspace.points),
            control_points=list(workspace.control_points),
        )

    @property
    def must_save_as(self) -> bool:
        """The bundled demo is never overwritten, and a new workspace has no file yet."""
        return self.bundled_demo or self.workspace.path is None

    def save(self, path: Path | None = None, *, overwrite: bool = False) -> Path:
        """Save atomically (to ``path``: save as); ValueError or WorkspaceError with the reason, SaveRefused
        when the save would lose what is on disk and ``overwrite`` is not given (see ``save_workspace``)."""
        if path is None and self.must_save_as:
            raise ValueError("choose a file name to save to")
        if path is not None and self.bundled_demo and _same_file(path, self.workspace.path):
            raise ValueError("the bundled demo is read-only: choose another file name")
        self.store_program()
        written = save_workspace(self.workspace, path, overwrite=overwrite)
        self._edited = False
        self._saved_program = self.workspace.program
        if path is not None:
            self.bundled_demo = False
        return written


def _same_file(a: Path, b: Path | None) -> bool:
    return b is not None and Path(a).resolve() == Path(b).resolve()


def open_session(path: Path, *, bundled_demo: bool = False) -> Session:
    """A session on the workspace at ``path``; a missing file gives a new workspace that saves there.

    OpenFailed when the file exists but cannot be used; the file is then left as it is.
    """
    path = Path(path)
    if not path.exists() and not bundled_demo:
        workspace = new_workspace()
        workspace.path = path
        return Session(workspace)
    try:
        workspace, diagnostics = load_workspace(path)
    except WorkspaceError as error:
        raise OpenFailed(str(error)) from None
    if workspace is None:
        count = sum(d.is_error for d in diagnostics)
        raise OpenFailed(
            f"{path.name} cannot be used as a workspace ({count} error{'s' if count != 1 else ''})",
            diagnostics,
        )
    return Session(workspace, diagnostics, bundled_demo=bundled_demo, approach=first_gs_approach(workspace))


def first_gs_approach(workspace: Workspace) -> Approach:
    """The approach of the program's first GS, which the Control Points pane starts with (else FRONT)."""
    statements, _ = parse_program(workspace.program)
    return next((s.approach for s in statements if isinstance(s, GoSmooth)), Approach.FRONT)


def empty_session() -> Session:
    """A new workspace without a file: what the app shows when the file it was given cannot be used."""
    return Session(new_workspace())

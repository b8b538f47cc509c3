"""The app's central state, free of Textual: the open workspace, the typed program, the arm, unsaved changes.

The program is the editor's: the session reads the editor's text as it is at that moment
(:meth:`Session.follow_editor`), whenever it needs the program, rather than a copy a message brought, which
keys typed since may have overtaken. The workspace changes only through :meth:`Session.apply` (and its undo
and redo), which first stores what was typed, so that an edit never loses or overwrites typing. The history
of edits is the session's: it survives saves, and another file opened is another session.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ...core import ER4PC, Approach, Diagnostic, GoSmooth, RobotModel
from ...core.diagnostics import counted
from ...core.errors import EditRefused
from ...core.language import parse_program
from ...core.workspace import (
    Workspace,
    WorkspaceError,
    editing_problems,
    load_workspace,
    new_workspace,
    save_workspace,
)
from .edits import Done, Edit, History, Step

UNTITLED = "untitled.toml"
_OPENINGS = itertools.count()  # each session's number: another one is another file in the editor


@dataclass(frozen=True)
class ProgramText:
    """The program as the editor shows it, and where its first character is in the file (1-based).
    ``opening``: the session it is of; another one means another file, whose undo history starts afresh."""

    text: str
    line: int
    column: int
    opening: int = 0


@dataclass(frozen=True)
class FailedFile:
    """A file that could not be opened, shown in an untitled workspace: its name and its problems."""

    name: str
    diagnostics: tuple[Diagnostic, ...]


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
    # A file that could not be opened: ``file_diagnostics`` are its problems, not this (untitled) workspace's.
    failed_file: Path | None = None
    new_file: bool = False  # the file did not exist: this new workspace saves there
    history: History = field(default_factory=History)
    opening: int = field(default_factory=lambda: next(_OPENINGS))
    _typed_program: str | None = None
    _read_editor: Callable[[], str | None] = lambda: None  # the editor's text now; None: it shows none yet
    _editor_seen: str | None = None  # the editor's text when last read: a change since then is typing
    _saved_state: int = 0  # the history's state on disk
    _saved_program: str = field(init=False)
    _first_gs_approach: Approach = field(init=False)

    def __post_init__(self) -> None:
        self.posture = self.robot.home_joints.copy()
        self._saved_program = self.workspace.program
        self._first_gs_approach = first_gs_approach(self.workspace)

    @property
    def dirty(self) -> bool:
        """Unsaved changes: edits (not all undone), or typing that did not end where the saved program was."""
        return self.history.state != self._saved_state or self.program_text != self._saved_program

    @property
    def approach(self) -> Approach:
        """The Control Points list's approach: the workspace's, else that of the first GS of the program as it
        was opened, else FRONT."""
        return self.workspace.approach or self._first_gs_approach

    @property
    def display_name(self) -> str:
        return self.workspace.path.name if self.workspace.path else UNTITLED

    @property
    def program_text(self) -> str:
        """The program as the editor has it now, typed but maybe not yet stored in the workspace."""
        self.catch_up()
        return self._program_known

    @property
    def _program_known(self) -> str:
        return self.workspace.program if self._typed_program is None else self._typed_program

    @property
    def failed(self) -> FailedFile | None:
        if self.failed_file is None:
            return None
        return FailedFile(self.failed_file.name, tuple(self.file_diagnostics))

    @property
    def program(self) -> ProgramText:
        text = self.program_text
        return ProgramText(text, self.workspace.program_line, self.workspace.program_column, self.opening)

    def follow_editor(self, read: Callable[[], str | None]) -> None:
        """Take the program from now on from ``read``, the editor's text as it is when called (None: the editor
        shows no program yet). What it holds now is not typing: it may be another file's, about to be replaced."""
        self._read_editor = read
        self._editor_seen = read()

    def catch_up(self) -> bool:
        """Take what was typed in the editor since it was last read; whether the program changed."""
        text = self._read_editor()
        if text is None or text == self._editor_seen:
            return False  # the editor's text is the one this program was made from (or an edit's since)
        self._editor_seen = text
        return self.type_program(text)

    def type_program(self, text: str) -> bool:
        """Remember the editor's text; whether it changed."""
        if text == self._program_known:
            return False
        self._typed_program = text
        return True

    def store_program(self) -> None:
        """Write the typed program into the workspace; EditRefused when TOML cannot hold it."""
        self.catch_up()
        if self._typed_program is not None:
            self.workspace.set_program(self._typed_program)
            self._typed_program = None

    def apply(self, edit: Edit) -> Done | None:
        """Make the change (None: there was nothing to change); its EditRefused, the refusal, propagates."""
        done = self._change(edit)
        if done is not None:
            self.history.did(done)
        return done

    def undo(self) -> Step | None:
        """Undo the last edit (the step's label says what it did: "delete P6"); None: there is none."""
        return self.history.undo(self._change)

    def redo(self) -> Step | None:
        return self.history.redo(self._change)

    def _change(self, edit: Edit) -> Done | None:
        self.store_program()
        done = edit.change(self.workspace, self.posture)
        if done is not None and done.workspace is not None:
            self.workspace = done.workspace
        return done

    def make_editable(self) -> None:
        """Parse a workspace opened with ``editable=False`` for editing; OpenFailed when it cannot be edited
        safely (as opening it editable would have said)."""
        problems = editing_problems(self.workspace)
        if problems:
            assert self.workspace.path is not None
            raise unusable(self.workspace.path, problems)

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
        """Save atomically (to ``path``: save as); EditRefused or WorkspaceError with the reason, SaveRefused
        when the save would lose what is on disk and ``overwrite`` is not given (see ``save_workspace``)."""
        if path is None and self.must_save_as:
            raise EditRefused("choose a file name to save to")
        if path is not None and self.bundled_demo and _same_file(path, self.workspace.path):
            raise EditRefused("the bundled demo is read-only: choose another file name")
        self.store_program()
        written = save_workspace(self.workspace, path, overwrite=overwrite)
        self._saved_state = self.history.state
        self._saved_program = self.workspace.program
        if path is not None:
            self.bundled_demo = False
        return written


def _same_file(a: Path, b: Path | None) -> bool:
    return b is not None and os.path.realpath(a) == os.path.realpath(b)  # Path.resolve raises on a symlink loop


def open_session(path: Path, *, bundled_demo: bool = False, editable: bool = True) -> Session:
    """A session on the workspace at ``path``; a missing file gives a new workspace that saves there.

    OpenFailed when the file exists but cannot be used; the file is then left as it is. ``editable`` False:
    read it only, and leave parsing it for editing (ten times the cost) to :meth:`Session.make_editable`.
    """
    path = Path(path)
    if not path.exists() and not bundled_demo:
        workspace = new_workspace()
        workspace.path = path
        return Session(workspace, new_file=True)
    try:
        workspace, diagnostics = load_workspace(path, editable=editable)
    except WorkspaceError as error:
        raise OpenFailed(str(error)) from None
    if workspace is None:
        raise unusable(path, diagnostics)
    return Session(workspace, diagnostics, bundled_demo=bundled_demo)


def unusable(path: Path, diagnostics: list[Diagnostic]) -> OpenFailed:
    count = sum(d.is_error for d in diagnostics)
    return OpenFailed(f"{path.name} cannot be used as a workspace ({counted(count, 'error')})", diagnostics)


def first_gs_approach(workspace: Workspace) -> Approach:
    """The approach of the program's first GS (else FRONT): the Control Points list's, when the file has none."""
    statements, _ = parse_program(workspace.program)
    return next((s.approach for s in statements if isinstance(s, GoSmooth)), Approach.FRONT)


def empty_session(failed: Path | None = None, problem: OpenFailed | None = None) -> Session:
    """A new workspace without a file; with ``failed``, shown in place of that file, which could not be used."""
    return Session(new_workspace(), list(problem.diagnostics) if problem else [], failed_file=failed)

"""Export from the app (REFERENCE §8): a dialog that asks for the format and the file, then exports the program as
it is in the editor, through the same code as ``virbot export``; the result or the refusal is shown.

Nothing is written when the program has errors or the format refuses it: the dialog stays open and lists why.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.widgets import Button, Input, Label, Static

from ...core.diagnostics import counted
from ...core.file_targets import reason
from ...core.visible import visible_lines
from ...output.exports import EXPORT_FORMATS, ExportOptions, ExportRefused, export_checked
from ..widgets.choice import Choice
from ..widgets.visible_input import VisibleInput
from .screens import Dialog, DialogScroll, PathSuggester

if TYPE_CHECKING:
    from ..app import VirbotApp

# What the dialog offers: a label, the options, and the end of the file name it suggests.
TARGETS: tuple[tuple[str, ExportOptions, str], ...] = (
    ("ROS 2 trajectory goals (YAML)", ExportOptions("ros2"), ".yaml"),
    ("ScorBot Toolbox script (MATLAB/Octave)", ExportOptions("kutzer"), ".m"),
    ("ScorBot Toolbox simulator script", ExportOptions("kutzer", sim=True), "_sim.m"),
    ("CSV at 100 Hz", ExportOptions("csv"), ".csv"),
)
EXPORT_SUFFIXES = (".yaml", ".m", ".csv")  # the files the path's completion offers
SHOWN_DIAGNOSTICS = 4


class ExportScreen(Dialog):
    """The format (← →) and the file (→ completes a folder or file name); enter exports, escape cancels."""

    BINDINGS = [
        Binding("escape", "cancel", "Cancel", id="dialog.cancel"),
        # Where no widget takes enter itself: on the format, as on the file.
        Binding("enter", "submit", "Export", show=False, id="export.submit"),
    ]
    AUTO_FOCUS = "#export-format"

    def __init__(self, stem: Path) -> None:
        super().__init__(classes="dialog")
        self.stem = stem  # the file name without its end: the workspace's
        self.target = 0

    def compose(self) -> ComposeResult:
        with Vertical(classes="dialog-box") as box:
            box.border_title = "Export the program"
            yield Static(
                "The program as it is in the editor, for the software that drives the arm. Tolerance 1 mm; "
                "virbot export on the command line takes other options.\n→ completes a folder or file name.",
                classes="dialog-message",
            )
            with Horizontal(classes="form-row"):
                yield Label("format", classes="form-label")
                yield Choice([(label, index) for index, (label, _, _) in enumerate(TARGETS)], 0, id="export-format")
            with Horizontal(classes="form-row"):
                yield Label("file", classes="form-label")
                yield VisibleInput(
                    self._suggested(0),
                    suggester=PathSuggester(EXPORT_SUFFIXES),
                    select_on_focus=False,
                    compact=True,
                    id="export-path",
                )
            with DialogScroll():
                yield Static("", id="form-error", classes="dialog-error")
            with Horizontal(classes="dialog-buttons"):
                yield Button("Export", variant="primary", id="ok")
                yield Button("Cancel", id="cancel")

    def _suggested(self, target: int) -> str:
        return f"{self.stem}{TARGETS[target][2]}"

    @on(Choice.Changed, "#export-format")
    def format_chosen(self, event: Choice.Changed) -> None:
        path = self.query_one("#export-path", Input)
        if path.value == self._suggested(self.target):  # the name was ours: it follows the format
            path.value = self._suggested(event.value)
        self.target = event.value

    @on(Input.Submitted)
    @on(Button.Pressed, "#ok")
    def action_submit(self) -> None:
        app: VirbotApp = self.app  # type: ignore[assignment]
        typed = self.query_one("#export-path", Input).value.strip()
        problem = export_from(app, TARGETS[self.target][1], typed)
        if problem is None:
            self.dismiss(typed)
        else:
            self.query_one("#form-error", Static).update(Text(visible_lines(problem)))

    @on(Button.Pressed, "#cancel")
    def action_cancel(self) -> None:
        self.dismiss(None)


async def open_export(app: VirbotApp) -> None:
    """The export dialog, its file named after the workspace, on screen before the next key is read."""
    session = app.session
    path = session.workspace.path
    folder = path.parent if path is not None and not session.bundled_demo else Path.cwd()
    await app.push_screen(ExportScreen(folder / Path(session.display_name).stem))


def export_from(app: VirbotApp, options: ExportOptions, typed: str) -> str | None:
    """Export the app's program now to the file ``typed``; why it was not, or None (and the app says what
    it wrote)."""
    if not typed:
        return "type a file name"
    path = Path(typed).expanduser()
    if path.is_dir():
        return f"{path} is a folder: add a file name"
    session = app.session
    workspace_path = session.workspace.path
    # realpath, not Path.resolve: a symlink loop is for the write to name (Path.resolve raises RuntimeError)
    if workspace_path is not None and os.path.realpath(path) == os.path.realpath(workspace_path):
        return "that is the workspace itself: choose another file"
    check = app.check_now()
    name = session.display_name
    try:
        # through devices only: a FIFO would freeze the app; keep: a goal file beside the path may be the workspace
        done = export_checked(check, options, path, name, through="devices", keep=workspace_path)
    except ExportRefused as refusal:
        listed = [d.format(name) for d in refusal.diagnostics if d.is_error][:SHOWN_DIAGNOSTICS]
        more = len([d for d in refusal.diagnostics if d.is_error]) - len(listed)
        return "\n".join(["Nothing was written:", *listed, *([f"… and {more} more"] if more > 0 else [])])
    except OSError as error:
        return f"cannot write {path}: {reason(error)}"
    warned = f"; {counted(len(done.warnings), 'warning')}" if done.warnings else ""
    written = path.name if done.destination == str(path) else done.destination  # several files: their names
    app.notify(
        f"{written}: {counted(done.count, done.noun)} ({EXPORT_FORMATS[options.format].name}){warned}",
        title="exported",
        severity="warning" if done.warnings else "information",
    )
    return None

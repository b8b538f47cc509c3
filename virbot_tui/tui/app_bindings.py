"""The app's own keys, those of no one pane: help, showing a pane, the run and its rate, files, undo, export.

The bindings are the one table of these actions: the footer, the help and the command palette read them.
"""

from __future__ import annotations

from textual.binding import Binding

from .commands import PANES
from .playback import rate_bindings

APP_BINDINGS = [
    # Function keys are the app's own: priority keeps the editor (which binds F6 and F7) from taking them.
    Binding(
        "f1",
        "help",
        "Help",
        id="app.help",
        priority=True,
        tooltip="the keys of every pane and a word on the language",
    ),
    Binding("question_mark", "help", "Help", show=False, id="app.help_question_mark"),
    *(
        Binding(
            pane.PANE_KEY,
            f"show_pane('{pane.PANE_ID}')",
            f"Show {pane.PANE_TITLE}",
            show=False,
            priority=True,
            id=f"app.show_{pane.PANE_ID}",
        )
        for pane in PANES
    ),
    Binding(
        "ctrl+t",
        "toggle_split",
        "Preview beside",
        show=False,
        id="app.split",
        priority=True,
        tooltip="below 118×34: show the preview beside the pane, to see the arm while jogging or editing",
    ),
    Binding(
        "f7",
        "run",
        "Run/pause",
        id="app.run",
        priority=True,
        tooltip="run the program in the preview; pause and resume it",
    ),
    Binding("f8", "stop", "Stop", id="app.stop", priority=True, tooltip="stop the run where the arm is"),
    *rate_bindings(),
    Binding("ctrl+s", "save", "Save", id="app.save", tooltip="save the workspace (comments are kept)"),
    Binding(
        "f12",
        "save_as",
        "Save as",
        show=False,
        id="app.save_as",
        priority=True,
        tooltip="save the workspace under another file name",
    ),
    Binding("ctrl+o", "open", "Open", show=False, id="app.open", tooltip="open another workspace file"),
    Binding(
        "f10",
        "new",
        "New workspace",
        show=False,
        id="app.new",
        priority=True,
        tooltip="start a new, empty workspace (asks first when there are unsaved changes)",
    ),
    # Not priority: the program editor keeps its own undo of the text.
    Binding(
        "ctrl+z",
        "undo",
        "Undo",
        id="app.undo",
        tooltip="undo the last change to the workspace: points, control points, parameters, the approach "
        "(in the program editor, its own undo of the text)",
    ),
    Binding("ctrl+y", "redo", "Redo", id="app.redo", tooltip="redo what was undone"),
    Binding(
        "f9",
        "export",
        "Export",
        show=False,
        id="app.export",
        priority=True,
        tooltip="write the program for ROS 2, Kutzer's ScorBot Toolbox or as CSV",
    ),
    Binding(
        "ctrl+q",
        "quit",
        "Quit",
        id="app.quit",
        priority=True,
        tooltip="quit (asks first when there are unsaved changes)",
    ),
]

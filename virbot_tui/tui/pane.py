"""What every pane shares: its place in the layout, its key, the session, and fast table updates."""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from typing import ClassVar

from rich.cells import cell_len
from rich.text import Text
from textual.containers import Vertical
from textual.content import Content
from textual.widget import Widget
from textual.widgets import DataTable

from ..core.workspace import Workspace
from .session import Part, Session


class Pane(Vertical):
    """One of the app's windows. At 80 columns only the chosen one shows; at 120×40 all of them do."""

    PANE_ID: ClassVar[str] = ""  # its id in the layout
    PANE_TITLE: ClassVar[str] = ""
    PANE_KEY: ClassVar[str] = ""  # the function key that shows and focuses it

    def __init__(self, **kwargs) -> None:
        super().__init__(id=self.PANE_ID, **kwargs)
        # A Content, not a str: a str is markup, where "[F2]" would be taken for a style and vanish.
        self.border_title = Content(f"{self.PANE_TITLE} [{self.PANE_KEY.upper()}]")

    @property
    def session(self) -> Session:
        """The app's session: opening a file replaces it, so it is looked up each time."""
        return self.app.session  # type: ignore[attr-defined]

    @property
    def main_widget(self) -> Widget:
        """Where the focus goes when the pane is chosen."""
        return self

    def set_subtitle(self, subtitle: str) -> None:
        """Setting a border title repaints the whole pane: only do it when it changes."""
        if str(self.border_subtitle or "") != subtitle:
            self.border_subtitle = subtitle

    def component_style(self, name: str):
        """A rich Style from the app's stylesheet, so colours follow the theme."""
        return self.get_component_rich_style(name, partial=True)

    def edit_workspace(self, change: Callable[[Workspace], object], *parts: Part) -> str | None:
        """Change these parts of the workspace; the workspace's reason when it refuses."""
        try:
            self.session.edit(change, *parts)
        except ValueError as error:
            return str(error)
        return None

    def edit_or_notify(self, change: Callable[[Workspace], object], *parts: Part) -> bool:
        """Like edit_workspace, for a key press: a refusal becomes a notification. True when done."""
        problem = self.edit_workspace(change, *parts)
        if problem is not None:
            self.notify(problem, severity="error")
        return problem is None


Row = Sequence[Text | str]


class RowTable(DataTable):
    """A DataTable whose row i shows item i of a list, redrawing only the rows whose item changed.

    Rebuilding a DataTable measures every cell: a reorder in a list of a thousand points changes two
    rows, and adding or removing one adds or removes only the last row.
    """

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self._shown: list[Hashable] = []

    def show(self, keys: Sequence[Hashable], render: Callable[[int], Row]) -> None:
        """``keys[i]`` identifies what row i shows (equal keys: nothing to redraw); ``render(i)`` draws it."""
        columns = list(self.columns.values())
        for index, (old, new) in enumerate(zip(self._shown, keys, strict=False)):
            if old != new:
                for column, value in zip(columns, render(index), strict=True):
                    # DataTable re-measures a whole column to narrow it, so it is only ever widened here.
                    plain = value.plain if isinstance(value, Text) else value
                    wider = column.auto_width and cell_len(plain) > column.content_width
                    self.update_cell(str(index), column.key, value, update_width=wider)
        for index in range(len(self._shown), len(keys)):
            self.add_row(*render(index), key=str(index))
        for index in range(len(self._shown) - 1, len(keys) - 1, -1):
            self.remove_row(str(index))
        self._shown = list(keys)

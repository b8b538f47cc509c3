"""What every pane shares: its place in the layout, its key, asking the app for edits, fast table updates.

Panes draw only from the reactive attributes the app binds to them (``data_bind``) and ask the app for every
change with a message; they never reach into the app's state or into one another.
"""

from __future__ import annotations

import asyncio
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass
from typing import ClassVar

from rich.cells import cell_len
from rich.text import Text
from textual.binding import Binding
from textual.containers import Vertical
from textual.content import Content
from textual.message import Message
from textual.screen import Screen
from textual.widget import Widget
from textual.widgets import DataTable

from .edits import Edit


class Pane(Vertical):
    """One of the app's windows. At 80 columns only the chosen one shows; at 120×40 all of them do."""

    PANE_ID: ClassVar[str] = ""  # its id in the layout
    PANE_TITLE: ClassVar[str] = ""
    PANE_KEY: ClassVar[str] = ""  # the function key that shows and focuses it
    HELP_ALSO: ClassVar[tuple[Binding, ...]] = ()  # the keys of widgets inside it, for the help

    @dataclass
    class EditRequested(Message):
        """Apply ``edit`` to the workspace. ``outcome``, when given, gets the refusal's reason or None."""

        edit: Edit
        outcome: asyncio.Future[str | None] | None = None

    def __init__(self, **kwargs) -> None:
        super().__init__(id=self.PANE_ID, **kwargs)
        # A Content, not a str: a str is markup, where "[F2]" would be taken for a style and vanish.
        self.border_title = Content(f"{self.PANE_TITLE} [{self.PANE_KEY.upper()}]")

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

    def ask(self, message: Message) -> None:
        """Send a message up to the app, the one that handles what panes ask for.

        Straight to it rather than bubbling through the containers in between, none of which handles it:
        each hop waits its turn behind whatever the screen is drawing, and the app gets the messages of all
        panes in the order they were sent (typing, then the save that follows it).
        """
        self.app.post_message(message)

    def request_edit(self, edit: Edit) -> None:
        """Ask for an edit from a key press: the app tells the user if it is refused."""
        self.ask(self.EditRequested(edit))

    async def open_dialog(self, screen: Screen, callback: Callable | None = None) -> None:
        """Show a dialog, focused, before the next key is read: keys typed right behind the one that opened it
        (a burst) go to it, not to the pane."""
        await self.app.push_screen(screen, callback)

    async def edit_outcome(self, edit: Edit) -> str | None:
        """Ask for an edit and wait for the answer (a form stays open with the reason it was refused)."""
        outcome: asyncio.Future[str | None] = asyncio.get_running_loop().create_future()
        self.ask(self.EditRequested(edit, outcome))
        return await outcome


Row = Sequence[Text | str]


class RowTable(DataTable):
    """A DataTable whose row i shows item i of a list, redrawing only the rows whose item changed.

    Rebuilding a DataTable measures every cell: a reorder in a list of a thousand points changes two
    rows, and adding or removing one adds or removes only the last row. A long list is added a screenful
    at a time, each after the frame that shows the one before, so the first rows are on screen at once.
    Home and End go to the first and the last row (a DataTable scrolls sideways with them). The keys that
    move the cursor are priority bindings, run as the app reads them, in turn with the panes' keys that act on
    the highlighted row (a quick ↓ then d deletes the row below).
    """

    ROWS_AT_ONCE = 60
    BINDINGS = [
        Binding("home", "first_row", "First row", show=False, priority=True, id="table.first_row"),
        Binding("end", "last_row", "Last row", show=False, priority=True, id="table.last_row"),
        Binding("up", "cursor_up", "Cursor up", show=False, priority=True),
        Binding("down", "cursor_down", "Cursor down", show=False, priority=True),
        Binding("pageup", "page_up", "Page up", show=False, priority=True),
        Binding("pagedown", "page_down", "Page down", show=False, priority=True),
    ]
    HELP = tuple(BINDINGS[:2])  # the two the help lists: the others are a table's usual keys

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self._shown: list[Hashable] = []  # the key of each row in the table
        self._wanted: list[Hashable] = []  # the key of each row it is to have
        self._render: Callable[[int], Row] = lambda row: []
        self._adding = False

    def action_first_row(self) -> None:
        self.move_cursor(row=0)

    def action_last_row(self) -> None:
        self.move_cursor(row=len(self._wanted) - 1)

    def clear(self, columns: bool = False) -> RowTable:
        self._shown = []
        super().clear(columns)
        return self

    def show(self, keys: Sequence[Hashable], render: Callable[[int], Row]) -> None:
        """``keys[i]`` identifies what row i shows (equal keys: nothing to redraw); ``render(i)`` draws it."""
        self._wanted, self._render = list(keys), render
        columns = list(self.columns.values())
        for index, (old, new) in enumerate(zip(self._shown, keys, strict=False)):
            if old != new:
                for column, value in zip(columns, render(index), strict=True):
                    # DataTable re-measures a whole column to narrow it, so it is only ever widened here.
                    plain = value.plain if isinstance(value, Text) else value
                    wider = column.auto_width and cell_len(plain) > column.content_width
                    self.update_cell(str(index), column.key, value, update_width=wider)
        for index in range(len(self._shown) - 1, len(keys) - 1, -1):
            self.remove_row(str(index))
        self._shown = self._wanted[: min(len(self._shown), len(keys))]
        self._add_rows()

    def _add_rows(self) -> None:
        start = len(self._shown)
        stop = min(len(self._wanted), start + self.ROWS_AT_ONCE)
        for index in range(start, stop):
            self.add_row(*self._render(index), key=str(index))
        self._shown = self._wanted[:stop]
        if stop < len(self._wanted) and not self._adding:
            self._adding = True
            self.call_after_refresh(self._add_more)

    def _add_more(self) -> None:
        self._adding = False
        self._add_rows()

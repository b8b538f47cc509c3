"""What every pane shares: its place in the layout, its key, asking the app for edits and opening dialogs.

Panes draw only from the reactive attributes the app binds to them (``data_bind``) and ask the app for every
change with a request (a message the app answers at once, :meth:`Pane.ask`); they never reach into the app's
state or into one another.
"""

from __future__ import annotations

import asyncio
from collections.abc import Callable
from dataclasses import dataclass
from typing import ClassVar

from textual.binding import Binding
from textual.containers import Vertical
from textual.content import Content
from textual.message import Message
from textual.screen import Screen
from textual.widget import Widget

from ..state.edits import Edit


class Pane(Vertical):
    """One of the app's windows. At 80 columns only the chosen one shows; at 120×40 all of them do."""

    DEFAULT_CSS = """
    Pane {
        border: round $panel-lighten-2;
        border-title-color: $text-muted;
        border-subtitle-color: $text-muted;
        padding: 0;
    }
    Pane:focus-within {
        border: round $accent;
        border-title-color: $text;
        border-title-style: bold;
    }
    """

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
        """Have the app answer a request at once, inside the handler of the key that made it.

        A message posted to the app would wait behind the keys already typed after that key (a burst): they
        would act on the state before the request (r then c would send the point highlighted before the
        recording, not the one recorded). Answered at once, each request changes the state before the next
        key is handled, and the app answers the requests of all panes in the order they were made.
        """
        self.app.answer(message)  # type: ignore[attr-defined]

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

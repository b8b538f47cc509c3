"""A one-line field that picks one of a few words: ← and → (or space, or a click) step through them.

Lighter than a Select (one widget, no overlay), and it says it changed only when the user changed it, never
for the value it was given.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from rich.text import Text
from textual import events
from textual.binding import Binding
from textual.message import Message
from textual.reactive import reactive
from textual.widget import Widget

Value = TypeVar("Value")


class Choice(Widget, Generic[Value], can_focus=True):
    DEFAULT_CSS = """
    Choice {
        height: 1;
        width: 1fr;
    }
    Choice:focus {
        background: $accent 30%;
        text-style: bold;
    }
    """
    BINDINGS = [
        Binding("left", "step(-1)", "Previous choice", show=False, id="choice.previous"),
        Binding("right,space", "step(1)", "Next choice", show=False, id="choice.next"),
    ]

    @dataclass
    class Changed(Message):
        """The user chose ``value``."""

        choice: Choice
        value: Any

        @property
        def control(self) -> Choice:
            return self.choice

    value: reactive[Any] = reactive(None)

    def __init__(self, choices: Sequence[tuple[str, Value]], value: Value, **kwargs) -> None:
        super().__init__(**kwargs)
        self.choices = list(choices)
        self.set_reactive(Choice.value, value)

    def render(self) -> Text:
        label = next((label for label, value in self.choices if value == self.value), str(self.value))
        return Text.assemble(label, ("  ← →" if self.has_focus else "", "dim"))

    def action_step(self, step: int) -> None:
        values = [value for _, value in self.choices]
        index = values.index(self.value) if self.value in values else 0
        self.value = values[(index + step) % len(values)]
        self.post_message(self.Changed(self, self.value))

    def on_click(self, event: events.Click) -> None:
        self.action_step(1)

    def on_focus(self) -> None:
        self.refresh()

    def on_blur(self) -> None:
        self.refresh()

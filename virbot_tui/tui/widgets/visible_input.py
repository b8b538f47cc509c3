"""An Input that draws the hidden characters of its value visibly (``␛`` for ESC), never raw.

A file name typed or suggested in a dialog may hold an escape sequence; Textual's Input would send it to the
terminal as it is. Each hidden character is drawn as one visible one, so the value keeps its positions.
"""

from __future__ import annotations

from rich.style import Style
from rich.text import Text
from textual.widgets import Input

from ...core.visible import hidden_characters, visible_in_place

HIDDEN_STYLE = Style(reverse=True)  # fixed, not a component class: Input measures its value before mounting


class VisibleInput(Input):
    @property
    def _value(self) -> Text:
        text = super()._value
        hidden = [] if self.password else hidden_characters(self.value)
        if hidden:
            text.plain = visible_in_place(self.value)
            for index in hidden:
                text.stylize(HIDDEN_STYLE, index, index + 1)
        return text

"""The workspace's boxes, as a student builds the cell: a list to add to, edit and delete from (each an edit of
the workspace, undone with ctrl+z), the preview drawing them as they change.

A box is its name and two corners, the lowest and the highest (x y z in mm, in the arm's base frame), as the
file's [[obstacles]] tables write them.
"""

from __future__ import annotations

import re

from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.widgets import OptionList, Static
from textual.widgets.option_list import Option

from ...core.collision import Obstacle, corners_apart
from ...core.visible import visible
from ..state import edits
from ..state.point_facts import parse_numbers
from .screens import Dialog, Field, FormScreen

CORNER_FIELDS = (("min x y z mm", "the lowest corner"), ("max x y z mm", "the highest corner"))
NEW_BOX = Obstacle("box", (250.0, -50.0, 0.0), (350.0, 50.0, 80.0))  # in front of the arm, on the table


class ObstaclesScreen(Dialog):
    """The boxes, one a line; i adds one, enter (or e) edits the highlighted one, d deletes it."""

    DEFAULT_CSS = """
    ObstaclesScreen #obstacle-list {
        height: auto;
        max-height: 12;
        border: none;
        padding: 0;
    }
    """

    BINDINGS = [
        Binding("escape", "close", "Close", id="obstacles.close"),
        Binding("i,insert", "add", "Add a box", id="obstacles.add"),
        Binding("e", "edit", "Edit the box", id="obstacles.edit"),
        Binding("d,delete", "delete", "Delete the box", id="obstacles.delete"),
        Binding("ctrl+z", "app.undo", "Undo", show=False, id="obstacles.undo"),
        Binding("ctrl+y", "app.redo", "Redo", show=False, id="obstacles.redo"),
    ]

    def __init__(self) -> None:
        super().__init__(classes="dialog")
        self.AUTO_FOCUS = "#obstacle-list"

    def compose(self) -> ComposeResult:
        with Vertical(classes="dialog-box") as box:
            box.border_title = "Obstacles"
            yield Static(
                "Boxes the arm must keep clear of, besides the table (z = 0): i adds one, enter edits the "
                "highlighted one, d deletes it, ctrl+z undoes; escape closes.",
                classes="dialog-message",
            )
            yield OptionList(id="obstacle-list")

    def on_mount(self) -> None:
        self.watch(self.app, "obstacles", self.show_boxes)

    @property
    def boxes(self) -> tuple[Obstacle, ...]:
        return self.app.obstacles  # type: ignore[attr-defined]

    def show_boxes(self, boxes: tuple[Obstacle, ...]) -> None:
        listed = self.query_one("#obstacle-list", OptionList)
        highlighted = listed.highlighted
        listed.clear_options()
        if not boxes:
            listed.add_option(Option(Text("no boxes yet: i adds one", style="dim"), disabled=True))
            return
        listed.add_options(Option(_described(box)) for box in boxes)
        listed.highlighted = min(highlighted or 0, len(boxes) - 1)

    def _highlighted(self) -> int | None:
        index = self.query_one("#obstacle-list", OptionList).highlighted
        return index if index is not None and index < len(self.boxes) else None

    def action_add(self) -> None:
        taken = {box.name for box in self.boxes}
        name = next(f"box{number}" for number in range(1, len(taken) + 2) if f"box{number}" not in taken)
        self.app.push_screen(self._form(None, Obstacle(name, NEW_BOX.low, NEW_BOX.high)))

    @on(OptionList.OptionSelected)
    def action_edit(self) -> None:
        index = self._highlighted()
        if index is not None:
            self.app.push_screen(self._form(index, self.boxes[index]))

    def action_delete(self) -> None:
        index = self._highlighted()
        if index is not None:
            self._apply(edits.delete_obstacle(index))

    def action_close(self) -> None:
        self.dismiss(None)

    def _apply(self, edit: edits.Edit) -> str | None:
        problem = self.app.apply_edit(edit)  # type: ignore[attr-defined]
        if problem is not None:
            self.app.notify(problem, severity="error")
        return problem

    def _form(self, index: int | None, box: Obstacle) -> FormScreen:
        def submit(values: list[str]) -> str | None:
            box = typed_box(values)
            if isinstance(box, str):
                return box
            return self.app.apply_edit(edits.set_obstacle(index, box))  # type: ignore[attr-defined]

        fields = [Field("name", box.name)] + [
            Field(label, " ".join(f"{value:g}" for value in corner))
            for (label, _), corner in zip(CORNER_FIELDS, (box.low, box.high), strict=True)
        ]
        title = "Add a box" if index is None else f"Edit the box {visible(box.name)}"
        note = "x y z in mm in the arm's base frame (x ahead, z up from the table); min below max on every axis."
        return FormScreen(title, fields, submit, note=note)


def typed_box(values: list[str]) -> Obstacle | str:
    """The box typed in the form (name, min, max), or what is wrong with it."""
    name, *corners = values
    numbers = []
    for (label, what), text in zip(CORNER_FIELDS, corners, strict=True):
        parts = [part for part in re.split(r"[\s,;]+", text.strip()) if part]
        if len(parts) != 3:
            return f"{label.split()[0]}, {what}, is three numbers x y z, got {text.strip() or 'nothing'!r}"
        corner = parse_numbers(parts, tuple(f"{label.split()[0]}-{axis}" for axis in "xyz"))
        if isinstance(corner, str):
            return corner
        numbers.append(corner)
    apart = corners_apart(*numbers)  # in the form's words, min and max, as the file's check says it
    if apart:
        return f"{apart}: min is the lowest corner, max the highest"
    try:
        return Obstacle(name.strip(), *numbers)
    except ValueError as error:
        return str(error)


def _described(box: Obstacle) -> Text:
    corners = " … ".join("(" + ", ".join(f"{value:g}" for value in corner) + ")" for corner in (box.low, box.high))
    return Text.assemble((visible(box.name), "bold"), f"  {corners} mm")

"""The Control Points pane: the ordered list a GS goes through, validated for the chosen approach and elbow.

As in the paper's Points window, each row turns green when the arm can reach the point with the chosen
approach and elbow and red when it cannot, with the reason; the preview draws the curve a GS through the
list would follow, and GS writes that statement into the program.
"""

from __future__ import annotations

from dataclasses import dataclass

from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal
from textual.geometry import Size
from textual.message import Message
from textual.reactive import var
from textual.suggester import SuggestFromList
from textual.widget import Widget
from textual.widgets import Label

from ...core import Approach, TaughtPoint
from ...core.diagnostics import counted, did_you_mean
from ...core.language import MIN_GS_POINTS
from ...core.visible import ShownLines
from ...core.workspace import Parameters
from ..dialogs.screens import prompt
from ..state import edits
from ..state.draft import Draft
from ..widgets.choice import Choice
from ..widgets.row_table import Column, RowTable
from .pane import Pane

APPROACHES = tuple(Approach)
SUMMARY_LINES = 3
MOVE = Binding.Group("Move")  # shift+↑ and shift+↓ side by side in the footer


class Summary(Widget):
    """Under the list: how many points are reachable, or why the highlighted one is not, in at most three
    lines (the list keeps its room; v tells every reason in full)."""

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.text = Text()

    def say(self, text: Text) -> None:
        width = self.size.width
        # Laying the screen out again repaints all of it: only when the summary's height changes.
        relayout = not width or self.height_of(self.lines(width)) != self.height_of(self.lines(width, text))
        self.text = text
        self.refresh(layout=relayout)

    def lines(self, width: int, text: Text | None = None) -> list[Text]:
        lines = list((self.text if text is None else text).wrap(self.app.console, max(width, 1)))
        if len(lines) > SUMMARY_LINES:
            lines = lines[:SUMMARY_LINES]
            lines[-1].truncate(max(width - 1, 1))
            lines[-1].append("…")
        return lines

    def render(self) -> Text:
        return Text("\n").join(self.lines(self.size.width))

    def get_content_height(self, container: Size, viewport: Size, width: int) -> int:
        return self.height_of(self.lines(width))

    @staticmethod
    def height_of(lines: list[Text]) -> int:
        return max(len(lines), 2)


class ControlPointsPane(Pane):
    PANE_ID = "control_points"
    PANE_TITLE = "Control points"
    PANE_KEY = "f3"
    COMPONENT_CLASSES = {"control-points--ok", "control-points--bad", "control-points--marked"}
    DEFAULT_CSS = """
    #approach-row {
        height: 1;
    }
    #approach-label {
        padding: 0 0 0 1;
    }
    #approach {
        width: 1fr;
    }
    #control-points-table {
        height: 1fr;
        /* a long reason runs off the edge rather than taking a row for a scrollbar: the summary shows it whole */
        overflow-x: hidden;
    }
    #control-points-summary {
        /* two lines, three when a reason needs them (the table gives them up) */
        height: auto;
        padding: 0 1;
        background: $boost;
    }
    ControlPointsPane .control-points--ok {
        color: $success;
    }
    ControlPointsPane .control-points--bad {
        color: $error;
    }
    ControlPointsPane .control-points--marked {
        color: $accent;
        text-style: bold;
    }
    """
    # Priority bindings run as the app reads each key, in the order typed, however fast (see keys.py). The
    # footer shows the first ones first.
    BINDINGS = [
        Binding(
            "g",
            "write_gs",
            "GS → program",
            id="control_points.gs",
            tooltip="write 'GS <approach> <points>;' into the program at the cursor",
            priority=True,
        ),
        Binding(
            "a",
            "cycle_approach",
            "Approach",
            id="control_points.approach",
            tooltip="the approach to validate with and to write in GS: FRONT, UP, BACK, FIXED, FREE",
            priority=True,
        ),
        Binding(
            "i,insert",
            "add",
            "Add",
            id="control_points.add",
            tooltip="add a point after the highlighted one",
            priority=True,
        ),
        Binding(
            "x,delete",
            "remove",
            "Remove",
            key_display="x",
            id="control_points.remove",
            tooltip="remove the marked control points (or the highlighted one) from the list (the points stay)",
            priority=True,
        ),
        Binding(
            "shift+up",
            "move(-1)",
            "Move up",
            key_display="⇧↑",
            group=MOVE,
            id="control_points.up",
            tooltip="move the marked control points (or the highlighted one) up the list",
            priority=True,
        ),
        Binding(
            "shift+down",
            "move(1)",
            "Move down",
            key_display="⇧↓",
            group=MOVE,
            id="control_points.down",
            tooltip="move the marked control points (or the highlighted one) down the list",
            priority=True,
        ),
        Binding(
            "space",
            "mark",
            "Mark",
            show=False,
            id="control_points.mark",
            tooltip="mark or unmark the row, to move or remove several at once",
            priority=True,
        ),
        Binding(
            "v",
            "validate",
            "Validate",
            show=False,  # the list and its summary say it at every change
            id="control_points.validate",
            tooltip="say which control points the arm can reach, and why not",
            priority=True,
        ),
    ]

    HELP_ALSO = RowTable.HELP  # home and end in the table

    @dataclass
    class StatementWritten(Message):
        """Put this statement into the program, on a line of its own at the editor's cursor."""

        statement: str

    # From the app:
    control_points: var[tuple[str, ...]] = var(tuple, init=False)
    approach = var(Approach.FRONT, init=False)
    draft: var[Draft | None] = var(None, init=False)
    parameters: var[Parameters] = var(Parameters, init=False)
    points: var[dict[str, TaughtPoint]] = var(dict, init=False)  # to add a point by name
    # The pane's own: the marked rows.
    marked: var[frozenset[int]] = var(frozenset, init=False)

    def __init__(self, approach: Approach, **kwargs) -> None:
        super().__init__(**kwargs)
        self._composed_approach = approach  # the field starts with it, before the app's is bound
        self._follow: int | None = None  # the row the cursor goes to once the list has changed
        # The lists this pane's moves will give, oldest first: the marks move with them at the key press,
        # and any other change to the list (an undo, a removal) unmarks every row.
        self._moves: list[list[str]] = []

    def compose(self) -> ComposeResult:
        with Horizontal(id="approach-row"):
            yield Label("approach ", id="approach-label")
            yield Choice(
                [(approach.value, approach) for approach in APPROACHES], self._composed_approach, id="approach"
            )
        columns = [
            Column("index", Text("#", justify="right")),
            Column("name", Text("point")),
            Column("status", Text("status")),
        ]
        yield RowTable(columns, id="control-points-table")
        yield Summary(id="control-points-summary")

    @property
    def table(self) -> RowTable:
        return self.query_one("#control-points-table", RowTable)

    @property
    def main_widget(self) -> RowTable:
        return self.table

    # -- drawing what the app sends ----------------------------------------------------------------------

    def watch_control_points(self, new: tuple[str, ...]) -> None:
        if self._moves and self._moves[0] == list(new):
            self._moves.pop(0)
        else:
            self._moves.clear()
            self.marked = frozenset()
        self.draw_rows()
        if self._follow is not None:
            self.table.move_cursor(row=min(self._follow, len(self.control_points) - 1))
            self._follow = None

    def watch_draft(self) -> None:
        self.draw_rows()

    def watch_marked(self) -> None:
        self.draw_rows()

    def watch_parameters(self, old: Parameters, new: Parameters) -> None:
        if old.elbow != new.elbow:
            self.draw_rows()

    def watch_approach(self, approach: Approach) -> None:
        self.query_one("#approach", Choice).value = approach
        self.draw_rows()

    @on(RowTable.RowHighlighted)
    def row_highlighted(self) -> None:
        self.draw_summary()

    @on(Choice.Changed, "#approach")
    def approach_chosen(self, event: Choice.Changed) -> None:
        if isinstance(event.value, Approach) and event.value is not self.approach:
            self.request_edit(edits.set_approach(event.value))

    def current_draft(self) -> Draft | None:
        """The draft, if it is about the list as it is now (a new one is on its way otherwise)."""
        draft = self.draft
        if draft is None or draft.names != self.control_points or draft.approach is not self.approach:
            return None
        return draft

    def statuses(self) -> dict[str, tuple[bool, str]]:
        """Each point's reachability and its few words in the latest draft with this approach and elbow.

        It does not depend on the order, so a reordered list keeps its colours until the new draft comes.
        """
        draft = self.draft
        if draft is None or draft.approach is not self.approach or draft.elbow != self.parameters.elbow:
            return {}
        return {
            name: (bool(ok), words)
            for name, ok, words in zip(draft.names, draft.reachable, draft.statuses, strict=True)
        }

    def draw_rows(self) -> None:
        statuses = self.statuses()
        marked = self.marked
        keys = [(index, name, statuses.get(name), index in marked) for index, name in enumerate(self.control_points)]
        ok_style = self.component_style("control-points--ok")
        bad_style = self.component_style("control-points--bad")
        marked_style = self.component_style("control-points--marked")

        def render(row: int) -> list[Text]:
            index, name, status, is_marked = keys[row]
            if status is None:
                style, text = "", "…"
            else:
                ok, words = status
                style, text = (ok_style, f"✓ {words}") if ok else (bad_style, f"✗ {words}")
            return [
                Text(str(index + 1), style=style, justify="right"),
                Text(f"•{name}", style=marked_style) if is_marked else Text(f" {name}", style=style),
                Text(text, style=style),
            ]

        self.table.show(keys, render)
        self.draw_summary()

    def draw_summary(self) -> None:
        draft = self.current_draft()
        names = self.control_points
        count = len(names)
        marked = f" · {len(self.marked)} marked" if self.marked else ""
        self.set_subtitle(f"{counted(count, 'point')} · {self.approach.value}{marked}")
        row = self.table.cursor_row
        if count == 0:
            text = Text("empty: press c on a point in Points, or i here, to add control points")
        elif draft is None:
            text = Text("checking…")
        elif 0 <= row < count and not draft.reachable[row]:
            text = Text(draft.reasons[row], style=self.component_style("control-points--bad"))
        else:
            bad = len(draft.unreachable)
            text = Text(f"{count - bad} of {count} reachable with {draft.approach.value}, elbow {draft.elbow}")
            if count < MIN_GS_POINTS:
                text.append(f" · GS needs at least {MIN_GS_POINTS}")
        self.query_one("#control-points-summary", Summary).say(text)

    # -- actions ---------------------------------------------------------------------------------------------

    def check_action(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        # Space marks a row in the list; on the approach field it is that field's (the next approach).
        return action != "mark" or self.app.focused is self.table

    def selection(self) -> list[int]:
        """The marked rows, or else the highlighted one."""
        row = self.table.cursor_row
        if self.marked:
            return sorted(self.marked)
        return [row] if 0 <= row < len(self.control_points) else []

    def action_mark(self) -> None:
        row = self.table.cursor_row
        if 0 <= row < len(self.control_points):
            self.marked ^= {row}

    def action_move(self, offset: int) -> None:
        rows = self.selection()
        # From the list as the moves already asked for leave it: the app may not have made them yet.
        moved = edits.rows_moved(self._moves[-1] if self._moves else self.control_points, rows, offset)
        if moved is None:
            return
        self._moves.append(moved)
        self.request_edit(edits.move_control_points(rows, offset))
        # The marks and the cursor go with the points at once, so a second quick press moves them again.
        if self.marked:
            self.marked = frozenset(row + offset for row in self.marked)
        self.table.move_cursor(row=self.table.cursor_row + offset)

    async def action_add(self) -> None:
        points = list(self.points)
        if not points:
            self.notify("there are no points yet: record one in Points (F2) with r", severity="warning")
            return
        position = min(self.table.cursor_row + 1, len(self.control_points)) if self.control_points else 0

        async def add(name: str) -> str | None:
            name = name.strip()
            if name not in self.points:
                suggestion = did_you_mean(name, points, case_sensitive=False)  # as virbot check says it
                return (
                    f"no point named {name!r}; the workspace has {', '.join(points[:12])}"
                    + (", …" if len(points) > 12 else "")
                    + (f" (did you mean {suggestion}?)" if suggestion else "")
                )
            self._follow = position
            return await self.edit_outcome(edits.insert_control_point(position, name))

        await self.open_dialog(
            prompt(
                "Add a control point",
                "point",
                "",
                add,
                suggester=SuggestFromList(points, case_sensitive=True),
                note="Type a point name (→ completes it).",
            )
        )

    def action_remove(self) -> None:
        rows = self.selection()
        if rows:
            self.request_edit(edits.remove_control_points(rows))

    def action_cycle_approach(self) -> None:
        self.request_edit(edits.next_approach(self.approach))

    def action_validate(self) -> None:
        draft = self.current_draft()
        count = len(self.control_points)
        if not count:
            self.notify("the Control Points list is empty", severity="warning")
        elif draft is None:
            self.notify("still checking: try again in a moment")
        elif draft.unreachable:
            more = len(draft.unreachable) - 6
            self.notify(
                ShownLines.of(
                    [
                        f"{len(draft.unreachable)} of {count} control points cannot be reached with "
                        f"approach {draft.approach.value}, elbow {draft.elbow}:",
                        *(reason for _, reason in draft.unreachable[:6]),
                        *([f"… and {more} more"] if more > 0 else []),
                    ]
                ),
                severity="error",
            )
        else:
            self.notify(
                f"all {count} control points are reachable with approach {draft.approach.value}, elbow {draft.elbow}"
            )

    def action_write_gs(self) -> None:
        count = len(self.control_points)
        if count < MIN_GS_POINTS:
            self.notify(f"GS needs at least {MIN_GS_POINTS} control points, the list has {count}", severity="error")
            return
        self.ask(self.StatementWritten(f"GS {self.approach.value} {' '.join(self.control_points)};"))

"""The Control Points pane: the ordered list a GS goes through, validated for the chosen approach and elbow.

As in the paper's Points window, each row turns green when the arm can reach the point with the chosen
approach and elbow and red when it cannot, with the reason; the preview draws the curve a GS through the
list would follow, and GS writes that statement into the program.
"""

from __future__ import annotations

from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal
from textual.suggester import SuggestFromList
from textual.widgets import DataTable, Label, Select, Static

from ..core import Approach
from ..core.language import MIN_GS_POINTS
from .messages import DraftUpdated, InsertStatement, WorkspaceUpdated
from .pane import Pane, RowTable
from .planning import Draft
from .screens import prompt

APPROACHES = tuple(Approach)


class ControlPointsPane(Pane):
    PANE_ID = "control_points"
    PANE_TITLE = "Control points"
    PANE_KEY = "f3"
    COMPONENT_CLASSES = {"control-points--ok", "control-points--bad"}
    BINDINGS = [
        Binding(
            "shift+up",
            "move(-1)",
            "Move up",
            key_display="⇧↑",
            id="control_points.up",
            tooltip="move the highlighted control point up the list",
        ),
        Binding(
            "shift+down",
            "move(1)",
            "Move down",
            key_display="⇧↓",
            id="control_points.down",
            tooltip="move the highlighted control point down the list",
        ),
        Binding("i,insert", "add", "Add", id="control_points.add", tooltip="add a point after the highlighted one"),
        Binding(
            "x,delete",
            "remove",
            "Remove",
            key_display="x",
            id="control_points.remove",
            tooltip="remove the highlighted control point from the list (the point stays)",
        ),
        Binding(
            "a",
            "cycle_approach",
            "Approach",
            id="control_points.approach",
            tooltip="the approach to validate with and to write in GS: FRONT, UP, BACK, FIXED, FREE",
        ),
        Binding(
            "v",
            "validate",
            "Validate",
            id="control_points.validate",
            tooltip="say which control points the arm can reach, and why not",
        ),
        Binding(
            "g",
            "write_gs",
            "GS → program",
            id="control_points.gs",
            tooltip="write 'GS <approach> <points>;' into the program at the cursor",
        ),
    ]

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.draft: Draft | None = None

    def compose(self) -> ComposeResult:
        with Horizontal(id="approach-row"):
            yield Label("approach ", id="approach-label")
            yield Select(
                [(approach.value, approach) for approach in APPROACHES],
                value=self.session.approach,
                allow_blank=False,
                compact=True,
                id="approach",
            )
        table = RowTable(cursor_type="row", id="control-points-table")
        table.add_column(Text("#", justify="right"), key="index")
        table.add_column("point", key="name")
        table.add_column("status", key="status")
        yield table
        yield Static(id="control-points-summary")

    @property
    def table(self) -> RowTable:
        return self.query_one("#control-points-table", RowTable)

    @property
    def main_widget(self) -> RowTable:
        return self.table

    @property
    def names(self) -> list[str]:
        return self.session.workspace.control_points

    def on_mount(self) -> None:
        self.show_rows()

    @on(WorkspaceUpdated)
    def workspace_updated(self, event: WorkspaceUpdated) -> None:
        if event.parts & {"control_points", "points", "file", "approach"}:
            self.query_one("#approach", Select).value = self.session.approach
            self.show_rows()

    @on(DraftUpdated)
    def draft_updated(self, event: DraftUpdated) -> None:
        self.draft = event.draft
        self.show_rows()

    @on(DataTable.RowHighlighted)
    def row_highlighted(self) -> None:
        self.show_summary()

    @on(Select.Changed, "#approach")
    def approach_chosen(self, event: Select.Changed) -> None:
        if isinstance(event.value, Approach):
            self.session.set_approach(event.value)

    # -- drawing ---------------------------------------------------------------------------------------------

    def current_draft(self) -> Draft | None:
        """The draft, if it is about the list as it is now (a new one is on its way otherwise)."""
        draft = self.draft
        if draft is None or list(draft.names) != self.names or draft.approach is not self.session.approach:
            return None
        return draft

    def statuses(self) -> dict[str, tuple[bool, str]]:
        """Each point's reachability in the latest draft with this approach and elbow.

        It does not depend on the order, so a reordered list keeps its colours until the new draft comes.
        """
        draft = self.draft
        if (
            draft is None
            or draft.approach is not self.session.approach
            or draft.elbow != self.session.workspace.parameters.elbow
        ):
            return {}
        return {
            name: (bool(ok), reason)
            for name, ok, reason in zip(draft.names, draft.reachable, draft.reasons, strict=True)
        }

    def show_rows(self) -> None:
        statuses = self.statuses()
        keys = [(index, name, statuses.get(name)) for index, name in enumerate(self.names)]
        ok_style = self.component_style("control-points--ok")
        bad_style = self.component_style("control-points--bad")

        def render(row: int) -> list[Text]:
            index, name, status = keys[row]
            if status is None:
                style, text = "", "…"
            else:
                ok, reason = status
                style, text = (ok_style, "✓ reachable") if ok else (bad_style, f"✗ {reason}")
            return [
                Text(str(index + 1), style=style, justify="right"),
                Text(name, style=style),
                Text(text, style=style),
            ]

        self.table.show(keys, render)
        self.show_summary()

    def show_summary(self) -> None:
        draft = self.current_draft()
        count = len(self.names)
        self.set_subtitle(f"{count} point{'s' if count != 1 else ''} · {self.session.approach.value}")
        row = self.table.cursor_row
        if count == 0:
            text = Text("empty: press c on a point in Points, or i here, to add control points")
        elif draft is None:
            text = Text("checking…")
        elif 0 <= row < count and not draft.reachable[row]:
            text = Text(
                f"{self.names[row]}: {draft.reasons[row]} with approach {draft.approach.value}, elbow {draft.elbow}",
                style=self.component_style("control-points--bad"),
            )
        else:
            bad = len(draft.unreachable)
            text = Text(f"{count - bad} of {count} reachable with {draft.approach.value}, elbow {draft.elbow}")
            if count < MIN_GS_POINTS:
                text.append(f" · GS needs at least {MIN_GS_POINTS}")
        summary = self.query_one("#control-points-summary", Static)
        # A new layout only when the text needs another number of lines (a reason can take three or four).
        lines = min(max(len(text.wrap(self.app.console, max(summary.content_region.width, 1))), 2), 5)
        summary.update(text, layout=lines != summary.content_region.height)

    # -- actions ---------------------------------------------------------------------------------------------

    def action_move(self, offset: int) -> None:
        row = self.table.cursor_row
        target = row + offset
        if not (0 <= row < len(self.names) and 0 <= target < len(self.names)):
            return
        names = list(self.names)
        names[row], names[target] = names[target], names[row]
        if self._set(names):
            self.table.move_cursor(row=target)

    def action_add(self) -> None:
        points = list(self.session.workspace.points)
        if not points:
            self.notify("there are no points yet: record one in Points (F2) with r", severity="warning")
            return
        position = min(self.table.cursor_row + 1, len(self.names)) if self.names else 0

        def add(name: str) -> str | None:
            name = name.strip()
            if name not in self.session.workspace.points:
                return f"no point named {name!r}; the workspace has {', '.join(points[:12])}" + (
                    ", …" if len(points) > 12 else ""
                )
            names = list(self.names)
            names.insert(position, name)
            problem = self.edit_workspace(lambda workspace: workspace.set_control_points(names), "control_points")
            if problem is None:
                self.show_rows()
                self.table.move_cursor(row=position)
            return problem

        self.app.push_screen(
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
        row = self.table.cursor_row
        if 0 <= row < len(self.names):
            self._set(self.names[:row] + self.names[row + 1 :])

    def action_cycle_approach(self) -> None:
        index = APPROACHES.index(self.session.approach)
        self.query_one("#approach", Select).value = APPROACHES[(index + 1) % len(APPROACHES)]

    def action_validate(self) -> None:
        draft = self.current_draft()
        if not self.names:
            self.notify("the Control Points list is empty", severity="warning")
        elif draft is None:
            self.notify("still checking: try again in a moment")
        elif draft.unreachable:
            details = "\n".join(f"{name}: {reason}" for name, reason in draft.unreachable[:6])
            self.notify(
                f"{len(draft.unreachable)} of {len(self.names)} control points cannot be reached with "
                f"approach {draft.approach.value}, elbow {draft.elbow}:\n{details}",
                severity="error",
            )
        else:
            self.notify(
                f"all {len(self.names)} control points are reachable with approach "
                f"{draft.approach.value}, elbow {draft.elbow}"
            )

    def action_write_gs(self) -> None:
        if len(self.names) < MIN_GS_POINTS:
            self.notify(
                f"GS needs at least {MIN_GS_POINTS} control points, the list has {len(self.names)}", severity="error"
            )
            return
        self.post_message(InsertStatement(f"GS {self.session.approach.value} {' '.join(self.names)};"))

    def _set(self, names: list[str]) -> bool:
        if not self.edit_or_notify(lambda workspace: workspace.set_control_points(names), "control_points"):
            return False
        self.show_rows()
        return True

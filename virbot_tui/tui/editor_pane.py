"""The Programming pane: the program in a highlighting editor, with its diagnostics listed below it.

The editor holds the ``program`` string of the workspace; its gutter numbers are the file's own lines,
so they match the diagnostics (and ``virbot check``). Lines with a problem get a marker in the gutter and
the offending text underlined; while a program runs, its running line is highlighted.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence

from rich.segment import Segment
from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.strip import Strip
from textual.widgets import OptionList, Static, TextArea
from textual.widgets.option_list import Option

from ..core.check import CheckResult
from ..core.diagnostics import Diagnostic
from ..core.language import tokenize_for_highlight
from ..core.workspace import Workspace
from .messages import PlanUpdated, RunUpdated, WorkspaceUpdated
from .pane import Pane

Mark = tuple[int, int, str]  # start and end column in the editor's line, severity


class ProgramEditor(TextArea):
    """A TextArea that highlights the program language and marks the lines diagnostics point at."""

    COMPONENT_CLASSES = TextArea.COMPONENT_CLASSES | {
        "program-editor--command",
        "program-editor--approach",
        "program-editor--point",
        "program-editor--number",
        "program-editor--comment",
        "program-editor--punctuation",
        "program-editor--error-token",
        "program-editor--error",
        "program-editor--warning",
        "program-editor--gutter-error",
        "program-editor--gutter-warning",
        "program-editor--running",
    }

    BINDINGS = [
        Binding("ctrl+home", "document_edge(False)", "Start of the program", show=False),
        Binding("ctrl+end", "document_edge(True)", "End of the program", show=False),
    ]

    def __init__(self, text: str, first_line: int, **kwargs) -> None:
        self.marks: dict[int, list[Mark]] = {}
        self.running_row: int | None = None
        self._tokens: dict[int, list[tuple[int, int, str]]] = {}
        super().__init__(
            text,
            soft_wrap=False,
            show_line_numbers=True,
            tab_behavior="focus",
            line_number_start=first_line,
            highlight_cursor_line=True,
            **kwargs,
        )

    def action_document_edge(self, end: bool) -> None:
        self.move_cursor(self.document.end if end else self.document.start)

    def _build_highlight_map(self) -> None:
        # TextArea calls this after every change to the text: the place to re-tokenize it.
        super()._build_highlight_map()
        tokens: dict[int, list[tuple[int, int, str]]] = defaultdict(list)
        for row, start, end, kind in tokenize_for_highlight(self.text):
            tokens[row].append((start, end, "error-token" if kind == "error" else kind))
        self._tokens = tokens

    def set_marks(self, marks: dict[int, list[Mark]]) -> None:
        self.marks = marks
        self.notify_style_update()  # drops the rendered lines, which hold the old underlines
        self.refresh()

    def set_running_row(self, row: int | None) -> None:
        if row != self.running_row:
            self.running_row = row
            self.refresh()

    def get_line(self, line_index: int) -> Text:
        line = super().get_line(line_index)
        for start, end, kind in self._tokens.get(line_index, ()):
            line.stylize(self.get_component_rich_style(f"program-editor--{kind}", partial=True), start, end)
        for start, end, severity in self.marks.get(line_index, ()):
            line.stylize(self.get_component_rich_style(f"program-editor--{severity}", partial=True), start, end)
        return line

    def render_line(self, y: int) -> Strip:
        strip = super().render_line(y)
        row = y + self.scroll_offset.y
        marks = self.marks.get(row)
        running = row == self.running_row
        if row >= self.document.line_count or not (marks or running):
            return strip
        gutter_width = self.gutter_width
        gutter, text = strip.crop(0, gutter_width), strip.crop(gutter_width)
        if running:
            style = self.get_component_rich_style("program-editor--running", partial=True)
            text = Strip(Segment.apply_style(text, post_style=style), text.cell_length)
            kind, marker = "running", "▶"
        elif any(mark[2] == "error" for mark in marks):
            kind, marker = "gutter-error", "●"
        else:
            kind, marker = "gutter-warning", "▲"
        if gutter_width:
            style = next(iter(gutter)).style + self.get_component_rich_style(f"program-editor--{kind}", partial=True)
            number = f"{row + self.line_number_start:>{gutter_width - 2}}"
            gutter = Strip([Segment(f"{number}{marker} ", style)], gutter_width)
        return Strip.join([gutter, text])


def editor_marks(diagnostics: list[Diagnostic], workspace: Workspace, lines: Sequence[str]) -> dict[int, list[Mark]]:
    """Each diagnostic inside the program as a mark on its editor line (file line - first program line)."""
    marks: dict[int, list[Mark]] = defaultdict(list)
    for diagnostic in diagnostics:
        position = editor_position(diagnostic, workspace, len(lines))
        if position is None:
            continue
        row, start = position
        end = diagnostic.end_column - (diagnostic.column - start)
        length = len(lines[row])
        start = min(start, max(length - 1, 0))
        marks[row].append((start, max(min(end, length), start + 1), diagnostic.severity))
    return dict(marks)


def editor_position(diagnostic: Diagnostic, workspace: Workspace, line_count: int) -> tuple[int, int] | None:
    """The editor's (row, column) for a diagnostic's file position, or None outside the program."""
    row = diagnostic.line - workspace.program_line
    if not 0 <= row < line_count:
        return None
    first_column = workspace.program_column if row == 0 else 1
    return row, max(diagnostic.column - first_column, 0)


def diagnostic_prompt(diagnostic: Diagnostic) -> Text:
    error = diagnostic.is_error
    text = Text(f"{diagnostic.line}:{diagnostic.column} ", style="dim")
    text.append("✗ " if error else "▲ ", style="bold red" if error else "bold yellow")
    text.append(diagnostic.message)
    text.append(f" [{diagnostic.code}]", style="dim")
    return text


class EditorPane(Pane):
    PANE_ID = "program"
    PANE_TITLE = "Program"
    PANE_KEY = "f4"
    BINDINGS = [
        Binding(
            "ctrl+n",
            "next_problem",
            "Next problem",
            id="editor.next_problem",
            tooltip="move the cursor to the next line with a diagnostic",
        ),
    ]

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.result: CheckResult | None = None
        self.diagnostics: list[Diagnostic] = []

    def compose(self) -> ComposeResult:
        workspace = self.session.workspace
        yield ProgramEditor(self.session.program_text, workspace.program_line, id="editor")
        yield OptionList(id="diagnostics")
        yield Static(id="diagnostic-hint")

    @property
    def editor(self) -> ProgramEditor:
        return self.query_one("#editor", ProgramEditor)

    @property
    def main_widget(self) -> ProgramEditor:
        return self.editor

    # -- what the app tells the pane ------------------------------------------------------------------------

    @on(WorkspaceUpdated)
    def workspace_updated(self, event: WorkspaceUpdated) -> None:
        editor = self.editor
        editor.line_number_start = self.session.workspace.program_line
        if event.parts & {"program", "file"} and editor.text != self.session.program_text:
            location = editor.cursor_location
            editor.load_text(self.session.program_text)
            editor.move_cursor(location)

    @on(TextArea.Changed, "#editor")
    def text_changed(self) -> None:
        self.session.type_program(self.editor.text)

    @on(PlanUpdated)
    def plan_updated(self, event: PlanUpdated) -> None:
        result = event.result
        self.result = result
        self.diagnostics = result.diagnostics
        editor = self.editor
        assert result.workspace is not None
        editor.set_marks(editor_marks(result.diagnostics, result.workspace, editor.document.lines))
        listing = self.query_one("#diagnostics", OptionList)
        highlighted = listing.highlighted
        listing.clear_options()
        listing.add_options([Option(diagnostic_prompt(d)) for d in result.diagnostics])
        if highlighted is not None and result.diagnostics:
            listing.highlighted = min(highlighted, len(result.diagnostics) - 1)
        errors = len(result.errors)
        warnings = len(result.diagnostics) - errors
        counts = f"{errors} error{'s' if errors != 1 else ''} · {warnings} warning{'s' if warnings != 1 else ''}"
        self.set_subtitle(counts if result.diagnostics else "no problems")
        self.show_hint()

    @on(RunUpdated)
    def run_updated(self, event: RunUpdated) -> None:
        state = event.state
        editor = self.editor
        row = state.line - self.session.workspace.program_line
        inside = 0 <= row < editor.document.line_count
        editor.set_running_row(row if state.phase in ("running", "paused") and inside else None)
        if state.phase == "failed" and inside:
            editor.move_cursor((row, 0))

    # -- diagnostics -----------------------------------------------------------------------------------------

    @on(OptionList.OptionHighlighted, "#diagnostics")
    def show_hint(self) -> None:
        index = self.query_one("#diagnostics", OptionList).highlighted
        if not self.diagnostics:
            text = Text("✓ no problems" if self.result else "checking…")
        elif index is not None and index < len(self.diagnostics) and self.diagnostics[index].hint:
            text = Text(f"hint: {self.diagnostics[index].hint}", style="italic")
        else:
            text = Text("enter: go to the problem · ctrl+n: the next one")
        self.query_one("#diagnostic-hint", Static).update(text, layout=False)

    @on(OptionList.OptionSelected, "#diagnostics")
    def diagnostic_chosen(self, event: OptionList.OptionSelected) -> None:
        self.go_to(self.diagnostics[event.option_index])

    @property
    def planned_workspace(self) -> Workspace:
        """The workspace the diagnostics were found in: their lines are counted in it."""
        planned = self.result.workspace if self.result else None
        return planned or self.session.workspace

    def go_to(self, diagnostic: Diagnostic) -> None:
        """Put the cursor where the diagnostic points, if that is in the program."""
        position = editor_position(diagnostic, self.planned_workspace, self.editor.document.line_count)
        if position is None:
            self.notify(
                f"line {diagnostic.line} is in the file outside the program: {diagnostic.message}", severity="warning"
            )
            return
        self.editor.move_cursor(position, center=True)
        self.editor.focus()

    def action_next_problem(self) -> None:
        row = self.editor.cursor_location[0]
        count = self.editor.document.line_count
        inside = [
            (position, d)
            for d in self.diagnostics
            if (position := editor_position(d, self.planned_workspace, count)) is not None
        ]
        if not inside:
            self.notify("no problems in the program")
            return
        later = [(position, d) for position, d in inside if position[0] > row]
        self.go_to((later or inside)[0][1])

    # -- the Control Points pane's GS ------------------------------------------------------------------------

    def insert_statement(self, statement: str) -> None:
        """Insert at the cursor, on a line of its own."""
        editor = self.editor
        row, column = editor.cursor_location
        line = editor.document.get_line(row)
        before = "\n" if line[:column].strip() else ""
        after = "\n" if line[column:].strip() else ""
        editor.insert(f"{before}{statement}{after}")
        editor.focus()

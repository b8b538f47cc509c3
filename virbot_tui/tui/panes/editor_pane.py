"""The Programming pane: the program in a highlighting editor, with its diagnostics listed below it.

The editor owns the program's text: what is typed stays as typed, and the app reads it from the editor
(:attr:`EditorPane.typed_text`) when it needs it, never writing back what the editor made. A change made
elsewhere (a rename, an undo of a workspace edit) arrives as a new ``program`` and is made as edits at the
places that differ (:mod:`..state.text_changes`), keeping the cursor and the editor's undo history; only another
file is loaded afresh. Its gutter numbers are the file's own lines, so they match the diagnostics (and
``virbot check``). Lines with a problem get a marker in the gutter and
the offending text underlined; while a program runs, its running line is highlighted.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from typing import TYPE_CHECKING

from rich.segment import Segment
from rich.text import Text
from textual import events, on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.message import Message
from textual.reactive import var
from textual.strip import Strip
from textual.widgets import OptionList, Static, TextArea
from textual.widgets.option_list import Option
from textual.widgets.text_area import Edit, Selection

from ...core.diagnostics import Diagnostic, counted
from ...core.program_text import tokenize_for_highlight
from ...core.visible import hidden_characters, visible_in_place
from ..keys import BurstTabs, InlineBindings
from ..playback import RATE_KEYS
from ..state.run_controller import IDLE, RunState
from ..state.session import FailedFile, ProgramText
from ..state.text_changes import replacements
from .pane import Pane
from .problems_list import DiagnosticsList, Mark, cut_off, diagnostic_prompt, editor_marks, editor_position

if TYPE_CHECKING:
    from ...core.check import CheckResult


class ProgramEditor(BurstTabs, InlineBindings, TextArea):
    """A TextArea that highlights the program language and marks the lines diagnostics point at; its keys
    take effect in the order they were typed, a tab in a burst of text being text (:mod:`keys`)."""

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
    DEFAULT_CSS = """
    ProgramEditor .program-editor--command {
        color: $accent;
        text-style: bold;
    }
    ProgramEditor .program-editor--approach {
        color: $secondary;
        text-style: bold;
    }
    ProgramEditor .program-editor--point {
        color: $primary-lighten-2;
    }
    ProgramEditor .program-editor--number {
        color: $warning;
    }
    ProgramEditor .program-editor--comment {
        color: $text-muted;
        text-style: italic;
    }
    ProgramEditor .program-editor--punctuation {
        color: $text-muted;
    }
    ProgramEditor .program-editor--error-token {
        color: $error;
    }
    ProgramEditor .program-editor--error {
        text-style: bold underline;
        color: $error;
    }
    ProgramEditor .program-editor--warning {
        text-style: underline;
        color: $warning;
    }
    ProgramEditor .program-editor--gutter-error {
        color: $error;
        text-style: bold;
    }
    ProgramEditor .program-editor--gutter-warning {
        color: $warning;
    }
    ProgramEditor .program-editor--running {
        background: $success 40%;
    }
    """

    BINDINGS = [
        Binding("ctrl+home", "document_edge(False)", "Start of the program", show=False, id="program.start"),
        Binding("ctrl+end", "document_edge(True)", "End of the program", show=False, id="program.end"),
    ]

    def __init__(self, text: str, first_line: int, **kwargs) -> None:
        self.marks: dict[int, list[Mark]] = {}
        self.running_row: int | None = None
        self.run_active = False  # a run plays or is paused: the rate keys are the app's, not text
        self._tokens: dict[int, list[tuple[int, int, str]]] = {}
        self._tokens_stale = False  # while a change is made in several edits: tokenized once, at its end
        super().__init__(
            text,
            soft_wrap=True,  # a long comment wraps, read whole at 80×24, not cut at the pane's edge
            show_line_numbers=True,
            tab_behavior="focus",
            line_number_start=first_line,
            highlight_cursor_line=True,
            **kwargs,
        )

    def check_consume_key(self, key: str, character: str | None) -> bool:
        return not (self.run_active and key in RATE_KEYS) and super().check_consume_key(key, character)

    def on_resize(self, event: events.Resize) -> None:
        # The problems under the editor come and go with the plan: the line being typed stays in sight.
        if self.has_focus:
            self.call_after_refresh(self.scroll_cursor_visible)

    async def on_key(self, event: events.Key) -> None:
        # (Textual calls each class's own key handler in turn, this class's first.)
        rate_key = self.run_active and event.key in RATE_KEYS
        text = not (self.read_only or rate_key) and (event.is_printable or event.key in ("enter", "ctrl+j", "tab"))
        if await self.burst_tab(event, text):
            return
        if rate_key:
            # At ×¼ (or ×4) the app's < (or >) is off, and the key would come here: typed, it would change the
            # program and stop the run.
            event.prevent_default()
            event.stop()
        elif event.key == "ctrl+j" and text:
            # A line feed is how lines arrive from a paste the terminal does not bracket, or tmux's send-keys:
            # Textual names it ctrl+j, which a TextArea drops, joining the lines. It is a new line, as enter is.
            event.prevent_default()
            event.stop()
            self.type_text("\n")

    def action_document_edge(self, end: bool) -> None:
        self.move_cursor(self.document.end if end else self.document.start)

    def take_change(self, text: str) -> None:
        """Make the text ``text`` by edits where the two differ, as one step of the undo history."""
        history = self.history
        made: list[Edit] = []
        history.record = made.append  # type: ignore[method-assign]  # TextArea makes each a step of its own
        self._tokens_stale = True
        try:
            for place in reversed(replacements(self.text, text)):
                self.replace(place.text, place.start, place.end)
        finally:
            del history.record
            self._tokens_stale = False
        if made:
            history._undo_stack.append(made)  # one step, undone as one
            history._redo_stack.clear()
            history.checkpoint()
        self._build_highlight_map()

    def _undo_batch(self, edits: Sequence[Edit]) -> None:
        # Textual fits the scroll bars to the text before it puts the cursor back, and looks up the cursor then:
        # on a line the undo took away (a statement written below the last line), that is an error. The top of
        # the edits is on a line that stays; the undo then puts the cursor where it was.
        if edits:
            self.selection = Selection.cursor(min(edit.top for edit in edits))
        super()._undo_batch(edits)

    def _redo_batch(self, edits: Sequence[Edit]) -> None:
        if edits:
            self.selection = Selection.cursor(min(edit.top for edit in edits))
        super()._redo_batch(edits)

    def _build_highlight_map(self) -> None:
        # TextArea calls this after every change to the text: the place to re-tokenize it.
        super()._build_highlight_map()
        if self._tokens_stale:
            return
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

    def _refresh_size(self) -> None:
        super()._refresh_size()
        # A hidden character measures no cell but is drawn in one (see get_line): room for them, not cut off.
        if not self.soft_wrap:
            extra = max((len(hidden_characters(line)) for line in self.document.lines), default=0)
            if extra:
                self.virtual_size = self.virtual_size.with_width(self.virtual_size.width + extra)

    def get_line(self, line_index: int) -> Text:
        # Hidden characters drawn as one visible one each (␛ for ESC), in the error style: sent raw, an ESC
        # would drive the terminal (and rich would drop a BEL, moving the styles after it).
        text = self.document.get_line(line_index)
        line = Text(visible_in_place(text), end="", no_wrap=True)
        for start, end, kind in self._tokens.get(line_index, ()):
            line.stylize(self.get_component_rich_style(f"program-editor--{kind}", partial=True), start, end)
        for start, end, severity in self.marks.get(line_index, ()):
            line.stylize(self.get_component_rich_style(f"program-editor--{severity}", partial=True), start, end)
        for index in hidden_characters(text):
            line.stylize(self.get_component_rich_style("program-editor--error-token", partial=True), index, index + 1)
        return line

    def render_line(self, y: int) -> Strip:
        strip = super().render_line(y)
        try:  # the program's line and which of its wrapped parts this is (TextArea's own table of them)
            row, section = self.wrapped_document._offset_to_line_info[y + self.scroll_offset.y]
        except IndexError:
            return strip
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
            number = f"{row + self.line_number_start:>{gutter_width - 2}}{marker} " if section == 0 else ""
            gutter = Strip([Segment(number.ljust(gutter_width), style)], gutter_width)
        return Strip.join([gutter, text])


class EditorPane(Pane):
    PANE_ID = "program"
    PANE_TITLE = "Program"
    PANE_KEY = "f4"
    DEFAULT_CSS = """
    #editor {
        height: 1fr;
        border: none;
        padding: 0;
        /* lines wrap: each column the scrollbar gives back is a column of program (a 74-character line whole
           at 120×40 with the scrollbar shown) */
        scrollbar-size-vertical: 1;
    }
    #diagnostics {
        /* a line a problem (the hint line under it has the highlighted one's hint), as many as there are up
           to 40 % of the pane (six at 80×24): the editor keeps the rest, also at 120×40 where a long Points
           list leaves the pane a dozen lines */
        height: auto;
        text-wrap: nowrap;
        text-overflow: ellipsis;
        max-height: 40%;
        border: none;
        border-top: solid $panel-lighten-2;
        padding: 0;
    }
    #diagnostic-hint {
        /* the highlighted problem's hint, wrapped, under its whole text when the list's line cuts it off
           (at 80×24 most are): read in full without leaving the app */
        height: auto;
        max-height: 8;
        padding: 0 1;
        color: $text-muted;
    }
    """
    BINDINGS = [
        Binding(
            "ctrl+n",
            "next_problem",
            "Next problem",
            id="program.next_problem",
            tooltip="move the cursor to the next line with a diagnostic",
        ),
    ]
    HELP_ALSO = tuple(DiagnosticsList.BINDINGS)

    class ProgramTyped(Message):
        """The editor's text changed: the app reads it (:attr:`typed_text`)."""

    # From the app:
    program: var[ProgramText] = var(ProgramText("", 1, 1), init=False)
    plan: var[CheckResult | None] = var(None, init=False)
    run_state: var[RunState] = var(IDLE, init=False)
    run_pending: var[bool] = var(False, init=False)  # F7 waits for the plan of what was typed
    failed: var[FailedFile | None] = var(None, init=False)

    def compose(self) -> ComposeResult:
        yield self._editor
        yield DiagnosticsList(id="diagnostics")
        yield Static(id="diagnostic-hint")

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self._opening: int | None = None  # the session whose program the editor shows; None: none yet
        self._editor = ProgramEditor("", 1, id="editor")

    @property
    def typed_text(self) -> str | None:
        """The program as the editor has it now (None: it shows none yet)."""
        return None if self._opening is None else self.editor.text

    @property
    def editor(self) -> ProgramEditor:
        return self._editor

    @property
    def main_widget(self) -> ProgramEditor:
        return self.editor

    @property
    def diagnostics(self) -> list[Diagnostic]:
        """The problems as listed: errors first, each kind from the top of the file."""
        found = self.plan.diagnostics if self.plan is not None else []
        return sorted(found, key=lambda d: (not d.is_error, d.line, d.column))

    # -- drawing what the app sends ------------------------------------------------------------------------

    def watch_program(self, program: ProgramText) -> None:
        editor = self.editor
        editor.line_number_start = program.line
        if program.opening != self._opening:  # another file: its own text and undo history
            self._opening = program.opening
            editor.load_text(program.text)
        elif editor.text != program.text:  # changed elsewhere (the app reads typing from here: never an echo)
            editor.take_change(program.text)

    @on(TextArea.Changed, "#editor")
    def text_changed(self) -> None:
        self.ask(self.ProgramTyped())

    def watch_plan(self, result: CheckResult | None) -> None:
        editor = self.editor
        listing = self.query_one("#diagnostics", DiagnosticsList)
        diagnostics = self.diagnostics
        planned = self.planned_program
        editor.set_marks(editor_marks(diagnostics, planned, editor.document.lines) if result else {})
        highlighted = listing.highlighted
        listing.clear_options()
        others = set(map(id, self.failed.diagnostics)) if self.failed else set()
        name = self.failed.name if self.failed else ""
        listing.add_options([Option(diagnostic_prompt(d, name if id(d) in others else "")) for d in diagnostics])
        if highlighted is not None and diagnostics:
            listing.highlighted = min(highlighted, len(diagnostics) - 1)
        listing.display = bool(diagnostics)  # no room taken by an empty list
        errors = len([d for d in diagnostics if d.is_error])
        warnings = len(diagnostics) - errors
        counts = f"{counted(errors, 'error')} · {counted(warnings, 'warning')}"
        self.set_subtitle(counts if diagnostics else "no problems" if result else "")
        self.show_hint()

    def watch_run_state(self, state: RunState) -> None:
        editor = self.editor
        row = state.line - self.program.line
        inside = 0 <= row < editor.document.line_count
        self.hold_rate_keys()
        playing = state.phase in ("running", "paused")
        editor.set_running_row(row if playing and inside else None)
        if state.phase == "failed" and inside:
            editor.move_cursor((row, 0))

    def watch_run_pending(self) -> None:
        self.hold_rate_keys()

    def hold_rate_keys(self) -> None:
        """< and > are the run's while it plays or F7 waits for it to start, text when there is none."""
        active = self.run_state.phase in ("running", "paused") or self.run_pending
        if active != self.editor.run_active:
            self.editor.run_active = active
            self.app.refresh_bindings()  # the footer shows them or not

    # -- diagnostics -----------------------------------------------------------------------------------------

    def on_resize(self, event: events.Resize) -> None:
        self.call_after_refresh(self.show_hint)  # wider or narrower: another problem's line may be cut off

    @on(OptionList.OptionHighlighted, "#diagnostics")
    def show_hint(self) -> None:
        listing = self.query_one("#diagnostics", DiagnosticsList)
        index = listing.highlighted
        diagnostics = self.diagnostics
        text = Text()
        if not diagnostics:
            text = Text("✓ no problems" if self.plan else "checking…")
        elif index is not None and index < len(diagnostics):
            prompt = listing.get_option_at_index(index).prompt
            if isinstance(prompt, Text) and cut_off(prompt, listing):
                text = prompt.copy()
            if diagnostics[index].hint:
                text.append(f"{chr(10) if text else ''}hint: {diagnostics[index].hint}", style="italic")
        if not text:
            text = Text("line:column of the file, as in the gutter · enter: go there · ctrl+n: next")
        self.query_one("#diagnostic-hint", Static).update(text)

    @on(OptionList.OptionSelected, "#diagnostics")
    def diagnostic_chosen(self, event: OptionList.OptionSelected) -> None:
        self.go_to(self.diagnostics[event.option_index])

    @property
    def planned_program(self) -> ProgramText:
        """Where the program was when the diagnostics were found: their lines are counted from there."""
        planned = self.plan.workspace if self.plan is not None else None
        if planned is None:
            return self.program
        return ProgramText(planned.program, planned.program_line, planned.program_column)

    def go_to(self, diagnostic: Diagnostic) -> None:
        """Put the cursor where the diagnostic points, if that is in the program."""
        if self.failed and any(diagnostic is other for other in self.failed.diagnostics):
            self.notify(f"{self.failed.name} could not be opened; fix it in another editor: {diagnostic.message}")
            return
        position = editor_position(diagnostic, self.planned_program, self.editor.document.line_count)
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
        planned = self.planned_program
        inside = sorted(
            ((position, d) for d in self.diagnostics if (position := editor_position(d, planned, count)) is not None),
            key=lambda found: found[0],
        )
        if not inside:
            self.notify("no problems in the program")
            return
        later = [(position, d) for position, d in inside if position[0] > row]
        self.go_to((later or inside)[0][1])

    # -- the Control Points pane's GS ------------------------------------------------------------------------

    def insert_statement(self, statement: str) -> None:
        """Insert on a line of its own: above the cursor's line when the cursor is at its start, else below.

        In the editor's own turn, after the keys it has yet to handle (an arrow typed just before)."""
        self.editor.call_later(self._insert_statement, statement)

    def _insert_statement(self, statement: str) -> None:
        editor = self.editor
        row, column = editor.cursor_location
        line = editor.document.get_line(row)
        editor.history.checkpoint()  # a step of its own: ctrl+z right after takes back this line alone
        if not line.strip():
            editor.replace(statement, (row, 0), (row, len(line)))
        elif not line[:column].strip():
            editor.insert(f"{statement}\n", (row, 0))
            editor.move_cursor((row, len(statement)))
        else:
            editor.insert(f"\n{statement}", (row, len(line)))
        editor.history.checkpoint()
        editor.focus()
        # At 80 columns the editor was hidden until now, too narrow for the cursor: it scrolled sideways for it.
        editor.call_after_refresh(self._scroll_to_cursor)

    def _scroll_to_cursor(self) -> None:
        self.editor.scroll_to(x=0, animate=False, immediate=True)
        self.editor.scroll_cursor_visible()

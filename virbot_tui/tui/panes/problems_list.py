"""The program's problems: where each is in the editor (its marks, the place to go to), and its line in the list
under the editor, whose highlighted one the Programming pane shows whole when the list's line cuts it off."""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence

from rich.cells import cell_len
from rich.text import Text
from textual.binding import Binding
from textual.widgets import OptionList

from ...core.diagnostics import Diagnostic
from ...core.visible import visible
from ..state.session import ProgramText

Mark = tuple[int, int, str]  # start and end column in the editor's line, severity


def editor_marks(diagnostics: list[Diagnostic], program: ProgramText, lines: Sequence[str]) -> dict[int, list[Mark]]:
    """Each diagnostic inside the program as a mark on its editor line (file line - first program line)."""
    marks: dict[int, list[Mark]] = defaultdict(list)
    for diagnostic in diagnostics:
        position = editor_position(diagnostic, program, len(lines))
        if position is None:
            continue
        row, start = position
        end = diagnostic.end_column - (diagnostic.column - start)
        length = len(lines[row])
        start = min(start, max(length - 1, 0))
        marks[row].append((start, max(min(end, length), start + 1), diagnostic.severity))
    return dict(marks)


def editor_position(diagnostic: Diagnostic, program: ProgramText, line_count: int) -> tuple[int, int] | None:
    """The editor's (row, column) for a diagnostic's file position, or None outside the program."""
    row = diagnostic.line - program.line
    if not 0 <= row < line_count:
        return None
    first_column = program.column if row == 0 else 1
    return row, max(diagnostic.column - first_column, 0)


def diagnostic_prompt(diagnostic: Diagnostic, file_name: str = "") -> Text:
    """``file_name``: the diagnostic is about another file (one that could not be opened). What it causes is
    folded under it, a dim indented line each."""
    error = diagnostic.is_error
    text = Text(f"{visible(file_name)}:" if file_name else "", style="dim")
    text.append(f"{diagnostic.line}:{diagnostic.column} ", style="dim")
    text.append("✗ " if error else "▲ ", style="bold red" if error else "bold yellow")
    text.append(visible(diagnostic.message))
    text.append(f" [{diagnostic.code}]", style="dim")
    for caused in diagnostic.caused:
        text.append(f"\n    ↳ {caused.line}:{caused.column} {caused.message} [{caused.code}]", style="dim")
    return text


def cut_off(prompt: Text, listing: OptionList) -> bool:
    """Whether a line of the option's prompt is too long for the list, which cuts it off (one line a problem)."""
    room = listing.scrollable_content_region.width - listing.get_component_styles("option-list--option").padding.width
    return max(map(cell_len, prompt.plain.split("\n"))) > room


class DiagnosticsList(OptionList):
    """The program's problems; enter puts the cursor on the chosen one."""

    def on_focus(self) -> None:
        # Reached with tab, the first problem is highlighted: its hint shows, and enter goes there at once.
        if self.highlighted is None and self.option_count:
            self.highlighted = 0

    BINDINGS = [
        Binding(
            "enter",
            "select",
            "Go to the problem",
            key_display="enter",
            id="program.go_to_problem",
            tooltip="in the list of problems: put the cursor where the chosen one is",
        )
    ]

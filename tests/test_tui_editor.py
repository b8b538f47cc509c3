"""The program editor: highlighting, live diagnostics with their lines, marks, and jumping to a problem."""

from __future__ import annotations

import pytest
from textual.widgets import OptionList
from tui_helpers import burst, screen_lines, settle, shown

from virbot_tui.tui import app as app_module
from virbot_tui.tui.panes.editor_pane import EditorPane, ProgramEditor

pytestmark = pytest.mark.tui

FIRST_LINE = 6  # the fixture's program starts on file line 6
LAST_ROW = 8  # its last editor row, empty, is file line 14


async def type_at_end(pilot, app, text: str) -> ProgramEditor:
    """Put ``text`` at the end of the program as one edit, as a paste would."""
    await pilot.press("f4")
    editor = app.query_one(ProgramEditor)
    editor.move_cursor((LAST_ROW, 0))
    editor.insert(text)
    return editor


async def test_the_gutter_counts_file_lines(app_pilot):
    app = app_pilot.app
    editor = app.query_one(ProgramEditor)
    assert editor.line_number_start == FIRST_LINE == app.session.workspace.program_line


async def test_a_bad_gs_line_shows_its_diagnostic_and_marks_the_line(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    editor = await type_at_end(pilot, app, "GS FRONT P1 P2 P3;")
    await settle(pilot)
    assert app.session.program_text.endswith("HOME;\nGS FRONT P1 P2 P3;")
    [problem] = [d for d in app.plan.diagnostics if d.code == "gs-too-few-points"]
    assert (problem.line, problem.column) == (14, 1)
    assert "GS needs at least 4 control points, got 3 (P1 P2 P3)" in problem.message
    listing = app.query_one("#diagnostics", OptionList)
    assert "14:1 ✗ GS needs at least 4 control points" in str(listing.get_option_at_index(0).prompt)
    assert [severity for _, _, severity in editor.marks[LAST_ROW]] == ["error"]
    gutter = "".join(segment.text for segment in editor.render_line(LAST_ROW - editor.scroll_offset.y))
    assert gutter.startswith("14●")
    assert app.query_one(EditorPane).border_subtitle == "1 error · 0 warnings"
    assert app.session.dirty and app.sub_title.endswith("●")


async def test_choosing_a_diagnostic_moves_the_cursor_there(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    editor = await type_at_end(pilot, app, "GP P1;\nGP FRNT P9;")
    await settle(pilot)
    codes = [d.code for d in app.plan.diagnostics]
    assert "unknown-approach" in codes and "unknown-point" in codes  # FRNT and P9, each said
    editor.move_cursor((0, 0))
    listing = app.query_one("#diagnostics", OptionList)
    listing.focus()
    listing.highlighted = 0
    await pilot.press("enter")
    await pilot.pause()
    first = app.plan.diagnostics[0]
    assert editor.has_focus
    assert editor.cursor_location == (first.line - FIRST_LINE, first.column - 1)


async def test_next_problem_walks_through_the_program(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    editor = await type_at_end(pilot, app, "GP P9;")
    await settle(pilot)
    editor.move_cursor((0, 0))
    await pilot.press("ctrl+n")
    assert editor.cursor_location[0] == LAST_ROW


async def test_keywords_approaches_and_points_are_highlighted(app_pilot):
    app = app_pilot.app
    editor = app.query_one(ProgramEditor)
    line = editor.get_line(3)  # GS FRONT P1 P2 P3 P4;
    styles = {line.plain[span.start : span.end]: span.style for span in line.spans}
    assert styles["GS"] == editor.get_component_rich_style("program-editor--command", partial=True)
    assert styles["FRONT"] == editor.get_component_rich_style("program-editor--approach", partial=True)
    assert styles["P1"] == editor.get_component_rich_style("program-editor--point", partial=True)
    assert len({styles["GS"], styles["FRONT"], styles["P1"]}) == 3
    comment = editor.get_line(0)
    assert comment.spans[0].style == editor.get_component_rich_style("program-editor--comment", partial=True)


async def test_a_rename_elsewhere_reloads_the_editor_and_keeps_typing(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    editor = await type_at_end(pilot, app, "GP P1;")
    await pilot.press("f2", "n")
    await pilot.pause()
    app.screen.query_one("#field-0").value = "start"
    await pilot.press("enter")
    await settle(pilot)
    assert editor.text.endswith("HOME;\nGP start;")
    assert app.session.workspace.program == editor.text


async def test_ctrl_end_goes_to_the_end_of_the_program(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    await pilot.press("f4", "ctrl+end")
    editor = app.query_one(ProgramEditor)
    assert editor.cursor_location == (LAST_ROW, 0)
    await pilot.press("ctrl+home")
    assert editor.cursor_location == (0, 0)


@pytest.mark.app(size=(80, 24))
async def test_the_list_of_problems_takes_only_the_room_it_needs(app_pilot):
    app = app_pilot.app
    await app_pilot.press("f4")
    editor, listing = app.query_one(ProgramEditor), app.query_one("#diagnostics", OptionList)
    assert not app.plan.diagnostics and listing.outer_size.height == 0
    assert editor.size.height >= 15
    await type_at_end(app_pilot, app, "GP P9;")
    await settle(app_pilot)
    assert len(app.plan.diagnostics) == 1 and listing.outer_size.height == 2  # a rule, and the problem's line
    assert editor.size.height >= 13


@pytest.mark.app(program="HOME;\n" * 40)
async def test_the_line_being_typed_stays_in_sight_when_the_problems_under_it_take_room(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    await pilot.press("f4", "ctrl+end")
    editor = app.query_one(ProgramEditor)
    await burst(pilot, *"GP P9;")  # an unknown point: the list of problems opens under the editor
    await settle(pilot)
    assert app.plan.errors and editor.cursor_location == (40, 6)
    top = editor.scroll_offset.y
    assert top <= 40 < top + editor.scrollable_content_region.height


async def test_a_burst_of_typing_is_planned_once_for_its_last_text(app_pilot, monkeypatch):
    app = app_pilot.app
    await app_pilot.press("f4", "ctrl+end")
    planned, program_job = [], app_module.program_job

    def counted(session):
        planned.append(session.program_text)
        return program_job(session)

    monkeypatch.setattr(app_module, "program_job", counted)
    await burst(app_pilot, *"GP P5;")  # one key a press would wait longer than the pause on a busy machine
    assert planned == [app.query_one(ProgramEditor).text] and planned[0].endswith("HOME;\nGP P5;")


async def test_a_gp_without_its_point_is_marked_where_the_point_is_missing(app_pilot):
    app = app_pilot.app
    editor = await type_at_end(app_pilot, app, "GP FRONT;")
    await settle(app_pilot)
    [problem] = app.plan.diagnostics
    assert (problem.line, problem.column, problem.message) == (14, 9, "GP FRONT needs a point after the approach")
    assert editor.marks[LAST_ROW] == [(8, 9, "error")]  # under the ';', not the whole line from column 1


@pytest.mark.app(points=["Q1 = { joints = [0, 60, -60, 0, 0] }"], program="GP A;\nGP B;\nGP C;\nGP D;\nGP E;\n")
async def test_with_a_long_points_list_and_many_problems_the_editor_keeps_most_of_the_program_pane(app_pilot):
    app = app_pilot.app
    pane, editor = app.query_one(EditorPane), app.query_one(ProgramEditor)
    assert len(app.plan.errors) >= 5 and pane.region.height <= 13  # eight points: the pane gets what is left
    assert editor.size.height >= pane.size.height / 2


@pytest.mark.app(program=";\nGP P6;\n;;\nGP A;\nGP B;\nGP C;\nGP D;\n")
async def test_the_problems_list_errors_first_a_line_each_and_says_whose_lines_it_counts(app_pilot):
    app = app_pilot.app
    listing = app.query_one("#diagnostics", OptionList)
    prompts = [str(listing.get_option_at_index(i).prompt) for i in range(listing.option_count)]
    assert [prompt.split(" ")[:2] for prompt in prompts] == [
        ["9:4", "✗"],
        ["10:4", "✗"],
        ["11:4", "✗"],
        ["12:4", "✗"],
        ["6:1", "▲"],
        ["8:1", "▲"],
        ["8:2", "▲"],
    ]  # file lines: the program starts on line 6
    assert listing.virtual_size.height == listing.option_count  # one line a problem
    assert "line:column of the file" in shown(app, "#diagnostic-hint")
    editor = app.query_one(ProgramEditor)
    await app_pilot.press("f4")
    editor.move_cursor((0, 0))
    await app_pilot.press("ctrl+n")
    assert editor.cursor_location == (2, 0)  # the next problem down, a warning, not the first error


@pytest.mark.app(
    program="GP UP P5;\nGP UP behind;\nHOME;\n",
    points=["behind = { xyz = [-400.0, 0.0, -150.0], pitch = -90.0, roll = 0.0 }"],
)
async def test_a_failure_lists_what_it_causes_folded_under_it_and_the_line_after_it_not_checked(app_pilot):
    app = app_pilot.app
    await settle(app_pilot)
    listing = app.query_one("#diagnostics", OptionList)
    prompts = [str(listing.get_option_at_index(i).prompt) for i in range(listing.option_count)]
    cause = next(prompt for prompt in prompts if "behind is out of reach" in prompt)
    head, *folded = cause.splitlines()
    assert head.startswith("7:7 ✗ behind is out of reach") and head.endswith("[unreachable-point]")
    assert [line.split()[:2] for line in folded] == [["↳", "7:1"]] * len(folded) and folded
    assert folded[-1].endswith("[joint-jump]")
    assert any(prompt.startswith("8:1 ▲ not checked: ") for prompt in prompts)
    assert app.query_one(EditorPane).border_subtitle.startswith("1 error · ")


@pytest.mark.parametrize("size", [(120, 40), (80, 24)])
@pytest.mark.app(program="GP P6;\nHOME now;\nGP FRONT FAR;\n")
async def test_the_highlighted_problem_is_read_whole_under_the_list_where_its_line_cuts_it_off(app_pilot, size):
    app, pilot = app_pilot.app, app_pilot
    await pilot.resize_terminal(*size)
    await settle(pilot)
    await pilot.press("f4", "tab")  # the list: its first problem highlighted as it gets the focus
    listing = app.query_one("#diagnostics", OptionList)
    assert listing.highlighted == 0
    assert " ".join(shown(app, "#diagnostic-hint").split()) == "hint: write 'HOME;'"  # whole in the list already
    await pilot.press("down")
    await pilot.pause()
    far = "8:10 ✗ FAR is out of reach with approach FRONT, elbow up: 298.5 mm too far [unreachable-point]"
    assert listing.region.width < len(far)  # the list's line cuts it off …
    hint = "hint: move the point toward the arm's working range, or choose another approach"
    read = " ".join(shown(app, "#diagnostic-hint").split())
    assert read.startswith(f"{far} ↳ 8:1 joint 3 (elbow) jumps") and read.endswith(hint)  # … read whole under it
    assert screen_lines(app.query_one("#diagnostic-hint"))[-1].rstrip().endswith("approach")  # on screen, not cut

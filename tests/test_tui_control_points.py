"""The Control Points pane: reorder, add, remove, validate (green and red rows), approach, GS into the program."""

from __future__ import annotations

import pytest
from tui_helpers import messages, running, settle, shown

from virbot_tui.core import ER4PC, Approach, TaughtPoint
from virbot_tui.core.collision import Obstacle, World
from virbot_tui.tui.app import VirbotApp
from virbot_tui.tui.dialogs.screens import FormScreen
from virbot_tui.tui.panes.control_points_pane import ControlPointsPane
from virbot_tui.tui.panes.preview_pane import PreviewPane
from virbot_tui.tui.state.draft import compute_draft, draft_job

pytestmark = pytest.mark.tui
FAR_REASON = "FAR is out of reach with approach FRONT, elbow up: 298.5 mm too far"


def rows(pane: ControlPointsPane) -> list[tuple[str, str, object]]:
    """(name, status, style) of each row (a marked row's name starts with •)."""
    table = pane.table
    return [
        (cells[1].plain.lstrip(" "), cells[2].plain, cells[1].style)
        for cells in map(table.get_row_at, range(table.row_count))
    ]


@pytest.fixture
async def pane(app_pilot) -> ControlPointsPane:
    await app_pilot.press("f3")
    return app_pilot.app.query_one(ControlPointsPane)


async def add(pilot, name: str) -> None:
    await pilot.press("i")
    pilot.app.screen.query_one("#field-0").value = name
    await pilot.press("enter")
    await settle(pilot)


async def test_move_down_and_up_reorders_the_list_and_the_preview_follows(app_pilot, pane):
    app = app_pilot.app
    await app_pilot.press("shift+down")
    await settle(app_pilot)
    assert app.session.workspace.control_points == ["P2", "P1", "P3", "P4"]
    assert pane.table.cursor_row == 1
    assert [name for name, _, _ in rows(pane)] == ["P2", "P1", "P3", "P4"]
    assert app.query_one(PreviewPane).draft.names == ("P2", "P1", "P3", "P4")
    await app_pilot.press("shift+down", "shift+down", "shift+down", "shift+up")
    await settle(app_pilot)
    assert app.session.workspace.control_points == ["P2", "P3", "P1", "P4"]
    assert 'control_points = ["P2", "P3", "P1", "P4"]' in app.session.workspace.dumps()


def scene_builds(preview: PreviewPane) -> tuple[int, int]:
    """How many times the preview has built its still scene, and laid it out and rasterised it."""
    return preview.scene_cache.misses, preview.view.layout_cache.misses


async def test_a_move_builds_the_preview_s_scene_once(app_pilot, pane):
    preview = app_pilot.app.query_one(PreviewPane)
    before = scene_builds(preview)
    await app_pilot.press("shift+down")
    await settle(app_pilot)
    assert preview.draft.names == ("P2", "P1", "P3", "P4")
    assert scene_builds(preview) == (before[0] + 1, before[1] + 1)
    await app_pilot.press("f5", "f3")  # nothing new to show: nothing built again
    await settle(app_pilot)
    assert scene_builds(preview) == (before[0] + 1, before[1] + 1)


async def test_a_plan_and_a_draft_that_arrive_together_build_the_scene_once(app_pilot):
    app = app_pilot.app
    preview = app.query_one(PreviewPane)
    app.session.workspace.set_control_points(["P2", "P1", "P3", "P4"])
    before = scene_builds(preview)
    # as a point edit's two results do when both are ready before the screen is drawn
    app.plan, app.draft = app.check_now(), draft_job(app.session)()
    await app_pilot.pause()
    await app_pilot.pause()
    assert preview.draft.names == ("P2", "P1", "P3", "P4")
    assert scene_builds(preview) == (before[0] + 1, before[1] + 1)


async def test_a_reorder_redraws_only_the_two_rows_it_swaps(app_pilot, pane):
    drawn = []  # the rows whose cells the table asks for again
    show = pane.table.show

    def show_recording(keys, render):
        show(keys, lambda row: (cells := render(row)) and drawn.append(cells[1].plain.strip()) or cells)

    pane.table.show = show_recording
    await app_pilot.press("shift+down")
    await settle(app_pilot)
    assert sorted(drawn) == ["P1", "P2"]  # the two rows, once each: not the rows below


async def test_add_inserts_after_the_highlighted_point_and_refuses_unknown_names(app_pilot, pane):
    app = app_pilot.app
    await app_pilot.press("down", "i")
    assert isinstance(app.screen, FormScreen)
    app.screen.query_one("#field-0").value = "P9"
    await app_pilot.press("enter")
    assert "no point named 'P9'" in str(app.screen.query_one("#form-error").render())
    app.screen.query_one("#field-0").value = "p5"  # point names are written as taught: P5
    await app_pilot.press("enter")
    assert str(app.screen.query_one("#form-error").render()).endswith("(did you mean P5?)")
    app.screen.query_one("#field-0").value = "P5"
    await app_pilot.press("enter")
    await settle(app_pilot)
    assert app.session.workspace.control_points == ["P1", "P2", "P5", "P3", "P4"]
    assert pane.table.cursor_row == 2


async def test_remove_takes_the_highlighted_point_out_of_the_list_only(app_pilot, pane):
    app = app_pilot.app
    await app_pilot.press("down", "x")
    await settle(app_pilot)
    assert app.session.workspace.control_points == ["P1", "P3", "P4"]
    assert "P2" in app.session.workspace.points
    assert pane.table.row_count == 3


async def test_home_and_end_go_to_the_first_and_the_last_row(app_pilot, pane):
    await app_pilot.press("end")
    assert pane.table.cursor_row == 3
    await app_pilot.press("home")
    assert pane.table.cursor_row == 0


async def test_validation_colours_rows_green_and_red_with_the_reason(app_pilot, pane):
    app = app_pilot.app
    await app_pilot.press("end")
    await add(app_pilot, "FAR")
    green = pane.component_style("control-points--ok")
    red = pane.component_style("control-points--bad")
    listed = rows(pane)
    assert [style for _, _, style in listed] == [green] * 4 + [red]
    assert listed[0][1] == "✓ reachable"
    assert listed[4][1] == "✗ out of reach"  # short enough for the column; the reason in full is below
    assert green.color != red.color
    await app_pilot.press("v")
    # the reason on a line of its own under the count, as the toast shows it (not a "\\n" in one line)
    assert f"1 of 5 control points cannot be reached with approach FRONT, elbow up:\n{FAR_REASON}" in messages(app)
    assert " ".join(shown(app, "#control-points-summary").split()) == FAR_REASON


async def test_the_approach_changes_the_validation_and_is_saved_in_the_workspace(app_pilot, pane, workspace_file):
    app = app_pilot.app
    await app_pilot.press("a", "a", "a")  # FRONT -> UP -> BACK -> FIXED
    await settle(app_pilot)
    assert app.session.approach is Approach.FIXED
    assert pane.draft.approach is Approach.FIXED
    assert pane.query_one("#approach").value is Approach.FIXED
    assert app.session.dirty
    await app_pilot.press("a", "ctrl+s")
    await settle(app_pilot)
    assert pane.current_draft().approach is Approach.FREE
    assert 'approach = "FREE"' in workspace_file.read_text()
    async with running(VirbotApp(workspace_file)) as reopened:
        assert reopened.app.query_one(ControlPointsPane).approach is Approach.FREE
        assert reopened.app.query_one("#approach").value is Approach.FREE


async def test_gs_writes_the_statement_on_a_line_of_its_own(app_pilot, pane):
    app = app_pilot.app
    editor = app.query_one("#editor")
    await app_pilot.press("a", "g")
    assert editor.has_focus
    assert editor.text.startswith("GS UP P1 P2 P3 P4;\n# in from the front")  # at a line's start: above it
    editor.move_cursor((4, 3))  # after "GS " on "GS FRONT P1 P2 P3 P4;"
    await app_pilot.press("f3", "g")
    lines = editor.text.splitlines()
    assert lines[4:6] == ["GS FRONT P1 P2 P3 P4;", "GS UP P1 P2 P3 P4;"]  # the line it was on stays whole
    await settle(app_pilot)
    assert app.session.program_text == editor.text
    assert [d.line for d in app.plan.diagnostics if d.code == "implicit-move"] == [6, 11]  # GS UP: turn first


@pytest.mark.app(
    size=(80, 24), program="GP FRONT P1;   # a comment that runs past the editor's right edge, far past it\n"
)
async def test_at_80_columns_the_written_gs_shows_from_its_first_column(app_pilot):
    app = app_pilot.app
    await app_pilot.press("f3", "g")
    await app_pilot.pause()
    editor = app.query_one("#editor")
    assert editor.has_focus and editor.text.startswith("GS FRONT P1 P2 P3 P4;\n")
    assert editor.scroll_offset.x == 0  # hidden until then, it had scrolled sideways to its cursor


async def test_gs_needs_four_control_points(app_pilot, pane):
    app = app_pilot.app
    await app_pilot.press("x", "g")
    assert any("GS needs at least 4 control points, the list has 3" in message for message in messages(app))
    assert app.query_one("#editor").text == app.session.workspace.program  # untouched


@pytest.mark.app(points=["HIGH = { joints = [0.0, 127.2, -100.0, -88.8, 0.0] }"])
async def test_a_long_reason_is_shown_under_the_list_in_at_most_three_lines(app_pilot, pane):
    await add(app_pilot, "HIGH")
    summary = pane.query_one("#control-points-summary")
    assert shown(app_pilot.app, "#control-points-summary").startswith("HIGH ")
    assert 2 <= summary.size.height <= 3
    assert pane.table.size.height >= 5  # the list keeps its room


def test_the_draft_marks_a_control_point_in_collision_red_with_the_reason():
    points = {
        name: TaughtPoint(name, xyz=xyz, pitch=-90.0)
        for name, xyz in (("A", (300.0, -100.0, 150.0)), ("B", (350.0, 0.0, 80.0)), ("C", (300.0, 100.0, -30.0)))
    }
    world = World([Obstacle("jig", (330.0, -20.0, 0.0), (370.0, 20.0, 100.0))])
    draft = compute_draft(list(points), points, Approach.UP, "up", 10, 0.5, ER4PC(), "centripetal", world)
    assert draft.reachable.tolist() == [True, False, False]
    assert draft.statuses == ("reachable", "collision", "collision")
    assert draft.reasons[1:] == (  # the core's words, as the program's check says them
        "B is in collision with approach UP, elbow up: the gripper hits box 'jig' by 20.0 mm",
        "C is in collision with approach UP, elbow up: the gripper hits the table by 30.0 mm",
    )


async def test_marked_rows_move_as_a_block_and_are_removed_together(app_pilot, pane):
    app = app_pilot.app
    await app_pilot.press("down", "space", "down", "space")  # P2 and P3
    assert pane.marked == {1, 2} and "2 marked" in str(pane.border_subtitle)
    await app_pilot.press("shift+up", "shift+up")  # the second press finds the block at the top: no move
    await settle(app_pilot)
    assert app.session.workspace.control_points == ["P2", "P3", "P1", "P4"]
    assert pane.marked == {0, 1}  # the marks went with the points
    assert [name for name, _, _ in rows(pane)][:2] == ["•P2", "•P3"]
    await app_pilot.press("shift+down", "shift+down", "shift+down")
    await settle(app_pilot)
    assert app.session.workspace.control_points == ["P1", "P4", "P2", "P3"]
    await app_pilot.press("x")
    await settle(app_pilot)
    assert app.session.workspace.control_points == ["P1", "P4"] and pane.marked == set()
    await app_pilot.press("ctrl+z")
    await settle(app_pilot)
    assert app.session.workspace.control_points == ["P1", "P4", "P2", "P3"]
    assert "undid: remove P2 P3 from the control points" in messages(app)


async def test_undo_of_the_approach_puts_the_old_one_back(app_pilot, pane):
    app = app_pilot.app
    await app_pilot.press("a", "a", "ctrl+z")
    await settle(app_pilot)
    assert app.session.approach is Approach.UP and pane.query_one("#approach").value is Approach.UP
    assert "undid: set the approach to BACK" in messages(app)
    await app_pilot.press("ctrl+z")
    assert "approach = " not in app.session.workspace.dumps() and not app.session.dirty

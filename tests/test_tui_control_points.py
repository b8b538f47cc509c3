"""The Control Points pane: reorder, add, remove, validate (green and red rows), approach, GS into the program."""

from __future__ import annotations

from virbot_tui.core import Approach
from virbot_tui.tui.app import VirbotApp
from virbot_tui.tui.control_points_pane import ControlPointsPane
from virbot_tui.tui.preview_pane import PreviewPane
from virbot_tui.tui.screens import FormScreen


def rows(pane: ControlPointsPane) -> list[tuple[str, str, object]]:
    """(name, status, style) of each row."""
    table = pane.table
    return [(cells[1].plain, cells[2].plain, cells[1].style) for cells in map(table.get_row_at, range(table.row_count))]


async def open_control_points(app, pilot, settle) -> ControlPointsPane:
    await settle(pilot)
    await pilot.press("f3")
    await pilot.pause()
    return app.query_one(ControlPointsPane)


async def test_move_down_and_up_reorders_the_list_and_the_preview_follows(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        pane = await open_control_points(app, pilot, settle)
        await pilot.press("shift+down")
        await settle(pilot)
        assert app.session.workspace.control_points == ["P2", "P1", "P3", "P4"]
        assert pane.table.cursor_row == 1
        assert [name for name, _, _ in rows(pane)] == ["P2", "P1", "P3", "P4"]
        assert app.query_one(PreviewPane).draft.names == ("P2", "P1", "P3", "P4")
        await pilot.press("shift+down", "shift+down", "shift+down", "shift+up")
        await settle(pilot)
        assert app.session.workspace.control_points == ["P2", "P3", "P1", "P4"]
        assert 'control_points = ["P2", "P3", "P1", "P4"]' in app.session.workspace.dumps()


async def test_add_inserts_after_the_highlighted_point_and_refuses_unknown_names(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        pane = await open_control_points(app, pilot, settle)
        await pilot.press("down", "i")
        await pilot.pause()
        assert isinstance(app.screen, FormScreen)
        app.screen.query_one("#field-0").value = "P9"
        await pilot.press("enter")
        await pilot.pause()
        assert "no point named 'P9'" in str(app.screen.query_one("#form-error").render())
        app.screen.query_one("#field-0").value = "P5"
        await pilot.press("enter")
        await settle(pilot)
        assert app.session.workspace.control_points == ["P1", "P2", "P5", "P3", "P4"]
        assert pane.table.cursor_row == 2


async def test_remove_takes_the_highlighted_point_out_of_the_list_only(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        pane = await open_control_points(app, pilot, settle)
        await pilot.press("down", "x")
        await settle(pilot)
        assert app.session.workspace.control_points == ["P1", "P3", "P4"]
        assert "P2" in app.session.workspace.points
        assert pane.table.row_count == 3


async def test_validation_colours_rows_green_and_red_with_the_reason(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        pane = await open_control_points(app, pilot, settle)
        await pilot.press("down", "down", "down", "i")
        await pilot.pause()
        app.screen.query_one("#field-0").value = "FAR"
        await pilot.press("enter")
        await settle(pilot)
        green = pane.component_style("control-points--ok")
        red = pane.component_style("control-points--bad")
        shown = rows(pane)
        assert [style for _, _, style in shown] == [green] * 4 + [red]
        assert shown[0][1] == "✓ reachable"
        assert shown[4][1] == "✗ out of reach: 298.5 mm too far"
        assert green.color != red.color
        await pilot.press("v")
        await pilot.pause()
        latest = app._notifications
        assert any(
            "1 of 5 control points cannot be reached with approach FRONT, elbow up" in n.message
            and "FAR: out of reach" in n.message
            for n in latest
        )
        summary = str(pane.query_one("#control-points-summary").render())
        assert "FAR: out of reach: 298.5 mm too far with approach FRONT, elbow up" in summary


async def test_the_approach_changes_the_validation(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        pane = await open_control_points(app, pilot, settle)
        await pilot.press("a", "a", "a")  # FRONT -> UP -> BACK -> FIXED
        await settle(pilot)
        assert app.session.approach is Approach.FIXED
        assert pane.draft.approach is Approach.FIXED
        assert not app.session.dirty  # the approach is the pane's, not the file's
        await pilot.press("a")
        await settle(pilot)
        assert pane.current_draft().approach is Approach.FREE


async def test_gs_writes_the_statement_into_the_editor_at_the_cursor(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await open_control_points(app, pilot, settle)
        await pilot.press("a", "g")
        await settle(pilot)
        editor = app.query_one("#editor")
        assert editor.has_focus
        assert editor.text.startswith("GS UP P1 P2 P3 P4;\n# in from the front")
        assert app.session.program_text == editor.text
        assert [d.line for d in app.result.diagnostics if d.code == "implicit-move"] == [6]


async def test_gs_needs_four_control_points(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await open_control_points(app, pilot, settle)
        await pilot.press("x", "g")
        await settle(pilot)
        assert any("GS needs at least 4 control points, the list has 3" in n.message for n in app._notifications)
        assert app.query_one("#editor").text == app.session.workspace.program  # untouched


async def test_a_long_reason_is_shown_whole_under_the_list(workspace_file, settle):
    workspace_file.write_text(
        workspace_file.read_text().replace(
            "[points]\n", "[points]\nHIGH = { joints = [0.0, 127.2, -100.0, -88.8, 0.0] }\n"
        )
    )
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        pane = await open_control_points(app, pilot, settle)
        await pilot.press("i")
        await pilot.pause()
        app.screen.query_one("#field-0").value = "HIGH"
        await pilot.press("enter")
        await settle(pilot)
        await pilot.pause()
        summary = pane.query_one("#control-points-summary")
        text = str(summary.render())
        assert text.startswith("HIGH: ") and text.endswith("with approach FRONT, elbow up")
        assert summary.size.height >= len(summary.render_lines(summary.region.reset_offset)) > 2


def test_the_draft_marks_a_control_point_in_collision_red_with_the_reason():
    from virbot_tui.core import ER4PC, TaughtPoint
    from virbot_tui.core.collision import Obstacle, World
    from virbot_tui.tui.planning import compute_draft

    points = {
        name: TaughtPoint(name, xyz=xyz, pitch=-90.0)
        for name, xyz in (("A", (300.0, -100.0, 150.0)), ("B", (350.0, 0.0, 80.0)), ("C", (300.0, 100.0, -30.0)))
    }
    world = World([Obstacle("jig", (330.0, -20.0, 0.0), (370.0, 20.0, 100.0))])
    draft = compute_draft(list(points), points, Approach.UP, "up", 10, 0.5, ER4PC(), "centripetal", world)
    assert draft.reachable.tolist() == [True, False, False]
    assert draft.reasons[1:] == ("the gripper hits box 'jig' by 20.0 mm", "the gripper hits the table by 30.0 mm")

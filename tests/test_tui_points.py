"""The Points pane: jogging, going to a Cartesian pose, recording, editing, renaming, deleting, sending."""

from __future__ import annotations

import numpy as np
import pytest

from virbot_tui.core import ER4PC
from virbot_tui.tui.app import VirbotApp
from virbot_tui.tui.points_pane import PointsPane, first_free_name, lines_using
from virbot_tui.tui.screens import ConfirmScreen, FormScreen

ROBOT = ER4PC()


def messages(app) -> list[str]:
    return [notification.message for notification in app._notifications]


async def test_jog_steps_the_chosen_joint_and_changes_the_step_size(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        home = app.session.posture.copy()
        await pilot.press("2", "plus", "plus", "right_square_bracket", "plus", "minus", "3", "minus")
        await pilot.pause()
        expected = home + [0, 2.0, -5.0, 0, 0]
        assert np.allclose(app.session.posture, expected)
        readout = str(app.query_one("#readout").render())
        assert f"J2 {expected[1]:.2f}°" in readout
        assert "jog J3 elbow ±5°" in readout
        pose = ROBOT.fk(expected)
        assert f"x {pose[0]:.2f}" in readout


async def test_jog_stops_at_a_joint_limit_and_says_so(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        await pilot.press("2", *["right_square_bracket"] * 3)  # 10° steps
        await pilot.press(*["plus"] * 3)
        await pilot.pause()
        assert app.session.posture[1] == 130.0  # clamped at the shoulder's limit
        await pilot.press("plus")
        await pilot.pause()
        assert app.session.posture[1] == 130.0
        assert any("at its limit +130°" in message for message in messages(app))


async def test_record_adds_the_posture_as_the_first_free_point_in_joints(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        await pilot.press("1", "plus", "r")
        await settle(pilot)
        point = app.session.workspace.points["P7"]
        assert point.joints == tuple(round(float(v), 3) for v in app.session.posture)
        pane = app.query_one(PointsPane)
        assert pane.table.row_count == 8 and pane.table.cursor_row == 7
        assert app.sub_title.endswith("●")
        assert "P7 = { joints = [1.0," in app.session.workspace.dumps()


def test_first_free_name_fills_gaps():
    assert first_free_name({"P1": None, "P3": None}) == "P2"
    assert first_free_name({}) == "P1"


async def test_go_to_a_cartesian_pose_solves_ik_and_refuses_unreachable_or_colliding_ones(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        await pilot.press("g")
        await pilot.pause()
        form = app.screen
        assert isinstance(form, FormScreen)
        for index, value in enumerate(["900", "0", "300", "0", "0"]):
            form.query_one(f"#field-{index}").value = value
        await pilot.press("enter")
        await pilot.pause()
        assert app.screen is form
        assert "out of reach" in str(form.query_one("#form-error").render())
        for index, value in enumerate(["300", "0", "-50", "-90", "0"]):  # reachable, but below the table top
            form.query_one(f"#field-{index}").value = value
        await pilot.press("enter")
        await pilot.pause()
        assert app.screen is form
        assert "the gripper hits the table by 50.0 mm" in str(form.query_one("#form-error").render())
        for index, value in enumerate(["350", "0", "300", "0", "0"]):
            form.query_one(f"#field-{index}").value = value
        await pilot.press("enter")
        await pilot.pause()
        assert not isinstance(app.screen, FormScreen)
        assert np.allclose(ROBOT.fk(app.session.posture), [350, 0, 300, 0, 0], atol=1e-6)


async def test_enter_on_a_point_moves_the_arm_there(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        await pilot.press("down", "enter")  # P2
        await pilot.pause()
        assert np.allclose(ROBOT.fk(app.session.posture)[:3], [420, -40, 360])


async def test_edit_a_point_and_refuse_a_bad_value(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        await pilot.press(*["down"] * 5, "e")  # P6, taught in joints
        await pilot.pause()
        form = app.screen
        assert isinstance(form, FormScreen)
        form.query_one("#field-1").value = "140"
        await pilot.press("enter")
        await pilot.pause()
        assert "beyond its limits" in str(form.query_one("#form-error").render())
        form.query_one("#field-1").value = "abc"
        await pilot.press("enter")
        await pilot.pause()
        assert "J2 must be a number" in str(form.query_one("#form-error").render())
        form.query_one("#field-1").value = "70"
        await pilot.press("enter")
        await settle(pilot)
        assert app.session.workspace.points["P6"].joints == (0.0, 70.0, -30.0, -30.0, 0.0)


async def test_rename_renames_in_the_program_and_the_control_points(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        await pilot.press("n")
        await pilot.pause()
        app.screen.query_one("#field-0").value = "GS"
        await pilot.press("enter")
        await pilot.pause()
        assert isinstance(app.screen, FormScreen)  # a command's name is refused, the dialog stays
        app.screen.query_one("#field-0").value = "pick"
        await pilot.press("enter")
        await settle(pilot)
        workspace = app.session.workspace
        assert "pick" in workspace.points and "P1" not in workspace.points
        assert workspace.control_points[0] == "pick"
        assert "GP FRONT pick;" in app.query_one("#editor").text


async def test_delete_asks_first_when_the_point_is_in_use(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        await pilot.press("delete")
        await pilot.pause()
        assert isinstance(app.screen, ConfirmScreen)
        assert "line 8, 9" in app.screen.message or "lines 8, 9" in app.screen.message
        await pilot.press("escape")
        await pilot.pause()
        assert "P1" in app.session.workspace.points
        await pilot.press("delete")
        await pilot.pause()
        await pilot.click("#choice-0")
        await settle(pilot)
        assert "P1" not in app.session.workspace.points
        assert app.session.workspace.control_points == ["P2", "P3", "P4"]
        assert any(d.code == "unknown-point" for d in app.result.diagnostics)


async def test_delete_an_unused_point_at_once(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        await pilot.press(*["down"] * 6, "delete")  # FAR
        await settle(pilot)
        assert not isinstance(app.screen, ConfirmScreen)
        assert "FAR" not in app.session.workspace.points


async def test_send_marked_points_to_the_control_points(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        await pilot.press(*["down"] * 4, "space", "down", "space", "c")
        await settle(pilot)
        assert app.session.workspace.control_points == ["P1", "P2", "P3", "P4", "P5", "P6"]
        assert app.query_one(PointsPane).marked == set()
        await pilot.press("c")  # nothing marked: the highlighted point
        await settle(pilot)
        assert app.session.workspace.control_points[-1] == "P6"


def test_lines_using_ignores_comments():
    assert lines_using("GS FRONT P1 P2 P3 P4; # P9\nGP P9;\n", "P9", 10) == [11]


@pytest.mark.parametrize("size", [(120, 40), (80, 24)])
async def test_the_unreachable_point_says_why(workspace_file, settle, size):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=size) as pilot:
        await settle(pilot)
        await pilot.press(*["down"] * 6)
        await pilot.pause()
        assert "FAR: out of reach: 298.5 mm too far" in str(app.query_one("#readout").render())


async def test_reachability_is_on_screen_at_80_columns(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(80, 24)) as pilot:
        await settle(pilot)
        table = app.query_one(PointsPane).table
        lines = [strip.text for strip in table.render_lines(table.region.reset_offset)]
        assert lines[0].startswith("name ok")
        far = next(line for line in lines if line.startswith(" FAR"))
        assert far.split()[:2] == ["FAR", "✗"]  # next to the name, not off the right edge
        assert sum(line.split()[1:2] == ["✓"] for line in lines) == 6
        assert table.max_scroll_x == 0  # every column fits


async def test_values_that_round_to_zero_never_show_as_minus_zero(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        app.session.posture = np.array([-0.001, 90.0, -0.002, 0.0, -0.0004])
        pane = app.query_one(PointsPane)
        pane.show_readout()
        await pilot.pause()
        readout = str(app.query_one("#readout").render())
        assert "J1 0.00°" in readout and "J3 0.00°" in readout and "roll 0.00°" in readout
        assert "-0.00" not in readout

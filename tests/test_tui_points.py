"""The Points pane: jogging, going to a Cartesian pose, recording, editing, renaming, deleting, sending."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROBOT
from textual import events
from tui_helpers import messages, screen_lines, shown

from virbot_tui.core import TaughtPoint
from virbot_tui.tui.dialogs.screens import ConfirmScreen, FormScreen
from virbot_tui.tui.panes.points_pane import PointsPane
from virbot_tui.tui.state.edits import first_free_name
from virbot_tui.tui.state.point_facts import lines_using

pytestmark = pytest.mark.tui


async def test_jog_steps_the_chosen_joint_and_changes_the_step_size(app_pilot):
    app = app_pilot.app
    home = np.array(app.posture)
    await app_pilot.press("2", "plus", "plus", "right_square_bracket", "plus", "minus", "3", "minus")
    await app_pilot.pause()
    expected = home + [0, 2.0, -5.0, 0, 0]
    assert np.allclose(app.session.posture, expected)
    readout = shown(app, "#readout")
    assert f"J2 {expected[1]:.2f}°" in readout
    assert "jog J3 elbow ±5°" in readout
    pose = ROBOT.fk(expected)
    assert f"x {pose[0]:.2f}" in readout


async def test_every_jog_press_counts_however_fast_they_come(app_pilot):
    app = app_pilot.app
    start = app.session.posture[0]
    for _ in range(10):  # one burst, as a held key's repeat arrives in a single read
        app._driver.send_message(events.Key("plus", "+"))
    await app_pilot.pause()
    await app_pilot.press(*["plus"] * 10)
    assert app.session.posture[0] == pytest.approx(start + 20.0)
    assert "J1 20.00°" in shown(app, "#readout")


async def test_jog_stops_at_a_joint_limit_and_says_so(app_pilot):
    app = app_pilot.app
    await app_pilot.press("2", *["right_square_bracket"] * 3)  # 10° steps
    await app_pilot.press(*["plus"] * 3)
    assert app.session.posture[1] == 130.0  # clamped at the shoulder's limit
    await app_pilot.press("plus")
    assert app.session.posture[1] == 130.0
    assert any("at its limit +130°" in message for message in messages(app))


async def test_record_adds_the_posture_as_the_first_free_point_in_joints(app_pilot):
    app = app_pilot.app
    await app_pilot.press("1", "plus", "r", "r")
    point = app.session.workspace.points["P7"]
    assert point.joints == tuple(round(float(v), 3) for v in app.session.posture)
    assert "P8" in app.session.workspace.points  # two quick presses, two points
    pane = app.query_one(PointsPane)
    assert pane.table.row_count == 9 and pane.table.cursor_row == 8
    assert app.sub_title.endswith("●")
    assert "P7 = { joints = [1.0," in app.session.workspace.dumps()
    assert messages(app)[-2:] == ["recorded P7 as joints", "recorded P8 as joints"]
    assert len(app.screen.query("Toast")) <= 1  # the newest toast, in place of P7's


def test_first_free_name_fills_gaps():
    assert first_free_name({"P1": None, "P3": None}) == "P2"
    assert first_free_name({}) == "P1"


async def test_go_to_a_cartesian_pose_solves_ik_and_refuses_unreachable_or_colliding_ones(app_pilot):
    app = app_pilot.app
    await app_pilot.press("g")
    form = app.screen
    assert isinstance(form, FormScreen)

    async def go_to(*values: str) -> None:
        for index, value in enumerate(values):
            form.query_one(f"#field-{index}").value = value
        await app_pilot.press("enter")

    await go_to("900", "0", "300", "0", "0")
    assert app.screen is form
    assert "out of reach" in str(form.query_one("#form-error").render())
    await go_to("300", "0", "-50", "-90", "0")  # reachable, but below the table top
    assert app.screen is form
    assert "the gripper hits the table by 50.0 mm" in str(form.query_one("#form-error").render())
    await go_to("350", "0", "300", "0", "0")
    assert not isinstance(app.screen, FormScreen)
    assert np.allclose(ROBOT.fk(app.session.posture), [350, 0, 300, 0, 0], atol=1e-6)


async def test_enter_on_a_point_moves_the_arm_there(app_pilot):
    await app_pilot.press("down", "enter")  # P2
    assert np.allclose(ROBOT.fk(app_pilot.app.session.posture)[:3], [420, -40, 360])


async def test_home_and_end_go_to_the_first_and_the_last_point(app_pilot):
    table = app_pilot.app.query_one(PointsPane).table
    await app_pilot.press("end")
    assert table.cursor_row == 6 and table.scroll_x == 0
    await app_pilot.press("home")
    assert table.cursor_row == 0


async def test_edit_a_point_and_refuse_a_bad_value(app_pilot):
    app = app_pilot.app
    await app_pilot.press(*["down"] * 5, "e")  # P6, taught in joints
    form = app.screen
    assert isinstance(form, FormScreen)
    form.query_one("#field-1").value = "140"
    await app_pilot.press("enter")
    assert "beyond its limits" in str(form.query_one("#form-error").render())
    form.query_one("#field-1").value = "abc"
    await app_pilot.press("enter")
    assert "J2 must be a number" in str(form.query_one("#form-error").render())
    form.query_one("#field-1").value = "70"
    await app_pilot.press("enter")
    assert not isinstance(app.screen, FormScreen)
    assert app.session.workspace.points["P6"].joints == (0.0, 70.0, -30.0, -30.0, 0.0)


async def test_rename_renames_in_the_program_and_the_control_points(app_pilot):
    app = app_pilot.app
    await app_pilot.press("n")
    app.screen.query_one("#field-0").value = "GS"
    await app_pilot.press("enter")
    assert isinstance(app.screen, FormScreen)  # a command's name is refused, the dialog stays
    assert "is the command GS" in str(app.screen.query_one("#form-error").render())
    app.screen.query_one("#field-0").value = "pick"
    await app_pilot.press("enter")
    workspace = app.session.workspace
    assert "pick" in workspace.points and "P1" not in workspace.points
    assert workspace.control_points[0] == "pick"
    assert "GP FRONT pick;" in app.query_one("#editor").text


async def test_rename_refuses_an_approach_word_in_the_dialog_and_keeps_the_point(app_pilot):
    app = app_pilot.app
    await app_pilot.press("n")
    app.screen.query_one("#field-0").value = "Up"
    await app_pilot.press("enter")
    assert isinstance(app.screen, FormScreen)  # refused: 'GP UP;' could only ever mean the approach
    error = str(app.screen.query_one("#form-error").render())
    assert "point name 'Up' is the approach UP, so a program could never name it" in error
    await app_pilot.press("escape")
    assert "P1" in app.session.workspace.points and "Up" not in app.session.workspace.points
    assert "GP FRONT P1;" in app.query_one("#editor").text


async def test_a_long_name_is_shown_whole_with_whole_numbers_every_column_on_screen_and_no_scrollbar(app_pilot):
    app = app_pilot.app
    table = app.query_one(PointsPane).table
    assert screen_lines(table)[1].split()[-1] == "0.0"  # short names: numbers to a tenth
    await app_pilot.press("end", "n")
    app.screen.query_one("#field-0").value = "far_away_point"
    await app_pilot.press("enter")
    lines = screen_lines(table)
    assert lines[0].split() == ["name", "ok", "J1", "J2", "J3", "J4", "J5", "X", "Y", "Z", "pitch", "roll"]
    last = next(line for line in lines if "far_away_point" in line)  # whole: names tell the points apart
    assert last.split()[-5:] == ["900", "0", "300", "0", "0"]  # x y z pitch roll, on screen
    assert table.cursor_row == 6 and table.max_scroll_x == 0 and not table.show_horizontal_scrollbar
    assert "· far_away_point: out of reach: 298.5 mm too far" in shown(app, "#readout")  # why, by its name


async def test_delete_asks_first_with_cancel_chosen_and_says_where_the_point_is_used(app_pilot):
    app = app_pilot.app
    await app_pilot.press("d")
    assert isinstance(app.screen, ConfirmScreen)
    assert "lines 8, 9" in app.screen.message and "Control Points list" in app.screen.message
    assert "It leaves the Control Points list; the program keeps its name" in app.screen.message
    await app_pilot.press("enter")  # enter gives the safe answer
    assert "P1" in app.session.workspace.points and not isinstance(app.screen, ConfirmScreen)
    await app_pilot.press("d", "left", "enter")  # ← goes to Delete
    assert "P1" not in app.session.workspace.points
    assert app.session.workspace.control_points == ["P2", "P3", "P4"]
    await app_pilot.pause(0.3)
    assert any(d.code == "unknown-point" for d in app.plan.diagnostics)


async def test_delete_asks_for_an_unused_point_too(app_pilot):
    app = app_pilot.app
    await app_pilot.press("end", "d")  # FAR
    assert isinstance(app.screen, ConfirmScreen)
    assert app.screen.message.startswith("FAR is not used by the program or the Control Points list.")
    await app_pilot.press("right", "enter")  # → is Cancel still
    assert "FAR" in app.session.workspace.points
    await app_pilot.press("d", "left", "enter")
    assert "FAR" not in app.session.workspace.points
    assert "deleted FAR" in messages(app)


async def test_send_marked_points_to_the_control_points(app_pilot):
    app = app_pilot.app
    await app_pilot.press(*["down"] * 4, "space", "down", "space", "c")
    assert app.session.workspace.control_points == ["P1", "P2", "P3", "P4", "P5", "P6"]
    assert app.query_one(PointsPane).marked == set()
    await app_pilot.press("c")  # nothing marked: the highlighted point
    assert app.session.workspace.control_points[-1] == "P6"
    assert "added P6 to the control points" in messages(app)


def test_lines_using_ignores_comments():
    assert lines_using("GS FRONT P1 P2 P3 P4; # P9\nGP P9;\n", "P9", 10) == [11]


@pytest.mark.parametrize("size", [(120, 40), (80, 24)])
async def test_the_unreachable_point_says_why(app_pilot, size):
    await app_pilot.press("end")
    assert "FAR: out of reach: 298.5 mm too far" in shown(app_pilot.app, "#readout")


@pytest.mark.app(size=(80, 24))
async def test_reachability_is_on_screen_at_80_columns(app_pilot):
    table = app_pilot.app.query_one(PointsPane).table
    lines = screen_lines(table)
    assert lines[0].startswith("name ok")
    far = next(line for line in lines if line.startswith(" FAR"))
    assert far.split()[:2] == ["FAR", "✗"]  # next to the name, not off the right edge
    assert sum(line.split()[1:2] == ["✓"] for line in lines) == 6
    assert table.max_scroll_x == 0  # every column fits


async def test_values_that_round_to_zero_never_show_as_minus_zero(app_pilot):
    app = app_pilot.app
    app.move_arm(np.array([-0.001, 90.0, -0.002, 0.0, -0.0004]))
    await app_pilot.pause()
    readout = shown(app, "#readout")
    assert "J1 0.00°" in readout and "J3 0.00°" in readout and "roll 0.00°" in readout
    assert "-0.00" not in readout


async def test_undo_and_redo_a_delete_outside_the_editor_name_the_step(app_pilot):
    app = app_pilot.app
    await app_pilot.press(*["down"] * 5, "d", "left", "enter")  # P6
    assert "P6" not in app.session.workspace.points
    await app_pilot.press("ctrl+z")
    assert "P6" in app.session.workspace.points
    assert "undid: delete P6" in messages(app)
    table = app.query_one(PointsPane).table
    assert table.row_count == 7 and table.cursor_row == 5  # back in its row, highlighted
    await app_pilot.press("ctrl+y")
    assert "P6" not in app.session.workspace.points and "redid: delete P6" in messages(app)
    await app_pilot.press("ctrl+y")
    assert "nothing to redo" in messages(app)


async def test_ctrl_z_in_the_editor_undoes_the_typing_not_the_workspace(app_pilot):
    app = app_pilot.app
    await app_pilot.press("r", "f4", "x")
    editor = app.query_one("#editor")
    assert editor.text.startswith("x")
    await app_pilot.press("ctrl+z")
    assert not editor.text.startswith("x")
    assert "P7" in app.session.workspace.points


async def test_duplicate_copies_the_point_under_the_next_free_name(app_pilot):
    app = app_pilot.app
    await app_pilot.press("down", "D")
    assert app.session.workspace.points["P7"] == TaughtPoint("P7", xyz=(420.0, -40.0, 360.0), pitch=0.0, roll=0.0)
    assert app.query_one(PointsPane).table.cursor_row == 7
    assert "P7 is a copy of P2" in messages(app)


async def test_cartesian_jog_moves_the_gripper_along_an_axis_and_refuses_what_the_arm_cannot_do(app_pilot):
    app = app_pilot.app
    start = ROBOT.fk(app.session.posture)
    await app_pilot.press("j", "1", "plus", "plus", "3", *["right_square_bracket"] * 2, "minus")
    assert "jog z ±10mm (j: joints)" in shown(app, "#readout")
    assert np.allclose(ROBOT.fk(app.session.posture), start + [2, 0, -10, 0, 0], atol=1e-6)
    await app_pilot.press("1", *["plus"] * 30)  # x +10 mm each: out of reach on the way
    refused = [message for message in messages(app) if message.startswith("x +10 mm: out of reach")]
    assert len(refused) == 1  # said once, for all the presses it refuses alike
    reached = ROBOT.fk(app.session.posture)
    assert reached[0] < start[0] + 300 and np.allclose(reached[1:], (start + [0, 0, -10, 0, 0])[1:], atol=1e-6)
    await app_pilot.press("j")
    assert "jog J1 base ±10° (j: x y z)" in shown(app, "#readout")


async def test_every_cartesian_jog_press_counts_however_fast_they_come(app_pilot):
    app = app_pilot.app
    start = ROBOT.fk(app.session.posture)
    await app_pilot.press("j", "2")
    for _ in range(10):
        app._driver.send_message(events.Key("plus", "+"))
    await app_pilot.pause()
    assert np.allclose(ROBOT.fk(app.session.posture), start + [0, 10, 0, 0, 0], atol=1e-6)


async def test_record_as_a_cartesian_pose_is_a_choice_the_app_remembers(app_pilot):
    app = app_pilot.app
    await app_pilot.press("R", "r", "f3", "f2", "r")
    pose = tuple(round(float(v), 3) for v in ROBOT.fk(app.session.posture))
    for name in ("P7", "P8"):
        point = app.session.workspace.points[name]
        assert point.joints is None and (*point.xyz, point.pitch, point.roll) == pose
    assert str(app.query_one(PointsPane).border_subtitle).endswith("r records x y z (R switches)")
    await app_pilot.press("R", "r")
    assert app.session.workspace.points["P9"].joints is not None


async def test_the_edit_form_switches_a_point_between_joints_and_cartesian(app_pilot):
    app = app_pilot.app
    await app_pilot.press(*["down"] * 5, "e")  # P6, taught in joints
    form = app.screen
    await app_pilot.click("#form-switch")
    pose = ROBOT.fk(np.array([0.0, 60.0, -30.0, -30.0, 0.0]))
    assert str(form.query_one("#label-0").render()) == "x mm"
    assert float(form.query_one("#field-0").value) == pytest.approx(pose[0], abs=1e-3)
    form.query_one("#field-2").value = "2000"
    await app_pilot.click("#form-switch")  # back to joints: z 2000 mm cannot be solved
    assert "P6 cannot be taught as joints with elbow up: out of reach" in str(form.query_one("#form-error").render())
    assert str(form.query_one("#label-0").render()) == "x mm"
    form.query_one("#field-2").value = "300"
    await app_pilot.press("enter")
    point = app.session.workspace.points["P6"]
    assert point.joints is None and point.xyz[2] == 300.0


@pytest.mark.app(points=["over_the_feeder_tray = { xyz = [300.0, -280.0, 250.0], pitch = -90.0, roll = 0.0 }"])
async def test_the_readout_says_where_enter_goes_whole_for_a_long_name(app_pilot):
    readout = app_pilot.app.query_one("#readout")
    last = screen_lines(readout)[-1].rstrip()
    assert last.endswith("over_the_feeder_tray: enter goes there")

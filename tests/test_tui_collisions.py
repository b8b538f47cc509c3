"""A pose in collision with the table or a box is shown and refused alike wherever the app shows a pose: the
Points list's ✓ column, its readout, Enter, the jogs and go to, as the Control Points list checks it."""

from __future__ import annotations

import numpy as np
import pytest
from tui_helpers import messages, screen_lines, shown

from virbot_tui.core import ER4PC
from virbot_tui.tui.panes.points_pane import PointsPane

pytestmark = pytest.mark.tui
ROBOT = ER4PC()
BELOW_TABLE = "LOW = { xyz = [300.0, 0.0, -20.0], pitch = -90.0, roll = 0.0 }"
SUNK_JOINTS = "SUNK = { joints = [0.0, -30.0, -30.0, -30.0, 0.0] }"


def row_of(app, name: str) -> int:
    return list(app.session.workspace.points).index(name)


@pytest.mark.app(points=[BELOW_TABLE])
async def test_a_point_below_the_table_is_marked_and_says_why(app_pilot):
    app = app_pilot.app
    table = app.query_one(PointsPane).table
    low = next(line for line in screen_lines(table) if line.startswith(" LOW"))
    assert low.split()[:2] == ["LOW", "✗"]
    assert table.cursor_row == row_of(app, "LOW")
    readout = shown(app, "#readout")
    assert "LOW: the gripper hits the table by 20.0 mm" in readout
    assert "enter goes there" not in readout


@pytest.mark.app(points=[BELOW_TABLE])
async def test_enter_on_a_point_in_collision_leaves_the_arm_where_it_is(app_pilot):
    app = app_pilot.app
    home = app.session.posture.copy()
    await app_pilot.press("enter")
    assert np.array_equal(app.session.posture, home)
    assert any(m.startswith("LOW: the gripper hits the table") for m in messages(app))


@pytest.mark.app(points=[SUNK_JOINTS])
async def test_a_joint_point_whose_arm_hits_the_table_is_refused_too(app_pilot):
    app = app_pilot.app
    assert not app.query_one(PointsPane).infos[0].ok
    home = app.session.posture.copy()
    await app_pilot.press("enter")
    assert np.array_equal(app.session.posture, home)
    assert "SUNK: the " in shown(app, "#readout")


async def test_a_joint_jog_into_the_table_is_refused_and_one_out_of_it_allowed(app_pilot):
    app = app_pilot.app
    app.move_arm(np.array([0.0, 20.0, -60.0, -60.0, 0.0]))  # the gripper just above the table
    await app_pilot.pause()
    assert ROBOT.fk(app.session.posture)[2] > 0
    await app_pilot.press("2", *["right_square_bracket"] * 3, *["minus"] * 6)  # shoulder down, 10° a press
    refused = [m for m in messages(app) if m.startswith("J2 -10°:") and "hits the table" in m]
    assert len(refused) == 1
    assert app.session.posture[1] > -40.0  # stopped above it
    # an arm that is already in the table (a point taught there) can be jogged out, not deeper
    app.move_arm(np.array([0.0, -30.0, -30.0, -30.0, 0.0]))
    await app_pilot.pause()
    await app_pilot.press("minus")
    assert app.session.posture[1] == -30.0
    await app_pilot.press("plus")
    assert app.session.posture[1] == -20.0


async def test_a_cartesian_jog_down_into_the_table_is_refused(app_pilot):
    app = app_pilot.app
    app.move_arm(ROBOT.ik(np.array([[300.0, 0.0, 15.0, -90.0, 0.0]])).joints[0])
    await app_pilot.pause()
    await app_pilot.press("j", "3", *["right_square_bracket"] * 2, "minus", "minus")  # z -10 mm twice
    assert ROBOT.fk(app.session.posture)[2] == pytest.approx(5.0, abs=1e-6)
    assert any(m.startswith("z -10 mm: the gripper hits the table") for m in messages(app))

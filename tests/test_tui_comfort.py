"""What a student noticed in an hour with the app at 120×40 and 80×24: toasts, forms, names of keys, the
numbers shown after a conversion, the preview while jogging, long comments."""

from __future__ import annotations

from pathlib import Path

import pytest
from tui_helpers import burst, messages, screen_lines

from virbot_tui.tui.commands import help_groups
from virbot_tui.tui.panes.points_pane import PointsPane

pytestmark = pytest.mark.tui


async def test_toasts_do_not_pile_up_over_the_panes(app_pilot):
    app = app_pilot.app
    await app_pilot.press(*["r"] * 8, *["ctrl+z"] * 8)
    await app_pilot.pause()
    assert messages(app) == ["undid: record P7"]  # the newest only, in place of the others
    assert len(app.screen.query("Toast")) <= 1


async def test_capital_r_is_named_for_switching_what_r_records_not_for_recording(app_pilot):
    app = app_pilot.app
    rows = {keys: (what, more) for group in help_groups(app) for keys, what, more in group.rows}
    what, more = rows["R"]
    assert what == "Switch r: joints/XYZ" and more.startswith("switch what r records")
    assert str(app.query_one(PointsPane).border_subtitle).endswith("r records joints (R switches)")
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    assert "switch what `r` records" in readme


async def test_a_form_field_reached_with_down_is_selected_so_typing_replaces_it(app_pilot):
    app = app_pilot.app
    await app_pilot.press(*["down"] * 5, "e")  # P6, taught in joints
    await burst(app_pilot, "down", "7", "0", "down", "down", "-", "2", "5")  # as fast as a terminal sends them
    assert app.screen.values[1:4] == ["70", "-30", "-25"]
    await burst(app_pilot, "up", "up", "up", "up", "right", "down", "3")  # to Cartesian, then x at once
    assert app.screen.switch.value == "cartesian" and app.screen.values[0] == "3"


async def test_a_cartesian_value_converted_to_joints_and_back_shows_no_float_noise(app_pilot):
    app = app_pilot.app
    await app_pilot.press("e")  # P1: x 380, y -120, z 300, pitch 0, roll 0
    await app_pilot.press("up", "right")  # taught as joints
    await app_pilot.pause()
    assert app.screen.values != ["380", "-120", "300", "0", "0"]
    await app_pilot.press("left")  # and back
    await app_pilot.pause()
    assert app.screen.values == ["380", "-120", "300", "0", "0"]


async def test_the_taught_points_can_be_shown_in_the_preview(app_pilot):
    app = app_pilot.app
    view = app.query_one("#path-view")
    assert not any("FAR" in line for line in screen_lines(view))  # in neither the program nor the list
    await app_pilot.press("f5", "p")
    await app_pilot.pause()
    drawn = "\n".join(screen_lines(view))
    assert "○FAR" in drawn or "FAR○" in drawn
    assert "○ taught" in str(app.query_one("#legend").render())
    await app_pilot.press("f2", "r", "f5")  # a point recorded is shown at once
    await app_pilot.pause()
    assert "P7" in "\n".join(screen_lines(view))
    await app_pilot.press("p")
    await app_pilot.pause()
    assert not any("FAR" in line for line in screen_lines(view))

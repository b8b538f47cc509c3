"""What a student noticed in an hour with the app at 120×40 and 80×24: toasts, forms, names of keys, the
numbers shown after a conversion, the preview while jogging, long comments."""

from __future__ import annotations

from pathlib import Path

import pytest
from tui_helpers import burst, messages, screen_lines

from virbot_tui.tui.commands import help_groups
from virbot_tui.tui.panes.editor_pane import EditorPane
from virbot_tui.tui.panes.points_pane import PointsPane

pytestmark = pytest.mark.tui


async def test_toasts_do_not_pile_up_over_the_panes(app_pilot):
    app = app_pilot.app
    await app_pilot.press(*["r"] * 8, *["ctrl+z"] * 8)
    await app_pilot.pause()
    assert messages(app)[-1] == "undid: record P7"  # the newest only, in place of the others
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


async def test_p_says_how_many_taught_points_it_adds_to_the_preview(app_pilot):
    app = app_pilot.app
    await app_pilot.press("f5", "p")
    assert messages(app)[-1] == "every taught point shown (○): 1 beside the program's and the list's"
    await app_pilot.press("p")
    assert messages(app)[-1] == "only the program's and the Control Points list's points shown"


@pytest.mark.app(program="GP P5;\nGP P6;\nGP FAR;\n")
async def test_p_says_so_when_every_taught_point_is_drawn_already(app_pilot):
    # as in the bundled demo, whose points are all in its program: p would seem to do nothing
    await app_pilot.press("f5", "p")
    assert messages(app_pilot.app)[-1] == "every taught point shown (○): all of them are drawn already"


LONG_COMMENT = (
    "# from the feeder to the fixture: the gripper comes in low from the front, rises over the clamp and "
    "sets the part down where the jig's pins are"
)


@pytest.mark.app(size=(80, 24), program=f"{LONG_COMMENT}\nGP P6;\nGP FRONT P1;\n")
async def test_a_long_comment_wraps_and_is_read_whole_at_80x24(app_pilot):
    app = app_pilot.app
    await app_pilot.press("f4")
    await app_pilot.pause()
    editor = app.query_one(EditorPane).editor
    shown = " ".join(line[editor.gutter_width :].strip() for line in screen_lines(editor))
    assert LONG_COMMENT in shown and "GP P6;" in shown
    numbers = [line[: editor.gutter_width].strip() for line in screen_lines(editor)]
    assert numbers[:4] == ["6", "", "", "7"]  # the comment's line number once, on its first part


@pytest.mark.app(size=(80, 24))
async def test_at_80x24_ctrl_t_shows_the_preview_beside_the_pane_while_jogging(app_pilot):
    app = app_pilot.app
    preview, points = app.query_one("#preview"), app.query_one(PointsPane)
    assert preview.region.width == 0 and points.region.width == 80  # one pane at a time
    await app_pilot.press("ctrl+t", "1", "plus")  # jog the base
    await app_pilot.pause()
    assert points.region.width > 40 and preview.region.width == 38 and points.has_focus_within
    before = screen_lines(app.query_one("#path-view"))
    await app_pilot.press(*["plus"] * 30)
    await app_pilot.pause()
    assert screen_lines(app.query_one("#path-view")) != before  # the arm moves in it as it jogs
    await app_pilot.press("f4")  # and beside the editor
    await app_pilot.pause()
    assert app.query_one(EditorPane).region.width == 42 and preview.region.width == 38
    await app_pilot.press("ctrl+t")
    await app_pilot.pause()
    assert preview.region.width == 0 and app.query_one(EditorPane).region.width == 80

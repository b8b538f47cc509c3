"""Obstacles as a student builds the cell in the app: boxes added, edited and deleted from the Preview pane
(o), each undone with ctrl+z, drawn in the preview, checked by planning, and saved as [[obstacles]] tables."""

from __future__ import annotations

import pytest
from tui_helpers import messages, running, screen_lines, settle

from virbot_tui.core.collision import Obstacle
from virbot_tui.core.workspace import load_workspace
from virbot_tui.tui.app import VirbotApp
from virbot_tui.tui.dialogs.obstacles_dialog import ObstaclesScreen, typed_box
from virbot_tui.tui.dialogs.screens import FormScreen
from virbot_tui.tui.panes.points_pane import PointsPane

pytestmark = pytest.mark.tui


def drawn(app) -> str:
    return "\n".join(screen_lines(app.query_one("#path-view")))


async def fill(pilot, *values: str) -> None:
    form = pilot.app.screen
    assert isinstance(form, FormScreen)
    for index, value in enumerate(values):
        form.query_one(f"#field-{index}").value = value
    await pilot.press("enter")
    await settle(pilot)


async def test_a_box_added_in_the_app_is_drawn_planned_saved_and_undone(app_pilot, workspace_file):
    app, pilot = app_pilot.app, app_pilot
    before = drawn(app)
    await pilot.press("f5", "o")
    assert isinstance(app.screen, ObstaclesScreen)
    await pilot.press("i")
    # over P1, where the program goes: the plan now says the arm hits it
    await fill(pilot, "clamp", "360 -140 250", "400 -100 320")
    assert isinstance(app.screen, ObstaclesScreen)
    assert app.session.workspace.obstacles == (Obstacle("clamp", (360.0, -140.0, 250.0), (400.0, -100.0, 320.0)),)
    assert "clamp" in str(app.screen.query_one("#obstacle-list").get_option_at_index(0).prompt)
    assert app.sub_title.endswith("●")
    assert any("clamp" in d.message for d in app.plan.diagnostics)
    p1 = app.query_one(PointsPane).infos[0]  # in the box: ✗ in Points, with the reason
    assert not p1.ok and "clamp" in p1.reason
    await pilot.press("escape")
    await pilot.pause()
    assert drawn(app) != before and "⠤ box" in str(app.query_one("#legend").render())
    await pilot.press("ctrl+s")
    await pilot.pause()
    saved, problems = load_workspace(workspace_file)
    assert saved.obstacles == app.session.workspace.obstacles and not [p for p in problems if p.is_error]
    await pilot.press("ctrl+z")
    await settle(pilot)
    assert app.session.workspace.obstacles == () and messages(app)[-1] == "undid: add the box clamp"
    assert not any("clamp" in d.message for d in app.plan.diagnostics) and drawn(app) == before


FEEDER = '\n[[obstacles]]   # the feeder\nname = "feeder"\nmin = [-300.0, 200.0, 0.0]\nmax = [-200.0, 300.0, 100.0]\n'


async def test_a_box_is_edited_and_deleted_and_each_step_undone(workspace_file):
    workspace_file.write_text(workspace_file.read_text() + FEEDER)
    app = VirbotApp(workspace_file)
    async with running(app) as pilot:
        await edit_and_delete_the_feeder(app, pilot)


async def edit_and_delete_the_feeder(app, pilot) -> None:
    await pilot.press("f5", "o", "enter")  # edit the highlighted box
    form = app.screen
    assert isinstance(form, FormScreen) and form.values == ["feeder", "-300 200 0", "-200 300 100"]
    await fill(pilot, "feeder", "-300 200 0", "-200 300 150")
    assert app.session.workspace.obstacles[0].high == (-200.0, 300.0, 150.0)
    assert "# the feeder" in app.session.workspace.dumps()
    await pilot.press("d")
    await settle(pilot)
    assert app.session.workspace.obstacles == () and "[[obstacles]]" not in app.session.workspace.dumps()
    assert "no boxes yet" in str(app.screen.query_one("#obstacle-list").get_option_at_index(0).prompt)
    await pilot.press("ctrl+z")  # in the dialog too
    await settle(pilot)
    assert app.session.workspace.obstacles[0].high == (-200.0, 300.0, 150.0)
    assert "# the feeder" in app.session.workspace.dumps()  # its comment comes back with it
    assert "feeder" in str(app.screen.query_one("#obstacle-list").get_option_at_index(0).prompt)
    await pilot.press("ctrl+z")
    await settle(pilot)
    assert app.session.workspace.obstacles[0].high == (-200.0, 300.0, 100.0)


async def test_a_bad_box_is_refused_in_place_and_nothing_changes(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    await pilot.press("f5", "o", "i")
    await fill(pilot, "clamp", "360 -140", "400 -100 320")
    assert "three numbers" in str(app.screen.query_one("#form-error").render())
    await fill(pilot, "clamp", "360 -140 400", "400 -100 320")
    assert str(app.screen.query_one("#form-error").render()).startswith("min z 400 is not below max z 320 mm")
    await fill(pilot, "  ", "360 -140 250", "400 -100 320")
    assert "name" in str(app.screen.query_one("#form-error").render())
    assert isinstance(app.screen, FormScreen) and app.session.workspace.obstacles == ()
    await fill(pilot, "a", "1 2 3", "4 5 6")
    await pilot.press("i")
    await fill(pilot, "a", "1 2 3", "4 5 6")
    assert "already exists" in str(app.screen.query_one("#form-error").render())


def test_a_typed_box_reads_three_numbers_a_corner():
    assert typed_box(["b", "1, 2, 3", "4 5 6"]) == Obstacle("b", (1.0, 2.0, 3.0), (4.0, 5.0, 6.0))
    assert "min-y must be a number" in typed_box(["b", "1 y 3", "4 5 6"])
    assert "finite" in typed_box(["b", "1 2 3", "4 5 inf"])


async def test_a_box_added_out_of_the_views_is_brought_into_sight(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    top = screen_lines(app.query_one("#path-view"))[:16]
    assert not any(line.lstrip().startswith("500") for line in top)
    await pilot.press("f5", "o", "i")
    await fill(pilot, "shelf", "-100 600 0", "100 650 300")  # beside the arm, beyond its path
    await pilot.press("escape")
    await pilot.pause()
    top = screen_lines(app.query_one("#path-view"))[:16]
    assert any(line.lstrip().startswith("500") for line in top)  # the top view's y now reaches the shelf

"""Keys sent in one burst (a paste, a held key, tmux's send-keys) act in the order they were typed."""

from __future__ import annotations

import pytest
from tui_helpers import burst, messages

from virbot_tui.tui.panes.points_pane import PointsPane

pytestmark = pytest.mark.tui


async def test_a_dialog_gets_the_keys_typed_right_behind_the_one_that_opened_it(app_pilot):
    app = app_pilot.app
    await burst(app_pilot, "down", "down", "d", "left", "enter")  # P3: ← goes to Delete, enter presses it
    assert "P3" not in app.session.workspace.points and "deleted P3" in messages(app)
    await burst(app_pilot, "n", "p", "i", "c", "k", "enter")  # the row now highlighted: P4
    assert "pick" in app.session.workspace.points and "P4" not in app.session.workspace.points


async def test_arrows_before_a_pane_key_move_the_cursor_of_the_pane_they_were_typed_in(app_pilot):
    app = app_pilot.app
    editor = app.query_one("#editor")
    await burst(app_pilot, "f4", "right", "right", "right", "f3", "g")
    assert editor.text.splitlines()[:2] == [
        "# in from the front along a smooth curve, then place from above",
        "GS FRONT P1 P2 P3 P4;",
    ]  # below the line the cursor was moved along


async def test_editing_keys_in_the_editor_keep_their_place_among_the_typed_characters(app_pilot):
    editor = app_pilot.app.query_one("#editor")
    await burst(app_pilot, "f4", "b", "a", "backspace", "c", "left", "x")
    assert editor.text.startswith("bxc# in from the front")


async def test_a_table_cursor_moved_in_a_burst_is_where_the_next_key_acts(app_pilot):
    app = app_pilot.app
    await burst(app_pilot, "end", "up", "D", "ctrl+z", "ctrl+y")
    assert app.session.workspace.points["P7"] == app.session.workspace.points["P6"].__class__(
        "P7", joints=app.session.workspace.points["P6"].joints
    )
    assert messages(app)[-2:] == ["undid: duplicate P6 as P7", "redid: duplicate P6 as P7"]
    assert app.query_one(PointsPane).table.cursor_row == 7


async def test_pane_keys_behind_a_dialog_do_not_reach_the_pane_they_name(app_pilot):
    app = app_pilot.app
    await app_pilot.press("d", "f3", "x")  # the delete dialog is up: F3 and x are not the Control points pane's
    assert app.session.workspace.control_points == ["P1", "P2", "P3", "P4"]
    assert app.screen.is_modal and app.focused.screen is app.screen
    await app_pilot.press("escape", "f3", "x")
    assert app.session.workspace.control_points == ["P2", "P3", "P4"]

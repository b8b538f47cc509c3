"""Keys sent in one burst (a paste, a held key, tmux's send-keys) act in the order they were typed."""

from __future__ import annotations

import pytest
from textual import events
from tui_helpers import burst, messages, pasted, settle

from virbot_tui.tui.panes.control_points_pane import ControlPointsPane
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


TABBED = "GP\tP6;\nGP FRONT\tP1;\n\tGS FRONT P1\tP2 P3 P4;\nHOME;\t# back\n"


def workspace_state(app):
    workspace = app.session.workspace
    return dict(workspace.points), list(workspace.control_points), workspace.approach


async def test_a_program_pasted_without_brackets_lands_whole_in_the_editor_tabs_included(app_pilot):
    app = app_pilot.app
    editor = app.query_one("#editor")
    before = workspace_state(app)
    await burst(app_pilot, "f4", "ctrl+end", *pasted(TABBED))
    assert editor.text.endswith("HOME;\n" + TABBED)  # GP\tP6, not GPP6
    assert app.focused is editor  # the tabs moved no focus: the rest of the paste stayed here …
    assert workspace_state(app) == before  # … and none of it was a pane's key
    assert not [d for d in app.plan.diagnostics if d.is_error]  # a tab separates words, as a space does


async def test_a_paste_that_starts_with_a_tab_keeps_it_and_stays_in_the_editor(app_pilot):
    app = app_pilot.app
    editor = app.query_one("#editor")
    before = workspace_state(app)
    await burst(app_pilot, "f4", "ctrl+end", *pasted("\tGP UP P5;\n"))
    assert editor.text.endswith("HOME;\n\tGP UP P5;\n") and app.focused is editor
    assert workspace_state(app) == before


async def test_a_program_pasted_with_or_without_brackets_gives_the_same_text(app_pilot):
    app = app_pilot.app
    editor = app.query_one("#editor")
    await burst(app_pilot, "f4", "ctrl+end")
    app._driver.send_message(events.Paste(TABBED))  # a bracketed paste: Textual's Paste event
    await settle(app_pilot)
    bracketed = editor.text
    editor.undo()
    await burst(app_pilot, *pasted(TABBED))
    assert editor.text == bracketed and bracketed.endswith(TABBED)


async def test_a_tab_typed_by_a_person_moves_the_focus_and_the_next_key_acts_there(app_pilot):
    app = app_pilot.app
    editor = app.query_one("#editor")
    before = editor.text
    # Typed a fifth of a second apart, but read together (an app busy planning): the tab is not the text's.
    await burst(app_pilot, "f4", "x", "tab", "right", "x", apart=0.2)
    assert editor.text == "x" + before
    approach = app.query_one(ControlPointsPane).query_one("#approach")
    assert app.focused is approach  # the editor's next widget (the problems list is hidden: there are none)
    assert app.approach.name == "UP"  # → went to the approach, FRONT's next …
    assert app.session.workspace.control_points == ["P2", "P3", "P4"]  # … and x is the pane's: remove P1


async def test_a_tab_right_after_a_non_text_key_in_a_burst_moves_the_focus(app_pilot):
    app = app_pilot.app
    editor = app.query_one("#editor")
    before = editor.text
    await burst(app_pilot, "f4", "end", "tab", "right")  # tmux send-keys End Tab Right
    assert editor.text == before
    assert app.approach.name == "UP"

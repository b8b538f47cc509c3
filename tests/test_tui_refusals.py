"""The app tells a refusal from a bug: a refused edit is said as its reason, an error nobody meant (a bug deep
in the core) as an internal error, and neither changes the workspace or stops the app."""

from __future__ import annotations

import pytest
from tui_helpers import messages

from virbot_tui.core.workspace import Workspace
from virbot_tui.tui.state import edits

pytestmark = pytest.mark.tui


async def test_a_refused_edit_is_said_as_its_reason(app_pilot):
    app = app_pilot.app
    assert app.apply_edit(edits.rename_point("P1", "P2")) == "a point named 'P2' already exists"
    assert "P1" in app.session.workspace.points


async def test_a_bug_while_editing_is_said_as_an_internal_error_and_the_app_goes_on(app_pilot, monkeypatch):
    app = app_pilot.app

    def broken(self, name):
        raise ValueError("index 7 is out of bounds for axis 0 with size 7")  # as numpy says it

    monkeypatch.setattr(Workspace, "delete_point", broken)
    await app_pilot.press(*["down"] * 5, "d", "left", "enter")  # delete P6, confirmed
    await app_pilot.pause()
    said = messages(app)[-1]
    assert said.startswith("internal error: ValueError: index 7 is out of bounds") and "a bug in virbot" in said
    assert "P6" in app.session.workspace.points and app.is_running
    monkeypatch.undo()
    await app_pilot.press("d", "left", "enter")  # still on P6: the same delete, now without the bug
    assert "P6" not in app.session.workspace.points

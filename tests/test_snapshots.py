"""What the app looks like at 120×40 and 80×24, against the SVG baselines in the top-level snapshots/ folder.

The workspace is the fixed one in tests/data (not programs/, which may change); cursors do not blink and
the screenshot is taken once planning is done, so the pictures do not depend on timing.
Update the baselines with ``pytest tests/test_snapshots.py --snapshot-update`` and look at them.
"""

from __future__ import annotations

import pytest
from conftest import TUI_WORKSPACE
from tui_helpers import FakeClock, settle

from virbot_tui.tui.app import VirbotApp

pytestmark = pytest.mark.tui


async def still(pilot) -> None:
    """A run_before that stops the cursors blinking and waits for the plan."""
    for widget in pilot.app.query("TextArea, Input"):
        widget.cursor_blink = False
    await settle(pilot)


def then(first, *more):
    async def run_before(pilot) -> None:
        await first(pilot)
        for step in more:
            await step(pilot)
            await first(pilot)

    return run_before


async def type_a_bad_statement(pilot) -> None:
    await pilot.press("f4")
    editor = pilot.app.query_one("#editor")
    editor.move_cursor((8, 0))
    editor.insert("GS FRONT P1 P2 FAR;")


async def joints_paused_ten_seconds_in(pilot) -> None:
    await pilot.press("f5", "v", "v", "v", "v", "f7")
    pilot.app.clock.now = 10.0
    await pilot.press("f7")  # paused where the clock is: at 10 s, whatever frames came before


async def add_the_far_point(pilot) -> None:
    await pilot.press("end", "c", "f3", "end")


@pytest.mark.parametrize("size", [(120, 40), (80, 24)], ids=["120x40", "80x24"])
def test_start(snap_compare, size):
    assert snap_compare(VirbotApp(TUI_WORKSPACE), terminal_size=size, run_before=still)


@pytest.mark.parametrize("size", [(120, 40), (80, 24)], ids=["120x40", "80x24"])
def test_a_bad_statement_and_its_diagnostic(snap_compare, size):
    assert snap_compare(VirbotApp(TUI_WORKSPACE), terminal_size=size, run_before=then(still, type_a_bad_statement))


def test_an_unreachable_control_point_in_red(snap_compare):
    assert snap_compare(VirbotApp(TUI_WORKSPACE), terminal_size=(120, 40), run_before=then(still, add_the_far_point))


def test_the_help(snap_compare):
    assert snap_compare(VirbotApp(TUI_WORKSPACE), terminal_size=(80, 24), press=["f1"], run_before=still)


@pytest.mark.parametrize("size", [(120, 40), (80, 24)], ids=["120x40", "80x24"])
def test_the_joints_view_with_the_cursor_of_a_paused_run(snap_compare, size):
    app = VirbotApp(TUI_WORKSPACE, clock=FakeClock())
    assert snap_compare(app, terminal_size=size, run_before=then(still, joints_paused_ten_seconds_in))

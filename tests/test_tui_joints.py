"""The Preview's Joints view: in the `v` cycle, the joints of the samples the run plays, its cursor following
the run frame by frame, and what it says of a program with errors."""

from __future__ import annotations

import pytest
from tui_helpers import FakeClock, screen_lines, settle

from virbot_tui.core.joints_plot import render_joints
from virbot_tui.tui.panes.preview_pane import PreviewPane
from virbot_tui.tui.state.run_controller import first_failure
from virbot_tui.tui.widgets.preview_views import JOINTS, VIEW_SETS

pytestmark = pytest.mark.tui


async def show_joints(pilot) -> PreviewPane:
    await pilot.press("f5", *["v"] * VIEW_SETS.index(JOINTS))
    await pilot.pause()
    return pilot.app.query_one(PreviewPane)


def drawn(preview: PreviewPane) -> list[str]:
    """The Joints view's lines on the screen."""
    return screen_lines(preview.joints_view)


def expected(preview: PreviewPane, samples, cursor_t=None) -> list[str]:
    width, height = preview.joints_view.content_size
    return render_joints(samples, preview.plan.workspace.robot(), width, height, cursor_t).plain.split("\n")


def cursor_columns(preview: PreviewPane) -> set[int]:
    """The columns of the reversed cells on the screen."""
    columns = set()
    for strip in preview.joints_view.render_lines(preview.joints_view.region.reset_offset):
        position = 0
        for segment in strip:
            if segment.style is not None and segment.style.reverse:
                columns.add(position)
            position += len(segment.text)
    return columns


async def test_v_cycles_through_the_joints_view_and_back_to_the_first_views(app_pilot):
    preview = await show_joints(app_pilot)
    assert preview.views == JOINTS
    assert preview.joints_view.display and not preview.view.display
    assert preview.border_subtitle == "joints · 353 samples"
    assert drawn(preview) == expected(preview, preview.plan.plan.samples)
    assert "now" not in drawn(preview)[0] and not cursor_columns(preview)  # no run, no cursor
    assert "speed % of max" in str(preview.query_one("#legend").render())
    await app_pilot.press("v")
    assert preview.views == VIEW_SETS[0] and preview.view.display and not preview.joints_view.display
    assert preview.border_subtitle == "top+side · 353 samples"


@pytest.mark.app(clock=FakeClock())
async def test_the_cursor_follows_the_run_frame_by_frame(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    preview = await show_joints(pilot)
    samples = app.plan.plan.samples
    await pilot.press("f7")
    for seconds in (10.0, 12.5):
        app.clock.now = seconds
        await pilot.pause(0.1)
        assert app.playback.runner.state.t == seconds
        assert drawn(preview) == expected(preview, samples, cursor_t=seconds)
        width = preview.joints_view.content_size.width
        assert cursor_columns(preview) == {1 + int(seconds / samples.t[-1] * (width - 1))}


@pytest.mark.app(program="GP P6;\nGS FRONT P1 P2;\n")
async def test_a_program_that_cannot_run_shows_no_joints_and_says_why(app_pilot):
    preview = await show_joints(app_pilot)
    assert preview.joints_view.samples is None
    words = " ".join(" ".join(drawn(preview)).split())
    assert words.startswith("no joints to show: fix the program first: line 7: GS needs at least 4 control points")


@pytest.mark.app(program="GP P6;\nGP FRONT P1;\nGS FRONT P1 P2 FAR P4;\n")
async def test_a_path_that_fails_shows_the_joints_up_to_where_the_run_stops_and_says_so(app_pilot):
    preview = await show_joints(app_pilot)
    samples = preview.plan.plan.samples
    stop_at = first_failure(samples, 10.0)
    shown = preview.joints_view.samples
    assert len(shown) == stop_at + 1 and shown.t[-1] == samples.t[stop_at]
    assert drawn(preview) == expected(preview, samples.view(0, stop_at + 1))
    note = preview.query_one("#legend")
    words = " ".join(str(note.render()).split())
    assert words.startswith("the run stops at 0:34.3, line 8: joint 3 (elbow) jumps") and words.endswith("…")
    assert note.size.height == 2  # the plot keeps the room
    assert preview.border_subtitle == f"joints · line 8 fails · {stop_at + 1} of 251 samples"


@pytest.mark.app(size=(80, 24))
async def test_at_80_by_24_the_joints_take_the_pane_and_the_key_under_them_goes(app_pilot):
    preview = await show_joints(app_pilot)
    await settle(app_pilot)
    assert preview.joints_view.content_size.height == 17
    assert not preview.query_one("#legend").display
    assert drawn(preview) == expected(preview, preview.plan.plan.samples)
    await app_pilot.press("v")
    assert preview.query_one("#legend").display

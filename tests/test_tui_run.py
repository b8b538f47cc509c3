"""Running the program: the arm along the path, the running line, the progress, pause, stop, failures."""

from __future__ import annotations

import numpy as np
import pytest
from tui_helpers import messages, progress, settle, shown, status

from virbot_tui.core.check import check_file
from virbot_tui.tui.editor_pane import ProgramEditor
from virbot_tui.tui.run_controller import RunController, first_failure, refusal

pytestmark = pytest.mark.tui
QUICK = (0.3, 0.3)  # seconds a run lasts in these tests
SLOW = (20.0, 20.0)


async def wait_for_phase(pilot, app, *phases: str) -> None:
    for _ in range(300):
        await pilot.pause(0.02)
        if app.runner is not None and app.runner.state.phase in phases:
            return
    raise AssertionError(f"the run never got to {phases}")


@pytest.mark.app(run_seconds=QUICK)
async def test_a_run_moves_the_arm_along_the_path_to_its_end(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    await pilot.press("f7")  # the pilot waits for the app to go idle: the run is over by then
    await wait_for_phase(pilot, app, "done")
    samples = app.plan.plan.samples
    assert np.allclose(app.session.posture, samples.joints[-1])
    assert app.query_one(ProgramEditor).running_row is None
    assert progress(app) == 1
    assert "done" in status(app)


@pytest.mark.app(run_seconds=SLOW)
async def test_pause_resume_and_stop(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    await pilot.press("f7", "f7")  # run, pause
    paused = app.runner.state
    assert paused.phase == "paused" and paused.index > 0
    editor = app.query_one(ProgramEditor)
    assert editor.running_row == paused.line - 6
    await pilot.press("2", "plus")  # no jogging while a program runs
    assert app.runner.state.index == paused.index
    assert np.allclose(app.session.posture, paused.joints)
    assert any("stop it first" in message for message in messages(app))
    app.action_run()  # resume
    await pilot.pause(0.2)
    await pilot.press("f8")
    stopped = app.runner.state
    assert stopped.phase == "stopped" and stopped.index > paused.index
    await pilot.pause(0.1)
    assert app.runner.state.index == stopped.index
    assert editor.running_row is None


@pytest.mark.app(run_seconds=QUICK, program="GP P6;\nGP FRONT P1;\nGS FRONT P1 P2 FAR P4;\n")
async def test_a_path_error_stops_the_run_there_and_says_why(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    await pilot.press("f7")
    await wait_for_phase(pilot, app, "failed", "done")
    state = app.runner.state
    assert state.phase == "failed"
    assert state.line == 8
    assert state.index == first_failure(app.plan.plan.samples, 10.0)
    assert "between P2 and FAR" in state.message  # the first sample it cannot take
    assert state.message in [d.message for d in app.plan.errors if d.line == 8]
    assert any(state.message in message for message in messages(app))
    assert app.query_one(ProgramEditor).cursor_location == (2, 0)


@pytest.mark.app(run_seconds=QUICK, program="GP P6;\nGS FRONT P1 P2;\n")
async def test_a_program_with_syntax_errors_does_not_start(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    await pilot.press("f7")
    await pilot.pause()
    assert app.runner is None
    assert any(message.startswith("fix the program first: line 7: GS needs at least 4") for message in messages(app))


@pytest.mark.app(run_seconds=QUICK)
async def test_run_waits_for_the_plan_of_what_was_just_typed(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    await pilot.press("f4")
    app.query_one(ProgramEditor).insert("GP P5;\n")
    await pilot.pause()
    assert app.program_planner.busy
    await pilot.press("f7")  # while the typing is still waiting to be planned
    await settle(pilot)
    await wait_for_phase(pilot, app, "running", "done")
    assert app.runner.result.workspace.program.startswith("GP P5;\n")
    assert app.runner.state.phase in ("running", "done")  # not stopped by the plan it waited for


def test_refusal_and_first_failure_without_the_app(workspace_file):
    result = check_file(workspace_file)
    assert refusal(result) is None
    assert refusal(None).startswith("the program is still being planned")
    controller = RunController(result, 10.0, frames_per_second=10, seconds=(1.0, 1.0))
    assert controller.stop_at is None
    states = [controller.advance() for _ in range(10)]
    assert states[-1].phase == "done" and states[-1].index == len(result.plan.samples) - 1
    samples = result.plan.samples
    samples.joints[5, 2] += 45.0  # a jump
    assert first_failure(samples, 10.0) == 5


@pytest.mark.app(run_seconds=SLOW)
async def test_the_status_says_stopped_once_and_a_paused_run_keeps_its_status(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    await pilot.press("f7", "f7")  # run, pause
    assert "paused" in status(app)
    app.program_planner.request()  # planned again (as after typing and undoing): the same path
    await settle(pilot)
    assert app.runner.state.phase == "paused"
    assert "paused" in status(app)
    await pilot.press("f8")
    text = status(app)
    assert text.startswith("■ stopped · line") and text.count("stopped") == 1


@pytest.mark.app(program="GP P6;\nGS FRONT P1 P2;\n")
async def test_the_status_of_a_program_that_cannot_run_counts_no_samples(app_pilot):
    assert status(app_pilot.app) == "1 error, 0 warnings"


@pytest.mark.app(program="")
async def test_counts_of_one_are_singular(app_pilot):
    app = app_pilot.app
    assert status(app) == "0 errors, 1 warning"  # the program is empty: nothing to run
    assert app.query_one("#preview").border_subtitle.endswith(" · 1 sample")


@pytest.mark.app(run_seconds=SLOW, program="GP P6;\nCLOSE;\nGP FRONT P1;\nOPEN;\nHOME;\n")
async def test_the_preview_shows_the_gripper_open_or_closed_where_the_run_is(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    preview = app.query_one("#preview")
    assert preview.gripper is None and "gripper" not in shown(app, "#legend")
    samples = app.plan.plan.samples
    closed = int(np.flatnonzero(samples.gripper == 0)[0])
    await pilot.press("f7", "f7")  # run, pause
    app.runner.state = app.runner._state_at(closed + 5, "paused")  # on the way to P1, the gripper closed
    app.show_run(app.runner.state)
    await pilot.pause()
    assert preview.gripper is False and "gripper closed" in shown(app, "#legend")
    await pilot.press("f8")
    assert preview.gripper is False  # stopped there: still closed
    await pilot.press("f2", "r")  # a new point: the plan changes, the run is no longer on screen
    await settle(pilot)
    assert preview.gripper is None

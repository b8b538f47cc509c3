"""Running the program: in real time by the samples' t, at a playback rate, paused, stopped, failing.

The app plays by the clock it is given: these tests give it a fake one and move it, so no test waits for
real seconds to pass (the frames still come from the app's own timer).
"""

from __future__ import annotations

import functools

import numpy as np
import pytest
from textual.widgets import Footer
from tui_helpers import FakeClock, burst, messages, progress, settle, shown, status

from virbot_tui.core.check import check_file
from virbot_tui.tui.panes.editor_pane import ProgramEditor
from virbot_tui.tui.state.run_controller import RunController, first_failure, refusal, run_time
from virbot_tui.tui.widgets.preview_views import PathView
from virbot_tui.tui.widgets.status_bar import StatusBar

pytestmark = pytest.mark.tui
FAILING = "GP P6;\nGP FRONT P1;\nGS FRONT P1 P2 FAR P4;\n"


async def wait_for(pilot, done, what: str) -> None:
    """Let the app's frames run until ``done()``."""
    for _ in range(300):
        await pilot.pause(0.02)
        if done():
            return
    raise AssertionError(f"the run never got to {what}")


async def run_to(pilot, app, seconds: float) -> None:
    """Move the fake clock on by ``seconds`` and wait for a frame of the run after that."""
    app.clock.now += seconds
    runner = app.playback.runner
    wanted = runner.now()
    await wait_for(pilot, lambda: not runner.active or runner.state.t == wanted, f"{wanted} s")


async def start_and_run_to(pilot, app, seconds: float, *keys: str):
    """Press ``keys``, start the run, move the clock on by ``seconds``: the run's state after that."""
    await pilot.press(*keys, "f7")
    await run_to(pilot, app, seconds)
    return app.playback.runner.state


def sample_at(samples, t: float) -> int:
    return int(np.searchsorted(samples.t, t, side="right")) - 1


@pytest.mark.app(clock=FakeClock())
async def test_the_arm_is_at_the_sample_of_the_run_s_clock_time_the_wall_clock_times_the_rate(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    samples = app.plan.plan.samples
    state = await start_and_run_to(pilot, app, 2.0, "greater_than_sign")  # at ×2
    assert state.phase == "running" and state.t == pytest.approx(4.0)
    assert state.index == sample_at(samples, 4.0) > 1
    assert np.allclose(app.session.posture, samples.joints[state.index])
    assert status(app).startswith(f"▶ 4.0 s / {app.plan.plan.duration:.1f} s ×2 · running · line ")
    await pilot.press("less_than_sign")  # ×1 from here
    await run_to(pilot, app, 1.5)
    assert app.playback.runner.state.t == pytest.approx(5.5)
    assert status(app).startswith("▶ 5.5 s / 48.0 s ×1 · running")


@pytest.mark.app(clock=FakeClock())
async def test_a_run_ends_at_the_last_sample_at_the_program_s_duration(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    state, samples = await start_and_run_to(pilot, app, 1000.0), app.plan.plan.samples
    assert state.phase == "done" and state.t == app.plan.plan.duration
    assert np.allclose(app.session.posture, samples.joints[-1])
    assert app.query_one(ProgramEditor).running_row is None
    assert progress(app) == 1
    assert status(app).startswith("■ 48.0 s / 48.0 s ×1 · done")


@pytest.mark.app(clock=FakeClock())
async def test_pause_holds_the_clock_resume_goes_on_from_there_and_stop_stays(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    await start_and_run_to(pilot, app, 5.0)
    await pilot.press("f7")  # pause
    paused = app.playback.runner.state
    assert paused.phase == "paused" and paused.t == 5.0
    assert status(app).startswith("⏸ 5.0 s / 48.0 s ×1 · paused")
    editor = app.query_one(ProgramEditor)
    assert editor.running_row == paused.line - 6
    app.clock.now += 100.0  # paused: the run's clock stands still
    await pilot.pause(0.1)
    assert app.playback.runner.state is paused
    await pilot.press("2", "plus")  # no jogging while a program runs
    assert np.allclose(app.session.posture, paused.joints)
    assert any("stop it first" in message for message in messages(app))
    await pilot.press("f7")  # resume
    await run_to(pilot, app, 1.0)
    assert app.playback.runner.state.t == 6.0
    await pilot.press("f8")
    stopped = app.playback.runner.state
    assert stopped.phase == "stopped" and stopped.t == 6.0
    assert stopped.index == sample_at(app.plan.plan.samples, 6.0)
    app.clock.now += 10.0
    await pilot.pause(0.1)
    assert app.playback.runner.state is stopped and editor.running_row is None
    text = status(app)
    assert text.startswith("■ 6.0 s / 48.0 s ×1 · stopped · line") and text.count("stopped") == 1


@pytest.mark.app(clock=FakeClock(), program=FAILING)
async def test_a_path_error_stops_the_run_at_that_sample_and_its_time_and_says_why(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    state, samples = await start_and_run_to(pilot, app, 1000.0), app.plan.plan.samples
    stop_at = first_failure(samples, 10.0)
    assert state.phase == "failed" and state.line == 8
    assert state.index == stop_at and state.t == samples.t[stop_at] < app.plan.plan.duration
    assert "between P2 and FAR" in state.message  # the first sample it cannot take
    # the sample's own failure, folded under its cause (FAR out of reach), says where the run stops
    assert state.message in [each.message for d in app.plan.errors for each in d.caused if each.line == 8]
    # told, and the editor's cursor put on the line, as the app handles the run's failure (a message later)
    await wait_for(pilot, lambda: any(state.message in message for message in messages(app)), "its notification")
    await wait_for(pilot, lambda: app.query_one(ProgramEditor).cursor_location == (2, 0), "the failing line")
    stopped = samples.t[stop_at]  # the run's length: it never gets further than its failing sample
    clock = f"{run_time(stopped, stopped)} / {run_time(stopped, stopped)}"
    assert status(app).startswith(f"✗ {clock} ×1 · failed · line 8 · sample {stop_at + 1}/")
    assert app.query_one(StatusBar).progress == 1.0


@pytest.mark.app(clock=FakeClock())
async def test_a_slow_draw_skips_frames_and_never_slows_the_clock(app_pilot, monkeypatch):
    app, pilot = app_pilot.app, app_pilot
    frame, draw, shown = app.playback.frame, PathView.segment_lines, []
    drawn_since_frame = [False]

    def next_frame() -> None:  # the timer's interval passes between frames
        app.clock.now += 1 / 30
        drawn_since_frame[0] = False
        frame()

    def slow_draw(view, width, height):  # and each frame's drawing of the views takes half a second
        if not drawn_since_frame[0]:  # however many views, and repaints a busy machine adds, draw it
            app.clock.now += 0.5
            drawn_since_frame[0] = True
        if app.playback.runner is not None:
            shown.append(app.playback.runner.state)
        return draw(view, width, height)

    monkeypatch.setattr(app.playback, "frame", next_frame)
    monkeypatch.setattr(PathView, "segment_lines", slow_draw)
    await pilot.press("greater_than_sign", "greater_than_sign")  # ×4
    started = app.clock.now
    await pilot.press("f7")
    await wait_for(pilot, lambda: not app.playback.runner.active, "its end")
    duration = app.plan.plan.duration
    assert app.playback.runner.state.phase == "done"
    # the program took its duration at ×4 on the wall clock, and at most a frame, its drawing and the drawing of
    # the end more: the frame that saw the end came up to a frame and a drawing after it
    elapsed = app.clock.now - started
    assert duration / 4 <= elapsed <= duration / 4 + 1 / 30 + 2 * 0.5 + 1e-9, (elapsed, duration / 4)
    drawn = sorted({state.index for state in shown})
    assert len(drawn) <= duration / 4 / 0.5 + 3 < len(app.plan.plan.samples) / 5
    assert max(np.diff(drawn)) > 5  # the samples between two frames were skipped


async def footer_text(pilot, footer: Footer) -> str:
    """What the footer's labels say once the keys pressed so far have been handled."""
    await pilot.pause()
    return " ".join(str(label.render()) for label in footer.query("FooterLabel"))


@pytest.mark.app(clock=FakeClock())
async def test_the_rate_keys_step_through_the_rates_and_stop_at_either_end(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    footer_says = functools.partial(footer_text, pilot, app.query_one(Footer))

    assert "Playback ×1" in await footer_says()
    await pilot.press(*["less_than_sign"] * 3)
    assert app.playback_rate == 0.25 and "Playback ×¼" in await footer_says()
    assert app.check_action("slower", ()) is None  # dimmed at the slowest
    await pilot.press(*["greater_than_sign"] * 6)
    assert app.playback_rate == 4.0 and "Playback ×4" in await footer_says()
    assert app.check_action("faster", ()) is None and app.check_action("slower", ()) is True
    await pilot.press("less_than_sign")
    assert app.playback_rate == 2.0 and "Playback ×2" in await footer_says()


@pytest.mark.app(clock=FakeClock())
async def test_the_editor_types_the_rate_keys_except_while_a_run_plays(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    await pilot.press("f4", "greater_than_sign")
    editor = app.query_one(ProgramEditor)
    assert ">" in editor.text and app.playback_rate == 1.0
    await pilot.press("backspace")
    await settle(pilot)
    await pilot.press("f7", "greater_than_sign")
    assert ">" not in editor.text and app.playback_rate == 2.0
    assert app.playback.runner.state.phase == "running"
    # past the fastest and the slowest rate the key is off, and still not typed (it would stop the run)
    await pilot.press(*["greater_than_sign"] * 3, *["less_than_sign"] * 6)
    await settle(pilot)
    assert "<" not in editor.text and ">" not in editor.text and app.playback_rate == 0.25
    assert app.playback.runner.state.phase == "running"


@pytest.mark.app(clock=FakeClock())
async def test_in_the_editor_the_footer_shows_the_rate_keys_while_a_run_plays_and_not_after(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    footer_says = functools.partial(footer_text, pilot, app.query_one(Footer))

    await pilot.press("f4")
    assert "Playback" not in await footer_says()  # < and > are typed into the program
    await pilot.press("f7")
    assert app.playback.runner.active and "Playback ×1" in await footer_says()
    await pilot.press("f8")
    assert not app.playback.runner.active and "Playback" not in await footer_says()


@pytest.mark.app(clock=FakeClock())
async def test_typing_during_a_run_stops_it_and_the_status_tells_of_the_program_typed(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    await pilot.press("f4", "f7")
    assert app.playback.runner.active
    await pilot.press("x")  # "x# in from the front…": an unknown command
    await settle(pilot)
    assert not app.playback.runner.active and "the program changed, so the run stopped" in messages(app)
    assert status(app).startswith("1 error") and progress(app) == 0.0


@pytest.mark.app(program="GP P6;\nGS FRONT P1 P2;\n")
async def test_a_program_with_syntax_errors_does_not_start(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    await pilot.press("f7")
    await pilot.pause()
    assert app.playback.runner is None
    assert any(message.startswith("fix the program first: line 7: GS needs at least 4") for message in messages(app))


async def typed_and_not_yet_planned(pilot, monkeypatch) -> ProgramEditor:
    """``GP P5;`` typed into the program, whose plan is still to come: the typing's pause outlasts the checks
    after it however busy the machine. Returns the editor."""
    monkeypatch.setattr("virbot_tui.tui.app.TYPING_PAUSE_S", 1.0)
    await pilot.press("f4")
    editor = pilot.app.query_one(ProgramEditor)
    editor.insert("GP P5;\n")
    await pilot.pause()
    return editor


@pytest.mark.app(clock=FakeClock())
async def test_run_waits_for_the_plan_of_what_was_just_typed(app_pilot, monkeypatch):
    app, pilot = app_pilot.app, app_pilot
    await typed_and_not_yet_planned(app_pilot, monkeypatch)
    assert app.program_planner.busy
    await pilot.press("f7")  # while the typing is still waiting to be planned
    await settle(pilot)
    await wait_for(pilot, lambda: app.playback.runner is not None, "its start")
    assert app.playback.runner.result.workspace.program.startswith("GP P5;\n")
    assert app.playback.runner.state.phase == "running"  # not stopped by the plan it waited for


@pytest.mark.app(clock=FakeClock())
async def test_f7_right_after_typing_runs_the_program_as_typed_not_a_plan_of_the_text_before(app_pilot, monkeypatch):
    app, pilot = app_pilot.app, app_pilot
    editor = await typed_and_not_yet_planned(app_pilot, monkeypatch)
    app.playback.run_or_pause()  # F7: plans "GP P5;" …
    editor.insert("HOME;\n")  # … and a key typed just ahead of it is handled after it (a burst)
    await settle(pilot)
    await wait_for(pilot, lambda: app.playback.runner is not None, "its start")
    assert app.playback.runner.result.workspace.program == editor.text  # the run of what is in the editor …
    assert app.playback.runner.state.phase == "running"  # … not one of "GP P5;" alone, stopped by the next plan
    assert "the program changed, so the run stopped" not in messages(app)


@pytest.mark.app(clock=FakeClock())
async def test_f7_in_the_same_burst_as_typing_runs_the_program_as_typed_before_it(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    editor = app.query_one(ProgramEditor)
    await burst(pilot, "f4", "ctrl+end", *"WAIT 1;", "f7")  # tmux send-keys: F7 is read before the keys ahead of it
    assert editor.text.endswith("HOME;\nWAIT 1;")
    await wait_for(pilot, lambda: app.playback.runner is not None, "its start")
    assert app.playback.runner.result.workspace.program == editor.text  # not the program before the typing …
    assert app.playback.runner.state.phase == "running"  # … which the plan of the typing would then stop
    assert "the program changed, so the run stopped" not in messages(app)


@pytest.mark.app(clock=FakeClock())
async def test_f7_in_the_same_burst_as_a_typed_error_refuses_the_program_as_typed(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    await burst(pilot, "f4", "ctrl+end", "x", "f7")
    await wait_for(pilot, lambda: not app.run_pending, "F7's answer")
    assert app.playback.runner is None  # the program before the x, which has no error, did not start
    assert messages(app)[-1].startswith("fix the program first: line 14: unknown command 'x'")


@pytest.mark.app(clock=FakeClock())
async def test_the_rate_keys_and_f8_after_f7_in_a_burst_act_in_their_order(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    editor = app.query_one(ProgramEditor)
    await burst(pilot, "f4", "ctrl+end", *"WAIT 1;", "f7", "greater_than_sign", "f8", "greater_than_sign")
    assert editor.text.endswith("HOME;\nWAIT 1;>")  # F7's >: the run's (×2); after F8, with no run, text
    assert app.playback_rate == 2.0 and not app.run_pending
    assert app.playback.runner is None or not app.playback.runner.active


@pytest.mark.app(clock=FakeClock())
async def test_while_f7_waits_for_the_plan_of_what_was_typed_the_rate_keys_are_the_run_s_not_text(
    app_pilot, monkeypatch
):
    app, pilot = app_pilot.app, app_pilot
    editor = await typed_and_not_yet_planned(app_pilot, monkeypatch)
    typed = editor.text
    await burst(pilot, "f7", "greater_than_sign")  # the run waits for the plan: > speeds it up, as it will play
    assert editor.text == typed and app.playback_rate == 2.0
    await wait_for(pilot, lambda: app.playback.runner is not None, "its start")
    assert app.playback.runner.state.phase == "running" and editor.text == typed
    await pilot.press("f8", "greater_than_sign")  # no run: > is typed
    assert editor.text != typed


@pytest.mark.app(clock=FakeClock())
async def test_f8_while_f7_waits_for_the_plan_means_no_run(app_pilot, monkeypatch):
    app, pilot = app_pilot.app, app_pilot
    await typed_and_not_yet_planned(app_pilot, monkeypatch)
    await burst(pilot, "f7", "f8")  # at once, before the plan F7 waits for
    assert app.playback.runner is None and not app.run_pending


def test_the_controller_plays_by_its_clock_skipping_samples_between_frames(workspace_file):
    result = check_file(workspace_file)
    assert refusal(result) is None
    assert refusal(None).startswith("the program is still being planned")
    clock = FakeClock()
    controller = RunController(result, 10.0, clock=clock, rate=0.5)
    samples = result.plan.samples
    assert controller.stop_at is None
    clock.now = 20.0
    state = controller.advance()
    assert state.t == 10.0 and state.index == sample_at(samples, 10.0)
    controller.set_rate(4.0)
    clock.now = 21.0
    assert controller.advance().t == 14.0
    clock.now = 1e6
    state = controller.advance()
    assert state.phase == "done" and state.index == len(samples) - 1 and state.t == samples.t[-1]
    samples.joints[5, 2] += 45.0  # a jump
    assert first_failure(samples, 10.0) == 5


def test_run_times_read_alike_with_their_total():
    assert run_time(3.24, 10.4) == "3.2 s"
    assert run_time(62.5, 75.0) == "1:02.5" and run_time(5.0, 75.0) == "0:05.0"
    assert run_time(3725.0, 4000.0) == "1:02:05.0"
    assert run_time(59.96, 100.0) == "1:00.0"


@pytest.mark.app(clock=FakeClock())
async def test_the_status_says_stopped_once_and_a_paused_run_keeps_its_status(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    await pilot.press("f7", "f7")  # run, pause
    assert "paused" in status(app)
    app.program_planner.request()  # planned again (as after typing and undoing): the same path
    await settle(pilot)
    assert app.playback.runner.state.phase == "paused"
    assert "paused" in status(app)
    await pilot.press("f8")
    assert status(app).count("stopped") == 1


async def test_the_status_names_the_samples_and_the_duration_of_a_program_that_can_run(app_pilot):
    assert status(app_pilot.app) == "353 samples · 48.0 s · 0 errors, 0 warnings · F7 runs it"


@pytest.mark.app(size=(80, 24))
async def test_at_80_columns_the_status_line_leaves_out_whole_parts_not_half_words(app_pilot):
    bar = app_pilot.app.query_one("#status")
    line = str(bar.render())
    assert line.startswith("353 samples · 48.0 s · 0 errors, 0 warnings  ")  # "· F7 runs it" has no room
    assert line.endswith("0%") and len(line) == bar.size.width


@pytest.mark.app(program=FAILING)
async def test_the_status_of_a_program_whose_path_fails_counts_errors_and_says_where_a_run_stops(app_pilot):
    app = app_pilot.app
    stop_at = first_failure(app.plan.plan.samples, app.plan.workspace.parameters.max_joint_step)
    line = int(app.plan.plan.samples.line[stop_at])
    errors = len(app.plan.errors)
    assert errors and status(app) == f"{errors} error{'s' * (errors > 1)}, 0 warnings · F7 runs it up to line {line}"


@pytest.mark.app(program="GP P6;\nGS FRONT P1 P2;\n")
async def test_the_status_of_a_program_that_cannot_run_counts_no_samples(app_pilot):
    assert status(app_pilot.app) == "1 error, 0 warnings"


@pytest.mark.app(program="")
async def test_counts_of_one_are_singular(app_pilot):
    app = app_pilot.app
    assert status(app) == "0 errors, 1 warning"  # the program is empty: nothing to run
    assert app.query_one("#preview").border_subtitle.endswith(" · 1 sample")


@pytest.mark.app(clock=FakeClock(), program="GP P6;\nCLOSE;\nGP FRONT P1;\nOPEN;\nHOME;\n")
async def test_the_preview_shows_the_gripper_open_or_closed_where_the_run_is(app_pilot):
    app, pilot = app_pilot.app, app_pilot
    view = app.query_one(PathView)
    assert view.gripper is None and "gripper" not in shown(app, "#legend")
    samples = app.plan.plan.samples
    closed, opened = np.flatnonzero(np.diff(samples.gripper) != 0) + 1  # the CLOSE's sample, the OPEN's
    await start_and_run_to(pilot, app, (samples.t[closed] + samples.t[opened]) / 2)  # on the way to P1
    assert view.gripper is False and "gripper closed" in shown(app, "#legend")
    await pilot.press("f8")
    assert view.gripper is False  # stopped there: still closed
    await pilot.press("f2", "r")  # a new point: the plan changes, the run is no longer on screen
    await settle(pilot)
    assert view.gripper is None and "gripper" not in shown(app, "#legend")

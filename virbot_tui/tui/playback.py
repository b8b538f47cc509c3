"""The app's run: F7 runs, pauses and resumes, F8 stops, ``<`` and ``>`` play it slower and faster.

The frames come from a timer at FRAMES_PER_SECOND; each shows where the run's clock is (see
:mod:`run_controller`), so a frame that comes late skips samples and the run keeps to its time.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from textual.binding import Binding

from .state.run_controller import FRAMES_PER_SECOND, PLAYBACK_RATES, RunController, RunState, rate_name, refusal

if TYPE_CHECKING:
    from .app import VirbotApp

_RATE_KEYS = (("less_than_sign", "<", "slower"), ("greater_than_sign", ">", "faster"))
RATE_KEYS = tuple(key for key, _, _ in _RATE_KEYS)
_RATE_TOOLTIP = "play the run slower or faster: " + " ".join(rate_name(rate) for rate in PLAYBACK_RATES)


def rate_bindings() -> list[Binding]:
    """The bindings of ``<`` and ``>``.

    The footer names the current rate: each rate has its own pair of keys, grouped under a label with it,
    and ``check_action`` shows the pair of the current one (``slower(2)``: the ``<`` shown at the third rate).
    The last two, without a rate or a group, are what the help and the command palette list. A text field types the
    keys (Textual leaves out the bindings of keys the focused widget takes), but the program editor leaves
    them to these while a run plays: they are priority bindings so that it never sees them then.
    """
    faces = []
    for index, rate in enumerate(PLAYBACK_RATES):
        group = Binding.Group(f"Playback {rate_name(rate)}")
        faces += [
            Binding(key, f"{action}({index})", action.capitalize(), key_display=shown, group=group, priority=True)
            for key, shown, action in _RATE_KEYS
        ]
    listed = [
        Binding(
            key,
            action,
            f"{action.capitalize()} playback",
            show=False,
            key_display=shown,
            priority=True,
            id=f"app.{action}",
            tooltip=_RATE_TOOLTIP,
        )
        for key, shown, action in _RATE_KEYS
    ]
    return faces + listed


class Playback:
    """Mixed into the app: its bindings call these actions."""

    def action_run(self: VirbotApp) -> None:
        if self.runner is not None and self.runner.active:
            state = self.runner.toggle_pause()
            if not self.runner.active:  # it got to its end, or its failure, just before the pause
                self._finish_run(state)
                return
            if self._run_timer is not None:
                (self._run_timer.pause if state.phase == "paused" else self._run_timer.resume)()
            self.show_run(state)
        elif self.program_planner.busy or self._typed_since_planned():
            self._run_when_planned = True
            self.program_planner.request()
            self.notify("planning the program: the run starts when it is done")
        else:
            self.start_run()

    def _typed_since_planned(self: VirbotApp) -> bool:
        planned = self.plan.workspace if self.plan is not None else None
        return planned is not None and planned.program != self.session.program_text

    def start_run(self: VirbotApp) -> None:
        problem = refusal(self.plan)
        if problem is not None:
            self.notify(problem, severity="error", title="cannot run")
            return
        assert self.plan is not None and self.plan.workspace is not None
        max_joint_step = self.plan.workspace.parameters.max_joint_step
        self.runner = RunController(self.plan, max_joint_step, clock=self.clock, rate=self.playback_rate)
        self.show_run(self.runner.state)
        self._run_timer = self.set_interval(1 / FRAMES_PER_SECOND, self._run_frame, name="run")

    def _run_frame(self: VirbotApp) -> None:
        assert self.runner is not None
        state = self.runner.advance()
        if self.runner.active:
            self.show_run(state)
        else:
            self._finish_run(state)

    def action_stop(self: VirbotApp) -> None:
        if self.runner is not None and self.runner.active:
            self._finish_run(self.runner.stop())

    def _finish_run(self: VirbotApp, state: RunState, why: str = "") -> None:
        if self._run_timer is not None:
            self._run_timer.stop()
            self._run_timer = None
        self.show_run(state)
        if state.phase == "failed":
            self.notify(f"line {state.line}: {state.message}", severity="error", title="the run stopped")
        elif why:
            self.notify(why, severity="warning")

    def show_run(self: VirbotApp, state: RunState) -> None:
        assert state.joints is not None
        self.move_arm(state.joints, state)

    # -- the playback rate -------------------------------------------------------------------------------------

    def action_slower(self: VirbotApp, shown_at: int | None = None) -> None:
        self._step_rate(-1)

    def action_faster(self: VirbotApp, shown_at: int | None = None) -> None:
        self._step_rate(1)

    def _step_rate(self: VirbotApp, step: int) -> None:
        index = PLAYBACK_RATES.index(self.playback_rate) + step
        self.playback_rate = PLAYBACK_RATES[min(max(index, 0), len(PLAYBACK_RATES) - 1)]

    def watch_playback_rate(self: VirbotApp, rate: float) -> None:
        if self.runner is not None and self.runner.active:
            self.runner.set_rate(rate)
        self.refresh_bindings()  # the footer names the rate

    def rate_action_state(self: VirbotApp, action: str, parameters: tuple[object, ...]) -> bool | None:
        """Whether ``slower`` / ``faster`` (with the rate they are shown at, or none) is on: hidden (False)
        for another rate's pair, dimmed (None) at the end of the rates."""
        index = PLAYBACK_RATES.index(self.playback_rate)
        if parameters and parameters[0] != index:
            return False
        return None if index == (0 if action == "slower" else len(PLAYBACK_RATES) - 1) else True

"""The app's run: F7 runs, pauses and resumes, F8 stops, ``<`` and ``>`` play it slower and faster.

The frames come from a timer at FRAMES_PER_SECOND; each shows where the run's clock is (see
:mod:`run_controller`), so a frame that comes late skips samples and the run keeps to its time.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Protocol

from textual.binding import Binding

from .state.run_controller import FRAMES_PER_SECOND, PLAYBACK_RATES, RunController, RunState, rate_name, refusal

if TYPE_CHECKING:
    import numpy as np
    from textual.timer import Timer

    from ..core.check import CheckResult
    from .latest_only import LatestOnly
    from .state.session import Session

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


class PlaybackHost(Protocol):
    """What a run needs of the app that owns it (VirbotApp is one)."""

    plan: CheckResult | None  # the newest check of the program: what a run plays
    playback_rate: float  # one of PLAYBACK_RATES, which < and > step through
    clock: Callable[[], float]  # the wall clock's seconds, which the run plays by
    session: Session  # the program as typed, to know whether the plan is of it
    run_pending: bool  # F7 waits for the plan of what was typed: < and > are the run's already
    program_planner: LatestOnly[CheckResult]  # asked to plan when F7 comes before the plan of what was typed

    def move_arm(self, joints: np.ndarray, run: RunState | None = None) -> None: ...

    def notify(self, message: str, *, title: str = "", severity: str = "information") -> None: ...

    def set_interval(self, interval: float, callback: Callable[[], object], *, name: str | None = None) -> Timer: ...

    def refresh_bindings(self) -> None: ...


class Playback:
    """The run of the program, owned by the app (``app.playback``), whose actions and rate watcher call these.

    It keeps the run (``runner``, None before the first), the timer its frames come from, and whether F7 waits
    for the plan of what was just typed; it shows each frame through ``app.move_arm``."""

    def __init__(self, app: PlaybackHost) -> None:
        self.app = app
        self.runner: RunController | None = None
        self.timer: Timer | None = None
        self.queued = 0  # F7s typed in the editor, waiting for it to handle the keys typed ahead of them
        self._stops = 0  # F8s so far: an F7 still queued when one comes does not act

    @property
    def run_when_planned(self) -> bool:
        """Whether F7 waits for the plan of what was just typed: the app's ``run_pending``, which the editor
        reads too."""
        return self.app.run_pending

    @run_when_planned.setter
    def run_when_planned(self, waiting: bool) -> None:
        self.app.run_pending = waiting

    @property
    def active(self) -> bool:
        """Whether a run is playing or paused."""
        return self.runner is not None and self.runner.active

    def run_or_pause(self) -> None:
        """F7: pause or resume the run, or start one (once the program typed is planned)."""
        app = self.app
        if self.runner is not None and self.runner.active:
            state = self.runner.toggle_pause()
            if not self.runner.active:  # it got to its end, or its failure, just before the pause
                self.finish(state)
                return
            if self.timer is not None:
                (self.timer.pause if state.phase == "paused" else self.timer.resume)()
            self.show(state)
        elif app.program_planner.busy or self._typed_since_planned():
            self.run_when_planned = True
            app.program_planner.request()
            app.notify("planning the program: the run starts when it is done")
        else:
            self.start()

    def run_or_pause_after(self, later: Callable[[Callable[[], None]], object]) -> None:
        """F7 typed in the editor: a priority binding, it is read ahead of the keys typed just before it, so it
        acts once they are handled (``later`` calls it then: in the editor's turn), on the program as they left
        it. Till then a plan does not start the run (it may be of the text before those keys), ``<`` and ``>``
        are already the run's, and F8 cancels it."""
        if not self.active:
            self.run_when_planned = True
        self.queued += 1
        stops = self._stops

        def act() -> None:
            self.queued -= 1
            if stops == self._stops:
                self.run_or_pause()

        later(act)

    def _typed_since_planned(self) -> bool:
        plan = self.app.plan
        planned = plan.workspace if plan is not None else None
        return planned is not None and planned.program != self.app.session.program_text

    def start(self) -> None:
        """Start a run of the plan, or say why it cannot run."""
        app = self.app
        self.run_when_planned = False
        plan = app.plan
        problem = refusal(plan)
        if problem is not None:
            app.notify(problem, severity="error", title="cannot run")
            return
        assert plan is not None and plan.workspace is not None
        max_joint_step = plan.workspace.parameters.max_joint_step
        self.runner = RunController(plan, max_joint_step, clock=app.clock, rate=app.playback_rate)
        self.show(self.runner.state)
        self.timer = app.set_interval(1 / FRAMES_PER_SECOND, self.frame, name="run")

    def frame(self) -> None:
        """A frame of the run: where its clock is now."""
        assert self.runner is not None
        state = self.runner.advance()
        if self.runner.active:
            self.show(state)
        else:
            self.finish(state)

    def stop(self, why: str = "") -> None:
        """F8: stop the run where it is (and say ``why``, when it is not the user who stopped it); a run that
        F7 waits to start does not start, nor does one still queued behind the typing before it."""
        self._stops += 1
        self.run_when_planned = False
        if self.runner is not None and self.runner.active:
            self.finish(self.runner.stop(), why)

    def finish(self, state: RunState, why: str = "") -> None:
        """The run ended (``state``): no more frames, and why it stopped when it was not at its end."""
        if self.timer is not None:
            self.timer.stop()
            self.timer = None
        self.show(state)
        if state.phase == "failed":
            self.app.notify(f"line {state.line}: {state.message}", severity="error", title="the run stopped")
        elif why:
            self.app.notify(why, severity="warning")

    def show(self, state: RunState) -> None:
        assert state.joints is not None
        self.app.move_arm(state.joints, state)

    def outdated_by(self, result: CheckResult) -> bool:
        """Whether a run plays and ``result`` is of another program, points, parameters or world."""
        return self.runner is not None and self.runner.active and not _same_inputs(self.runner.result, result)

    def start_if_waiting(self) -> None:
        """A plan came: start the run F7 waits for, if the plan is of the program as typed now. One of the
        text before the last keys (F7 is read before the keys typed just ahead of it are handled, and a plan
        is shown even when more typing waits to be planned) would refuse or play what is no longer there: the
        plan of the newest text comes next."""
        if not self.run_when_planned or self.queued:
            return  # no run waits, or the F7 still queued decides once the keys ahead of it are handled
        if self._typed_since_planned():
            if not self.app.program_planner.busy:
                self.app.program_planner.request()
            return
        self.run_when_planned = False
        self.start()

    # -- the playback rate -------------------------------------------------------------------------------------

    def step_rate(self, step: int) -> None:
        index = PLAYBACK_RATES.index(self.app.playback_rate) + step
        self.app.playback_rate = PLAYBACK_RATES[min(max(index, 0), len(PLAYBACK_RATES) - 1)]

    def rate_changed(self, rate: float) -> None:
        if self.runner is not None and self.runner.active:
            self.runner.set_rate(rate)
        self.app.refresh_bindings()  # the footer names the rate

    def rate_action_state(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        """Whether ``slower`` / ``faster`` (with the rate they are shown at, or none) is on: hidden (False)
        for another rate's pair, dimmed (None) at the end of the rates."""
        index = PLAYBACK_RATES.index(self.app.playback_rate)
        if parameters and parameters[0] != index:
            return False
        return None if index == (0 if action == "slower" else len(PLAYBACK_RATES) - 1) else True


def _same_inputs(planned: CheckResult, replanned: CheckResult) -> bool:
    """Whether two plans are of the same program, points, parameters, limits and obstacles (so the same samples)."""
    a, b = planned.workspace, replanned.workspace
    assert a is not None and b is not None
    inputs = ("program", "program_line", "parameters", "points", "limits", "obstacles")
    return all(getattr(a, name) == getattr(b, name) for name in inputs)

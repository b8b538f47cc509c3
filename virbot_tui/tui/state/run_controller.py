"""Running a program: the arm along the planned samples in real time, by their ``t`` (no Textual here).

The run has its own clock: the wall clock's seconds times the playback rate, from where the run last
started, resumed or changed rate. Each frame shows the sample at the clock's time, the last one whose ``t``
is not after it, so a slow frame skips samples and never slows the clock: the program takes its duration
(divided by the rate) however long drawing takes.

A program with errors the planner could not turn into motion (syntax, unknown points, too few control
points, …) does not start: running what is left would not be the program on the screen. A program whose
path fails validation (out of reach, a joint limit, the base axis, a collision, a joint jump) runs up to the
first failing sample and stops there, at its time, with the reason, so the user sees where and why.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Literal

import numpy as np

from ...core.diagnostics import Diagnostic
from ...core.planning import DIAGNOSTIC_CODE_OF_STATUS, SAMPLE_STATUS_NAMES, Samples, joint_jumps
from ...core.robot import OK

if TYPE_CHECKING:
    from ...core.check import CheckResult

Phase = Literal["idle", "running", "paused", "done", "failed", "stopped"]
PATH_ERROR_CODES = frozenset({*DIAGNOSTIC_CODE_OF_STATUS.values(), "joint-jump"})
FRAMES_PER_SECOND = 30
# Seconds of the program per second of the wall clock, slowest first: `<` and `>` step through them.
PLAYBACK_RATES = (0.25, 0.5, 1.0, 2.0, 4.0)
_RATE_NAMES = {0.25: "×¼", 0.5: "×½"}


def rate_name(rate: float) -> str:
    """``×¼``, ``×½``, ``×1``, ``×2``, ``×4``."""
    return _RATE_NAMES.get(rate, f"×{rate:g}")


@dataclass(frozen=True, eq=False)
class RunState:
    """Where a run is. Compared by identity: each frame's state is news."""

    phase: Phase
    index: int = 0
    total: int = 0
    line: int = 0  # file line of the running statement; 0 before the first one
    joints: np.ndarray | None = None
    message: str = ""
    t: float = 0.0  # seconds into the program on the run's clock
    duration: float = 0.0  # seconds the run takes: to the program's end, or to its first failing sample


IDLE = RunState("idle")


@dataclass(frozen=True, eq=False)
class ArmFrame:
    """Where the arm is and the run that put it there (IDLE when none), in one value: a frame of a run reaches
    the preview once, with its own state. Compared by identity: each frame is news."""

    posture: tuple[float, ...] = ()  # the joints, degrees
    run: RunState = IDLE


def run_time(seconds: float, total: float) -> str:
    """Seconds to a tenth, ``3.2 s``; as ``1:02.5`` (or ``1:01:02.5``) where ``total`` is a minute (an hour)
    or more, so that a time and its total read alike."""
    if total < 60:
        return f"{seconds:.1f} s"
    minutes, tenths = divmod(round(seconds * 10), 600)
    hours, minutes = divmod(minutes, 60)
    clock = f"{hours}:{minutes:02d}" if total >= 3600 else f"{minutes}"
    return f"{clock}:{tenths // 10:02d}.{tenths % 10}"


def refusal(result: CheckResult | None) -> str | None:
    """Why the program cannot run at all, or None."""
    if result is None:
        return "the program is still being planned; try again in a moment"
    blocking = [d for d in result.errors if d.code not in PATH_ERROR_CODES]
    if blocking:
        first = blocking[0]
        more = f" (and {len(blocking) - 1} more)" if len(blocking) > 1 else ""
        return f"fix the program first: line {first.line}: {first.message}{more}"
    if result.plan is None or len(result.plan.samples) <= 1:
        return "the program has no motion to run"
    return None


def first_failure(samples: Samples, max_joint_step: float) -> int | None:
    """The index of the first sample the arm cannot take: a bad IK status or a jump from the one before."""
    if not len(samples):
        return None
    # the same test as the validator's; the run starts at the first sample, so that one is no jump
    bad = (samples.status != OK) | joint_jumps(samples.joints, samples.joints[0], max_joint_step)
    failing = np.flatnonzero(bad)
    return int(failing[0]) if len(failing) else None


def played(result: CheckResult | None) -> tuple[Samples | None, str]:
    """The samples a run of ``result`` plays, and what to say of them: all of them and ""; those up to the
    first failing sample, and when, where and why the run stops there; or None and why it does not start."""
    problem = refusal(result)
    if problem is not None:
        return None, problem
    assert result is not None and result.plan is not None and result.workspace is not None
    samples = result.plan.samples
    stop_at = first_failure(samples, result.workspace.parameters.max_joint_step)
    if stop_at is None:
        return samples, ""
    reason = failure_reason(samples, stop_at, result.diagnostics)
    when = run_time(float(samples.t[stop_at]), result.plan.duration)
    return samples.view(0, stop_at + 1), f"the run stops at {when}, line {int(samples.line[stop_at])}: {reason}"


def failure_reason(samples: Samples, index: int, diagnostics: list[Diagnostic]) -> str:
    """The diagnostic that explains why the arm cannot take sample ``index``."""
    status = int(samples.status[index])
    code = DIAGNOSTIC_CODE_OF_STATUS.get(status, "joint-jump")
    line = int(samples.line[index])
    everything = [each for d in diagnostics for each in (d, *d.caused)]  # the sample's own failure may be folded
    candidates = [d for d in everything if d.is_error and d.code in PATH_ERROR_CODES]
    for matches in (lambda d: d.line == line and d.code == code, lambda d: d.line == line, lambda d: True):
        found = [d for d in candidates if matches(d)]
        if found:
            return found[0].message
    return f"the arm cannot take sample {index} ({SAMPLE_STATUS_NAMES[status]})"


class RunController:
    """Where a run is along the samples, by its clock. ``advance`` is called once a frame.

    ``clock`` gives wall-clock seconds (the tests give a fake one); ``rate`` is one of PLAYBACK_RATES.
    """

    def __init__(
        self,
        result: CheckResult,
        max_joint_step: float,
        clock: Callable[[], float] = time.monotonic,
        rate: float = 1.0,
    ) -> None:
        assert result.plan is not None
        self.result = result
        self.samples = result.plan.samples
        self.diagnostics = result.diagnostics
        self.stop_at = first_failure(self.samples, max_joint_step)
        self.duration = float(self.samples.t[-1 if self.stop_at is None else self.stop_at])
        self.clock = clock
        self.rate = rate
        self._since_t, self._since_wall = 0.0, clock()  # the run's time at this wall-clock time
        self.state = self._state_at(0, "running", 0.0)

    @property
    def active(self) -> bool:
        return self.state.phase in ("running", "paused")

    def now(self) -> float:
        """Seconds into the program on the run's clock (still while paused)."""
        if self.state.phase != "running":
            return self.state.t
        return self._since_t + (self.clock() - self._since_wall) * self.rate

    def advance(self) -> RunState:
        if self.state.phase == "running":
            self.state = self._frame(self.now())
        return self.state

    def toggle_pause(self) -> RunState:
        """Pause where the clock is (a run that got to its end or its failure meanwhile ends there), or resume."""
        if self.state.phase == "running":
            self.state = self._frame(self.now())
            if self.state.phase == "running":
                self.state = replace(self.state, phase="paused")
        elif self.state.phase == "paused":
            self._since_t, self._since_wall = self.state.t, self.clock()
            self.state = replace(self.state, phase="running")
        return self.state

    def set_rate(self, rate: float) -> None:
        """Play on at ``rate`` from where the clock is now."""
        self._since_t, self._since_wall = self.now(), self.clock()
        self.rate = rate

    def stop(self) -> RunState:
        if self.state.phase == "running":
            self.state = self._frame(self.now())
        if self.active:
            self.state = replace(self.state, phase="stopped")  # the phase says it all
        return self.state

    def _frame(self, t: float) -> RunState:
        """The state at ``t`` seconds of a running program: the sample shown then, or its failure or end."""
        index = int(np.searchsorted(self.samples.t, t, side="right")) - 1
        if self.stop_at is not None and index >= self.stop_at:
            reason = failure_reason(self.samples, self.stop_at, self.diagnostics)
            return self._state_at(self.stop_at, "failed", float(self.samples.t[self.stop_at]), reason)
        if t >= self.duration:
            return self._state_at(len(self.samples) - 1, "done", self.duration, "the program ran to its end")
        return self._state_at(max(index, 0), "running", t)

    def _state_at(self, index: int, phase: Phase, t: float, message: str = "") -> RunState:
        samples = self.samples
        return RunState(
            phase,
            index,
            len(samples),
            int(samples.line[index]),
            samples.joints[index].copy(),
            message,
            t,
            self.duration,
        )

"""Running a program: stepping the arm along the planned samples, frame by frame (no Textual here).

A program with errors the planner could not turn into motion (syntax, unknown points, too few control
points, …) does not start: running what is left would not be the program on the screen. A program whose
path fails validation (out of reach, a joint limit, the base axis, a collision, a joint jump) runs up to the
first failing sample and stops there with the reason, so the user sees where and why.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np

from ..core.diagnostics import Diagnostic
from ..core.planning import DIAGNOSTIC_CODE_OF_STATUS, SAMPLE_STATUS_NAMES, Samples
from ..core.robot import OK

if TYPE_CHECKING:
    from ..core.check import CheckResult

Phase = Literal["idle", "running", "paused", "done", "failed", "stopped"]
PATH_ERROR_CODES = frozenset({*DIAGNOSTIC_CODE_OF_STATUS.values(), "joint-jump"})
FRAMES_PER_SECOND = 30
# The arm moves the TCP at about this speed, within these bounds of a whole run's duration.
TCP_SPEED_MM_S = 250.0
RUN_SECONDS = (2.0, 10.0)


@dataclass(frozen=True, eq=False)
class RunState:
    """Where a run is. Compared by identity: each frame's state is news."""

    phase: Phase
    index: int = 0
    total: int = 0
    line: int = 0  # file line of the running statement; 0 before the first one
    joints: np.ndarray | None = None
    message: str = ""


IDLE = RunState("idle")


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
    bad = samples.status != OK
    bad[1:] |= np.abs(np.diff(samples.joints, axis=0)).max(axis=1) > max_joint_step
    failing = np.flatnonzero(bad)
    return int(failing[0]) if len(failing) else None


def failure_reason(samples: Samples, index: int, diagnostics: list[Diagnostic]) -> str:
    """The diagnostic that explains why the arm cannot take sample ``index``."""
    status = int(samples.status[index])
    code = DIAGNOSTIC_CODE_OF_STATUS.get(status, "joint-jump")
    line = int(samples.line[index])
    candidates = [d for d in diagnostics if d.is_error and d.code in PATH_ERROR_CODES]
    for matches in (lambda d: d.line == line and d.code == code, lambda d: d.line == line, lambda d: True):
        found = [d for d in candidates if matches(d)]
        if found:
            return found[0].message
    return f"the arm cannot take sample {index} ({SAMPLE_STATUS_NAMES[status]})"


class RunController:
    """Where a run is along the samples. ``advance`` is called once a frame."""

    def __init__(
        self,
        result: CheckResult,
        max_joint_step: float,
        frames_per_second: float = FRAMES_PER_SECOND,
        seconds: tuple[float, float] = RUN_SECONDS,
    ) -> None:
        assert result.plan is not None
        self.result = result
        self.samples = result.plan.samples
        self.diagnostics = result.diagnostics
        self.stop_at = first_failure(self.samples, max_joint_step)
        last = len(self.samples) - 1
        duration = float(np.clip(self.samples.path_length() / TCP_SPEED_MM_S, *seconds))
        self.step = max(last / (duration * frames_per_second), 1.0)  # samples per frame
        self.frame = 0
        self.state = self._state_at(0, "running")

    @property
    def active(self) -> bool:
        return self.state.phase in ("running", "paused")

    def advance(self) -> RunState:
        if self.state.phase != "running":
            return self.state
        self.frame += 1
        index = min(round(self.frame * self.step), len(self.samples) - 1)
        if self.stop_at is not None and index >= self.stop_at:
            reason = failure_reason(self.samples, self.stop_at, self.diagnostics)
            self.state = self._state_at(self.stop_at, "failed", reason)
        elif index == len(self.samples) - 1:
            self.state = self._state_at(index, "done", "the program ran to its end")
        else:
            self.state = self._state_at(index, "running")
        return self.state

    def toggle_pause(self) -> RunState:
        if self.state.phase in ("running", "paused"):
            phase: Phase = "paused" if self.state.phase == "running" else "running"
            self.state = self._state_at(self.state.index, phase)
        return self.state

    def stop(self) -> RunState:
        if self.active:
            self.state = self._state_at(self.state.index, "stopped")  # the phase says it all
        return self.state

    def _state_at(self, index: int, phase: Phase, message: str = "") -> RunState:
        return RunState(
            phase, index, len(self.samples), int(self.samples.line[index]), self.samples.joints[index].copy(), message
        )

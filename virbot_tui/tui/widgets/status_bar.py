"""The line above the footer: what the plan found while editing; while running, where the run is (its time,
the playback rate, the line, the sample) and its progress."""

from __future__ import annotations

from typing import TYPE_CHECKING

from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

from ...core.diagnostics import counted
from ...core.visible import visible
from ..state.run_controller import IDLE, RunState, first_failure, rate_name, refusal, run_time

if TYPE_CHECKING:
    from ...core.check import CheckResult

_RUN_SYMBOLS = {"running": "▶", "paused": "⏸", "done": "■", "stopped": "■", "failed": "✗"}
BAR_WIDTH = 20


def plan_summary(result: CheckResult) -> str:
    """What the plan found; the samples and the duration only for a program that runs to its end. A program
    whose path fails runs up to its first failing sample: the line says where that is, not a duration it never
    takes."""
    errors = len(result.errors)
    counts = f"{counted(errors, 'error')}, {counted(len(result.diagnostics) - errors, 'warning')}"
    if refusal(result) is not None or result.plan is None or result.workspace is None:
        return counts
    samples = result.plan.samples
    if errors:
        stop_at = first_failure(samples, result.workspace.parameters.max_joint_step)
        return counts if stop_at is None else f"{counts} · F7 runs it up to line {int(samples.line[stop_at])}"
    duration = result.plan.duration
    return f"{counted(len(samples), 'sample')} · {run_time(duration, duration)} · {counts} · F7 runs it"


class TitleBar(Widget):
    """The top line: the app, the workspace's file name, whether it has unsaved changes."""

    DEFAULT_CSS = """
    TitleBar {
        dock: top;
        height: 1;
        text-align: center;
        background: $panel;
        color: $text-muted;
    }
    """
    sub_title = reactive("")  # from the app

    def render(self) -> Text:
        return Text(f"virbot — {visible(self.sub_title)}")  # a file name may hold an escape sequence


class StatusBar(Widget):
    COMPONENT_CLASSES = {"status-bar--error", "status-bar--ok", "status-bar--bar", "status-bar--bar-done"}
    DEFAULT_CSS = """
    StatusBar {
        height: 1;
        background: $panel;
        padding: 0 1;
    }
    StatusBar .status-bar--bar {
        color: $panel-lighten-2;
    }
    StatusBar .status-bar--bar-done {
        color: $accent;
    }
    StatusBar .status-bar--error {
        color: $error;
    }
    StatusBar .status-bar--ok {
        color: $success;
    }
    """

    # From the app:
    plan: reactive[CheckResult | None] = reactive(None, init=False)
    planning = reactive(False, init=False)
    run_state: reactive[RunState] = reactive(IDLE, init=False)
    playback_rate = reactive(1.0, init=False)

    @property
    def progress(self) -> float:
        """How far the last run got in time, 0 … 1 (0 once the program changed)."""
        state = self.run_state
        if state.phase == "idle":
            return 0.0
        return state.t / state.duration if state.duration > 0 else 1.0

    @property
    def message(self) -> tuple[str, str]:
        """What the line says, and its style's component class."""
        state, result = self.run_state, self.plan
        if state.phase != "idle":
            where = f"line {state.line}" if state.line else "HOME"
            clock = f"{run_time(state.t, state.duration)} / {run_time(state.duration, state.duration)}"
            text = f"{_RUN_SYMBOLS[state.phase]} {clock} {rate_name(self.playback_rate)} · {state.phase} · {where}"
            text += f" · sample {state.index + 1:,}/{state.total:,}"
            text += f" · {state.message}" if state.message else ""
            return text, "status-bar--error" if state.phase == "failed" else ""
        if self.planning or result is None:
            return "planning…", ""
        return plan_summary(result), "status-bar--error" if result.errors else "status-bar--ok"

    def render(self) -> Text:
        words, style = self.message
        done = round(self.progress * BAR_WIDTH)
        bar = Text.assemble(
            ("━" * done, self.get_component_rich_style("status-bar--bar-done")),
            ("━" * (BAR_WIDTH - done), self.get_component_rich_style("status-bar--bar")),
            f" {self.progress:4.0%}",
        )
        room = max(self.size.width - len(bar) - 1, 0)
        line = Text(
            fitted(visible(words), room).ljust(room), style=self.get_component_rich_style(style) if style else ""
        )
        return line + " " + bar


def fitted(words: str, room: int) -> str:
    """``words`` in ``room`` cells: its last `` · `` parts left out, whole, until the rest fits (at 80 columns
    "F7 runs it" goes, not "F7 run"); the first part alone cut short with "…"."""
    parts = words.split(" · ")
    while len(parts) > 1 and len(" · ".join(parts)) > room:
        parts.pop()
    kept = " · ".join(parts)
    return kept if len(kept) <= room else kept[: max(room - 1, 0)] + "…"

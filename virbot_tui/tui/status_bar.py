"""The line above the footer: what the plan found while editing, where the run is while running."""

from __future__ import annotations

from typing import TYPE_CHECKING

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Horizontal
from textual.reactive import var
from textual.widgets import ProgressBar, Static

from .run_controller import IDLE, RunState, refusal

if TYPE_CHECKING:
    from ..core.check import CheckResult

_RUN_SYMBOLS = {"running": "▶", "paused": "⏸", "done": "■", "stopped": "■", "failed": "✗"}


def counted(count: int, noun: str) -> str:
    return f"{count:,} {noun}{'' if count == 1 else 's'}"


def plan_summary(result: CheckResult) -> str:
    """What the plan found; the samples only for a program that can run."""
    errors = len(result.errors)
    counts = f"{counted(errors, 'error')}, {counted(len(result.diagnostics) - errors, 'warning')}"
    if refusal(result) is not None:
        return counts
    samples = len(result.plan.samples) if result.plan else 0
    return f"{counted(samples, 'sample')} · {counts}" + ("" if errors else " · F7 runs it")


class StatusBar(Horizontal):
    COMPONENT_CLASSES = {"status-bar--error", "status-bar--ok"}

    # From the app:
    plan: var[CheckResult | None] = var(None, init=False)
    planning = var(False, init=False)
    run_state: var[RunState] = var(IDLE, init=False)

    def compose(self) -> ComposeResult:
        yield Static(id="status-text")
        yield ProgressBar(total=1, show_eta=False, id="run-progress")

    def watch_plan(self) -> None:
        self.draw()

    def watch_planning(self) -> None:
        self.draw()

    def watch_run_state(self, state: RunState) -> None:
        progress = self.query_one("#run-progress", ProgressBar)
        if state.phase == "idle":
            progress.update(total=1, progress=0)  # the bar of the last run is not about this plan
        else:
            progress.update(total=max(state.total - 1, 1), progress=state.index)
        self.draw()

    def draw(self) -> None:
        state, result = self.run_state, self.plan
        if state.phase != "idle":
            where = f"line {state.line}" if state.line else "HOME"
            text = f"{_RUN_SYMBOLS[state.phase]} {state.phase} · {where} · sample {state.index + 1:,}/{state.total:,}"
            self.say(
                text + (f" · {state.message}" if state.message else ""),
                "status-bar--error" if state.phase == "failed" else "",
            )
        elif self.planning or result is None:
            self.say("planning…")
        else:
            self.say(plan_summary(result), "status-bar--error" if result.errors else "status-bar--ok")

    def say(self, message: str, style: str = "") -> None:
        self.query_one("#status-text", Static).update(
            Text(message, style=self.get_component_rich_style(style, partial=True) if style else ""), layout=False
        )

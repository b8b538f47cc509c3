"""The line above the footer: what the plan found while editing, where the run is while running."""

from __future__ import annotations

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Horizontal
from textual.widgets import ProgressBar, Static

from ..core.check import CheckResult
from .run_controller import RunState

_RUN_SYMBOLS = {"running": "▶", "paused": "⏸", "done": "■", "stopped": "■", "failed": "✗"}


class StatusBar(Horizontal):
    COMPONENT_CLASSES = {"status-bar--error", "status-bar--ok"}

    def compose(self) -> ComposeResult:
        yield Static(id="status-text")
        yield ProgressBar(total=1, show_eta=False, id="run-progress")

    def say(self, message: str, style: str = "") -> None:
        self.query_one("#status-text", Static).update(
            Text(message, style=self.get_component_rich_style(style, partial=True) if style else ""), layout=False
        )

    def show_planning(self) -> None:
        self.say("planning…")

    def show_plan(self, result: CheckResult) -> None:
        """What the plan found; the bar of the last run goes back to empty, as it is not about this plan."""
        self.query_one("#run-progress", ProgressBar).update(total=1, progress=0)
        samples = len(result.plan.samples) if result.plan else 0
        errors = len(result.errors)
        warnings = len(result.diagnostics) - errors
        counts = f"{errors} error{'s' if errors != 1 else ''}, {warnings} warning{'s' if warnings != 1 else ''}"
        if errors:
            self.say(f"{samples:,} samples · {counts}", "status-bar--error")
        else:
            self.say(f"{samples:,} samples · {counts} · F7 runs it", "status-bar--ok")

    def show_run(self, state: RunState) -> None:
        progress = self.query_one("#run-progress", ProgressBar)
        progress.update(total=max(state.total - 1, 1), progress=state.index)
        where = f"line {state.line}" if state.line else "HOME"
        text = f"{_RUN_SYMBOLS[state.phase]} {state.phase} · {where} · sample {state.index + 1:,}/{state.total:,}"
        if state.message:
            text += f" · {state.message}"
        self.say(text, "status-bar--error" if state.phase == "failed" else "")

"""How fast the app answers: start-up to the first frame, and a control-point edit to the redrawn preview.

    python -m virbot_tui.tui.benchmark [--quick]

Builds workspaces of n control points (a GS through all of them, the same list in Control Points) at
granularity g, runs the real app headless, moves one control point down the list as the Control Points
pane's key does, and times until the preview has drawn the new curve: the edit, the re-plan in the worker
thread and the redraw of both views at full granularity. Start-up is timed in a pseudo-terminal, from
launching the app to its first frame on screen.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import fcntl
import math
import os
import pty
import select
import statistics
import struct
import subprocess
import sys
import tempfile
import termios
import time
from pathlib import Path

from ..core import TaughtPoint
from ..core.workspace import new_workspace, save_workspace
from .app import VirbotApp
from .control_points_pane import ControlPointsPane
from .preview_pane import PathView, PreviewPane

GRID = ((100, 50), (1000, 1000))
EDITS = 5


def build_workspace(path: Path, control_points: int, granularity: int) -> Path:
    """n reachable points on a loop in front of the arm, all of them in one GS and in Control Points."""
    workspace = new_workspace()
    for index in range(control_points):
        angle = 2 * math.pi * index / control_points
        workspace.set_point(
            TaughtPoint(
                f"P{index + 1}", xyz=(400 + 40 * math.cos(angle), 80 * math.sin(angle), 330 + 20 * math.sin(3 * angle))
            )
        )
    names = list(workspace.points)
    workspace.set_control_points(names)
    workspace.set_program(f"GS FRONT {' '.join(names)};\n")
    workspace.set_parameter("granularity", granularity)
    return save_workspace(workspace, path)


async def time_edits(path: Path, edits: int = EDITS) -> list[float]:
    """Seconds from a control-point move to the preview drawn with the moved list, for each edit."""
    app = VirbotApp(path)
    drawn: dict[tuple[str, ...], float] = {}  # the list a drawn draft was of -> when it was drawn
    arrived = asyncio.Event()  # no polling: a busy loop here would slow the app it measures
    render = PathView.render

    def timed_render(view: PathView):
        text = render(view)
        draft = view.app.query_one(PreviewPane).draft
        if draft is not None:
            drawn.setdefault(draft.names, time.perf_counter())
            arrived.set()
        return text

    PathView.render = timed_render  # type: ignore[method-assign]
    try:
        async with app.run_test(size=(120, 40)) as pilot:
            while app.planning or app.result is None:
                await pilot.pause(0.05)
            pane = app.query_one(ControlPointsPane)
            pane.table.move_cursor(row=1)
            times = []
            for _ in range(edits):
                await pilot.pause(0.2)
                drawn.clear()
                start = time.perf_counter()
                pane.action_move(1)
                wanted = tuple(app.session.workspace.control_points)
                while wanted not in drawn:
                    arrived.clear()
                    await asyncio.wait_for(arrived.wait(), timeout=120)
                times.append(drawn[wanted] - start)
            return times
    finally:
        PathView.render = render  # type: ignore[method-assign]


def time_start_up(path: Path, runs: int = 3) -> list[float]:
    """Seconds from launching the app in a pseudo-terminal to its first full frame."""
    times = []
    for _ in range(runs):
        primary, secondary = pty.openpty()
        fcntl.ioctl(secondary, termios.TIOCSWINSZ, struct.pack("HHHH", 40, 120, 0, 0))
        os.set_blocking(primary, False)
        start = time.perf_counter()
        process = subprocess.Popen(
            [sys.executable, "-m", "virbot_tui.tui.app", str(path)],
            stdin=secondary,
            stdout=secondary,
            stderr=secondary,
            env={**os.environ, "TERM": "xterm-256color"},
        )
        output = b""
        while b"Parameters" not in output and process.poll() is None and time.perf_counter() - start < 30:
            select.select([primary], [], [], 0.05)
            with contextlib.suppress(BlockingIOError):
                output += os.read(primary, 1 << 16)
        times.append(time.perf_counter() - start)
        process.terminate()
        process.wait()
        os.close(primary)
        os.close(secondary)
    return times


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="only the 100 × 50 workspace")
    arguments = parser.parse_args(argv)
    grid = GRID[:1] if arguments.quick else GRID
    with tempfile.TemporaryDirectory() as folder:
        for control_points, granularity in grid:
            path = build_workspace(
                Path(folder) / f"bench-{control_points}x{granularity}.toml", control_points, granularity
            )
            start_up = time_start_up(path)
            edits = asyncio.run(time_edits(path))
            samples = (control_points - 1) * granularity + 1
            print(
                f"{control_points:>5} control points × granularity {granularity:<5} ({samples:>9,} samples): "
                f"start-up to first frame median {statistics.median(start_up) * 1000:4.0f} ms; "
                f"control-point edit to redrawn preview median {statistics.median(edits) * 1000:5.1f} ms "
                f"(best {min(edits) * 1000:.1f}, worst {max(edits) * 1000:.1f})"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""How fast the app answers: start-up to the first frame, a control-point edit to the redrawn preview, and a
frame of a run.

    python -m virbot_tui.tui.benchmark [--quick] [--runs N]

Builds workspaces of n control points (a GS through all of them, the same list in Control Points) at
granularity g. Start-up is timed in a pseudo-terminal, from launching the app to its first frame with the
workspace on screen, side by side with a minimal Textual app (a DataTable, a TextArea and a Footer) started
the same way in the same run, runs interleaved, both from cached bytecode (one untimed start first). The
edit runs the real app headless, moves one control point down the list as the Control Points pane's key
does, and times until the preview has drawn the new curve, beside the re-plan's own time (the draft's
computation, in its worker thread or right after the key's handler) for the same edits. A run's frame is
timed headless too, with the views and with the Joints view: the frame's own work (the run's step, the
preview's redraw, the status line) and drawing the lines of what it refreshed, as the screen does (the view,
the line under it, the status line); the run's clock moves a frame's interval between frames.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import fcntl
import math
import os
import platform
import pty
import select
import statistics
import struct
import subprocess
import sys
import tempfile
import termios
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

from ..core import TaughtPoint
from ..core.diagnostics import counted
from ..core.workspace import loads_workspace, new_workspace, save_workspace
from .app import VirbotApp
from .panes.control_points_pane import ControlPointsPane
from .panes.preview_pane import PreviewPane
from .state import draft as planning_module
from .state import edits
from .state.run_controller import FRAMES_PER_SECOND
from .state.session import open_session
from .widgets.preview_views import JOINTS, PathView

GRID = ((100, 50), (1000, 1000))
EDITS = 7
FRAMES = 90
START_UPS = 7
SIZE = (120, 40)

# The yardstick: what any Textual app with a table, an editor and a footer costs to show its first frame.
MINIMAL_APP = """
from textual.app import App
from textual.widgets import DataTable, Footer, TextArea

class Minimal(App):
    BINDINGS = [("ctrl+q", "quit", "Quit")]

    def compose(self):
        table = DataTable()
        table.add_columns("name", "x", "y", "z")
        table.add_rows((f"P{i}", 1.0, 2.0, 3.0) for i in range(100))
        yield table
        yield TextArea("GS FRONT P1 P2 P3 P4;\\n")
        yield Footer()

Minimal().run()
"""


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


async def time_edits(path: Path, edits: int = EDITS) -> tuple[list[float], list[float], list[tuple[int, int]]]:
    """Seconds from a control-point move to the preview drawn with the moved list, the seconds the re-plan of
    each of those edits took in its thread, and how many times each edit built the preview's still scene and
    laid it out and rasterised it (its caches' misses, until the next edit)."""
    app = VirbotApp(path)
    drawn: dict[tuple[str, ...], float] = {}  # the list a drawn draft was of -> when it was drawn
    planned: dict[tuple[str, ...], float] = {}  # the list a draft was of -> how long computing it took
    arrived = asyncio.Event()  # no polling: a busy loop here would slow the app it measures
    render, compute = PathView.segment_lines, planning_module.compute_draft

    def timed_render(view: PathView, width: int, height: int):
        lines = render(view, width, height)
        draft = view.app.query_one(PreviewPane).draft
        if draft is not None:
            drawn.setdefault(draft.names, time.perf_counter())
            arrived.set()
        return lines

    def timed_compute(names, *args):
        start = time.perf_counter()
        draft = compute(names, *args)
        planned[tuple(names)] = time.perf_counter() - start
        return draft

    PathView.segment_lines = timed_render  # type: ignore[method-assign]
    planning_module.compute_draft = timed_compute
    try:
        async with app.run_test(size=SIZE) as pilot:
            while app.planning or app.plan is None:
                await pilot.pause(0.05)
            pane = app.query_one(ControlPointsPane)
            preview = app.query_one(PreviewPane)
            pane.table.move_cursor(row=1)
            times, replans, builds = [], [], []
            for _ in range(edits):
                await pilot.pause(0.2)
                built = (preview.scene_cache.misses, preview.view.layout_cache.misses)
                drawn.clear()
                row = pane.table.cursor_row
                moved = list(app.control_points)
                moved[row], moved[row + 1] = moved[row + 1], moved[row]
                wanted = tuple(moved)
                start = time.perf_counter()
                pane.action_move(1)
                while wanted not in drawn:
                    arrived.clear()
                    await asyncio.wait_for(arrived.wait(), timeout=120)
                times.append(drawn[wanted] - start)
                replans.append(planned[wanted])
                await pilot.pause(0.2)
                builds.append((preview.scene_cache.misses - built[0], preview.view.layout_cache.misses - built[1]))
            return times, replans, builds
    finally:
        PathView.segment_lines = render  # type: ignore[method-assign]
        planning_module.compute_draft = compute


class SteppedClock:
    """A wall clock that the benchmark moves on by a frame's interval before each frame."""

    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


async def time_frames(path: Path, joints: bool, frames: int = FRAMES) -> list[float]:
    """Seconds each of ``frames`` frames of a run of the workspace at ``path`` costs, in the views or the
    Joints view."""
    clock = SteppedClock()
    app = VirbotApp(path, clock=clock)
    async with app.run_test(size=SIZE) as pilot:
        while app.planning or app.plan is None:
            await pilot.pause(0.05)
        preview = app.query_one(PreviewPane)
        while joints and preview.views != JOINTS:
            preview.action_cycle_views()
        await pilot.pause(0.1)
        app.playback.start()
        assert app.playback.timer is not None
        app.playback.timer.stop()  # the frames come from here
        widgets = [
            preview.joints_view if joints else preview.view,
            preview.query_one("#legend"),
            app.query_one("#status"),
        ]
        times = []
        for _ in range(frames):
            clock.now += 1 / FRAMES_PER_SECOND
            start = time.perf_counter()
            app.playback.frame()
            for widget in widgets:
                widget.render_lines(widget.region.reset_offset)
            times.append(time.perf_counter() - start)
            await pilot.pause()
        return times


def time_undo(path: Path, rounds: int = EDITS) -> dict[str, list[float]]:
    """Seconds to edit a point and to delete one, to undo and to redo each, on a session of the workspace at
    ``path``; and to read its whole text back for editing, what an undo by snapshots of the text would cost."""
    session = open_session(path)
    name = next(iter(session.workspace.points))
    point = session.workspace.points[name]
    moved = replace(point, xyz=(point.xyz[0] + 1.0, *point.xyz[1:])) if point.xyz else point
    times: dict[str, list[float]] = {
        key: [] for key in ("edit", "undo edit", "delete", "undo delete", "redo", "read back")
    }

    def timed(key: str, step: Callable[[], object]) -> None:
        start = time.perf_counter()
        step()
        times[key].append(time.perf_counter() - start)

    for _ in range(rounds):
        session.workspace.document  # noqa: B018 - parsed for editing, as it is after any edit
        timed("edit", lambda: session.apply(edits.set_point(moved)))
        timed("undo edit", session.undo)
        timed("delete", lambda: session.apply(edits.delete_point(name)))
        timed("undo delete", session.undo)
        timed("redo", session.redo)
        session.undo()
        text = session.workspace.dumps()
        timed("read back", lambda text=text: loads_workspace(text, path))
    return times


def time_first_frame(command: list[str], marker: bytes) -> tuple[float, float]:
    """Seconds from launching ``command`` in a 120×40 pseudo-terminal to ``marker`` appearing on it, and the
    processor seconds the process had spent by then (what a busy machine's other work does not stretch)."""
    primary, secondary = pty.openpty()
    fcntl.ioctl(secondary, termios.TIOCSWINSZ, struct.pack("HHHH", SIZE[1], SIZE[0], 0, 0))
    os.set_blocking(primary, False)
    start = time.perf_counter()
    # Both apps start as an installed program does, from compiled bytecode: pip compiles an installed package,
    # and Python caches what it compiles, unless told not to (as some sandboxes do).
    environment = {key: value for key, value in os.environ.items() if key != "PYTHONDONTWRITEBYTECODE"}
    process = subprocess.Popen(
        command, stdin=secondary, stdout=secondary, stderr=secondary, env={**environment, "TERM": "xterm-256color"}
    )
    output = b""
    try:
        while marker not in output and process.poll() is None and time.perf_counter() - start < 60:
            select.select([primary], [], [], 0.05)
            with contextlib.suppress(BlockingIOError, OSError):
                output += os.read(primary, 1 << 16)
        if marker not in output:
            raise RuntimeError(f"{' '.join(command)} never showed {marker!r}")
        wall = time.perf_counter() - start
        # /proc/PID/stat: utime and stime, in clock ticks, are the 14th and 15th fields (the 12th, 13th after the name)
        fields = Path(f"/proc/{process.pid}/stat").read_text().rsplit(")", 1)[1].split()
        return wall, (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    finally:
        process.terminate()
        process.wait()
        os.close(primary)
        os.close(secondary)


def time_start_ups(path: Path, points: int, runs: int) -> tuple[list[tuple[float, float]], list[tuple[float, float]]]:
    """First frames of the app on ``path`` (its Points pane counting the points) and of the minimal app, as
    (wall, processor) seconds, interleaved so that both see the same load on the machine."""
    ours, minimal = [], []
    app, shown = [sys.executable, "-m", "virbot_tui.tui.app", str(path)], counted(points, "point").encode()
    time_first_frame(app, shown)  # once untimed, so that the bytecode is cached
    for _ in range(runs):
        ours.append(time_first_frame(app, shown))
        minimal.append(time_first_frame([sys.executable, "-c", MINIMAL_APP], b"Quit"))
    return ours, minimal


def main(argv: list[str] | None = None) -> int:
    from ..cli.common import whole_number

    description = " ".join(__doc__.split("\n\n")[0].split())  # the first paragraph, whole
    parser = argparse.ArgumentParser(prog="python -m virbot_tui.tui.benchmark", description=description)
    parser.add_argument("--quick", action="store_true", help="only the 100 × 50 workspace")
    parser.add_argument(
        "--runs", type=whole_number(1000), default=START_UPS, help="start-ups of each app per workspace"
    )
    arguments = parser.parse_args(argv)
    grid = GRID[:1] if arguments.quick else GRID
    print(f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}; medians")
    with tempfile.TemporaryDirectory() as folder:
        for control_points, granularity in grid:
            path = build_workspace(
                Path(folder) / f"bench-{control_points}x{granularity}.toml", control_points, granularity
            )
            ours, minimal = time_start_ups(path, control_points, arguments.runs)
            edits, replans, builds = asyncio.run(time_edits(path))
            views, joints = (statistics.median(asyncio.run(time_frames(path, shown))) for shown in (False, True))
            samples = (control_points - 1) * granularity + 1
            (start_up, start_cpu), (yardstick, yardstick_cpu) = (
                (statistics.median(wall for wall, _ in runs), statistics.median(cpu for _, cpu in runs))
                for runs in (ours, minimal)
            )
            edit, replan = statistics.median(edits), statistics.median(replans)
            print(f"{control_points:>5} control points × granularity {granularity:<5} ({samples:>9,} samples)")
            print(
                f"    start-up to first frame {start_up * 1000:5.0f} ms, "
                f"minimal Textual app {yardstick * 1000:4.0f} ms: {start_up / yardstick:.2f}× "
                f"(processor {start_cpu * 1000:.0f} vs {yardstick_cpu * 1000:.0f} ms: {start_cpu / yardstick_cpu:.2f}×)"
            )
            print(
                f"    control-point edit to redrawn preview {edit * 1000:6.1f} ms, "
                f"its re-plan {replan * 1000:6.1f} ms: "
                f"{edit / replan:.2f}× (edits: best {min(edits) * 1000:.1f}, worst {max(edits) * 1000:.1f} ms)"
            )
            scenes, layouts = (max(counts) for counts in zip(*builds, strict=True))
            print(f"    scenes built per edit: at most {scenes}, laid out and rasterised: at most {layouts}")
            print(f"    a run's frame: with the views {views * 1000:5.1f} ms, with the joints {joints * 1000:5.1f} ms")
            undo = {key: statistics.median(values) * 1000 for key, values in time_undo(path).items()}
            print(
                f"    undo: a point edited {undo['edit']:.1f} ms, undone {undo['undo edit']:.1f} ms; deleted "
                f"{undo['delete']:.1f} ms, undone {undo['undo delete']:.1f} ms, redone (parsing the text read "
                f"back) {undo['redo']:.1f} ms; any step undone by reading the whole text back "
                f"{undo['read back']:.1f} ms"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The Joints view (REFERENCE §7): the five joint angles against time in braille, their limits drawn, and each
joint's speed as a percentage of its maximum, with an optional cursor at a time.

Each joint has a strip: a title line (its name, its angle and speed at the cursor, its limits, its peak
speed, the angle range the strip shows, as many of them as fit whole), the angle against time in braille
(rasterised by :mod:`plot`, so a million samples cost a few array operations), its limits as dotted lines
where they fall inside the strip, and one row of its speed as block heights (▁ … █: the fastest sample in
each column, in percent of the joint's maximum; red above 95 %). A time axis closes the plot. The result is a
rich ``Text`` of exactly the size asked; a :class:`JointsPlot` keeps it, to draw it again with the cursor
elsewhere. This module never imports Textual.

Units: degrees, seconds, deg/s.
"""

from __future__ import annotations

import numpy as np
from rich.segment import Segment
from rich.text import Text

from .planning import Samples
from .plot import AXIS_STYLE, NOT_OK_STYLE, PATH_STYLE, TITLE_STYLE
from .raster import BRAILLE_BASE, braille_cells, rasterise_polyline
from .robot import JOINT_NAMES, RobotModel
from .styled_lines import StyledLines, key_line

MIN_JOINTS_WIDTH = 30
ROWS_PER_JOINT = 3  # at least: the title, one row of angle, one of speed
MIN_JOINTS_HEIGHT = 5 * ROWS_PER_JOINT + 2  # and the time axis with its labels
LIMIT_STYLE = NOT_OK_STYLE
SPEED_STYLE = "yellow"
FAST_STYLE = "bold red"
CURSOR_STYLE = "reverse"
_FAST_PERCENT = 95.0
_BLOCKS = " ▁▂▃▄▅▆▇█"


def render_joints(samples: Samples, robot: RobotModel, width: int, height: int, cursor_t: float | None = None) -> Text:
    """The Joints view of ``samples`` (their ``joints`` ``(N, 5)`` degrees against ``t`` ``(N,)`` s), as
    exactly ``height`` lines of exactly ``width`` cells; ``cursor_t`` (s) marks a time, as the app's run.

    width >= 30 and height >= 17 cells, else ValueError naming the argument.
    """
    return JointsPlot(samples, robot, width, height).render(cursor_t)


class JointsPlot:
    """The Joints view of ``samples`` for one size, laid out and rasterised once: :meth:`render` puts the
    cursor on it, in about the same time for a hundred samples or a million (the app draws it every frame
    of a run). ``samples`` are kept, not copied, for the values at the cursor."""

    def __init__(self, samples: Samples, robot: RobotModel, width: int, height: int) -> None:
        if width < MIN_JOINTS_WIDTH:
            raise ValueError(f"width must be at least {MIN_JOINTS_WIDTH} cells, got {width}")
        if height < MIN_JOINTS_HEIGHT:
            raise ValueError(f"height must be at least {MIN_JOINTS_HEIGHT} cells, got {height}")
        self.samples, self.width = samples, width
        self.max_speed = np.array(robot.max_joint_speed, dtype=float)
        self.plot_cols = plot_cols = width - 1
        self.duration = duration = float(samples.t[-1]) if len(samples) else 0.0
        column = _columns(samples.t, duration, plot_cols)
        percent = 100.0 * np.abs(samples.joint_velocities()) / self.max_speed

        strips = height - 2
        heights = [strips // 5 + (j < strips % 5) for j in range(5)]
        self.lines: list[str] = []
        self.runs: list[tuple[int, int, int, str]] = []  # (line, start, end, style)
        self.titles: list[tuple[int, str, tuple[str, ...]]] = []  # each joint's title line, its name, its facts
        self.traces: list[int] = []  # the lines the cursor marks: every strip's angle and speed rows
        for j in range(5):
            angles = samples.joints[:, j]
            low, high = _strip_range(angles, robot.limits[j])
            peak = float(percent[:, j].max()) if len(samples) else 0.0
            name = f"j{j + 1} {JOINT_NAMES[j]}"
            facts = (
                f"limits {robot.limits[j, 0]:+.0f}…{robot.limits[j, 1]:+.0f}°",
                f"speed ≤ {peak:.0f} % of {robot.max_joint_speed[j]:.2f}°/s",
                f"shown {low:+.0f}…{high:+.0f}°",
            )
            self.titles.append((len(self.lines), name, facts))
            self._add(_title((name, *facts), width), [(0, width, TITLE_STYLE)])
            rows = heights[j] - 2
            glyphs, styles = _angle_cells(samples.t, angles, duration, low, high, robot.limits[j], plot_cols, rows)
            for row in range(rows):
                self.traces.append(len(self.lines))
                self._add("│" + _decoded(glyphs[row]), [(0, 1, AXIS_STYLE), *_style_runs(styles[row], 1)])
            self.traces.append(len(self.lines))
            blocks, runs = _speed_row(column, percent[:, j], plot_cols)
            self._add("│" + blocks, [(0, 1, AXIS_STYLE), *runs])
        axis, labels = _time_axis(duration, plot_cols, width)
        self._add(axis, [(0, width, AXIS_STYLE)])
        self._add(labels, [])

    def _add(self, line: str, runs: list[tuple[int, int, str]]) -> None:
        line = line[: self.width].ljust(self.width)
        self.runs += [(len(self.lines), start, min(end, self.width), style) for start, end, style in runs]
        self.lines.append(line)

    def render(self, cursor_t: float | None = None) -> Text:
        """The view, with a cursor column at ``cursor_t`` seconds (clamped to the samples' times) and each
        joint's angle and speed there in its title; None draws no cursor."""
        return self._lines(cursor_t).text()

    def segment_lines(self, cursor_t: float | None = None) -> list[list[Segment]]:
        """:meth:`render` as rich Segments, line by line."""
        return self._lines(cursor_t).segment_lines()

    def _lines(self, cursor_t: float | None) -> StyledLines:
        lines, runs = self.lines, self.runs
        samples, count = self.samples, len(self.samples)
        if cursor_t is None or not count:
            return StyledLines(self.width, lines, runs)
        duration, cols = self.duration, self.plot_cols
        column = int(min(max(cursor_t, 0.0), duration) / duration * cols) if duration > 0 else 0
        column = 1 + min(column, cols - 1)
        row = int(np.clip(np.searchsorted(samples.t, cursor_t, side="right") - 1, 0, count - 1))
        percent = 100.0 * np.abs(_velocity_at(samples, row)) / self.max_speed
        lines = list(lines)
        for j, (line, name, facts) in enumerate(self.titles):
            # right after the name: in a narrow view the values at the cursor matter most
            now = f"now {samples.joints[row, j]:+.1f}° {percent[j]:.0f} %"
            lines[line] = _title((name, now, *facts), self.width).ljust(self.width)
        return StyledLines(self.width, lines, _with_cursor(runs, set(self.traces), column))


def _title(parts: tuple[str, ...], width: int) -> str:
    """A strip's title in ``width`` cells: its last parts left out whole until the rest fits (never a number
    cut in half), the name cut only when it alone is too long."""
    kept = list(parts)
    while len(kept) > 1 and len("  ".join(kept)) > width:
        kept.pop()
    return "  ".join(kept)[:width]


def _with_cursor(
    runs: list[tuple[int, int, int, str]], lines: set[int], column: int
) -> list[tuple[int, int, int, str]]:
    """The runs with the cell at ``column`` of each of ``lines`` reversed: a run over it is split there."""
    out, marked = [], set()
    for line, start, end, style in runs:
        if line in lines and start <= column < end:
            out += [(line, start, column, style), (line, column, column + 1, f"{style} {CURSOR_STYLE}")]
            out.append((line, column + 1, end, style))
            marked.add(line)
        else:
            out.append((line, start, end, style))
    out += [(line, column, column + 1, CURSOR_STYLE) for line in lines - marked]
    return [run for run in out if run[1] < run[2]]


def joints_legend(width: int | None = None) -> Text:
    """One line naming the Joints view's marks, at most ``width`` cells (the last names go first)."""
    entries = [
        ("⠤", PATH_STYLE, "angle"),
        ("⠒", LIMIT_STYLE, "limit"),
        ("▅", SPEED_STYLE, "speed % of max"),
        ("▅", FAST_STYLE, f"≥ {_FAST_PERCENT:.0f} %"),
        (" ", CURSOR_STYLE, "now"),
    ]
    return key_line(entries, width)


def _velocity_at(samples: Samples, row: int) -> np.ndarray:
    """``(5,)`` deg/s at one sample, as :meth:`Samples.joint_velocities` gives it: that needs only the
    samples on either side, so three rows cost what they cost, not the whole path's."""
    if not 0 < row < len(samples) - 1:
        return np.zeros(5)
    return samples.view(row - 1, row + 2).joint_velocities()[1]


def _decoded(glyphs: np.ndarray) -> str:
    return glyphs.astype("<u4").tobytes().decode("utf-32-le")


def _columns(t: np.ndarray, duration: float, cols: int) -> np.ndarray:
    """``(N,)`` the plot column of each sample's time."""
    if duration <= 0:
        return np.zeros(len(t), dtype=np.intp)
    return np.minimum((t * (cols / duration)).astype(np.intp), cols - 1)


def _strip_range(angles: np.ndarray, limits: np.ndarray) -> tuple[float, float]:
    """The degrees a strip spans: the joint's limits, narrowed to its angles and as much again on either side
    where the limits are far wider (the roll's ±570°), so the motion stays visible."""
    lo, hi = float(limits[0]), float(limits[1])
    if len(angles) == 0:
        return lo, hi
    first, last = float(angles.min()), float(angles.max())
    pad = max(last - first, 20.0)
    margin = 0.03 * (hi - lo)  # a limit in reach shows as a line inside the strip
    return min(max(lo - margin, first - pad), first), max(min(hi + margin, last + pad), last)


def _angle_cells(
    t: np.ndarray,
    angles: np.ndarray,
    duration: float,
    low: float,
    high: float,
    limits: np.ndarray,
    cols: int,
    rows: int,
) -> tuple[np.ndarray, np.ndarray]:
    """``(rows, cols)`` code points and styles: the angle's trace over the dotted limit lines."""
    width_px, height_px = 2 * cols, 4 * rows
    x = t * (width_px / duration) if duration > 0 else np.zeros(len(t))
    y = (high - angles) * (height_px / (high - low))
    trace = braille_cells(rasterise_polyline(np.stack([x, y], axis=1), width_px, height_px))
    lines = np.zeros((height_px, width_px), dtype=bool)
    for limit in limits:
        row = int((high - limit) * height_px / (high - low))
        if 0 <= row < height_px:
            lines[row, ::2] = True
    limit_bits = braille_cells(lines)
    glyph_bits = trace | limit_bits
    glyphs = np.where(glyph_bits == 0, ord(" "), BRAILLE_BASE + glyph_bits).astype(np.uint32)
    styles = np.where(trace != 0, 1, np.where(limit_bits != 0, 2, 0)).astype(np.int8)
    return glyphs, styles


_ROW_STYLES = (None, PATH_STYLE, LIMIT_STYLE)


def _style_runs(styles: np.ndarray, first_column: int) -> list[tuple[int, int, str]]:
    """(start, end, style) of each run of equal ``_ROW_STYLES`` indexes in a row, the unstyled left out."""
    starts = [0, *(np.flatnonzero(np.diff(styles)) + 1).tolist(), len(styles)]
    return [
        (first_column + start, first_column + end, _ROW_STYLES[styles[start]])
        for start, end in zip(starts[:-1], starts[1:], strict=True)
        if _ROW_STYLES[styles[start]] is not None
    ]


def _speed_row(column: np.ndarray, percent: np.ndarray, cols: int) -> tuple[str, list[tuple[int, int, str]]]:
    """One row of block heights, the fastest sample in each column in percent of the joint's maximum, and its
    style runs (red at 95 % and above)."""
    fastest = np.zeros(cols)
    if len(column):
        np.maximum.at(fastest, column, percent)
    level = np.clip(np.ceil(fastest / 100.0 * (len(_BLOCKS) - 1)), 0, len(_BLOCKS) - 1).astype(int)
    level[(fastest > 0) & (level == 0)] = 1
    fast = (fastest >= _FAST_PERCENT).astype(np.int8)
    starts = [0, *(np.flatnonzero(np.diff(fast)) + 1).tolist(), cols]
    runs = [
        (1 + start, 1 + end, FAST_STYLE if fast[start] else SPEED_STYLE)
        for start, end in zip(starts[:-1], starts[1:], strict=True)
    ]
    return "".join(_BLOCKS[block] for block in level), runs


def _time_axis(duration: float, cols: int, width: int) -> tuple[str, str]:
    """The time axis with tick marks and its labels in seconds, "s" at the right end."""
    axis = list("└" + "─" * cols)
    labels = list(" " * (width - 1) + "s")
    if duration <= 0:
        return "".join(axis), "".join(labels)
    raw = duration / max(cols // 10, 1)
    magnitude = 10.0 ** np.floor(np.log10(raw))
    step = next(m * magnitude for m in (1, 2, 5, 10) if m * magnitude >= raw * (1 - 1e-9))
    next_free = 0
    for value in np.arange(0.0, duration + step * 1e-9, step):
        col = min(int(value / duration * cols), cols - 1)
        axis[1 + col] = "┬"
        label = f"{value:g}"
        first = min(max(1 + col - len(label) // 2, 0), width - 2 - len(label))
        if first >= next_free:
            labels[first : first + len(label)] = label
            next_free = first + len(label) + 1
    return "".join(axis), "".join(labels)


__all__ = ["MIN_JOINTS_HEIGHT", "MIN_JOINTS_WIDTH", "JointsPlot", "joints_legend", "render_joints"]

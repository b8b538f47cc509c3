"""The Joints view (SPEC §7): the five joint angles against time in braille, their limits drawn, and each
joint's speed as a percentage of its maximum, with an optional cursor at a time.

Each joint has a strip: a title line (its name, the angle range shown, its limits, its peak speed), the
angle against time in braille (rasterised by :mod:`plot`, so a million samples cost a few array
operations), its limits as dotted lines where they fall inside the strip, and one row of its speed as
block heights (▁ … █: the fastest sample in each column, in percent of the joint's maximum; red above
95 %). A time axis closes the plot. The result is a rich ``Text`` of exactly the size asked; this module
never imports Textual.

Units: degrees, seconds, deg/s.
"""

from __future__ import annotations

import numpy as np
from rich.text import Text

from .planning import Samples
from .plot import AXIS_STYLE, NOT_OK_STYLE, PATH_STYLE, TITLE_STYLE
from .raster import BRAILLE_BASE, braille_cells, rasterise_polyline
from .robot import JOINT_NAMES, RobotModel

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
    if width < MIN_JOINTS_WIDTH:
        raise ValueError(f"width must be at least {MIN_JOINTS_WIDTH} cells, got {width}")
    if height < MIN_JOINTS_HEIGHT:
        raise ValueError(f"height must be at least {MIN_JOINTS_HEIGHT} cells, got {height}")
    plot_cols = width - 1
    duration = float(samples.t[-1]) if len(samples) else 0.0
    column = _columns(samples.t, duration, plot_cols)
    percent = 100.0 * np.abs(samples.joint_velocities()) / np.array(robot.max_joint_speed)
    cursor = None
    if cursor_t is not None and len(samples):
        cursor = int(min(max(cursor_t, 0.0), duration) / duration * plot_cols) if duration > 0 else 0
        cursor = min(cursor, plot_cols - 1)
        cursor_row = int(np.clip(np.searchsorted(samples.t, cursor_t, side="right") - 1, 0, len(samples) - 1))

    strips = height - 2
    heights = [strips // 5 + (j < strips % 5) for j in range(5)]
    text = Text(no_wrap=True, overflow="crop")
    for j in range(5):
        angle_rows = heights[j] - 2
        angles = samples.joints[:, j]
        low, high = _strip_range(angles, robot.limits[j])
        peak = float(percent[:, j].max()) if len(samples) else 0.0
        title = f"j{j + 1} {JOINT_NAMES[j]}  {low:+.0f}…{high:+.0f}°"
        title += f"  limits {robot.limits[j, 0]:+.0f}…{robot.limits[j, 1]:+.0f}°"
        title += f"  speed ≤ {peak:.0f} % of {robot.max_joint_speed[j]:g}°/s"
        if cursor is not None:
            title += f"  now {angles[cursor_row]:+.1f}° {percent[cursor_row, j]:.0f} %"
        if j:
            text.append("\n")
        text.append(title[:width].ljust(width), style=TITLE_STYLE)
        glyphs, styles = _angle_cells(samples.t, angles, duration, low, high, robot.limits[j], plot_cols, angle_rows)
        for row in range(angle_rows):
            text.append("\n")
            text.append("│", style=AXIS_STYLE)
            _append_row(text, glyphs[row], styles[row], cursor)
        text.append("\n")
        text.append("│", style=AXIS_STYLE)
        _append_speed(text, column, percent[:, j], plot_cols, cursor)
    text.append("\n")
    axis, labels = _time_axis(duration, plot_cols, width)
    text.append(axis, style=AXIS_STYLE)
    text.append("\n")
    text.append(labels)
    return text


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


def _append_row(text: Text, glyphs: np.ndarray, styles: np.ndarray, cursor: int | None) -> None:
    line = glyphs.astype("<u4").tobytes().decode("utf-32-le")
    starts = [0, *(np.flatnonzero(np.diff(styles)) + 1).tolist(), len(line)]
    for start, end in zip(starts[:-1], starts[1:], strict=True):
        text.append(line[start:end], style=_ROW_STYLES[styles[start]])
    if cursor is not None:
        text.stylize(CURSOR_STYLE, len(text) - len(line) + cursor, len(text) - len(line) + cursor + 1)


def _append_speed(text: Text, column: np.ndarray, percent: np.ndarray, cols: int, cursor: int | None) -> None:
    """One row of block heights: the fastest sample in each column, in percent of the joint's maximum."""
    fastest = np.zeros(cols)
    if len(column):
        np.maximum.at(fastest, column, percent)
    level = np.clip(np.ceil(fastest / 100.0 * (len(_BLOCKS) - 1)), 0, len(_BLOCKS) - 1).astype(int)
    level[(fastest > 0) & (level == 0)] = 1
    start = len(text)
    for index, (block, fast) in enumerate(zip(level, fastest >= _FAST_PERCENT, strict=True)):
        if index and fast == (fastest[index - 1] >= _FAST_PERCENT):
            text.append(_BLOCKS[block])
        else:
            text.append(_BLOCKS[block], style=FAST_STYLE if fast else SPEED_STYLE)
    if cursor is not None:
        text.stylize(CURSOR_STYLE, start + cursor, start + cursor + 1)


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


__all__ = ["MIN_JOINTS_HEIGHT", "MIN_JOINTS_WIDTH", "render_joints"]

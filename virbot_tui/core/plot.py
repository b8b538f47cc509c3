"""Braille projection plots of a robot path: top (x–y), front (x–z) and side (y–z) views.

Everything is rasterised with numpy (:mod:`raster`) onto a dot grid of ``2 * cols`` × ``4 * rows`` pixels (one
braille cell is 2 × 4 dots) and packed into braille characters, so a million samples cost a few array
operations. The result is a rich ``Text`` that the CLI prints and the Textual app shows as is, built in one
piece from its lines and styled runs (a few microseconds a line). This module never imports Textual.

Layers, lowest priority first: the table line and the obstacles' outlines, path, ghost grippers, arm (and
its gripper's jaws, open or closed), control points and their names, TCP. The dots of all line layers are
merged into each cell's character; the cell takes the colour of the highest-priority layer present. Control
points, their names and the TCP replace the character. Everything but the arm and the TCP is rasterised once
(:class:`StillViews`), so a frame of the moving arm costs the same however long the path.

What is drawn and how a view maps millimetres to dots is :mod:`scene`'s; this module lays the views out
(title, ticks, axes, layers, legend) and styles them.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from rich.segment import Segment
from rich.text import Text

from .raster import BRAILLE_BASE, braille_cells, polyline_cells, rasterise_polyline  # noqa: F401 - re-exported
from .scene import (  # noqa: F401 - VIEWS, ghost_strokes, gripper_jaws and scene_bounds re-exported
    AXIS_NAMES,
    VIEW_AXES,
    VIEWS,
    Projection,
    Scene,
    arm_with_jaws,
    ghost_strokes,
    gripper_jaws,
    scene_bounds,
    validate_view,
    validated_bounds,
)
from .styled_lines import StyledLines, key_line

MIN_WIDTH = 10
MIN_HEIGHT = 4
# The largest plot: a screen is rarely a quarter as wide, and a plot this size renders in well under a second.
MAX_WIDTH = 1000
MAX_HEIGHT = 1000
VIEW_GAP = 2  # blank columns between views side by side
_MIN_PLOT_COLUMNS = 4  # vertical tick labels that would leave less than this are left out

PATH_STYLE = "cyan"
GHOST_STYLE = "magenta"
ARM_STYLE = "yellow"
OK_STYLE = "green"
NOT_OK_STYLE = "red"
TCP_STYLE = "bold white"
TABLE_STYLE = "grey50"
OBSTACLE_STYLE = "blue"
TAUGHT_STYLE = "bright_white"
AXIS_STYLE = "bright_black"
TITLE_STYLE = "bold"

CONTROL_POINT_GLYPH = "●"
TCP_GLYPH = "◆"
TAUGHT_GLYPH = "○"

# index 0 is an empty cell; the order of the line layers is their priority
_STYLES: tuple[str | None, ...] = (
    None,
    PATH_STYLE,
    GHOST_STYLE,
    ARM_STYLE,
    OK_STYLE,
    NOT_OK_STYLE,
    TCP_STYLE,
    TABLE_STYLE,
    OBSTACLE_STYLE,
    TAUGHT_STYLE,
)
_PATH, _GHOST, _ARM, _OK, _NOT_OK, _TCP, _TABLE, _OBSTACLE, _TAUGHT = range(1, 10)


def _nice_ticks(low: float, high: float, max_count: int) -> tuple[np.ndarray, float]:
    """Round tick values (steps of 1, 2 or 5 × 10^k mm) inside [low, high], and the step: at most about
    ``max_count`` of them, but at least two when ``max_count`` allows two (a step that leaves one tick in
    the range, as a wider scene can give, is taken a notch finer, so that an axis still reads as a scale)."""
    raw_step = (high - low) / max(max_count, 1)
    magnitude = 10.0 ** np.floor(np.log10(raw_step))
    steps = [m * magnitude for m in (0.5, 1, 2, 5, 10)]
    index = next(i for i, step in enumerate(steps) if step >= raw_step * (1 - 1e-9))
    while True:
        step = steps[index]
        first = np.ceil(low / step) * step
        ticks = np.arange(first, high + step * 1e-9, step)
        if len(ticks) >= min(max_count, 2) or index == 0:
            return ticks, step
        index -= 1


def _format_mm(value: float, step: float) -> str:
    """A tick value with as many decimals as its step needs, and no '-0'."""
    decimals = max(0, int(-np.floor(np.log10(step)))) if step < 1 else 0
    text = f"{value:.{decimals}f}"
    return "0" if float(text) == 0 else text


def _validate_size(width: int, height: int) -> None:
    for name, value, low, high in (("width", width, MIN_WIDTH, MAX_WIDTH), ("height", height, MIN_HEIGHT, MAX_HEIGHT)):
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
            raise ValueError(f"{name} must be a whole number of cells, got {value!r:.40}")
        if value < low:
            raise ValueError(f"{name} must be at least {low} cells, got {value}")
        if value > high:
            raise ValueError(f"{name} must be at most {high} cells, got {value}")


def render_view(scene: Scene, view: str, width: int, height: int, bounds: np.ndarray | None = None) -> Text:
    """One view as exactly ``height`` lines of exactly ``width`` cells, axes and title included.

    view: "top" (x right, y up), "front" (x right, z up) or "side" (y right, z up).
    width 10 … 1000 (MIN_WIDTH … MAX_WIDTH), height 4 … 1000 terminal cells, else ValueError naming the
    argument. bounds: (2, 3) mm box from ``scene_bounds``; None fits the scene. 1 mm is the same on both axes.
    Layout: title line, plot rows with the vertical ticks on the left, axis line, horizontal tick labels.
    """
    return StillViews(scene, view, width, height, bounds=bounds).render(scene.arm, scene.tcp)


class _StillView:
    """One view laid out, with every layer but the arm and the TCP rasterised: ``lines`` draws those two over
    it, so a frame of a moving arm costs the same however long the path."""

    def __init__(self, scene: Scene, view: str, width: int, height: int, box: np.ndarray) -> None:
        plot_rows = height - 3
        h_name, v_name = (AXIS_NAMES[axis] for axis in VIEW_AXES[view])

        # the gutter holds the vertical tick labels, whose values depend on the scale, which depends on the
        # gutter: widen until the labels fit (the gutter only grows, so this settles in a step or two)
        label_width = 0
        while True:
            plot_cols = width - label_width - 1
            projection = Projection.fit(view, box, 2 * plot_cols, 4 * plot_rows)
            v_labels = _vertical_labels(projection, plot_rows)
            needed = max((len(label) for label in v_labels.values()), default=0)
            if needed <= label_width or width - needed - 1 < _MIN_PLOT_COLUMNS:
                break
            label_width = needed
        self.width, self.label_width, self.projection = width, label_width, projection
        self.bits, self.styles, self.marks, self.mark_styles = _still_cells(scene, projection, plot_cols, plot_rows)
        self.marked = self.marks != 0
        self.title = _title_line(f"{view} ({h_name}–{v_name})", f"{v_name} mm", width)
        self.gutters = []
        for row in range(plot_rows):
            label = v_labels.get(row, "")
            fits = 0 < len(label) <= label_width
            self.gutters.append((label.rjust(label_width) if fits else " " * label_width) + ("┤" if fits else "│"))
        self.axis = _horizontal_axis(projection, plot_cols, label_width, width, f"{h_name} mm")

    def lines(self, arm: np.ndarray | None, tcp: np.ndarray | None) -> StyledLines:
        """The view with the arm ``(K, 3)`` mm and the TCP ``(3,)`` mm (either may be None) drawn in."""
        glyphs, styles = self._cells(arm, tcp)
        rows, cols = glyphs.shape
        cells = glyphs.astype("<u4").tobytes().decode("utf-32-le")
        plot = [gutter + cells[row * cols : (row + 1) * cols] for row, gutter in enumerate(self.gutters)]
        runs = [(0, 0, self.width, TITLE_STYLE)]
        runs += [(row + 1, self.label_width, self.label_width + 1, AXIS_STYLE) for row in range(rows)]
        runs += _cell_runs(styles, glyphs != ord(" "), first_line=1, first_column=self.label_width + 1)
        runs.append((rows + 1, 0, self.width, AXIS_STYLE))
        return StyledLines(self.width, [self.title, *plot, *self.axis], runs)

    def _cells(self, arm: np.ndarray | None, tcp: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        """(rows, cols) uint32 code points and indexes into ``_STYLES``: the arm's dots merge with the still
        lines' in a cell and take its colour; the markers and labels stay over it, the TCP over everything."""
        bits, styles = self.bits, self.styles.copy()
        rows, cols = bits.shape
        if arm is not None and len(arm):
            layer = polyline_cells(arm, self.projection.to_pixels, cols, rows)
            bits = bits | layer
            styles[layer != 0] = _ARM
        glyphs = np.where(bits == 0, ord(" "), BRAILLE_BASE + bits).astype(np.uint32)
        np.copyto(glyphs, self.marks, where=self.marked)
        np.copyto(styles, self.mark_styles, where=self.marked)
        if tcp is not None:
            row, col, seen = self.projection.to_cells(tcp[None, :], cols, rows)
            if seen[0]:
                glyphs[row[0], col[0]] = ord(TCP_GLYPH)
                styles[row[0], col[0]] = _TCP
        return glyphs, styles


def _cell_runs(
    styles: np.ndarray, drawn: np.ndarray, first_line: int, first_column: int
) -> list[tuple[int, int, int, str]]:
    """The styled runs of a (rows, cols) grid of ``_STYLES`` indexes, one per group of equally styled cells.

    A blank looks the same in any colour: it joins the run before it, so a row has few runs. All rows at once,
    with numpy: a run starts at each row's first cell and wherever the style changes.
    """
    rows, cols = styles.shape
    if not styles.size:
        return []
    carried = np.maximum.accumulate(np.where(drawn, np.arange(cols), 0), axis=1)
    styles = np.take_along_axis(styles, carried, axis=1)
    starts = np.ones((rows, cols), dtype=bool)
    starts[:, 1:] = styles[:, 1:] != styles[:, :-1]
    first = np.flatnonzero(starts)
    stop = np.append(first[1:], rows * cols)
    row = first // cols
    styled = styles.ravel()[first] != 0
    return [
        (line + first_line, start + first_column, end + first_column, _STYLES[style])
        for line, start, end, style in zip(
            row[styled].tolist(),
            (first - row * cols)[styled].tolist(),
            (stop - row * cols)[styled].tolist(),
            styles.ravel()[first][styled].tolist(),
            strict=True,
        )
    ]


def _vertical_labels(projection: Projection, plot_rows: int) -> dict[int, str]:
    """Tick labels by plot row, about one every three rows and at least two where the rows allow."""
    top = projection.top_mm
    bottom = top - 4 * plot_rows * projection.mm_per_pixel
    ticks, step = _nice_ticks(bottom, top, max(2, plot_rows // 3))
    labels: dict[int, str] = {}
    for value in ticks:
        row = int((top - value) / projection.mm_per_pixel) // 4
        if 0 <= row < plot_rows:
            labels.setdefault(row, _format_mm(value, step))
    return labels


def _title_line(title: str, axis_name: str, width: int) -> str:
    """The vertical axis name at the left, the title centred in the rest (the name goes if it won't fit)."""
    head = f"{axis_name} " if len(axis_name) + 1 + len(title) <= width else ""
    return (head + title.center(width - len(head)))[:width].ljust(width)


def _horizontal_axis(
    projection: Projection, plot_cols: int, label_width: int, width: int, axis_name: str
) -> tuple[str, str]:
    """The axis line with tick marks, and the tick labels with the axis name where they leave room.

    The ticks come first: the axis name goes at the right end when the last label leaves room for it (and a
    blank), else at the left end before the first label, else nowhere (the title names the axes). So the
    rightmost tick keeps its label whatever the scale.
    """
    left = projection.left_mm
    right = left + 2 * plot_cols * projection.mm_per_pixel
    ticks, step = _nice_ticks(left, right, max(1, plot_cols // 8))
    axis = list(" " * label_width + "└" + "─" * plot_cols)
    labels = [" "] * width
    first_used, next_free = width, 0
    for value in ticks:
        col = int((value - left) / projection.mm_per_pixel) // 2
        if not 0 <= col < plot_cols:
            continue
        cell = label_width + 1 + col
        axis[cell] = "┬"
        label = _format_mm(value, step)
        start = min(max(cell - len(label) // 2, 0), width - len(label))
        if start >= next_free:
            labels[start : start + len(label)] = label
            first_used, next_free = min(first_used, start), start + len(label) + 1
    if next_free + len(axis_name) <= width:
        labels[width - len(axis_name) :] = axis_name
    elif len(axis_name) < first_used:
        labels[: len(axis_name)] = axis_name
    return "".join(axis), "".join(labels)


def _still_cells(
    scene: Scene, projection: Projection, cols: int, rows: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The plot area's layers that do not move with the arm, each (rows, cols): the braille bits of the lines
    (table, obstacles, path, ghost grippers) and their ``_STYLES`` indexes, then the code points of the
    control points' markers and labels (0 where there is none) and their styles.

    A label goes where the lines and the other markers leave its cells free (not the arm, which moves: a
    label stays put while the arm passes under it)."""
    ghost_polyline = None
    if scene.ghosts is not None:
        # a NaN row after each stroke keeps the strokes apart in one polyline
        gaps = np.full((len(scene.ghosts), 1, 3), np.nan)
        ghost_polyline = np.concatenate([scene.ghosts, gaps], axis=1).reshape(-1, 3)

    bits = np.zeros((rows, cols), dtype=np.uint32)
    styles = np.zeros((rows, cols), dtype=np.int8)
    for style, points in (*_world_layers(scene, projection, cols), (_PATH, scene.path), (_GHOST, ghost_polyline)):
        if points is None or len(points) == 0:
            continue
        layer = polyline_cells(points, projection.to_pixels, cols, rows)
        bits |= layer
        styles[layer != 0] = style

    marks = np.zeros((rows, cols), dtype=np.uint32)
    mark_styles = np.zeros((rows, cols), dtype=np.int8)
    taught = projection.to_cells(scene.taught, cols, rows)
    placed = projection.to_cells(scene.control_points, cols, rows)
    # the taught points under the control points, and unreachable points last so that they win a shared cell
    for (cell_row, cell_col, _), chosen, glyph, style in (
        (taught, taught[2], TAUGHT_GLYPH, _TAUGHT),
        (placed, placed[2] & scene.control_ok, CONTROL_POINT_GLYPH, _OK),
        (placed, placed[2] & ~scene.control_ok, CONTROL_POINT_GLYPH, _NOT_OK),
    ):
        marks[cell_row[chosen], cell_col[chosen]] = ord(glyph)
        mark_styles[cell_row[chosen], cell_col[chosen]] = style

    free = (bits == 0) & (marks == 0)
    if scene.labels is not None:
        styled = np.where(scene.control_ok, _OK, _NOT_OK)
        _write_labels(scene.labels, placed, styled, free, marks, mark_styles)
    if scene.taught_labels is not None:  # where the control points' names leave room
        _write_labels(scene.taught_labels, taught, np.full(len(scene.taught), _TAUGHT), free, marks, mark_styles)
    return bits, styles, marks, mark_styles


def _write_labels(
    names: Sequence[str],
    cells: tuple[np.ndarray, np.ndarray, np.ndarray],
    styles: np.ndarray,
    free: np.ndarray,
    marks: np.ndarray,
    mark_styles: np.ndarray,
) -> None:
    """Write each name right of its marker, else left of it (a point near the right edge, as the views' scale
    changes), where the cells are ``free`` (rows, cols) bool, which is updated. A name already written for a
    marker in the same cell (a point both in the Control Points list and in the program) is not written again.

    Each label must see the ones placed before it, one at a time; but placing only takes cells, so a label
    whose cells on either side are not all free before any is placed never fits: that rules out most of a crowd
    in one array pass, and the loop only visits the labels that may fit."""
    if not len(names):
        return
    cell_row, cell_col, seen = cells
    rows, cols = free.shape
    lengths = np.fromiter(map(len, names), dtype=np.intp, count=len(names))
    taken_left_of = np.zeros((rows, cols + 1), dtype=np.intp)  # [row, k]: cells not free in columns < k
    np.cumsum(~free, axis=1, out=taken_left_of[:, 1:])
    may_fit = np.zeros(len(names), dtype=bool)
    for start in (cell_col + 1, cell_col - lengths):
        inside = (start >= 0) & (start + lengths <= cols)
        first, end = np.clip(start, 0, cols), np.clip(start + lengths, 0, cols)
        may_fit |= inside & (taken_left_of[cell_row, end] - taken_left_of[cell_row, first] == 0)
    may_fit &= seen & (lengths > 0)
    named: set[tuple[str, int, int]] = set()
    for index in np.flatnonzero(may_fit).tolist():
        name, row, col, length = names[index], int(cell_row[index]), int(cell_col[index]), int(lengths[index])
        if (name, row, col) in named:
            continue
        named.add((name, row, col))
        for start in (col + 1, col - length):
            span = slice(start, start + length)
            if start >= 0 and start + length <= cols and free[row, span].all():
                marks[row, span] = [ord(c) for c in name]
                mark_styles[row, span] = styles[index]
                free[row, span] = False
                break


def _world_layers(scene: Scene, projection: Projection, cols: int) -> list[tuple[int, np.ndarray]]:
    """The table line (front and side views) and each box's outline in this view, as NaN-broken polylines
    (mm), under everything else."""
    layers = []
    if scene.table and projection.vertical_axis == 2:
        left = projection.left_mm
        right = left + 2 * cols * projection.mm_per_pixel
        line = np.zeros((2, 3))
        line[:, projection.horizontal_axis] = (left, right)
        layers.append((_TABLE, line))
    if scene.obstacles is not None and len(scene.obstacles):
        h, v = projection.horizontal_axis, projection.vertical_axis
        low, high = scene.obstacles[:, 0], scene.obstacles[:, 1]
        outline = np.full((len(low), 6, 3), np.nan)  # four corners, back to the first, a break
        outline[:, :5] = low[:, None, :]
        for corner, (use_high_h, use_high_v) in enumerate(((0, 0), (1, 0), (1, 1), (0, 1), (0, 0))):
            outline[:, corner, h] = np.where(use_high_h, high[:, h], low[:, h])
            outline[:, corner, v] = np.where(use_high_v, high[:, v], low[:, v])
        layers.append((_OBSTACLE, outline.reshape(-1, 3)))
    return layers


def render_views(
    scene: Scene,
    views: Sequence[str] | str,
    width: int,
    height: int,
    bounds: np.ndarray | None = None,
    stacked: bool = False,
) -> Text:
    """Several views sharing one bounding box, as exactly ``height`` lines of exactly ``width`` cells.

    views: view names, or one name, or "all" for top, front and side.
    Side by side (VIEW_GAP blank columns between views) unless ``stacked``, which splits the height instead;
    each view must still be at least 10 × 4 cells, and the whole at most 1000 × 1000.
    """
    still = StillViews(scene, views, width, height, bounds=bounds, stacked=stacked)
    return still.render(scene.arm, scene.tcp, scene.gripper)


def render_segments(scene: Scene, views: Sequence[str] | str, width: int, height: int) -> list[Segment]:
    """:func:`render_views` side by side and fitted to the scene, as rich Segments, every line ended by a
    newline, to print with ``Console.print(Segments(...))``: a long plot prints several times faster than as
    a ``Text``, whose every character rich looks through for control codes (this plot has none)."""
    return StillViews(scene, views, width, height)._lines(scene.arm, scene.tcp, scene.gripper).segments()


class StillViews:
    """:func:`render_views` for an arm that moves through a still scene: everything but the arm and the TCP
    is laid out and rasterised once, here, and each :meth:`render` draws only those two over it, in about
    the same time for ten samples of path or ten million.

    The scene's own ``arm`` and ``tcp`` are not drawn; with ``bounds`` None they count in fitting the box.
    """

    def __init__(
        self,
        scene: Scene,
        views: Sequence[str] | str,
        width: int,
        height: int,
        *,
        bounds: np.ndarray | None = None,
        stacked: bool = False,
    ) -> None:
        if isinstance(views, str):
            views = VIEWS if views == "all" else (views,)
        if not views:
            raise ValueError("views must name at least one view")
        for view in views:
            validate_view(view)
        _validate_size(width, height)
        box = scene_bounds(scene) if bounds is None else validated_bounds(bounds)
        count = len(views)
        if stacked:
            heights = [height // count + (i < height % count) for i in range(count)]
            sizes = [(width, h) for h in heights]
        else:
            usable = width - VIEW_GAP * (count - 1)
            sizes = [(usable // count + (i < usable % count), height) for i in range(count)]
        for w, h in sizes:
            _validate_size(w, h)
        self.stacked = stacked
        self._parts = [_StillView(scene, view, w, h, box) for view, (w, h) in zip(views, sizes, strict=True)]

    def render(self, arm: np.ndarray | None = None, tcp: np.ndarray | None = None, gripper: bool | None = None) -> Text:
        """The views with the arm ``(K, 3)`` mm (joint positions, base to TCP) and the TCP ``(3,)`` mm drawn
        in; either may be None. ``gripper``: the arm's jaws open (True) or closed (False), or none drawn."""
        return self._lines(arm, tcp, gripper).text()

    def segment_lines(
        self, arm: np.ndarray | None = None, tcp: np.ndarray | None = None, gripper: bool | None = None
    ) -> list[list[Segment]]:
        """:meth:`render` as rich Segments, line by line: what a terminal widget draws line by line, without
        a ``Text`` to lay out first."""
        return self._lines(arm, tcp, gripper).segment_lines()

    def _lines(self, arm: np.ndarray | None, tcp: np.ndarray | None, gripper: bool | None = None) -> StyledLines:
        moving = Scene(arm=arm, tcp=tcp)  # checks their shapes
        drawn = arm_with_jaws(moving.arm, gripper) if moving.arm is not None else None
        parts = [part.lines(drawn, moving.tcp) for part in self._parts]
        return StyledLines.below(parts) if self.stacked else StyledLines.beside(parts, VIEW_GAP)


def legend(scene: Scene, width: int | None = None, lines: int = 1) -> Text:
    """The marks and colours ``scene`` uses, in at most ``lines`` lines of at most ``width`` cells (what does
    not fit is left out, the last names first).

    ● a control point (green reachable, red not), ○ a taught point, ◆ the TCP, then the colours of the path,
    the ghost grippers, the arm (and whether its gripper is open or closed), the obstacles' boxes and the table.
    """
    ok = scene.control_ok
    entries = [
        (CONTROL_POINT_GLYPH, OK_STYLE, "reachable", bool(ok.any())),
        (CONTROL_POINT_GLYPH, NOT_OK_STYLE, "not reachable", not ok.all()),
        (TAUGHT_GLYPH, TAUGHT_STYLE, "taught", len(scene.taught) > 0),
        (TCP_GLYPH, TCP_STYLE, "TCP", scene.tcp is not None),
        ("⠤", PATH_STYLE, "path", len(scene.path) > 1),
        ("⠤", GHOST_STYLE, "ghosts", scene.ghosts is not None and len(scene.ghosts) > 0),
        ("⠤", ARM_STYLE, "arm", scene.arm is not None),
        (
            "⠤",
            ARM_STYLE,
            f"gripper {'open' if scene.gripper else 'closed'}",
            scene.arm is not None and scene.gripper is not None,
        ),
        ("⠤", OBSTACLE_STYLE, "box", scene.obstacles is not None and len(scene.obstacles) > 0),
        ("⠤", TABLE_STYLE, "table", scene.table),
    ]
    return key_line([(glyph, style, name) for glyph, style, name, shown in entries if shown], width, lines)

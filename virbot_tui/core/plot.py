"""Braille projection plots of a robot path: top (x–y), front (x–z) and side (y–z) views.

Everything is rasterised with numpy onto a dot grid of ``2 * cols`` × ``4 * rows`` pixels (one braille cell is
2 × 4 dots) and packed into braille characters, so a million samples cost a few array operations: samples
are never dropped, the pixel grid itself decimates them. The result is a rich ``Text`` that the CLI prints and
the Textual app shows as is. This module never imports Textual.

Layers, lowest priority first: the table line and the obstacles' outlines, path, ghost grippers, arm,
control points, TCP. The dots of all line layers
are merged into each cell's character; the cell takes the colour of the highest-priority layer present.
Control points and the TCP are one-cell markers that replace the character.

The scale is one mm per dot on both axes: a braille cell has 2 × 4 dots and a terminal cell is about twice
as tall as it is wide, so the dots are close to square and shapes keep their proportions.

Units: millimetres for every coordinate; pitch in degrees.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from rich.text import Text

VIEWS = ("top", "front", "side")

# view -> (horizontal axis index, vertical axis index); vertical grows upward on screen
_VIEW_AXES = {"top": (0, 1), "front": (0, 2), "side": (1, 2)}
_AXIS_NAMES = "xyz"

MIN_WIDTH = 10
MIN_HEIGHT = 4
_MIN_PLOT_COLUMNS = 4  # vertical tick labels that would leave less than this are left out

PATH_STYLE = "cyan"
GHOST_STYLE = "magenta"
ARM_STYLE = "yellow"
OK_STYLE = "green"
NOT_OK_STYLE = "red"
TCP_STYLE = "bold white"
TABLE_STYLE = "bright_black"
OBSTACLE_STYLE = "blue"
AXIS_STYLE = "bright_black"
TITLE_STYLE = "bold"

CONTROL_POINT_GLYPH = "●"
TCP_GLYPH = "◆"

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
)
_PATH, _GHOST, _ARM, _OK, _NOT_OK, _TCP, _TABLE, _OBSTACLE = range(1, 9)

# bit of each dot in a braille cell, indexed [row within cell, column within cell]
BRAILLE_DOT_BITS = np.array([[0x01, 0x08], [0x02, 0x10], [0x04, 0x20], [0x40, 0x80]], dtype=np.uint32)
BRAILLE_BASE = 0x2800

# caps the interpolated dots held at once, so pathological input (a million full-width jumps) stays bounded
_MAX_DOTS_PER_BATCH = 1 << 22
_CHUNK_SAMPLES = 1 << 16


def _as_points(value: object, name: str) -> np.ndarray:
    points = np.asarray(value, dtype=float)
    if points.size == 0:
        return points.reshape(0, 3)
    if points.ndim != 2 or points.shape[1] != 3:
        raise ValueError(f"{name} must have shape (N, 3) in mm, got {points.shape}")
    return points


@dataclass
class Scene:
    """What a plot shows. Coordinates in mm; non-finite rows are skipped (a NaN row breaks a polyline).

    path:           (N, 3) the sampled TCP path, drawn as a polyline; may be empty.
    control_points: (M, 3) drawn as one-cell markers.
    control_ok:     (M,) bool, green when True, red when False; None means all reachable.
    arm:            (K, 3) joint positions from the base to the TCP (stick figure), or None.
    ghosts:         (G, 2, 3) start and end of each ghost-gripper stroke (see ``ghost_strokes``), or None.
    tcp:            (3,) the current TCP, or None.
    labels:         M names drawn right of their control point where the cells are free, or None.
    obstacles:      (B, 2, 3) boxes, each [[x, y, z min], [x, y, z max]], outlined in every view, or None.
    table:          draw the table top (z = 0) as a line in the front and side views.
    """

    path: np.ndarray = field(default_factory=lambda: np.empty((0, 3)))
    control_points: np.ndarray = field(default_factory=lambda: np.empty((0, 3)))
    control_ok: np.ndarray | None = None
    arm: np.ndarray | None = None
    ghosts: np.ndarray | None = None
    tcp: np.ndarray | None = None
    labels: Sequence[str] | None = None
    obstacles: np.ndarray | None = None
    table: bool = False

    def __post_init__(self) -> None:
        self.path = _as_points(self.path, "path")
        self.control_points = _as_points(self.control_points, "control_points")
        count = len(self.control_points)
        self.control_ok = (
            np.ones(count, dtype=bool) if self.control_ok is None else np.asarray(self.control_ok, dtype=bool)
        )
        if self.control_ok.shape != (count,):
            raise ValueError(f"control_ok must have shape ({count},), got {self.control_ok.shape}")
        if self.arm is not None:
            self.arm = _as_points(self.arm, "arm")
        if self.ghosts is not None:
            self.ghosts = np.asarray(self.ghosts, dtype=float)
            if self.ghosts.size == 0:
                self.ghosts = self.ghosts.reshape(0, 2, 3)
            if self.ghosts.ndim != 3 or self.ghosts.shape[1:] != (2, 3):
                raise ValueError(f"ghosts must have shape (G, 2, 3) in mm, got {self.ghosts.shape}")
        if self.tcp is not None:
            self.tcp = np.asarray(self.tcp, dtype=float)
            if self.tcp.shape != (3,):
                raise ValueError(f"tcp must have shape (3,) in mm, got {self.tcp.shape}")
        if self.labels is not None and len(self.labels) != count:
            raise ValueError(f"labels must name the {count} control points, got {len(self.labels)}")
        if self.obstacles is not None:
            self.obstacles = np.asarray(self.obstacles, dtype=float)
            if self.obstacles.size == 0:
                self.obstacles = self.obstacles.reshape(0, 2, 3)
            if self.obstacles.ndim != 3 or self.obstacles.shape[1:] != (2, 3):
                raise ValueError(f"obstacles must have shape (B, 2, 3) in mm, got {self.obstacles.shape}")

    def _point_sets(self) -> list[np.ndarray]:
        """Every (n, 3) mm array the plot draws."""
        sets = [self.path, self.control_points]
        if self.arm is not None:
            sets.append(self.arm)
        if self.ghosts is not None:
            sets.append(self.ghosts.reshape(-1, 3))
        if self.tcp is not None:
            sets.append(self.tcp[None, :])
        if self.obstacles is not None:
            sets.append(self.obstacles.reshape(-1, 3))
        return sets


def ghost_strokes(poses: np.ndarray, length_mm: float = 40.0) -> np.ndarray:
    """The gripper body at each pose, as a stroke ending at the TCP.

    poses: (M, 5) [x, y, z mm, pitch deg, roll deg]. A 5-axis arm points its gripper in the vertical plane
    through the base axis: direction = (cos p·cos θ1, cos p·sin θ1, sin p) with θ1 = atan2(y, x), so pitch 0
    points away from the base and -90 straight down. Returns (M, 2, 3) mm: [tcp - length·direction, tcp].
    """
    poses = np.asarray(poses, dtype=float).reshape(-1, 5)
    tcp = poses[:, :3]
    base_angle = np.arctan2(tcp[:, 1], tcp[:, 0])
    pitch = np.radians(poses[:, 3])
    direction = np.stack(
        [np.cos(pitch) * np.cos(base_angle), np.cos(pitch) * np.sin(base_angle), np.sin(pitch)], axis=1
    )
    return np.stack([tcp - length_mm * direction, tcp], axis=1)


def _finite_extremes(points: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """(3,) min and (3,) max over the finite rows of (n, 3) points, or None when there are none."""
    # column by column: numpy reduces a long (n, 3) array along axis 0 many times slower
    low = np.array([points[:, axis].min() for axis in range(3)])
    high = np.array([points[:, axis].max() for axis in range(3)])
    if not (np.isfinite(low).all() and np.isfinite(high).all()):
        # fmin/fmax pass over NaN, the rows that break a path, without copying the array.
        low = np.array([np.fmin.reduce(points[:, axis]) for axis in range(3)])
        high = np.array([np.fmax.reduce(points[:, axis]) for axis in range(3)])
    if np.isfinite(low).all() and np.isfinite(high).all():
        return low, high
    finite = points[np.isfinite(points).all(axis=1)]
    return (finite.min(axis=0), finite.max(axis=0)) if len(finite) else None


def scene_bounds(scene: Scene, padding: float = 0.05, minimum_span_mm: float = 10.0) -> np.ndarray:
    """A (2, 3) mm box [[x, y, z min], [x, y, z max]] holding every finite point of the scene.

    Each side is padded by ``padding`` × the largest span (the same mm on every axis) and every span is at
    least ``minimum_span_mm``. One box serves all three views: pass it as ``bounds`` to keep the scale still
    while only the arm moves. An empty scene gets a box of ``minimum_span_mm`` around the origin.
    """
    extremes = [_finite_extremes(points) for points in scene._point_sets() if len(points)]
    extremes = [pair for pair in extremes if pair is not None]
    if not extremes:
        return np.array([[-0.5, -0.5, -0.5], [0.5, 0.5, 0.5]]) * minimum_span_mm
    low = np.min([pair[0] for pair in extremes], axis=0)
    high = np.max([pair[1] for pair in extremes], axis=0)
    centre = (low + high) / 2
    half = np.maximum((high - low) / 2, minimum_span_mm / 2) + padding * (high - low).max()
    return np.stack([centre - half, centre + half])


def braille_cells(pixels: np.ndarray) -> np.ndarray:
    """Pack a (4·rows, 2·cols) bool dot grid into (rows, cols) uint32 braille bit patterns (0 = no dots).

    Add ``BRAILLE_BASE`` to a non-zero pattern to get its character.
    """
    rows, cols = pixels.shape[0] // 4, pixels.shape[1] // 2
    blocks = pixels[: rows * 4, : cols * 2].reshape(rows, 4, cols, 2)
    return np.einsum("rich,ih->rc", blocks.astype(np.uint32), BRAILLE_DOT_BITS)


def _clip_to_rectangle(
    start: np.ndarray, delta: np.ndarray, width: float, height: float
) -> tuple[np.ndarray, np.ndarray]:
    """Liang–Barsky: the parameter range [enter, exit] of each segment start + t·delta inside the rectangle.

    start, delta: (S, 2) pixels. The segment is invisible where enter > exit.
    """
    enter = np.zeros(len(start))
    leave = np.ones(len(start))
    for axis, limit in ((0, width), (1, height)):
        origin, step = start[:, axis], delta[:, axis]
        parallel = step == 0
        with np.errstate(divide="ignore", invalid="ignore"):
            at_low, at_high = -origin / step, (limit - origin) / step
        inside = (origin >= 0) & (origin <= limit)
        near = np.where(parallel, np.where(inside, -np.inf, np.inf), np.minimum(at_low, at_high))
        far = np.where(parallel, np.where(inside, np.inf, -np.inf), np.maximum(at_low, at_high))
        enter, leave = np.maximum(enter, near), np.minimum(leave, far)
    return enter, leave


def _interpolated_dots(start: np.ndarray, delta: np.ndarray, steps: np.ndarray) -> np.ndarray:
    """The dots strictly inside each segment start + t·delta, at t = k / steps: (D, 2) pixels.

    start, delta: (S, 2) pixels; steps: (S,) int >= 1, at least the segment's length in pixels on either
    axis, so that neighbouring dots are at most a pixel apart.
    """
    inner = steps - 1
    segment = np.repeat(np.arange(len(steps)), inner)
    first_dot = np.cumsum(inner) - inner
    index_in_segment = np.arange(len(segment)) - first_dot[segment] + 1
    fraction = index_in_segment / steps[segment]
    return start[segment] + delta[segment] * fraction[:, None]


def _batches(dot_counts: np.ndarray) -> list[slice]:
    """Contiguous slices of segments holding about ``_MAX_DOTS_PER_BATCH`` interpolated dots each.

    A segment is clipped to the grid, so it holds at most width + height dots and no batch grows much past
    the cap.
    """
    batch_of_segment = (np.cumsum(dot_counts) - dot_counts) // _MAX_DOTS_PER_BATCH
    edges = [0, *(np.flatnonzero(np.diff(batch_of_segment)) + 1).tolist(), len(dot_counts)]
    return [slice(start, end) for start, end in zip(edges[:-1], edges[1:], strict=True)]


def rasterise_polyline(points: np.ndarray, width_px: int, height_px: int) -> np.ndarray:
    """The (height_px, width_px) bool grid of pixels a polyline crosses.

    points: (N, 2) [column, row] in continuous pixel coordinates (pixel (c, r) covers [c, c+1) × [r, r+1));
    rows grow downward. A non-finite row breaks the line; parts outside the grid are clipped. Consecutive
    dots along a segment are at most one pixel apart on either axis, so lines have no gaps.
    """
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    grid = _padded_grid(width_px, height_px)
    for chunk in _overlapping_chunks(len(points)):
        _draw_polyline(grid, points[chunk, 0], points[chunk, 1])
    return _without_padding(grid)


def _padded_grid(width_px: int, height_px: int) -> np.ndarray:
    """A (height_px + 1, width_px + 1) bool grid: the spare row and column catch dots on the far edges."""
    return np.zeros((height_px + 1, width_px + 1), dtype=bool)


def _without_padding(grid: np.ndarray) -> np.ndarray:
    """Fold the spare row and column of a padded grid into the last ones: (height_px, width_px) bool."""
    grid[:, -2] |= grid[:, -1]
    grid[-2] |= grid[-1]
    return np.ascontiguousarray(grid[:-1, :-1])


def _overlapping_chunks(count: int) -> list[slice]:
    """Slices of ``_CHUNK_SAMPLES`` + 1 samples, each sharing its last sample with the next chunk's first.

    Working chunk by chunk keeps the temporaries in cache, which is several times faster than whole-array
    passes over a million samples.
    """
    return [slice(start, start + _CHUNK_SAMPLES + 1) for start in range(0, max(count - 1, 1), _CHUNK_SAMPLES)]


def _draw_polyline(grid: np.ndarray, x: np.ndarray, y: np.ndarray) -> None:
    """Set the pixels of a padded grid that a polyline through (N,) columns x and (N,) rows y crosses."""
    height_px, width_px = grid.shape[0] - 1, grid.shape[1] - 1
    # four reductions settle the usual case (NaN fails them too) without a per-sample mask
    everything_inside = len(x) > 0 and x.min() >= 0 and y.min() >= 0 and x.max() <= width_px and y.max() <= height_px
    if everything_inside:
        inside = None
        columns, rows = x.astype(np.int32), y.astype(np.int32)
    else:
        inside = (x >= 0) & (x <= width_px) & (y >= 0) & (y <= height_px)  # False for NaN
        columns = np.where(inside, x, 0).astype(np.int32)
        rows = np.where(inside, y, 0).astype(np.int32)
    flat = rows * (width_px + 1)
    flat += columns
    grid.ravel()[flat if inside is None else flat[inside]] = True

    # only a segment whose end pixels are not neighbours needs dots in between
    gap = _not_neighbours(columns) | _not_neighbours(rows)
    if inside is not None:
        both_inside = inside[:-1] & inside[1:]
        gap &= both_inside
    long_inside = np.flatnonzero(gap)
    starts = [np.stack([x[long_inside], y[long_inside]], axis=1)]
    deltas = [np.stack([x[long_inside + 1], y[long_inside + 1]], axis=1) - starts[0]]

    if inside is not None:
        crossing = np.flatnonzero(~both_inside)
        origin = np.stack([x[crossing], y[crossing]], axis=1)
        delta = np.stack([x[crossing + 1], y[crossing + 1]], axis=1) - origin
        finite = np.isfinite(origin).all(axis=1) & np.isfinite(delta).all(axis=1)
        origin, delta = origin[finite], delta[finite]
        enter, leave = _clip_to_rectangle(origin, delta, width_px, height_px)
        visible = enter <= leave
        clipped_start = origin[visible] + delta[visible] * enter[visible, None]
        clipped_end = origin[visible] + delta[visible] * leave[visible, None]
        for end in (clipped_start, clipped_end):
            _set_pixels(grid, end[:, 0], end[:, 1])
        starts.append(clipped_start)
        deltas.append(clipped_end - clipped_start)

    start, delta = np.concatenate(starts), np.concatenate(deltas)
    steps = np.maximum(np.ceil(np.abs(delta).max(axis=1, initial=0)), 1).astype(np.int64)
    for batch in _batches(steps - 1):
        dots = _interpolated_dots(start[batch], delta[batch], steps[batch])
        _set_pixels(grid, dots[:, 0], dots[:, 1])


def _not_neighbours(pixel: np.ndarray) -> np.ndarray:
    """(N-1,) True where consecutive (N,) int32 pixel coordinates differ by more than one."""
    step = np.diff(pixel)
    step += 1
    return step.view(np.uint32) > 2  # -1, 0 and 1 map to 0..2; everything else wraps above


def _set_pixels(grid: np.ndarray, x: np.ndarray, y: np.ndarray) -> None:
    """Set the pixels of a padded grid under (D,) dots at columns x, rows y in [0, width] × [0, height]."""
    # truncation is floor here: coordinates are >= 0, give or take rounding
    grid[y.astype(np.intp), x.astype(np.intp)] = True


@dataclass(frozen=True)
class _Projection:
    """Maps mm in one view to continuous pixel coordinates, with the same mm per pixel on both axes."""

    horizontal_axis: int
    vertical_axis: int
    left_mm: float
    top_mm: float
    mm_per_pixel: float

    @classmethod
    def fit(cls, view: str, bounds: np.ndarray, width_px: int, height_px: int) -> _Projection:
        h_axis, v_axis = _VIEW_AXES[view]
        low, high = bounds
        h_span, v_span = high[h_axis] - low[h_axis], high[v_axis] - low[v_axis]
        mm_per_pixel = max(h_span / width_px, v_span / height_px)
        if not np.isfinite(mm_per_pixel) or mm_per_pixel <= 0:
            mm_per_pixel = 1.0
        h_centre, v_centre = (low[h_axis] + high[h_axis]) / 2, (low[v_axis] + high[v_axis]) / 2
        return cls(
            h_axis,
            v_axis,
            left_mm=h_centre - width_px * mm_per_pixel / 2,
            top_mm=v_centre + height_px * mm_per_pixel / 2,
            mm_per_pixel=mm_per_pixel,
        )

    def to_pixels(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(N, 3) mm -> (N,) columns and (N,) rows in continuous pixel coordinates."""
        scale = 1.0 / self.mm_per_pixel
        columns = points[:, self.horizontal_axis] - self.left_mm
        columns *= scale
        rows = self.top_mm - points[:, self.vertical_axis]
        rows *= scale
        return columns, rows

    def to_cells(self, points: np.ndarray, cols: int, rows: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(N, 3) mm -> (cell row, cell column, visible), each (N,), for one-cell markers."""
        x, y = self.to_pixels(points)
        visible = (x >= 0) & (x <= 2 * cols) & (y >= 0) & (y <= 4 * rows)  # False for NaN
        cell_col = np.minimum(np.where(visible, x, 0).astype(np.intp) // 2, cols - 1)
        cell_row = np.minimum(np.where(visible, y, 0).astype(np.intp) // 4, rows - 1)
        return cell_row, cell_col, visible


def _nice_ticks(low: float, high: float, max_count: int) -> tuple[np.ndarray, float]:
    """Round tick values (steps of 1, 2 or 5 × 10^k mm) inside [low, high], and the step."""
    raw_step = (high - low) / max(max_count, 1)
    magnitude = 10.0 ** np.floor(np.log10(raw_step))
    step = next(m * magnitude for m in (1, 2, 5, 10) if m * magnitude >= raw_step * (1 - 1e-9))
    first = np.ceil(low / step) * step
    return np.arange(first, high + step * 1e-9, step), step


def _format_mm(value: float, step: float) -> str:
    """A tick value with as many decimals as its step needs, and no '-0'."""
    decimals = max(0, int(-np.floor(np.log10(step)))) if step < 1 else 0
    text = f"{value:.{decimals}f}"
    return "0" if float(text) == 0 else text


def _validate_size(width: int, height: int) -> None:
    if width < MIN_WIDTH:
        raise ValueError(f"width must be at least {MIN_WIDTH} cells, got {width}")
    if height < MIN_HEIGHT:
        raise ValueError(f"height must be at least {MIN_HEIGHT} cells, got {height}")


def _validate_view(view: str) -> None:
    if view not in _VIEW_AXES:
        raise ValueError(f"unknown view {view!r}; expected top, front or side")


def _validated_bounds(bounds: np.ndarray) -> np.ndarray:
    box = np.asarray(bounds, dtype=float)
    if box.shape != (2, 3) or not np.isfinite(box).all() or (box[0] > box[1]).any():
        raise ValueError(f"bounds must be a finite (2, 3) mm box [[x, y, z min], [x, y, z max]], got {bounds!r}")
    return box


def render_view(scene: Scene, view: str, width: int, height: int, bounds: np.ndarray | None = None) -> Text:
    """One view as exactly ``height`` lines of exactly ``width`` cells, axes and title included.

    view: "top" (x right, y up), "front" (x right, z up) or "side" (y right, z up).
    width >= 10, height >= 4 terminal cells, else ValueError naming the argument.
    bounds: (2, 3) mm box from ``scene_bounds``; None fits the scene. 1 mm is the same on both axes.
    Layout: title line, plot rows with the vertical ticks on the left, axis line, horizontal tick labels.
    """
    _validate_view(view)
    _validate_size(width, height)
    box = scene_bounds(scene) if bounds is None else _validated_bounds(bounds)
    plot_rows = height - 3
    h_name, v_name = (_AXIS_NAMES[axis] for axis in _VIEW_AXES[view])

    # the gutter holds the vertical tick labels, whose values depend on the scale, which depends on the
    # gutter: widen until the labels fit (the gutter only grows, so this settles in a step or two)
    label_width = 0
    while True:
        plot_cols = width - label_width - 1
        projection = _Projection.fit(view, box, 2 * plot_cols, 4 * plot_rows)
        v_labels = _vertical_labels(projection, plot_rows)
        needed = max((len(label) for label in v_labels.values()), default=0)
        if needed <= label_width or width - needed - 1 < _MIN_PLOT_COLUMNS:
            break
        label_width = needed
    glyphs, styles = _plot_cells(scene, projection, plot_cols, plot_rows)

    text = Text(no_wrap=True, overflow="crop")
    text.append(_title_line(f"{view} ({h_name}–{v_name})", f"{v_name} mm", width), style=TITLE_STYLE)
    for row in range(plot_rows):
        label = v_labels.get(row, "")
        fits = 0 < len(label) <= label_width
        text.append("\n")
        text.append(label.rjust(label_width) if fits else " " * label_width)
        text.append("┤" if fits else "│", style=AXIS_STYLE)
        _append_cells(text, glyphs[row], styles[row])

    axis, labels = _horizontal_axis(projection, plot_cols, label_width, width, f"{h_name} mm")
    text.append("\n")
    text.append(axis, style=AXIS_STYLE)
    text.append("\n")
    text.append(labels)
    return text


def _vertical_labels(projection: _Projection, plot_rows: int) -> dict[int, str]:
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
    projection: _Projection, plot_cols: int, label_width: int, width: int, axis_name: str
) -> tuple[str, str]:
    """The axis line with tick marks, and the tick labels with the axis name at the right end."""
    left = projection.left_mm
    right = left + 2 * plot_cols * projection.mm_per_pixel
    ticks, step = _nice_ticks(left, right, max(1, plot_cols // 8))
    axis = list(" " * label_width + "└" + "─" * plot_cols)
    labels = list(" " * (width - len(axis_name)) + axis_name)
    label_limit = width - len(axis_name) - 1  # keep a blank before the axis name
    next_free = 0
    for value in ticks:
        col = int((value - left) / projection.mm_per_pixel) // 2
        if not 0 <= col < plot_cols:
            continue
        cell = label_width + 1 + col
        axis[cell] = "┬"
        label = _format_mm(value, step)
        start = min(max(cell - len(label) // 2, 0), width - len(label))
        if start >= next_free and start + len(label) <= label_limit:
            labels[start : start + len(label)] = label
            next_free = start + len(label) + 1
    return "".join(axis), "".join(labels)


def _plot_cells(scene: Scene, projection: _Projection, cols: int, rows: int) -> tuple[np.ndarray, np.ndarray]:
    """(rows, cols) uint32 code points and (rows, cols) indexes into ``_STYLES`` for the plot area."""
    width_px, height_px = 2 * cols, 4 * rows
    ghost_polyline = None
    if scene.ghosts is not None:
        # a NaN row after each stroke keeps the strokes apart in one polyline
        gaps = np.full((len(scene.ghosts), 1, 3), np.nan)
        ghost_polyline = np.concatenate([scene.ghosts, gaps], axis=1).reshape(-1, 3)

    bits = np.zeros((rows, cols), dtype=np.uint32)
    styles = np.zeros((rows, cols), dtype=np.int8)
    layers = (*_world_layers(scene, projection, cols), (_PATH, scene.path), (_GHOST, ghost_polyline), (_ARM, scene.arm))
    for style, points in layers:
        if points is None or len(points) == 0:
            continue
        grid = _padded_grid(width_px, height_px)
        for chunk in _overlapping_chunks(len(points)):
            _draw_polyline(grid, *projection.to_pixels(points[chunk]))
        layer = braille_cells(_without_padding(grid))
        bits |= layer
        styles[layer != 0] = style
    glyphs = np.where(bits == 0, ord(" "), BRAILLE_BASE + bits).astype(np.uint32)

    cell_row, cell_col, visible = projection.to_cells(scene.control_points, cols, rows)
    # unreachable points go last so that they win a shared cell
    for want_ok, style in ((True, _OK), (False, _NOT_OK)):
        chosen = visible & (scene.control_ok == want_ok)
        glyphs[cell_row[chosen], cell_col[chosen]] = ord(CONTROL_POINT_GLYPH)
        styles[cell_row[chosen], cell_col[chosen]] = style

    if scene.labels is not None:
        # a handful of control points: a loop over them is cheap, and each label must see the ones before
        for name, row, col, seen, ok in zip(scene.labels, cell_row, cell_col, visible, scene.control_ok, strict=True):
            cells = slice(col + 1, col + 1 + len(name))
            if seen and name and col + len(name) < cols and (glyphs[row, cells] == ord(" ")).all():
                glyphs[row, cells] = [ord(c) for c in name]
                styles[row, cells] = _OK if ok else _NOT_OK

    if scene.tcp is not None:
        row, col, seen = projection.to_cells(scene.tcp[None, :], cols, rows)
        if seen[0]:
            glyphs[row[0], col[0]] = ord(TCP_GLYPH)
            styles[row[0], col[0]] = _TCP
    return glyphs, styles


def _world_layers(scene: Scene, projection: _Projection, cols: int) -> list[tuple[int, np.ndarray]]:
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


def _append_cells(text: Text, glyphs: np.ndarray, styles: np.ndarray) -> None:
    """Append one plot row, one style run per group of equally styled cells."""
    line = glyphs.astype("<u4").tobytes().decode("utf-32-le")
    # a blank looks the same in any colour: it joins the run before it, so a row has few runs
    drawn = glyphs != ord(" ")
    styles = styles[np.maximum.accumulate(np.where(drawn, np.arange(len(glyphs)), 0))]
    run_starts = [0, *(np.flatnonzero(np.diff(styles)) + 1).tolist(), len(line)]
    for start, end in zip(run_starts[:-1], run_starts[1:], strict=True):
        text.append(line[start:end], style=_STYLES[styles[start]])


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
    Side by side (two blank columns between views) unless ``stacked``, which splits the height instead;
    each view must still be at least 10 × 4 cells.
    """
    if isinstance(views, str):
        views = VIEWS if views == "all" else (views,)
    if not views:
        raise ValueError("views must name at least one view")
    for view in views:
        _validate_view(view)
    box = scene_bounds(scene) if bounds is None else _validated_bounds(bounds)
    count = len(views)
    if stacked:
        heights = [height // count + (i < height % count) for i in range(count)]
        parts = [render_view(scene, v, width, h, box) for v, h in zip(views, heights, strict=True)]
        return Text("\n", no_wrap=True, overflow="crop").join(parts)

    gap = 2
    usable = width - gap * (count - 1)
    widths = [usable // count + (i < usable % count) for i in range(count)]
    columns = [
        render_view(scene, v, w, height, box).split("\n", allow_blank=True) for v, w in zip(views, widths, strict=True)
    ]
    text = Text(no_wrap=True, overflow="crop")
    for row in range(height):
        if row:
            text.append("\n")
        for index, column in enumerate(columns):
            if index:
                text.append(" " * gap)
            text.append_text(column[row])
    return text

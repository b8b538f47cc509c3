"""Rasterising polylines onto a braille dot grid with numpy (the drawing half of :mod:`plot`).

A grid of ``2 * cols`` × ``4 * rows`` pixels packs into braille cells of 2 × 4 dots. A million samples cost
a few array operations: samples are never dropped, the pixel grid itself decimates them.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

# bit of each dot in a braille cell, indexed [row within cell, column within cell]
BRAILLE_DOT_BITS = np.array([[0x01, 0x08], [0x02, 0x10], [0x04, 0x20], [0x40, 0x80]], dtype=np.uint32)
BRAILLE_BASE = 0x2800

# caps the interpolated dots held at once, so pathological input (a million full-width jumps) stays bounded
_MAX_DOTS_PER_BATCH = 1 << 22
_CHUNK_SAMPLES = 1 << 16


def braille_cells(pixels: np.ndarray) -> np.ndarray:
    """Pack a (4·rows, 2·cols) bool dot grid into (rows, cols) uint32 braille bit patterns (0 = no dots).

    Add ``BRAILLE_BASE`` to a non-zero pattern to get its character.
    """
    rows, cols = pixels.shape[0] // 4, pixels.shape[1] // 2
    blocks = np.ascontiguousarray(pixels[: rows * 4, : cols * 2], dtype=bool).reshape(rows, 4, cols, 2).view(np.uint8)
    cells = np.zeros((rows, cols), dtype=np.uint8)
    for (row, col), bit in np.ndenumerate(BRAILLE_DOT_BITS):  # eight dots: eight whole-grid operations
        cells |= blocks[:, row, :, col] * np.uint8(bit)
    return cells.astype(np.uint32)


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


def polyline_cells(
    points: np.ndarray, to_pixels: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]], cols: int, rows: int
) -> np.ndarray:
    """(rows, cols) braille bit patterns of the polyline through ``points``, mapped chunk by chunk by
    ``to_pixels`` ((n, k) -> (n,) columns, (n,) rows in pixels), which keeps the temporaries in cache."""
    grid = _padded_grid(2 * cols, 4 * rows)
    for chunk in _overlapping_chunks(len(points)):
        _draw_polyline(grid, *to_pixels(points[chunk]))
    return braille_cells(_without_padding(grid))

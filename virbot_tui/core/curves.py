"""Curves: the paper's Catmull-Rom spline with tension, straight lines, and angle unwrapping (SPEC §2).

:class:`CurveSampler` is the core's one evaluator of sampled cubic segments: :func:`catmull_rom` and the
planner both sample through it, so a curve's samples are the same bits wherever they are asked for.
"""

from __future__ import annotations

from collections.abc import Sequence
from contextlib import nullcontext

import numpy as np

from .arrays import check_range, real_array, real_scalar, show
from .parallel import for_row_ranges

MAX_GRANULARITY = 100_000
# Samples one matrix product yields: its rows and the copies out of it stay in a core's L1 and L2 caches.
TILE_SAMPLES = 8192


def catmull_rom_matrix(tension: float) -> np.ndarray:
    """The paper's basis matrix M (4, 4): p(u) = [1 u u² u³] · M · [p(i-2), p(i-1), p(i), p(i+1)]ᵀ."""
    t = float(tension)
    return np.array(
        [
            [0.0, 1.0, 0.0, 0.0],
            [-t, 0.0, t, 0.0],
            [2.0 * t, t - 3.0, 3.0 - 2.0 * t, -t],
            [-t, 2.0 - t, t - 2.0, t],
        ]
    )


def catmull_rom_coefficients(points: np.ndarray, tension: float = 0.5) -> np.ndarray:
    """Polynomial coefficients of every segment: ``(n, d)`` points -> ``(n-1, 4, d)``.

    Segment k runs from point k (u = 0) to point k+1 (u = 1); its row j is the coefficient of u**j. The first
    and last point are repeated so that the curve passes through every point. Coefficients too large for a
    float come out infinite, without a warning (:func:`catmull_rom` refuses them).
    """
    p = _validate_points(points)
    matrix = catmull_rom_matrix(_validate_tension(tension))
    padded = np.concatenate([p[:1], p, p[-1:]])
    # groups[k] = padded[k : k+4], i.e. p(i-2), p(i-1), p(i), p(i+1) for the segment from p(i-1) to p(i).
    groups = np.lib.stride_tricks.sliding_window_view(padded, 4, axis=0)  # (n-1, d, 4)
    with np.errstate(over="ignore", invalid="ignore"):
        return np.einsum("jk,sdk->sjd", matrix, groups)


def powers(granularity: int) -> np.ndarray:
    """``(g, 4)``: [1, u, u², u³] at u = k/g for k = 0 … g-1."""
    u = np.arange(granularity) / granularity
    return u[:, None] ** np.arange(4)


class CurveSampler:
    """The samples of cubic segments at u = j/g, j = 0 … g-1, evaluated in fixed tiles.

    ``coefficients`` ``(s, 4, d)`` as :func:`catmull_rom_coefficients` gives them; sample k, for
    0 <= k < ``count`` = s·g, lies at u = (k mod g)/g of segment k // g (the curve's end, u = 1 of the last
    segment, is not one of them). A tile is a fixed piece of that range — TILE_SAMPLES // g whole segments
    when g <= TILE_SAMPLES, else TILE_SAMPLES samples of one segment — computed as one matrix product per
    dimension, so a sample has the same bits whichever range asks for it and however a job is split.
    """

    def __init__(self, coefficients: np.ndarray, granularity: int) -> None:
        segments, _, dimensions = coefficients.shape
        self.granularity = granularity
        self.count = segments * granularity
        self.dimensions = dimensions
        self._segments = segments
        self._coefficients_t = [np.ascontiguousarray(coefficients[:, :, k]) for k in range(dimensions)]
        self._powers_t = np.ascontiguousarray(powers(granularity).T)  # (4, g)
        self._finite = bool(np.isfinite(coefficients).all())

    def sample(self, first: int, stop: int, columns: Sequence[np.ndarray]) -> None:
        """Write samples ``first`` … ``stop - 1`` into ``columns``: one writable 1-D float64 array (any
        stride) of ``stop - first`` values per dimension, e.g. ``out[:, k]`` of a row-major ``(n, d)`` array
        or rows of a column-major one. Safe to call from several threads at once on disjoint columns."""
        if not 0 <= first <= stop <= self.count or len(columns) != self.dimensions:
            raise ValueError(
                f"samples {first} … {stop} into {len(columns)} columns: the curve has {self.count} samples "
                f"of {self.dimensions} dimensions"
            )
        scratch = np.empty(min(TILE_SAMPLES, self.count) or 1)
        with nullcontext() if self._finite else np.errstate(all="ignore"):  # infinite coefficients: NaN, quietly
            for s0, s1, j0, j1 in self._tiles(first, stop):
                start = s0 * self.granularity + j0
                lo, hi = max(first, start), min(stop, (s1 - 1) * self.granularity + j1)
                product = scratch[: (s1 - s0) * (j1 - j0)]
                for column, coefficients_t in zip(columns, self._coefficients_t, strict=True):
                    np.matmul(coefficients_t[s0:s1], self._powers_t[:, j0:j1], out=product.reshape(s1 - s0, -1))
                    column[lo - first : hi - first] = product[lo - start : hi - start]

    def _tiles(self, first: int, stop: int) -> list[tuple[int, int, int, int]]:
        """The tiles holding samples first … stop-1: (first segment, stop segment, first u step, stop u step)."""
        if stop <= first:
            return []
        g, segments = self.granularity, self._segments
        if g <= TILE_SAMPLES:
            per_tile = TILE_SAMPLES // g
            tiles = range(first // (per_tile * g), (stop - 1) // (per_tile * g) + 1)
            return [(t * per_tile, min((t + 1) * per_tile, segments), 0, g) for t in tiles]
        per_segment = -(-g // TILE_SAMPLES)

        def tile_of(k: int) -> int:
            return (k // g) * per_segment + (k % g) // TILE_SAMPLES

        return [
            (t // per_segment, t // per_segment + 1, piece * TILE_SAMPLES, min((piece + 1) * TILE_SAMPLES, g))
            for t in range(tile_of(first), tile_of(stop - 1) + 1)
            for piece in (t % per_segment,)
        ]


def catmull_rom(points: np.ndarray, granularity: int = 50, tension: float = 0.5) -> np.ndarray:
    """Catmull-Rom samples through every point.

    ``(n, d)`` finite points (n >= 2, any d, any unit) -> ``((n-1)*g + 1, d)`` samples at u = k/g of each
    segment, row-major (C-contiguous), the last sample exactly the last point. Angles should be unwrapped
    first (see :func:`unwrap_degrees`). Bad arguments, and points and tension whose curve would overflow a
    float, raise ValueError.
    """
    g = validate_granularity(granularity)
    p = _validate_points(points)
    coefficients = catmull_rom_coefficients(p, tension)
    with np.errstate(over="ignore", invalid="ignore"):
        # |p(u)| <= Σ|c_j| for 0 <= u <= 1: when these sums are finite no sample can overflow.
        largest = np.abs(coefficients).sum(axis=1)
    if not np.isfinite(largest).all():
        segment = int(np.argwhere(~np.isfinite(largest))[0][0])
        raise ValueError(
            f"points and tension {show(tension)} make a curve too large for float64 between points {segment} "
            f"and {segment + 1} (points up to {np.abs(p).max():g})"
        )
    sampler = CurveSampler(coefficients, g)
    out = np.empty((sampler.count + 1, p.shape[1]))
    columns = [out[:-1, k] for k in range(p.shape[1])]
    for_row_ranges(sampler.count, lambda a, b: sampler.sample(a, b, [column[a:b] for column in columns]))
    out[-1] = p[-1]
    return out


def line(start: np.ndarray, end: np.ndarray, granularity: int) -> np.ndarray:
    """A straight line: ``(d,)`` start and end -> ``(g + 1, d)`` evenly spaced samples, both ends included."""
    g = validate_granularity(granularity)
    ends = []
    for name, value in (("start", start), ("end", end)):
        a = real_array(value, name)
        if a.ndim != 1 or len(a) == 0:
            raise ValueError(f"{name} must have shape (d,), got {a.shape}")
        check_range(a, name, largest=None)
        ends.append(a)
    if ends[0].shape != ends[1].shape:
        raise ValueError(f"start and end must have the same shape, got {ends[0].shape} and {ends[1].shape}")
    with np.errstate(over="ignore"):
        delta = ends[1] - ends[0]
    if not np.isfinite(delta).all():
        k = int(np.argmax(~np.isfinite(delta)))
        raise ValueError(f"start and end are too far apart for float64 at index {k}: {ends[0][k]:g} to {ends[1][k]:g}")
    u = np.arange(g + 1) / g
    out = ends[0] + u[:, None] * delta
    out[-1] = ends[1]
    return out


def unwrap_degrees(angles: np.ndarray, axis: int = 0) -> np.ndarray:
    """Remove the 360° jumps of a sequence of angles in degrees: 170, -170 becomes 170, 190.

    ``angles`` of any shape with at least one dimension, each finite and within ±1e9°; ``axis`` the one
    along which they follow each other.
    """
    a = real_array(angles, "angles")
    if a.ndim == 0:
        raise ValueError("angles must be a sequence (at least one dimension), got a single number")
    if isinstance(axis, (bool, np.bool_)) or not isinstance(axis, (int, np.integer)) or not -a.ndim <= axis < a.ndim:
        raise ValueError(f"axis must be an integer from {-a.ndim} to {a.ndim - 1}, got {show(axis)}")
    check_range(a, "angles", unit="°")
    return np.unwrap(a, axis=int(axis), period=360.0)


def validate_granularity(granularity: int) -> int:
    if isinstance(granularity, (bool, np.bool_)) or not isinstance(granularity, (int, np.integer)):
        raise ValueError(f"granularity must be an integer from 1 to {MAX_GRANULARITY}, got {show(granularity)}")
    if not 1 <= granularity <= MAX_GRANULARITY:
        raise ValueError(f"granularity must be an integer from 1 to {MAX_GRANULARITY}, got {show(granularity)}")
    return int(granularity)


def _validate_tension(tension: float) -> float:
    return real_scalar(tension, "tension")


def _validate_points(points: np.ndarray) -> np.ndarray:
    p = real_array(points, "points")
    if p.ndim != 2 or p.shape[1] < 1:
        raise ValueError(f"points must have shape (n, d), got {p.shape}")
    if len(p) < 2:
        raise ValueError(f"points needs at least 2 points, got {len(p)}")
    check_range(p, "points", largest=None)
    return p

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
# Samples one matrix product yields (measured here: 32768 beat 8192 and 16384 by a quarter, the products
# being more efficient, and the tile still sits in a core's L2 cache).
TILE_SAMPLES = 32_768
# Samples of a segment that share one row of powers: the powers matrix, 4·d × L·d, stays under 1 MB.
PIECE_SAMPLES = 1024
GROUP_DIMENSIONS = 5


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
    segment, is not one of them).

    A segment is sampled in pieces of at most PIECE_SAMPLES samples (the whole segment when g is no larger),
    each piece's polynomial shifted to start at the piece's first u, so that every piece shares one row of
    powers. A tile is a fixed run of pieces — whole segments, or pieces of one long segment — of about
    TILE_SAMPLES samples, computed as one matrix product (pieces × 4·d) @ (4·d × L·d) with the Kronecker
    product of the powers and the identity: it yields the tile's samples row by row, (sample, dimension) in
    C order, at full BLAS speed. Up to GROUP_DIMENSIONS dimensions share a product (its cost grows with their
    number). A sample therefore has the same bits whichever range asks for it, however a job is split.
    """

    def __init__(self, coefficients: np.ndarray, granularity: int) -> None:
        segments, _, dimensions = coefficients.shape
        g = granularity
        self.granularity = g
        self.count = segments * g
        self.dimensions = dimensions
        self._finite = bool(np.isfinite(coefficients).all())
        pieces = -(-g // PIECE_SAMPLES)
        length = -(-g // pieces)  # samples of a piece; the last piece of a segment may be shorter
        self._pieces, self._length = pieces, length
        self._per_tile = max(1, TILE_SAMPLES // length)  # pieces of a tile
        self._tiles_per_segment = -(-pieces // self._per_tile)
        shifted = coefficients if pieces == 1 else _shifted(coefficients, np.arange(pieces) * (length / g))
        powers_t = (np.arange(length) / g)[None, :] ** np.arange(4)[:, None]  # (4, L): u^i at u = j/g
        self._groups = []
        for k0 in range(0, dimensions, GROUP_DIMENSIONS):
            k1 = min(k0 + GROUP_DIMENSIONS, dimensions)
            rows = np.ascontiguousarray(shifted[:, :, k0:k1].reshape(len(shifted), 4 * (k1 - k0)))
            self._groups.append((k0, k1, rows, np.kron(powers_t, np.eye(k1 - k0))))

    def tile_start(self, k: int) -> int:
        """The first sample of the tile holding sample ``k`` (``count`` for k = count): ranges that start and
        stop there share no tile, so split work computes every tile once."""
        if k >= self.count:
            return self.count
        return self._tile(self._tile_of(k))[2]

    def sample(self, first: int, stop: int, out: np.ndarray | Sequence[np.ndarray]) -> None:
        """Write samples ``first`` … ``stop - 1`` into ``out``: a ``(stop - first, d)`` float64 array of any
        layout, or one writable 1-D array (any stride) of ``stop - first`` values per dimension, e.g. chosen
        columns of a wider array. Safe to call from several threads at once on disjoint parts of ``out``."""
        width = out.shape[1] if isinstance(out, np.ndarray) and out.ndim == 2 else len(out)
        if not 0 <= first <= stop <= self.count or width != self.dimensions:
            raise ValueError(
                f"samples {first} … {stop} into {width} columns: the curve has {self.count} samples "
                f"of {self.dimensions} dimensions"
            )
        if stop == first:
            return
        scratch = np.empty(self._per_tile * self._length * min(self.dimensions, GROUP_DIMENSIONS))
        with nullcontext() if self._finite else np.errstate(all="ignore"):  # infinite coefficients: NaN, quietly
            for tile in range(self._tile_of(first), self._tile_of(stop - 1) + 1):
                row0, row1, start, end = self._tile(tile)
                lo, hi = max(first, start), min(stop, end)
                for k0, k1, rows, powers_kron in self._groups:
                    product = scratch[: (row1 - row0) * powers_kron.shape[1]].reshape(row1 - row0, -1)
                    np.matmul(rows[row0:row1], powers_kron, out=product)
                    values = product.reshape(-1, k1 - k0)[lo - start : hi - start]
                    if isinstance(out, np.ndarray) and out.ndim == 2:
                        out[lo - first : hi - first, k0:k1] = values
                    else:
                        for k in range(k0, k1):
                            out[k][lo - first : hi - first] = values[:, k - k0]

    def _tile_of(self, k: int) -> int:
        segment, j = divmod(k, self.granularity)
        if self._pieces == 1:
            return segment // self._per_tile
        return segment * self._tiles_per_segment + (j // self._length) // self._per_tile

    def _tile(self, tile: int) -> tuple[int, int, int, int]:
        """Tile ``tile``: its rows of shifted coefficients [row0, row1) and its samples [start, end)."""
        g = self.granularity
        if self._pieces == 1:  # whole segments
            row0 = tile * self._per_tile
            row1 = min(row0 + self._per_tile, self.count // g)
            return row0, row1, row0 * g, row1 * g
        segment, part = divmod(tile, self._tiles_per_segment)
        p0 = part * self._per_tile
        p1 = min(p0 + self._per_tile, self._pieces)
        base = segment * self._pieces
        return base + p0, base + p1, segment * g + p0 * self._length, segment * g + min(p1 * self._length, g)


def _shifted(coefficients: np.ndarray, u0: np.ndarray) -> np.ndarray:
    """``(s, 4, d)`` cubic coefficients re-expanded about each of ``(n,)`` u0: ``(s·n, 4, d)``, row
    (segment, piece) giving p(u0 + v) as a cubic in v. At u0 = 0 they are the coefficients themselves."""
    c0, c1, c2, c3 = (coefficients[:, None, i, :] for i in range(4))  # (s, 1, d)
    u = u0[None, :, None]
    shifted = np.empty((len(coefficients), len(u0), 4, coefficients.shape[2]))
    shifted[:, :, 0] = c0 + (c1 + (c2 + c3 * u) * u) * u
    shifted[:, :, 1] = c1 + (2.0 * c2 + 3.0 * c3 * u) * u
    shifted[:, :, 2] = c2 + 3.0 * c3 * u
    shifted[:, :, 3] = c3
    return shifted.reshape(-1, 4, coefficients.shape[2])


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

    def sample_range(a: int, b: int) -> None:
        first, stop = sampler.tile_start(a), sampler.tile_start(b)  # whole tiles, each computed once
        sampler.sample(first, stop, out[first:stop])

    for_row_ranges(sampler.count, sample_range)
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

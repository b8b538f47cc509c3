"""Curves: the paper's Catmull-Rom spline with tension, straight lines, and angle unwrapping (REFERENCE §2).

:class:`CurveSampler` is the core's one evaluator of sampled cubic segments: :func:`catmull_rom` and the
planner both sample through it, so a curve's samples are the same bits wherever they are asked for.
"""

from __future__ import annotations

from collections.abc import Sequence
from contextlib import nullcontext
from functools import cache

import numpy as np

from .arrays import check_range, real_array, real_scalar, show
from .errors import VirbotError
from .parallel import for_row_ranges

MAX_GRANULARITY = 100_000
# Samples one matrix product yields: 32768 beat 8192 and 16384 here (fewer, longer products), and a tile of
# one dimension (256 KiB) stays in a core's L2 cache.
TILE_SAMPLES = 32_768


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
    return _uniform_coefficients(_validate_points(points), _validate_tension(tension))


def _uniform_coefficients(p: np.ndarray, tension: float) -> np.ndarray:
    """:func:`catmull_rom_coefficients` of checked ``(n, d)`` float64 points."""
    padded = np.concatenate([p[:1], p, p[-1:]])
    # groups[k] = padded[k : k+4], i.e. p(i-2), p(i-1), p(i), p(i+1) for the segment from p(i-1) to p(i): the
    # view numpy's sliding_window_view(padded, 4, axis=0) makes, without its checks (a GS costs a few µs).
    row, column = padded.strides
    groups = np.lib.stride_tricks.as_strided(padded, (len(p) - 1, p.shape[1], 4), (row, column, row), writeable=False)
    with np.errstate(over="ignore", invalid="ignore"):
        return np.einsum("jk,sdk->sjd", catmull_rom_matrix(tension), groups)


def powers(granularity: int) -> np.ndarray:
    """``(g, 4)``: [1, u, u², u³] at u = k/g for k = 0 … g-1."""
    u = np.arange(granularity) / granularity
    return u[:, None] ** np.arange(4)


@cache
def _powers_t(granularity: int) -> np.ndarray:
    """``(4, g)`` :func:`powers` transposed, contiguous and read-only: one a granularity, shared by every
    sampler (a program can have thousands of curves)."""
    table = np.ascontiguousarray(powers(granularity).T)
    table.flags.writeable = False
    return table


class CurveSampler:
    """The samples of cubic segments at u = j/g, j = 0 … g-1, evaluated in fixed tiles.

    ``coefficients`` ``(s, 4, d)`` as :func:`catmull_rom_coefficients` gives them; sample k, for
    0 <= k < ``count`` = s·g, lies at u = (k mod g)/g of segment k // g (the curve's end, u = 1 of the last
    segment, is not one of them). A tile is a fixed piece of that range — TILE_SAMPLES // g whole segments
    when g <= TILE_SAMPLES, else TILE_SAMPLES samples of one segment — computed as one matrix product
    (segments × 4) @ (4 × samples) per dimension, so a sample has the same bits whichever range asks for it
    and however a job is split. A product's M·N·K, 4·TILE_SAMPLES, stays under OpenBLAS's threshold for
    threading (4·65536): BLAS runs on the calling thread, the only predictable choice when that thread is one
    of several already (measured: letting BLAS thread made some calls ten times slower on a busy machine).
    """

    def __init__(self, coefficients: np.ndarray, granularity: int) -> None:
        segments, _, dimensions = coefficients.shape
        g = granularity
        self.granularity = g
        self.count = segments * g
        self.dimensions = dimensions
        self._segments = segments
        self._coefficients_t = [np.ascontiguousarray(coefficients[:, :, k]) for k in range(dimensions)]
        self._powers_t = _powers_t(g)  # (4, g)
        self._finite = bool(np.isfinite(coefficients).all())
        self._per_tile = max(1, TILE_SAMPLES // g)  # whole segments of a tile, when g <= TILE_SAMPLES
        self._pieces = -(-g // TILE_SAMPLES)  # tiles of one segment, when g > TILE_SAMPLES

    def tile_start(self, k: int) -> int:
        """The first sample of the tile holding sample ``k`` (``count`` for k = count): ranges that start and
        stop there share no tile, so split work computes every tile once."""
        return self.count if k >= self.count else self._tile(self._tile_of(k))[4]

    def sample(self, first: int, stop: int, out: np.ndarray | Sequence[np.ndarray]) -> None:
        """Write samples ``first`` … ``stop - 1`` into ``out``: a ``(stop - first, d)`` float64 array of any
        layout, or one writable 1-D array (any stride) of ``stop - first`` values per dimension, e.g. chosen
        columns of a wider array. Safe to call from several threads at once on disjoint parts of ``out``."""
        columns = [out[:, k] for k in range(out.shape[1])] if isinstance(out, np.ndarray) and out.ndim == 2 else out
        if not 0 <= first <= stop <= self.count or len(columns) != self.dimensions:
            raise ValueError(
                f"samples {first} … {stop} into {len(columns)} columns: the curve has {self.count} samples "
                f"of {self.dimensions} dimensions"
            )
        if stop == first:
            return
        scratch = np.empty(min(TILE_SAMPLES, self.count))
        with nullcontext() if self._finite else np.errstate(all="ignore"):  # infinite coefficients: NaN, quietly
            for tile in range(self._tile_of(first), self._tile_of(stop - 1) + 1):
                s0, s1, j0, j1, start = self._tile(tile)
                lo, hi = max(first, start), min(stop, (s1 - 1) * self.granularity + j1)
                product = scratch[: (s1 - s0) * (j1 - j0)]
                for column, coefficients_t in zip(columns, self._coefficients_t, strict=True):
                    np.matmul(coefficients_t[s0:s1], self._powers_t[:, j0:j1], out=product.reshape(s1 - s0, -1))
                    column[lo - first : hi - first] = product[lo - start : hi - start]

    def _tile_of(self, k: int) -> int:
        segment, j = divmod(k, self.granularity)
        return segment // self._per_tile if self._pieces == 1 else segment * self._pieces + j // TILE_SAMPLES

    def _tile(self, tile: int) -> tuple[int, int, int, int, int]:
        """Tile ``tile``: segments [s0, s1), u steps [j0, j1) of each, and its first sample."""
        g = self.granularity
        if self._pieces == 1:  # whole segments
            s0 = tile * self._per_tile
            return s0, min(s0 + self._per_tile, self._segments), 0, g, s0 * g
        segment, piece = divmod(tile, self._pieces)
        j0 = piece * TILE_SAMPLES
        return segment, segment + 1, j0, min(j0 + TILE_SAMPLES, g), segment * g + j0


def catmull_rom(points: np.ndarray, granularity: int = 50, tension: float = 0.5) -> np.ndarray:
    """Catmull-Rom samples through every point (the paper's uniform curve).

    Parameters
    ----------
    points : array_like, (n, d)
        n >= 2 finite points, any dimension d and unit. Angles should be unwrapped first
        (:func:`unwrap_degrees`).
    granularity : int
        Samples per segment g, from 1 to MAX_GRANULARITY.
    tension : float
        The tension T of the basis matrix, from -10 to 10; 0.5 is the standard curve.

    Returns
    -------
    ndarray, ((n-1)*g + 1, d), C-contiguous
        The samples at u = k/g of each segment, in order; the last one exactly the last point.

    Raises
    ------
    ValueError
        Bad arguments, or points and tension whose curve would overflow a float.

    Examples
    --------
    >>> catmull_rom([[0, 0], [10, 0], [10, 10]], granularity=2).tolist()
    [[0.0, 0.0], [5.0, -0.625], [10.0, 0.0], [10.625, 5.0], [10.0, 10.0]]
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
    return _sampled(coefficients, g, p[-1])


def _sampled(coefficients: np.ndarray, granularity: int, last: np.ndarray) -> np.ndarray:
    """Every segment's samples at u = k/g, then ``last``: ``((s*g + 1), d)``, row-major."""
    sampler = CurveSampler(coefficients, granularity)
    out = np.empty((sampler.count + 1, coefficients.shape[2]))

    def sample_range(a: int, b: int) -> None:
        first, stop = sampler.tile_start(a), sampler.tile_start(b)  # whole tiles, each computed once
        sampler.sample(first, stop, out[first:stop])

    for_row_ranges(sampler.count, sample_range)
    out[-1] = last
    return out


def line(start: np.ndarray, end: np.ndarray, granularity: int) -> np.ndarray:
    """A straight line of evenly spaced samples.

    Parameters
    ----------
    start, end : array_like, (d,)
        The two ends, finite, of the same length d (any unit).
    granularity : int
        The number of steps g, from 1 to MAX_GRANULARITY.

    Returns
    -------
    ndarray, (g + 1, d)
        The samples from ``start`` to ``end``, both included.

    Raises
    ------
    ValueError
        Ends of another shape or of different lengths, values not finite, or ends too far apart for float64.

    Examples
    --------
    >>> line([0, 0], [10, 20], 2).tolist()
    [[0.0, 0.0], [5.0, 10.0], [10.0, 20.0]]
    """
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


# -- knot spacing (REFERENCE §2) -----------------------------------------------------------------------------------

# The knot exponent α of each parameterization: knots t(i+1) = t(i) + |p(i+1) − p(i)|^α.
KNOT_EXPONENTS = {"uniform": 0.0, "centripetal": 0.5, "chordal": 1.0}


def _knots(p: np.ndarray, exponent: float) -> np.ndarray:
    """``(n, k)`` points (mm) -> ``(n,)`` knots from 0: t(i+1) = t(i) + |p(i+1) − p(i)|^exponent."""
    steps = np.linalg.norm(np.diff(p, axis=0), axis=1) ** exponent
    return np.concatenate([[0.0], np.cumsum(steps)])


def barry_goldman_coefficients(points: np.ndarray, knots: np.ndarray) -> np.ndarray:
    """Polynomial coefficients of every segment of the Catmull-Rom curve on ``knots``: ``(n, d)`` points and
    ``(n,)`` strictly increasing knots -> ``(n-1, 4, d)``, as :func:`catmull_rom_coefficients` gives them.

    Segment k is the Barry–Goldman pyramid over points k-1 … k+2 and their knots, written as a cubic in its
    local parameter u = (t − t(k)) / (t(k+1) − t(k)): the cubic Hermite segment with the pyramid's end
    tangents. The end points are reflected, p(−1) = 2·p(0) − p(1) and p(n) = 2·p(n−1) − p(n−2), their knot
    intervals those of their mirror images.
    """
    p = _validate_points(points)
    t = np.asarray(knots, dtype=float)
    if t.shape != (len(p),) or not (np.diff(t) > 0).all():
        raise ValueError(f"knots must be {len(p)} strictly increasing numbers, got {np.shape(knots)}")
    return _barry_goldman(p, t)


def _barry_goldman(p: np.ndarray, t: np.ndarray) -> np.ndarray:
    """:func:`barry_goldman_coefficients` of checked points and knots."""
    padded = np.concatenate([2.0 * p[:1] - p[1:2], p, 2.0 * p[-1:] - p[-2:-1]])
    tt = np.concatenate([[2.0 * t[0] - t[1]], t, [2.0 * t[-1] - t[-2]]])
    p0, p1, p2, p3 = padded[:-3], padded[1:-2], padded[2:-1], padded[3:]  # (n-1, d) each
    t0, t1, t2, t3 = (tt[i : len(tt) - 3 + i, None] for i in range(4))
    span = t2 - t1
    m1 = span * ((p1 - p0) / (t1 - t0) - (p2 - p0) / (t2 - t0) + (p2 - p1) / span)
    m2 = span * ((p2 - p1) / span - (p3 - p1) / (t3 - t1) + (p3 - p2) / (t3 - t2))
    return np.stack([p1, m1, 3.0 * (p2 - p1) - 2.0 * m1 - m2, 2.0 * (p1 - p2) + m1 + m2], axis=1)


def spline_coefficients(
    points: np.ndarray,
    tension: float = 0.5,
    parameterization: str = "uniform",
    knot_points: np.ndarray | None = None,
) -> np.ndarray:
    """``(n, d)`` points -> ``(n-1, 4, d)`` segment coefficients of the Catmull-Rom curve of
    ``parameterization``: the paper's uniform curve with ``tension`` (its ends repeated), or the centripetal
    or chordal one, whose knots come from ``knot_points`` ``(n, k)`` (default: the points themselves), so that
    FREE's pitch and roll follow the knots of the positions. ValueError when two consecutive knot points are
    equal, which leaves no knot interval.
    """
    if parameterization not in KNOT_EXPONENTS:
        raise ValueError(f"parameterization must be uniform, centripetal or chordal, got {parameterization!r}")
    p = _validate_points(points)
    if parameterization == "uniform":
        return _uniform_coefficients(p, _validate_tension(tension))
    return spline_coefficients_trusted(
        p, tension, parameterization, None if knot_points is None else _validate_points(knot_points)
    )


def spline_coefficients_trusted(
    points: np.ndarray, tension: float, parameterization: str, knot_points: np.ndarray | None = None
) -> np.ndarray:
    """:func:`spline_coefficients` without argument checks, for the planner's own finite ``(n, d)`` float64
    points (a GS's targets): the same coefficients, without the checks' cost at every statement."""
    if parameterization == "uniform":
        return _uniform_coefficients(points, tension)
    knots = _knots(points if knot_points is None else knot_points, KNOT_EXPONENTS[parameterization])
    repeated = np.flatnonzero(np.diff(knots) <= 0)
    if len(repeated):
        i = int(repeated[0])
        raise CoincidentPoints(f"points {i} and {i + 1} are equal: a {parameterization} curve needs distinct points")
    return _barry_goldman(points, knots)


def smooth_curve(
    points: np.ndarray,
    granularity: int = 50,
    tension: float = 0.5,
    parameterization: str = "uniform",
    knot_points: np.ndarray | None = None,
) -> np.ndarray:
    """:func:`catmull_rom` for any parameterization: ``(n, d)`` points -> ``((n-1)*g + 1, d)`` samples at
    g equal knot steps of each segment, the last one exactly the last point (see :func:`spline_coefficients`)."""
    if parameterization == "uniform":
        return catmull_rom(points, granularity, tension)
    g = validate_granularity(granularity)
    coefficients = spline_coefficients(points, tension, parameterization, knot_points)
    return _sampled(coefficients, g, _validate_points(points)[-1])


# -- circular arcs (REFERENCE §2, GC) ------------------------------------------------------------------------------

# Points closer than this are one place; a via point closer than COLLINEAR_MM to the line through the other
# two leaves no circle.
SAME_PLACE_MM = 1e-6
COLLINEAR_MM = 0.01


class CoincidentPoints(VirbotError, ValueError):
    """Two neighbouring points at one place, through which a centripetal or chordal curve has no knots."""


class DegenerateArc(VirbotError, ValueError):
    """Three points through which no circle passes; the message says why, in terms of start, via and end."""


def arc_frame(start: np.ndarray, via: np.ndarray, end: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """The circle through three ``(3,)`` points (mm), from ``start`` through ``via`` to ``end``.

    Returns ``(centre (3,), axes (2, 3), sweep)``: the point at angle φ is centre + axes[0]·cos φ +
    axes[1]·sin φ (the axes are radius-long, axes[0] toward ``start``), and the arc runs from φ = 0 to
    φ = ``sweep`` radians (0 < sweep < 2π), passing ``via`` on the way. DegenerateArc when two points are one
    place or the three lie on a line.
    """
    s, v, e = (np.asarray(p, dtype=float) for p in (start, via, end))
    for a, b, which in ((s, e, "end"), (s, v, "via"), (v, e, "via-end")):
        if np.linalg.norm(b - a) <= SAME_PLACE_MM:
            raise DegenerateArc(which)
    sv, se = v - s, e - s
    normal = np.cross(sv, se)
    twice_area = np.linalg.norm(normal)
    longest = max(np.linalg.norm(sv), np.linalg.norm(se), np.linalg.norm(e - v))
    if twice_area / longest < COLLINEAR_MM:  # the smallest height of the triangle
        raise DegenerateArc("line")
    n = normal / twice_area
    # The circumcentre relative to start: (|sv|²·(se × n) + |se|²·(n × sv)) / (2·|sv × se|), in the plane.
    offset = (sv @ sv * np.cross(se, normal) + se @ se * np.cross(normal, sv)) / (2.0 * twice_area**2)
    centre = s + offset
    first = s - centre
    axes = np.stack([first, np.cross(n, first)])  # counterclockwise about n, which start → via → end turns
    end_angle = np.arctan2((e - centre) @ axes[1], (e - centre) @ axes[0]) % (2.0 * np.pi)
    return centre, axes, float(end_angle)


def arc_points(centre: np.ndarray, axes: np.ndarray, sweep: float, u: np.ndarray) -> np.ndarray:
    """``(m,)`` fractions u of the arc of :func:`arc_frame` -> ``(m, 3)`` mm points at angle u·sweep."""
    angle = u * sweep
    return centre + np.cos(angle)[:, None] * axes[0] + np.sin(angle)[:, None] * axes[1]


def circular_arc(start: np.ndarray, via: np.ndarray, end: np.ndarray, granularity: int) -> np.ndarray:
    """The arc from ``start`` through ``via`` to ``end`` (``(3,)`` mm each) -> ``(g + 1, 3)`` samples at equal
    angles, both ends included (the last exactly ``end``). DegenerateArc as :func:`arc_frame`."""
    g = validate_granularity(granularity)
    centre, axes, sweep = arc_frame(start, via, end)
    out = arc_points(centre, axes, sweep, np.arange(g + 1) / g)
    out[0], out[-1] = start, end
    return out

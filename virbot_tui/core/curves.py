"""Curves: the paper's Catmull-Rom spline with tension, straight lines, and angle unwrapping (SPEC §2)."""

from __future__ import annotations

import numpy as np

MAX_GRANULARITY = 100_000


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
    and last point are repeated so that the curve passes through every point.
    """
    p = _validate_points(points)
    _validate_tension(tension)
    padded = np.concatenate([p[:1], p, p[-1:]])
    # groups[k] = padded[k : k+4], i.e. p(i-2), p(i-1), p(i), p(i+1) for the segment from p(i-1) to p(i).
    groups = np.lib.stride_tricks.sliding_window_view(padded, 4, axis=0)  # (n-1, d, 4)
    return np.einsum("jk,sdk->sjd", catmull_rom_matrix(tension), groups)


def powers(granularity: int) -> np.ndarray:
    """``(g, 4)``: [1, u, u², u³] at u = k/g for k = 0 … g-1."""
    u = np.arange(granularity) / granularity
    return u[:, None] ** np.arange(4)


def evaluate_segments(coefficients: np.ndarray, u_powers: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """Sample segments: ``(s, 4, d)`` coefficients and ``(g, 4)`` powers -> ``(s*g, d)`` samples.

    Each dimension is one matrix product over all segments at once, written straight into ``out`` (a
    ``(s*g, d)`` array whose columns are contiguous, made when not given).
    """
    s, _, d = coefficients.shape
    g = len(u_powers)
    if out is None:
        out = np.empty((d, s * g)).T
    powers_t = np.ascontiguousarray(u_powers.T)
    for j in range(d):  # a handful of dimensions, never a loop over samples or segments
        np.matmul(np.ascontiguousarray(coefficients[:, :, j]), powers_t, out=out[:, j].reshape(s, g))
    return out


def catmull_rom(points: np.ndarray, granularity: int = 50, tension: float = 0.5) -> np.ndarray:
    """Catmull-Rom samples through every point.

    ``(n, d)`` points (n >= 2, any d) -> ``((n-1)*g + 1, d)`` samples at u = k/g of each segment, the last
    sample exactly the last point. Angles should be unwrapped first (see :func:`unwrap_degrees`).
    """
    g = validate_granularity(granularity)
    coefficients = catmull_rom_coefficients(points, tension)
    s, _, d = coefficients.shape
    out = np.empty((d, s * g + 1)).T
    evaluate_segments(coefficients, powers(g), out[:-1])
    out[-1] = np.asarray(points, dtype=float)[-1]
    return out


def line(start: np.ndarray, end: np.ndarray, granularity: int) -> np.ndarray:
    """A straight line: ``(d,)`` start and end -> ``(g + 1, d)`` evenly spaced samples, both ends included."""
    g = validate_granularity(granularity)
    a = _validate_points(np.stack([np.asarray(start, dtype=float), np.asarray(end, dtype=float)]))
    u = np.arange(g + 1) / g
    out = a[0] + u[:, None] * (a[1] - a[0])
    out[-1] = a[1]
    return out


def unwrap_degrees(angles: np.ndarray, axis: int = 0) -> np.ndarray:
    """Remove the 360° jumps of a sequence of angles in degrees: 170, -170 becomes 170, 190."""
    return np.degrees(np.unwrap(np.radians(np.asarray(angles, dtype=float)), axis=axis))


def validate_granularity(granularity: int) -> int:
    if isinstance(granularity, bool) or not isinstance(granularity, (int, np.integer)):
        raise ValueError(f"granularity must be an integer from 1 to {MAX_GRANULARITY}, got {granularity!r}")
    if not 1 <= granularity <= MAX_GRANULARITY:
        raise ValueError(f"granularity must be an integer from 1 to {MAX_GRANULARITY}, got {granularity}")
    return int(granularity)


def _validate_tension(tension: float) -> None:
    if isinstance(tension, bool) or not isinstance(tension, (int, float, np.floating, np.integer)):
        raise ValueError(f"tension must be a number, got {tension!r}")
    if not np.isfinite(tension):
        raise ValueError(f"tension must be finite, got {tension}")


def _validate_points(points: np.ndarray) -> np.ndarray:
    try:
        p = np.asarray(points, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"points must be numbers, got {points!r:.80}") from exc
    if p.ndim != 2 or p.shape[1] < 1:
        raise ValueError(f"points must have shape (n, d), got {np.shape(points)}")
    if len(p) < 2:
        raise ValueError(f"points needs at least 2 points, got {len(p)}")
    if not np.isfinite(p).all():
        row, col = np.argwhere(~np.isfinite(p))[0]
        raise ValueError(f"points must be finite, got {p[row, col]} at row {row}, column {col}")
    return p


# -- knot spacing (SPEC §9) -----------------------------------------------------------------------------------

# The knot exponent α of each parameterization: knots t(i+1) = t(i) + |p(i+1) − p(i)|^α.
KNOT_EXPONENTS = {"uniform": 0.0, "centripetal": 0.5, "chordal": 1.0}


def catmull_rom_knots(positions: np.ndarray, exponent: float) -> np.ndarray:
    """``(n, k)`` points (mm) -> ``(n,)`` knots from 0: t(i+1) = t(i) + |p(i+1) − p(i)|^exponent."""
    p = _validate_points(positions)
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
    if parameterization == "uniform":
        return catmull_rom_coefficients(points, tension)
    knots = catmull_rom_knots(points if knot_points is None else knot_points, KNOT_EXPONENTS[parameterization])
    repeated = np.flatnonzero(np.diff(knots) <= 0)
    if len(repeated):
        i = int(repeated[0])
        raise ValueError(f"points {i} and {i + 1} are equal: a {parameterization} curve needs distinct points")
    return barry_goldman_coefficients(points, knots)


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
    s, _, d = coefficients.shape
    out = np.empty((d, s * g + 1)).T
    evaluate_segments(coefficients, powers(g), out[:-1])
    out[-1] = np.asarray(points, dtype=float)[-1]
    return out


# -- circular arcs (SPEC §9, GC) ------------------------------------------------------------------------------

# Points closer than this are one place; a via point closer than COLLINEAR_MM to the line through the other
# two leaves no circle.
SAME_PLACE_MM = 1e-6
COLLINEAR_MM = 0.01


class DegenerateArc(ValueError):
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

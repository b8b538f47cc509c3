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

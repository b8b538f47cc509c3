"""Exact distances between segments and the shapes the arm may hit, vectorised over many segments at once.

A capsule is a segment with a radius: it touches a shape when the segment's distance to it is below the
radius. Every function takes ``(N, ...)`` arrays of segments (mm) and answers ``(N,)`` distances (mm), with no
Python loop over the segments.
"""

from __future__ import annotations

import numpy as np


def segment_box_distance_squared(a: np.ndarray, b: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Squared distance from each segment ``a[i]``–``b[i]`` (``(N, 3)`` mm) to the box ``low``–``high``
    (``(3,)`` mm, an axis-aligned box): ``(N,)`` mm², 0 where the segment touches or enters the box.

    Along the segment p(t) = a + t·(b − a), t in [0, 1], the squared distance to the box is the sum over the
    axes of (how far p(t) lies outside the box's slab on that axis)², each a piecewise quadratic in t that
    changes form where p(t) crosses one of the slab's two faces. The sum is convex and quadratic between
    the (at most six) crossings, so its minimum is the least of each piece's minimum, found in closed form.
    """
    d = b - a
    # (N, 6): nan or ±inf where d is 0 or so small (subnormal) that the quotient overflows; a crossing at
    # infinity is never reached, so it may stand at 0 like any other out of [0, 1]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        crossings = np.concatenate([(low - a) / d, (high - a) / d], axis=1)
    crossings = np.nan_to_num(crossings, nan=0.0, posinf=0.0, neginf=0.0)
    np.clip(crossings, 0.0, 1.0, out=crossings)
    knots = np.concatenate([np.zeros((len(a), 1)), crossings, np.ones((len(a), 1))], axis=1)
    knots.sort(axis=1)  # (N, 8): the pieces are [knots[k], knots[k + 1]]
    start, stop = knots[:, :-1], knots[:, 1:]  # (N, 7)
    middle = (start + stop) / 2
    # Which face each axis measures from on each piece (none where the piece lies inside the slab).
    at_middle = a[:, None, :] + middle[:, :, None] * d[:, None, :]  # (N, 7, 3)
    face = np.where(at_middle < low, low, np.where(at_middle > high, high, np.nan))
    offset = a[:, None, :] - face  # p(t) - face = offset + t·d on the axes that count, nan elsewhere
    outside = ~np.isnan(offset)
    offset = np.where(outside, offset, 0.0)
    slope = np.where(outside, d[:, None, :], 0.0)
    quadratic = (slope * slope).sum(axis=2)  # f(t) = quadratic·t² + linear·t + constant on the piece
    linear = 2.0 * (slope * offset).sum(axis=2)
    constant = (offset * offset).sum(axis=2)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # an overflowing vertex is clipped
        vertex = np.where(quadratic > 0, -linear / (2.0 * quadratic), start)
    t = np.clip(vertex, start, stop)
    value = (quadratic * t + linear) * t + constant
    return np.maximum(value.min(axis=1), 0.0)


def point_segment_distance_2d(point: np.ndarray, p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Distance from ``point`` (``(2,)`` or ``(N, 2)``) to each segment ``p[i]``–``q[i]`` (``(N, 2)``): ``(N,)``."""
    d = q - p
    length2 = (d * d).sum(axis=1)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # a subnormal length: clipped below
        t = np.where(length2 > 0, ((point - p) * d).sum(axis=1) / length2, 0.0)
    np.clip(t, 0.0, 1.0, out=t)
    nearest = p + t[:, None] * d
    return np.hypot(*(point - nearest).T)


def segment_axis_distance(p: np.ndarray, q: np.ndarray, height: float) -> np.ndarray:
    """Distance from each segment ``p[i]``–``q[i]`` to the axis segment from (0, 0) to (0, ``height``), all in
    one plane: ``(N, 2)`` points (r, z) mm, as the arm's links lie in the vertical plane through the base axis
    -> ``(N,)`` mm, 0 where they cross.
    """
    r0, z0, r1, z1 = p[:, 0], p[:, 1], q[:, 0], q[:, 1]
    ends = np.minimum(
        np.hypot(r0, z0 - np.clip(z0, 0.0, height)),
        np.hypot(r1, z1 - np.clip(z1, 0.0, height)),
    )
    bottom = point_segment_distance_2d(np.zeros(2), p, q)
    top = point_segment_distance_2d(np.array([0.0, height]), p, q)
    distance = np.minimum(ends, np.minimum(bottom, top))
    # A segment from one side of the axis to the other crosses it at z_cross: within the axis, they meet.
    crosses = (r0 <= 0) != (r1 <= 0)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # read only where the segment crosses
        z_cross = z0 + (z1 - z0) * r0 / (r0 - r1)
    meets = crosses & (z_cross >= 0) & (z_cross <= height)
    distance[meets] = 0.0
    return distance

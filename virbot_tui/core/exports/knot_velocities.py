"""The velocities the ROS 2 goals give their points: chosen for the controller's cubic spline, not only
estimated from the samples.

``joint_trajectory_controller`` interpolates between two points a cubic from their positions and velocities,
and a cubic's acceleration is linear between them. The plan's acceleration is not: between two samples the
TCP can speed up, cruise and slow down (the time law's trapezoid in an interval), and a joint's acceleration
turns over with the path's bends. A cubic through two samples with their exact velocities overshoots there
(up to 5/3 of the plan's acceleration), and velocities estimated from the samples alone (central
differences) more so, most where the arm comes to rest: the last interval before a rest is long and its
speed falls to 0 within it.

So the velocities start from the estimate that is exact where the joint moves with a constant acceleration
over two intervals (the three-point derivative for uneven steps), and twice the slope next to a rest (a
parabola from or to rest, the joints in step, so that the spline stays on the path there). Then, where a
segment between two neighbouring points asks more than a joint's acceleration at one of its ends, the two end
velocities of every other segment (no two of them share a point), then of the others, are moved to the
nearest pair that keeps that segment within the limits (a parallelogram in the two velocities; a rest's 0
kept) and clipped to the joints' speeds: alternating projections onto convex sets, which meet where the limits
can be met. Numpy passes over the segments near those still beyond a limit, none per point or segment; the
others keep their estimate.

Units: times s, joints degrees, velocities deg/s, accelerations deg/s²; arrays document their shapes.
"""

from __future__ import annotations

import numpy as np

# Sweeps at most (every other segment, then the others): on the bundled programs the projections meet after
# 46 … 97.
SWEEPS = 400
# Every REGATHER sweeps the segments still beyond a limit are gathered, and the sweeps until the next move
# only the points of the segments within NEAR of them.
REGATHER = 8
NEAR = 8
# Room above a limit for the rounding of a segment's end accelerations.
ROOM = 1e-8
# The share of each limit the projections aim at: a hair inside, so that they meet where a plan is at the
# limits throughout.
AIM = 1.0 - 1e-8


def quadratic_velocities(times: np.ndarray, joints: np.ndarray, rests: np.ndarray) -> np.ndarray:
    """``(K, 5)`` deg/s at points ``(K,)`` s, ``(K, 5)`` degrees: the derivative at each point of the parabola
    through it and its two neighbours (exact where the joint's acceleration is constant over both
    intervals: the two slopes weighted each by the other interval's length), 0 at ``rests`` ``(K,)`` bool
    (the first and last points among them)."""
    velocities = np.zeros_like(joints)
    if len(times) < 3:
        return velocities
    step = np.diff(times)[:, None]
    slope = np.diff(joints, axis=0) / step
    left, right = step[:-1], step[1:]
    velocities[1:-1] = (right * slope[:-1] + left * slope[1:]) / (left + right)
    # next to a rest the joint speeds up from it, or slows down to it, over the one interval: twice its slope
    after_rest, before_rest = rests[:-2] & ~rests[1:-1], rests[2:] & ~rests[1:-1]
    velocities[1:-1][after_rest] = 2 * slope[:-1][after_rest]
    velocities[1:-1][before_rest] = 2 * slope[1:][before_rest]
    both = after_rest & before_rest
    velocities[1:-1][both] = slope[:-1][both] + slope[1:][both]
    velocities[rests] = 0.0
    return velocities


def spline_velocities(
    times: np.ndarray,
    joints: np.ndarray,
    rests: np.ndarray,
    speed_limit: np.ndarray,
    acceleration_limit: np.ndarray,
) -> np.ndarray:
    """``(K, 5)`` deg/s: the points' velocities for the controller's spline through every point (see the
    module's docstring); ``rests`` ``(K,)`` bool, the first and last points among them; limits ``(5,)``."""
    velocities = quadratic_velocities(times, joints, rests)
    if len(times) < 3:
        return velocities
    step = np.diff(times)[:, None]
    slope = np.diff(joints, axis=0) / step
    reach = step * np.asarray(acceleration_limit, dtype=float)  # h·L: the speed a full limit changes in a step
    speed = np.asarray(speed_limit, dtype=float)
    # a segment from or to a rest needs at least 2·|slope|/h (the parabola from or to it): the plan's own
    # rounding can put that a hair above the limit, and no velocity lowers it
    beside_rest = (rests[:-1] ^ rests[1:])[:, None]
    floor = np.where(beside_rest, np.maximum(1.0, 2 * np.abs(slope) / reach), 1.0) + ROOM
    segments = np.arange(len(step))
    for sweep in range(SWEEPS):
        if sweep % REGATHER == 0:  # the segments near a strained one; the others stay as they are
            strained = segments[(_strain(velocities, slope, reach, segments) > floor).any(axis=1)]
            if len(strained) == 0:
                break
            near = np.unique(np.clip(strained[:, None] + np.arange(-NEAR, NEAR + 1), 0, len(step) - 1))
            halves = (near[near % 2 == 0], near[near % 2 == 1])  # no two segments of a half share a point
            watched = np.unique(np.clip(np.concatenate([near - 1, near + 1]), 0, len(step) - 1))
        elif not (_strain(velocities, slope, reach, watched) > floor[watched]).any():
            break
        for half in halves:
            _project(velocities, half, slope, reach, rests)
            ends = np.concatenate([half, half + 1])
            velocities[ends] = np.clip(velocities[ends], -speed, speed)
    return velocities


def _strain(velocities: np.ndarray, slope: np.ndarray, reach: np.ndarray, segments: np.ndarray) -> np.ndarray:
    """``(M, 5)``: the larger end acceleration of each of ``segments`` ``(M,)``, a share of the joint's limit."""
    start, end, s, g = velocities[segments], velocities[segments + 1], slope[segments], reach[segments]
    first = np.abs(6 * s - 4 * start - 2 * end) / g
    last = np.abs(-6 * s + 2 * start + 4 * end) / g
    return np.maximum(first, last)


def _project(
    velocities: np.ndarray, segments: np.ndarray, slope: np.ndarray, reach: np.ndarray, rests: np.ndarray
) -> None:
    """Moves the velocities at both ends of each of ``segments`` (no two sharing a point) to the nearest pair
    for which the segment's end accelerations are within the limits (a rest's 0 kept), in place.

    In the end velocities ``(x, y)`` of a segment with slope ``s`` and ``g = h·L``, the end accelerations are
    ``u = (6s − 4x − 2y)/g`` and ``w = (−6s + 2x + 4y)/g``, so the pairs within the limits (``|u|, |w| <= 1``)
    form a parallelogram with corners ``x = s − g(2u + w)/6``, ``y = s + g(u + 2w)/6`` at ``u, w = ±1``."""
    s, g = slope[segments], reach[segments]
    x, y = velocities[segments], velocities[segments + 1]
    fixed_start, fixed_end = rests[segments, None], rests[segments + 1, None]
    u = (6 * s - 4 * x - 2 * y) / g
    w = (-6 * s + 2 * x + 4 * y) / g
    outside = (np.abs(u) > AIM) | (np.abs(w) > AIM)
    corners = [(AIM, AIM), (AIM, -AIM), (-AIM, -AIM), (-AIM, AIM)]
    cx = [s - g * (2 * cu + cw) / 6 for cu, cw in corners]
    cy = [s + g * (cu + 2 * cw) / 6 for cu, cw in corners]
    best_x, best_y, best = x, y, np.full(x.shape, np.inf)
    for i in range(4):  # the nearest point on each edge of the parallelogram
        ax, ay, bx, by = cx[i], cy[i], cx[(i + 1) % 4], cy[(i + 1) % 4]
        dx, dy = bx - ax, by - ay
        share = np.clip(((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy), 0.0, 1.0)
        px, py = ax + share * dx, ay + share * dy
        distance = (px - x) ** 2 + (py - y) ** 2
        nearer = distance < best
        best_x, best_y, best = np.where(nearer, px, best_x), np.where(nearer, py, best_y), np.minimum(distance, best)
    new_x = np.where(outside, best_x, x)
    new_y = np.where(outside, best_y, y)
    # a rest at one end: the other end's velocity alone moves, into the interval both limits allow
    new_y = np.where(fixed_start & ~fixed_end, _between(y, 3 * s, g / 2, 1.5 * s, g / 4), new_y)
    new_x = np.where(fixed_end & ~fixed_start, _between(x, 1.5 * s, g / 4, 3 * s, g / 2), new_x)
    new_x = np.where(fixed_start, 0.0, new_x)
    new_y = np.where(fixed_end, 0.0, new_y)
    velocities[segments], velocities[segments + 1] = new_x, new_y


def _between(
    value: np.ndarray, middle: np.ndarray, half: np.ndarray, other_middle: np.ndarray, other_half: np.ndarray
) -> np.ndarray:
    """``value`` moved into both intervals ``middle ± AIM·half``, ``other_middle ± AIM·other_half``, or, where
    they do not meet, to where it leaves them least."""
    share = np.maximum(AIM, np.abs(middle - other_middle) / (half + other_half))
    low = np.maximum(middle - share * half, other_middle - share * other_half)
    high = np.minimum(middle + share * half, other_middle + share * other_half)
    return np.minimum(np.maximum(value, low), np.maximum(high, low))

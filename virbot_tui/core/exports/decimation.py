"""Fewer points along a planned path, within a tolerance: the greedy search that the ROS 2 goals and the
ScorBot Toolbox's waypoints share, and the two ways a controller moves between kept points that it measures.

A planned path has a sample every few millimetres (thousands on a fine curve); a controller interpolates
between the points it is given, so most samples can go. From each kept point the search keeps the furthest
sample whose interpolation from it stays within the tolerance of every planned sample in between: it doubles
the reach while the interpolation fits, then bisects between the last fit and the first misfit. That is the
greedy furthest reach, found by bisection: every kept stretch is checked and fits, but the count is not
always the smallest possible (a shorter first reach can sometimes allow fewer points later, and a misfit
between two fits can hide a further fit).

Units: joints degrees, times seconds, positions mm; arrays document their shapes.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..robot import RobotModel


def tcp_positions(robot: RobotModel, joints: np.ndarray) -> np.ndarray:
    """``(N, 5)`` joints, degrees -> ``(N, 3)`` TCP x, y, z mm: ``robot.fk`` without its checks, for the
    searches' many calls."""
    return robot.fk_trusted(joints)[:, :3]


def furthest_fit(first: int, last: int, fits: Callable[[int], bool]) -> int:
    """The furthest ``b`` in ``first + 1 … last`` for which ``fits(b)`` (the interpolation from ``first`` to
    ``b`` stays within tolerance), found by doubling and bisection; ``first + 1`` when nothing fits, since the
    next sample is the nearest point there is."""
    good, step = first + 1, 2
    if good >= last:
        return last
    while True:  # each probe costs its reach: doubling keeps the total within twice the furthest fit
        probe = min(first + step, last)
        if not fits(probe):
            bad = probe
            break
        good = probe
        if probe == last:
            return last
        step *= 2
    while bad - good > 1:
        middle = (good + bad) // 2
        if fits(middle):
            good = middle
        else:
            bad = middle
    return good


# Points compared per interval between two samples: the planned curve between samples is a cubic through
# them, not their chord, and a joint-linear move's distance from it is measured at these points (the chord's
# sagitta shrinks with the square of the step: a quarter step leaves 1/16 of it).
CURVE_POINTS_PER_STEP = 4


@dataclass(frozen=True)
class DenseCurve:
    """The planned path through samples ``first … last``, ``CURVE_POINTS_PER_STEP`` points per step between
    two samples (sample ``first + k`` is point ``k * CURVE_POINTS_PER_STEP``): ``tcp`` ``(M, 3)`` mm and
    ``travel`` ``(M,)`` degrees, the running length of its joint path."""

    first: int
    tcp: np.ndarray
    travel: np.ndarray


def dense_curve(robot: RobotModel, joints: np.ndarray, first: int, last: int, rests: np.ndarray) -> DenseCurve:
    """The curve through the planned ``joints`` ``(N, 5)`` degrees from sample ``first`` to ``last``: the cubic
    Hermite spline through them with Catmull-Rom tangents (per sample index), one-sided on either side of a
    rest (``rests`` ``(N,)`` bool: where a move ends, a corner of the path) and at the ends; and its TCP by
    forward kinematics. The planned path is smooth between its rests, so this cubic follows it far closer
    than the samples' chords do."""
    q = joints[first : last + 1]
    n = len(q)
    if n < 2:
        return DenseCurve(first, tcp_positions(robot, q), np.zeros(n))
    steps = np.diff(q, axis=0)  # (n-1, 5): step k from sample k to k+1
    corner = rests[first : last + 1].copy()
    corner[[0, -1]] = True
    central = np.zeros_like(q)
    central[1:-1] = 0.5 * (steps[1:] + steps[:-1])
    # leaving sample k (k < n-1): central inside a piece; at a corner the parabola through the next two steps
    onward = np.append(~corner[1:-1], False)[:, None]  # step k+1 belongs to the same piece as step k
    ahead = np.where(onward, 1.5 * steps - 0.5 * np.concatenate([steps[1:], steps[-1:]]), steps)
    leaving = np.where(corner[:-1, None], ahead, central[:-1])
    # reaching sample k (k > 0): the same, looking back
    backward = np.insert(~corner[1:-1], 0, False)[:, None]  # step k-2 belongs to the same piece as step k-1
    behind = np.where(backward, 1.5 * steps - 0.5 * np.concatenate([steps[:1], steps[:-1]]), steps)
    reaching = np.where(corner[1:, None], behind, central[1:])
    s = (np.arange(CURVE_POINTS_PER_STEP) / CURVE_POINTS_PER_STEP)[None, :, None]
    s2, s3 = s * s, s * s * s
    p0, p1, v0, v1 = q[:-1, None], q[1:, None], leaving[:, None], reaching[:, None]
    between = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * v0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * v1
    dense = np.concatenate([between.reshape(-1, 5), q[-1:]])
    travel = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))])
    return DenseCurve(first, tcp_positions(robot, dense), travel)


def hermite(
    times: np.ndarray, positions: np.ndarray, velocities: np.ndarray, a: int, b: int, at: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The cubic Hermite spline between points ``a`` and ``b`` (positions ``(N, 5)`` degrees, velocities
    ``(N, 5)`` deg/s at ``times`` ``(N,)`` s), as a joint trajectory controller interpolates a segment given
    positions and velocities; its positions and velocities at the times ``at`` ``(M,)`` -> ``(M, 5)`` each."""
    span = times[b] - times[a]
    s = ((at - times[a]) / span)[:, None]
    s2, s3 = s * s, s * s * s
    p0, p1, v0, v1 = positions[a], positions[b], velocities[a] * span, velocities[b] * span
    position = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * v0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * v1
    rate = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * v0 + (6 * s - 6 * s2) * p1 + (3 * s2 - 2 * s) * v1) / span
    return position, rate


def hermite_fits(
    robot: RobotModel,
    times: np.ndarray,
    joints: np.ndarray,
    velocities: np.ndarray,
    positions: np.ndarray,
    tolerance: float,
    a: int,
    b: int,
) -> bool:
    """Whether the spline from point ``a`` to point ``b`` (see :func:`hermite`) puts the TCP within
    ``tolerance`` mm of the planned ``positions`` ``(N, 3)`` at every planned time between, with no joint
    faster than its maximum there."""
    if b == a + 1:
        return True
    at = times[a + 1 : b]
    moved, rate = hermite(times, joints, velocities, a, b, at)
    if (np.abs(rate) > robot_speed_limit(robot)).any():
        return False
    return bool((np.linalg.norm(tcp_positions(robot, moved) - positions[a + 1 : b], axis=1) <= tolerance).all())


def robot_speed_limit(robot: RobotModel) -> np.ndarray:
    """``(5,)`` deg/s: each joint's maximum speed, with room for the rounding of a time law that reaches it."""
    return np.asarray(robot.max_joint_speed) * (1 + 1e-9) + 1e-12

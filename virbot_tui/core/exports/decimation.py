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


def joint_linear_error(robot: RobotModel, joints: np.ndarray, positions: np.ndarray, a: int, b: int) -> float:
    """The largest distance (mm) between the planned TCP and the TCP of the joint-linear move from sample
    ``a`` to sample ``b`` (every joint turning at once, in proportion, as a controller's joint move does).

    ``joints`` ``(N, 5)`` degrees and ``positions`` ``(N, 3)`` mm are the planned samples. Each sample between
    is compared with the move where it has done the same share of its joint travel (the running length of
    the planned joint path, over all of it), and so is the middle of every step between two samples with the
    middle of the planned chord there: a bound on how far either path strays from the other.
    """
    planned = joints[a : b + 1]
    steps = np.linalg.norm(np.diff(planned, axis=0), axis=1)
    travel = np.concatenate([[0.0], np.cumsum(steps)])
    share = travel / travel[-1] if travel[-1] > 0 else np.zeros_like(travel)
    share = np.concatenate([share, 0.5 * (share[:-1] + share[1:])])
    targets = positions[a : b + 1]
    targets = np.concatenate([targets, 0.5 * (targets[:-1] + targets[1:])])
    moved = joints[a] + share[:, None] * (joints[b] - joints[a])
    return float(np.linalg.norm(tcp_positions(robot, moved) - targets, axis=1).max())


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


@dataclass(frozen=True)
class SplineStretch:
    """What the controller's spline through kept points is measured against, over the unique-time points of
    one goal (``K`` of them) on ``robot``: ``times`` ``(K,)`` s, ``joints`` ``(K, 5)`` degrees,
    ``velocities`` ``(K, 5)`` deg/s (0 at rests), ``positions`` ``(K, 3)`` planned TCP mm; ``middles``
    ``(K-1, 3)`` the TCP halfway in time between two points (the forward kinematics of the joints' mean),
    so that the spline is checked between the planned samples too; ``speed_limit`` (deg/s) and
    ``acceleration_limit`` (deg/s²) ``(5,)``."""

    robot: RobotModel
    times: np.ndarray
    joints: np.ndarray
    velocities: np.ndarray
    positions: np.ndarray
    middles: np.ndarray
    speed_limit: np.ndarray
    acceleration_limit: np.ndarray

    @classmethod
    def of(
        cls,
        robot: RobotModel,
        times: np.ndarray,
        joints: np.ndarray,
        velocities: np.ndarray,
        speed_limit: np.ndarray,
        acceleration_limit: np.ndarray,
    ) -> SplineStretch:
        """The stretch of points at strictly increasing ``times`` (see the class)."""
        return cls(
            robot,
            times,
            joints,
            velocities,
            tcp_positions(robot, joints),
            tcp_positions(robot, 0.5 * (joints[1:] + joints[:-1])),
            speed_limit,
            acceleration_limit,
        )


def spline_peaks(stretch: SplineStretch, a: int, b: int) -> tuple[np.ndarray, np.ndarray]:
    """The largest speed (deg/s) and acceleration (deg/s²) of each joint ``(5,)`` anywhere on the cubic
    Hermite spline from point ``a`` to point ``b`` (see :func:`hermite`), in closed form: the speed is a
    quadratic in time (its largest at an end or at its vertex), the acceleration linear (at an end)."""
    span = stretch.times[b] - stretch.times[a]
    p0, p1 = stretch.joints[a], stretch.joints[b]
    m0, m1 = stretch.velocities[a] * span, stretch.velocities[b] * span
    # v(s) * span = c2 s² + c1 s + m0 over s in [0, 1]
    c2, c1 = 6 * (p0 - p1) + 3 * (m0 + m1), -6 * (p0 - p1) - 4 * m0 - 2 * m1
    vertex = np.clip(np.divide(-c1, 2 * c2, out=np.zeros(5), where=c2 != 0), 0.0, 1.0)
    at_vertex = (c2 * vertex + c1) * vertex + m0
    speed = np.maximum.reduce([np.abs(m0), np.abs(m1), np.abs(at_vertex)]) / span
    acceleration = np.maximum(np.abs(c1), np.abs(2 * c2 + c1)) / (span * span)
    return speed, acceleration


def within_limits(stretch: SplineStretch, a: int, b: int) -> bool:
    """Whether every joint keeps within its speed and acceleration limits anywhere on the spline from point
    ``a`` to point ``b``."""
    speed, acceleration = spline_peaks(stretch, a, b)
    return bool(
        (speed <= _with_room(stretch.speed_limit)).all()
        and (acceleration <= _with_room(stretch.acceleration_limit)).all()
    )


def hermite_fits(stretch: SplineStretch, tolerance: float, a: int, b: int, *, limited: bool = True) -> bool:
    """Whether the controller's spline from point ``a`` to point ``b`` (see :func:`hermite`) puts the TCP
    within ``tolerance`` mm of the plan at every point's time between and halfway between two points, and
    (``limited``) keeps within the joints' limits (:func:`within_limits`)."""
    if b == a + 1:
        return True
    if limited and not within_limits(stretch, a, b):
        return False
    times = stretch.times
    middle_times = 0.5 * (times[a:b] + times[a + 1 : b + 1])
    at = np.concatenate([times[a + 1 : b], middle_times])
    moved, _ = hermite(times, stretch.joints, stretch.velocities, a, b, at)
    planned = np.concatenate([stretch.positions[a + 1 : b], stretch.middles[a:b]])
    return bool((np.linalg.norm(tcp_positions(stretch.robot, moved) - planned, axis=1) <= tolerance).all())


def _with_room(limit: np.ndarray) -> np.ndarray:
    """A limit with room for the rounding of a time law that reaches it exactly."""
    return limit * (1 + 1e-9) + 1e-12

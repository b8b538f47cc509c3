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

import numpy as np

from ..robot import RobotModel


def tcp_positions(robot: RobotModel, joints: np.ndarray) -> np.ndarray:
    """``(N, 5)`` joints, degrees -> ``(N, 3)`` TCP x, y, z mm: the closed form of the 5R chain (the same as
    ``robot.fk`` for this family of arms, without its checks and matrices, for the searches' many calls)."""
    q = np.radians(joints)
    shoulder = q[:, 1]
    elbow = shoulder + q[:, 2]
    pitch = elbow + q[:, 3]
    radial = robot.a1 + robot.a2 * np.cos(shoulder) + robot.a3 * np.cos(elbow) + robot.d5 * np.cos(pitch)
    out = np.empty((len(q), 3))
    out[:, 0] = radial * np.cos(q[:, 0])
    out[:, 1] = radial * np.sin(q[:, 0])
    out[:, 2] = robot.d1 + robot.a2 * np.sin(shoulder) + robot.a3 * np.sin(elbow) + robot.d5 * np.sin(pitch)
    return out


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

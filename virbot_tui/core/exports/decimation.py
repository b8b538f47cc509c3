"""What the search for fewer points along a planned path (``batch_fit``) measures: the planned curve between
the samples, and the two ways a controller moves between kept points (a joint-linear move, the cubic
spline of a joint trajectory controller, with each joint's largest speed and acceleration on it in closed
form).

Units: joints degrees, times seconds, positions mm; arrays document their shapes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..robot import RobotModel


def tcp_positions(robot: RobotModel, joints: np.ndarray) -> np.ndarray:
    """``(N, 5)`` joints, degrees -> ``(N, 3)`` TCP x, y, z mm: ``robot.fk`` without its checks, for the
    searches' many calls."""
    return robot.fk_trusted(joints)[:, :3]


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
    times: np.ndarray,
    positions: np.ndarray,
    velocities: np.ndarray,
    a: int | np.ndarray,
    b: int | np.ndarray,
    at: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """The cubic Hermite spline between points ``a`` and ``b`` (positions ``(N, 5)`` degrees, velocities
    ``(N, 5)`` deg/s at ``times`` ``(N,)`` s), as a joint trajectory controller interpolates a segment given
    positions and velocities; its positions and velocities at the times ``at`` ``(M,)`` -> ``(M, 5)`` each.
    ``a`` and ``b`` are one segment's points, or ``(M,)``: each time's own segment."""
    span = np.asarray(times[b] - times[a])[..., None]
    s = (at - times[a])[:, None] / span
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
            np.asarray(speed_limit, dtype=float),
            np.asarray(acceleration_limit, dtype=float),
        )


def spline_peaks(stretch: SplineStretch, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The largest speed (deg/s) and acceleration (deg/s²) of each joint, ``(M, 5)`` each, anywhere on the
    cubic Hermite spline (see :func:`hermite`) from point ``a`` to point ``b`` of each pair ``(M,)``, in
    closed form: the speed is a quadratic in time (its largest at an end or at its vertex), the acceleration
    linear (at an end)."""
    span = (stretch.times[b] - stretch.times[a])[:, None]
    p0, p1 = stretch.joints[a], stretch.joints[b]
    m0, m1 = stretch.velocities[a] * span, stretch.velocities[b] * span
    # v(s) * span = c2 s² + c1 s + m0 over s in [0, 1]
    c2, c1 = 6 * (p0 - p1) + 3 * (m0 + m1), -6 * (p0 - p1) - 4 * m0 - 2 * m1
    vertex = np.clip(np.divide(-c1, 2 * c2, out=np.zeros_like(c2), where=c2 != 0), 0.0, 1.0)
    at_vertex = (c2 * vertex + c1) * vertex + m0
    speed = np.maximum(np.maximum(np.abs(m0), np.abs(m1)), np.abs(at_vertex)) / span
    acceleration = np.maximum(np.abs(c1), np.abs(2 * c2 + c1)) / (span * span)
    return speed, acceleration


def within_limits(
    stretch: SplineStretch, a: np.ndarray, b: np.ndarray, allowed: tuple[np.ndarray, np.ndarray] | None = None
) -> np.ndarray:
    """``(M,)`` bool: whether every joint keeps within its speed and acceleration limits anywhere on the
    spline from point ``a`` to point ``b`` of each pair ``(M,)``; ``allowed``: other limits than the
    stretch's, speeds and accelerations ``(M, 5)`` (each pair its own)."""
    speed_limit, acceleration_limit = (stretch.speed_limit, stretch.acceleration_limit) if allowed is None else allowed
    speed, acceleration = spline_peaks(stretch, a, b)
    fast = (speed <= with_room(speed_limit)).all(axis=1)
    return fast & (acceleration <= with_room(acceleration_limit)).all(axis=1)


def with_room(limit: np.ndarray) -> np.ndarray:
    """A limit with room for the rounding of a time law that reaches it exactly."""
    return np.asarray(limit) * (1 + 1e-9) + 1e-12

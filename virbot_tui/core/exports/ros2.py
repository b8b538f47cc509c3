"""The timed trajectory as goals of a ROS 2 ``joint_trajectory_controller`` (REFERENCE §8): one goal per stretch
between gripper commands (the gripper is not a joint of that controller), each a list of points with
positions, velocities and a strictly increasing time from the stretch's start.

Points: the samples of one time are merged (the controller refuses two points at the same time), every rest of
the arm (the end of each move) is kept, and between rests the greedy search of ``batch_fit`` (every stretch
between two rests at once, in blocks) keeps the fewest points whose cubic Hermite segments (the controller's
interpolation from positions and velocities) put the TCP within the tolerance of the plan at every planned
sample's time and halfway between two, with no joint above its maximum speed or acceleration anywhere on the
segment: the arm's limits, and no more than scorbot_ros2's ER-4pc controller allows (checked in closed form,
``decimation.within_limits``). The points' velocities are chosen for that spline (``knot_velocities``: 0 at
every rest, elsewhere within the accelerations between neighbouring points wherever the plan allows); where
even the spline to the next point breaks a limit, the search allows no more than that spline asks. A goal
whose time its message cannot hold is refused.
Units: degrees, deg/s and seconds here; the writer turns them into radians.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..diagnostics import EXPORT_REFUSED, Diagnostic
from ..planning import Samples
from ..robot import RobotModel
from ..statements import Gripper, Statement
from .batch_fit import furthest_fits, greedy_points, hermite_fits, stretch_blocks
from .decimation import SplineStretch, spline_peaks, within_limits
from .knot_velocities import spline_velocities

NANOSECONDS = 1_000_000_000
# builtin_interfaces/Duration: ``int32 sec`` and ``uint32 nanosec`` (below a second here).
LONGEST_GOAL_SECONDS = 2**31 - 1
# scorbot_ros2's ER-4pc controller (scorbot_description/config/er_4pc_calibration.yaml, max_velocity_rad_s and
# max_accel_rad_s2): it clamps each joint to these, so a goal beyond them leaves the path.
CONTROLLER_SPEED_LIMIT = tuple(np.degrees([0.35, 0.45, 0.45, 1.4, 1.8]).tolist())  # deg/s
CONTROLLER_ACCELERATION_LIMIT = tuple(np.degrees([1.0, 1.0, 1.0, 3.0, 3.0]).tolist())  # deg/s²


@dataclass(frozen=True)
class TrajectoryGoal:
    """One goal: ``joints`` ``(K, 5)`` degrees, ``velocities`` ``(K, 5)`` deg/s, ``nanoseconds`` ``(K,)`` int64
    from the goal's start (strictly increasing, the first 0); ``peak_speed`` (deg/s) and ``peak_acceleration``
    (deg/s²) ``(5,)``: each joint's largest on the controller's spline through the points; ``after``: the
    gripper statements (their indexes) done since the goal before, ``statements``: the indexes of the motion
    statements it runs."""

    joints: np.ndarray
    velocities: np.ndarray
    nanoseconds: np.ndarray
    peak_speed: np.ndarray
    peak_acceleration: np.ndarray
    after: tuple[int, ...]
    statements: tuple[int, ...]

    @property
    def duration(self) -> float:
        return float(self.nanoseconds[-1]) / NANOSECONDS


@dataclass(frozen=True)
class TrajectoryGoals:
    goals: list[TrajectoryGoal]
    trailing: tuple[int, ...]  # gripper statements after the last goal, with nothing moving after them
    refusals: list[Diagnostic]  # errors at their statements: no goal may be written

    @property
    def points(self) -> int:
        return sum(len(goal.nanoseconds) for goal in self.goals)


def trajectory_goals(
    samples: Samples, statements: Sequence[Statement], robot: RobotModel, tolerance: float
) -> TrajectoryGoals:
    """The goals of a clean plan's ``samples``; ``tolerance`` in mm (see the module's docstring)."""
    gripping = _gripping(samples, statements)
    refusals = _too_long(samples, statements, gripping)
    if refusals:
        return TrajectoryGoals([], (), refusals)
    grips = np.flatnonzero(gripping)
    starts = [0, *grips.tolist()]
    stops = [*grips.tolist(), len(samples)]
    ends = samples.move_ends()
    goals: list[TrajectoryGoal] = []
    pending: list[int] = []
    for start, stop in zip(starts, stops, strict=True):
        if start > 0:
            pending.append(int(samples.statement[start]))
        goal = _goal(samples, ends, start, stop, robot, tolerance)
        if goal is None:
            continue
        index = samples.statement[start:stop]
        found, first = np.unique(index, return_index=True)
        moving = [s for s in found[np.argsort(first)].tolist() if s >= 0 and not _is_gripper(statements, s)]
        goals.append(TrajectoryGoal(*goal, after=tuple(pending), statements=tuple(moving)))
        pending = []
    return TrajectoryGoals(goals, tuple(pending), [])


def _gripping(samples: Samples, statements: Sequence[Statement]) -> np.ndarray:
    """``(N,)`` bool: the samples of gripper statements (a look-up per statement, not per sample)."""
    gripper = np.array([isinstance(statement, Gripper) for statement in statements] + [False], dtype=bool)
    return gripper[np.where(samples.statement >= 0, samples.statement, len(statements))]


def _too_long(samples: Samples, statements: Sequence[Statement], gripping: np.ndarray) -> list[Diagnostic]:
    """An error at the first statement whose samples come later after their goal's start than a ROS
    ``time_from_start`` holds (only a goal's own time counts, and a goal starts at each gripper command)."""
    starts = samples.t[np.maximum.accumulate(np.where(gripping, np.arange(len(samples)), 0))]
    late = np.flatnonzero(samples.t - starts > LONGEST_GOAL_SECONDS)
    if len(late) == 0:
        return []
    index = int(samples.statement[late[0]])
    message = (
        f"a ROS 2 goal would last longer here than its time_from_start can hold (sec is a 32-bit integer, at "
        f"most {LONGEST_GOAL_SECONDS} s, about 68 years): the plan reaches {samples.t[late[0]] - starts[late[0]]:.3g} s"
    )
    hint = "raise the joint speeds in [limits], or shorten the WAITs"
    return [Diagnostic.at(statements[index].span, "error", EXPORT_REFUSED, message, hint)]


def _is_gripper(statements: Sequence[Statement], index: int) -> bool:
    return index >= 0 and isinstance(statements[index], Gripper)


def _goal(
    samples: Samples, ends: np.ndarray, start: int, stop: int, robot: RobotModel, tolerance: float
) -> tuple[np.ndarray, ...] | None:
    """The points of samples ``start … stop-1``, or None when they are one point (nothing moves, no time).

    The stretches between rests are searched about ``batch_fit.POINTS_PER_BLOCK`` points at a time, each block's
    points, velocities and planned TCP made for it alone: the memory of a long goal stays that of a block
    besides the samples themselves."""
    nanoseconds = np.rint((samples.t[start:stop] - samples.t[start]) * NANOSECONDS).astype(np.int64)
    # the last sample of each run of one time stands for the run; the arm rests wherever a move ended in it
    last_of_run = np.flatnonzero(np.append(np.diff(nanoseconds) > 0, True))
    if len(last_of_run) < 2:
        return None
    run_of = np.cumsum(np.concatenate([[0], np.diff(nanoseconds) > 0]))
    rests = np.zeros(len(last_of_run), dtype=bool)
    rests[run_of[ends[start:stop]]] = True
    rests[[0, -1]] = True
    del run_of
    rest_points = np.flatnonzero(rests)
    speed_limit = np.minimum(robot.max_joint_speed, CONTROLLER_SPEED_LIMIT)
    acceleration_limit = np.minimum(robot.max_joint_acceleration, CONTROLLER_ACCELERATION_LIMIT)
    parts: list[tuple[np.ndarray, ...]] = []
    for first, last in stretch_blocks(rest_points[:-1], rest_points[1:]):
        a, b = int(rest_points[first]), int(rest_points[last])  # the block's points a … b, both rests
        kept = start + last_of_run[a : b + 1]
        times = nanoseconds[kept - start] / NANOSECONDS
        # velocity 0 at a rest; elsewhere chosen for the spline through the points (knot_velocities)
        chosen = spline_velocities(times, samples.joints[kept], rests[a : b + 1], speed_limit, acceleration_limit)
        stretch = SplineStretch.of(robot, times, samples.joints[kept], chosen, speed_limit, acceleration_limit)
        picked = greedy_points(
            rest_points[first:last] - a,
            rest_points[first + 1 : last + 1] - a,
            lambda x, y, guess, stretch=stretch: _next_points(stretch, tolerance, x, y, guess),
        )
        speed, acceleration = spline_peaks(stretch, picked[:-1], picked[1:])  # (k-1, 5) each
        skip = 1 if parts else 0  # the block's first point ends the block before
        parts.append(
            (
                stretch.joints[picked[skip:]],
                stretch.velocities[picked[skip:]],
                nanoseconds[kept[picked[skip:]] - start],
                speed.max(axis=0),
                acceleration.max(axis=0),
            )
        )
    joints, velocities, times, speeds, accelerations = zip(*parts, strict=True)
    return (
        np.concatenate(joints),
        np.concatenate(velocities),
        np.concatenate(times),
        np.max(speeds, axis=0),
        np.max(accelerations, axis=0),
    )


def _next_points(
    stretch: SplineStretch, tolerance: float, a: np.ndarray, last: np.ndarray, guess: np.ndarray
) -> np.ndarray:
    """``(M,)``: the furthest point after each ``a`` (at most its ``last``) to keep: within the tolerance and
    the limits; where even the spline to the next point breaks a limit (the plan itself does there, or its
    rounding), within the tolerance and no further beyond each limit than that spline, so that the
    controller gets no more than the plan asks rather than every sample. ``guess``: the reach to try first
    (see :func:`~.batch_fit.furthest_fits`)."""
    b = furthest_fits(a, last, lambda x, y: hermite_fits(stretch, tolerance, x, y), guess)
    strained = np.flatnonzero((b == a + 1) & (b < last))
    strained = strained[~within_limits(stretch, a[strained], b[strained])]
    if len(strained):
        speed, acceleration = spline_peaks(stretch, a[strained], b[strained])
        allowed = (
            np.tile(stretch.speed_limit, (len(stretch.times), 1)),
            np.tile(stretch.acceleration_limit, (len(stretch.times), 1)),
        )
        allowed[0][a[strained]] = np.maximum(stretch.speed_limit, speed)
        allowed[1][a[strained]] = np.maximum(stretch.acceleration_limit, acceleration)
        b[strained] = furthest_fits(
            a[strained], last[strained], lambda x, y: hermite_fits(stretch, tolerance, x, y, allowed=allowed)
        )
    return b

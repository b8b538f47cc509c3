"""The timed trajectory as goals of a ROS 2 ``joint_trajectory_controller`` (SPEC §8): one goal per stretch
between gripper commands (the gripper is not a joint of that controller), each a list of points with
positions, velocities and a strictly increasing time from the stretch's start.

Points: the samples of one time are merged (the controller refuses two points at the same time), every rest
of the arm (the end of each move) is kept, and between rests the greedy search of ``decimation`` keeps the
fewest points whose cubic Hermite segments (the controller's interpolation from positions and velocities)
put the TCP within the tolerance of the plan at every planned sample's time and halfway between two, with no
joint above its maximum speed or acceleration anywhere on the segment: the arm's limits, and no more than
scorbot_ros2's ER-4pc controller allows. A goal whose time its message cannot hold is refused.
Units: degrees, deg/s and seconds here; the writer turns them into radians.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..diagnostics import EXPORT_REFUSED, Diagnostic
from ..planning import Samples
from ..robot import RobotModel
from ..statements import Gripper, Statement
from .decimation import SplineStretch, furthest_fit, hermite_fits, spline_peaks, within_limits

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
    refusals = _too_long(samples, statements)
    if refusals:
        return TrajectoryGoals([], (), refusals)
    grips = np.flatnonzero([_is_gripper(statements, s) for s in samples.statement.tolist()])
    starts = [0, *grips.tolist()]
    stops = [*grips.tolist(), len(samples)]
    velocities = samples.joint_velocities()
    ends = samples.move_ends()
    goals: list[TrajectoryGoal] = []
    pending: list[int] = []
    for start, stop in zip(starts, stops, strict=True):
        if start > 0:
            pending.append(int(samples.statement[start]))
        goal = _goal(samples, velocities, ends, start, stop, robot, tolerance)
        if goal is None:
            continue
        index = samples.statement[start:stop]
        moving = [int(s) for s in dict.fromkeys(index.tolist()) if s >= 0 and not _is_gripper(statements, s)]
        goals.append(TrajectoryGoal(*goal, after=tuple(pending), statements=tuple(moving)))
        pending = []
    return TrajectoryGoals(goals, tuple(pending), [])


def _too_long(samples: Samples, statements: Sequence[Statement]) -> list[Diagnostic]:
    """An error at the first statement whose samples come later after their goal's start than a ROS
    ``time_from_start`` holds (only a goal's own time counts, and a goal starts at each gripper command)."""
    grips = np.array([_is_gripper(statements, s) for s in samples.statement.tolist()], dtype=bool)
    starts = samples.t[np.maximum.accumulate(np.where(grips, np.arange(len(samples)), 0))]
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
    samples: Samples,
    velocities: np.ndarray,
    ends: np.ndarray,
    start: int,
    stop: int,
    robot: RobotModel,
    tolerance: float,
) -> tuple[np.ndarray, ...] | None:
    """The points of samples ``start … stop-1``, or None when they are one point (nothing moves, no time)."""
    nanoseconds = np.rint((samples.t[start:stop] - samples.t[start]) * NANOSECONDS).astype(np.int64)
    # the last sample of each run of one time stands for the run; the arm rests wherever a move ended in it
    last_of_run = np.flatnonzero(np.append(np.diff(nanoseconds) > 0, True))
    if len(last_of_run) < 2:
        return None
    run_of = np.cumsum(np.concatenate([[0], np.diff(nanoseconds) > 0]))
    rests = np.zeros(len(last_of_run), dtype=bool)
    rests[run_of[ends[start:stop]]] = True
    rests[[0, -1]] = True
    kept = start + last_of_run
    stretch = SplineStretch.of(
        robot,
        nanoseconds[last_of_run] / NANOSECONDS,
        samples.joints[kept],
        np.where(rests[:, None], 0.0, velocities[kept]),
        np.minimum(robot.max_joint_speed, CONTROLLER_SPEED_LIMIT),
        np.minimum(robot.max_joint_acceleration, CONTROLLER_ACCELERATION_LIMIT),
    )
    chosen = [0]
    for stop_point in np.flatnonzero(rests)[1:].tolist():  # a loop per point kept, not per sample
        while chosen[-1] < stop_point:
            chosen.append(_next_point(stretch, tolerance, chosen[-1], stop_point))
    picked = np.array(chosen)
    peaks = np.array([spline_peaks(stretch, a, b) for a, b in itertools.pairwise(chosen)])  # (K-1, 2, 5)
    return (
        stretch.joints[picked],
        stretch.velocities[picked],
        nanoseconds[last_of_run][picked],
        peaks[:, 0].max(axis=0),
        peaks[:, 1].max(axis=0),
    )


def _next_point(stretch: SplineStretch, tolerance: float, a: int, last: int) -> int:
    """The furthest point after ``a`` (at most ``last``) to keep: within the tolerance and the limits; where
    even the spline to the next point breaks a limit (the plan itself does there), within the tolerance
    alone, so that the controller gets the smoothest spline the plan allows rather than every sample."""
    b = furthest_fit(a, last, lambda b: hermite_fits(stretch, tolerance, a, b))
    if b == a + 1 < last and not within_limits(stretch, a, b):
        b = furthest_fit(a, last, lambda b: hermite_fits(stretch, tolerance, a, b, limited=False))
    return b

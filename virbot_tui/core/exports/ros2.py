"""The timed trajectory as goals of a ROS 2 ``joint_trajectory_controller`` (SPEC §8): one goal per stretch
between gripper commands (the gripper is not a joint of that controller), each a list of points with
positions, velocities and a strictly increasing time from the stretch's start.

Points: the samples of one time are merged (the controller refuses two points at the same time), every rest
of the arm (the end of each move) is kept, and between rests the greedy search of ``decimation`` keeps the
fewest points whose cubic Hermite segments (the controller's interpolation from positions and velocities)
put the TCP within the tolerance of every planned sample at its time, with no joint above its maximum
speed there. Units: degrees, deg/s and seconds here; the writer turns them into radians.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..planning import Samples
from ..robot import RobotModel
from ..statements import Gripper, Statement
from .batch_fit import greedy_points, hermite_fits

NANOSECONDS = 1_000_000_000


@dataclass(frozen=True)
class TrajectoryGoal:
    """One goal: ``joints`` ``(K, 5)`` degrees, ``velocities`` ``(K, 5)`` deg/s, ``nanoseconds`` ``(K,)`` int64
    from the goal's start (strictly increasing, the first 0), ``after``: the gripper statements (their indexes)
    done since the goal before, ``statements``: the indexes of the motion statements it runs."""

    joints: np.ndarray
    velocities: np.ndarray
    nanoseconds: np.ndarray
    after: tuple[int, ...]
    statements: tuple[int, ...]

    @property
    def duration(self) -> float:
        return float(self.nanoseconds[-1]) / NANOSECONDS


@dataclass(frozen=True)
class TrajectoryGoals:
    goals: list[TrajectoryGoal]
    trailing: tuple[int, ...]  # gripper statements after the last goal, with nothing moving after them

    @property
    def points(self) -> int:
        return sum(len(goal.nanoseconds) for goal in self.goals)


def trajectory_goals(
    samples: Samples, statements: Sequence[Statement], robot: RobotModel, tolerance: float
) -> TrajectoryGoals:
    """The goals of a clean plan's ``samples``; ``tolerance`` in mm (see the module's docstring)."""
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
    return TrajectoryGoals(goals, tuple(pending))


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
) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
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
    times = nanoseconds[last_of_run] / NANOSECONDS
    joints = samples.joints[kept]
    speeds = np.where(rests[:, None], 0.0, velocities[kept])
    positions = samples.pose[kept, :3]
    rest_points = np.flatnonzero(rests)
    picked = greedy_points(
        rest_points[:-1],
        rest_points[1:],
        lambda a, b: hermite_fits(robot, times, joints, speeds, positions, tolerance, a, b),
    )
    return joints[picked], speeds[picked], nanoseconds[last_of_run][picked]

"""TOPP-RA (``toppra``, the ``[bench]`` extra) as the reference of the time law (REFERENCE §7): the same path moves,
under the same joint and TCP limits, re-timed time-optimally, beside our durations.

Each path move (GS, GP, the implicit straight move) is handed to TOPP-RA as the path its samples trace: the
joints (radians) and the TCP's arc length s (metres) as functions of s, through a spline on the samples, on a
grid FINER times the samples' (at the samples' own grid TOPP-RA's discretisation alone costs it up to 3 %).
The joints' speed and acceleration limits are TOPP-RA's joint constraints; the TCP's speed and
``acceleration`` are the limits of the arc length's own coordinate (its q′ is 1 and its q″ 0: ṡ and s̈
themselves). Both start and end at rest.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .core.planning import Plan, plan_stream
from .core.planning.laws import PathLaw
from .core.robot import RobotModel

MISSING = "toppra is not installed (pip install -e '.[bench]')"
FINER = 4


@dataclass(frozen=True)
class MoveComparison:
    """One path move: its statement, its samples, our duration and TOPP-RA's (s), TOPP-RA's grid points and
    the seconds it took to find its time law."""

    statement: int
    samples: int
    ours: float
    theirs: float
    grid_points: int
    seconds: float

    @property
    def ratio(self) -> float:
        return self.ours / self.theirs


def path_moves(result: Plan, statements: Sequence, points, params, robot: RobotModel) -> list[tuple]:
    """``(statement, rows, law)`` of each path move of ``result`` (a plan of ``statements``): ``rows`` the
    samples from the one it starts at to its last."""
    layout = plan_stream(statements, points, params, robot).layout
    moves = []
    for move, start in zip(layout.moves, layout.move_starts.tolist(), strict=True):
        if isinstance(move.law, PathLaw) and move.count >= 3:
            rows = np.arange(start, start + move.count + 1)  # the HOME row first: row k of the path is k + 1
            moves.append((int(result.samples.statement[rows[-1]]), rows, move.law))
    return moves


def toppra_time(joints: np.ndarray, pose: np.ndarray, law: PathLaw, robot: RobotModel) -> tuple[float, int, float]:
    """TOPP-RA's duration (s) of the path through the samples ``joints`` (degrees), ``pose`` ``(n, 5)`` (mm),
    its grid points and the seconds it took."""
    import toppra
    import toppra.algorithm as algorithm
    import toppra.constraint as constraint

    steps = np.linalg.norm(np.diff(pose[:, :3], axis=0), axis=1) / 1000.0
    s = np.concatenate(([0.0], np.cumsum(steps)))
    keep = np.concatenate(([True], steps > 1e-12))  # a spline needs increasing knots
    s, q = s[keep], np.radians(joints[keep])
    grid = np.interp(np.arange((len(s) - 1) * FINER + 1) / FINER, np.arange(len(s)), s)
    start = time.perf_counter()
    path = toppra.SplineInterpolator(s, np.column_stack([q, s]))
    speed = np.append(np.radians(robot.max_joint_speed), law.speed / 1000.0)
    acceleration = np.append(np.radians(robot.max_joint_acceleration), law.acceleration / 1000.0)
    instance = algorithm.TOPPRA(
        [
            constraint.JointVelocityConstraint(np.column_stack([-speed, speed])),
            constraint.JointAccelerationConstraint(np.column_stack([-acceleration, acceleration])),
        ],
        path,
        gridpoints=grid,
        parametrizer="ParametrizeConstAccel",
    )
    trajectory = instance.compute_trajectory(0.0, 0.0)
    seconds = time.perf_counter() - start
    if trajectory is None:
        raise ArithmeticError("TOPP-RA found no time law for this path")
    return float(trajectory.duration), len(grid), seconds


def compare(result: Plan, statements: Sequence, points, params, robot: RobotModel) -> list[MoveComparison]:
    """Each path move of ``result`` timed by us and by TOPP-RA (see the module's docstring)."""
    samples = result.samples
    out = []
    for statement, rows, law in path_moves(result, statements, points, params, robot):
        theirs, grid, seconds = toppra_time(samples.joints[rows], samples.pose[rows], law, robot)
        ours = float(samples.t[rows[-1]] - samples.t[rows[0]])
        out.append(MoveComparison(statement, len(rows), ours, theirs, grid, seconds))
    return out


def logs_quiet() -> None:
    """TOPP-RA logs every solve at INFO: quiet it."""
    import logging

    logging.getLogger("toppra").setLevel(logging.WARNING)

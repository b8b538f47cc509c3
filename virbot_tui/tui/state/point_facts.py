"""What the Points pane knows about points, free of Textual: joints and pose, whether the arm can stand there
(reach, limits, and what it would hit), where they are used.

Typed numbers are read, and numbers shown are written, here: the same way for every field.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ...core import RobotModel, TaughtPoint, resolve_poses
from ...core.collision import World
from ...core.program_text import tokenize_for_highlight
from ...core.robot import JOINT_NAMES


@dataclass(frozen=True, eq=False)
class PointInfo:
    """A point as the table shows it: the values it was taught with and the ones derived from them.

    Compared by identity (it holds arrays): each one worked out is news."""

    point: TaughtPoint
    joints: np.ndarray | None  # None for a Cartesian point the arm cannot reach
    pose: np.ndarray
    ok: bool  # the arm can stand there: within reach and its limits, and touching nothing
    reason: str


def describe_points(
    points: Mapping[str, TaughtPoint], robot: RobotModel, elbow: str, world: World | None = None
) -> list[PointInfo]:
    """Joints and pose of every point (IK for Cartesian ones with ``elbow``, FK for joint ones), and whether
    the arm stands there clear of the table and ``world``'s boxes, as the Control Points list checks them."""
    if not points:
        return []
    world = world or World()
    poses = resolve_poses(points, robot)
    pose_rows = np.array([poses[name] for name in points])
    solution = robot.ik(pose_rows, elbow=elbow)
    joint_rows = solution.joints.copy()
    for index, point in enumerate(points.values()):
        if point.joints is not None:
            joint_rows[index] = point.joints
    contacts = world.contacts(robot, joint_rows, pose_rows)
    infos = []
    for index, (name, point) in enumerate(points.items()):
        if point.joints is None:
            ok = bool(solution.ok[index])
            joints = joint_rows[index] if ok else None
            reason = solution.describe(index)
        else:
            joints = joint_rows[index]
            reason = limit_problem(joints, robot) or "reachable"
            ok = reason == "reachable"
        hit = contacts.find(index)
        if ok and hit is not None:  # the arm reaches it, but would stand in the table or a box
            ok, reason = False, world.describe(contacts, hit)
        infos.append(PointInfo(point, joints, poses[name], ok, reason))
    return infos


def limit_problem(joints: np.ndarray, robot: RobotModel) -> str | None:
    for index, (value, (low, high)) in enumerate(zip(joints, robot.limits, strict=True)):
        if not low <= value <= high:
            return (
                f"J{index + 1} ({JOINT_NAMES[index]}) at {value:.1f}° is beyond its limits {low:+.0f}° … {high:+.0f}°"
            )
    return None


def lines_using(program: str, name: str, first_line: int) -> list[int]:
    """File lines where the program names point ``name`` (comments do not count)."""
    lines = program.splitlines()
    return sorted(
        {
            first_line + line0
            for line0, start, end, kind in tokenize_for_highlight(program)
            if kind == "point" and lines[line0][start:end] == name
        }
    )


def parse_numbers(values: list[str], labels: tuple[str, ...]) -> tuple[float, ...] | str:
    """The typed numbers, or what is wrong with the first one that is not a finite number."""
    numbers = []
    for label, value in zip(labels, values, strict=True):
        try:
            number = float(value)
        except ValueError:
            return f"{label.split()[0]} must be a number, got {value!r}"
        if not np.isfinite(number):
            return f"{label.split()[0]} must be a finite number, got {value!r}"
        numbers.append(number)
    return tuple(numbers)


def fixed(value: float, digits: int) -> str:
    """``value`` with ``digits`` decimals, never "-0.00" for a value that rounds to zero."""
    return f"{round(float(value), digits) + 0.0:.{digits}f}"

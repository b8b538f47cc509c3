"""Control points: the poses points stand for, the pose an approach asks for there, and whether the arm
reaches it (the Control Points pane's validation and the planner's)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from ..points import TaughtPoint
from ..robot import JOINT_NAMES, IKSolution, RobotModel
from ..statements import Approach
from .validation import DIAGNOSTIC_CODE_OF_STATUS


def resolve_poses(points: Mapping[str, TaughtPoint], robot: RobotModel) -> dict[str, np.ndarray]:
    """Every point's pose ``(5,)``: joint points through FK (all at once), Cartesian ones as given."""
    joint_names = [name for name, p in points.items() if p.joints is not None]
    poses: dict[str, np.ndarray] = {}
    if joint_names:
        fk = robot.fk(np.array([points[name].joints for name in joint_names], dtype=float))
        poses.update(zip(joint_names, fk, strict=True))
    for name, p in points.items():
        if p.xyz is not None:
            poses[name] = np.array([*p.xyz, p.pitch, p.roll], dtype=float)
    return {name: poses[name] for name in points}


def approach_pose(pose: np.ndarray, approach: Approach | None, arm_pose: np.ndarray) -> np.ndarray:
    """The pose a control point asks for under ``approach``, given the arm's pose when the move starts."""
    target = pose.copy()
    if approach is None or approach is Approach.FREE:
        return target
    if approach is Approach.FIXED:
        target[3:] = arm_pose[3:]
    else:
        target[3] = approach.fixed_pitch
    return target


def describe_point_failure(
    name: str, sol: IKSolution, i: int, approach: Approach | None, elbow: str
) -> tuple[str, str, str]:
    """(code, message, hint) for control point ``name`` whose IK ``sol[i]`` failed."""
    how = (
        f"with approach {approach.value}, elbow {elbow}" if approach else f"with its own pitch and roll, elbow {elbow}"
    )
    code = DIAGNOSTIC_CODE_OF_STATUS[int(sol.code[i])]
    if code == "unreachable-point":
        side = "too close to the shoulder" if sol.too_close[i] else "too far"
        return (
            code,
            f"{name} is out of reach {how}: {sol.reach_distance[i]:.1f} mm {side}",
            "move the point toward the arm's working range, or choose another approach",
        )
    if code == "joint-limit":
        j = int(sol.limit_joint[i])
        lo, hi = sol.robot.limits[j]
        value = sol.joints[i, j]
        bound = hi if value > hi else lo
        return (
            code,
            f"{name} needs joint {j + 1} ({JOINT_NAMES[j]}) at {value:.1f}° {how}, beyond its limit of {bound:+.0f}°",
            "try another approach or elbow, or teach the point again",
        )
    return (
        code,
        f"{name} lies on the base axis {how}, where the base angle is undefined",
        "move the point at least 1 mm away from the base axis",
    )


def check_control_points(
    names: Sequence[str],
    points: Mapping[str, TaughtPoint],
    approach: Approach | None,
    elbow: str,
    robot: RobotModel,
    arm_pose: np.ndarray | None = None,
) -> list[tuple[str, bool, str]]:
    """The Control Points pane's validation: (name, reachable, reason) for each name, in order.

    ``arm_pose`` is where the arm is for FIXED (HOME by default). Unknown names are reported, not raised.
    """
    poses = resolve_poses(points, robot)
    start = robot.home_pose if arm_pose is None else arm_pose
    known = [n for n in names if n in poses]
    result: dict[str, tuple[bool, str]] = {n: (False, "no such point") for n in names if n not in poses}
    if known:
        targets = np.array([approach_pose(poses[n], approach, start) for n in known])
        sol = robot.ik(targets, elbow=elbow)
        reachable = sol.ok
        for i, n in enumerate(known):
            result[n] = (
                (True, "reachable") if reachable[i] else (False, describe_point_failure(n, sol, i, approach, elbow)[1])
            )
    return [(n, *result[n]) for n in names]

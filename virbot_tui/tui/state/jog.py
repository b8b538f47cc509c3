"""Jogging the arm like a teach pendant, free of Textual: a joint by some degrees, or the gripper along x, y, z
or about its pitch and roll by inverse kinematics, refused with the reason when the arm cannot take the step.

Shapes and units: joints ``(5,)`` degrees; a pose is x, y, z mm, pitch, roll degrees.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...core import RobotModel
from ...core.collision import World
from ...core.robot import ELBOWS, JOINT_NAMES

POSE_AXES = ("x", "y", "z", "pitch", "roll")
STEP_SIZES = (0.1, 1.0, 5.0, 10.0)  # a jog's steps: degrees, or mm along x, y and z
POSE_UNITS = ("mm", "mm", "mm", "°", "°")
FLIP_DEGREES = 90.0  # a joint swinging this far for one small step of the gripper: the arm flips


@dataclass(frozen=True)
class Step:
    """Where a jog takes the arm: its new joints, or why it stays where it is."""

    joints: np.ndarray | None
    refusal: str = ""


def joint_step(robot: RobotModel, joints: np.ndarray, joint: int, degrees: float, world: World) -> Step:
    """Turn one joint by ``degrees``, stopping at its limit (a step from the limit outwards is refused), and
    refused when the arm would hit the table or a box there (see :func:`collision_refusal`)."""
    low, high = robot.limits[joint]
    limit = high if degrees > 0 else low
    if joints[joint] == limit:
        return Step(None, f"J{joint + 1} ({JOINT_NAMES[joint]}) is at its limit {limit:+.0f}°")
    moved = np.array(joints, dtype=float)
    moved[joint] = min(max(moved[joint] + degrees, low), high)
    refusal = collision_refusal(robot, world, np.asarray(joints, dtype=float), moved)
    if refusal:
        return Step(None, f"J{joint + 1} {degrees:+g}°: {refusal}")
    return Step(moved)


def collision_refusal(robot: RobotModel, world: World, joints: np.ndarray, moved: np.ndarray) -> str | None:
    """Why the arm must not go from ``joints`` to ``moved`` (both ``(5,)`` degrees): it would hit the table
    or a box there. A step that takes an arm already touching something less deep into it is allowed, so
    that it can be jogged out."""
    contacts = world.contacts(robot, np.stack([joints, moved]))
    after = contacts.find(1)
    if after is None:
        return None
    before = contacts.find(0)
    if before is not None and contacts.depth[after] < contacts.depth[before]:
        return None
    return f"{world.describe(contacts, after)}; {world.advice(int(contacts.target[after]), 'the arm')}"


def elbow_of(robot: RobotModel, joints: np.ndarray) -> str:
    """The elbow ("up" or "down") of the IK solution that gives these joints back for their own pose."""
    pose = robot.fk(joints)[None]
    distances = [
        np.abs(robot.ik(pose, elbow=elbow, seed_base=float(joints[0])).joints[0] - joints).max() for elbow in ELBOWS
    ]
    return ELBOWS[int(np.argmin(distances))]


def cartesian_step(robot: RobotModel, joints: np.ndarray, axis: int, amount: float, world: World) -> Step:
    """Move the gripper by ``amount`` along pose ``axis`` (x, y, z mm; pitch, roll degrees), the rest of the
    pose kept, with the elbow the arm has now. Refused, with the reason, when the arm cannot reach the new
    pose, would hit something there (see :func:`collision_refusal`), or would flip (swing a joint
    FLIP_DEGREES or more for the step)."""
    joints = np.asarray(joints, dtype=float)
    target = robot.fk(joints)
    target[axis] += amount
    elbow = elbow_of(robot, joints)
    solution = robot.ik(target[None], elbow=elbow, seed_base=float(joints[0]))
    what = f"{POSE_AXES[axis]} {amount:+g}{POSE_UNITS[axis] if axis > 2 else ' mm'}"
    if not solution.ok[0]:
        return Step(None, f"{what}: {solution.describe(0)}")
    low, high = robot.limits[4]
    if axis == 4 and not low <= target[4] <= high:  # the roll is the wrist's own angle, over several turns
        return Step(None, f"{what}: J5 (roll) would pass its limit {high if amount > 0 else low:+.0f}°")
    moved = solution.joints[0]
    refusal = collision_refusal(robot, world, joints, moved)
    if refusal:
        return Step(None, f"{what}: {refusal}")
    swing = np.abs(moved - joints)
    worst = int(np.argmax(swing))
    if swing[worst] >= FLIP_DEGREES:
        return Step(
            None,
            f"{what}: J{worst + 1} ({JOINT_NAMES[worst]}) would swing {swing[worst]:.1f}° at once: the arm would "
            "flip; go round another way",
        )
    return Step(moved)

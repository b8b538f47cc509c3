"""Control points: the poses points stand for, the pose an approach asks for there, and whether the arm
reaches it (the Control Points pane's validation and the planner's)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..collision import Contacts, World
from ..points import TaughtPoint
from ..robot import JOINT_NAMES, IKSolution, RobotModel
from ..statements import Approach
from .validation import DIAGNOSTIC_CODE_OF_STATUS

NO_SUCH_POINT = "no such point"  # the reason of a listed name the workspace does not define


def resolve_poses(points: Mapping[str, TaughtPoint], robot: RobotModel) -> dict[str, np.ndarray]:
    """Every point's pose.

    Parameters
    ----------
    points : mapping of str to TaughtPoint
        Points taught in joints or in Cartesian coordinates.
    robot : RobotModel
        The arm whose forward kinematics turns joints into poses (all the points at once).

    Returns
    -------
    dict of str to ndarray (5,)
        x, y, z mm, pitch and roll degrees for each name, in the order of ``points``.
    """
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


@dataclass(frozen=True, slots=True)
class Postures:
    """How the arm stands at each of ``(M, 5)`` target poses: the IK's solution and, where it reaches a pose,
    what it hits there (``contacts``, whose rows are indices of the targets)."""

    solution: IKSolution
    contacts: Contacts
    world: World

    @classmethod
    def of(
        cls, targets: np.ndarray, robot: RobotModel, elbow: str, world: World, seed_base: float | None = None
    ) -> Postures:
        sol = robot.ik(targets, elbow=elbow, seed_base=seed_base)
        reachable = np.flatnonzero(sol.ok)
        found = world.contacts(robot, sol.joints[reachable], np.asarray(targets, dtype=float).reshape(-1, 5)[reachable])
        return cls(sol, Contacts(reachable[found.rows], found.link, found.target, found.depth), world)

    @property
    def ok(self) -> np.ndarray:
        """``(M,)`` bool: the arm reaches the pose and touches nothing there."""
        ok = self.solution.ok.copy()
        ok[self.contacts.rows] = False
        return ok

    def status(self, i: int) -> str:
        """ "ok", an IK status, or "collision"."""
        return "collision" if self.contacts.find(i) is not None else str(self.solution.status[i])

    def reason(self, i: int) -> str:
        """Why pose ``i`` can or cannot be taken, in words with the values involved."""
        k = self.contacts.find(i)
        return self.world.describe(self.contacts, k) if k is not None else self.solution.describe(i)

    def diagnose(self, i: int, name: str, approach: Approach | None, elbow: str) -> tuple[str, str, str]:
        """(code, message, hint) for control point ``name`` at the failing pose ``i``."""
        k = self.contacts.find(i)
        if k is None:
            return describe_point_failure(name, self.solution, i, approach, elbow)
        return (
            "collision",
            f"{name} is in collision {_how(approach, elbow)}: {self.world.describe(self.contacts, k)}",
            self.world.advice(int(self.contacts.target[k]), "the point"),
        )


def _how(approach: Approach | None, elbow: str) -> str:
    orientation = f"approach {approach.value}" if approach else "its own pitch and roll"
    return f"with {orientation}, elbow {elbow}"


def describe_point_failure(
    name: str, sol: IKSolution, i: int, approach: Approach | None, elbow: str
) -> tuple[str, str, str]:
    """(code, message, hint) for control point ``name`` whose IK ``sol[i]`` failed."""
    how = _how(approach, elbow)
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


@dataclass(frozen=True, slots=True)
class SolvedControlPoints:
    """A list of control points solved at once: ``known`` the names that are points (in the list's order),
    ``targets`` ``(len(known), 5)`` the poses the approach asks for there, ``postures`` the arm at them (None
    when no name is a point)."""

    names: tuple[str, ...]
    known: list[str]
    targets: np.ndarray
    postures: Postures | None
    approach: Approach | None
    elbow: str

    def checks(self) -> list[tuple[str, bool, str]]:
        """(name, ok, reason) for each name, in order: see :func:`check_control_points`."""
        result: dict[str, tuple[bool, str]] = {n: (False, NO_SUCH_POINT) for n in self.names}
        if self.postures is not None:
            ok = self.postures.ok
            for i, n in enumerate(self.known):
                reason = "reachable" if ok[i] else self.postures.diagnose(i, n, self.approach, self.elbow)[1]
                result[n] = (bool(ok[i]), reason)
        return [(n, *result[n]) for n in self.names]


def solve_control_points(
    names: Sequence[str],
    points: Mapping[str, TaughtPoint],
    approach: Approach | None,
    elbow: str,
    robot: RobotModel,
    arm_pose: np.ndarray | None = None,
    world: World | None = None,
) -> SolvedControlPoints:
    """The listed points' postures under ``approach`` (``arm_pose``, HOME by default, is where the arm is for
    FIXED), in ``world`` (the table alone by default), all in one IK call."""
    listed = {name: points[name] for name in dict.fromkeys(names) if name in points}
    poses = resolve_poses(listed, robot)
    start = robot.home_pose if arm_pose is None else arm_pose
    known = [n for n in names if n in poses]
    targets = np.array([approach_pose(poses[n], approach, start) for n in known]).reshape(-1, 5)
    postures = Postures.of(targets, robot, elbow, world or World()) if known else None
    return SolvedControlPoints(tuple(names), known, targets, postures, approach, elbow)


def check_control_points(
    names: Sequence[str],
    points: Mapping[str, TaughtPoint],
    approach: Approach | None,
    elbow: str,
    robot: RobotModel,
    arm_pose: np.ndarray | None = None,
    world: World | None = None,
) -> list[tuple[str, bool, str]]:
    """The Control Points pane's validation, by inverse kinematics.

    Parameters
    ----------
    names : sequence of str
        The control points, in order; unknown names are reported, not raised.
    points : mapping of str to TaughtPoint
        The taught points.
    approach : Approach or None
        The approach the points are taken with (None: as taught).
    elbow : {"up", "down"}
    robot : RobotModel
    arm_pose : ndarray (5,), optional
        Where the arm is for FIXED (HOME by default).
    world : World, optional
        The table alone by default, or with the workspace's boxes.

    Returns
    -------
    list of (str, bool, str)
        (name, ok, reason) for each name: ok when the arm reaches the point without touching the table or a
        box; the reason says why not (unreachable by how far, a joint's limit, the base axis, a collision).
    """
    return solve_control_points(names, points, approach, elbow, robot, arm_pose, world).checks()

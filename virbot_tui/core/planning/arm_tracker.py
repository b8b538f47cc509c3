"""The arm followed through a program as the layout lays its statements out, and the pieces every motion is
made of.

:class:`ArmTracker` holds where the arm is, how it stands, its gripper, and the moves and diagnostics so far;
its methods are what the layout's statements share: adding a move with its law (REFERENCE §7), arriving at a
target (or being lost there), checking control points and reporting their errors (REFERENCE §9), the elbow
change and the implicit straight move. The statements themselves, one method each, are ``layout``'s.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..collision import World
from ..curves import COLLINEAR_MM
from ..diagnostics import Diagnostic
from ..robot import OK, RobotModel
from ..statements import Approach, GoCircular, GoSmooth, PointRef, Statement
from .laws import JointLaw, PathLaw, joint_trapezoid
from .samples import GRIPPER_OPEN, ControlPointCheck, PlanParameters, Samples
from .sampling import HoldMove, LineMove, Move
from .solved_poses import SolvedPoses

# Two positions this close are one place: two control points in a row, or the arm's and a statement's first
# pose (whose angles ``layout`` also compares).
SAME_PLACE_MM = 1e-6
# Samples of a move that only turns the gripper, solved to find how fast its joints turn per unit of progress.
_TURN_PROBES = 64


@dataclass(slots=True)
class ArmTracker:
    """The arm followed through a program: where it is, how it stands, its gripper, and the moves so far."""

    poses: Mapping[str, np.ndarray]
    params: PlanParameters
    robot: RobotModel
    world: World
    ik: SolvedPoses = field(init=False)
    statements: Sequence[Statement] = ()
    pose: np.ndarray = field(init=False)
    joints: np.ndarray = field(init=False)
    # The line of the motion that left the arm at a target it cannot take (out of reach, beyond a limit, on
    # the base axis or in collision), reported there, or None: until a motion ends where the arm can stand,
    # or a HOME, where the arm is is not known and the moves from there are not checked.
    lost: int | None = None
    gripper: int = GRIPPER_OPEN
    speed: float = field(init=False)  # of the TCP along GS and GP: the parameter's, until a SPEED
    moves: list[Move] = field(default_factory=list)
    gripper_during: list[int] = field(default_factory=list)
    diagnostics: list[Diagnostic] = field(default_factory=list)
    checks: list[ControlPointCheck] = field(default_factory=list)
    reported: set[tuple[int, str]] = field(default_factory=set)
    causes: dict[int, int] = field(default_factory=dict)
    unchecked: set[int] = field(default_factory=set)
    path_laws: dict[float, PathLaw] = field(default_factory=dict)
    joint_laws: dict[bytes, JointLaw] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.ik = SolvedPoses(self.robot, self.params.elbow, self.world)
        self.pose = self.robot.home_pose.copy()
        self.joints = self.robot.home_joints.copy()
        self.speed = self.params.speed

    # -- the pieces of a motion -------------------------------------------------------------------------

    def add(self, move: Move, turning: bool = False) -> None:
        """Add a move; a path move (its law not set) is timed along its path at the current speed, or, when
        ``turning`` (its TCP stands still and only the gripper turns), as a joint move."""
        if move.law is None:
            move.law = self.turning_law(move) if turning else self.path_law()
        if self.lost is not None:
            self.not_checked(move)
        self.moves.append(move)
        self.gripper_during.append(self.gripper)

    def not_checked(self, move: Move) -> None:
        """A move from where the arm cannot stand is not checked: a motion says so once, unless its statement
        has an error of its own; a stand (OPEN, CLOSE, WAIT) is where that failure was reported."""
        statement = self.statements[move.statement]
        last = len(self.moves) - 1  # a statement's moves come one after the other
        said = last in self.unchecked and self.moves[last].statement == move.statement
        self.unchecked.add(len(self.moves))
        if isinstance(move, HoldMove) or move.statement in self.causes or said:
            return
        before = f"line {self.lost}" if self.lost != statement.span.line else "the statement before it on this line"
        # a GS's curve starts at its first point, and is checked
        what = (
            f"the move to {statement.points[0].name} is not checked"
            if isinstance(statement, GoSmooth)
            else "not checked"
        )
        self.diagnostics.append(
            Diagnostic.at(
                statement.span,
                "warning",
                "not-checked",
                f"{what}: the arm's pose before this line is unknown because {before} failed",
                f"fix {before} first: this line is checked once the arm can stand where that one leaves it",
            )
        )

    def path_law(self) -> PathLaw:
        """The law of a path move at the current speed: one object a speed, shared by its moves (laws are
        values), not one a move."""
        law = self.path_laws.get(self.speed)
        if law is None:
            law = self.path_laws[self.speed] = PathLaw(self.speed, self.params.acceleration)
        return law

    def joint_law(self, rate: np.ndarray) -> JointLaw:
        """A joint move's law: its joints turn ``rate`` ``(5,)`` degrees per unit of progress (at most). One
        law a rate (laws are values): a program's HOMEs mostly start from a few postures."""
        key = rate.tobytes()
        law = self.joint_laws.get(key)
        if law is None:
            robot = self.robot
            profile = joint_trapezoid(
                rate, robot.max_joint_speed, robot.max_joint_acceleration, self.params.joint_speed
            )
            law = self.joint_laws[key] = JointLaw(profile)
        return law

    def turning_law(self, move: Move) -> JointLaw:
        """A move that only turns the gripper, timed as a joint move by how fast its joints turn at most."""
        rows = np.unique(np.linspace(0, move.count, _TURN_PROBES + 1).round().astype(int))[1:]
        probes = Samples.empty(len(rows))
        for i, row in enumerate(rows):  # a few samples of the move, at layout time
            move.fill(int(row) - 1, int(row), probes.view(i, i + 1), self.robot)
        joints = self.robot.ik(probes.pose, elbow=self.params.elbow, seed_base=self.joints[0]).joints
        steps = np.abs(np.diff(np.vstack([self.joints, joints]), axis=0))
        progress = np.diff(np.r_[0, rows]) / move.count
        return self.joint_law((steps / progress[:, None]).max(axis=0))

    def arrive(self, index: int, pose: np.ndarray) -> None:
        """Statement ``index`` ends its motion at ``pose``, the arm standing as the IK solves it from where it
        was, or lost there (see ``lost``)."""
        joints, code, touches = self.ik.standing(pose, self.joints[0])
        self.pose, self.joints = pose.copy(), joints
        self.lost = None if code == OK and not touches else self.statements[index].span.line

    def error(self, index: int, diagnostic: Diagnostic) -> None:
        """An error of statement ``index`` found by the layout; its first is what the path's failures fold
        under."""
        self.causes.setdefault(index, len(self.diagnostics))
        self.diagnostics.append(diagnostic)

    def solve(self, pose: np.ndarray) -> np.ndarray:
        return self.ik.solve(pose[None], self.joints[0]).joints[0]

    def check_points(
        self, index: int, refs: Sequence[PointRef], targets: np.ndarray, approach: Approach | None
    ) -> None:
        clear = self.ik.clear(targets)
        postures = None
        for i, ref in enumerate(refs):
            if clear is not None and clear[i]:
                self.checks.append(ControlPointCheck(index, ref, targets[i], "ok", "reachable"))
                continue
            postures = postures or self.ik.postures(targets, self.joints[0])
            if postures.ok[i]:
                self.checks.append(ControlPointCheck(index, ref, targets[i], "ok", "reachable"))
                continue
            code, message, hint = postures.diagnose(i, ref.name, approach, self.params.elbow)
            self.checks.append(ControlPointCheck(index, ref, targets[i], postures.status(i), message))
            self.error(index, Diagnostic.at(ref.span, "error", code, message, hint))
            self.reported.add((index, code))

    def check_duplicates(self, index: int, refs: Sequence[PointRef], targets: np.ndarray) -> bool:
        """Report consecutive control points at one place; True when that is an error (REFERENCE §9)."""
        steps = np.abs(np.diff(targets[:, :3], axis=0)).max(axis=1)
        parameterization = self.params.parameterization
        uniform = parameterization == "uniform"
        for i in np.flatnonzero(steps <= SAME_PLACE_MM):
            first, second = refs[i].name, refs[i + 1].name
            same = f"{first} and {second} are the same place" if first != second else f"{first} is listed twice"
            if uniform:
                message = f"{same}: the arm stops there, inside the smooth move"
                hint = f"remove one of them from the GS, or split the GS in two at {second}"
            else:
                message = f"{same}: a {parameterization} curve has no knot interval between them"
                hint = 'remove one of them from the GS, or use parameterization = "uniform"'
            if uniform:
                self.diagnostics.append(Diagnostic.at(refs[i + 1].span, "warning", "duplicate-point", message, hint))
            else:
                self.error(index, Diagnostic.at(refs[i + 1].span, "error", "duplicate-point", message, hint))
        return not uniform and bool((steps <= SAME_PLACE_MM).any())

    def degenerate_arc(self, index: int, statement: GoCircular, why: str) -> None:
        end, via = statement.end.name, statement.via.name
        x, y, z = self.pose[:3]
        here = f"the arm's position (x {x:.1f}, y {y:.1f}, z {z:.1f} mm)"
        message = {
            "end": f"the arc's end {end} is {here}: no single circle passes through two places",
            "via": f"{via}, the point the arc passes through, is {here}: the arc has only two places",
            "via-end": f"{via}, the point the arc passes through, is its end {end}: the arc has only two places",
            "line": f"{here}, {via} and {end} lie on one line (within {COLLINEAR_MM:g} mm): no circle passes "
            "through them",
        }[why]
        hint = (
            f"use GP for a straight move, or move {via} off that line"
            if why == "line"
            else f"an arc needs three different places: where the arm is, {via} and {end}"
        )
        self.error(index, Diagnostic.at(statement.span, "error", "degenerate-arc", message, hint))

    def change_elbow(self, index: int, statement: Statement, name: str, target: np.ndarray, segment: int) -> bool:
        """A joint move to ``target`` when reaching it means changing the elbow first (HOME is elbow up)."""
        elbow = _elbow_of(self.joints)
        if elbow == self.params.elbow:
            return False
        self.diagnostics.append(
            Diagnostic.at(
                statement.span,
                "warning",
                "implicit-move",
                f"the arm is elbow {elbow} and the program runs elbow {self.params.elbow}: "
                f"it moves to {name} in joint space first, to change its elbow",
                f"the path from HOME to {name} is a joint move, not a straight line; set elbow = "
                f'"{elbow}" to keep it straight',
            )
        )
        self.add(
            LineMove(
                index,
                statement.span.line,
                self.params.granularity,
                f"on the joint move to {name}",
                start=self.joints.copy(),
                end=(end := self.solve(target)),
                joint_space=True,
                segment_index=segment,
                law=self.joint_law(end - self.joints),
            )
        )
        return True

    def implicit_move(self, index: int, statement: GoSmooth, name: str, target: np.ndarray) -> None:
        """The straight move a GS gets to its first point when it does not start where the arm is."""
        distance = float(np.linalg.norm(target[:3] - self.pose[:3]))
        turn = float(np.abs(target[3:] - self.pose[3:]).max())
        what = f"{distance:.1f} mm" if distance > SAME_PLACE_MM else f"turning the gripper {turn:.1f}°"
        self.diagnostics.append(
            Diagnostic.at(
                statement.span,
                "warning",
                "implicit-move",
                f"the arm is not at {name}: a straight move to it is added first ({what})",
                f"add 'GP {statement.approach.value} {name};' before this line to make the move explicit",
            )
        )
        self.add(
            LineMove(
                index,
                statement.span.line,
                self.params.granularity,
                f"on the implicit move to {name}",
                start=self.pose.copy(),
                end=target.copy(),
                segment_index=-1,
            ),
            turning=distance <= SAME_PLACE_MM,
        )


def _elbow_of(joints: np.ndarray) -> str:
    return "up" if joints[2] <= 0 else "down"

"""The layout: a program laid out statement by statement into moves, solving only its control points.

:class:`_LayoutBuilder` follows the arm through the program, one method per kind of statement, as the
language's parser reads one; the sampling of the moves comes later (``sampling``). A new statement is a new
method and a new ``case`` in :meth:`_LayoutBuilder.lay_out`; what it needs to know about the arm (its pose,
joints, gripper) is the builder's state.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..collision import World
from ..curves import COLLINEAR_MM, DegenerateArc, arc_frame, spline_coefficients_trusted
from ..diagnostics import Diagnostic
from ..robot import OK, RobotModel
from ..statements import (
    Approach,
    GoCircular,
    GoPosition,
    GoSmooth,
    Gripper,
    Home,
    PointRef,
    SetSpeed,
    Statement,
    Wait,
)
from .control_points import approach_pose
from .laws import GRIPPER_SECONDS, HoldLaw, JointLaw, PathLaw, joint_trapezoid
from .samples import GRIPPER_CLOSED, GRIPPER_OPEN, ControlPointCheck, PlanParameters, Samples
from .sampling import ArcMove, HoldMove, LineMove, Move, MoveColumns, SplineMove
from .solved_poses import SolvedPoses

# A statement starts "where the arm is" when its first pose is this close to the arm's.
_SAME_PLACE_MM = 1e-6
_SAME_ANGLE_DEG = 1e-6
# Samples of a move that only turns the gripper, solved to find how fast its joints turn per unit of progress.
_TURN_PROBES = 64


@dataclass(slots=True)
class Layout:
    start_pose: np.ndarray
    start_joints: np.ndarray
    moves: list[Move]
    gripper_after: list[int]  # gripper state during each move
    diagnostics: list[Diagnostic]
    control_points: list[ControlPointCheck]
    # (statement, diagnostic code) of the failures already reported at a control point. The path is checked
    # again once the point is fixed, so the same failure is not also reported along the path.
    reported: set[tuple[int, str]]
    # statement -> the index in diagnostics of its first error found here (a control point the arm cannot
    # take, a degenerate arc, …): the failures along its path are folded under it (validation.fold).
    causes: dict[int, int]
    # The moves that start where the arm cannot stand (after a motion to a target it cannot take): their
    # failures are not checked, the statement gets a not-checked warning instead.
    unchecked: set[int]
    move_starts: np.ndarray = field(init=False)  # (moves,) the row of the path (after HOME) each move starts at
    columns: MoveColumns = field(init=False)  # what the filling of rows reads of every move, as arrays

    def __post_init__(self) -> None:
        self.columns = MoveColumns.of(self.moves, self.gripper_after)
        self.move_starts = np.cumsum(np.r_[0, self.columns.rows])[:-1]

    @property
    def total(self) -> int:
        return 1 + sum(m.count for m in self.moves)


def lay_out(
    statements: Sequence[Statement],
    poses: Mapping[str, np.ndarray],
    params: PlanParameters,
    robot: RobotModel,
    world: World,
) -> Layout:
    """The moves of ``statements``, whose points have the ``poses`` of ``resolve_poses``, in ``world``."""
    builder = _LayoutBuilder(poses, params, robot, world)
    builder.solve_targets_at_once(statements)
    builder.lay_out(statements)
    return Layout(
        robot.home_pose.copy(),
        robot.home_joints.copy(),
        builder.moves,
        builder.gripper_during,
        builder.diagnostics,
        builder.checks,
        builder.reported,
        builder.causes,
        builder.unchecked,
    )


@dataclass(slots=True)
class _LayoutBuilder:
    """The arm followed through a program: where it is, how it stands, its gripper, and the moves so far."""

    poses: Mapping[str, np.ndarray]
    params: PlanParameters
    robot: RobotModel
    world: World
    ik: SolvedPoses = field(init=False)
    # statement -> (the arm's pose before it, its targets), found by solve_targets_at_once
    ahead: dict[int, tuple[bytes, np.ndarray]] = field(default_factory=dict)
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

    def solve_targets_at_once(self, statements: Sequence[Statement]) -> None:
        """Solve every pose the motions will go to in one IK call, for ``lay_out`` to look up: solved one
        statement at a time, a program of 100,000 statements spends half a minute in the IK's set-up.

        A target depends on where the arm is, never on how it stands, so they are all known beforehand. A
        statement kind left out here is still laid out right, its poses solved when it asks for them.
        """
        for index, statement in enumerate(statements):
            match statement:
                case GoSmooth():
                    found = self.smooth_targets(statement)
                case GoPosition() | GoCircular():
                    found = self.position_target(statement)
                case Home():
                    found, self.pose = None, self.robot.home_pose.copy()
                case _:
                    found = None
            if found is not None:
                self.ahead[index] = (self.pose.tobytes(), found)
                self.pose = found.reshape(-1, 5)[-1]
        targets = [found.reshape(-1, 5) for _, found in self.ahead.values()]
        self.ik.solve_ahead(np.concatenate(targets) if targets else np.empty((0, 5)))
        self.pose = self.robot.home_pose.copy()

    def targets(self, index: int, statement: GoSmooth | GoPosition | GoCircular) -> np.ndarray | None:
        """The statement's targets: found ahead when the arm stands where it did then, else now."""
        before, found = self.ahead.pop(index, (None, None))
        if before == self.pose.tobytes():
            return found
        return self.smooth_targets(statement) if isinstance(statement, GoSmooth) else self.position_target(statement)

    def lay_out(self, statements: Sequence[Statement]) -> None:
        self.statements = statements
        for index, statement in enumerate(statements):
            match statement:
                case GoSmooth():
                    self.go_smooth(index, statement)
                case GoPosition():
                    self.go_position(index, statement)
                case GoCircular():
                    self.go_circular(index, statement)
                case Home():
                    self.home(index, statement)
                case Gripper():
                    self.set_gripper(index, statement)
                case SetSpeed():
                    self.speed = statement.speed
                case Wait():
                    self.wait(index, statement)

    # -- statements -----------------------------------------------------------------------------------

    def smooth_targets(self, statement: GoSmooth) -> np.ndarray | None:
        """The ``(n, 5)`` poses a GS goes through from where the arm is, or None when it is not planned."""
        if len(statement.points) < 4 or any(r.name not in self.poses for r in statement.points):
            return None  # the parser has reported it; nothing to plan
        targets = np.array([approach_pose(self.poses[r.name], statement.approach, self.pose) for r in statement.points])
        # Angles turn the short way: from the arm to the first point, then from point to point.
        targets[0, 3:] = _nearest_turn(targets[0, 3:], self.pose[3:])
        # curves.unwrap_degrees without its argument checks (the points' angles are checked numbers), and only
        # where a step is half a turn or more: elsewhere unwrapping adds 0 to every angle but the first
        angles = targets[:, 3:]
        if (np.abs(np.diff(angles, axis=0)) >= 180.0).any():
            angles[:] = np.unwrap(angles, axis=0, period=360.0)
        else:
            angles[1:] += 0.0  # as np.unwrap does (-0.0 becomes 0.0)
        return targets

    def position_target(self, statement: GoPosition | GoCircular) -> np.ndarray | None:
        """The ``(5,)`` pose a GP or a GC goes to from where the arm is, or None when it is not planned."""
        names = (
            [statement.point.name] if isinstance(statement, GoPosition) else [statement.end.name, statement.via.name]
        )
        if any(name not in self.poses for name in names):
            return None
        target = approach_pose(self.poses[names[0]], statement.approach, self.pose)
        target[3:] = _nearest_turn(target[3:], self.pose[3:])
        return target

    def go_smooth(self, index: int, statement: GoSmooth) -> None:
        targets = self.targets(index, statement)
        if targets is None:
            return
        refs = list(statement.points)
        self.check_points(index, refs, targets, statement.approach)
        first = refs[0].name
        moved = self.change_elbow(index, statement, first, targets[0], segment=-1)
        if not moved and not _same_place(self.pose, targets[0]):
            self.implicit_move(index, statement, first, targets[0])
        self.lost = None  # the curve starts at its first point, checked above
        g = self.params.granularity
        spread = np.ptp(targets, axis=0).tolist()
        varying = (0, 1, 2) + tuple(c for c in (3, 4) if spread[c] > 0)
        parameterization = self.params.parameterization
        if self.check_duplicates(index, refs, targets):
            parameterization = "uniform"  # an error was reported; the path is still laid out, to be drawn
        self.add(
            SplineMove(
                index,
                statement.span.line,
                (len(refs) - 1) * g,
                f"on the GS {statement.approach.value} path",
                coefficients=spline_coefficients_trusted(
                    targets[:, varying], self.params.tension, parameterization, targets[:, :3]
                ),
                columns=varying,
                constants={c: float(targets[0, c]) for c in (3, 4) if c not in varying},
                granularity=g,
                end_pose=targets[-1].copy(),
                refs=tuple(refs),
            ),
            turning=max(spread[:3]) <= _SAME_PLACE_MM,
        )
        self.arrive(index, targets[-1])

    def go_position(self, index: int, statement: GoPosition) -> None:
        name = statement.point.name
        target = self.targets(index, statement)
        if target is None:
            return
        self.check_points(index, [statement.point], target[None], statement.approach)
        if not self.change_elbow(index, statement, name, target, segment=0):
            self.add(
                LineMove(
                    index,
                    statement.span.line,
                    self.params.granularity,
                    f"on the GP line to {name}",
                    start=self.pose.copy(),
                    end=target,
                ),
                turning=_same_position(self.pose, target),
            )
        self.arrive(index, target)

    def go_circular(self, index: int, statement: GoCircular) -> None:
        end, via = statement.end.name, statement.via.name
        target = self.targets(index, statement)
        if target is None:
            return
        try:
            centre, axes, sweep = arc_frame(self.pose[:3], self.poses[via][:3], target[:3])
        except DegenerateArc as degenerate:
            self.degenerate_arc(index, statement, str(degenerate))
            self.check_points(index, [statement.end], target[None], statement.approach)
            g = self.params.granularity
            self.add(LineMove(index, statement.span.line, g, f"on the GC to {end}", start=self.pose.copy(), end=target))
            self.arrive(index, target)
            return
        # The gripper turns along the arc as along a GP line: at the via point it has turned that far.
        via_fraction = _angle_of(self.poses[via][:3] - centre, axes) / sweep
        via_target = np.concatenate([self.poses[via][:3], self.pose[3:] + via_fraction * (target[3:] - self.pose[3:])])
        self.check_points(index, [statement.via, statement.end], np.stack([via_target, target]), statement.approach)
        if not self.change_elbow(index, statement, end, target, segment=0):
            self.add(
                ArcMove(
                    index,
                    statement.span.line,
                    self.params.granularity,
                    f"on the GC arc through {via} to {end}",
                    start=self.pose.copy(),
                    end=target,
                    centre=centre,
                    axes=axes,
                    sweep=sweep,
                )
            )
        self.arrive(index, target)

    def home(self, index: int, statement: Home) -> None:
        self.add(
            LineMove(
                index,
                statement.span.line,
                self.params.granularity,
                "on the HOME move",
                start=self.joints.copy(),
                end=self.robot.home_joints.copy(),
                joint_space=True,
                law=self.joint_law(self.robot.home_joints - self.joints),
            )
        )
        self.pose, self.joints = self.robot.home_pose.copy(), self.robot.home_joints.copy()
        self.lost = None

    def set_gripper(self, index: int, statement: Gripper) -> None:
        self.gripper = GRIPPER_OPEN if statement.open else GRIPPER_CLOSED
        self.add(
            HoldMove(
                index,
                statement.span.line,
                1,
                "at OPEN" if statement.open else "at CLOSE",
                law=HoldLaw(GRIPPER_SECONDS),
                pose=self.pose.copy(),
                joints=self.joints.copy(),
            )
        )

    def wait(self, index: int, statement: Wait) -> None:
        self.add(
            HoldMove(
                index,
                statement.span.line,
                1,
                "at WAIT",
                law=HoldLaw(statement.seconds),
                pose=self.pose.copy(),
                joints=self.joints.copy(),
            )
        )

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
        for i in np.flatnonzero(steps <= _SAME_PLACE_MM):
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
        return not uniform and bool((steps <= _SAME_PLACE_MM).any())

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
        what = f"{distance:.1f} mm" if distance > _SAME_PLACE_MM else f"turning the gripper {turn:.1f}°"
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
            turning=distance <= _SAME_PLACE_MM,
        )


# The small tests below run once or twice a statement: on Python floats, a tenth of numpy's cost on 3 values.


def _same_position(a: np.ndarray, b: np.ndarray) -> bool:
    (ax, ay, az), (bx, by, bz) = a[:3].tolist(), b[:3].tolist()
    return abs(ax - bx) <= _SAME_PLACE_MM and abs(ay - by) <= _SAME_PLACE_MM and abs(az - bz) <= _SAME_PLACE_MM


def _same_place(a: np.ndarray, b: np.ndarray) -> bool:
    (a_pitch, a_roll), (b_pitch, b_roll) = a[3:].tolist(), b[3:].tolist()
    return (
        _same_position(a, b) and abs(a_pitch - b_pitch) <= _SAME_ANGLE_DEG and abs(a_roll - b_roll) <= _SAME_ANGLE_DEG
    )


def _elbow_of(joints: np.ndarray) -> str:
    return "up" if joints[2] <= 0 else "down"


def _angle_of(offset: np.ndarray, axes: np.ndarray) -> float:
    """The angle (0 … 2π) of ``offset`` from a circle's centre, in the frame of ``axes`` (curves.arc_frame)."""
    return float(np.arctan2(offset @ axes[1], offset @ axes[0]) % (2.0 * np.pi))


def _nearest_turn(angle: np.ndarray, reference: np.ndarray) -> list[float]:
    """``angle`` ``(k,)`` shifted by whole turns to lie within 180° of ``reference`` (degrees); Python's round,
    as numpy's, rounds halves to even."""
    return [a - 360.0 * round((a - r) / 360.0) for a, r in zip(angle.tolist(), reference.tolist(), strict=True)]

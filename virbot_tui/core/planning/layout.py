"""The layout: a program laid out statement by statement into moves, solving only its control points.

:class:`_LayoutBuilder` follows the arm through the program, one method per kind of statement, as the
language's parser reads one; the sampling of the moves comes later (``sampling``). A new statement is a new
method and a new ``case`` in :meth:`_LayoutBuilder.lay_out`; what it needs to know about the arm (its pose,
joints, gripper) is the builder's state, and the pieces its motion is made of (a move and its law, the
arrival, the control points' checks) are its methods, both from :class:`~.arm_tracker.ArmTracker`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..collision import World
from ..curves import DegenerateArc, arc_frame, spline_coefficients_trusted
from ..diagnostics import Diagnostic
from ..robot import RobotModel
from ..statements import GoCircular, GoPosition, GoSmooth, Gripper, Home, SetSpeed, Statement, Wait
from .arm_tracker import SAME_PLACE_MM, ArmTracker
from .control_points import approach_pose
from .laws import GRIPPER_SECONDS, HoldLaw
from .samples import GRIPPER_CLOSED, GRIPPER_OPEN, ControlPointCheck, PlanParameters
from .sampling import ArcMove, HoldMove, LineMove, Move, MoveColumns, SplineMove

# A statement starts "where the arm is" when its first pose is this close to the arm's: its position within
# SAME_PLACE_MM, its angles within this.
_SAME_ANGLE_DEG = 1e-6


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
class _LayoutBuilder(ArmTracker):
    """The program laid out on the arm's track, one method per kind of statement."""

    # statement -> (the arm's pose before it, its targets), found by solve_targets_at_once
    ahead: dict[int, tuple[bytes, np.ndarray]] = field(default_factory=dict)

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
            turning=max(spread[:3]) <= SAME_PLACE_MM,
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


# The small tests below run once or twice a statement: on Python floats, a tenth of numpy's cost on 3 values.


def _same_position(a: np.ndarray, b: np.ndarray) -> bool:
    (ax, ay, az), (bx, by, bz) = a[:3].tolist(), b[:3].tolist()
    return abs(ax - bx) <= SAME_PLACE_MM and abs(ay - by) <= SAME_PLACE_MM and abs(az - bz) <= SAME_PLACE_MM


def _same_place(a: np.ndarray, b: np.ndarray) -> bool:
    (a_pitch, a_roll), (b_pitch, b_roll) = a[3:].tolist(), b[3:].tolist()
    return (
        _same_position(a, b) and abs(a_pitch - b_pitch) <= _SAME_ANGLE_DEG and abs(a_roll - b_roll) <= _SAME_ANGLE_DEG
    )


def _angle_of(offset: np.ndarray, axes: np.ndarray) -> float:
    """The angle (0 … 2π) of ``offset`` from a circle's centre, in the frame of ``axes`` (curves.arc_frame)."""
    return float(np.arctan2(offset @ axes[1], offset @ axes[0]) % (2.0 * np.pi))


def _nearest_turn(angle: np.ndarray, reference: np.ndarray) -> list[float]:
    """``angle`` ``(k,)`` shifted by whole turns to lie within 180° of ``reference`` (degrees); Python's round,
    as numpy's, rounds halves to even."""
    return [a - 360.0 * round((a - r) / 360.0) for a, r in zip(angle.tolist(), reference.tolist(), strict=True)]

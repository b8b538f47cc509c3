"""Sampling: the moves a program is laid out into, each sampled over any range of its rows identically,
and the filling of a block of rows from them, then solved by IK.

A move writes its samples 1 … count (its sample 0 is the previous move's end). Whichever block of rows is
asked for, a sample comes out of the same arithmetic, so two-pass and fused plans agree to the bit.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..curves import CurveSampler, arc_points
from ..diagnostics import Span
from ..parallel import for_row_ranges
from ..robot import JOINT_LIMIT, OK, IKSolution, RobotModel, wrap_degrees
from ..statements import PointRef, Statement
from .samples import PlanParameters, Samples
from .timing import MoveLaw

if TYPE_CHECKING:
    from .layout import Layout


@dataclass(slots=True)
class Move:
    """Samples 1 … count of a move (its start, sample 0, is the previous move's end)."""

    statement: int
    line: int
    count: int
    label: str  # "on the GS FRONT path", "on the GP line to P5", …
    law: MoveLaw = field(default=None)  # how it is timed

    def segment_label(self, segment: int) -> str:
        return self.label

    def segment_span(self, statement: Statement, segment: int) -> Span:
        return statement.span

    def fill(self, a: int, b: int, out: Samples, robot: RobotModel) -> bool:
        """Write samples a … b-1 (0-based, i.e. move samples a+1 … b) into ``out``; True when joints are set."""
        raise NotImplementedError


@dataclass(slots=True)
class SplineMove(Move):
    coefficients: np.ndarray = field(default=None)  # (segments, 4, d) of the varying pose columns
    columns: tuple[int, ...] = ()  # which pose columns vary
    constants: dict[int, float] = field(default_factory=dict)
    granularity: int = 1
    end_pose: np.ndarray = field(default=None)
    refs: tuple[PointRef, ...] = ()
    sampler: CurveSampler = field(default=None)

    def __post_init__(self) -> None:
        self.sampler = CurveSampler(self.coefficients, self.granularity)

    def segment_label(self, segment: int) -> str:
        return f"{self.label} between {self.refs[segment].name} and {self.refs[segment + 1].name}"

    def segment_span(self, statement: Statement, segment: int) -> Span:
        first, second = self.refs[segment].span, self.refs[segment + 1].span
        end = second.end_column if second.line == first.line else first.end_column
        return Span(first.line, first.column, end)

    def fill(self, a: int, b: int, out: Samples, robot: RobotModel) -> bool:
        g = self.granularity
        segments = len(self.coefficients)
        first, stop = a + 1, min(b + 1, segments * g)  # curve sample k sits at u = (k mod g)/g of segment k // g
        if stop > first:
            self.sampler.sample(first, stop, [out.pose[: stop - first, column] for column in self.columns])
            index = np.arange(first, stop)
            segment = index // g
            out.segment[: stop - first] = segment
            index -= segment * g
            out.u[: stop - first] = index / g
        if b == self.count:  # the curve ends exactly on its last control point
            out.pose[-1] = self.end_pose
            out.segment[-1] = segments - 1
            out.u[-1] = 1.0
        for column, constant in self.constants.items():
            out.pose[:, column] = constant
        return False


@dataclass(slots=True)
class LineMove(Move):
    start: np.ndarray = field(default=None)  # (5,) pose, or joints for a joint-space move
    end: np.ndarray = field(default=None)
    joint_space: bool = False
    segment_index: int = 0

    def fill(self, a: int, b: int, out: Samples, robot: RobotModel) -> bool:
        u = np.arange(a + 1, b + 1) / self.count
        out.segment[:] = self.segment_index
        out.u[:] = u
        values = (out.joints if self.joint_space else out.pose).T
        delta = self.end - self.start
        for column in range(5):
            values[column] = self.start[column] + u * delta[column]
        if b == self.count:
            values[:, -1] = self.end
        if self.joint_space:
            out.pose[:] = robot.fk(out.joints)
        return self.joint_space


@dataclass(slots=True)
class ArcMove(Move):
    """A GC arc: the position along the circle at equal angles, the orientation turned as along a GP line."""

    start: np.ndarray = field(default=None)  # (5,) pose
    end: np.ndarray = field(default=None)
    centre: np.ndarray = field(default=None)  # (3,) mm, and the frame and sweep of curves.arc_frame
    axes: np.ndarray = field(default=None)
    sweep: float = 0.0

    def fill(self, a: int, b: int, out: Samples, robot: RobotModel) -> bool:
        u = np.arange(a + 1, b + 1) / self.count
        out.segment[:] = 0
        out.u[:] = u
        out.pose[:, :3] = arc_points(self.centre, self.axes, self.sweep, u)
        pose_t = out.pose.T
        delta = self.end - self.start
        for column in (3, 4):
            pose_t[column] = self.start[column] + u * delta[column]
        if b == self.count:
            out.pose[-1] = self.end
        return False


@dataclass(slots=True)
class HoldMove(Move):
    pose: np.ndarray = field(default=None)
    joints: np.ndarray = field(default=None)

    def fill(self, a: int, b: int, out: Samples, robot: RobotModel) -> bool:
        out.segment[:] = 0
        out.u[:] = 1.0
        out.pose[:] = self.pose
        out.joints[:] = self.joints
        return True


def fill(layout: Layout, start: int, stop: int, out: Samples, robot: RobotModel, move_index: np.ndarray) -> np.ndarray:
    """Sample rows start … stop-1 of the path (after the HOME sample) into ``out``, block by block, and the
    index of each row's move into ``move_index``.

    Returns the ``(stop-start,)`` mask of rows whose joints the move set itself (no IK needed).
    """
    has_joints = np.zeros(stop - start, dtype=bool)

    def fill_block(a: int, b: int) -> None:
        _fill_rows(layout, start + a, out.view(a, b), robot, move_index[a:b], has_joints[a:b])

    for_row_ranges(stop - start, fill_block)
    return has_joints


def _fill_rows(
    layout: Layout, start: int, out: Samples, robot: RobotModel, move_index: np.ndarray, has_joints: np.ndarray
) -> None:
    move_starts = layout.move_starts
    stop = start + len(out)
    first = int(np.searchsorted(move_starts, start, side="right")) - 1
    row = start
    for m in range(first, len(layout.moves)):  # a loop over statements, each sampled whole-array
        if row >= stop:
            break
        move = layout.moves[m]
        a = row - move_starts[m]
        b = min(move.count, stop - move_starts[m])
        view = out.view(row - start, row - start + (b - a))
        if move.fill(a, b, view, robot):
            has_joints[row - start : row - start + (b - a)] = True
        view.line[:] = move.line
        view.statement[:] = move.statement
        view.gripper[:] = layout.gripper_after[m]
        move_index[row - start : row - start + (b - a)] = m
        row += b - a
    pitch = out.pose.T[3]
    if len(pitch) and (pitch.min() <= -180.0 or pitch.max() > 180.0):  # unwrapped FREE angles, mostly
        pitch[:] = wrap_degrees(pitch)


def solve(
    chunk: Samples, has_joints: np.ndarray, robot: RobotModel, params: PlanParameters, seed_base: float
) -> IKSolution:
    """IK of the chunk's poses into its joints and status; rows in ``has_joints`` keep the joints they have."""
    keep = np.flatnonzero(has_joints)
    known = chunk.joints[keep].copy()
    sol = robot.solve_trusted(chunk.pose, params.elbow == "up", seed_base, chunk.joints)
    if len(keep):
        # Joint-space moves keep their joints; their status is that of the joints themselves.
        chunk.joints[keep] = known
        outside = (known < robot.limits[:, 0] - 1e-9) | (known > robot.limits[:, 1] + 1e-9)
        sol.code[keep] = np.where(outside.any(axis=1), JOINT_LIMIT, OK)
    chunk.status[:] = sol.code
    return sol

"""Sampling: the moves a program is laid out into, each sampled over any range of its rows identically,
and the filling of a block of rows from them, then solved by IK.

A move writes its samples 1 … count (its sample 0 is the previous move's end). Whichever block of rows is
asked for, a sample comes out of the same arithmetic, so two-pass and fused plans agree to the bit.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cache
from typing import TYPE_CHECKING

import numpy as np

from ..curves import CurveSampler, arc_points
from ..diagnostics import Span
from ..parallel import for_row_ranges
from ..robot import JOINT_LIMIT, OK, SINGULAR_RADIUS_MM, IKSolution, RobotModel, wrap_degrees
from ..statements import PointRef, Statement
from .laws import MoveLaw
from .samples import PlanParameters, Samples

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
            _segments_and_u(first, stop, g, out.segment[: stop - first], out.u[: stop - first])
        if b == self.count:  # the curve ends exactly on its last control point
            out.pose[-1] = self.end_pose
            out.segment[-1] = segments - 1
            out.u[-1] = 1.0
        for column, constant in self.constants.items():
            out.pose[:, column] = constant
        return False


def _segments_and_u(first: int, stop: int, g: int, segment: np.ndarray, u: np.ndarray) -> None:
    """Curve samples first … stop-1 of segments of g samples: each one's segment, k // g, and u, (k mod g) / g,
    into ``segment`` and ``u``, written a segment at a time (no integer division a sample)."""
    steps = _steps(g)
    s0, j0 = divmod(first, g)
    s1, j1 = divmod(stop, g)
    if s0 == s1:
        segment[:] = s0
        u[:] = steps[j0:j1]
        return
    head, whole = g - j0, (s1 - s0 - 1) * g
    segment[:head] = s0
    u[:head] = steps[j0:]
    if whole:
        segment[head : head + whole].reshape(-1, g)[:] = np.arange(s0 + 1, s1)[:, None]
        u[head : head + whole].reshape(-1, g)[:] = steps
    segment[head + whole :] = s1
    u[head + whole :] = steps[:j1]


@cache
def _steps(g: int) -> np.ndarray:
    """``(g,)`` the u of a segment's samples, j / g (read-only: shared)."""
    steps = np.arange(g) / g
    steps.flags.writeable = False
    return steps


@dataclass(slots=True)
class LineMove(Move):
    start: np.ndarray = field(default=None)  # (5,) pose, or joints for a joint-space move
    end: np.ndarray = field(default=None)
    joint_space: bool = False
    segment_index: int = 0

    def fill(self, a: int, b: int, out: Samples, robot: RobotModel) -> bool:
        return _fill_one(self, a, b, out, robot)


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
        return _fill_one(self, a, b, out, robot)


@dataclass(slots=True)
class MoveColumns:
    """What filling rows reads of every move, as arrays: a program of a hundred thousand statements is then
    filled in a few whole-array steps per block, not in a loop over its moves (tens of µs each).

    Per move ``(moves,)``: line, statement, gripper, rows (its count of samples) and straight (its row in
    the straight-move columns, -1 for the others: curves). The straight moves are the lines (LineMove) and
    the stands (HoldMove); per straight move ``(K, 5)``: start (a line's start pose, or joints in joint
    space; a stand's pose), delta (end − start; 0 for a stand) and end (a line's end; a stand's joints), and
    ``(K,)``: count, joint_space (bool, a stand's too), hold (bool) and segment.
    """

    line: np.ndarray
    statement: np.ndarray
    gripper: np.ndarray
    rows: np.ndarray
    straight: np.ndarray
    start: np.ndarray
    delta: np.ndarray
    end: np.ndarray
    count: np.ndarray
    joint_space: np.ndarray
    hold: np.ndarray
    segment: np.ndarray

    @classmethod
    def of(cls, moves: Sequence[Move], gripper: Sequence[int]) -> MoveColumns:
        straight = [m for m in moves if isinstance(m, (LineMove, HoldMove))]
        lines = [m for m in straight if isinstance(m, LineMove)]
        hold = np.array([isinstance(m, HoldMove) for m in straight], dtype=bool)
        # column-major, as the samples' columns: filling gathers each column from a contiguous row
        start = np.empty((5, len(straight))).T
        end = np.empty((5, len(straight))).T
        stands = [m for m in straight if isinstance(m, HoldMove)]
        start[~hold] = _poses([m.start for m in lines])
        end[~hold] = _poses([m.end for m in lines])
        start[hold] = _poses([m.pose for m in stands])
        end[hold] = _poses([m.joints for m in stands])
        joint_space = hold.copy()
        joint_space[~hold] = [m.joint_space for m in lines]
        segment = np.zeros(len(straight), dtype=np.int32)
        segment[~hold] = [m.segment_index for m in lines]
        row_of_move = np.full(len(moves), -1)
        row_of_move[[i for i, m in enumerate(moves) if isinstance(m, (LineMove, HoldMove))]] = range(len(straight))
        return cls(
            line=np.array([m.line for m in moves], dtype=np.int32),
            statement=np.array([m.statement for m in moves], dtype=np.int32),
            gripper=np.array(gripper, dtype=np.int8),
            rows=np.array([m.count for m in moves], dtype=np.int64),
            straight=row_of_move,
            start=start,
            delta=np.asfortranarray(np.where(hold[:, None], 0.0, end - start)),
            end=end,
            count=np.array([m.count for m in straight], dtype=np.int64),
            joint_space=joint_space,
            hold=hold,
            segment=segment,
        )

    def fill_straight(self, rows: np.ndarray, k: np.ndarray, out: Samples, robot: RobotModel) -> np.ndarray:
        """Fill ``out`` (``len(rows)`` samples) with sample ``k`` (1-based) of straight move ``rows`` each;
        returns the mask of samples whose joints are set (joint moves and stands).

        A line's sample k is ``start + (k / count) · delta``, column by column, and its last exactly ``end``;
        a joint move's pose is the FK of its joints; a stand is one sample (u = 1). Each sample comes out of
        the same arithmetic, whichever block it is filled in. The work is done on whole columns (the
        columns' arrays are column-major), and the masks' rows are gathered only when the block mixes
        kinds: a block of one kind, as in most long programs, is copied whole.
        """
        u = np.divide(k, self.count[rows], out=out.u)
        pose_t = out.pose.T
        for column in range(5):
            np.multiply(u, self.delta.T[column][rows], out=pose_t[column])
            pose_t[column] += self.start.T[column][rows]
        last = np.flatnonzero(k == self.count[rows])
        pose_t[:, last] = self.end.T[:, rows[last]]
        out.segment[:] = self.segment[rows]
        joint_space = self.joint_space[rows]
        hold = self.hold[rows]
        in_joints = np.flatnonzero(joint_space)
        if len(in_joints) == len(rows):
            out.joints[:] = out.pose
        elif len(in_joints):
            out.joints.T[:, in_joints] = pose_t[:, in_joints]
        moving = np.flatnonzero(joint_space & ~hold)
        if len(moving) == len(rows):
            robot.fk_trusted(out.joints, out=out.pose)
        elif len(moving):
            out.pose[moving] = robot.fk_trusted(out.joints[moving])
        stands = np.flatnonzero(hold)
        pose_t[:, stands] = self.start.T[:, rows[stands]]
        return joint_space


def _poses(values: list[np.ndarray]) -> np.ndarray:
    return np.array(values, dtype=float).reshape(-1, 5)


def _fill_one(move: LineMove | HoldMove, a: int, b: int, out: Samples, robot: RobotModel) -> bool:
    """Samples a+1 … b of one straight move, by the arithmetic that fills many."""
    columns = MoveColumns.of([move], [0])
    joints_set = columns.fill_straight(np.zeros(b - a, dtype=int), np.arange(a + 1, b + 1), out, robot)
    return bool(joints_set.all()) and b > a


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
    columns = layout.columns
    move_starts = layout.move_starts
    stop = start + len(out)
    first = int(np.searchsorted(move_starts, start, side="right")) - 1
    last = int(np.searchsorted(move_starts, stop - 1, side="right")) - 1
    moves = np.arange(first, last + 1)
    begins = np.maximum(move_starts[moves], start)
    ends = np.minimum(move_starts[moves] + columns.rows[moves], stop)
    counts = ends - begins
    # each row's move, line, statement and gripper: the moves' values repeated (cheaper than gathered by row)
    move_index[:] = np.repeat(moves, counts)
    out.line[:] = np.repeat(columns.line[moves], counts)
    out.statement[:] = np.repeat(columns.statement[moves], counts)
    out.gripper[:] = np.repeat(columns.gripper[moves], counts)
    straight = np.repeat(columns.straight[moves], counts)
    at = np.flatnonzero(straight >= 0)
    if len(at) == len(out):  # lines and stands only, as in a program of many short statements
        k = np.arange(start, stop) - np.repeat(move_starts[moves] - 1, counts)
        has_joints[:] = columns.fill_straight(straight, k, out, robot)
    elif len(at):
        part = Samples.empty(len(at))
        k = start + at - move_starts[move_index[at]] + 1
        has_joints[at] = columns.fill_straight(straight[at], k, part, robot)
        for name in ("pose", "joints", "u", "segment"):
            getattr(out, name)[at] = getattr(part, name)
    for i in np.flatnonzero(columns.straight[moves] < 0).tolist():
        # a curve: one array step over all its rows here
        m, begin, end = int(moves[i]), int(begins[i]), int(ends[i])
        view = out.view(begin - start, end - start)
        if layout.moves[m].fill(begin - move_starts[m], end - move_starts[m], view, robot):
            has_joints[begin - start : end - start] = True
    pitch = out.pose.T[3]
    if len(pitch) and (pitch.min() <= -180.0 or pitch.max() > 180.0):  # unwrapped FREE angles, mostly
        pitch[:] = wrap_degrees(pitch)


def solve(
    chunk: Samples, has_joints: np.ndarray, robot: RobotModel, params: PlanParameters, seed_base: float
) -> IKSolution:
    """IK of the chunk's poses into its joints and status; rows in ``has_joints`` keep the joints they have,
    their status that of the joints themselves (OK or JOINT_LIMIT).

    Only the other rows are solved, unless one of them lies on the base axis: its base angle is the one of
    the row before, which may be a joint move's, so all are solved then as one sequence (a pose's solution
    depends on no other pose anywhere else: the same bits either way)."""
    keep = np.flatnonzero(has_joints)
    every = len(keep) == len(chunk)
    known = chunk.joints if every else chunk.joints[keep]
    outside = np.zeros(len(keep), dtype=bool)
    for joint, (low, high) in enumerate(robot.limits.tolist()):  # column by column: no (n, 5) temporaries
        column = known[:, joint]
        outside |= column < low - 1e-9
        outside |= column > high + 1e-9
    known_code = np.where(outside, JOINT_LIMIT, OK).astype(np.uint8)
    free = np.flatnonzero(~has_joints) if len(keep) else None
    if free is not None and not _near_the_base_axis(chunk.pose[free]):
        code = np.empty(len(chunk), dtype=np.uint8)
        reach = np.zeros(len(chunk))
        limit_joint = np.full(len(chunk), -1, dtype=np.int8)
        too_close = np.zeros(len(chunk), dtype=bool)
        if len(free):
            sol = robot.solve_trusted(chunk.pose[free], params.elbow == "up", seed_base, None)
            chunk.joints[free] = sol.joints
            code[free], reach[free], limit_joint[free], too_close[free] = (
                sol.code,
                sol.reach_distance,
                sol.limit_joint,
                sol.too_close,
            )
        code[keep] = known_code
        chunk.status[:] = code
        return IKSolution(robot, chunk.joints, code, reach, limit_joint, too_close)
    known = known.copy()
    sol = robot.solve_trusted(chunk.pose, params.elbow == "up", seed_base, chunk.joints)
    if len(keep):
        chunk.joints[keep] = known
        sol.code[keep] = known_code
    chunk.status[:] = sol.code
    return sol


def _near_the_base_axis(poses: np.ndarray) -> bool:
    """Some of ``(n, 5)`` poses within the IK's singular radius of the base axis (by its own test)."""
    x, y = poses[:, 0], poses[:, 1]
    return bool(len(poses)) and bool((np.sqrt(x * x + y * y) < SINGULAR_RADIUS_MM).any())

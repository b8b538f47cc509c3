"""Planning: motion statements -> validated samples (SPEC §4).

A program is laid out statement by statement (cheap: only control points are solved), then sampled. The
``two-pass`` strategy interpolates the whole path and solves IK over all of it; ``fused`` interpolates and
solves chunk by chunk and streams the chunks out. Both evaluate every sample with the same elementwise
arithmetic, so they give identical samples.
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field, fields

import numpy as np

from .curves import catmull_rom_coefficients, powers, unwrap_degrees
from .diagnostics import Diagnostic, Span, sort_key
from .parallel import for_row_ranges
from .parameters import PARAMETERS, check_parameter
from .points import TaughtPoint
from .robot import (
    ER4PC,
    JOINT_LIMIT,
    JOINT_NAMES,
    OK,
    OUT_OF_REACH,
    SINGULAR,
    STATUS_NAMES,
    IKSolution,
    RobotModel,
    wrap_degrees,
)
from .statements import Approach, GoPosition, GoSmooth, Gripper, Home, PointRef, Statement

CSV_COLUMNS = (
    "sample",
    "line",
    "statement",
    "segment",
    "u",
    "x",
    "y",
    "z",
    "pitch",
    "roll",
    "j1",
    "j2",
    "j3",
    "j4",
    "j5",
    "gripper",
)
# What one sample of a two-pass plan holds in memory, with the IK's temporaries.
BYTES_PER_SAMPLE = 200
DEFAULT_CHUNK = 65_536
GRIPPER_OPEN, GRIPPER_CLOSED = 1, 0
# Samples of one piece of curve evaluated by one matrix product: small enough to stay in cache.
_TILE_SAMPLES = 8192
# A statement starts "where the arm is" when its first pose is this close to the arm's.
_SAME_PLACE_MM = 1e-6
_SAME_ANGLE_DEG = 1e-6


class PathTooLong(ValueError):
    """A two-pass plan would not fit in memory."""


@dataclass(frozen=True, slots=True)
class PlanParameters:
    """How a program is planned: the planner's own parameters of the one table, checked as it checks them."""

    elbow: str = PARAMETERS["elbow"].default
    granularity: int = PARAMETERS["granularity"].default
    tension: float = PARAMETERS["tension"].default
    max_joint_step: float = PARAMETERS["max_joint_step"].default
    strategy: str = PARAMETERS["strategy"].default

    def __post_init__(self) -> None:
        for name in (f.name for f in fields(self)):
            object.__setattr__(self, name, check_parameter(name, getattr(self, name)))


@dataclass(slots=True)
class Samples:
    """Columns of a sampled trajectory, one row per sample.

    pose ``(N, 5)`` x, y, z mm, pitch, roll degrees; joints ``(N, 5)`` degrees; line, statement, segment
    ``(N,)`` int32 (line 0 and statement -1 for the starting HOME sample, segment -1 for implicit moves);
    u ``(N,)`` float64 in [0, 1]; gripper ``(N,)`` int8 (1 open, 0 closed); status ``(N,)`` uint8 index into
    STATUS_NAMES.
    """

    pose: np.ndarray
    joints: np.ndarray
    line: np.ndarray
    statement: np.ndarray
    segment: np.ndarray
    u: np.ndarray
    gripper: np.ndarray
    status: np.ndarray

    def __len__(self) -> int:
        return len(self.u)

    @classmethod
    def empty(cls, n: int) -> Samples:
        return cls(
            pose=np.empty((5, n)).T,
            joints=np.empty((5, n)).T,
            line=np.empty(n, dtype=np.int32),
            statement=np.empty(n, dtype=np.int32),
            segment=np.empty(n, dtype=np.int32),
            u=np.empty(n),
            gripper=np.empty(n, dtype=np.int8),
            status=np.empty(n, dtype=np.uint8),
        )

    @classmethod
    def concatenate(cls, parts: Sequence[Samples]) -> Samples:
        if not parts:
            return cls.empty(0)
        return cls(*(np.concatenate([getattr(p, name) for p in parts]) for name in cls.__slots__))

    def status_names(self) -> np.ndarray:
        return np.asarray(STATUS_NAMES)[self.status]

    def path_length(self) -> float:
        """Length of the TCP path in mm."""
        if len(self) < 2:
            return 0.0
        return float(np.linalg.norm(np.diff(self.pose[:, :3], axis=0), axis=1).sum())

    def table(self, offset: int = 0) -> np.ndarray:
        """``(N, 16)`` float64 in the order of CSV_COLUMNS; ``offset`` numbers the first sample."""
        out = np.empty((len(self), len(CSV_COLUMNS)))
        out[:, 0] = np.arange(offset, offset + len(self))
        out[:, 1] = self.line
        out[:, 2] = self.statement
        out[:, 3] = self.segment
        out[:, 4] = self.u
        out[:, 5:10] = self.pose
        out[:, 10:15] = self.joints
        out[:, 15] = self.gripper
        return out


@dataclass(frozen=True, slots=True)
class ControlPointCheck:
    """One control point of a statement, solved with that statement's approach and the elbow."""

    statement: int
    ref: PointRef
    pose: np.ndarray  # (5,) the pose the gripper must reach there
    status: str
    reason: str

    @property
    def ok(self) -> bool:
        return self.status == "ok"


@dataclass(slots=True)
class Plan:
    samples: Samples
    diagnostics: list[Diagnostic]
    control_points: list[ControlPointCheck]
    statements: list[Statement]

    @property
    def ok(self) -> bool:
        return not any(d.is_error for d in self.diagnostics)


# ---------------------------------------------------------------------------------------------------------
# points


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
    code = int(sol.code[i])
    if code == OUT_OF_REACH:
        side = "too close to the shoulder" if sol.too_close[i] else "too far"
        return (
            "unreachable-point",
            f"{name} is out of reach {how}: {sol.reach_distance[i]:.1f} mm {side}",
            "move the point toward the arm's working range, or choose another approach",
        )
    if code == JOINT_LIMIT:
        j = int(sol.limit_joint[i])
        lo, hi = sol.robot.limits[j]
        value = sol.joints[i, j]
        bound = hi if value > hi else lo
        return (
            "joint-limit",
            f"{name} needs joint {j + 1} ({JOINT_NAMES[j]}) at {value:.1f}° {how}, beyond its limit of {bound:+.0f}°",
            "try another approach or elbow, or teach the point again",
        )
    return (
        "singular",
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


# ---------------------------------------------------------------------------------------------------------
# moves: pieces of path that can be sampled over any sub-range, identically


@dataclass(slots=True)
class _Move:
    """Samples 1 … count of a move (its start, sample 0, is the previous move's end)."""

    statement: int
    line: int
    count: int
    label: str  # "on the GS FRONT path", "on the GP line to P5", …

    def segment_label(self, segment: int) -> str:
        return self.label

    def segment_span(self, statement: Statement, segment: int) -> Span:
        return statement.span

    def fill(self, a: int, b: int, out: Samples, robot: RobotModel) -> bool:
        """Write samples a … b-1 (0-based, i.e. move samples a+1 … b) into ``out``; True when joints are set."""
        raise NotImplementedError


@dataclass(slots=True)
class _SplineMove(_Move):
    coefficients: np.ndarray = field(default=None)  # (segments, 4, d) of the varying pose columns
    columns: tuple[int, ...] = ()  # which pose columns vary
    constants: dict[int, float] = field(default_factory=dict)
    granularity: int = 1
    end_pose: np.ndarray = field(default=None)
    refs: tuple[PointRef, ...] = ()
    coefficients_t: list[np.ndarray] = field(default_factory=list)  # per varying column, (segments, 4)
    powers_t: np.ndarray = field(default=None)  # (4, g): 1, u, u², u³ at u = j/g

    def __post_init__(self) -> None:
        self.coefficients_t = [np.ascontiguousarray(self.coefficients[:, :, k]) for k in range(len(self.columns))]
        self.powers_t = np.ascontiguousarray(powers(self.granularity).T)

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
            pose_t = out.pose.T
            for lo, hi, values in self._tiles(first, stop):
                for k, column in enumerate(self.columns):
                    pose_t[column, lo - first : hi - first] = values[k]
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

    def _tiles(self, first: int, stop: int) -> Iterator[tuple[int, int, list[np.ndarray]]]:
        """The curve's samples first … stop-1, tile by tile: (lo, hi, one (hi-lo,) array per varying column).

        Tiles are fixed pieces of the curve, each one matrix product a column, so a sample comes out of the
        same product whichever chunk asks for it: two-pass and fused agree to the bit.
        """
        g = self.granularity
        segments = len(self.coefficients)
        if g <= _TILE_SAMPLES:
            per_tile = _TILE_SAMPLES // g
            tiles = range(first // (per_tile * g), (stop - 1) // (per_tile * g) + 1)
            spans = ((t * per_tile, min((t + 1) * per_tile, segments), 0, g) for t in tiles)
        else:
            per_segment = -(-g // _TILE_SAMPLES)

            def tile_of(k: int) -> int:
                return (k // g) * per_segment + (k % g) // _TILE_SAMPLES

            spans = (
                (
                    t // per_segment,
                    t // per_segment + 1,
                    (t % per_segment) * _TILE_SAMPLES,
                    min((t % per_segment + 1) * _TILE_SAMPLES, g),
                )
                for t in range(tile_of(first), tile_of(stop - 1) + 1)
            )
        for s0, s1, j0, j1 in spans:
            start = s0 * g + j0
            lo, hi = max(first, start), min(stop, (s1 - 1) * g + j1)
            powers = self.powers_t[:, j0:j1]
            values = [
                (self.coefficients_t[k][s0:s1] @ powers).ravel()[lo - start : hi - start]
                for k in range(len(self.columns))
            ]
            yield lo, hi, values


@dataclass(slots=True)
class _LineMove(_Move):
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
class _HoldMove(_Move):
    pose: np.ndarray = field(default=None)
    joints: np.ndarray = field(default=None)

    def fill(self, a: int, b: int, out: Samples, robot: RobotModel) -> bool:
        out.segment[:] = 0
        out.u[:] = 1.0
        out.pose[:] = self.pose
        out.joints[:] = self.joints
        return True


@dataclass(slots=True)
class _Layout:
    start_pose: np.ndarray
    start_joints: np.ndarray
    moves: list[_Move]
    gripper_after: list[int]  # gripper state during each move
    diagnostics: list[Diagnostic]
    control_points: list[ControlPointCheck]

    @property
    def total(self) -> int:
        return 1 + sum(m.count for m in self.moves)


def _same_place(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(np.all(np.abs(a[:3] - b[:3]) <= _SAME_PLACE_MM) and np.all(np.abs(a[3:] - b[3:]) <= _SAME_ANGLE_DEG))


def _finer_than(value: float, limit: float) -> str:
    """``value`` with enough decimals to show it is more than ``limit`` (10.04 is not "10.0")."""
    digits = 1
    while round(value, digits) <= limit and digits < 6:
        digits += 1
    return f"{value:.{digits}f}"


def _elbow_of(joints: np.ndarray) -> str:
    return "up" if joints[2] <= 0 else "down"


def _nearest_turn(angle: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """``angle`` shifted by whole turns to lie within 180° of ``reference`` (degrees)."""
    return angle - 360.0 * np.round((angle - reference) / 360.0)


def _layout(
    statements: Sequence[Statement], poses: Mapping[str, np.ndarray], params: PlanParameters, robot: RobotModel
) -> _Layout:
    g = params.granularity
    arm_pose = robot.home_pose.copy()
    arm_joints = robot.home_joints.copy()
    gripper = GRIPPER_OPEN
    moves: list[_Move] = []
    gripper_during: list[int] = []
    diagnostics: list[Diagnostic] = []
    checks: list[ControlPointCheck] = []

    def solve_end(pose: np.ndarray) -> np.ndarray:
        return robot.ik(pose, elbow=params.elbow, seed_base=arm_joints[0]).joints[0]

    def elbow_change(target: np.ndarray) -> np.ndarray | None:
        """The joints of ``target`` when reaching it means changing the elbow first (HOME is elbow up)."""
        if _elbow_of(arm_joints) == params.elbow:
            return None
        return solve_end(target)

    def elbow_warning(statement: Statement, name: str) -> Diagnostic:
        return Diagnostic.at(
            statement.span,
            "warning",
            "implicit-move",
            f"the arm is elbow {_elbow_of(arm_joints)} and the program runs elbow {params.elbow}: "
            f"it moves to {name} in joint space first, to change its elbow",
            f"the path from HOME to {name} is a joint move, not a straight line; set elbow = "
            f'"{_elbow_of(arm_joints)}" to keep it straight',
        )

    def add(move: _Move) -> None:
        moves.append(move)
        gripper_during.append(gripper)

    def check_points(
        index: int, statement: Statement, refs: Sequence[PointRef], targets: np.ndarray, approach: Approach | None
    ) -> None:
        sol = robot.ik(targets, elbow=params.elbow, seed_base=arm_joints[0])
        reachable = sol.ok
        for i, ref in enumerate(refs):
            if reachable[i]:
                checks.append(ControlPointCheck(index, ref, targets[i], "ok", "reachable"))
                continue
            code, message, hint = describe_point_failure(ref.name, sol, i, approach, params.elbow)
            checks.append(ControlPointCheck(index, ref, targets[i], str(sol.status[i]), message))
            diagnostics.append(Diagnostic.at(ref.span, "error", code, message, hint))

    for index, statement in enumerate(statements):
        line = statement.span.line
        if isinstance(statement, GoSmooth):
            refs = [r for r in statement.points if r.name in poses]
            if len(refs) != len(statement.points) or len(refs) < 4:
                continue  # the parser has reported it; nothing to plan
            keyword = f"GS {statement.approach.value}"
            targets = np.array([approach_pose(poses[r.name], statement.approach, arm_pose) for r in refs])
            # Angles turn the short way: from the arm to the first point, then from point to point.
            targets[0, 3:] = _nearest_turn(targets[0, 3:], arm_pose[3:])
            targets[:, 3:] = unwrap_degrees(targets[:, 3:], axis=0)
            check_points(index, statement, refs, targets, statement.approach)
            if (joints := elbow_change(targets[0])) is not None:
                diagnostics.append(elbow_warning(statement, refs[0].name))
                add(
                    _LineMove(
                        index,
                        line,
                        g,
                        f"on the joint move to {refs[0].name}",
                        start=arm_joints.copy(),
                        end=joints,
                        joint_space=True,
                        segment_index=-1,
                    )
                )
            elif not _same_place(arm_pose, targets[0]):
                distance = float(np.linalg.norm(targets[0, :3] - arm_pose[:3]))
                turn = float(np.abs(targets[0, 3:] - arm_pose[3:]).max())
                what = f"{distance:.1f} mm" if distance > _SAME_PLACE_MM else f"turning the gripper {turn:.1f}°"
                diagnostics.append(
                    Diagnostic.at(
                        statement.span,
                        "warning",
                        "implicit-move",
                        f"the arm is not at {refs[0].name}: a straight move to it is added first ({what})",
                        f"add 'GP {statement.approach.value} {refs[0].name};' before this line to make the "
                        "move explicit",
                    )
                )
                add(
                    _LineMove(
                        index,
                        line,
                        g,
                        f"on the implicit move to {refs[0].name}",
                        start=arm_pose.copy(),
                        end=targets[0].copy(),
                        segment_index=-1,
                    )
                )
            varying = (0, 1, 2) + tuple(c for c in (3, 4) if np.ptp(targets[:, c]) > 0)
            add(
                _SplineMove(
                    index,
                    line,
                    (len(refs) - 1) * g,
                    f"on the {keyword} path",
                    coefficients=catmull_rom_coefficients(targets[:, varying], params.tension),
                    columns=varying,
                    constants={c: float(targets[0, c]) for c in (3, 4) if c not in varying},
                    granularity=g,
                    end_pose=targets[-1].copy(),
                    refs=tuple(refs),
                )
            )
            arm_pose = targets[-1].copy()
            arm_joints = solve_end(arm_pose)
        elif isinstance(statement, GoPosition):
            if statement.point.name not in poses:
                continue
            target = approach_pose(poses[statement.point.name], statement.approach, arm_pose)
            target[3:] = _nearest_turn(target[3:], arm_pose[3:])
            check_points(index, statement, [statement.point], target[None], statement.approach)
            if (joints := elbow_change(target)) is not None:
                diagnostics.append(elbow_warning(statement, statement.point.name))
                add(
                    _LineMove(
                        index,
                        line,
                        g,
                        f"on the joint move to {statement.point.name}",
                        start=arm_joints.copy(),
                        end=joints,
                        joint_space=True,
                    )
                )
            else:
                add(
                    _LineMove(
                        index, line, g, f"on the GP line to {statement.point.name}", start=arm_pose.copy(), end=target
                    )
                )
            arm_pose = target.copy()
            arm_joints = solve_end(arm_pose)
        elif isinstance(statement, Home):
            add(
                _LineMove(
                    index,
                    line,
                    g,
                    "on the HOME move",
                    start=arm_joints.copy(),
                    end=robot.home_joints.copy(),
                    joint_space=True,
                )
            )
            arm_pose, arm_joints = robot.home_pose.copy(), robot.home_joints.copy()
        elif isinstance(statement, Gripper):
            gripper = GRIPPER_OPEN if statement.open else GRIPPER_CLOSED
            add(
                _HoldMove(
                    index,
                    line,
                    1,
                    "at OPEN" if statement.open else "at CLOSE",
                    pose=arm_pose.copy(),
                    joints=arm_joints.copy(),
                )
            )
    return _Layout(robot.home_pose.copy(), robot.home_joints.copy(), moves, gripper_during, diagnostics, checks)


# ---------------------------------------------------------------------------------------------------------
# sampling and validation


def joint_jumps(joints: np.ndarray, previous: np.ndarray, max_step: float) -> np.ndarray:
    """``(N,)`` bool: sample i moves some joint more than ``max_step`` degrees from sample i-1.

    ``joints`` is ``(N, 5)`` degrees and ``previous`` ``(5,)`` the sample before the first.
    """
    n = len(joints)
    jumps = np.zeros(n, dtype=bool)
    joints_t = joints.T

    def check(a: int, b: int) -> None:
        for j in range(5):
            column = joints_t[j]
            before = column[a - 1] if a > 0 else previous[j]
            step = np.diff(column[a:b], prepend=before)
            np.abs(step, out=step)
            jumps[a:b] |= step > max_step

    for_row_ranges(n, check)
    return jumps


_KIND_OF_STATUS = {"out_of_reach": "unreachable-point", "joint_limit": "joint-limit", "singular": "singular"}


class _Validator:
    """Finds, chunk by chunk, the first sample of each statement that fails, per kind of failure."""

    def __init__(
        self, layout: _Layout, statements: Sequence[Statement], params: PlanParameters, robot: RobotModel
    ) -> None:
        self.layout = layout
        self.statements = statements
        self.params = params
        self.robot = robot
        self.first: dict[tuple[int, str], tuple[int, dict]] = {}  # (statement, code) -> (move, details)
        self.counts: dict[tuple[int, str], int] = {}
        self.previous_joints = layout.start_joints.copy()
        # A statement whose control point fails is reported at that point; its path is checked again once the
        # point is fixed, so the same failure is not also reported along the path.
        self.failed_kinds = {(c.statement, _KIND_OF_STATUS[c.status]) for c in layout.control_points if not c.ok}

    def observe(self, chunk: Samples, move_index: np.ndarray, sol: IKSolution | None) -> None:
        if len(chunk) == 0:
            return
        status = chunk.status
        if status.any():
            for code, kind in (
                (OUT_OF_REACH, "unreachable-point"),
                (JOINT_LIMIT, "joint-limit"),
                (SINGULAR, "singular"),
            ):
                bad = np.flatnonzero(status == code)
                if len(bad):
                    self._record(bad, chunk, move_index, kind, sol)
        jumps = np.flatnonzero(joint_jumps(chunk.joints, self.previous_joints, self.params.max_joint_step))
        if len(jumps):
            self._record(jumps, chunk, move_index, "joint-jump", sol)
        self.previous_joints = chunk.joints[-1].copy()

    def _record(
        self, rows: np.ndarray, chunk: Samples, move_index: np.ndarray, kind: str, sol: IKSolution | None
    ) -> None:
        statement = chunk.statement[rows]
        firsts = np.flatnonzero(np.r_[True, statement[1:] != statement[:-1]])
        counts = np.diff(np.r_[firsts, len(rows)])
        for first, count in zip(firsts, counts, strict=True):
            row = int(rows[first])
            key = (int(chunk.statement[row]), kind)
            self.counts[key] = self.counts.get(key, 0) + int(count)
            if key in self.first:
                continue
            details = {
                "segment": int(chunk.segment[row]),
                "u": float(chunk.u[row]),
                "pose": chunk.pose[row].copy(),
                "joints": chunk.joints[row].copy(),
            }
            if kind == "unreachable-point" and sol is not None:
                details["distance"] = float(sol.reach_distance[row])
                details["too_close"] = bool(sol.too_close[row])
            if kind == "joint-limit":
                details["joint"] = int(
                    np.flatnonzero(
                        (chunk.joints[row] < self.robot.limits[:, 0]) | (chunk.joints[row] > self.robot.limits[:, 1])
                    )[0]
                )
            if kind == "joint-jump":
                before = chunk.joints[row - 1] if row > 0 else self.previous_joints
                steps = np.abs(chunk.joints[row] - before)
                j = int(np.argmax(steps))
                details["joint"] = j
                details["step"] = float(steps[j])
                # A flip is one step much larger than its neighbours; coarse sampling makes them all large.
                column = chunk.joints[:, j]
                neighbours = [abs(column[row - 1] - column[row - 2])] if row >= 2 else []
                if row + 1 < len(column):
                    neighbours.append(abs(column[row + 1] - column[row]))
                details["flip"] = bool(neighbours) and steps[j] > 4 * max(neighbours)
            self.first[key] = (int(move_index[row]), details)

    def diagnostics(self) -> list[Diagnostic]:
        out: list[Diagnostic] = []
        for (statement_index, kind), (move_index, d) in self.first.items():
            move = self.layout.moves[move_index]
            statement = self.statements[statement_index]
            if (statement_index, kind) in self.failed_kinds:
                continue
            segment, u = d["segment"], d["u"]
            where = f"{move.segment_label(segment) if isinstance(move, _SplineMove) else move.label} at u = {u:.2f}"
            more = self.counts[(statement_index, kind)] - 1
            tail = f" (and {more} more sample{'s' if more > 1 else ''} of this statement)" if more > 0 else ""
            span = move.segment_span(statement, segment) if isinstance(move, _SplineMove) else statement.span
            out.append(self._diagnostic(kind, span, where, tail, d))
        return out

    def _diagnostic(self, kind: str, span: Span, where: str, tail: str, d: dict) -> Diagnostic:
        x, y, z = d["pose"][:3]
        at = f"(x {x:.1f}, y {y:.1f}, z {z:.1f} mm)"
        if kind == "unreachable-point":
            side = "too close to the shoulder" if d.get("too_close") else "too far"
            distance = d.get("distance", 0.0)
            return Diagnostic.at(
                span,
                "error",
                kind,
                f"the path leaves the arm's reach {where} {at}: {distance:.1f} mm {side}{tail}",
                "move the control points so the curve between them stays within reach; a lower "
                "tension keeps the curve closer to the straight lines between the points",
            )
        if kind == "joint-limit":
            j = d["joint"]
            lo, hi = self.robot.limits[j]
            value = d["joints"][j]
            bound = hi if value > hi else lo
            return Diagnostic.at(
                span,
                "error",
                kind,
                f"joint {j + 1} ({JOINT_NAMES[j]}) reaches {value:.1f}° {where} {at}, beyond its "
                f"limit of {bound:+.0f}°{tail}",
                "choose another approach or elbow, or move the control points",
            )
        if kind == "singular":
            return Diagnostic.at(
                span,
                "error",
                kind,
                f"the path crosses the base axis {where} {at}, where the base angle is undefined{tail}",
                "move the control points so the path passes at least 1 mm from the base axis",
            )
        j, limit = d["joint"], self.params.max_joint_step
        step = _finer_than(d["step"], limit)
        if d["flip"]:
            cause = {
                0: "a base flip: the path passes close to the base axis",
                2: "an elbow flip: the arm passes through its stretched position",
            }.get(j, "a wrist flip")
            hint = "more samples do not help a flip: move the control points away from where it happens"
        else:
            cause = "the samples are far apart for this motion"
            hint = "raise granularity for smaller steps, or raise max_joint_step if the motion is intended"
        return Diagnostic.at(
            span,
            "error",
            kind,
            f"joint {j + 1} ({JOINT_NAMES[j]}) jumps {step}° between two samples {where}, "
            f"more than max_joint_step {limit:g}° ({cause}){tail}",
            hint,
        )


def _starting_sample(layout: _Layout, robot: RobotModel) -> Samples:
    s = Samples.empty(1)
    s.pose[0] = layout.start_pose
    s.joints[0] = layout.start_joints
    s.line[0], s.statement[0], s.segment[0], s.u[0] = 0, -1, -1, 0.0
    s.gripper[0] = GRIPPER_OPEN
    s.status[0] = robot.ik(layout.start_pose).code[0]
    return s


def _fill(
    layout: _Layout,
    start: int,
    stop: int,
    out: Samples,
    robot: RobotModel,
    move_starts: np.ndarray,
    move_index: np.ndarray,
) -> np.ndarray:
    """Sample rows start … stop-1 of the path (after the HOME sample) into ``out``, block by block.

    Returns the ``(stop-start,)`` mask of rows whose joints the move set itself (no IK needed).
    """
    has_joints = np.zeros(stop - start, dtype=bool)

    def fill_block(a: int, b: int) -> None:
        _fill_rows(layout, start + a, start + b, _view(out, a, b), robot, move_starts, move_index[a:b], has_joints[a:b])

    for_row_ranges(stop - start, fill_block)
    return has_joints


def _fill_rows(
    layout: _Layout,
    start: int,
    stop: int,
    out: Samples,
    robot: RobotModel,
    move_starts: np.ndarray,
    move_index: np.ndarray,
    has_joints: np.ndarray,
) -> None:
    first = int(np.searchsorted(move_starts, start, side="right")) - 1
    row = start
    for m in range(first, len(layout.moves)):  # a loop over statements, each sampled whole-array
        if row >= stop:
            break
        move = layout.moves[m]
        a = row - move_starts[m]
        b = min(move.count, stop - move_starts[m])
        view = _view(out, row - start, row - start + (b - a))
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


def _view(s: Samples, a: int, b: int) -> Samples:
    return Samples(*(getattr(s, name)[a:b] for name in Samples.__slots__))


def _solve(
    chunk: Samples, has_joints: np.ndarray, robot: RobotModel, params: PlanParameters, seed_base: float
) -> IKSolution:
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


def _prepare(
    statements: Sequence[Statement], points: Mapping[str, TaughtPoint], params: PlanParameters, robot: RobotModel
) -> tuple[_Layout, np.ndarray]:
    layout = _layout(statements, resolve_poses(points, robot), params, robot)
    move_starts = np.cumsum([0] + [m.count for m in layout.moves])[:-1]
    return layout, move_starts


def _plan_rows(
    layout: _Layout,
    move_starts: np.ndarray,
    a: int,
    b: int,
    out: Samples,
    params: PlanParameters,
    robot: RobotModel,
    validator: _Validator,
    seed_base: float,
) -> None:
    """Rows a … b-1 of the path after HOME into ``out``: all sampled (the paper's T1), then all solved and
    validated (T2). Two-pass calls it once for the whole path, fused once a chunk."""
    move_index = np.empty(b - a, dtype=np.int32)
    has_joints = _fill(layout, a, b, out, robot, move_starts, move_index)
    sol = _solve(out, has_joints, robot, params, seed_base)
    validator.observe(out, move_index, sol)


def _finish(layout: _Layout, validator: _Validator, statements: Sequence[Statement], samples: Samples) -> Plan:
    diagnostics = sorted(layout.diagnostics + validator.diagnostics(), key=sort_key)
    return Plan(samples, diagnostics, layout.control_points, list(statements))


def plan(
    statements: Sequence[Statement],
    points: Mapping[str, TaughtPoint],
    params: PlanParameters = PlanParameters(),
    robot: RobotModel | None = None,
    *,
    chunk: int = DEFAULT_CHUNK,
) -> Plan:
    """Plan and validate a program; ``params.strategy`` picks two-pass or fused (whose chunks are joined)."""
    robot = robot or ER4PC()
    if params.strategy == "fused":
        stream = plan_stream(statements, points, params, robot, chunk=chunk)
        parts = list(stream)
        return _finish(stream.layout, stream.validator, statements, Samples.concatenate(parts))
    layout, move_starts = _prepare(statements, points, params, robot)
    total = layout.total
    if total * BYTES_PER_SAMPLE > 2**30 and total * BYTES_PER_SAMPLE > (available := _available_memory()):
        raise PathTooLong(
            f"the path has {total:,} samples, about {total * BYTES_PER_SAMPLE / 2**30:.1f} GiB for two-pass "
            f"planning, more than the {available / 2**30:.1f} GiB this machine has free; "
            f"use --strategy fused, which streams the path in chunks, or lower the granularity"
        )
    samples = Samples.empty(total)
    first = _view(samples, 0, 1)
    start = _starting_sample(layout, robot)
    for name in Samples.__slots__:
        getattr(first, name)[:] = getattr(start, name)
    validator = _Validator(layout, statements, params, robot)
    _plan_rows(
        layout,
        move_starts,
        0,
        total - 1,
        _view(samples, 1, total),
        params,
        robot,
        validator,
        float(layout.start_joints[0]),
    )
    return _finish(layout, validator, statements, samples)


class PlanStream:
    """The fused strategy: an iterator of Samples chunks with bounded memory; ``plan()`` gives the result.

    After the iteration ends, ``diagnostics`` holds the layout's and the path's diagnostics.
    """

    def __init__(
        self,
        statements: Sequence[Statement],
        points: Mapping[str, TaughtPoint],
        params: PlanParameters,
        robot: RobotModel,
        chunk: int,
    ) -> None:
        if chunk < 1:
            raise ValueError(f"chunk must be a positive number of samples, got {chunk}")
        self.statements = list(statements)
        self.params = params
        self.robot = robot
        self.chunk = chunk
        self.layout, self._move_starts = _prepare(statements, points, params, robot)
        self.validator = _Validator(self.layout, statements, params, robot)
        self.total = self.layout.total

    def __iter__(self) -> Iterator[Samples]:
        start = _starting_sample(self.layout, self.robot)
        self.validator.previous_joints = start.joints[0].copy()
        yield start
        body_total = self.total - 1
        seed = float(start.joints[0, 0])
        for a in range(0, body_total, self.chunk):
            b = min(a + self.chunk, body_total)
            out = Samples.empty(b - a)
            _plan_rows(self.layout, self._move_starts, a, b, out, self.params, self.robot, self.validator, seed)
            seed = float(out.joints[-1, 0])
            yield out

    @property
    def diagnostics(self) -> list[Diagnostic]:
        return sorted(self.layout.diagnostics + self.validator.diagnostics(), key=sort_key)

    @property
    def control_points(self) -> list[ControlPointCheck]:
        return self.layout.control_points


def plan_stream(
    statements: Sequence[Statement],
    points: Mapping[str, TaughtPoint],
    params: PlanParameters = PlanParameters(),
    robot: RobotModel | None = None,
    *,
    chunk: int = DEFAULT_CHUNK,
) -> PlanStream:
    """The fused strategy (the paper's T3): iterate for Samples chunks of at most ``chunk`` rows."""
    return PlanStream(statements, points, params, robot or ER4PC(), chunk)


def count_samples(
    statements: Sequence[Statement],
    points: Mapping[str, TaughtPoint],
    params: PlanParameters,
    robot: RobotModel | None = None,
) -> int:
    """How many samples a plan of these statements will have (cheap: no path is sampled)."""
    robot = robot or ER4PC()
    return _prepare(statements, points, params, robot)[0].total


def _available_memory() -> int:
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_AVPHYS_PAGES"))


__all__ = [
    "CSV_COLUMNS",
    "ControlPointCheck",
    "PathTooLong",
    "Plan",
    "PlanParameters",
    "PlanStream",
    "Samples",
    "approach_pose",
    "check_control_points",
    "count_samples",
    "plan",
    "plan_stream",
    "resolve_poses",
]

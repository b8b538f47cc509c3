"""The timed trajectory as steps of a script for Kutzer's ScorBot Toolbox (MATLAB/Octave, US Naval Academy;
ER-4U and ER-4PC on Controller-USB), REFERENCE §8: speeds, waypoints, gripper commands and waits in program order.

What the toolbox does, from its own files (kutzer/ScorBotToolbox, ScorBotToolboxFunctions/):

- ``ScorSetBSEPR.m``: BSEPR is the five joints in radians, base first: our joints, in radians (its
  ``ScorDHtable.m`` is REFERENCE §1's table). It refuses ``abs(BSEPR(1)) >= pi`` (error 908) and an elbow-down
  posture, ``BSEPR(3) > 0``. It then converts the joints to a pose (``ScorBSEPR2XYZPR.m``: the pitch is the
  wrapped sum of joints 2–4) and moves there through ``ScorSetXYZPR.m``, which solves the pose back to joints
  (``ScorXYZPR2BSEPR.m``: elbow up, the base at ``atan2(y, x)``) and skips a move of less than 0.25° in every
  joint ("Movement is less than 0.25 degrees"). With 'MoveType' 'LinearJoint' the controller moves every
  joint at once, in proportion: a joint-linear move.
- ``ScorBSEPRLimits.m``: the joints' limits the toolbox measured on the arm (radians), narrower than the
  manual's for most joints and for the roll (±360°).
- ``ScorSetSpeed.m``: a percent of the maximum speed, 0 < percent <= 100, rounded to a whole number.
  ``ScorSetMoveTime.m``: the duration of the moves that follow, in whole milliseconds. The controller starts
  and stops every move at rest, so a move given its planned time would have to go faster than planned in
  between; each gets its planned time or the least its joints need from rest to rest, whichever is longer.
- Every motion call returns false (``confirm``) instead of raising when the toolbox or the controller refuses
  (``ScorIsReady`` false: not initialised or not homed; error 908; elbow down).

So the waypoints are the fewest (see ``decimation``) whose joint-linear moves keep the TCP within the
tolerance of the planned curve itself (not of the chords between its samples), with a waypoint at every rest
of the arm, no two closer than 0.25° in every joint; and a posture the toolbox refuses, or would solve to
other joints, is an error at its statement.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..diagnostics import EXPORT_REFUSED, EXPORT_TOLERANCE, Diagnostic
from ..planning import GRIPPER_OPEN, Samples
from ..robot import JOINT_NAMES, RobotModel
from ..statements import Gripper, Statement, Wait
from .batch_fit import furthest_fits, group_max, joint_linear_errors, ragged
from .decimation import DenseCurve, dense_curve

# ScorSetXYZPR.m: degLIM = 0.25, a move below it in every joint is skipped.
SMALLEST_MOVE_DEG = 0.25
# ScorBSEPRLimits.m, radians -> degrees, (low, high) per joint.
TOOLBOX_LIMITS_DEG = np.degrees(
    np.array(
        [
            [-2.33466, 3.068393],
            [-0.493562, 2.204281],
            [-2.45751, -0.090000],
            [-1.91367, 2.340940],
            [-6.28319, 6.283185],
        ]
    )
)
# ScorSetMoveTime.m sets the controller's move time in whole milliseconds.
MOVE_TIME_RESOLUTION_S = 0.001
# A waypoint the toolbox solves back to joints further than this from ours is a posture it would not take.
_ROUND_TRIP_DEG = 1e-4


@dataclass(frozen=True, slots=True)
class SetSpeed:
    """``ScorSetSpeed(percent)``: the speed of the first move, from wherever the arm is to the program's start."""

    percent: int
    statement: int


@dataclass(frozen=True, slots=True)
class Waypoint:
    """A joint-linear move to ``joints`` ``(5,)`` degrees, reached at ``t`` s in the plan, taking ``seconds``
    (``ScorSetMoveTime``; 0: at the speed set, for the first move)."""

    joints: np.ndarray
    t: float
    statement: int
    seconds: float = 0.0


@dataclass(frozen=True, slots=True)
class SetGripper:
    open: bool
    t: float  # when the plan has it done
    statement: int


@dataclass(frozen=True, slots=True)
class Hold:
    """WAIT: the arm keeps still for ``seconds``."""

    seconds: float
    t: float
    statement: int


Step = SetSpeed | Waypoint | SetGripper | Hold


@dataclass(frozen=True)
class ToolboxScript:
    steps: list[Step]
    diagnostics: list[Diagnostic]  # refusals (errors) and tolerances not kept (warnings)

    @property
    def waypoints(self) -> int:
        return sum(isinstance(step, Waypoint) for step in self.steps)

    @property
    def refused(self) -> bool:
        return any(d.is_error for d in self.diagnostics)


def toolbox_script(
    samples: Samples, statements: Sequence[Statement], robot: RobotModel, tolerance: float, first_speed: float
) -> ToolboxScript:
    """The steps for a clean plan's ``samples``: first the gripper as the program starts and the move to HOME,
    where it starts, at ``first_speed`` percent; then each statement's, every move taking its planned time, or
    the least time in which the joints can make it from rest to rest (see :func:`move_seconds`)."""
    diagnostics = _refusals(samples, statements)
    # the speed first: ScorSetGripper.m sets the speed again after its command, and fails when none was set
    steps: list[Step] = [
        SetSpeed(_percent(first_speed), -1),
        SetGripper(bool(samples.gripper[0] == GRIPPER_OPEN), 0.0, -1),
        Waypoint(samples.joints[0].copy(), 0.0, -1),
    ]
    rests = samples.move_ends()
    ends = np.flatnonzero(rests)[1:]
    kinds = [statements[index] for index in samples.statement[ends].tolist()]
    moving = np.array([not isinstance(kind, Gripper | Wait) for kind in kinds], dtype=bool)
    reached, worst = _waypoints(samples, rests, robot, tolerance, ends[moving])
    stretch = np.cumsum(moving) - 1  # each move end's stretch, among the moving ones
    times = samples.t  # read a step at a time: a list of every sample's time would outweigh the steps
    for end, statement, moves, k in zip(ends.tolist(), kinds, moving.tolist(), stretch.tolist(), strict=True):
        index = int(samples.statement[end])
        if isinstance(statement, Gripper):
            steps.append(SetGripper(statement.open, float(times[end]), index))
        elif isinstance(statement, Wait):
            steps.append(Hold(statement.seconds, float(times[end]), index))
        elif moves:
            steps += [Waypoint(samples.joints[b].copy(), float(times[b]), index) for b in reached[k]]
            if worst[k] > tolerance:
                diagnostics.append(_tolerance_warning(statement, float(worst[k]), tolerance))
    steps = _timed(steps, robot)
    refused = {(d.line, d.column) for d in diagnostics if d.is_error}
    diagnostics += [d for d in _round_trip_refusals(steps, statements, robot) if (d.line, d.column) not in refused]
    return ToolboxScript(steps, _one_per_statement_and_kind(diagnostics))


def _percent(value: float) -> int:
    return min(max(math.ceil(value - 1e-9), 1), 100)


def _timed(steps: list[Step], robot: RobotModel) -> list[Step]:
    """``steps`` with every waypoint after the first given its move's time: from the step before (where the
    arm was, or the gripper command or WAIT it waited for) to the waypoint, as planned, or longer where the
    joints cannot make it from rest to rest in that time. The waypoints are replaced in ``steps`` itself."""
    kinds = np.array([isinstance(step, Waypoint) for step in steps], dtype=bool)
    timed = np.array([not isinstance(step, SetSpeed) for step in steps], dtype=bool)  # steps with a time
    waypoints = np.flatnonzero(kinds)
    if len(waypoints) < 2:
        return steps
    indexes = waypoints[1:]
    joints = np.array([steps[k].joints for k in waypoints.tolist()])  # (W, 5)
    t = np.array([step.t if not isinstance(step, SetSpeed) else np.nan for step in steps])
    # the time of the last timed step before each one (that of the program's start before the first)
    last_timed = np.maximum.accumulate(np.where(timed, np.arange(len(steps)), -1))
    previous = np.concatenate([[0.0], np.where(last_timed >= 0, t[np.maximum(last_timed, 0)], 0.0)[:-1]])
    planned = np.maximum(t[indexes] - previous[indexes], move_seconds(robot, joints[1:] - joints[:-1]))
    # ScorSetMoveTime.m gives the controller whole milliseconds
    seconds = np.maximum(np.ceil(planned / MOVE_TIME_RESOLUTION_S - 1e-9), 1) * MOVE_TIME_RESOLUTION_S
    for k, value in zip(indexes.tolist(), seconds.tolist(), strict=True):
        step = steps[k]
        steps[k] = Waypoint(step.joints, step.t, step.statement, value)
    return steps


def move_seconds(robot: RobotModel, travel: np.ndarray) -> np.ndarray:
    """``(K, 5)`` joint travel, degrees -> ``(K,)`` s: the least time in which every joint makes its travel from
    rest to rest within its maximum speed and acceleration (accelerate, cruise, brake: the slowest joint's)."""
    distance = np.abs(travel)
    speed, acceleration = np.asarray(robot.max_joint_speed), np.asarray(robot.max_joint_acceleration)
    cruising = distance >= speed * speed / acceleration  # reaches its maximum speed
    with np.errstate(invalid="ignore"):
        needed = np.where(cruising, distance / speed + speed / acceleration, 2 * np.sqrt(distance / acceleration))
    return needed.max(axis=1)


# Samples whose stretches are searched together: bounds the memory of the dense curve and of the probes.
_SAMPLES_PER_BLOCK = 20_000


def _waypoints(
    samples: Samples, rests: np.ndarray, robot: RobotModel, tolerance: float, ends: np.ndarray
) -> tuple[list[list[int]], np.ndarray]:
    """The waypoints (sample indexes) of each move ending at the rests ``ends`` ``(K,)``, in order, from the
    last waypoint before it (where the arm is), and the largest distance (mm) between the TCP of each one's
    moves and the planned path, ``(K,)``.

    Each is the furthest within the tolerance that the toolbox will move to: at least the smallest move from
    where the arm is and, unless it is the rest, from the rest too (or the toolbox would skip the move to the
    rest). Where none within the tolerance is, the nearest beyond it; where none at all, the arm stays.

    Every move is searched at once, from the rest before it; the few that start elsewhere (the toolbox stayed
    short of that rest) are searched again from where the arm is.
    """
    joints, positions = samples.joints, samples.pose[:, :3]
    at = np.concatenate([[0], ends[:-1]]).astype(np.int64)
    reached: list[list[int]] = [[] for _ in range(len(ends))]
    worst = np.zeros(len(ends))
    first = 0
    while first < len(ends):  # blocks of moves, about _SAMPLES_PER_BLOCK samples each
        stop = max(int(np.searchsorted(ends, at[first] + _SAMPLES_PER_BLOCK, side="right")), first + 1)
        curve = dense_curve(robot, joints, int(at[first]), int(ends[stop - 1]), rests)
        moves, found, far = _search(robot, joints, positions, curve, tolerance, at[first:stop], ends[first:stop])
        worst[first:stop] = far
        for k, b in zip((moves + first).tolist(), found.tolist(), strict=True):
            reached[k].append(b)
        first = stop
    arm = 0
    for k in range(len(ends)):  # where the arm is as each move starts: the last waypoint before
        if arm != at[k]:
            curve = dense_curve(robot, joints, arm, int(ends[k]), rests)
            _, found, far = _search(robot, joints, positions, curve, tolerance, np.array([arm]), ends[k : k + 1])
            reached[k], worst[k] = found.tolist(), far[0]
        arm = reached[k][-1] if reached[k] else arm
    return reached, worst


def _search(
    robot: RobotModel,
    joints: np.ndarray,
    positions: np.ndarray,
    curve: DenseCurve,
    tolerance: float,
    at: np.ndarray,
    end: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The waypoints from each ``at`` to its ``end`` (``(K,)`` sample indexes within ``curve``), all moves at
    once, a waypoint of each per pass: ``(move, sample)`` of every waypoint in order, and each move's largest
    distance from the path ``(K,)``."""
    a, worst = at.copy(), np.zeros(len(at))
    reach = np.zeros(len(at), dtype=np.int64)  # each move's last reach (samples), to try first for the next
    searching = a < end
    moves, found = [], []

    def fits(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return joint_linear_errors(robot, joints, curve, x, y) <= tolerance

    while searching.any():
        k = np.flatnonzero(searching)
        near = np.abs(joints[end[k]] - joints[a[k]]).max(axis=1) < SMALLEST_MOVE_DEG
        stay = np.zeros(len(k))
        stay[near] = _stay(positions, a[k[near]], end[k[near]])
        skip = near & (stay <= tolerance)  # the toolbox would skip the move, and staying keeps within it
        searching[k[skip]] = False
        k = k[~skip]
        if len(k) == 0:
            break
        furthest = furthest_fits(a[k], end[k], fits, reach[k])
        reach[k] = furthest - a[k]
        b = _movable(joints, a[k], end[k], a[k] + 1, furthest + 1, last=True)
        beyond = b < 0
        b[beyond] = _movable(joints, a[k[beyond]], end[k[beyond]], furthest[beyond] + 1, end[k[beyond]] + 1, last=False)
        stays = b < 0  # the rest is within the smallest move of where the arm is: the toolbox stays there
        worst[k[stays]] = np.maximum(worst[k[stays]], _stay(positions, a[k[stays]], end[k[stays]]))
        searching[k[stays]] = False
        k, b = k[~stays], b[~stays]
        worst[k] = np.maximum(worst[k], joint_linear_errors(robot, joints, curve, a[k], b))
        moves.append(k)
        found.append(b)
        a[k] = b
        searching[k] = b < end[k]
    if not moves:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64), worst
    move, sample = np.concatenate(moves), np.concatenate(found)
    order = np.argsort(move, kind="stable")  # each move's waypoints in the order found
    return move[order], sample[order], worst


def _stay(positions: np.ndarray, a: np.ndarray, end: np.ndarray) -> np.ndarray:
    """``(K,)`` mm: how far the path from each ``a`` to its ``end`` gets from ``a``."""
    flat, group, offsets = ragged(a, end + 1)
    return group_max(np.linalg.norm(positions[flat] - positions[a][group], axis=1), offsets, end + 1 - a)


def _movable(
    joints: np.ndarray, a: np.ndarray, end: np.ndarray, first: np.ndarray, stop: np.ndarray, last: bool
) -> np.ndarray:
    """``(K,)``: for each move, the first (or ``last``) sample of ``first … stop-1`` that the toolbox moves to
    from ``a``: at least the smallest move away from ``a``, and from ``end`` unless it is ``end``; -1 when
    there is none."""
    flat, group, offsets = ragged(first, stop)
    apart = np.abs(joints[flat] - joints[a][group]).max(axis=1) >= SMALLEST_MOVE_DEG
    apart &= (np.abs(joints[flat] - joints[end][group]).max(axis=1) >= SMALLEST_MOVE_DEG) | (flat == end[group])
    lengths = np.maximum(stop - first, 0)
    if last:
        best = group_max(np.where(apart, flat, -1).astype(float), offsets, lengths)
    else:
        best = -group_max(np.where(apart, -flat, -np.inf), offsets, lengths)
    return np.where(np.isfinite(best) & (best >= 0), best, -1).astype(np.int64)


def _tolerance_warning(statement: Statement, worst: float, tolerance: float) -> Diagnostic:
    return Diagnostic.at(
        statement.span,
        "warning",
        EXPORT_TOLERANCE,
        f"the ScorBot Toolbox's moves keep this statement within {worst:.2f} mm of its path, not the "
        f"{tolerance:g} mm asked: its waypoints are planned samples, and no two less than {SMALLEST_MOVE_DEG}° "
        "apart in every joint (the toolbox skips such moves)",
        "a finer granularity gives the export more samples to choose from; or give a larger --tolerance",
    )


def _refusals(samples: Samples, statements: Sequence[Statement]) -> list[Diagnostic]:
    """Errors for the samples the toolbox refuses: elbow down, the base at ±180°, beyond its limits."""
    joints = samples.joints
    found: list[Diagnostic] = []
    checks = [
        (
            joints[:, 2] > 0,
            lambda k: (
                f"the ScorBot Toolbox refuses elbow-down postures (ScorSetBSEPR.m): the elbow is at "
                f"{joints[k, 2]:+.2f}°"
            ),
            'plan with elbow = "up"; the toolbox moves only elbow-up postures',
        ),
        (
            np.abs(joints[:, 0]) >= 180,
            lambda k: (
                f"the ScorBot Toolbox refuses a base angle at ±180° (ScorSetBSEPR.m, error 908): the base is "
                f"at {joints[k, 0]:+.2f}°"
            ),
            "turn the base the other way round",
        ),
    ]
    for j, name in enumerate(JOINT_NAMES):
        low, high = TOOLBOX_LIMITS_DEG[j]
        checks.append(
            (
                ((joints[:, j] < low) | (joints[:, j] > high)) & (joints[:, 2] <= 0),  # elbow down: said already
                lambda k, j=j, name=name, low=low, high=high: (
                    f"joint {j + 1} ({name}) reaches {joints[k, j]:+.2f}° "
                    "here, "
                    f"beyond {low:+.1f}° … {high:+.1f}°, the limits the ScorBot Toolbox measured on the arm "
                    "(ScorBSEPRLimits.m)"
                ),
                "keep the path inside the toolbox's limits, or export it for ROS 2 or as CSV",
            )
        )
    for bad, message, hint in checks:
        for k in _first_per_statement(samples, bad):
            index = int(samples.statement[k])
            span = statements[index].span if index >= 0 else None
            if span is not None:
                found.append(Diagnostic.at(span, "error", EXPORT_REFUSED, message(k), hint))
    return found


def _first_per_statement(samples: Samples, bad: np.ndarray) -> list[int]:
    rows = np.flatnonzero(bad)
    if len(rows) == 0:
        return []
    _, first = np.unique(samples.statement[rows], return_index=True)
    return rows[first].tolist()


def _round_trip_refusals(steps: Sequence[Step], statements: Sequence[Statement], robot: RobotModel) -> list[Diagnostic]:
    """Errors for the waypoints that the toolbox, which moves through the pose, would solve to other joints."""
    moves = [step for step in steps if isinstance(step, Waypoint) and step.statement >= 0]
    if not moves:
        return []
    joints = np.array([step.joints for step in moves])
    solved = toolbox_joints(robot, joints)
    difference = solved - joints
    edge = np.abs(np.abs(robot.fk(joints)[:, 3]) - 180) < 1e-6  # pitch ±180°: the wrap may go either way
    difference[edge, 3] = (difference[edge, 3] + 180) % 360 - 180
    found = []
    for k in np.flatnonzero(np.abs(difference).max(axis=1) > _ROUND_TRIP_DEG).tolist():
        j = int(np.argmax(np.abs(difference[k])))
        found.append(
            Diagnostic.at(
                statements[moves[k].statement].span,
                "error",
                EXPORT_REFUSED,
                f"the ScorBot Toolbox moves through the pose and would solve it to other joints "
                f"(ScorXYZPR2BSEPR.m): the {JOINT_NAMES[j]} at {solved[k, j]:+.2f}° instead of {joints[k, j]:+.2f}°",
                "the toolbox takes only elbow-up postures facing the TCP (base at atan2(y, x)), pitch within ±180°",
            )
        )
    return found


def toolbox_joints(robot: RobotModel, joints: np.ndarray) -> np.ndarray:
    """``(N, 5)`` degrees -> ``(N, 5)`` degrees: the joints the toolbox reaches when told ``joints``: the pose
    (``ScorBSEPR2XYZPR.m``) solved back by ``ScorXYZPR2BSEPR.m``'s elbow-up formulas."""
    pose = robot.fk(joints)
    x, y, z = pose[:, 0], pose[:, 1], pose[:, 2]
    pitch = np.radians(pose[:, 3])
    reach = np.hypot(x, y) - robot.a1
    height = z - robot.d1
    wrist_r, wrist_z = reach - robot.d5 * np.cos(pitch), height - robot.d5 * np.sin(pitch)
    m = np.hypot(wrist_r, wrist_z)
    alpha = np.arctan2(wrist_z, wrist_r)
    a2, a3 = robot.a2, robot.a3
    beta = np.arccos(np.clip((a2 * a2 + m * m - a3 * a3) / (2 * a2 * m), -1, 1))
    gamma = np.arccos(np.clip((a2 * a2 + a3 * a3 - m * m) / (2 * a2 * a3), -1, 1))
    shoulder = (alpha + beta + np.pi) % (2 * np.pi) - np.pi
    elbow = gamma - np.pi
    solved = np.stack([np.arctan2(y, x), shoulder, elbow, pitch - shoulder - elbow, np.radians(joints[:, 4])], axis=1)
    return np.degrees(solved)


def _one_per_statement_and_kind(diagnostics: list[Diagnostic]) -> list[Diagnostic]:
    """The first diagnostic of each statement, code and kind of message (the words before the value)."""
    seen: set[tuple[int, int, str, str]] = set()
    kept = []
    for d in diagnostics:
        key = (d.line, d.column, d.code, d.message.split(":")[0])
        if key not in seen:
            seen.add(key)
            kept.append(d)
    return kept

"""The two strategies of REFERENCE §4: ``two-pass`` samples the whole path, then solves and validates all of it
(the paper's T1 then T2); ``fused`` does both chunk by chunk and streams the chunks out (T3)."""

from __future__ import annotations

import os
from collections import deque
from collections.abc import Iterator, Mapping, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from ..collision import Contacts, World
from ..diagnostics import Diagnostic, sort_key
from ..memory import memory_shortfall
from ..parallel import thread_address_space
from ..points import TaughtPoint
from ..robot import ER4PC, OK, SINGULAR_RADIUS_MM, IKSolution, RobotModel
from ..statements import Statement
from .control_points import resolve_poses
from .layout import Layout, lay_out
from .samples import COLLISION, GRIPPER_OPEN, ControlPointCheck, PathTooLong, Plan, PlanParameters, Samples
from .sampling import fill, solve
from .timekeeping import Timekeeper
from .validation import Validator, folded

# What one sample of a two-pass plan holds in memory, with the IK's temporaries.
BYTES_PER_SAMPLE = 200
# Smaller plans are not worth the look at the memory left (a few /proc reads).
MEMORY_CHECKED_ABOVE = 16 * 2**20
DEFAULT_CHUNK = 65_536
# A fused plan's chunks, unless asked otherwise: enough of them for every core to have one (short paths), and
# at most DEFAULT_CHUNK rows (long ones).
_FEWEST_CHUNK_ROWS = 8192
_CHUNKS_PER_PATH = 6
# Fused chunks sampled and solved ahead of the one being validated and timed. Two: with one, the pool's
# worker idled a third of the time for want of a chunk (measured at 1000 × 1000: 131 ms with one ahead,
# 116 with two); each more holds a chunk's arrays more and gained little (113 ms with four).
_CHUNKS_AHEAD = 2
_DEFAULTS = PlanParameters()


def plan(
    statements: Sequence[Statement],
    points: Mapping[str, TaughtPoint],
    params: PlanParameters = _DEFAULTS,
    robot: RobotModel | None = None,
    *,
    chunk: int | None = None,
    world: World | None = None,
) -> Plan:
    """Plan, validate and time a program: every sample of its path, with the arm's joints and the clock.

    Parameters
    ----------
    statements : sequence of Statement
        The parsed program (``core.language.parse_program``).
    points : mapping of str to TaughtPoint
        The taught points the statements name.
    params : PlanParameters
        Elbow, granularity, tension, speeds, ...; ``params.strategy`` picks two-pass or fused (whose chunks
        are joined here).
    robot : RobotModel, optional
        The arm; the ER-4PC by default.
    chunk : int, optional
        The fused strategy's rows per chunk.
    world : World, optional
        What the arm must not touch: the table alone by default (REFERENCE §9).

    Returns
    -------
    Plan
        ``samples`` (pose, joints, the time ``t`` in s, line, status, ...), ``diagnostics`` (each failure of
        the path at its statement) and ``duration`` (s).

    Raises
    ------
    PathTooLong
        A two-pass plan that would not fit in the memory available (the fused strategy needs less).

    A statement naming a point that ``points`` lacks moves nowhere; ``core.check.check_workspace`` reports it.
    """
    robot = robot or ER4PC()
    world = world or World()
    if params.strategy == "fused":
        stream = plan_stream(statements, points, params, robot, chunk=chunk, world=world)
        samples = Samples.empty(stream.total)
        row = 0
        for part in stream:  # each chunk's arrays are reused for a later one: copied as it comes
            samples.view(row, row + len(part)).assign(part)
            row += len(part)
        return _finish(stream.layout, stream.validator, stream.timekeeper, statements, samples)
    layout = _prepare(statements, points, params, robot, world)
    total = layout.total
    need = total * BYTES_PER_SAMPLE
    if need > MEMORY_CHECKED_ABOVE and (shortfall := memory_shortfall(need, need + thread_address_space(total))):
        raise PathTooLong(
            f"the path has {total:,} samples, about {need / 2**30:.1f} GiB for two-pass planning, more than "
            f"{shortfall}: use --strategy fused, or lower the granularity"
        )
    samples = Samples.empty(total)
    samples.view(0, 1).assign(_starting_sample(layout, robot))
    validator = Validator(layout, statements, params, robot, world)
    body = samples.view(1, total)
    move_index, _, sol, contacts = _sample_rows(
        layout, 0, total - 1, body, params, robot, world, float(layout.start_joints[0])
    )
    validator.observe(body, move_index, sol, contacts)
    timekeeper = Timekeeper(layout, statements, robot)
    timekeeper.feed(body)
    timekeeper.take(body)
    return _finish(layout, validator, timekeeper, statements, samples)


class PlanStream:
    """The fused strategy: an iterator of Samples chunks with bounded memory; ``plan()`` gives the result.

    A chunk is good until the next one is asked for: its arrays are then reused. Copy what is to be kept.

    After the iteration ends, ``diagnostics`` holds the layout's and the path's diagnostics.
    """

    def __init__(
        self,
        statements: Sequence[Statement],
        points: Mapping[str, TaughtPoint],
        params: PlanParameters,
        robot: RobotModel,
        chunk: int | None,
        world: World,
    ) -> None:
        if chunk is not None and chunk < 1:
            raise ValueError(f"chunk must be a positive number of samples, got {chunk}")
        self.statements = list(statements)
        self.params = params
        self.robot = robot
        self.world = world
        self.layout = _prepare(statements, points, params, robot, world)
        rows = self.layout.total - 1
        self.chunk = chunk or min(DEFAULT_CHUNK, max(_FEWEST_CHUNK_ROWS, -(-rows // _CHUNKS_PER_PATH)))
        self.validator = Validator(self.layout, statements, params, robot, world)
        self.timekeeper = Timekeeper(self.layout, statements, robot)
        self.total = self.layout.total

    def __iter__(self) -> Iterator[Samples]:
        start = _starting_sample(self.layout, self.robot)
        self.validator.previous_joints = start.joints[0].copy()
        yield start
        body_total = self.total - 1
        chunks = [(a, min(a + self.chunk, body_total)) for a in range(0, body_total, self.chunk)]
        seed = float(start.joints[0, 0])
        # Rows planned and not timed yet (those within a path move's look-ahead), as views of their chunks'
        # arrays (the clock writes their times there), with those arrays.
        waiting: list[tuple[Samples, Samples]] = []
        # Arrays of chunks all yielded and done with: the next chunks reuse them, without fresh pages to fault.
        free: list[Samples] = []
        # Chunks ahead of the one to validate and time are sampled and solved by the pool's workers (one fewer
        # than the cores) and, while the next one it needs is not ready, by this thread: every core works and
        # none is asked for two threads (measured: a worker per core made each chunk's work twice as slow).
        with ThreadPoolExecutor(max_workers=_workers(), thread_name_prefix="virbot-fused") as pool:
            ahead: deque[_Ahead] = deque()
            for index in range(len(chunks)):
                while len(ahead) <= _CHUNKS_AHEAD and index + len(ahead) < len(chunks):
                    a, b = chunks[index + len(ahead)]
                    arrays = free.pop() if free else Samples.empty(self.chunk)
                    job = (self.layout, a, b, arrays.view(0, b - a), self.params, self.robot, self.world, seed)
                    ahead.append(_Ahead(pool.submit(_sampled_rows, *job), job, arrays))
                rows, move_index, has_joints, sol, contacts, used_seed = _next_ready(ahead)
                arrays = ahead.popleft().arrays
                if used_seed != seed and _starts_on_the_base_axis(rows):
                    # where the chunk starts on the base axis the base angle is the last chunk's: solve again
                    sol = solve(rows, has_joints, self.robot, self.params, seed)
                    contacts = _contacts(rows, self.robot, self.world)
                self.validator.observe(rows, move_index, sol, contacts)
                seed = float(rows.joints[-1, 0])
                self.timekeeper.feed(rows)
                waiting.append((rows, arrays))
                timed = self.timekeeper.take(*(view for view, _ in waiting))
                while timed:
                    view, arrays = waiting[0]
                    if timed < len(view):
                        yield view.view(0, timed)
                        waiting[0] = (view.view(timed, len(view)), arrays)
                        break
                    waiting.pop(0)
                    yield view
                    free.append(arrays)  # the consumer has asked for the next chunk: done with this one
                    timed -= len(view)

    @property
    def duration(self) -> float:
        """Seconds the program takes (once the iteration has ended)."""
        return self.timekeeper.duration

    @property
    def diagnostics(self) -> list[Diagnostic]:
        return _diagnostics(self.layout, self.validator, self.timekeeper)

    @property
    def control_points(self) -> list[ControlPointCheck]:
        return self.layout.control_points


def plan_stream(
    statements: Sequence[Statement],
    points: Mapping[str, TaughtPoint],
    params: PlanParameters = _DEFAULTS,
    robot: RobotModel | None = None,
    *,
    chunk: int | None = None,
    world: World | None = None,
) -> PlanStream:
    """The fused strategy (the paper's T3) as a stream: the plan chunk by chunk, in bounded memory.

    Parameters are those of :func:`plan`; ``chunk`` is at most the rows of a chunk (by default a sixth of the
    path, within 8192 … DEFAULT_CHUNK rows).

    Returns
    -------
    PlanStream
        Iterate for Samples chunks in order (each chunk's arrays are reused for a later one: copy what is
        kept); ``total`` is the number of samples; once iterated, its ``diagnostics`` and ``duration`` are
        those :func:`plan` gives.
    """
    return PlanStream(statements, points, params, robot or ER4PC(), chunk, world or World())


def count_samples(
    statements: Sequence[Statement],
    points: Mapping[str, TaughtPoint],
    params: PlanParameters,
    robot: RobotModel | None = None,
) -> int:
    """How many samples a plan of these statements will have (cheap: no path is sampled)."""
    robot = robot or ER4PC()
    return _prepare(statements, points, params, robot, World()).total


def _prepare(
    statements: Sequence[Statement],
    points: Mapping[str, TaughtPoint],
    params: PlanParameters,
    robot: RobotModel,
    world: World,
) -> Layout:
    return lay_out(statements, resolve_poses(points, robot), params, robot, world)


def _starting_sample(layout: Layout, robot: RobotModel) -> Samples:
    s = Samples.empty(1)
    s.pose[0] = layout.start_pose
    s.joints[0] = layout.start_joints
    s.line[0], s.statement[0], s.segment[0], s.u[0] = 0, -1, -1, 0.0
    s.gripper[0] = GRIPPER_OPEN
    s.status[0] = robot.ik(layout.start_pose).code[0]
    s.t[0] = 0.0
    return s


def _sample_rows(
    layout: Layout,
    a: int,
    b: int,
    out: Samples,
    params: PlanParameters,
    robot: RobotModel,
    world: World,
    seed_base: float,
) -> tuple[np.ndarray, np.ndarray, IKSolution, Contacts]:
    """Rows a … b-1 of the path after HOME into ``out``: all sampled (the paper's T1), then all solved and
    checked against the world (T2). Two-pass calls it once for the whole path, fused once a chunk. Returns
    each row's move, the rows whose joints their move set, the IK solution and the contacts."""
    move_index = np.empty(b - a, dtype=np.int32)
    has_joints = fill(layout, a, b, out, robot, move_index)
    sol = solve(out, has_joints, robot, params, seed_base)
    return move_index, has_joints, sol, _contacts(out, robot, world)


def _contacts(out: Samples, robot: RobotModel, world: World) -> Contacts:
    """The rows' contacts with the world, their status COLLISION where the arm could take the posture."""
    contacts = world.contacts_trusted(robot, out.joints, out.pose)
    if len(contacts):  # a posture the arm cannot take for its joints is reported as that, not as a collision
        hits = contacts.rows[out.status[contacts.rows] == OK]
        out.status[hits] = COLLISION
    return contacts


def _sampled_rows(
    layout: Layout,
    a: int,
    b: int,
    rows: Samples,
    params: PlanParameters,
    robot: RobotModel,
    world: World,
    seed_base: float,
) -> tuple[Samples, np.ndarray, np.ndarray, IKSolution, Contacts, float]:
    """A fused chunk into ``rows``, sampled, solved and checked with ``seed_base``, returned with the rest."""
    return rows, *_sample_rows(layout, a, b, rows, params, robot, world, seed_base), seed_base


@dataclass(slots=True)
class _Ahead:
    """A fused chunk being sampled and solved: its work (a pool's future), the job's arguments (to run it
    here instead, while no worker has begun it), its arrays, and its result once this thread ran it."""

    future: Future
    job: tuple
    arrays: Samples
    result: tuple | None = None

    def run_here(self) -> bool:
        """Run the job on this thread if no worker has begun it; True when it did."""
        if self.result is None and self.future.cancel():
            self.result = _sampled_rows(*self.job)
        return self.result is not None

    def waits(self) -> bool:
        """No thread has begun the job yet."""
        return self.result is None and not (self.future.running() or self.future.done())

    def outcome(self) -> tuple:
        return self.result if self.result is not None else self.future.result()


def _next_ready(ahead: deque[_Ahead]) -> tuple:
    """The result of the first chunk of ``ahead``: while it is not ready, this thread samples and solves that
    chunk itself if no worker has begun it, or else a later one that none has, but never the last of those:
    a worker that finds no chunk left idles until this thread has done (measured at 1000 × 1000: taking the
    last left the worker idle 11 of the first 23 ms)."""
    first = ahead[0]
    while first.result is None and not first.future.done():
        waiting = [chunk for chunk in ahead if chunk.waits()]
        if not waiting or (waiting[0] is not first and len(waiting) < 2):
            break
        waiting[0].run_here()
    return first.outcome()


def _workers() -> int:
    """The fused pool's workers: one a core but the one this thread runs on."""
    return max(1, (os.cpu_count() or 1) - 1)


def _starts_on_the_base_axis(rows: Samples) -> bool:
    """The IK takes the base angle of the first rows from its seed: those on the base axis (REFERENCE §1)."""
    x, y = rows.pose[0, :2]
    return bool(np.sqrt(x * x + y * y) < SINGULAR_RADIUS_MM)


def _finish(
    layout: Layout, validator: Validator, timekeeper: Timekeeper, statements: Sequence[Statement], samples: Samples
) -> Plan:
    return Plan(samples, _diagnostics(layout, validator, timekeeper), layout.control_points, list(statements))


def _diagnostics(layout: Layout, validator: Validator, timekeeper: Timekeeper) -> list[Diagnostic]:
    """Each failure folded under its cause, and no speed warning where the path fails or is not checked."""
    failed = {statement for statement, _ in layout.reported} | {statement for statement, _ in validator.first}
    failed |= {layout.moves[move].statement for move in layout.unchecked}
    return sorted(folded(layout, validator.failures()) + timekeeper.diagnostics(failed), key=sort_key)

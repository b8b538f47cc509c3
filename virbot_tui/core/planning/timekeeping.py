"""The plan's clock over its samples: every row's ``t``, and the ``speed-limited`` warnings where a joint's
maximum speed or acceleration holds the TCP below the speed asked for (REFERENCE §7)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..diagnostics import Diagnostic, counted
from ..robot import JOINT_NAMES, RobotModel, joint_rate
from ..statements import Statement
from .laws import PathLaw, format_duration
from .samples import Samples
from .timing import Clock, Timed

if TYPE_CHECKING:
    from .layout import Layout

# The longest a program may take (s): over eleven days, longer than any cell runs one program, and far within
# what every output holds exactly (ROS 2's int32 seconds, nanoseconds in an int64, a float's microseconds).
MAX_DURATION = 1e6


class Timekeeper:
    """Times a plan's rows (after its HOME row) fed in order, in chunks of any size.

    :meth:`feed` takes the next rows, whose ``t`` the clock fills as they are timed; :meth:`take` says how
    many more are: a path move's rows wait for the rows within their look-ahead. The slowest row of each
    statement where a joint limits the speed is kept for its ``speed-limited`` warning, in per-statement
    arrays (a program of 100,000 statements may have as many warnings: they are found in array steps).
    """

    def __init__(self, layout: Layout, statements: Sequence[Statement], robot: RobotModel) -> None:
        self.layout = layout
        self.statements = statements
        self.max_speed = np.array(robot.max_joint_speed)
        self.max_acceleration = np.array(robot.max_joint_acceleration)
        self.clock = Clock(
            [move.law for move in layout.moves],
            [move.count for move in layout.moves],
            layout.start_pose,
            layout.start_joints,
            1.0 / self.max_speed,
            self.max_acceleration,
        )
        self.timed = 0  # rows timed so far
        self._previous_pose = layout.start_pose.copy()  # the last row timed: HOME's at first
        self._previous_joints = layout.start_joints.copy()
        self.slowest = _Slowest(len(statements))
        self.overlong: tuple[int, float] | None = None  # (statement, t) of the first row past MAX_DURATION

    @property
    def duration(self) -> float:
        """Seconds from the start to the last row timed."""
        return self.clock.t

    def feed(self, rows: Samples) -> None:
        """The next rows; the clock fills their ``t`` as they are timed."""
        self.clock.feed(rows.pose, rows.joints, rows.t)

    def take(self, *waiting: Samples) -> int:
        """How many of the rows fed and not yet taken have their times now: the first of ``waiting`` (those
        rows, in one Samples or end to end in several)."""
        rows = _EndToEnd(waiting)
        offset = 0
        for part in self.clock.take():
            if len(part.limited):
                self._record(rows, offset, part)
            last = offset + part.count - 1
            self._previous_pose, self._previous_joints = rows.take("pose", last), rows.take("joints", last)
            offset += part.count
            self.timed += part.count
        if offset and self.overlong is None and not rows.take("t", offset - 1) <= MAX_DURATION:
            times = rows.column("t", 0, offset)
            first = int(np.flatnonzero(~(times <= MAX_DURATION))[0])  # nan too
            self.overlong = (int(rows.take("statement", first)), float(times[first]))
        return offset

    def _record(self, rows: _EndToEnd, offset: int, part: Timed) -> None:
        """Keep the slowest limited row of each statement among the part's rows, from ``offset`` of ``rows``."""
        limited = offset + part.limited
        statement = rows.column("statement", offset, offset + part.count)[part.limited]
        # the statements' runs among them (in order), and each one's slowest row: the first at its least speed
        edges = np.concatenate(([0], np.flatnonzero(statement[1:] != statement[:-1]) + 1, [len(limited)]))
        firsts, counts = edges[:-1], edges[1:] - edges[:-1]
        least = np.minimum.reduceat(part.speed, firsts)
        at_least = np.flatnonzero(part.speed == np.repeat(least, counts))
        run = np.searchsorted(firsts, at_least, side="right")
        first_of_run = np.empty(len(run), dtype=bool)
        first_of_run[0] = True
        np.not_equal(run[1:], run[:-1], out=first_of_run[1:])
        slowest = at_least[first_of_run]
        index, speed, key = limited[slowest], part.speed[slowest], statement[firsts]
        by_acceleration = part.by_acceleration[slowest]
        self.slowest.count[key] += counts
        better = speed < self.slowest.speed[key]
        if not better.any():
            return
        index, speed, key, by_acceleration = index[better], speed[better], key[better], by_acceleration[better]
        pose, joints = rows.take("pose", index), rows.take("joints", index)
        # a limited row is never a move's last: the next one is fed; the one before is the last timed at 0
        before = index > 0
        before_pose = np.where(before[:, None], rows.take("pose", np.maximum(index - 1, 0)), self._previous_pose)
        before_joints = np.where(before[:, None], rows.take("joints", np.maximum(index - 1, 0)), self._previous_joints)
        # each joint's speed at the row, over each interval beside it: the TCP's speed times its turn a mm; and
        # its acceleration where the path bends it (q″·ṡ², the central difference of those turns a mm)
        joint_speed = np.zeros((len(index), 5))
        slopes, lengths = [], []
        for other_pose, other_joints in (
            (before_pose, before_joints),
            (rows.take("pose", index + 1), rows.take("joints", index + 1)),
        ):
            length = np.linalg.norm(other_pose[:, :3] - pose[:, :3], axis=1)
            moved = length > 0
            slope = np.zeros((len(index), 5))
            slope[moved] = np.abs(other_joints[moved] - joints[moved]) / length[moved, None]
            joint_speed = np.maximum(joint_speed, speed[:, None] * slope)
            slopes.append(np.where(moved[:, None], (other_joints - joints) / np.maximum(length, 1e-300)[:, None], 0.0))
            lengths.append(length)
        span = np.maximum(lengths[0] + lengths[1], 1e-300)[:, None]
        joint_acceleration = np.abs(slopes[1] + slopes[0]) * 2.0 / span * (speed * speed)[:, None]
        joint = np.where(
            by_acceleration,
            np.argmax(joint_acceleration / self.max_acceleration, axis=1),
            np.argmax(joint_speed / self.max_speed, axis=1),
        )
        # self.timed counts the rows before this part, which starts at ``offset`` of ``rows``
        move = np.searchsorted(self.layout.move_starts, self.timed + index - offset, side="right") - 1
        found = self.slowest
        found.speed[key] = speed
        found.move[key] = move
        found.segment[key] = rows.take("segment", index)
        found.u[key] = rows.take("u", index)
        found.position[key] = pose[:, :3]
        found.joint[key] = joint
        found.by_acceleration[key] = by_acceleration
        found.reached[key] = np.where(
            by_acceleration, joint_acceleration[np.arange(len(key)), joint], joint_speed[np.arange(len(key)), joint]
        )

    def diagnostics(self, failed: set[int]) -> list[Diagnostic]:
        """One ``speed-limited`` warning per statement that has one, but for the ``failed`` statements
        (whose errors come first: the path they would follow is not the one timed)."""
        out = self._overlong()
        found = self.slowest
        for statement_index in np.flatnonzero(found.count).tolist():
            if statement_index in failed:
                continue
            move = self.layout.moves[int(found.move[statement_index])]
            law = move.law
            assert isinstance(law, PathLaw)
            statement = self.statements[statement_index]
            segment = int(found.segment[statement_index])
            x, y, z = found.position[statement_index].tolist()
            speed, u = float(found.speed[statement_index]), float(found.u[statement_index])
            more = int(found.count[statement_index]) - 1
            tail = f" (and {counted(more, 'more sample')} of this statement)" if more > 0 else ""
            j = int(found.joint[statement_index])
            reached = float(found.reached[statement_index])
            if found.by_acceleration[statement_index]:
                maximum = self.max_acceleration[j]
                binds = (
                    f"its acceleration binds: the path's bend there asks {reached:.1f}°/s² of it, "
                    f"{100 * reached / maximum:.0f} % of its maximum {joint_rate(maximum, 's²')}, and keeps the "
                    "rest for speeding up and slowing down"
                )
            else:
                maximum = self.max_speed[j]
                binds = (
                    f"its speed binds: it turns at {reached:.1f}°/s there, {100 * reached / maximum:.0f} % of its "
                    f"maximum {joint_rate(maximum)}"
                )
            out.append(
                Diagnostic.at(
                    move.segment_span(statement, segment),
                    "warning",
                    "speed-limited",
                    f"the TCP slows to {speed:.1f} mm/s of the {law.speed:g} mm/s asked "
                    f"{move.segment_label(segment)} at u = {u:.2f} (x {x:.1f}, y {y:.1f}, z {z:.1f} mm): "
                    f"joint {j + 1} ({JOINT_NAMES[j]}) holds it, {binds}{tail}",
                    _HINTS[j],
                )
            )
        return out

    def _overlong(self) -> list[Diagnostic]:
        """The error of a program that takes longer than MAX_DURATION, at the statement that goes past it."""
        if self.overlong is None:
            return []
        statement, t = self.overlong
        return [
            Diagnostic.at(
                self.statements[statement].span,
                "error",
                "invalid-parameter",
                f"the program would take more than {format_duration(MAX_DURATION)} ({MAX_DURATION:,.0f} s, the "
                f"longest virbot plans): it passes that here, at {format_duration(t)}",
                "raise speed, joint_speed or the [limits], or shorten the WAITs: a real arm does not run one "
                "program for days",
            )
        ]


class _Slowest:
    """Per statement ``(statements,)``: how many of its rows a joint holds back (count) and, at the slowest of
    them, the TCP's speed there (mm/s, inf: none yet), its move, segment, u, position ``(statements, 3)``
    mm, the joint that holds it back, whether by its acceleration (its speed otherwise) and what it reaches
    there (deg/s, or deg/s²)."""

    def __init__(self, statements: int) -> None:
        self.count = np.zeros(statements, dtype=np.int64)
        self.speed = np.full(statements, np.inf)
        self.move = np.zeros(statements, dtype=np.int64)
        self.segment = np.zeros(statements, dtype=np.int32)
        self.u = np.zeros(statements)
        self.position = np.zeros((statements, 3))
        self.joint = np.zeros(statements, dtype=np.int64)
        self.by_acceleration = np.zeros(statements, dtype=bool)
        self.reached = np.zeros(statements)


class _EndToEnd:
    """Rows laid end to end in several Samples (the rows still waiting, then a new chunk), by their index."""

    def __init__(self, parts: Sequence[Samples]) -> None:
        self.parts = [part for part in parts if len(part)]
        self.starts = np.cumsum([0] + [len(part) for part in self.parts])

    def _pieces(self, a: int, b: int) -> list[tuple[Samples, int, int]]:
        """(part, first, stop) of each part's share of rows a … b-1, ``first`` the part's first row's index."""
        pieces = []
        for part, first in zip(self.parts, self.starts, strict=False):
            if max(a, first) < min(b, first + len(part)):
                pieces.append((part, int(first), min(b, first + len(part))))
        return pieces

    def column(self, name: str, a: int, b: int) -> np.ndarray:
        pieces = [getattr(part, name)[max(a, first) - first : stop - first] for part, first, stop in self._pieces(a, b)]
        return pieces[0] if len(pieces) == 1 else np.concatenate(pieces)

    def take(self, name: str, rows: int | np.ndarray) -> np.ndarray:
        """Column ``name`` at ``rows`` (an index, or ``(k,)`` indices) of the rows end to end."""
        at = np.asarray(rows)
        part = np.searchsorted(self.starts, at, side="right") - 1
        if np.ndim(at) == 0:
            return getattr(self.parts[int(part)], name)[int(at - self.starts[part])].copy()
        out = np.empty((len(at), *getattr(self.parts[0], name).shape[1:]), dtype=getattr(self.parts[0], name).dtype)
        for p in np.unique(part).tolist():  # a few parts: the rows still waiting, then a chunk
            here = part == p
            out[here] = getattr(self.parts[p], name)[at[here] - self.starts[p]]
        return out


# What makes each joint turn fast along a path, and what to do about it. The path is kept either way: only
# its timing changes.
_ARM = (
    "the arm folds or stretches fast here, near the edge of its reach or close to its base: keep the path "
    "away from there, or accept the slowdown"
)
_WRIST = "the wrist turns fast here: spread the turn over more of the path, or accept the slowdown"
_HINTS = (
    "the base turns fast where the path passes close to the base axis: keep the path farther from it, or "
    "accept the slowdown",
    _ARM,
    _ARM,
    _WRIST,
    _WRIST,
)

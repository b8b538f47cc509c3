"""The plan's clock over its samples: every row's ``t``, and the ``speed-limited`` warnings where a joint's
maximum speed holds the TCP below the speed asked for (SPEC §7)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..diagnostics import Diagnostic
from ..robot import JOINT_NAMES, RobotModel
from ..statements import Statement
from .samples import Samples
from .timing import Clock, PathLaw, Timed

if TYPE_CHECKING:
    from .layout import Layout


class Timekeeper:
    """Times a plan's rows (after its HOME row) fed in order, in chunks of any size.

    :meth:`feed` takes the next rows, whose ``t`` the clock fills as they are timed; :meth:`take` says how
    many more are: a path move's rows wait for the rows within their look-ahead. The slowest row of each
    statement where a joint limits the speed is kept for its ``speed-limited`` warning.
    """

    def __init__(self, layout: Layout, statements: Sequence[Statement], robot: RobotModel) -> None:
        self.layout = layout
        self.statements = statements
        self.max_speed = np.array(robot.max_joint_speed)
        self.clock = Clock(
            [move.law for move in layout.moves],
            [move.count for move in layout.moves],
            layout.start_pose,
            layout.start_joints,
            1.0 / self.max_speed,
        )
        self.timed = 0  # rows timed so far
        self._previous_pose = layout.start_pose.copy()  # the last row timed: HOME's at first
        self._previous_joints = layout.start_joints.copy()
        self.slowest: dict[int, tuple[int, dict]] = {}  # statement -> (move, details)
        self.counts: dict[int, int] = {}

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
            last = rows.row(offset + part.count - 1)
            self._previous_pose, self._previous_joints = last.pose[0].copy(), last.joints[0].copy()
            offset += part.count
            self.timed += part.count
        return offset

    def _record(self, rows: _EndToEnd, offset: int, part: Timed) -> None:
        """Keep the slowest limited row of each statement among the part's rows, from ``offset`` of ``rows``."""
        limited = offset + part.limited
        statement = rows.column("statement", offset, offset + part.count)[part.limited]
        firsts = np.flatnonzero(np.r_[True, statement[1:] != statement[:-1]])
        counts = np.diff(np.r_[firsts, len(limited)])
        for first, count in zip(firsts, counts, strict=True):
            slowest = first + int(np.argmin(part.speed[first : first + count]))
            index, speed = int(limited[slowest]), float(part.speed[slowest])
            key = int(statement[first])
            self.counts[key] = self.counts.get(key, 0) + int(count)
            if key in self.slowest and self.slowest[key][1]["speed"] <= speed:
                continue
            row = rows.row(index)
            pose, joints = row.pose[0], row.joints[0]
            if index:
                before = rows.row(index - 1)
                before_pose, before_joints = before.pose[0], before.joints[0]
            else:
                before_pose, before_joints = self._previous_pose, self._previous_joints
            after = rows.row(index + 1)  # a limited row is never a move's last: the next is fed
            # each joint's speed at the row, over each interval beside it: the TCP's speed times its turn a mm
            joint_speed = np.zeros(5)
            for other_pose, other_joints in ((before_pose, before_joints), (after.pose[0], after.joints[0])):
                length = float(np.linalg.norm(other_pose[:3] - pose[:3]))
                if length > 0:
                    np.maximum(joint_speed, speed * np.abs(other_joints - joints) / length, out=joint_speed)
            joint = int(np.argmax(joint_speed / self.max_speed))
            # self.timed counts the rows before this part, which starts at ``offset`` of ``rows``
            move = int(np.searchsorted(self.layout.move_starts, self.timed + index - offset, side="right")) - 1
            self.slowest[key] = (
                move,
                {
                    "segment": int(row.segment[0]),
                    "u": float(row.u[0]),
                    "pose": pose.copy(),
                    "speed": speed,
                    "joint": joint,
                    "joint_speed": float(joint_speed[joint]),
                },
            )

    def diagnostics(self, failed: set[int]) -> list[Diagnostic]:
        """One ``speed-limited`` warning per statement that has one, but for the ``failed`` statements
        (whose errors come first: the path they would follow is not the one timed)."""
        out = []
        for statement_index, (move_index, d) in self.slowest.items():
            if statement_index in failed:
                continue
            move = self.layout.moves[move_index]
            law = move.law
            assert isinstance(law, PathLaw)
            statement = self.statements[statement_index]
            segment = d["segment"]
            x, y, z = d["pose"][:3]
            more = self.counts[statement_index] - 1
            tail = f" (and {more} more sample{'s' if more > 1 else ''} of this statement)" if more > 0 else ""
            j = d["joint"]
            maximum = self.max_speed[j]
            out.append(
                Diagnostic.at(
                    move.segment_span(statement, segment),
                    "warning",
                    "speed-limited",
                    f"the TCP slows to {d['speed']:.1f} mm/s of the {law.speed:g} mm/s asked "
                    f"{move.segment_label(segment)} at u = {d['u']:.2f} (x {x:.1f}, y {y:.1f}, z {z:.1f} mm): "
                    f"joint {j + 1} ({JOINT_NAMES[j]}) turns at {d['joint_speed']:.1f}°/s there, "
                    f"{100 * d['joint_speed'] / maximum:.0f} % of its maximum {maximum:g}°/s{tail}",
                    _HINTS[j],
                )
            )
        return out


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

    def row(self, i: int) -> Samples:
        ((part, first, _),) = self._pieces(i, i + 1)
        return part.view(i - first, i - first + 1)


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

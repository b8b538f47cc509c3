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

    :meth:`feed` takes the next rows; :meth:`take_into` writes the times of the rows that are timed since
    into the first rows of the ones still waiting and says how many: a path move's rows wait for the rows
    within their look-ahead. The slowest row of each statement where a joint limits the speed is kept for
    its ``speed-limited`` warning.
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
        self.clock.feed(rows.pose, rows.joints)

    def take_into(self, waiting: Samples) -> int:
        """Fill ``t`` of the first rows of ``waiting`` (the rows fed and not timed yet) that are timed now;
        returns how many they are."""
        offset = 0
        for part in self.clock.take():
            rows = waiting.view(offset, offset + len(part.t))
            rows.t[:] = part.t
            if part.limited.any():
                # a limited row is never a move's last: the row after it is fed
                self._record(rows, part, waiting.view(offset + 1, offset + len(part.t) + 1))
            self._previous_pose = rows.pose[-1].copy()
            self._previous_joints = rows.joints[-1].copy()
            offset += len(part.t)
            self.timed += len(part.t)
        return offset

    def _record(self, rows: Samples, part: Timed, after: Samples) -> None:
        """Keep the slowest limited row of each statement in ``rows`` (``after``: the row after each)."""
        limited = np.flatnonzero(part.limited)
        statement = rows.statement[limited]
        firsts = np.flatnonzero(np.r_[True, statement[1:] != statement[:-1]])
        counts = np.diff(np.r_[firsts, len(limited)])
        for first, count in zip(firsts, counts, strict=True):
            group = limited[first : first + count]
            row = int(group[np.argmin(part.speed[group])])
            key = int(rows.statement[row])
            self.counts[key] = self.counts.get(key, 0) + int(count)
            if key in self.slowest and self.slowest[key][1]["speed"] <= part.speed[row]:
                continue
            before = rows.pose[row - 1] if row else self._previous_pose
            before_joints = rows.joints[row - 1] if row else self._previous_joints
            # each joint's speed at the row, over each interval beside it: the TCP's speed times its turn a mm
            joint_speed = np.zeros(5)
            for pose, joints in ((before, before_joints), (after.pose[row], after.joints[row])):
                length = float(np.linalg.norm(pose[:3] - rows.pose[row, :3]))
                if length > 0:
                    turn = np.abs(joints - rows.joints[row]) / length
                    np.maximum(joint_speed, part.speed[row] * turn, out=joint_speed)
            joint = int(np.argmax(joint_speed / self.max_speed))
            move = int(np.searchsorted(self.layout.move_starts, self.timed + row, side="right")) - 1
            self.slowest[key] = (
                move,
                {
                    "segment": int(rows.segment[row]),
                    "u": float(rows.u[row]),
                    "pose": rows.pose[row].copy(),
                    "speed": float(part.speed[row]),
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

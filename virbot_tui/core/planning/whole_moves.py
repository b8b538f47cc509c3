"""Moves timed whole (REFERENCE §7, see ``timing``): the moves whose rows a feed of the :class:`~.timing.Clock`
holds from first to last, timed together, each kind in a few whole-array steps (a program of 100,000
statements has as many moves), with the bits the clock's move-by-move path gives them; and the moves' laws as
arrays (:class:`LawColumns`), as that timing reads them. Units: seconds, mm, degrees.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .laws import HoldLaw, JointLaw, MoveLaw, PathLaw
from .path_moves import time_path_moves
from .profiles import thread_scratch, trapezoid_times
from .steps import STEPS

# The kinds of law, as LawColumns.kind holds them.
PATH, JOINT, HOLD = range(3)


@dataclass(frozen=True, slots=True)
class LawColumns:
    """The moves' laws as ``(moves,)`` arrays, for timing many moves at once: count, ends (the rows up to
    each move's end), kind (PATH, JOINT, HOLD); a path move's speed and acceleration, a hold's seconds,
    a joint move's trapezoid (peak, ramp, duration, profile_acceleration; its length is 1); 0 elsewhere."""

    count: np.ndarray
    ends: np.ndarray
    kind: np.ndarray
    speed: np.ndarray
    acceleration: np.ndarray
    seconds: np.ndarray
    peak: np.ndarray
    ramp: np.ndarray
    duration: np.ndarray
    profile_acceleration: np.ndarray

    @classmethod
    def of(cls, laws: Sequence[MoveLaw], counts: Sequence[int]) -> LawColumns:
        table = np.array([_COLUMNS_OF[type(law)](law) for law in laws], dtype=float).reshape(-1, 8)
        count = np.array(counts, dtype=np.int64)
        return cls(count, np.cumsum(count), table[:, 0].astype(np.int8), *table[:, 1:].T)


# Each kind of law as a row of LawColumns: kind, speed, acceleration, seconds, peak, ramp, duration,
# profile_acceleration (1 where there is no profile: never divided by 0).
_COLUMNS_OF = {
    PathLaw: lambda law: (PATH, law.speed, law.acceleration, 0.0, 0.0, 0.0, 0.0, 1.0),
    HoldLaw: lambda law: (HOLD, 0.0, 0.0, law.seconds, 0.0, 0.0, 0.0, 1.0),
    JointLaw: lambda law: (
        JOINT,
        0.0,
        0.0,
        0.0,
        law.profile.peak,
        law.profile.ramp,
        law.profile.duration,
        law.profile.acceleration,
    ),
}


def time_whole_moves(
    moves: LawColumns, first: int, stop: int, steps: np.ndarray, t: np.ndarray, max_acceleration: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """Time moves ``first`` … ``stop``-1 of ``moves``, whose rows' steps ``(STEPS, n)`` are all here, into ``t``
    ``(n,)``, each row's seconds after the row before: each kind of move in a few whole-array steps, not move
    by move (a program of 100,000 statements has as many moves). Every row gets the bits the move-by-move path
    gives it: the same kernels in the same order, on ``(moves, rows)`` arrays for the path moves of each
    length. The rows (from 0) where a joint's limits hold the TCP below the set speed, its speed there and
    whether an acceleration holds it (``timing.Timed``'s), in order; None when no path move is among them.
    ``max_acceleration`` ``(5,)``: each joint's (deg/s²)."""
    n = t.shape[0]
    r = steps[1]
    counts = moves.count[first:stop]
    move_of_row = np.repeat(np.arange(first, stop), counts)
    begin = np.cumsum(counts) - counts  # each move's first row, here
    k = np.arange(n) - np.repeat(begin - 1, counts)  # the row's sample in its move, from 1
    kind = moves.kind[move_of_row]
    holds = np.flatnonzero(kind == HOLD)
    t[holds] = np.maximum(moves.seconds[move_of_row[holds]], r[holds])
    turns = np.flatnonzero(kind == JOINT)
    if len(turns):  # the progress of a joint move is its row over its rows; sample 0 is at rest (t 0)
        of = move_of_row[turns]
        arrived = trapezoid_times(
            k[turns] / moves.count[of],
            1.0,
            moves.peak[of],
            moves.ramp[of],
            moves.duration[of],
            moves.profile_acceleration[of],
        )
        before = np.empty_like(arrived)
        before[1:] = arrived[:-1]
        before[k[turns] == 1] = 0.0
        arrived -= before
        t[turns] = np.maximum(arrived, r[turns], out=arrived)
    path_moves = np.flatnonzero((moves.kind[first:stop] == PATH) & (counts > 0))
    limited_rows, limited_speeds, limited_kinds = [], [], []
    scratch = thread_scratch()
    for same, count in _path_move_groups(path_moves, counts[path_moves]):
        own = counts[same]
        rows = begin[same][:, None] + np.arange(count)
        law = moves.speed[first + same][:, None], moves.acceleration[first + same][:, None]
        if (own < count).any():  # moves of a few lengths, padded to the longest
            real = np.arange(count) < own[:, None]
            rows_of = scratch.take("padded steps", (STEPS, len(same), count))
            rows_of.fill(0.0)
            rows_of[:, real] = steps[:, rows[real]]
            dt, limited, speed, kind = time_path_moves(*law, rows_of, max_acceleration, scratch, own)
            t[rows[real]] = dt[real]
        else:
            # one move of this length (a long one, often): its rows' steps and times as slices, not copies
            at = slice(int(rows[0, 0]), int(rows[0, 0]) + count) if len(same) == 1 else rows
            rows_of = steps[:, None, at] if len(same) == 1 else steps[:, rows]
            dt, limited, speed, kind = time_path_moves(*law, rows_of, max_acceleration, scratch)
            t[at] = dt[0] if len(same) == 1 else dt
        limited_rows.append(rows[limited])
        limited_speeds.append(speed)
        limited_kinds.append(kind)
    if not limited_rows:
        return None
    rows, speed, kind = (np.concatenate(x) for x in (limited_rows, limited_speeds, limited_kinds))
    order = np.argsort(rows, kind="stable")
    return rows[order], speed[order], kind[order]


# Padding the path moves of a feed to the longest one's rows may cost up to twice their rows and this many more:
# below it, one call (a call's numpy calls are most of a short move's cost), above, one call a length.
_PADDED_SLACK = 4096


def _path_move_groups(moves: np.ndarray, counts: np.ndarray) -> list[tuple[np.ndarray, int]]:
    """The path moves ``moves`` ``(k,)`` of ``counts`` ``(k,)`` rows, grouped to be timed at once: all of them
    padded to the longest where that costs little, else those of each length; (moves, rows) each."""
    if not len(moves):
        return []
    longest = int(counts.max())
    if len(moves) * longest <= 2 * int(counts.sum()) + _PADDED_SLACK:
        return [(moves, longest)]
    return [(moves[counts == count], int(count)) for count in np.unique(counts)]

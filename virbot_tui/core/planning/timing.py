"""The time law of REFERENCE §7: when the arm reaches each sample of its path.

Every move starts and ends at rest (joins are C0). Three kinds of move:

- **Path moves** (GS, GP, the implicit straight move): the path coordinate ``s`` is the TCP's arc length (mm)
  along the samples. The TCP runs at ``speed`` and ramps at ``acceleration`` along ``s``; wherever a joint
  would pass its maximum speed or acceleration (q̈ = q′·s̈ + q″·ṡ², ``profiles.joint_terms`` and
  ``sample_bounds``), the TCP slows just enough. Each interval k between samples k−1 and k gets the
  cap ``min(speed, Δs_k / r_k)`` with ``r_k = max_j |Δq_kj| / qdot_max_j`` (the time the interval's fastest
  joint needs, and lower where a joint turns back: ``profiles.joint_terms``); a sample's cap is the lower
  of its two intervals' (0 at the move's ends) and of its own and its neighbours' bend caps. The fastest
  speed profile under those caps and each interval's acceleration a_k is, in squared speed ``w = v²``,
  ``w_i = min_k (V_k² + 2|S_i − S_k|)`` with ``S`` the running sum of ``a_k·d_k`` (speeding up and slowing
  down each their own): a forward pass (a running minimum of ``V² − 2S``, taken as the running maximum of
  ``2S + speed² − V²``) and a backward one (of ``V² + 2S``, reversed), closed forms with no loop per
  sample. Between two samples the TCP accelerates, cruises at the interval's cap and decelerates (a
  trapezoid in the interval, exact for a straight line at any granularity); no interval is shorter than
  ``r_k``, so no joint passes its maximum even where the TCP stands still and only the gripper turns.
- **Joint moves** (HOME, the elbow change): every joint follows the same trapezoid in the move's progress
  ``u`` (0 … 1): at most ``joint_speed`` percent of each joint's maximum speed and its maximum acceleration,
  so all joints start and stop together; the samples' times invert that profile in closed form.
- **Holds** (OPEN, CLOSE, WAIT): the move's one sample comes ``seconds`` after the one before.

Streaming: a sample's backward-pass value only depends on the samples within ``speed²`` of 2S ahead of it
(twice the braking distance: further terms exceed the sample's own by ``speed²`` at least), so a
:class:`Clock` fed chunk by chunk holds back only the samples whose look-ahead is not yet known, and gives
every sample the same bits, whatever the chunks.

Units: seconds, mm, degrees; arrays document their shapes.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .laws import HoldLaw, MoveLaw, PathLaw
from .path_moves import AT_CAP, start_bound
from .profiles import (
    backward_pass,
    forward_pass,
    hold_to_bends,
    interval_caps,
    interval_times,
    joint_terms,
    sample_bounds,
    sample_caps,
    thread_scratch,
)
from .steps import STEP_BLOCK, STEPS, StepsAsNeeded, steps_for
from .whole_moves import PATH, LawColumns, time_whole_moves

# Rows a path move is worked on at a time: long enough that numpy's loops outweigh the Python between them
# (about 150 µs a block), short enough that the work arrays, made once, stay under 8 MB (measured at 1000 ×
# 1000: 65,536 rows timed 6-10 % faster than 32,768, 131,072 slower again).
_BLOCK = STEP_BLOCK


@dataclass(slots=True)
class Timed:
    """A run of ``count`` consecutive rows whose times are now written; ``limited`` ``(k,)`` the rows among
    them (from 0) where a joint's limits hold the TCP below the set speed, ``speed`` ``(k,)`` the TCP's speed
    there (mm/s) and ``by_acceleration`` ``(k,)`` whether a joint's acceleration holds it there (its speed
    otherwise)."""

    count: int
    limited: np.ndarray
    speed: np.ndarray
    by_acceleration: np.ndarray


_NONE_LIMITED = (np.empty(0, dtype=np.intp), np.empty(0), np.empty(0, dtype=bool))


class _Window:
    """Per-sample numbers of the path move's samples not timed yet, in growable columns (the first ``known``
    have their caps, their intervals' accelerations and their forward pass), and the work arrays of their
    timing, made once. ``steps`` ``(STEPS, …)`` holds each row's step (d, r, the joints' turns dq); the
    interval of a sample is the one that ends there."""

    columns = ("w_interval_caps", "w_caps", "forward", "s_up", "s_down", "up", "down", "trapezoid_caps", "curved")
    work = (
        "backward", "w", "v", "up_at", "down_at", "uncurved", "back_before", "back_after", "interval_caps", "bends",
        "span", "at_rest",
    )  # fmt: skip

    def __init__(self, capacity: int) -> None:
        self.size = 0  # samples held
        self.known = 0
        self.capacity = 0
        self._grow(capacity)

    @property
    def d(self) -> np.ndarray:
        return self.steps[0]

    @property
    def r(self) -> np.ndarray:
        return self.steps[1]

    def _grow(self, capacity: int) -> None:
        for name in (*self.columns, "steps"):
            rows = (STEPS,) if name == "steps" else ()
            grown = np.empty((*rows, capacity + 1), dtype=bool if name == "curved" else float)
            if self.size:
                grown[..., : self.size] = getattr(self, name)[..., : self.size]
            setattr(self, name, grown)
        for name in self.work:
            setattr(self, name, np.empty(capacity + 1))
        self.limited = np.empty(capacity + 1, dtype=bool)
        self.capacity = capacity

    def make_room(self, more: int) -> None:
        if self.size + more > self.capacity:
            self._grow(max(self.size + more, 2 * self.capacity))

    def drop(self, count: int) -> None:
        """Forget the first ``count`` samples (timed now)."""
        keep = self.size - count
        if keep:
            for name in (*self.columns, "steps"):
                array = getattr(self, name)
                array[..., :keep] = array[..., count : self.size]
        self.size, self.known = keep, self.known - count


class Clock:
    """The times of a plan's rows, fed in order, in chunks of any size: the same numbers whatever the chunks.

    ``laws`` and ``counts`` ``(moves,)`` give each move's law and number of rows (a move starts at the row
    before its first); ``start_pose`` and ``start_joints`` ``(5,)`` are the plan's first row (at t = 0,
    itself not fed); ``seconds_per_degree`` ``(5,)`` is 1 / each joint's maximum speed (deg/s) and
    ``max_acceleration`` ``(5,)`` each joint's maximum acceleration (deg/s²).
    :meth:`feed` takes the next rows and the array their times go to; a path move's rows are timed once the
    rows within its look-ahead are fed (or its end), and :meth:`take` says which runs of rows have been.
    """

    def __init__(
        self,
        laws: Sequence[MoveLaw],
        counts: Sequence[int],
        start_pose: np.ndarray,
        start_joints: np.ndarray,
        seconds_per_degree: np.ndarray,
        max_acceleration: np.ndarray,
    ) -> None:
        if len(laws) != len(counts):
            raise ValueError(f"one law a move: {len(laws)} laws for {len(counts)} moves")
        self.laws = list(laws)
        self.counts = [int(c) for c in counts]
        self._moves = LawColumns.of(self.laws, self.counts)
        self.seconds_per_degree = np.asarray(seconds_per_degree, dtype=float)
        self.max_acceleration = np.asarray(max_acceleration, dtype=float)
        self.t = 0.0  # of the last row timed
        self.previous_pose = np.array(start_pose, dtype=float)  # the last row fed
        self.previous_joints = np.array(start_joints, dtype=float)
        self.move = 0  # the move of the next row
        self.row_in_move = 0  # its rows fed so far
        self._ready: list[Timed] = []
        self._destinations: deque[np.ndarray] = deque()  # where the times of the rows waiting go, in order
        # The window holds the rows of one path move at most (a block's): a plan of short moves, most often
        # timed whole and never in the window, gets arrays as short (a block's cost 0.15-0.25 ms to allocate,
        # a fifth of the bundled programs' timing)
        moves = self._moves
        capacity = min(_BLOCK, int(moves.count[moves.kind == PATH].max(initial=0)) + 1)
        self._window = _Window(capacity)
        # Two running sums in one: the path's distances in speeding up (real) and in slowing down (imaginary),
        # 2a·d summed (see _know). A running sum waits on each addition in turn; a complex one does two at once,
        # exactly.
        self._sums = np.empty(capacity + 1, dtype=complex)
        self._begin_move()

    @property
    def waiting(self) -> int:
        """Rows fed and not timed yet."""
        return self._window.size

    @property
    def done(self) -> bool:
        """Every row of every move has been fed (and so timed)."""
        return self.move >= len(self.laws)

    def feed(self, pose: np.ndarray, joints: np.ndarray, t: np.ndarray) -> None:
        """The next rows: ``pose`` ``(n, 5)`` (x, y, z mm, pitch, roll degrees) and ``joints`` ``(n, 5)``
        degrees; ``t`` ``(n,)`` receives their times (s) as they become known, which may be during a later
        call."""
        if len(pose) == 0:
            return
        steps = steps_for(pose, joints, self.previous_pose, self.previous_joints, self.seconds_per_degree)
        self.previous_pose, self.previous_joints = pose[-1].copy(), joints[-1].copy()
        try:
            self._feed(t, steps)
        finally:
            steps.close()

    def _feed(self, t: np.ndarray, steps: StepsAsNeeded) -> None:
        """Time the rows of ``steps`` as far as their moves' laws let, their times to ``t`` ``(n,)``."""
        row, n = 0, len(t)
        while row < n:
            if self.done:
                raise ValueError(f"{n - row} rows more than the moves have")
            stop = self._whole_moves(n - row) if self.row_in_move == 0 else self.move
            if stop > self.move:  # whole moves, timed together
                rows = int(self._moves.ends[stop - 1] - self._moves.ends[self.move] + self.counts[self.move])
                part = slice(row, row + rows)
                self._time_whole_moves(self.move, stop, steps.rows(row, row + rows), t[part])
                row += rows
                self.move = stop
                self._begin_move()
                continue
            # the rest of a move begun in an earlier feed, or the first part of one this feed does not end
            law, count = self.laws[self.move], self.counts[self.move]
            step = min(n - row, count - self.row_in_move, self._rows_that_fit(law))
            part = slice(row, row + step)
            last = self.row_in_move + step == count
            self._destinations.append(t[part])
            if isinstance(law, PathLaw):
                self._feed_path(law, steps, row, step, last)
            else:
                r = steps.rows(row, row + step)[1]
                if isinstance(law, HoldLaw):
                    dt = np.full(step, law.seconds)
                else:  # the move's progress is its row over its rows
                    dt = np.diff(law.profile.time_at(np.arange(self.row_in_move, self.row_in_move + step + 1) / count))
                self._emit(np.maximum(dt, r, out=dt), *_NONE_LIMITED)
            self.row_in_move += step
            row += step
            if last:
                self.move += 1
                self._begin_move()

    def _rows_that_fit(self, law: MoveLaw) -> int:
        """The rows of a move to take next: for a path move, those that fit in the window beside the rows
        waiting there for their look-ahead (its arrays, a block's, then never grow: fresh pages cost more
        than the work), unless the look-ahead holds more than half a block."""
        room = _BLOCK - self._window.size if isinstance(law, PathLaw) else _BLOCK
        return room if room >= _BLOCK // 2 else _BLOCK

    def _whole_moves(self, rows: int) -> int:
        """The move after the last of the moves from the current one that end within the next ``rows`` rows
        (at most a block's): the current move itself when it does not."""
        ends = self._moves.ends
        before = ends[self.move] - self.counts[self.move]  # rows of the moves before
        return int(np.searchsorted(ends, before + min(rows, _BLOCK), side="right"))

    def _time_whole_moves(self, first: int, stop: int, steps: np.ndarray, t: np.ndarray) -> None:
        """Time moves ``first`` … ``stop``-1, whose rows' steps ``(STEPS, n)`` are all here, into ``t`` ``(n,)``
        (``whole_moves``), after the row before."""
        limited = time_whole_moves(self._moves, first, stop, steps, t, self.max_acceleration)
        t[0] += self.t  # a running sum that goes on from the row before: the same bits in any chunks
        np.cumsum(t, out=t)
        self.t = float(t[-1])
        self._ready.append(Timed(t.shape[0], *(limited or _NONE_LIMITED)))

    def take(self) -> list[Timed]:
        """The runs of rows timed since the last call, in order."""
        ready, self._ready = self._ready, []
        return ready

    # -- the moves -----------------------------------------------------------------------------------------

    def _begin_move(self) -> None:
        while not self.done and self.counts[self.move] == 0:
            self.move += 1
        self.row_in_move = 0
        self._distances = 0j  # the running sums (see _sums) at the last sample known: 0 at the move's start
        self._w = 0.0  # squared speed of the last row timed: at rest
        # the last sample known's accelerations and cap: none before the move's first sample
        self._up = self._down = self._cap = self._back = self._bend = np.inf
        law = self.laws[self.move] if not self.done else None
        self._carry = law.speed * law.speed if isinstance(law, PathLaw) else 0.0

    def _emit(self, dt: np.ndarray, limited: np.ndarray, speed: np.ndarray, by_acceleration: np.ndarray) -> None:
        """The next ``len(dt)`` rows waiting come ``dt`` seconds after the row before each: their times."""
        dt[0] += self.t  # a running sum that goes on from the row before: the same bits in any chunks
        self._deliver(np.cumsum(dt, out=dt), Timed(len(dt), limited, speed, by_acceleration))

    def _deliver(self, times: np.ndarray, part: Timed) -> None:
        """The times of the next ``part.count`` rows waiting, to where they go."""
        done = 0
        while done < len(times):
            destination = self._destinations[0]
            take = min(len(destination), len(times) - done)
            destination[:take] = times[done : done + take]
            if take == len(destination):
                self._destinations.popleft()
            else:
                self._destinations[0] = destination[take:]
            done += take
        self.t = float(times[-1])
        self._ready.append(part)

    def _feed_path(self, law: PathLaw, steps: StepsAsNeeded, row: int, n: int, last: bool) -> None:
        """The next ``n`` rows of the current path move, from row ``row`` of ``steps``."""
        window = self._window
        window.make_room(n)
        new = slice(window.size, window.size + n)
        steps.fill(window.steps[:, new], row)
        interval_caps(window.d[new], window.r[new], law.speed, window.w_interval_caps[new])
        window.size += n
        # Every sample but the last two knows its interval and the two after it (whether a joint turns back at
        # the next sample) now; the move's last sample is at rest.
        stop = window.size if last else window.size - 2
        if stop > window.known:
            self._know(law, window.known, stop, last)
            window.known = stop
        self._release(law, last)

    def _know(self, law: PathLaw, a: int, b: int, last: bool) -> None:
        """Samples a … b-1 of the window know their interval and the two after it (or end the move, at rest):
        their caps and bounds, their intervals' accelerations and trapezoid caps, the running sums of 2a·d
        (speeding up and slowing down) and their forward pass."""
        window = self._window
        n = b - a
        steps = window.steps
        if last:  # the move's last sample: at rest, no interval after it
            steps[:, b] = 0.0
        # the joint terms and bends of samples a … e-1 (b too, whose bend holds the interval before it, unless the
        # move ends), and the caps of intervals a … e-1 where a joint turns back at a sample beside them
        e = b if last else b + 1
        scratch = thread_scratch()
        back_before, back_after = window.back_before[: e - a], window.back_after[: e - a]
        bends, span, at_rest = window.bends[: e - a], window.span[: e - a], window.at_rest[: e - a]
        terms = joint_terms(
            steps[2:, a:e], steps[2:, a + 1 : e + 1], steps[0, a:e], steps[0, a + 1 : e + 1],
            self.max_acceleration, law.acceleration, bends, span, at_rest, back_before, back_after, scratch,
        )  # fmt: skip
        caps = np.minimum(window.w_interval_caps[a:e], back_before, out=window.interval_caps[: e - a])
        np.minimum(caps[1:], back_after[:-1], out=caps[1:])
        caps[0] = min(caps[0], self._back)
        self._back = float(back_after[n - 1])
        w_caps = window.w_caps[a:b]
        if last:
            sample_caps(caps, w_caps[:-1])
            w_caps[-1] = 0.0
        else:
            sample_caps(caps, w_caps)
        # the caps of the joints' speeds alone: a sample held below them is held by an acceleration
        uncurved = window.uncurved[:n]
        if last:
            sample_caps(window.w_interval_caps[a:b], uncurved[:-1])
            uncurved[-1] = 0.0
        else:
            sample_caps(window.w_interval_caps[a : b + 1], uncurved)
        if last:  # at rest there: no bend
            bends[-1] = np.inf
        hold_to_bends(w_caps, bends[:n], self._bend, bends[n] if not last else np.inf)
        self._bend = float(bends[n - 1])
        up_at, down_at = window.up_at[:n], window.down_at[:n]
        sample_bounds(terms, span[:n], at_rest[:n], w_caps, up_at, down_at, scratch)
        np.less(w_caps, uncurved, out=window.curved[a:b])
        # each interval's accelerations: the lesser of its two samples'; its trapezoid's cap: its own, and
        # not above both its samples' (a speed between them is not checked against their bends)
        up, down = window.up[a:b], window.down[a:b]
        np.minimum(up_at[1:], up_at[:-1], out=up[1:])
        np.minimum(down_at[1:], down_at[:-1], out=down[1:])
        if self._up == np.inf:  # the move's first interval: the bound of its start, at rest
            start = start_bound(steps[2:, a : a + 1], steps[0, a : a + 1], self.max_acceleration, law.acceleration)
            self._up = float(start[0])
        up[0], down[0] = min(self._up, up_at[0]), min(self._down, down_at[0])
        trapezoid_caps = window.trapezoid_caps[a:b]
        np.maximum(w_caps[1:], w_caps[:-1], out=trapezoid_caps[1:])
        trapezoid_caps[0] = max(self._cap, w_caps[0])
        if last:  # at rest by the move's end, not by a cap: its interval's own cap
            trapezoid_caps[-1] = np.inf
        np.minimum(trapezoid_caps, caps[:n], out=trapezoid_caps)
        self._up, self._down, self._cap = float(up_at[-1]), float(down_at[-1]), float(w_caps[-1])
        # 2a·d, up and down, summed along the path from the move's start
        if len(self._sums) < n:
            self._sums = np.empty(n, dtype=complex)
        sums = self._sums[:n]
        np.multiply(up, window.d[a:b], out=sums.real)
        np.multiply(down, window.d[a:b], out=sums.imag)
        sums *= 2.0
        sums[0] += self._distances
        np.cumsum(sums, out=sums)
        self._distances = complex(sums[-1])
        window.s_up[a:b], window.s_down[a:b] = sums.real, sums.imag
        self._carry = float(
            forward_pass(
                w_caps, window.s_up[a:b], law.speed * law.speed, self._carry, window.forward[a:b], window.backward
            )
        )

    def _release(self, law: PathLaw, last: bool) -> None:
        """Time the waiting samples whose look-ahead is known: all of them at the move's end."""
        window = self._window
        known = window.known
        if known == 0:
            return
        s_down = window.s_down[:known]
        top = law.speed * law.speed
        if last:
            ready = known
        else:  # a term of the backward pass further on exceeds a sample's own cap (at most speed²)
            ready = int(np.searchsorted(s_down, s_down[-1] - 2.0 * top, side="right"))
            if ready == 0:
                return
        w_caps = window.w_caps[:known]
        w = window.w[: ready + 1]
        w[0] = self._w
        np.minimum(backward_pass(w_caps, s_down, ready, window.backward[:known]), window.forward[:ready], out=w[1:])
        # the rows capped below the speed (a few), then those of them that run at their cap
        rows = np.flatnonzero(np.less(w_caps[:ready], top, out=window.limited[:ready]))
        if len(rows):
            rows = rows[w[1:][rows] >= w_caps[rows] * AT_CAP]
            if last and len(rows) and rows[-1] == ready - 1:
                rows = rows[:-1]  # at rest because the move ends there
        self._w = float(w[-1])
        n = ready
        v = np.sqrt(w, out=window.v[: n + 1])
        dt = interval_times(
            w, v, window.trapezoid_caps[:n], window.d[:n], window.r[:n], window.up[:n], window.down[:n],
            window.backward[:n], thread_scratch().take("interval times", (3, n)),
        )  # fmt: skip
        self._emit(dt, rows, v[1:][rows], window.curved[:n][rows])
        window.drop(ready)


__all__ = ["Clock", "Timed"]

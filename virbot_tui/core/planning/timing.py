"""The time law of SPEC §7: when the arm reaches each sample of its path.

Every move starts and ends at rest (joins are C0). Three kinds of move:

- **Path moves** (GS, GP, the implicit straight move): the path coordinate ``s`` is the TCP's arc length (mm)
  along the samples. The TCP runs at ``speed`` and ramps at ``acceleration`` along ``s``; wherever a joint
  would pass its maximum speed, the TCP slows just enough. Each interval k between samples k−1 and k gets the
  cap ``min(speed, Δs_k / r_k)`` with ``r_k = max_j |Δq_kj| / qdot_max_j`` (the time the interval's fastest
  joint needs); a sample's cap is the lower of its two intervals' (0 at the move's ends). The fastest speed
  profile under those caps and the acceleration is, in squared speed ``w = v²``,
  ``w_i = min_k (V_k² + 2a|s_i − s_k|)``: a forward pass (a running minimum of ``V² − 2as``, taken as the
  running maximum of ``2as + speed² − V²``) and a backward one (of ``V² + 2as``, reversed), closed forms
  with no loop per sample. Between two samples the TCP
  accelerates, cruises at the interval's cap and decelerates (a trapezoid in the interval, exact for a
  straight line at any granularity); no interval is shorter than ``r_k``, so no joint passes its maximum
  even where the TCP stands still and only the gripper turns.
- **Joint moves** (HOME, the elbow change): every joint follows the same trapezoid in the move's progress
  ``u`` (0 … 1): at most ``joint_speed`` percent of each joint's maximum speed and its maximum acceleration,
  so all joints start and stop together; the samples' times invert that profile in closed form.
- **Holds** (OPEN, CLOSE, WAIT): the move's one sample comes ``seconds`` after the one before.

Streaming: a sample's backward-pass value only depends on the samples within ``speed² / a`` ahead of it
(twice the braking distance: further terms exceed the sample's own by ``speed²`` at least), so a
:class:`Clock` fed chunk by chunk holds back only the samples whose look-ahead is not yet known, and gives
every sample the same bits, whatever the chunks.

Units: seconds, mm, degrees; arrays document their shapes.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

GRIPPER_SECONDS = 0.5  # OPEN and CLOSE (SPEC §7)
# A sample runs "at" its joint cap when its squared speed is this close to the cap's.
_AT_CAP = 1.0 - 1e-9
# Rows a path move is worked on at a time: long enough that numpy's loops outweigh the Python between them,
# short enough that the work arrays, made once, stay a few MB.
_BLOCK = 32_768
# Below any speed the arm can reach (mm/s): an interval of no length at rest takes no time.
_SLOWEST = 1e-300


def format_duration(seconds: float) -> str:
    """A duration as a person reads it: "0.5 s", "12.3 s", "2 min 05.1 s", "1 h 02 min 05 s"."""
    if seconds < 60:
        return f"{seconds:.1f} s"
    tenths = round(seconds * 10)
    minutes, tenths_left = divmod(tenths, 600)
    if minutes < 60:
        return f"{minutes} min {tenths_left / 10:04.1f} s"
    hours, minutes = divmod(minutes, 60)
    return f"{hours} h {minutes:02d} min {tenths_left // 10:02d} s"


# ---------------------------------------------------------------------------------------------------------
# the laws of the three kinds of move


@dataclass(frozen=True, slots=True)
class PathLaw:
    """A path move: the TCP at most at ``speed`` (mm/s), ramping at ``acceleration`` (mm/s²) along its arc."""

    speed: float
    acceleration: float

    @property
    def lookahead(self) -> float:
        """How far ahead (mm) a sample's speed can depend on: twice the braking distance."""
        return self.speed * self.speed / self.acceleration


@dataclass(frozen=True, slots=True)
class Trapezoid:
    """A rest-to-rest motion over ``length`` at most ``speed`` and ``acceleration``: accelerate, cruise,
    decelerate (no cruise when the length is too short to reach the speed: a triangle)."""

    length: float
    speed: float
    acceleration: float
    peak: float = field(init=False)  # the speed reached
    ramp: float = field(init=False)  # distance of each ramp
    duration: float = field(init=False)

    def __post_init__(self) -> None:
        peak = min(self.speed, float(np.sqrt(self.length * self.acceleration))) if self.length > 0 else 0.0
        ramp = peak * peak / (2 * self.acceleration) if peak > 0 else 0.0
        duration = 2 * peak / self.acceleration + (self.length - 2 * ramp) / peak if peak > 0 else 0.0
        object.__setattr__(self, "peak", peak)
        object.__setattr__(self, "ramp", ramp)
        object.__setattr__(self, "duration", duration)

    def time_at(self, s: np.ndarray) -> np.ndarray:
        """``(n,)`` seconds at which the motion reaches ``s`` ``(n,)`` (0 … length)."""
        s = np.asarray(s, dtype=float)
        if self.peak == 0:
            return np.zeros_like(s)
        a = self.acceleration
        ahead = np.maximum(self.length - s, 0.0)
        t = np.where(
            s <= self.ramp,
            np.sqrt(2 * np.maximum(s, 0.0) / a),
            np.where(
                ahead <= self.ramp,
                self.duration - np.sqrt(2 * ahead / a),
                self.peak / a + (s - self.ramp) / self.peak,
            ),
        )
        return t


def joint_trapezoid(
    delta: np.ndarray, max_speed: np.ndarray, max_acceleration: np.ndarray, percent: float
) -> Trapezoid:
    """The synchronised profile of a joint move by ``delta`` ``(5,)`` degrees, as a trapezoid in its progress
    u (length 1): each joint j follows ``delta_j · u(t)``, at most ``percent`` % of ``max_speed`` ``(5,)``
    deg/s and ``max_acceleration`` ``(5,)`` deg/s².

    It takes the time of the slowest joint (the one with the least speed and acceleration per degree to
    go); when one joint is bound by its speed and another by its acceleration, the common profile honours
    both and may take a little longer than either alone.
    """
    span = np.abs(np.asarray(delta, dtype=float))
    moving = span > 0
    if not moving.any():
        return Trapezoid(0.0, 1.0, 1.0)
    speed = float(np.min(max_speed[moving] * (percent / 100.0) / span[moving]))
    acceleration = float(np.min(max_acceleration[moving] / span[moving]))
    return Trapezoid(1.0, speed, acceleration)


@dataclass(frozen=True, slots=True)
class JointLaw:
    """A joint move: its samples at progress u follow ``profile``."""

    profile: Trapezoid


@dataclass(frozen=True, slots=True)
class HoldLaw:
    """A move of one sample that comes ``seconds`` after the sample before (OPEN, CLOSE, WAIT)."""

    seconds: float


MoveLaw = PathLaw | JointLaw | HoldLaw


# ---------------------------------------------------------------------------------------------------------
# path moves: the arrays (shapes in the names' docstrings; every function is elementwise or an exact scan)


def interval_lengths(
    xyz_t: np.ndarray, previous: np.ndarray, out: np.ndarray, scratch: np.ndarray | None = None
) -> np.ndarray:
    """``(n,)`` mm from each position of ``xyz_t`` ``(3, n)`` mm to the one before (``previous`` ``(3,)`` for
    the first), into ``out``; ``scratch``, ``(≥ n,)``, for the work."""
    step = np.empty(len(out) - 1) if scratch is None else scratch[: len(out) - 1]
    first = 0.0
    for axis in range(3):
        row = xyz_t[axis]
        np.subtract(row[1:], row[:-1], out=step)
        step *= step
        if axis:
            out[1:] += step
        else:
            out[1:] = step
        first += (row[0] - previous[axis]) ** 2
    out[0] = first
    return np.sqrt(out, out=out)


def interval_joint_times(
    joints_t: np.ndarray,
    previous: np.ndarray,
    seconds_per_degree: np.ndarray,
    out: np.ndarray,
    scratch: np.ndarray | None = None,
) -> np.ndarray:
    """``(n,)`` seconds the fastest joint needs at its maximum speed from each row of ``joints_t`` ``(5, n)``
    degrees to the one before (``previous`` ``(5,)`` for the first), into ``out``; ``seconds_per_degree``
    ``(5,)`` is 1 / each joint's maximum speed; ``scratch``, ``(≥ n,)``, for the work."""
    step = np.empty(len(out) - 1) if scratch is None else scratch[: len(out) - 1]
    for joint, row in enumerate(joints_t):
        np.subtract(row[1:], row[:-1], out=step)
        np.abs(step, out=step)
        step *= seconds_per_degree[joint]
        if joint:
            np.maximum(out[1:], step, out=out[1:])
        else:
            out[1:] = step
    out[0] = float(np.max(np.abs(joints_t[:, 0] - previous) * seconds_per_degree))
    return out


def interval_caps(d: np.ndarray, r: np.ndarray, speed: float, out: np.ndarray) -> np.ndarray:
    """``(n,)`` the highest speed along each interval of ``d`` ``(n,)`` mm whose fastest joint needs ``r``
    ``(n,)`` s: ``min(speed, d / r)``, ``speed`` where no joint moves."""
    with np.errstate(divide="ignore", invalid="ignore"):
        np.divide(d, r, out=out)
    return np.fmin(out, speed, out=out)


def interval_times(
    w: np.ndarray,
    v: np.ndarray,
    caps: np.ndarray,
    d: np.ndarray,
    r: np.ndarray,
    acceleration: float,
    out: np.ndarray,
    scratch: np.ndarray,
) -> np.ndarray:
    """``(n,)`` seconds of each interval, from speed ``v[k]`` to ``v[k+1]`` ``(n+1,)`` mm/s (``w = v²``) over
    ``d`` ``(n,)`` mm: up at ``acceleration`` to the peak ``min(cap, sqrt((w0 + w1)/2 + a·d))``, cruise,
    down (the fastest motion within the interval), and never shorter than ``r`` ``(n,)`` s, the time its
    fastest joint needs: ``(2·peak − v0 − v1) / a + (d − (2·peak² − w0 − w1) / 2a) / peak``. Into ``out``
    ``(n,)``, with ``scratch`` ``(3, ≥ n)`` for the work (temporaries of this size would cost page faults)."""
    n = len(d)
    total, peak2, work = scratch[0, :n], scratch[1, :n], scratch[2, :n]
    np.add(w[:-1], w[1:], out=total)
    np.multiply(total, 0.5, out=peak2)
    peak2 += np.multiply(d, acceleration, out=work)
    np.minimum(peak2, np.multiply(caps, caps, out=work), out=peak2)
    cruise = np.add(peak2, peak2, out=out)
    cruise -= total
    cruise *= -0.5 / acceleration
    cruise += d
    np.maximum(cruise, 0.0, out=cruise)
    peak = np.sqrt(peak2, out=peak2)
    cruise /= np.maximum(peak, _SLOWEST, out=total)  # no length and no speed: no time, not 0/0
    ramps = np.add(peak, peak, out=work)
    ramps -= v[:-1]
    ramps -= v[1:]
    ramps *= 1.0 / acceleration
    cruise += ramps
    return np.maximum(cruise, r, out=cruise)


def sample_caps(caps: np.ndarray, out: np.ndarray) -> np.ndarray:
    """``(n,)`` each sample's squared cap: the lower of the caps of the intervals before and after it
    (``caps`` ``(n+1,)``), squared."""
    np.minimum(caps[:-1], caps[1:], out=out)
    return np.multiply(out, out, out=out)


def forward_pass(
    w_caps: np.ndarray, twice_a_s: np.ndarray, offset: float, carry: float, out: np.ndarray, scratch: np.ndarray
) -> float:
    """The squared speed each sample can reach accelerating from the samples before it, into ``out``
    ``(n,)``: ``min_{k<=i}(w_caps[k] + 2a(s[i] − s[k]))``, with ``twice_a_s`` = 2a·s ``(n,)``. ``offset`` is
    at least every ``w_cap`` (the move's speed²) and ``carry`` the running maximum of
    ``2a·s + offset − w_cap`` before the first sample (``offset`` at the move's start, at rest); returns the
    running maximum after the last; ``scratch`` ``(≥ n,)`` for the work.

    The terms are non-negative floats, whose order is that of their integer view: its running maximum is
    several times faster than a float's, and gives the same numbers.
    """
    shifted = np.add(twice_a_s, offset, out=scratch[: len(out)])
    terms = np.subtract(shifted, w_caps, out=out)
    running = terms.view(np.int64)
    np.maximum.accumulate(running, out=running)
    np.maximum(terms, carry, out=terms)
    last = float(terms[-1]) if len(terms) else carry
    np.subtract(shifted, terms, out=terms)
    np.minimum(terms, w_caps, out=terms)
    return last


def backward_pass(w_caps: np.ndarray, twice_a_s: np.ndarray, count: int, out: np.ndarray) -> np.ndarray:
    """``(count,)`` the squared speed from which samples 0 … count−1 can still brake for the samples after
    them among ``w_caps``, ``twice_a_s`` ``(n,)``: ``min_{k>=i}(w_caps[k] + 2a(s[k] − s[i]))``, into ``out``
    ``(n,)`` (the running minimum of non-negative floats on their integer view, backwards)."""
    terms = np.add(w_caps, twice_a_s, out=out)
    running = terms.view(np.int64)[::-1]
    np.minimum.accumulate(running, out=running)
    suffix = terms[:count]
    suffix -= twice_a_s[:count]
    return suffix


# ---------------------------------------------------------------------------------------------------------
# the clock: a plan's rows in, their times out, chunk by chunk


@dataclass(slots=True)
class Timed:
    """A run of ``count`` consecutive rows whose times are now written; ``limited`` ``(k,)`` the rows among
    them (from 0) where a joint's maximum speed holds the TCP below the set speed, ``speed`` ``(k,)`` the
    TCP's speed there (mm/s)."""

    count: int
    limited: np.ndarray
    speed: np.ndarray


_NONE_LIMITED = (np.empty(0, dtype=np.intp), np.empty(0))


class _Window:
    """Per-sample numbers of the path move's samples not timed yet, in growable columns (the first ``known``
    have their own cap and forward pass), and the work arrays of their timing, made once."""

    columns = ("twice_a_s", "d", "r", "caps", "w_caps", "forward")
    work = ("backward", "w")

    def __init__(self, capacity: int) -> None:
        self.size = 0  # samples held
        self.known = 0
        self.capacity = 0
        self._grow(capacity)

    def _grow(self, capacity: int) -> None:
        for name in self.columns:
            grown = np.empty(capacity + 1)
            if self.size:
                grown[: self.size] = getattr(self, name)[: self.size]
            setattr(self, name, grown)
        for name in self.work:
            setattr(self, name, np.empty(capacity + 1))
        self.limited = np.empty(capacity + 1, dtype=bool)
        self.at_cap = np.empty(capacity + 1, dtype=bool)
        self.capacity = capacity

    def make_room(self, more: int) -> None:
        if self.size + more > self.capacity:
            self._grow(max(self.size + more, 2 * self.capacity))

    def drop(self, count: int) -> None:
        """Forget the first ``count`` samples (timed now)."""
        keep = self.size - count
        if keep:
            for name in self.columns:
                array = getattr(self, name)
                array[:keep] = array[count : self.size]
        self.size, self.known = keep, self.known - count


class Clock:
    """The times of a plan's rows, fed in order, in chunks of any size: the same numbers whatever the chunks.

    ``laws`` and ``counts`` ``(moves,)`` give each move's law and number of rows (a move starts at the row
    before its first); ``start_pose`` and ``start_joints`` ``(5,)`` are the plan's first row (at t = 0,
    itself not fed); ``seconds_per_degree`` ``(5,)`` is 1 / each joint's maximum speed (deg/s).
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
    ) -> None:
        if len(laws) != len(counts):
            raise ValueError(f"one law a move: {len(laws)} laws for {len(counts)} moves")
        self.laws = list(laws)
        self.counts = [int(c) for c in counts]
        self.seconds_per_degree = np.asarray(seconds_per_degree, dtype=float)
        self.t = 0.0  # of the last row timed
        self.previous_pose = np.array(start_pose, dtype=float)  # the last row fed
        self.previous_joints = np.array(start_joints, dtype=float)
        self.move = 0  # the move of the next row
        self.row_in_move = 0  # its rows fed so far
        self._ready: list[Timed] = []
        self._destinations: deque[np.ndarray] = deque()  # where the times of the rows waiting go, in order
        self._window = _Window(_BLOCK)
        self._timing_scratch = np.empty((4, _BLOCK + 1))  # interval_times's, and its result
        self._begin_move()

    @property
    def waiting(self) -> int:
        """Rows fed and not timed yet."""
        return self._window.size

    @property
    def done(self) -> bool:
        """Every row of every move has been fed (and so timed)."""
        return self.move >= len(self.laws)

    def feed(
        self,
        pose: np.ndarray,
        joints: np.ndarray,
        t: np.ndarray,
    ) -> None:
        """The next rows: ``pose`` ``(n, 5)`` (x, y, z mm, pitch, roll degrees) and ``joints`` ``(n, 5)``
        degrees; ``t`` ``(n,)`` receives their times (s) as they become known, which may be during a later
        call."""
        pose_t, joints_t = pose.T, joints.T
        row, n = 0, len(pose)
        while row < n:
            if self.done:
                raise ValueError(f"{n - row} rows more than the moves have")
            law, count = self.laws[self.move], self.counts[self.move]
            step = min(n - row, count - self.row_in_move, _BLOCK)
            part = slice(row, row + step)
            last = self.row_in_move + step == count
            self._destinations.append(t[part])
            if isinstance(law, PathLaw):
                self._feed_path(law, pose_t[:, part], joints_t[:, part], last)
            else:
                r = interval_joint_times(
                    joints_t[:, part], self.previous_joints, self.seconds_per_degree, np.empty(step)
                )
                if isinstance(law, HoldLaw):
                    dt = np.full(step, law.seconds)
                else:  # the move's progress is its row over its rows
                    dt = np.diff(law.profile.time_at(np.arange(self.row_in_move, self.row_in_move + step + 1) / count))
                self._emit(np.maximum(dt, r, out=dt), *_NONE_LIMITED)
            self.previous_pose = pose[row + step - 1].copy()
            self.previous_joints = joints[row + step - 1].copy()
            self.row_in_move += step
            row += step
            if last:
                self.move += 1
                self._begin_move()

    def take(self) -> list[Timed]:
        """The runs of rows timed since the last call, in order."""
        ready, self._ready = self._ready, []
        return ready

    # -- the moves -----------------------------------------------------------------------------------------

    def _begin_move(self) -> None:
        while not self.done and self.counts[self.move] == 0:
            self.move += 1
        self.row_in_move = 0
        self._twice_a_s = 0.0  # 2a·s of the last row fed: s = 0 at the move's start
        self._w = 0.0  # squared speed of the last row timed: at rest
        law = self.laws[self.move] if not self.done else None
        self._carry = law.speed * law.speed if isinstance(law, PathLaw) else 0.0

    def _emit(self, dt: np.ndarray, limited: np.ndarray, speed: np.ndarray) -> None:
        """The next ``len(dt)`` rows waiting come ``dt`` seconds after the row before each: their times."""
        dt[0] += self.t  # a running sum that goes on from the row before: the same bits in any chunks
        done = 0
        while done < len(dt):
            destination = self._destinations[0]
            take = min(len(destination), len(dt) - done)
            if done:
                dt[done] += self.t
            np.cumsum(dt[done : done + take], out=destination[:take])
            self.t = float(destination[take - 1])
            if take == len(destination):
                self._destinations.popleft()
            else:
                self._destinations[0] = destination[take:]
            done += take
        self._ready.append(Timed(len(dt), limited, speed))

    def _time_released(
        self,
        acceleration: float,
        w: np.ndarray,
        caps: np.ndarray,
        d: np.ndarray,
        r: np.ndarray,
        limited: np.ndarray,
    ) -> None:
        """The times of released rows from their squared speeds ``w`` ``(n+1,)`` (the row before first) and
        their intervals' ``caps``, ``d``, ``r`` ``(n,)``; ``limited`` the rows a joint holds back."""
        n = len(d)
        if self._timing_scratch.shape[1] < n:
            self._timing_scratch = np.empty((4, n))
        v = np.sqrt(w)
        dt = interval_times(w, v, caps, d, r, acceleration, self._timing_scratch[3, :n], self._timing_scratch)
        self._emit(dt, limited, v[1:][limited])

    def _feed_path(
        self,
        law: PathLaw,
        xyz_t: np.ndarray,
        joints_t: np.ndarray,
        last: bool,
    ) -> None:
        window = self._window
        n = joints_t.shape[1]
        window.make_room(n)
        new = slice(window.size, window.size + n)
        d, r = window.d[new], window.r[new]
        # the backward pass's column is free until the release: the work's
        interval_lengths(xyz_t[:3], self.previous_pose[:3], d, window.backward)
        interval_joint_times(joints_t, self.previous_joints, self.seconds_per_degree, r, window.backward)
        interval_caps(d, r, law.speed, window.caps[new])
        # 2a·s, s the arc length: a running sum that goes on from the last row, then scaled, elementwise
        twice_a_s = window.twice_a_s[new]
        np.multiply(d, 2.0 * law.acceleration, out=twice_a_s)
        twice_a_s[0] += self._twice_a_s
        np.cumsum(twice_a_s, out=twice_a_s)
        self._twice_a_s = float(twice_a_s[-1])
        window.size += n
        # Every sample but the last knows both its intervals now; the move's last sample is at rest.
        known = slice(window.known, window.size - 1)
        sample_caps(window.caps[known.start : known.stop + 1], window.w_caps[known])
        if last:
            window.w_caps[window.size - 1] = 0.0
            known = slice(known.start, window.size)
        self._carry = forward_pass(
            window.w_caps[known],
            window.twice_a_s[known],
            law.speed * law.speed,
            self._carry,
            window.forward[known],
            window.backward,
        )
        window.known = known.stop
        self._release(law, last)

    def _release(self, law: PathLaw, last: bool) -> None:
        """Time the waiting samples whose look-ahead is known: all of them at the move's end."""
        window = self._window
        known = window.known
        if known == 0:
            return
        twice_a_s = window.twice_a_s[:known]
        if last:
            ready = known
        else:
            reach = twice_a_s[-1] - 2.0 * law.acceleration * law.lookahead
            ready = int(np.searchsorted(twice_a_s, reach, side="right"))
            if ready == 0:
                return
        w_caps = window.w_caps[:known]
        w = window.w[: ready + 1]
        w[0] = self._w
        np.minimum(backward_pass(w_caps, twice_a_s, ready, window.backward[:known]), window.forward[:ready], out=w[1:])
        limited = np.less(w_caps[:ready], law.speed * law.speed, out=window.limited[:ready])
        rows = _NONE_LIMITED[0]
        if limited.any():
            at_cap = np.multiply(w_caps[:ready], _AT_CAP, out=window.backward[:ready])
            limited &= np.greater_equal(w[1:], at_cap, out=window.at_cap[:ready])
            if last:
                limited[-1] = False  # at rest because the move ends there
            rows = np.flatnonzero(limited)
        self._w = float(w[-1])
        self._time_released(law.acceleration, w, window.caps[:ready], window.d[:ready], window.r[:ready], rows)
        window.drop(ready)


__all__ = [
    "GRIPPER_SECONDS",
    "format_duration",
    "Clock",
    "HoldLaw",
    "JointLaw",
    "MoveLaw",
    "PathLaw",
    "Timed",
    "Trapezoid",
    "backward_pass",
    "forward_pass",
    "interval_caps",
    "interval_joint_times",
    "interval_lengths",
    "interval_times",
    "joint_trapezoid",
    "sample_caps",
]

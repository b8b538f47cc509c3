"""The laws of REFERENCE §7's three kinds of move (path, joint, hold), each move's numbers, and how a duration reads.

The :class:`~.timing.Clock` turns a plan's rows and these laws into times. Units: seconds, mm, degrees.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .profiles import trapezoid_times

GRIPPER_SECONDS = 0.5  # OPEN and CLOSE (REFERENCE §7)


@dataclass(frozen=True, slots=True)
class PathLaw:
    """A path move: the TCP at most at ``speed`` (mm/s), ramping at ``acceleration`` (mm/s²) along its arc."""

    speed: float
    acceleration: float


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
        return trapezoid_times(s, self.length, self.peak, self.ramp, self.duration, self.acceleration)


# Degrees below any turn of a joint: beneath it a joint's speed and acceleration per degree overflow.
_LEAST_TURN = 1e-300
# The least turn a joint move is timed for (degrees): a move whose joints turn less, by the last bits of their
# values (a gripper turn of nothing through one place, its samples' joints a rounding apart), takes the time of
# this turn (0.26 ms), so that those roundings over its samples' intervals stay far within the joints' limits;
# timed for its own turn it took 0.2 µs, and 1.4e-14° in 4e-10 s asked 1500 times a joint's acceleration.
_TIMED_TURN = 1e-6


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
    # on Python floats: five values, once a joint move (a program can have a hundred thousand)
    spans = [abs(value) for value in np.asarray(delta, dtype=float).tolist()]
    moving = [j for j, span in enumerate(spans) if span > _LEAST_TURN]
    if not moving:
        return Trapezoid(0.0, 1.0, 1.0)
    spans = [max(span, _TIMED_TURN) for span in spans]
    speeds, accelerations = (
        np.asarray(max_speed, dtype=float).tolist(),
        np.asarray(max_acceleration, dtype=float).tolist(),
    )
    share = percent / 100.0
    speed = min(speeds[j] * share / spans[j] for j in moving)
    acceleration = min(accelerations[j] / spans[j] for j in moving)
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


def format_duration(seconds: float) -> str:
    """A duration as a person reads it: "0.5 s", "12.3 s", "2 min 05.1 s", "1 h 02 min 05 s", "3 d 04 h 05
    min"; beyond a thousand days, in seconds ("1.2e+12 s"), and "no finite time" for nan or inf."""
    if not -math.inf < seconds < math.inf:
        return "no finite time"
    if seconds < 60:
        return f"{seconds:.1f} s"
    if seconds >= _LONGEST_READ:
        return f"{seconds:.2g} s"
    tenths = round(seconds * 10)
    minutes, tenths_left = divmod(tenths, 600)
    if minutes < 60:
        return f"{minutes} min {tenths_left / 10:04.1f} s"
    hours, minutes = divmod(minutes, 60)
    if hours < 24:
        return f"{hours} h {minutes:02d} min {tenths_left // 10:02d} s"
    days, hours = divmod(hours, 24)
    return f"{days} d {hours:02d} h {minutes:02d} min"


_LONGEST_READ = 1000 * 86_400.0  # seconds: a longer duration is not read in days


__all__ = [
    "GRIPPER_SECONDS",
    "HoldLaw",
    "JointLaw",
    "MoveLaw",
    "PathLaw",
    "Trapezoid",
    "format_duration",
    "joint_trapezoid",
]

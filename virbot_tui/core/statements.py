"""The motion statements a program is made of: what the parser produces and the planner consumes."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from .diagnostics import Span


class Approach(Enum):
    """How the gripper is oriented along a move (REFERENCE §3)."""

    FRONT = "FRONT"  # pitch 0°, points' roll interpolated
    UP = "UP"  # pitch -90° (from above, pointing down), points' roll interpolated
    BACK = "BACK"  # pitch 180°, points' roll interpolated
    FIXED = "FIXED"  # the arm's pitch and roll when the statement starts
    FREE = "FREE"  # the points' own pitch and roll, interpolated like the path

    @property
    def fixed_pitch(self) -> float | None:
        """The pitch in degrees this approach imposes, or None when it takes it from elsewhere."""
        return _FIXED_PITCH.get(self)


_FIXED_PITCH = {Approach.FRONT: 0.0, Approach.UP: -90.0, Approach.BACK: 180.0}
APPROACH_NAMES: tuple[str, ...] = tuple(approach.value for approach in Approach)


@dataclass(frozen=True, slots=True)
class PointRef:
    """A point name as written in the program, with where it was written."""

    name: str
    span: Span


@dataclass(frozen=True, slots=True)
class GoSmooth:
    """``GS <approach> P1 P2 P3 P4 …;``: Catmull-Rom through >= 4 control points."""

    approach: Approach
    points: tuple[PointRef, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class GoPosition:
    """``GP [<approach>] P;``: a straight Cartesian line to the point."""

    approach: Approach | None
    point: PointRef
    span: Span


@dataclass(frozen=True, slots=True)
class GoCircular:
    """``GC [<approach>] END VIA;``: the circular arc from where the arm is through VIA to END."""

    approach: Approach | None
    end: PointRef
    via: PointRef
    span: Span


@dataclass(frozen=True, slots=True)
class Home:
    """``HOME;``: a straight joint-space move to HOME."""

    span: Span


@dataclass(frozen=True, slots=True)
class Gripper:
    """``OPEN;`` / ``CLOSE;``."""

    open: bool
    span: Span


@dataclass(frozen=True, slots=True)
class SetSpeed:
    """``SPEED <mm/s>;``: the TCP speed of the motions after it, until the next SPEED."""

    speed: float
    span: Span


@dataclass(frozen=True, slots=True)
class Wait:
    """``WAIT <seconds>;``: the arm keeps still."""

    seconds: float
    span: Span


Statement = GoSmooth | GoPosition | GoCircular | Home | Gripper | SetSpeed | Wait


def statement_text(statement: Statement) -> str:
    """The statement as a program would write it, without its comment: ``GS FRONT P1 P2 P3 P4;``."""
    match statement:
        case GoSmooth(approach=approach, points=points):
            words = ["GS", approach.value, *(point.name for point in points)]
        case GoPosition(approach=approach, point=point):
            words = ["GP", *([approach.value] if approach else []), point.name]
        case GoCircular(approach=approach, end=end, via=via):
            words = ["GC", *([approach.value] if approach else []), end.name, via.name]
        case Home():
            words = ["HOME"]
        case Gripper(open=is_open):
            words = ["OPEN" if is_open else "CLOSE"]
        case SetSpeed(speed=speed):
            words = ["SPEED", f"{speed:g}"]
        case Wait(seconds=seconds):
            words = ["WAIT", f"{seconds:g}"]
    return " ".join(words) + ";"

"""What the planner takes and gives: its parameters, the sampled trajectory and the plan around it."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields

import numpy as np

from ..diagnostics import Diagnostic
from ..errors import VirbotError
from ..parameters import PARAMETERS, check_parameter
from ..robot import STATUS_NAMES
from ..statements import PointRef, Statement

CSV_COLUMNS = (
    "sample",
    "line",
    "statement",
    "segment",
    "u",
    "x",
    "y",
    "z",
    "pitch",
    "roll",
    "j1",
    "j2",
    "j3",
    "j4",
    "j5",
    "gripper",
    "t",
)
GRIPPER_OPEN, GRIPPER_CLOSED = 1, 0
# A sample's status: the IK's, or, for a posture the IK reaches, a collision with the world (REFERENCE §9).
COLLISION = len(STATUS_NAMES)
SAMPLE_STATUS_NAMES = (*STATUS_NAMES, "collision")


class PathTooLong(VirbotError, ValueError):
    """A two-pass plan would not fit in memory."""


@dataclass(frozen=True, slots=True)
class PlanParameters:
    """How a program is planned: the planner's own parameters of the one table, checked as it checks them."""

    elbow: str = PARAMETERS["elbow"].default
    granularity: int = PARAMETERS["granularity"].default
    tension: float = PARAMETERS["tension"].default
    parameterization: str = PARAMETERS["parameterization"].default
    max_joint_step: float = PARAMETERS["max_joint_step"].default
    strategy: str = PARAMETERS["strategy"].default
    speed: float = PARAMETERS["speed"].default
    acceleration: float = PARAMETERS["acceleration"].default
    joint_speed: float = PARAMETERS["joint_speed"].default

    def __post_init__(self) -> None:
        for name in (f.name for f in fields(self)):
            object.__setattr__(self, name, check_parameter(name, getattr(self, name)))


@dataclass(slots=True)
class Samples:
    """Columns of a sampled trajectory, one row per sample.

    pose ``(N, 5)`` x, y, z mm, pitch, roll degrees; joints ``(N, 5)`` degrees; line, statement, segment
    ``(N,)`` int32 (line 0 and statement -1 for the starting HOME sample, segment -1 for implicit moves);
    u ``(N,)`` float64 in [0, 1]; gripper ``(N,)`` int8 (1 open, 0 closed); status ``(N,)`` uint8 index into
    SAMPLE_STATUS_NAMES (the IK's statuses, then COLLISION); t ``(N,)`` float64 seconds from the program's
    start (REFERENCE §7: 0 at the first sample, non-decreasing).
    """

    pose: np.ndarray
    joints: np.ndarray
    line: np.ndarray
    statement: np.ndarray
    segment: np.ndarray
    u: np.ndarray
    gripper: np.ndarray
    status: np.ndarray
    t: np.ndarray

    def __len__(self) -> int:
        return len(self.u)

    @classmethod
    def empty(cls, n: int) -> Samples:
        return cls(
            pose=np.empty((5, n)).T,
            joints=np.empty((5, n)).T,
            line=np.empty(n, dtype=np.int32),
            statement=np.empty(n, dtype=np.int32),
            segment=np.empty(n, dtype=np.int32),
            u=np.empty(n),
            gripper=np.empty(n, dtype=np.int8),
            status=np.empty(n, dtype=np.uint8),
            t=np.empty(n),
        )

    @classmethod
    def concatenate(cls, parts: Sequence[Samples]) -> Samples:
        if not parts:
            return cls.empty(0)
        return cls(*(np.concatenate([getattr(p, name) for p in parts]) for name in cls.__slots__))

    def assign(self, other: Samples) -> None:
        """Every column of ``other`` (as many rows) into this one's."""
        for name in Samples.__slots__:
            getattr(self, name)[:] = getattr(other, name)

    def view(self, a: int, b: int) -> Samples:
        """Rows a … b-1, sharing this one's memory: writing to the view writes here."""
        return Samples(*(getattr(self, name)[a:b] for name in Samples.__slots__))

    def status_names(self) -> np.ndarray:
        return np.asarray(SAMPLE_STATUS_NAMES)[self.status]

    def path_length(self) -> float:
        """Length of the TCP path in mm."""
        if len(self) < 2:
            return 0.0
        return float(np.linalg.norm(np.diff(self.pose[:, :3], axis=0), axis=1).sum())

    def table(self, offset: int = 0) -> np.ndarray:
        """``(N, 17)`` float64 in the order of CSV_COLUMNS; ``offset`` numbers the first sample."""
        out = np.empty((len(self), len(CSV_COLUMNS)))
        out[:, 0] = np.arange(offset, offset + len(self))
        out[:, 1] = self.line
        out[:, 2] = self.statement
        out[:, 3] = self.segment
        out[:, 4] = self.u
        out[:, 5:10] = self.pose
        out[:, 10:15] = self.joints
        out[:, 15] = self.gripper
        out[:, 16] = self.t
        return out

    @property
    def duration(self) -> float:
        """Seconds from the first sample to the last."""
        return float(self.t[-1] - self.t[0]) if len(self) else 0.0

    def move_ends(self) -> np.ndarray:
        """``(N,)`` bool: the samples where a move ends and the arm rests (REFERENCE §7), the first one included.

        A move ends where the next sample belongs to another statement, or to its other move (the implicit or
        joint move before a GS or GP, segment -1, and the path itself); the last sample ends the last move.
        """
        n = len(self)
        ends = np.ones(n, dtype=bool)
        if n > 2:
            implicit = self.segment < 0
            ends[1:-1] = (self.statement[1:-1] != self.statement[2:]) | (implicit[1:-1] != implicit[2:])
        return ends

    def joint_velocities(self) -> np.ndarray:
        """``(N, 5)`` deg/s: each joint's speed at each sample, 0 where the arm is at rest.

        The arm rests at the end of every move (REFERENCE §7: a motion starts and ends at rest; OPEN, CLOSE and
        WAIT are one sample each). Elsewhere the velocity is the central difference over the samples on
        either side, ``(q[i+1] − q[i−1]) / (t[i+1] − t[i−1])``: the time-weighted mean of the two intervals'
        speeds, so never above either.
        """
        n = len(self)
        velocities = np.zeros((n, 5))
        if n < 3:
            return velocities
        ends = self.move_ends()
        span = self.t[2:] - self.t[:-2]
        inside = np.flatnonzero(~ends[1:-1] & (span > 0)) + 1
        velocities[inside] = (self.joints[inside + 1] - self.joints[inside - 1]) / span[inside - 1, None]
        return velocities


@dataclass(frozen=True, slots=True)
class ControlPointCheck:
    """One control point of a statement, solved with that statement's approach and the elbow."""

    statement: int
    ref: PointRef
    pose: np.ndarray  # (5,) the pose the gripper must reach there
    status: str
    reason: str

    @property
    def ok(self) -> bool:
        return self.status == "ok"


@dataclass(slots=True)
class Plan:
    samples: Samples
    diagnostics: list[Diagnostic]
    control_points: list[ControlPointCheck]
    statements: list[Statement]

    @property
    def ok(self) -> bool:
        return not any(d.is_error for d in self.diagnostics)

    @property
    def duration(self) -> float:
        """Seconds the program takes (REFERENCE §7)."""
        return self.samples.duration

"""Taught points: postures a user recorded, kept in the form they were given (joints or Cartesian)."""

from __future__ import annotations

import re
from dataclasses import dataclass

POINT_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")


@dataclass(frozen=True, slots=True)
class TaughtPoint:
    """A named posture: either ``joints`` (5 degrees) or a Cartesian ``xyz`` (mm) with pitch and roll (degrees)."""

    name: str
    joints: tuple[float, float, float, float, float] | None = None
    xyz: tuple[float, float, float] | None = None
    pitch: float = 0.0
    roll: float = 0.0

    def __post_init__(self) -> None:
        if not POINT_NAME.match(self.name):
            raise ValueError(f"point name {self.name!r} must be a letter, then letters, digits or '_'")
        if (self.joints is None) == (self.xyz is None):
            raise ValueError(f"point {self.name} needs exactly one of joints or xyz")
        if self.joints is not None and len(self.joints) != 5:
            raise ValueError(f"point {self.name}: joints must have 5 values, got {len(self.joints)}")
        if self.xyz is not None and len(self.xyz) != 3:
            raise ValueError(f"point {self.name}: xyz must have 3 values, got {len(self.xyz)}")

    @property
    def is_cartesian(self) -> bool:
        return self.xyz is not None

"""Taught points: postures a user recorded, kept in the form they were given (joints or Cartesian)."""

from __future__ import annotations

import re
from dataclasses import dataclass

from .diagnostics import LONGEST_NAME, shown_name

POINT_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")


def point_name_form_problem(name: str) -> str | None:
    """Why ``name`` cannot be a point's name by its form (a letter, then letters, digits or '_'; at most
    LONGEST_NAME characters), or None."""
    if not POINT_NAME.match(name):
        quoted = shown_name(name, quote='"')
        return f"point name {quoted} must be a letter, then letters, digits or '_'"
    if len(name) > LONGEST_NAME:
        return f"point name {shown_name(name)} is too long: a name has at most {LONGEST_NAME} characters"
    return None


@dataclass(frozen=True, slots=True)
class TaughtPoint:
    """A named posture: either ``joints`` (5 degrees) or a Cartesian ``xyz`` (mm) with pitch and roll (degrees)."""

    name: str
    joints: tuple[float, float, float, float, float] | None = None
    xyz: tuple[float, float, float] | None = None
    pitch: float = 0.0
    roll: float = 0.0

    def __post_init__(self) -> None:
        problem = point_name_form_problem(self.name) if isinstance(self.name, str) else "a point name is text"
        if problem:
            raise ValueError(problem)
        if (self.joints is None) == (self.xyz is None):
            raise ValueError(f"point {self.name} needs exactly one of joints or xyz")
        if self.joints is not None and len(self.joints) != 5:
            raise ValueError(f"point {self.name}: joints must have 5 values, got {len(self.joints)}")
        if self.xyz is not None and len(self.xyz) != 3:
            raise ValueError(f"point {self.name}: xyz must have 3 values, got {len(self.xyz)}")

    @property
    def is_cartesian(self) -> bool:
        return self.xyz is not None

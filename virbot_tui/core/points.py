"""Taught points: postures a user recorded, kept in the form they were given (joints or Cartesian)."""

from __future__ import annotations

import math
import numbers
import re
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from .diagnostics import LONGEST_NAME, show_value, shown_name

# Largest coordinate (mm) or angle (degrees) a point may have: a typo beyond it, and the arithmetic's edge.
LARGEST_VALUE = 1e6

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
    """A named posture: either ``joints`` (5 degrees) or a Cartesian ``xyz`` (mm) with pitch and roll (degrees).

    Any real numbers may be given (ints, floats, numpy scalars); they are stored as floats. ValueError, naming
    the field and the value, for anything else: not a number (a string, a complex, a bool), not finite, or
    beyond ±LARGEST_VALUE, as in a workspace file.
    """

    name: str
    joints: tuple[float, float, float, float, float] | None = None
    xyz: tuple[float, float, float] | None = None
    pitch: float = 0.0
    roll: float = 0.0

    def __post_init__(self) -> None:
        problem = point_name_form_problem(self.name) if isinstance(self.name, str) else None
        if not isinstance(self.name, str):
            problem = f"a point name is text, got {show_value(self.name)}"
        if problem:
            raise ValueError(problem)
        if (self.joints is None) == (self.xyz is None):
            raise ValueError(f"point {self.name} needs exactly one of joints or xyz")
        if self.joints is not None:
            object.__setattr__(self, "joints", self._numbers("joints", self.joints, 5, "degrees"))
        if self.xyz is not None:
            object.__setattr__(self, "xyz", self._numbers("xyz", self.xyz, 3, "mm"))
        for field in ("pitch", "roll"):
            object.__setattr__(self, field, self._number(field, getattr(self, field), "degrees"))

    def _numbers(self, field: str, values: object, count: int, unit: str) -> tuple[float, ...]:
        if isinstance(values, (str, bytes)) or not isinstance(values, Iterable):
            raise ValueError(f"point {self.name}: {field} must be {count} numbers ({unit}), got {show_value(values)}")
        listed = list(values)
        if len(listed) != count:
            raise ValueError(f"point {self.name}: {field} must have {count} values, got {len(listed)}")
        return tuple(self._number(f"{field}[{index}]", value, unit) for index, value in enumerate(listed))

    def _number(self, field: str, value: object, unit: str) -> float:
        if isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_)):
            # an integer is finite however long (math.isfinite overflows on 10**400) and compares exactly
            finite = isinstance(value, numbers.Integral) or math.isfinite(value)
            if finite and abs(value) <= LARGEST_VALUE:
                return float(value)
        raise ValueError(
            f"point {self.name}: {field} must be a finite number of {unit} within ±{LARGEST_VALUE:,.0f}, "
            f"got {show_value(value)}"
        )

    @property
    def is_cartesian(self) -> bool:
        return self.xyz is not None

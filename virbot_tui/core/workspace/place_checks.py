"""The value checks of a workspace file's places: the taught points of ``[points]`` and the boxes of
``[[obstacles]]`` (REFERENCE §3 and §9), their names and their numbers (mm and degrees), each problem a
diagnostic positioned through the :class:`SourceMap`; and the rules of those names, which an edit of a point or
a box is checked against too (``document``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from ..collision import Obstacle, corners_apart
from ..diagnostics import did_you_mean, listed_names, show_value
from ..lexer import KEYWORDS
from ..points import LARGEST_VALUE, TaughtPoint, point_name_form_problem
from ..robot import JOINT_NAMES
from ..statements import APPROACH_NAMES
from .source_map import SourceMap

OBSTACLE_KEYS = ("name", "min", "max")
LONGEST_OBSTACLE_NAME = 60
# The words of the language, any case, which a program could never use as a point's name: what each one is.
_RESERVED_POINT_NAMES = {**{word: "command" for word in KEYWORDS}, **{word: "approach" for word in APPROACH_NAMES}}


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def is_finite_number(value: object) -> bool:
    """A number that is not nan or inf; integers always are (math.isfinite overflows on 10**400)."""
    return _is_number(value) and (isinstance(value, int) or math.isfinite(value))


class PlaceChecks:
    """The checks of the ``[points]`` and ``[[obstacles]]`` tables, a part of :class:`~.checks.Checker`: they
    report through its ``report`` and ``unknown_key``, at the keys of its ``source``."""

    source: SourceMap

    def points(self, table: Mapping[str, object]) -> dict[str, TaughtPoint]:
        points: dict[str, TaughtPoint] = {}
        for name, raw in table.items():
            point = self.point(name, raw)
            if point is not None:
                points[name] = point
        return points

    def point(self, name: str, raw: object) -> TaughtPoint | None:
        span = self.source.key("points", name)
        name_problem = point_name_problem(name)
        if name_problem:
            self.report(span, "invalid-file", name_problem, "rename the point")
            return None
        forms = "{ joints = [base, shoulder, elbow, pitch, roll] } or { xyz = [x, y, z], pitch = …, roll = … }"
        if not isinstance(raw, dict):
            self.report(span, "invalid-file", f"point {name} must be a table, got {show_value(raw)}", f"write {forms}")
            return None
        known = ("joints", "xyz", "pitch", "roll")
        unknown = [key for key in raw if key not in known]
        if ("joints" in raw) == ("xyz" in raw):
            problem = "has both joints and xyz" if "joints" in raw else "has neither joints nor xyz"
            if unknown:
                suggestions = [did_you_mean(key, known) for key in unknown]
                problem += f" (it has {listed_names(unknown)}"
                problem += "".join(f"; did you mean {s}?" for s in suggestions if s) + ")"
            self.report(span, "invalid-file", f"point {name} {problem}", f"write {forms}")
            return None
        if "joints" in raw:
            joints = self.numbers(name, "joints", raw["joints"], len(JOINT_NAMES), ", ".join(JOINT_NAMES), "degrees")
            if joints is None:
                return None
            for key in ("pitch", "roll"):
                if key in raw:
                    self.report(
                        self.source.key("points", name, key),
                        "invalid-file",
                        f"point {name} is taught as joints, so its {key} {show_value(raw[key])} is ignored",
                        f"remove {key}, or teach the point as xyz",
                        severity="warning",
                    )
            point = TaughtPoint(name, joints=joints)  # type: ignore[arg-type]
        else:
            xyz = self.numbers(name, "xyz", raw["xyz"], 3, "x, y, z", "mm")
            angles = [self.angle(name, key, raw.get(key, 0.0)) for key in ("pitch", "roll")]
            if xyz is None or None in angles:
                return None
            point = TaughtPoint(name, xyz=xyz, pitch=angles[0], roll=angles[1])  # type: ignore[arg-type]
        left_out = {} if point.joints else {key: f"{name}'s {key} is 0°" for key in ("pitch", "roll") if key not in raw}
        for key in unknown:
            self.unknown_key(("points", name, key), raw[key], known, "invalid-file", left_out)
        return point

    def numbers(
        self,
        name: str,
        key: str,
        value: object,
        count: int,
        meaning: str,
        unit: str,
        place: tuple[str, ...] | None = None,
        subject: str | None = None,
    ) -> tuple[float, ...] | None:
        """``count`` finite numbers within LARGEST_VALUE, or None with the problem reported at ``place`` (the
        key of point ``name`` by default), named by ``subject`` ("point P1" by default)."""
        span = self.source.key(*(place or ("points", name)), key)
        subject = subject or f"point {name}"
        if isinstance(value, list) and len(value) == count and all(is_finite_number(item) for item in value):
            too_large = [item for item in value if abs(item) > LARGEST_VALUE]
            if not too_large:
                return tuple(float(item) for item in value)
            self.report(
                span,
                "invalid-file",
                f"{subject}: {key} value {show_value(too_large[0])} is too large (at most ±{LARGEST_VALUE:g} {unit})",
                f"check the {key} of {subject}: the ER-4PC reaches about 600 mm from its base",
            )
            return None
        wrong_length = isinstance(value, list) and len(value) != count
        got = f"{len(value)} ({show_value(value)})" if wrong_length else show_value(value)
        self.report(
            span,
            "invalid-file",
            f"{subject}: {key} must be {count} finite numbers ({meaning}), got {got}",
            f"write {key} = [{', '.join(['0.0'] * count)}] ({meaning}, in {unit})",
        )
        return None

    def angle(self, name: str, key: str, value: object) -> float | None:
        if is_finite_number(value) and abs(value) <= LARGEST_VALUE:
            return float(value)
        self.report(
            self.source.key("points", name, key),
            "invalid-file",
            f"point {name}: {key} must be a finite number of degrees"
            + (f" of at most ±{LARGEST_VALUE:g}" if is_finite_number(value) else "")
            + f", got {show_value(value)}",
            f"write for example {key} = 0.0",
        )
        return None

    def obstacles(self, data: Mapping[str, object]) -> tuple[Obstacle, ...]:
        """The ``[[obstacles]]`` boxes (REFERENCE §9); a bad box is reported and left out."""
        value = data.get("obstacles", [])
        if not isinstance(value, list):
            self.report(
                self.source.key("obstacles"),
                "invalid-file",
                f"obstacles must be a list of boxes, got {show_value(value)}",
                "write each box as an [[obstacles]] table with name, min and max",
            )
            return ()
        boxes: dict[str, Obstacle] = {}
        for index, raw in enumerate(value):
            box = self.obstacle(index, raw, boxes)
            if box is not None:
                boxes[box.name] = box
        return tuple(boxes.values())

    def obstacle(self, index: int, raw: object, earlier: Mapping[str, Obstacle]) -> Obstacle | None:
        place = ("obstacles", str(index))
        example = 'name = "fixture", min = [250.0, -50.0, 0.0], max = [350.0, 50.0, 80.0] (mm)'
        if not isinstance(raw, dict):
            self.report(
                self.source.key(*place),
                "invalid-file",
                f"obstacle {index + 1} must be a table with a name, min and max, got {show_value(raw)}",
                f"write an [[obstacles]] table: {example}",
            )
            return None
        name = raw.get("name")
        problem = obstacle_name_problem(name)
        if problem is None and name in earlier:
            problem = f"is named '{name}', like an obstacle before it"
        if problem:
            self.report(
                self.source.key(*place, "name") if "name" in raw else self.source.key(*place),
                "invalid-file",
                f"obstacle {index + 1} {problem}",
                "give every obstacle its own name, used in the collision messages",
            )
            return None
        corners = [self.corner(index, name, key, raw.get(key)) for key in ("min", "max")]
        for key in raw:
            if key not in OBSTACLE_KEYS:
                self.unknown_key((*place, key), raw[key], OBSTACLE_KEYS, "invalid-file", within=f"obstacle '{name}'")
        if corners[0] is None or corners[1] is None:
            return None
        low, high = corners
        apart = corners_apart(low, high)
        if apart:
            self.report(
                self.source.key(*place, "max"),
                "invalid-file",
                f"obstacle '{name}': {apart}",
                "min is the box's lowest corner and max its highest: each of min's values is below max's",
            )
            return None
        return Obstacle(name, low, high)

    def corner(self, index: int, name: str, key: str, value: object) -> tuple[float, float, float] | None:
        if value is None:
            self.report(
                self.source.key("obstacles", str(index)),
                "invalid-file",
                f"obstacle '{name}' has no {key}",
                f"add {key} = [x, y, z]: the box's {'lowest' if key == 'min' else 'highest'} corner, in mm",
            )
            return None
        place, subject = ("obstacles", str(index)), f"obstacle '{name}'"
        return self.numbers(name, key, value, 3, "x, y, z", "mm", place, subject)  # type: ignore[return-value]


def obstacle_name_problem(name: object) -> str | None:
    """What is wrong with an obstacle's name, as the end of "obstacle 2 …", or None."""
    if name is None:
        return "has no name"
    if not isinstance(name, str):
        return f"has a name that is not text: {show_value(name)}"
    if not name.strip() or not name.isprintable() or len(name) > LONGEST_OBSTACLE_NAME:
        return (
            f"has the name {show_value(name)}: a name is 1 to {LONGEST_OBSTACLE_NAME} printable characters, "
            "not only spaces"
        )
    return None


def point_name_problem(name: str) -> str | None:
    problem = point_name_form_problem(name)
    if problem:
        return problem
    word = _RESERVED_POINT_NAMES.get(name.upper())
    if word:
        return f"point name '{name}' is the {word} {name.upper()}, so a program could never name it"
    return None

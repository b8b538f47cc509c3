"""The editable workspace: the values read from the file and its live :mod:`tomlkit` document, edited in
place so the user's comments, order and formatting survive a save."""

from __future__ import annotations

import math
import re
import tomllib
from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path

import tomlkit
import tomlkit.items

from ..collision import Obstacle
from ..language import rename_point_in_program
from ..parameters import ParameterValue, validate_parameter
from ..points import TaughtPoint
from ..robot import ER4PC, RobotModel
from ..statements import Approach
from .checks import Parameters, listed_names, point_name_problem
from .source_map import ProgramPositions, SourceMap


@dataclass
class Workspace:
    """A loaded workspace. Change it only through its methods, which keep ``document`` in sync."""

    path: Path | None
    document: tomlkit.TOMLDocument
    points: dict[str, TaughtPoint]
    control_points: list[str]
    program: str
    parameters: Parameters
    program_line: int
    program_column: int
    obstacles: tuple[Obstacle, ...] = ()  # the [[obstacles]] boxes (SPEC §9), read-only
    approach: Approach | None = None  # the Control Points list's approach; None: the file does not say
    # The [limits] table's overrides of the arm's table (RobotModel.with_limits keywords).
    limits: dict[str, tuple[float, ...]] = field(default_factory=dict)

    def robot(self) -> RobotModel:
        """The arm this workspace programs: the ER-4PC, with the speed limits of its [limits] table."""
        return ER4PC().with_limits(**self.limits)

    def dumps(self) -> str:
        return self.document.as_string()

    def program_positions(self) -> ProgramPositions:
        """Where the program's characters are in the file: see ProgramPositions."""
        return SourceMap(self.dumps()).program_positions(self.program)

    def set_program(self, text: str) -> None:
        if text == self.program:
            return
        old = self.document.get("program")
        literal = isinstance(old, tomlkit.items.String) and old.type == tomlkit.items.StringType.MLL
        # The new string always opens with its quotes and a line break, like most programs already do.
        opened_on_own_line = isinstance(old, tomlkit.items.String) and old.as_string()[3:4] in ("\n", "\r")
        self.document["program"] = _program_item(text, prefer_literal=literal)
        self.program = text
        if not opened_on_own_line:
            self._refresh_program_position()

    def set_control_points(self, names: Iterable[str]) -> None:
        names = list(names)
        unknown = [name for name in names if name not in self.points]
        if unknown:
            raise ValueError(f"unknown point {unknown[0]!r} in control points; defined: {listed_names(self.points)}")
        old = self.document.get("control_points")
        if isinstance(old, tomlkit.items.Array) and len(old) == len(names) == len(self.control_points):
            # A reorder or a rename: only the entries that changed, in place (a list of a thousand is
            # rebuilt in milliseconds), keeping how the list is laid out and its comments; no line moves.
            for index, (was, name) in enumerate(zip(self.control_points, names, strict=True)):
                if was != name:
                    old[index] = name
            self.control_points = names
            return
        old_lines = _line_count(old)
        self.document["control_points"] = names
        self.control_points = names
        if old_lines != _line_count(self.document["control_points"]):
            self._refresh_program_position("control_points")

    def set_point(self, point: TaughtPoint) -> None:
        """Add or replace a point, written in its own form (joints or xyz); new points go last."""
        problem = point_name_problem(point.name)
        if problem:
            raise ValueError(problem)
        values = (point.joints or ()) + (point.xyz or ()) + (point.pitch, point.roll)
        if not all(math.isfinite(value) for value in values):
            raise ValueError(f"point {point.name} has a value that is not a finite number: {values}")
        table = self._points_table()
        old = table.get(point.name)
        table[point.name] = _point_item(point, as_table=isinstance(old, tomlkit.items.Table))
        self.points[point.name] = point
        self._refresh_program_position("points")

    def rename_point(self, old: str, new: str) -> None:
        """Rename a point in [points], control_points and the program's statements (not its comments)."""
        if old not in self.points:
            raise ValueError(f"no point named {old!r}")
        if new == old:
            return
        problem = point_name_problem(new)
        if problem:
            raise ValueError(problem)
        if new in self._points_table():
            raise ValueError(f"a point named {new!r} already exists")
        self.document = _renamed_key(self.dumps(), ("points", old), new)
        self.points = {new if name == old else name: point for name, point in self.points.items()}
        self.points[new] = replace(self.points[new], name=new)
        if old in self.control_points:
            self.set_control_points(new if name == old else name for name in self.control_points)
        self.set_program(rename_point_in_program(self.program, old, new))
        self._refresh_program_position()

    def delete_point(self, name: str) -> None:
        """Remove a point and its entries in control_points; the program is left for the checker to flag."""
        if name not in self.points:
            raise ValueError(f"no point named {name!r}")
        del self._points_table()[name]
        del self.points[name]
        if name in self.control_points:
            self.set_control_points(entry for entry in self.control_points if entry != name)
        self._refresh_program_position("points")

    def set_parameter(self, name: str, value: object) -> ParameterValue:
        """Validate (ValueError with the reason) and store a parameter; returns the stored value."""
        checked = validate_parameter(name, value)
        if "parameters" not in self.document:
            self.document["parameters"] = tomlkit.table()
        self.document["parameters"][name] = checked
        self.parameters = replace(self.parameters, **{name: checked})
        self._refresh_program_position("parameters")
        return checked

    def set_approach(self, approach: Approach | None) -> None:
        """Store the Control Points list's approach (None: take the key out of the file)."""
        if approach is not None and not isinstance(approach, Approach):
            raise ValueError(f"the approach must be one of {', '.join(a.value for a in Approach)}, got {approach!r}")
        if approach is None:
            self.document.pop("approach", None)
        else:
            self.document["approach"] = approach.value
        self.approach = approach
        self._refresh_program_position("approach")

    def _points_table(self) -> tomlkit.items.Table:
        if "points" not in self.document:
            self.document["points"] = tomlkit.table()
        return self.document["points"]

    def _refresh_program_position(self, edited: str | None = None) -> None:
        """Find where the program starts again, unless the ``edited`` top-level key lies after it.

        Dumping a large document costs tens of milliseconds, and most edits (points, parameters) are below
        the program, where they cannot move it.
        """
        keys = list(self.document.keys())
        if edited in keys and "program" in keys and keys.index(edited) > keys.index("program"):
            return
        self.program_line, self.program_column = SourceMap(self.dumps()).program_start()


def _line_count(item: object) -> int | None:
    return item.as_string().count("\n") if isinstance(item, tomlkit.items.Item) else None


def _renamed_key(text: str, path: tuple[str, ...], new: str) -> tomlkit.TOMLDocument:
    """The document of ``text`` with the key at ``path`` renamed in place, everything else byte for byte.

    Edited as text because tomlkit has no public rename that keeps a key's place (or a sub-table's header).
    """
    source = SourceMap(text)
    place = source.places.get(path)
    if place is None:
        raise ValueError(f"cannot find {'.'.join(path)} in the file to rename it")
    line0, col0, end0 = place
    start, end = source.offset(line0, col0), source.offset(line0, end0)
    renamed = text[:start] + new + text[end:]
    before, after = tomllib.loads(text), tomllib.loads(renamed)
    *table_path, old = path
    for key in table_path:
        before, after = before[key], after[key]
    expected = {new if key == old else key: value for key, value in before.items()}
    if after != expected or list(after) != list(expected):
        raise ValueError(f"cannot rename {'.'.join(path)} in place in this file")
    return tomlkit.parse(renamed)


def _program_item(text: str, *, prefer_literal: bool) -> tomlkit.items.String:
    """A multi-line string item holding ``text``, starting on the line after its opening quotes."""
    literal_ok = "'''" not in text and not text.endswith("'") and not _NEEDS_ESCAPE.search(text)
    if prefer_literal and literal_ok:
        source = f"'''\n{text}'''"
    else:
        escaped = _NEEDS_ESCAPE.sub(_escape_character, text.replace("\\", "\\\\"))
        escaped = _QUOTE_RUN.sub(lambda run: '\\"' * len(run.group()), escaped)
        backslashes = len(escaped[:-1]) - len(escaped[:-1].rstrip("\\"))
        if escaped.endswith('"') and backslashes % 2 == 0:  # a raw quote would close the string early
            escaped = escaped[:-1] + '\\"'
        source = f'"""\n{escaped}"""'
    try:
        stored = tomllib.loads(f"program = {source}")["program"]
        source.encode("utf-8")
    except (tomllib.TOMLDecodeError, UnicodeEncodeError):
        stored = None
    if stored != text:
        raise ValueError("the program holds characters a TOML file cannot store")
    return tomlkit.parse(f"program = {source}")["program"]


_NEEDS_ESCAPE = re.compile(r"[\x00-\x08\x0b-\x1f\x7f]")
_QUOTE_RUN = re.compile(r'"{3,}')


def _escape_character(match: re.Match[str]) -> str:
    return f"\\u{ord(match.group()):04x}"


def _point_item(point: TaughtPoint, *, as_table: bool) -> tomlkit.items.Item:
    def numbers(values: Iterable[float]) -> str:
        return "[" + ", ".join(repr(float(value)) for value in values) + "]"

    if point.joints is not None:
        entries = [("joints", numbers(point.joints))]
    else:
        assert point.xyz is not None
        entries = [
            ("xyz", numbers(point.xyz)),
            ("pitch", repr(float(point.pitch))),
            ("roll", repr(float(point.roll))),
        ]
    if as_table:
        table = tomlkit.table()
        for key, value in entries:
            table[key] = tomlkit.parse(f"value = {value}\n")["value"]
        return table
    inline = "{ " + ", ".join(f"{key} = {value}" for key, value in entries) + " }"
    return tomlkit.parse(f"point = {inline}\n")["point"]

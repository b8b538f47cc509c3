"""The editable workspace: the values read from the file and its live :mod:`tomlkit` document, edited in
place so the user's comments, order and formatting survive a save."""

from __future__ import annotations

import re
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

import tomlkit
import tomlkit.exceptions
import tomlkit.items

from ..collision import Obstacle
from ..diagnostics import listed_names, show_value, shown_name
from ..errors import EditRefused
from ..memory import is_out_of_memory
from ..parameters import ParameterValue, validate_parameter
from ..points import TaughtPoint
from ..program_text import rename_point_in_program
from ..robot import ER4PC, RobotModel
from ..statements import APPROACH_NAMES, Approach
from .checks import Parameters
from .origin import DiskState, TextForm
from .place_checks import obstacle_name_problem, point_name_problem
from .source_map import ProgramPositions, SourceMap


class NotEditable(EditRefused):
    """A file tomlkit cannot parse, or cannot write back byte for byte: it can be read, not edited.

    ``line`` (1-based) is where tomlkit stopped, when it says.
    """

    def __init__(self, message: str, line: int | None = None) -> None:
        super().__init__(message)
        self.line = line


def editable_document(text: str) -> tomlkit.TOMLDocument:
    """The live tomlkit document of ``text``; NotEditable when tomlkit cannot keep it exactly as it is.

    Out of memory (MemoryError, or the SystemError CPython raises for it) goes through: the caller says so.
    """
    try:
        document = tomlkit.parse(text)
        exact = document.as_string() == text
    except tomlkit.exceptions.ParseError as error:
        reason = str(error).removesuffix(f" at line {error.line} col {error.col}")
        raise NotEditable(f"the file cannot be edited safely: {reason}", error.line) from None
    except Exception as error:  # tomlkit fails in assorted ways on input that tomllib accepts
        if is_out_of_memory(error):
            raise
        raise NotEditable(f"the file cannot be edited safely: {error}") from None
    if not exact:
        raise NotEditable("the file cannot be edited without changing its formatting")
    return document


# What tomlkit's document takes in memory per character of the text (measured: 150 bytes outside the
# program, where every key and number is an object; 5 in the program, one string).
_DOCUMENT_BYTES_PER_CHARACTER = 200
_DOCUMENT_BYTES_PER_PROGRAM_CHARACTER = 8


def editing_memory(text: str, program: str) -> int:
    """About how many bytes the editable document of ``text`` (whose program is ``program``) takes."""
    rest = max(0, len(text) - len(program))
    return _DOCUMENT_BYTES_PER_CHARACTER * rest + _DOCUMENT_BYTES_PER_PROGRAM_CHARACTER * len(program)


@dataclass
class Workspace:
    """A loaded workspace. Change it only through its methods, which keep ``document`` in sync.

    The text is parsed for editing (``document``, with tomlkit: ten times the cost of reading it) only
    when an edit first needs it; until then the workspace dumps the text it was read from.
    """

    path: Path | None
    points: dict[str, TaughtPoint]
    control_points: list[str]
    program: str
    parameters: Parameters
    program_line: int
    program_column: int
    text: str | None  # the text read, until the document is parsed from it
    file_point_names: tuple[str, ...] = ()  # every key of [points] in the text read, valid or not
    form: TextForm = field(default_factory=TextForm)  # the byte-order mark and line endings to write
    disk: DiskState | None = None  # the file as it was read or last saved, to notice a change since
    obstacles: tuple[Obstacle, ...] = ()  # the [[obstacles]] boxes (REFERENCE §9)
    approach: Approach | None = None  # the Control Points list's approach; None: the file does not say
    # The [limits] table's overrides of the arm's table (RobotModel.with_limits keywords).
    limits: dict[str, tuple[float, ...]] = field(default_factory=dict)
    _document: tomlkit.TOMLDocument | None = field(default=None, repr=False)

    def robot(self) -> RobotModel:
        """The arm this workspace programs: the ER-4PC, with the speed limits of its [limits] table."""
        return ER4PC().with_limits(**self.limits)

    @property
    def document(self) -> tomlkit.TOMLDocument:
        """The live tomlkit document, edited in place; NotEditable when the text cannot be edited safely."""
        if self._document is None:
            assert self.text is not None
            self._document = editable_document(self.text)
            self.text = None
        return self._document

    def dumps(self) -> str:
        return self.text if self._document is None else self._document.as_string()

    def point_names(self) -> list[str]:
        """Every point the file defines, in file order: the valid ones and those the loader refused."""
        if self._document is None:
            return list(dict.fromkeys([*self.file_point_names, *self.points]))
        table = self._document.get("points")
        return list(dict.fromkeys([*(table.keys() if isinstance(table, Mapping) else ()), *self.points]))

    def program_positions(self) -> ProgramPositions:
        """Where the program's characters are in the file: see ProgramPositions."""
        return SourceMap(self.dumps()).program_positions(self.program)

    def set_program(self, text: str) -> None:
        _require_text("the program", text)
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
        if isinstance(names, (str, bytes)) or not isinstance(names, Iterable):
            raise EditRefused(f"control points are a list of point names, got {show_value(names)}")
        names = list(names)
        for name in names:
            _require_text("a control point", name)
        unknown = [name for name in names if name not in self.points]
        if unknown:
            raise EditRefused(
                f"unknown point {shown_name(unknown[0])} in control points; defined: {listed_names(self.points)}"
            )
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
        if not isinstance(point, TaughtPoint):
            raise EditRefused(f"set_point takes a TaughtPoint, got {show_value(point)}")
        problem = point_name_problem(point.name)
        if problem:
            raise EditRefused(problem)
        table = self._points_table()
        old = table.get(point.name)
        table[point.name] = _point_item(point, as_table=isinstance(old, tomlkit.items.Table))
        self.points[point.name] = point
        self._refresh_program_position("points")

    def rename_point(self, old: str, new: str) -> None:
        """Rename a point in [points], control_points and the program's statements (not its comments)."""
        _require_text("the point to rename", old)
        _require_text("the new name", new)
        if old not in self.points:
            raise EditRefused(f"no point named {shown_name(old)}")
        if new == old:
            return
        problem = point_name_problem(new)
        if problem:
            raise EditRefused(problem)
        if new in self._points_table():
            raise EditRefused(f"a point named {shown_name(new)} already exists")
        self._document = _renamed_key(self.dumps(), ("points", old), new)
        self.points = {new if name == old else name: point for name, point in self.points.items()}
        self.points[new] = replace(self.points[new], name=new)
        if old in self.control_points:
            self.set_control_points(new if name == old else name for name in self.control_points)
        self.set_program(rename_point_in_program(self.program, old, new))
        self._refresh_program_position()

    def delete_point(self, name: str) -> None:
        """Remove a point and its entries in control_points; the program is left for the checker to flag."""
        _require_text("the point to delete", name)
        if name not in self.points:
            raise EditRefused(f"no point named {shown_name(name)}")
        del self._points_table()[name]
        del self.points[name]
        if name in self.control_points:
            self.set_control_points(entry for entry in self.control_points if entry != name)
        self._refresh_program_position("points")

    def set_parameter(self, name: str, value: object) -> ParameterValue:
        """Validate (EditRefused with the reason) and store a parameter; returns the stored value."""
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
            raise EditRefused(f"the approach must be one of {', '.join(APPROACH_NAMES)}, got {approach!r}")
        if approach is None:
            self.document.pop("approach", None)
        else:
            self.document["approach"] = approach.value
        self.approach = approach
        self._refresh_program_position("approach")

    def set_obstacle(self, index: int | None, box: Obstacle) -> None:
        """Give box ``index`` (0-based) these values, or add it last (None), as an [[obstacles]] table: its
        comments and those of the other boxes stay."""
        if not isinstance(box, Obstacle):
            raise EditRefused(f"set_obstacle takes an Obstacle, got {show_value(box)}")
        problem = obstacle_name_problem(box.name)
        if problem:
            raise EditRefused(f"the box {problem}")
        if any(other.name == box.name for number, other in enumerate(self.obstacles) if number != index):
            raise EditRefused(f"a box named {shown_name(box.name)} already exists: give each its own name")
        tables = self._obstacle_tables()
        if index is None:
            tables.append(tomlkit.table())
            index = len(tables) - 1
        table = tables[index]
        table["name"] = box.name
        table["min"] = [float(value) for value in box.low]
        table["max"] = [float(value) for value in box.high]
        boxes = [*self.obstacles, box][: len(tables)]
        boxes[index] = box
        self.obstacles = tuple(boxes)
        self._refresh_program_position("obstacles")

    def delete_obstacle(self, index: int) -> None:
        """Remove box ``index`` (0-based) and its table; the [[obstacles]] key goes with the last box."""
        if not 0 <= index < len(self.obstacles):
            raise EditRefused(f"there is no box {index + 1}: the workspace has {len(self.obstacles)}")
        tables = self._obstacle_tables()
        del tables[index]
        if not len(tables):
            del self.document["obstacles"]
        self.obstacles = tuple(box for number, box in enumerate(self.obstacles) if number != index)
        self._refresh_program_position("obstacles")

    def _obstacle_tables(self) -> tomlkit.items.AoT:
        """The [[obstacles]] tables, one for each box of ``obstacles`` (made, empty, when there are none)."""
        if "obstacles" not in self.document:
            self.document.add(tomlkit.nl())  # a blank line between the table before and the first box
            self.document["obstacles"] = tomlkit.aot()
        tables = self.document["obstacles"]
        if not isinstance(tables, tomlkit.items.AoT) or len(tables) != len(self.obstacles):
            raise EditRefused("the file's obstacles are not written as [[obstacles]] tables: edit them in the file")
        return tables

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


def _require_text(what: str, value: object) -> None:
    if not isinstance(value, str):
        raise EditRefused(f"{what} must be text, got {show_value(value)}")


def _line_count(item: object) -> int | None:
    return item.as_string().count("\n") if isinstance(item, tomlkit.items.Item) else None


def _renamed_key(text: str, path: tuple[str, ...], new: str) -> tomlkit.TOMLDocument:
    """The document of ``text`` with the key at ``path`` renamed in place, everything else byte for byte.

    Edited as text because tomlkit has no public rename that keeps a key's place (or a sub-table's header).
    """
    source = SourceMap(text)
    place = source.places.get(path)
    if place is None:
        raise EditRefused(f"cannot find {'.'.join(path)} in the file to rename it")
    line0, col0, end0 = place
    start, end = source.offset(line0, col0), source.offset(line0, end0)
    renamed = text[:start] + new + text[end:]
    before, after = tomllib.loads(text), tomllib.loads(renamed)
    *table_path, old = path
    for key in table_path:
        before, after = before[key], after[key]
    expected = {new if key == old else key: value for key, value in before.items()}
    if after != expected or list(after) != list(expected):
        raise EditRefused(f"cannot rename {'.'.join(path)} in place in this file")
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
        raise EditRefused("the program holds characters a TOML file cannot store")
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

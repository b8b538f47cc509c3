"""The workspace file of SPEC §3: load and validate it, edit it in place, save it atomically.

Values are read with :mod:`tomllib` (strict, standard) and the file is kept as a live :mod:`tomlkit` document,
edited in place, so the user's comments, order and formatting survive a save; an unmodified workspace dumps
to exactly the text it was loaded from.

Every problem becomes one positioned :class:`Diagnostic`. tomllib keeps no positions, so keys are found by
scanning the raw text (:class:`_SourceMap`); a problem whose place cannot be found is reported at 1:1.
A file with a structural problem (not TOML, an unknown version, no program, ``points`` or ``parameters`` not
tables) gives no workspace; other problems leave a usable workspace with the bad parts left out (points,
control points) or at their defaults (parameters), and the errors listed.

The program is parsed at the places its characters would have if its string were written verbatim, which
they have in ``'''`` strings and in ``\"\"\"`` strings without backslash escapes, and which the app's editor
shows; :class:`ProgramPositions` moves a place to where an escaped string really has the character.
"""

from __future__ import annotations

import bisect
import math
import os
import re
import stat
import tempfile
import tomllib
from collections.abc import Iterable, Mapping
from contextlib import suppress
from dataclasses import dataclass, fields, replace
from pathlib import Path

import tomlkit
import tomlkit.items

from .diagnostics import Diagnostic, Severity, Span, did_you_mean, show_value
from .language import KEYWORDS, rename_point_in_program
from .parameters import (
    PARAMETERS,
    ParameterSpec,
    ParameterValue,
    parameter_specs,
    parameter_warning,
    validate_parameter,
)
from .planning import PlanParameters
from .points import POINT_NAME, TaughtPoint

WORKSPACE_VERSION = 1
ROBOT_NAME = "er4pc"
TOP_LEVEL_KEYS = ("version", "robot", "control_points", "program", "parameters", "points")
JOINT_NAMES = ("base", "shoulder", "elbow", "pitch", "roll")
_RESERVED_POINT_NAMES = frozenset(KEYWORDS)
_NOWHERE = Span(1, 1, 2)
# Largest coordinate (mm) or angle (degrees) a point may have.
LARGEST_VALUE = 1e6


class WorkspaceError(Exception):
    """A workspace file that cannot be read or written at all; the message is one line."""


# -- parameters -------------------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Parameters(PlanParameters):
    """The ``[parameters]`` table: how a program is planned (the planner's own parameters) and shown."""

    ghost_gripper: bool = True
    show_tcp: bool = True


DEFAULT_PARAMETERS = Parameters()
assert set(PARAMETERS) == {field.name for field in fields(Parameters)}


# -- where things are in the raw text ------------------------------------------------------------------------

_BARE_OR_QUOTED_KEY = r"""(?:[A-Za-z0-9_\-]+|"(?:[^"\\\n]|\\.)*"|'[^'\n]*')"""
_KEY_LINE = re.compile(rf"[ \t]*(?P<key>{_BARE_OR_QUOTED_KEY}(?:[ \t]*\.[ \t]*{_BARE_OR_QUOTED_KEY})*)[ \t]*=")
_HEADER_LINE = re.compile(
    rf"[ \t]*\[\[?[ \t]*(?P<key>{_BARE_OR_QUOTED_KEY}(?:[ \t]*\.[ \t]*{_BARE_OR_QUOTED_KEY})*)[ \t]*\]"
)
_KEY_PART = re.compile(_BARE_OR_QUOTED_KEY)
_MULTILINE_OPEN = re.compile(r"[ \t]*(\"\"\"|''')")
_STRING_OPEN = re.compile(r"[ \t]*(\"\"\"|'''|\"|')")
_CLOSERS = {'"""': re.compile(r'(?<!\\)"""'), "'''": re.compile("'''")}


def _key_parts(line: str, start: int, end: int) -> tuple[tuple[str, ...], int, int]:
    """The parts of the dotted key in ``line[start:end]``, and the columns of the last part."""
    parts = []
    last_start = last_end = start
    for match in _KEY_PART.finditer(line, start, end):
        part = match.group()
        if part[0] == '"':
            with suppress(tomllib.TOMLDecodeError):
                part = tomllib.loads(f"k = {part}")["k"]
        elif part[0] == "'":
            part = part[1:-1]
        parts.append(part)
        last_start, last_end = match.span()
    return tuple(parts), last_start, last_end


class _SourceMap:
    """The line and columns of every key and table header of a TOML text, found by a line scan.

    A dotted key's place is that of its last part: ``P1`` in ``[points.P1]``.

    Best effort, for error positions: lines inside multi-line strings are skipped; a key defined twice
    keeps its first place.
    """

    def __init__(self, text: str) -> None:
        self.lines = text.split("\n")
        self.places: dict[tuple[str, ...], tuple[int, int, int]] = {}  # path -> (line0, col0, end0)
        self.key_lines: list[int] = []
        # (line0, col0, quotes) of a multi-line string still open at the end of the text
        self.unclosed: tuple[int, int, str] | None = None
        table: tuple[str, ...] = ()
        closer: re.Pattern[str] | None = None
        for line0, line in enumerate(self.lines):
            if closer is not None:
                if closer.search(line):
                    closer = self.unclosed = None
                continue
            header = _HEADER_LINE.match(line)
            if header:
                table, start, end = _key_parts(line, *header.span("key"))
                self._record(table, line0, start, end)
                continue
            key = _KEY_LINE.match(line)
            if not key:
                continue
            parts, start, end = _key_parts(line, *key.span("key"))
            self._record(table + parts, line0, start, end)
            opening = _MULTILINE_OPEN.match(line, key.end())
            if opening and not _CLOSERS[opening.group(1)].search(line, opening.end()):
                closer = _CLOSERS[opening.group(1)]
                self.unclosed = (line0, opening.start(1), opening.group(1))

    def offset(self, line0: int, col0: int) -> int:
        return sum(len(line) + 1 for line in self.lines[:line0]) + col0

    def _record(self, path: tuple[str, ...], line0: int, col0: int, end0: int) -> None:
        self.places.setdefault(path, (line0, col0, end0))
        self.key_lines.append(line0)

    def _span(self, line0: int, col0: int, end0: int) -> Span:
        return Span(line0 + 1, col0 + 1, max(end0, col0 + 1) + 1)

    def key(self, *path: str) -> Span:
        """The key at ``path``; else the nearest enclosing key that has a place, or 1:1."""
        for length in range(len(path), 0, -1):
            place = self.places.get(path[:length])
            if place is None:
                continue
            line0, col0, end0 = place
            if length < len(path):
                # An inline table's keys share the line of the table's own key.
                inner = re.compile(rf"\b{re.escape(path[length])}[ \t]*=")
                found = inner.search(self.lines[line0], end0)
                if found:
                    return self._span(line0, found.start(), found.start() + len(path[length]))
            return self._span(line0, col0, end0)
        return _NOWHERE

    def text_in_value(self, path: tuple[str, ...], *needles: str) -> Span:
        """The first of ``needles`` found in the value of the key at ``path``, else the key itself."""
        place = self.places.get(path)
        if place is None:
            return self.key(*path)
        line0, _, end0 = place
        later = [line for line in self.key_lines if line > line0]
        stop = later[0] if later else len(self.lines)
        for needle in needles:
            for index in range(line0, stop):
                column = self.lines[index].find(needle, end0 if index == line0 else 0)
                if column >= 0:
                    return self._span(index, column, column + len(needle))
        return self.key(*path)

    def program_start(self) -> tuple[int, int]:
        """File line and column (1-based) where the ``program`` string's content begins."""
        line0, col0, _ = self._program_string()
        return line0 + 1, col0 + 1

    def _program_string(self) -> tuple[int, int, str]:
        """Where the ``program`` string's content begins (0-based line and column) and its opening quotes."""
        place = self.places.get(("program",))
        if place is None:
            return 0, 0, ""
        line0, _, end0 = place
        line = self.lines[line0]
        opening = _STRING_OPEN.match(line, line.find("=", end0) + 1)
        if opening is None:
            return line0, 0, ""
        quotes = opening.group(1)
        rest = line[opening.end() :]
        if len(quotes) == 3 and rest in ("", "\r"):
            return line0 + 1, 0, quotes  # TOML drops a newline right after the opening quotes
        return line0, opening.end(), quotes

    def program_positions(self, program: str) -> ProgramPositions:
        """Where the characters of ``program``, the value of the file's program string, are in the file."""
        line0, col0, quotes = self._program_string()
        runs = None
        if quotes in ('"', '"""'):  # only a basic string has escapes
            runs = _escaped_string_runs(self.lines, line0, col0, len(quotes) == 3, program)
        return ProgramPositions(line0 + 1, col0 + 1, runs)

    def position(self, line: int, column: int) -> Span:
        """A span of one character at a 1-based position, moved inside the text if it lies outside it."""
        line = min(max(line, 1), len(self.lines))
        column = min(max(column, 1), len(self.lines[line - 1]) + 1)
        return Span(line, column, column + 1)


class ProgramPositions:
    """Where the characters of the program are in the workspace file.

    The parser places the program's characters as if its string were written verbatim from ``program_line``,
    ``program_column`` on, which is where they are in a literal string or a basic string without backslashes,
    and where the app's editor shows them. Escapes move them: in ``"GP P1;\\nGP P2;"`` the second statement
    is on the same file line as the first, and a ``\\`` at the end of a line joins two file lines into one
    program line. ``in_file`` moves a span from the program's place to the file's.
    """

    def __init__(
        self, program_line: int, program_column: int, runs: list[list[tuple[int, int, int]]] | None = None
    ) -> None:
        self.program_line = program_line
        self.program_column = program_column
        # Per program line: (program column, file line, file column), 0-based, where a run of characters that
        # sit side by side in the file begins; None when the program is written verbatim.
        self._runs = runs

    def in_file(self, span: Span) -> Span:
        line0 = span.line - self.program_line
        if self._runs is None or not 0 <= line0 < len(self._runs) or not self._runs[line0]:
            return span
        first_column = self.program_column if line0 == 0 else 1
        line, column = self._locate(line0, span.column - first_column)
        end_line, last = self._locate(line0, span.end_column - 1 - first_column)
        # a span that an escape splits over two file lines keeps only its first character
        return Span(line, column, last + 1 if end_line == line and last >= column else column + 1)

    def _locate(self, line0: int, column0: int) -> tuple[int, int]:
        runs = self._runs[line0]
        index = max(bisect.bisect_right(runs, column0, key=lambda run: run[0]) - 1, 0)
        start, file_line0, file_column0 = runs[index]
        return file_line0 + 1, file_column0 + max(column0 - start, 0) + 1


_BASIC_STRING_PIECE = re.compile(
    r"""
    (?P<plain>[^\\"\r\n]+)
    |(?P<newline>\r?\n)
    |(?P<continuation>\\[ \t]*\r?\n[ \t\r\n]*)
    |(?P<escape>\\(?:u[0-9A-Fa-f]{4}|U[0-9A-Fa-f]{8}|x[0-9A-Fa-f]{2}|.))
    |(?P<quotes>"+)
    |(?P<other>.)
    """,
    re.VERBOSE | re.DOTALL,
)
_SIMPLE_ESCAPES = {"b": "\b", "t": "\t", "n": "\n", "f": "\f", "r": "\r", "e": "\x1b", '"': '"', "\\": "\\"}


def _escaped_string_runs(
    lines: list[str], line0: int, col0: int, multiline: bool, value: str
) -> list[list[tuple[int, int, int]]] | None:
    """The runs of ProgramPositions for the basic string whose content begins at ``lines[line0][col0]``.

    None when the string has no escapes (its characters are where the parser puts them) or when decoding it
    does not give back ``value``, the string as tomllib read it (then the parser's places are kept).
    """
    text = "\n".join(lines[line0:])
    if "\\" not in text:  # the usual case, told cheaply
        return None
    closing = 3 if multiline else 1
    runs: list[list[tuple[int, int, int]]] = [[]]
    decoded: list[str] = []
    escaped = False
    column0 = 0
    file_line0, file_column0 = line0, col0
    position = col0
    while position < len(text):
        match = _BASIC_STRING_PIECE.match(text, position)
        kind, raw = match.lastgroup, match.group()
        ends = kind == "quotes" and len(raw) >= closing
        piece = raw[: len(raw) - closing] if ends else raw  # a """ string may end with two quotes of its own
        if kind == "escape":
            piece = chr(int(raw[2:], 16)) if raw[1] in "uUx" else _SIMPLE_ESCAPES.get(raw[1], "")
        elif kind == "newline":
            piece = "\n"
        elif kind == "continuation":
            piece = ""  # a backslash at the end of a line joins it to the next non-blank character
        escaped = escaped or kind in ("escape", "continuation")
        if piece:
            runs[-1].append((column0, file_line0, file_column0))
            decoded.append(piece)
            if piece == "\n":
                runs.append([])
                column0 = 0
            else:
                column0 += len(piece)
        if ends:
            break
        newlines = raw.count("\n")
        file_line0 += newlines
        file_column0 = len(raw) - raw.rfind("\n") - 1 if newlines else file_column0 + len(raw)
        position = match.end()
    return runs if escaped and "".join(decoded) == value else None


# -- reading values --------------------------------------------------------------------------------------


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _is_finite_number(value: object) -> bool:
    """A number that is not nan or inf; integers always are (math.isfinite overflows on 10**400)."""
    return _is_number(value) and (isinstance(value, int) or math.isfinite(value))


def _has_non_finite(value: object) -> bool:
    if isinstance(value, float):
        return not math.isfinite(value)
    if isinstance(value, list):
        return any(_has_non_finite(item) for item in value)
    if isinstance(value, dict):
        return any(_has_non_finite(item) for item in value.values())
    return False


def _names(names: Iterable[str], limit: int = 8) -> str:
    listed = list(names)
    shown = ", ".join(listed[:limit])
    return shown + (", …" if len(listed) > limit else "")


class _Checker:
    """Validates the plain values of a workspace file, collecting diagnostics positioned via a _SourceMap."""

    def __init__(self, source: _SourceMap) -> None:
        self.source = source
        self.diagnostics: list[Diagnostic] = []
        self.structural = False

    def report(
        self,
        span: Span,
        code: str,
        message: str,
        hint: str,
        severity: Severity = "error",
        *,
        fatal: bool = False,
    ) -> None:
        self.diagnostics.append(Diagnostic.at(span, severity, code, message, hint))
        self.structural = self.structural or fatal

    def unknown_key(
        self,
        path: tuple[str, ...],
        value: object,
        known: Iterable[str],
        code: str,
        defaults: Mapping[str, str] | None = None,
    ) -> None:
        """An unexpected key: a warning (kept in the file), or an error when it holds nan/inf.

        ``defaults``: what a known key left out stands for, said when the unknown key looks like it.
        """
        name = path[-1]
        where = f"'{name}'" if len(path) == 1 else f"'{name}' in {'.'.join(path[:-1])}"
        span = self.source.key(*path)
        if _has_non_finite(value):
            self.report(span, "invalid-file", f"{where} holds {show_value(value)}", "use finite numbers only")
            return
        suggestion = did_you_mean(name, known)
        also = f" (did you mean {suggestion}?)" if suggestion else ""
        if suggestion in (defaults or {}):
            also += f", so {defaults[suggestion]}"
        self.report(
            span,
            code,
            f"unknown key {where}{also}",
            f"known keys here: {', '.join(known)}",
            severity="warning",
        )

    def version(self, data: Mapping[str, object]) -> None:
        if "version" not in data:
            self.report(
                _NOWHERE,
                "invalid-file",
                f"the workspace has no version; reading it as version {WORKSPACE_VERSION}",
                f"add 'version = {WORKSPACE_VERSION}' at the top",
                severity="warning",
            )
            return
        version = data["version"]
        if not isinstance(version, int) or isinstance(version, bool):
            self.report(
                self.source.key("version"),
                "invalid-file",
                f"version must be a whole number, got {show_value(version)}",
                f"write 'version = {WORKSPACE_VERSION}' (no quotes, no decimal point)",
                fatal=True,
            )
        elif version != WORKSPACE_VERSION:
            self.report(
                self.source.key("version"),
                "invalid-file",
                f"unknown workspace version {show_value(version)}; this virbot reads version {WORKSPACE_VERSION}",
                f"write 'version = {WORKSPACE_VERSION}', or open the file with the virbot that wrote it",
                fatal=True,
            )

    def robot(self, data: Mapping[str, object]) -> None:
        robot = data.get("robot", ROBOT_NAME)
        if robot != ROBOT_NAME:
            self.report(
                self.source.key("robot"),
                "invalid-file",
                f'unknown robot {show_value(robot)}; this virbot knows only "{ROBOT_NAME}"',
                f'write robot = "{ROBOT_NAME}" for the Scorbot ER-4PC',
            )

    def program(self, data: Mapping[str, object]) -> str:
        program = data.get("program")
        if isinstance(program, str):
            return program
        if program is None:
            message, span = "the workspace has no program", _NOWHERE
        else:
            message, span = f"program must be a string, got {show_value(program)}", self.source.key("program")
        self.report(
            span,
            "invalid-file",
            message,
            'write the program as a multi-line string: program = """ … """ (it may be empty)',
            fatal=True,
        )
        return ""

    def table(self, data: Mapping[str, object], name: str) -> dict[str, object]:
        value = data.get(name, {})
        if isinstance(value, dict):
            return value
        self.report(
            self.source.key(name),
            "invalid-file",
            f"{name} must be a table, got {show_value(value)}",
            f"write it as a [{name}] table",
            fatal=True,
        )
        return {}

    def parameters(self, table: Mapping[str, object]) -> Parameters:
        values: dict[str, ParameterValue] = {}
        for name, raw in table.items():
            spec = PARAMETERS.get(name)
            if spec is None:
                self.unknown_key(("parameters", name), raw, PARAMETERS, "invalid-parameter")
                continue
            span = self.source.key("parameters", name)
            try:
                value = spec.check(raw)  # no reading of strings: in a file, 50 and "50" differ
            except ValueError as error:
                self.report(span, "invalid-parameter", str(error), _parameter_hint(spec, raw))
                continue
            warning = parameter_warning(name, value)
            if warning:
                self.report(span, "invalid-parameter", warning, spec.unusual_hint, severity="warning")
            values[name] = value
        return replace(DEFAULT_PARAMETERS, **values)

    def points(self, table: Mapping[str, object]) -> dict[str, TaughtPoint]:
        points: dict[str, TaughtPoint] = {}
        for name, raw in table.items():
            point = self.point(name, raw)
            if point is not None:
                points[name] = point
        return points

    def point(self, name: str, raw: object) -> TaughtPoint | None:
        span = self.source.key("points", name)
        name_problem = _point_name_problem(name)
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
                problem += f" (it has {', '.join(unknown)}"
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
        self, name: str, key: str, value: object, count: int, meaning: str, unit: str
    ) -> tuple[float, ...] | None:
        if isinstance(value, list) and len(value) == count and all(_is_finite_number(item) for item in value):
            too_large = [item for item in value if abs(item) > LARGEST_VALUE]
            if not too_large:
                return tuple(float(item) for item in value)
            self.report(
                self.source.key("points", name, key),
                "invalid-file",
                f"point {name}: {key} value {show_value(too_large[0])} is too large "
                f"(at most ±{LARGEST_VALUE:g} {unit})",
                f"check the {key} of {name}: the ER-4PC reaches about 600 mm from its base",
            )
            return None
        wrong_length = isinstance(value, list) and len(value) != count
        got = f"{len(value)} ({show_value(value)})" if wrong_length else show_value(value)
        self.report(
            self.source.key("points", name, key),
            "invalid-file",
            f"point {name}: {key} must be {count} finite numbers ({meaning}), got {got}",
            f"write {key} = [{', '.join(['0.0'] * count)}] ({meaning}, in {unit})",
        )
        return None

    def angle(self, name: str, key: str, value: object) -> float | None:
        if _is_finite_number(value) and abs(value) <= LARGEST_VALUE:
            return float(value)
        self.report(
            self.source.key("points", name, key),
            "invalid-file",
            f"point {name}: {key} must be a finite number of degrees"
            + (f" of at most ±{LARGEST_VALUE:g}" if _is_finite_number(value) else "")
            + f", got {show_value(value)}",
            f"write for example {key} = 0.0",
        )
        return None

    def control_points(self, data: Mapping[str, object], defined: Iterable[str], usable: Mapping) -> list[str]:
        value = data.get("control_points", [])
        if not isinstance(value, list):
            self.report(
                self.source.key("control_points"),
                "invalid-file",
                f"control_points must be a list of point names, got {show_value(value)}",
                'write for example control_points = ["P1", "P2", "P3", "P4"]',
            )
            return []
        defined_names = list(defined)
        names: list[str] = []
        for entry in value:
            if not isinstance(entry, str):
                self.report(
                    self.source.text_in_value(("control_points",), show_value(entry)),
                    "invalid-file",
                    f"control_points must hold point names, got {show_value(entry)}",
                    'quote the names: ["P1", "P2"]',
                )
            elif entry not in defined_names:
                listed = _names(defined_names) if defined_names else "no points"
                suggestion = did_you_mean(entry, defined_names, case_sensitive=False)
                also = f" (did you mean {suggestion}?)" if suggestion else ""
                self.report(
                    self.source.text_in_value(("control_points",), f'"{entry}"', f"'{entry}'"),
                    "unknown-point",
                    f"control_points names unknown point '{entry}'; the workspace defines {listed}{also}",
                    f"teach a point named {entry} in [points] or remove it from control_points",
                )
            elif entry in usable:  # a defined but invalid point already has its own error
                names.append(entry)
        return names


def _parameter_hint(spec: ParameterSpec, raw: object) -> str:
    """What to write instead of an invalid parameter value: the value unquoted, when that is what it lacks."""
    if isinstance(raw, str) and spec.kind is not str:
        with suppress(ValueError):
            value = validate_parameter(spec.name, raw)  # read as typed in: "50" -> 50
            return f"write it without quotes: {spec.name} = {show_value(value)}"
    return f"{spec.name}: {spec.description}"


def _point_name_problem(name: str) -> str | None:
    if not POINT_NAME.match(name):
        return f"point name {show_value(name)} must be a letter, then letters, digits or '_'"
    if name.upper() in _RESERVED_POINT_NAMES:
        return f"point name '{name}' is the command {name.upper()}, so a program could never name it"
    return None


# -- the workspace -------------------------------------------------------------------------------------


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

    def dumps(self) -> str:
        return self.document.as_string()

    def program_positions(self) -> ProgramPositions:
        """Where the program's characters are in the file: see ProgramPositions."""
        return _SourceMap(self.dumps()).program_positions(self.program)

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
            raise ValueError(f"unknown point {unknown[0]!r} in control points; defined: {_names(self.points)}")
        old_lines = _line_count(self.document.get("control_points"))
        self.document["control_points"] = names
        self.control_points = names
        if old_lines != _line_count(self.document["control_points"]):
            self._refresh_program_position("control_points")

    def set_point(self, point: TaughtPoint) -> None:
        """Add or replace a point, written in its own form (joints or xyz); new points go last."""
        problem = _point_name_problem(point.name)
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
        problem = _point_name_problem(new)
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
        self.program_line, self.program_column = _SourceMap(self.dumps()).program_start()


def _line_count(item: object) -> int | None:
    return item.as_string().count("\n") if isinstance(item, tomlkit.items.Item) else None


def _renamed_key(text: str, path: tuple[str, ...], new: str) -> tomlkit.TOMLDocument:
    """The document of ``text`` with the key at ``path`` renamed in place, everything else byte for byte.

    Edited as text because tomlkit has no public rename that keeps a key's place (or a sub-table's header).
    """
    source = _SourceMap(text)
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


# -- loading and saving ------------------------------------------------------------------------------------

_TOMLLIB_POSITION = re.compile(r"\(at line (\d+), column (\d+)\)")
_TOMLLIB_END = "(at end of document)"
_DUPLICATE_VALUE = "Cannot overwrite a value"
# tomllib's wording for the other ways of defining a name twice, and ours for each.
_DEFINED_TWICE = [
    (re.compile(r"Cannot declare \((.*)\) twice"), "table [{}] is declared twice"),
    (re.compile(r"Duplicate inline table key '(.*)'"), "'{}' is defined twice in this inline table"),
    (
        re.compile(r"Cannot mutate immutable namespace \((.*)\)"),
        "'{}' is already defined; an inline table cannot repeat or gain keys later",
    ),
]
_DEFINED_TWICE_HINT = "a name may appear only once in a table: rename or delete one of them"


def _dotted(namespace: str) -> str:
    """tomllib's ``'a', 'b'`` namespace tuple text as ``a.b``."""
    return ".".join(part.strip().strip("'\"") for part in namespace.split(",") if part.strip())


def _toml_error(source: _SourceMap, message: str) -> Diagnostic:
    """An ``invalid-file`` diagnostic for a tomllib error message, at the position it names."""
    position = _TOMLLIB_POSITION.search(message)
    if position:
        span = source.position(int(position.group(1)), int(position.group(2)))
    else:
        span = source.position(len(source.lines), len(source.lines[-1]) + 1)
    reason = _TOMLLIB_POSITION.sub("", message).replace(_TOMLLIB_END, "").strip()
    if reason.startswith(_DUPLICATE_VALUE):
        # tomllib points after the value; the key at the start of that line is the name defined twice.
        key = _KEY_LINE.match(source.lines[span.line - 1])
        if key:
            key_span = Span(span.line, key.start("key") + 1, key.end("key") + 1)
            return Diagnostic.at(
                key_span,
                "error",
                "invalid-file",
                f"'{key.group('key')}' is defined twice",
                _DEFINED_TWICE_HINT,
            )
    for pattern, wording in _DEFINED_TWICE:
        found = pattern.match(reason)
        if found:
            header = _HEADER_LINE.match(source.lines[span.line - 1])
            if header:
                span = Span(span.line, header.start("key") + 1, header.end("key") + 1)
            return Diagnostic.at(
                span, "error", "invalid-file", wording.format(_dotted(found.group(1))), _DEFINED_TWICE_HINT
            )
    if reason.startswith("Unterminated string") and source.unclosed and span.line > source.unclosed[0]:
        # tomllib stops at the end of the file; the mistake is where the string opened
        line0, col0, quotes = source.unclosed
        return Diagnostic.at(
            Span(line0 + 1, col0 + 1, col0 + 1 + len(quotes)),
            "error",
            "invalid-file",
            f"the string opened here with {quotes} is never closed",
            f"close it with {quotes} after its last line",
        )
    return Diagnostic.at(
        span,
        "error",
        "invalid-file",
        f"not valid TOML: {reason}",
        _toml_syntax_hint(reason, source.lines[span.line - 1], span.column - 1),
    )


_BARE_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_\-]*")
_FIRST_WORD = re.compile(r"[ \t]*([A-Za-z]+)\b")


def _toml_syntax_hint(reason: str, line: str, column0: int) -> str:
    """A hint for the usual slips at a TOML syntax error at ``line[column0]``."""
    statement = _FIRST_WORD.match(line)
    if statement and statement.group(1).upper() in KEYWORDS and "=" not in line[:column0]:
        return 'this line is a statement of a program: a workspace holds its program in program = """ … """'
    value = line[column0:].split("#")[0].strip()
    if reason == "Invalid value":
        if value in ("True", "False", "TRUE", "FALSE"):
            return f"TOML writes true and false in lower case: {value.lower()}"
        if re.match(r"[+\-]?\.[0-9]", value):
            return f"write a digit before the decimal point: {value.replace('.', '0.', 1)}"
        word = _BARE_WORD.match(value)
        if word:
            return f'text needs quotes: "{word.group()}"'
    if reason.startswith("Expected newline") and value.startswith(","):
        return "a key holds one value: remove the ','; decimals are written with a point, as in 0.5"
    return "fix the TOML syntax here (see https://toml.io)"


def loads_workspace(text: str, path: Path | str | None = None) -> tuple[Workspace | None, list[Diagnostic]]:
    """Read a workspace from TOML text; None (with the reasons) when the text cannot be used at all."""
    source = _SourceMap(text)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        return None, [_toml_error(source, str(error))]
    except RecursionError:
        return None, [_unusable("the file nests arrays or tables too deeply to read")]
    except ValueError as error:  # tomllib lets Python's own limits through, e.g. on integers of 5000 digits
        return None, [_unusable(f"the file cannot be read: {str(error).split(';')[0]}")]
    try:
        document = tomlkit.parse(text)
        exact = document.as_string() == text
    except Exception as error:  # tomlkit fails in assorted ways on input that tomllib accepts
        return None, [_unusable(f"the file cannot be edited safely: {error}")]
    if not exact:
        return None, [_unusable("the file cannot be edited without changing its formatting")]

    if not data:
        what = "the file is empty" if not text.strip() else "the file holds only comments"
        return None, [
            Diagnostic.at(
                _NOWHERE,
                "error",
                "invalid-file",
                f"{what}: a workspace needs at least a version and a program",
                'write version = 1, then program = """ with the statements, one a line, and """ after them',
            )
        ]
    checker = _Checker(source)
    checker.version(data)
    checker.robot(data)
    program = checker.program(data)
    parameters = checker.parameters(checker.table(data, "parameters"))
    point_table = checker.table(data, "points")
    points = checker.points(point_table)
    control_points = checker.control_points(data, point_table, points)
    for key, value in data.items():
        if key not in TOP_LEVEL_KEYS:
            checker.unknown_key((key,), value, TOP_LEVEL_KEYS, "invalid-file")
    if checker.structural:
        return None, checker.diagnostics
    program_line, program_column = source.program_start()
    workspace = Workspace(
        path=Path(path) if path is not None else None,
        document=document,
        points=points,
        control_points=control_points,
        program=program,
        parameters=parameters,
        program_line=program_line,
        program_column=program_column,
    )
    return workspace, checker.diagnostics


def _unusable(message: str) -> Diagnostic:
    return Diagnostic.at(_NOWHERE, "error", "invalid-file", message, "check the file in a text editor")


def load_workspace(path: Path | str) -> tuple[Workspace | None, list[Diagnostic]]:
    """Read a workspace file. WorkspaceError when it cannot be read; None when it cannot be used."""
    if str(path) == "":
        raise WorkspaceError("an empty file name: give the path of a workspace file")
    path = Path(path)
    raw = _read_bytes(path)
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise WorkspaceError(
            f"{path}: UTF-16 text, not UTF-8: save it as UTF-8 (on Windows, PowerShell's '>' writes UTF-16)"
        )
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        line = raw.count(b"\n", 0, error.start) + 1
        raise WorkspaceError(f"{path}: not UTF-8 text (byte 0x{raw[error.start]:02x} on line {line})") from None
    return loads_workspace(text.removeprefix("\ufeff"), path)


def _read_bytes(path: Path) -> bytes:
    reasons: list[tuple[type[OSError], str]] = [
        (IsADirectoryError, "is a directory, not a workspace file"),
        (FileNotFoundError, "no such file"),
        (PermissionError, "permission denied"),
    ]
    try:
        return path.read_bytes()
    except OSError as error:
        reason = next((text for kind, text in reasons if isinstance(error, kind)), error.strerror or str(error))
        raise WorkspaceError(f"{path}: {reason}") from None


def save_workspace(workspace: Workspace, path: Path | str | None = None) -> Path:
    """Write ``workspace`` to ``path`` (default: where it came from) atomically; returns the path written.

    The text goes to a temporary file in the same folder, is flushed to disk and then renamed over the
    target, so the target is always either the old file or the complete new one. The target keeps its
    permissions (a new file gets the usual ones) and a symlink stays a symlink. ValueError when there is
    nothing valid to write; WorkspaceError when the file cannot be written.
    """
    if not isinstance(workspace, Workspace):
        raise ValueError("refusing to save: the workspace did not load, so there is nothing valid to write")
    target = Path(path) if path is not None else workspace.path
    if target is None:
        raise ValueError("the workspace has no file yet: give a path to save it to")
    text = workspace.dumps()
    try:
        tomllib.loads(text)
        encoded = text.encode("utf-8")
    except (tomllib.TOMLDecodeError, UnicodeEncodeError) as error:
        raise ValueError(f"refusing to save {target}: the edited document would not read back ({error})") from None
    try:
        _write_atomically(Path(os.path.realpath(target)), encoded)
    except OSError as error:
        raise WorkspaceError(f"cannot save {target}: {error.strerror or error}") from None
    workspace.path = target
    return target


def _write_atomically(real_path: Path, data: bytes) -> None:
    try:
        mode = stat.S_IMODE(real_path.stat().st_mode)
    except FileNotFoundError:
        mode = 0o666 & ~_current_umask()
    descriptor, temporary = tempfile.mkstemp(dir=real_path.parent, prefix=f".{real_path.name}.", suffix=".tmp")
    try:
        with os.fdopen(descriptor, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(temporary, mode)
        os.replace(temporary, real_path)
    except BaseException:
        with suppress(FileNotFoundError):
            os.unlink(temporary)
        raise
    _sync_directory(real_path.parent)


def _current_umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _sync_directory(directory: Path) -> None:
    """Make the rename itself durable; not every platform can open a directory."""
    with suppress(OSError):
        descriptor = os.open(directory, os.O_RDONLY)
        try:
            os.fsync(descriptor)
        finally:
            os.close(descriptor)


def _parameter_line(spec: ParameterSpec) -> str:
    """``name = default   # meaning: allowed values``, as a new workspace lists its parameters."""
    assignment = f"{spec.name} = {show_value(spec.default)}"
    comment = spec.description if spec.kind is bool else f"{spec.description} ({spec.expectation})"
    return f"{assignment:<23} # {comment}\n"


_NEW_WORKSPACE = f'''version = {WORKSPACE_VERSION}
robot = "{ROBOT_NAME}"
control_points = []   # the Control Points list of the editor
program = """
"""

[parameters]
{"".join(_parameter_line(spec) for spec in parameter_specs())}
[points]
'''


def new_workspace() -> Workspace:
    """An empty workspace with default parameters and no file yet."""
    workspace, diagnostics = loads_workspace(_NEW_WORKSPACE)
    assert workspace is not None and not diagnostics, diagnostics
    return workspace

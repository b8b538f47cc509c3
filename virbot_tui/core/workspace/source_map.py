"""Where things are in a workspace's TOML text: keys and table headers (:class:`SourceMap`), and the
program's characters in the file (:class:`ProgramPositions`).

tomllib keeps no positions, so they are found by scanning the raw text; a place that cannot be found is
1:1 (:data:`NOWHERE`).
"""

from __future__ import annotations

import bisect
import re
import tomllib
from contextlib import suppress

from ..diagnostics import Span

NOWHERE = Span(1, 1, 2)

_BARE_OR_QUOTED_KEY = r"""(?:[A-Za-z0-9_\-]+|"(?:[^"\\\n]|\\.)*"|'[^'\n]*')"""
KEY_LINE = re.compile(rf"[ \t]*(?P<key>{_BARE_OR_QUOTED_KEY}(?:[ \t]*\.[ \t]*{_BARE_OR_QUOTED_KEY})*)[ \t]*=")
HEADER_LINE = re.compile(
    rf"[ \t]*\[\[?[ \t]*(?P<key>{_BARE_OR_QUOTED_KEY}(?:[ \t]*\.[ \t]*{_BARE_OR_QUOTED_KEY})*)[ \t]*\]"
)
_KEY_PART = re.compile(_BARE_OR_QUOTED_KEY)
_MULTILINE_OPEN = re.compile(r"[ \t]*(\"\"\"|''')")
_STRING_OPEN = re.compile(r"[ \t]*(\"\"\"|'''|\"|')")
_CLOSERS = {'"""': re.compile(r'(?<!\\)"""'), "'''": re.compile("'''")}
_QUOTED = re.compile(r""""(?:\\.|[^"\\])*"|'[^']*'""")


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


class SourceMap:
    """The line and columns of every key and table header of a TOML text, found by a line scan.

    A dotted key's place is that of its last part: ``P1`` in ``[points.P1]``. The tables of an array of
    tables are numbered from 0: the second ``[[obstacles]]`` is ``("obstacles", "1")`` and its ``name`` key
    ``("obstacles", "1", "name")``.

    Best effort, for error positions: lines inside multi-line strings are skipped; a key defined twice
    keeps its first place.
    """

    def __init__(self, text: str) -> None:
        self.lines = text.split("\n")
        self.places: dict[tuple[str, ...], tuple[int, int, int]] = {}  # path -> (line0, col0, end0)
        self.key_lines: list[int] = []
        self.string_lines: list[tuple[int, int]] = []  # (first, last) 0-based lines of each multi-line string
        self._prefix_places: dict[tuple[str, ...], tuple[int, int, int]] | None = None
        # (line0, col0, quotes) of a multi-line string still open at the end of the text
        self.unclosed: tuple[int, int, str] | None = None
        table: tuple[str, ...] = ()
        closer: re.Pattern[str] | None = None
        array_tables: dict[tuple[str, ...], int] = {}  # how many of each array of tables so far
        for line0, line in enumerate(self.lines):
            if closer is not None:
                if closer.search(line):
                    self.string_lines.append((self.unclosed[0], line0))
                    closer = self.unclosed = None
                continue
            header = HEADER_LINE.match(line)
            if header:
                table, start, end = _key_parts(line, *header.span("key"))
                self._record(table, line0, start, end)
                if line.lstrip().startswith("[["):
                    array_tables[table] = array_tables.get(table, -1) + 1
                    table = (*table, str(array_tables[table]))
                    self._record(table, line0, start, end)
                continue
            key = KEY_LINE.match(line)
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
        """The key at ``path``; else the dotted key that defines it (``a`` of ``a.b.c = 1``); else the nearest
        enclosing key that has a place, or 1:1."""
        if path and path not in self.places and path in self._prefixes():
            return self.line_key(self._prefixes()[path][0])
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
        return NOWHERE

    def line_key(self, line0: int) -> Span:
        """The first part of the key or table header that starts line ``line0``, else the line's start."""
        line = self.lines[line0]
        found = KEY_LINE.match(line) or HEADER_LINE.match(line)
        if found is None:
            return self._span(line0, 0, 0)
        first = _KEY_PART.match(line, found.start("key"))
        return self._span(line0, first.start(), first.end())

    def _prefixes(self) -> dict[tuple[str, ...], tuple[int, int, int]]:
        """The place of the first dotted key under each path that has no place of its own (built once)."""
        if self._prefix_places is None:
            self._prefix_places = {}
            for key, place in self.places.items():
                for length in range(1, len(key)):
                    self._prefix_places.setdefault(key[:length], place)
        return self._prefix_places

    def key_line_at_or_before(self, line0: int) -> int | None:
        """The last line, ``line0`` or before it, on which a key or a table header starts (0-based)."""
        index = bisect.bisect_right(self.key_lines, line0)
        return self.key_lines[index - 1] if index else None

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

    def long_integer(self, digits: int) -> Span | None:
        """Where the first integer of more than ``digits`` digits is written as a value (not in a string or a
        comment), or None."""
        number = re.compile(rf"(?<![\w.])[+\-]?[0-9](?:_?[0-9]){{{digits},}}(?![\w.])")
        strings = iter(self.string_lines)
        string = next(strings, None)
        for line0, line in enumerate(self.lines):
            while string is not None and string[1] < line0:
                string = next(strings, None)
            if string is not None and string[0] <= line0:
                continue
            for found in number.finditer(line):
                before = _QUOTED.sub("", line[: found.start()])
                if "#" not in before and '"' not in before and "'" not in before:
                    return self._span(line0, found.start(), found.end())
        return None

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

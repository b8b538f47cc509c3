"""tomllib's errors as positioned ``invalid-file`` diagnostics, at the mistake rather than where the reader
gave up, with a hint for the usual slips."""

from __future__ import annotations

import re

from ..diagnostics import Diagnostic, Span, shown_name
from ..lexer import KEYWORDS
from .source_map import HEADER_LINE, KEY_LINE, SourceMap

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
    return ".".join(shown_name(part.strip().strip("'\""), quote="") for part in namespace.split(",") if part.strip())


def toml_error(source: SourceMap, message: str) -> Diagnostic:
    """An ``invalid-file`` diagnostic for a tomllib error message, at the position it names."""
    position = _TOMLLIB_POSITION.search(message)
    if position:
        span = source.position(int(position.group(1)), int(position.group(2)))
    else:
        span = source.position(len(source.lines), len(source.lines[-1]) + 1)
    reason = _TOMLLIB_POSITION.sub("", message).replace(_TOMLLIB_END, "").strip()
    if reason.startswith(_DUPLICATE_VALUE):
        # tomllib points after the value, which may end lines later (a program): the name defined twice is
        # the last key that starts on or before that line.
        line0 = source.key_line_at_or_before(span.line - 1)
        key = KEY_LINE.match(source.lines[line0]) if line0 is not None else None
        if key:
            key_span = Span(line0 + 1, key.start("key") + 1, key.end("key") + 1)
            return Diagnostic.at(
                key_span,
                "error",
                "invalid-file",
                f"{shown_name(key.group('key'))} is defined twice",
                _DEFINED_TWICE_HINT,
            )
    for pattern, wording in _DEFINED_TWICE:
        found = pattern.match(reason)
        if found:
            header = HEADER_LINE.match(source.lines[span.line - 1])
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
    unclosed = _unclosed_bracket(source, span, reason, at_end=position is None)
    if unclosed is not None:
        return unclosed
    return Diagnostic.at(
        span,
        "error",
        "invalid-file",
        f"not valid TOML: {reason}",
        _toml_syntax_hint(reason, source.lines[span.line - 1], span.column - 1),
    )


# What a scan for brackets must see: strings and comments (skipped whole, brackets in them do not count),
# brackets, the '=' before a value, and line ends.
_BRACKET_TOKEN = re.compile(
    r'''"""(?:\\.|[^\\])*?"""|\'\'\'[\s\S]*?\'\'\'|"(?:\\.|[^"\\\n])*"|'[^'\n]*'|#[^\n]*|[\[\]{}=\n]'''
)
_KEY_ASSIGNMENT = re.compile(r"[A-Za-z0-9_\-]+[ \t]*=")
_CLOSERS = {"[": ("list", "]"), "{": ("inline table", " }")}


def _unclosed_bracket(source: SourceMap, span: Span, reason: str, *, at_end: bool) -> Diagnostic | None:
    """The error at the '[' or '{' still open where tomllib stopped, when not closing it is the mistake.

    tomllib says "Unclosed array" where it noticed, often lines later, and "Invalid value" at the next key
    when a list lacks its ']' (``xyz = [1, 2, 3, pitch = 0``): the mistake is where the bracket opened.
    """
    if reason not in ("Unclosed array", "Unclosed inline table", "Invalid value"):
        return None
    text = "\n".join(source.lines)
    stop = source.offset(span.line - 1, span.column - 1)
    opened = _innermost_open_bracket(text, stop)
    if opened is None:
        return None
    if reason == "Invalid value" and not (at_end or (opened[1] == "[" and _KEY_ASSIGNMENT.match(text, stop))):
        return None  # a bad value inside a list that is closed later: the plain TOML error says it
    offset, bracket = opened
    line0 = text.count("\n", 0, offset)
    col0 = offset - (text.rfind("\n", 0, offset) + 1)
    what, closer = _CLOSERS[bracket]
    so_far = text[offset:stop].rstrip().rstrip(",").rstrip()
    example = f": {so_far}{closer}" if "\n" not in so_far and len(so_far) <= 60 else ""
    return Diagnostic.at(
        Span(line0 + 1, col0 + 1, col0 + 2),
        "error",
        "invalid-file",
        f"the {what} opened here with '{bracket}' is never closed",
        f"close it with '{closer.strip()}' after its last value{example}",
    )


def _innermost_open_bracket(text: str, stop: int) -> tuple[int, str] | None:
    """(offset, bracket) of the innermost '[' or '{' of a value still open at ``text[stop]``, if any."""
    stack: list[tuple[int, str]] = []
    in_value = in_header = False
    for token in _BRACKET_TOKEN.finditer(text, 0, stop):
        kind = token.group()
        if kind == "\n":
            in_value = in_value and bool(stack)
            in_header = False
        elif in_header or kind[0] in "#\"'":
            continue
        elif kind == "=":
            in_value = True
        elif kind in "[{":
            if stack or in_value:
                stack.append((token.start(), kind))
            else:
                in_header = True  # [table] or [[array of tables]]
        elif stack:
            stack.pop()
    return stack[-1] if stack else None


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

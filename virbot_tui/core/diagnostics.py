"""Diagnostics: positioned, coded messages about a workspace, in the voice of REFERENCE §10."""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable
from dataclasses import asdict, dataclass
from typing import Literal

from .visible import visible

Severity = Literal["error", "warning"]

CODES = (
    "syntax",
    "missing-semicolon",
    "unknown-command",
    "unknown-approach",
    "unknown-point",
    "gs-too-few-points",
    "unreachable-point",
    "joint-limit",
    "singular",
    "joint-jump",
    "collision",
    "duplicate-point",
    "degenerate-arc",
    "implicit-move",
    "speed-limited",
    "invalid-parameter",
    "invalid-file",
    "not-checked",
)
# Found only by an export (REFERENCE §8), never by checking: a posture the format's target refuses (an error, and
# nothing is written), a tolerance it cannot keep (a warning).
EXPORT_REFUSED, EXPORT_TOLERANCE = "export-refused", "export-tolerance"


@dataclass(frozen=True, slots=True)
class Span:
    """A place in the workspace file: 1-based line, 1-based column, exclusive end column."""

    line: int
    column: int
    end_column: int


@dataclass(frozen=True, slots=True)
class Diagnostic:
    severity: Severity
    code: str
    line: int
    column: int
    end_column: int
    message: str
    hint: str = ""
    # The problems this one causes (a path's joint jump into a point the arm cannot reach, …), folded under it:
    # reported with it, not on their own (the planner's table is validation.CAUSES).
    caused: tuple[Diagnostic, ...] = ()

    def __post_init__(self) -> None:
        # A message quotes the workspace (names, values, stray tokens): its control characters are spelt out
        # here, where every message is made, so that no terminal, problem list or toast receives them raw.
        object.__setattr__(self, "message", visible(self.message))
        object.__setattr__(self, "hint", visible(self.hint))

    @classmethod
    def at(cls, span: Span, severity: Severity, code: str, message: str, hint: str = "") -> Diagnostic:
        return cls(severity, code, span.line, span.column, span.end_column, message, hint)

    @property
    def is_error(self) -> bool:
        return self.severity == "error"

    def head(self, filename: str) -> str:
        """``file:line:col: severity[code]: message``."""
        return f"{visible(filename)}:{self.line}:{self.column}: {self.severity}[{self.code}]: {self.message}"

    def format(self, filename: str) -> str:
        """The head, then indented: the hint, and each problem it causes (``caused: file:line:col: …``)."""
        lines = [self.head(filename)]
        if self.hint:
            lines.append(f"    hint: {self.hint}")
        lines.extend(f"    caused: {caused.head(filename)}" for caused in self.caused)
        return "\n".join(lines)

    def to_dict(self) -> dict:
        return asdict(self)


def did_you_mean(word: str, candidates: Iterable[str], *, case_sensitive: bool = True) -> str | None:
    """The closest candidate to a misspelt ``word``, or None when nothing is close."""
    pool = list(candidates)
    if case_sensitive:
        match = difflib.get_close_matches(word, pool, n=1, cutoff=0.6)
        return match[0] if match else None
    folded = {c.upper(): c for c in pool}
    match = difflib.get_close_matches(word.upper(), list(folded), n=1, cutoff=0.6)
    return folded[match[0]] if match else None


def counted(count: int, noun: str) -> str:
    """``count`` things as a message says them: "1 sample", "2 samples", "1,000 goals"."""
    return f"{count:,} {noun}{'' if count == 1 else 's'}"


# The longest point name; a longer word is shown by its start and its length.
LONGEST_NAME = 64
_SHOWN_START = 24


def shown_name(word: str, quote: str = "'") -> str:
    """A name (or any word of the user's) as a message quotes it: whole, or when it is longer than any point
    name may be, its start and its length, so that a 5 MB word does not make a 5 MB message."""
    if len(word) <= LONGEST_NAME:
        return f"{quote}{word}{quote}"
    return f"{quote}{word[:_SHOWN_START]}…{quote} ({len(word):,} characters)"


def listed_names(names: Iterable[str], limit: int = 8, separator: str = ", ") -> str:
    """Names for a message: the first ``limit``, each shown as ``shown_name`` does, then "…"."""
    listed = list(names)
    shown = separator.join(shown_name(name, quote="") for name in listed[:limit])
    return shown + (f"{separator}…" if len(listed) > limit else "")


def show_value(value: object, _depth: int = 0) -> str:
    """A value as TOML would write it, kept short, for messages (tables and lists nested deeper than a
    message could show are "…")."""
    if _depth > _DEEPEST_SHOWN:
        return "…"
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, float):
        text = "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf") if math.isinf(value) else repr(value)
    elif isinstance(value, int) and value.bit_length() > _LONGEST_INTEGER_BITS:
        text = f"{'a negative' if value < 0 else 'an'} integer of over {_LONGEST_INTEGER_DIGITS} digits"
    elif isinstance(value, str):
        text = f'"{value}"'
    elif isinstance(value, list):
        text = f"[{', '.join(show_value(item, _depth + 1) for item in value[:_LONGEST_SHOWN])}]"
    elif isinstance(value, dict):
        items = list(value.items())[:_LONGEST_SHOWN]
        text = "{ " + ", ".join(f"{shown_name(key, '')} = {show_value(item, _depth + 1)}" for key, item in items) + " }"
    else:
        text = str(value)
    return text if len(text) <= 60 else text[:57] + "..."


# A message shows at most 60 characters of a value: no more items or levels than these can appear in it.
_LONGEST_SHOWN = 30
_DEEPEST_SHOWN = 30
# Python refuses str() of integers above 4300 digits; such a value is shown by its size.
_LONGEST_INTEGER_DIGITS = 4000
_LONGEST_INTEGER_BITS = int(_LONGEST_INTEGER_DIGITS / math.log10(2))


def sort_key(diagnostic: Diagnostic) -> tuple[int, int, int]:
    return (diagnostic.line, diagnostic.column, 0 if diagnostic.is_error else 1)

"""The shape of a workspace's TOML text, bounded before it is parsed.

tomllib's cost grows with a file's shape, not only its size: a dotted key of n parts (``a.a.a…`` or a
``[a.a.…]`` header) takes time and memory quadratic in n (200,000 parts in a 400 KB file filled 24 GB). A
workspace needs three parts (``points.P1.joints``); :func:`key_problem` refuses far more than that at its
place, before tomllib reads the text. Arrays or inline tables nested deeper than Python's recursion make
tomllib raise RecursionError, quickly; :func:`nesting_problem` then says where.

Both look past strings and comments, found by one regular-expression pass, which :func:`key_problem` makes
only when a line has that many dots after a part: an ordinary file costs a count of its dots (tens of ms at
8 MiB, against seconds for tomllib), a hostile one passes linear in its size.
"""

from __future__ import annotations

import re
import string
from collections.abc import Iterator

import numpy as np

from ..diagnostics import Diagnostic, Span

# Far beyond what a workspace needs (three), far within what tomllib reads in linear time.
MOST_KEY_PARTS = 32
# Nesting that tomllib reads whatever the stack it is called from (the app's is some 100 frames): not
# blamed for a RecursionError.
BLAMELESS_NESTING = 32

_QUOTED_PART = r""""(?:[^"\\\n]|\\.)*+"|'[^'\n]*+'"""
# Strings and comments, as one group for re.split: what they hold is no structure. An unterminated string is
# left to tomllib to place; nothing after it on its line counts here.
_SKIPPED = re.compile(
    r'''("""(?:[^"\\]++|\\[\s\S]|"(?!""))*+"{3,5}'''
    r"|'''[\s\S]*?'{3,5}"
    rf"|{_QUOTED_PART}"
    r"|[\"'][^\n]*+"
    r"|\#[^\n]*+)"
)
# (256,) bool by code point: what a dotted key's dot can follow (a bare part's last character, a quote, a blank)
_AFTER_PART = np.zeros(256, dtype=bool)
_AFTER_PART[np.frombuffer(f"{string.ascii_letters}{string.digits}_-\"' \t".encode(), dtype=np.uint8)] = True
# A dotted run of more parts than allowed, from a key's start (possessive: linear, whatever follows).
_DOTTED = re.compile(
    rf"(?<![A-Za-z0-9_\-])(?:(?:[A-Za-z0-9_\-]++|{_QUOTED_PART})[ \t]*+\.[ \t]*+){{{MOST_KEY_PARTS},}}"
)


def key_problem(text: str) -> Diagnostic | None:
    """The first dotted key (or table header) of ``text`` with more than MOST_KEY_PARTS parts, as an
    ``invalid-file`` error there; None when there is none."""
    spans = None
    for at, length in _dotted_runs(text):
        starts, ends = spans = spans or _skipped_spans(text)
        # A real key starts outside strings and comments, or at the quote of its first, quoted, part.
        within = np.searchsorted(starts, at, side="right") - 1
        if within < 0 or at >= ends[within] or (starts[within] == at and text[at] != "#"):
            return _at(
                text,
                at,
                length,
                f"a dotted key of more than {MOST_KEY_PARTS} parts",
                "a workspace's keys have at most three parts, as points.P1.joints",
            )
    return None


def nesting_problem(text: str) -> Diagnostic | None:
    """Where ``text`` nests arrays or inline tables deepest, outside strings and comments, as an
    ``invalid-file`` error there, for tomllib's RecursionError; None when it nests no more than
    BLAMELESS_NESTING (the recursion ran out for another reason)."""
    starts, ends = _skipped_spans(text)
    codes = _codes(text)
    # (len(text),) bool: outside every string and comment
    outside = np.cumsum(np.bincount(starts, minlength=len(text)) - np.bincount(ends, minlength=len(text) + 1)[:-1]) == 0
    opens = ((codes == ord("[")) | (codes == ord("{"))) & outside
    closes = ((codes == ord("]")) | (codes == ord("}"))) & outside
    walk = np.cumsum(opens, dtype=np.int64) - np.cumsum(closes, dtype=np.int64)
    # the depth never goes below 0: a stray closer does not hide the levels opened after it
    depth = walk - np.minimum(np.minimum.accumulate(walk), 0)
    deepest = int(np.argmax(depth)) if len(depth) else 0
    if not len(depth) or depth[deepest] <= BLAMELESS_NESTING:
        return None
    return _at(
        text,
        deepest,
        1,
        f"arrays or tables nested {depth[deepest]:,} deep here: too deep to read",
        "a workspace nests at most three levels: [[obstacles]], then min = [x, y, z]",
    )


def _codes(text: str) -> np.ndarray:
    """``(len(text),)`` the text's code points: bytes when it is ASCII (a quarter of the memory to go through)."""
    if text.isascii():
        return np.frombuffer(text.encode("ascii"), dtype=np.uint8)
    return np.frombuffer(text.encode("utf-32-le", "surrogatepass"), dtype="<u4")


def _skipped_spans(text: str) -> tuple[np.ndarray, np.ndarray]:
    """``(n,)`` and ``(n,)`` int64: the start and end offsets of the strings and comments of ``text``, in order.
    re.split makes them in C, a string a piece, where a match object each would cost ten times more."""
    pieces = _SKIPPED.split(text)  # outside, skipped, outside, …, outside
    offsets = np.zeros(len(pieces) + 1, dtype=np.int64)
    np.cumsum(np.fromiter(map(len, pieces), dtype=np.int64, count=len(pieces)), out=offsets[1:])
    return offsets[1:-1:2], offsets[2::2]


def _dotted_runs(text: str) -> Iterator[tuple[int, int]]:
    """(offset, length) of each run of more than MOST_KEY_PARTS dotted parts, in strings and comments too:
    looked for only on the lines with that many dots after a part (a key never spans lines)."""
    codes = _codes(text)
    # a dot after a part's last character, a quote or a blank: not a run of dots, nor much else but keys
    before = np.minimum(codes[:-1], 255)
    dots = np.flatnonzero((codes[1:] == ord(".")) & _AFTER_PART[before]) + 1
    if len(dots) < MOST_KEY_PARTS:
        return
    line_ends = np.flatnonzero(codes == ord("\n"))
    lines, counts = np.unique(np.searchsorted(line_ends, dots), return_counts=True)
    for line in lines[counts >= MOST_KEY_PARTS].tolist():
        first = int(line_ends[line - 1]) + 1 if line > 0 else 0
        stop = int(line_ends[line]) if line < len(line_ends) else len(text)
        for match in _DOTTED.finditer(text, first, stop):
            yield match.start(), len(match.group())


def _at(text: str, offset: int, length: int, message: str, hint: str) -> Diagnostic:
    line_start = text.rfind("\n", 0, offset) + 1
    column = offset - line_start + 1
    span = Span(text.count("\n", 0, offset) + 1, column, column + max(1, min(length, 80)))
    return Diagnostic.at(span, "error", "invalid-file", message, hint)

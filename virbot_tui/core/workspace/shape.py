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
    firsts, stops = _dotted_lines(text)
    if not len(firsts):
        return None
    starts, ends = _skipped_spans(text)
    # a line wholly inside one string or comment holds no key
    within = np.searchsorted(starts, firsts, side="right") - 1
    covered = (within >= 0) & (ends[np.maximum(within, 0)] >= stops)
    for first, stop in zip(firsts[~covered].tolist(), stops[~covered].tolist(), strict=True):
        for match in _DOTTED.finditer(text, first, stop):
            at = match.start()
            # A real key starts outside strings and comments, or at the quote of its first, quoted, part.
            span = int(np.searchsorted(starts, at, side="right")) - 1
            if span < 0 or at >= ends[span] or (starts[span] == at and text[at] != "#"):
                return _at(
                    text,
                    at,
                    len(match.group()),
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


def _dotted_lines(text: str) -> tuple[np.ndarray, np.ndarray]:
    """``(n,)`` and ``(n,)`` int64: the first offset and the end of each line with more than MOST_KEY_PARTS
    dots after a part, in strings and comments too (a key never spans lines)."""
    codes = _codes(text)
    # a dot after a part's last character, a quote or a blank: not a run of dots, nor much else but keys
    dots = np.flatnonzero((codes[1:] == ord(".")) & _AFTER_PART[np.minimum(codes[:-1], 255)]) + 1
    if len(dots) < MOST_KEY_PARTS:
        return np.empty(0, np.int64), np.empty(0, np.int64)
    line_ends = np.append(np.flatnonzero(codes == ord("\n")), len(text))
    lines, counts = np.unique(np.searchsorted(line_ends, dots), return_counts=True)
    lines = lines[counts >= MOST_KEY_PARTS]
    firsts = np.where(lines > 0, line_ends[np.maximum(lines - 1, 0)] + 1, 0)
    return firsts, line_ends[lines]


def _at(text: str, offset: int, length: int, message: str, hint: str) -> Diagnostic:
    line_start = text.rfind("\n", 0, offset) + 1
    column = offset - line_start + 1
    span = Span(text.count("\n", 0, offset) + 1, column, column + max(1, min(length, 80)))
    return Diagnostic.at(span, "error", "invalid-file", message, hint)

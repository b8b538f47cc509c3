"""What the editor and a rename read from a program's parse: highlighting spans, and a point renamed where it
is used as a point (not where the same word is a comment, an approach or a keyword)."""

from __future__ import annotations

import bisect

from .language import HighlightKind, Parser

_LEXICAL_KIND: dict[str, HighlightKind] = {
    "word": "point",
    "number": "error",  # a number is a value only where a statement takes one
    "malformed": "error",
    "stray": "error",
    "semicolon": "punctuation",
    "comment": "comment",
}


def tokenize_for_highlight(text: str) -> list[tuple[int, int, int, HighlightKind]]:
    """``(line0, start_col0, end_col0, kind)`` for each token, 0-based, for syntax highlighting.

    Lines are split like ``str.splitlines`` (as Textual's TextArea does); a token that runs over one of the
    rarer line breaks it knows (form feed, U+2028, ...) is clipped to its first line.
    """
    parser = Parser(text, 1, 1, None)
    parser.parse()
    line_starts = [0]
    for line in text.splitlines(keepends=True):
        line_starts.append(line_starts[-1] + len(line))
    highlights: list[tuple[int, int, int, HighlightKind]] = []
    for token in parser.tokens:
        kind = parser.roles.get(token.offset, _LEXICAL_KIND[token.kind])
        line0 = bisect.bisect_right(line_starts, token.offset) - 1
        start = token.offset - line_starts[line0]
        line_end = line_starts[line0 + 1] if line0 + 1 < len(line_starts) else len(text)
        end = min(token.offset + len(token.text), line_end) - line_starts[line0]
        highlights.append((line0, start, end, kind))
    return highlights


def rename_point_in_program(text: str, old: str, new: str) -> str:
    """``text`` with every use of point ``old`` as a point renamed to ``new``; comments are left alone."""
    parser = Parser(text, 1, 1, None)
    parser.parse()
    pieces: list[str] = []
    copied_to = 0
    for token in parser.significant:
        if token.text == old and parser.roles.get(token.offset, _LEXICAL_KIND[token.kind]) == "point":
            pieces += [text[copied_to : token.offset], new]
            copied_to = token.offset + len(old)
    pieces.append(text[copied_to:])
    return "".join(pieces)

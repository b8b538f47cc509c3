"""Where one text differs from another, as replacements made at their places (Textual-free).

The program editor takes a change made elsewhere (a rename, an undo of a workspace edit) as these edits rather
than by loading the new text: the cursor stays where it was in the text around them, and the editor's own
undo history stays true (a reload would start it afresh).
"""

from __future__ import annotations

from dataclasses import dataclass
from difflib import SequenceMatcher

Location = tuple[int, int]  # (row, column) in a text's lines, 0-based
LINE_DIFFED = 400  # a longer changed line is taken as one replacement between its common ends
MOST_PLACES = 500  # beyond this many places, one replacement between the texts' common ends


@dataclass(frozen=True)
class Replacement:
    """Put ``text`` in place of the old text from ``start`` to ``end``."""

    start: Location
    end: Location
    text: str


def replacements(old: str, new: str) -> list[Replacement]:
    """The edits that make ``old`` into ``new``, top to bottom, each at a location of ``old``: applied from the
    last to the first, each one's locations are still those of ``old``."""
    if old == new:
        return []
    old_lines, new_lines = old.split("\n"), new.split("\n")
    places: list[Replacement] = []
    opcodes = SequenceMatcher(None, old_lines, new_lines, autojunk=False).get_opcodes()
    for tag, i1, i2, j1, j2 in opcodes:
        if tag == "equal":
            continue
        if tag == "replace" and i2 - i1 == j2 - j1:
            for k in range(i2 - i1):
                places += _within_line(i1 + k, old_lines[i1 + k], new_lines[j1 + k])
        else:
            places.append(_lines_replaced(old_lines, new_lines[j1:j2], i1, i2))
    if len(places) > MOST_PLACES:
        return [_between_common_ends(old, new)]
    return places


def _within_line(row: int, old: str, new: str) -> list[Replacement]:
    if len(old) > LINE_DIFFED or len(new) > LINE_DIFFED:
        start, end, text = _common_ends(old, new)
        return [Replacement((row, start), (row, end), text)]
    opcodes = SequenceMatcher(None, old, new, autojunk=False).get_opcodes()
    return [Replacement((row, i1), (row, i2), new[j1:j2]) for tag, i1, i2, j1, j2 in opcodes if tag != "equal"]


def _lines_replaced(old_lines: list[str], lines: list[str], first: int, stop: int) -> Replacement:
    """Old lines ``first`` … ``stop - 1`` (maybe none) replaced by ``lines`` (maybe none)."""
    if stop < len(old_lines):  # lines with their line ends, before a line that stays
        return Replacement((first, 0), (stop, 0), "".join(f"{line}\n" for line in lines))
    if first > 0:  # at the end of the text: the line ends before them
        start = (first - 1, len(old_lines[first - 1]))
        end = (stop - 1, len(old_lines[stop - 1])) if stop > first else start
        return Replacement(start, end, "".join(f"\n{line}" for line in lines))
    return Replacement((0, 0), (stop - 1, len(old_lines[stop - 1])), "\n".join(lines))


def _common_ends(old: str, new: str) -> tuple[int, int, str]:
    """The span of ``old`` between what it shares with ``new`` at both ends, and what ``new`` has there."""
    shortest = min(len(old), len(new))
    prefix = 0
    while prefix < shortest and old[prefix] == new[prefix]:
        prefix += 1
    suffix = 0
    while suffix < shortest - prefix and old[-1 - suffix] == new[-1 - suffix]:
        suffix += 1
    return prefix, len(old) - suffix, new[prefix : len(new) - suffix]


def _between_common_ends(old: str, new: str) -> Replacement:
    start, end, text = _common_ends(old, new)
    return Replacement(_location(old, start), _location(old, end), text)


def _location(text: str, offset: int) -> Location:
    row = text.count("\n", 0, offset)
    return row, offset - (text.rfind("\n", 0, offset) + 1)

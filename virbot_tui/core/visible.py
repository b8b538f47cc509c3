"""Text from outside (a workspace, a file name) made safe to print, show or write into generated files.

A point name, a comment or a file name may hold an escape sequence (ESC, BEL, CSI), a line break that a
format reads as one (CR, VT, FF, NEL, U+2028, U+2029) or an invisible bidi override. Shown raw, they drive
the user's terminal; written raw into a comment of a generated script or YAML file, they end the comment and
become code. ``visible`` spells every such character out as Python does (``\\x1b``, ``\\u2028``), so what
reaches a terminal or a generated file is the text a person can read, and nothing more.
"""

from __future__ import annotations

import unicodedata

__all__ = ["ShownLines", "hidden_characters", "visible", "visible_in_place", "visible_lines"]

# Control characters, format characters (bidi overrides, zero-width joiners), line and paragraph separators,
# surrogates, private-use and unassigned code points: nothing a person can see or a format can take raw.
_HIDDEN_CATEGORIES = frozenset({"Cc", "Cf", "Zl", "Zp", "Cs", "Co", "Cn"})


_SHORT_ESCAPES = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}


def _spelled(character: str) -> str:
    if character in _SHORT_ESCAPES:
        return _SHORT_ESCAPES[character]
    code = ord(character)
    if 0xDC80 <= code <= 0xDCFF:  # a byte of a file name that is not UTF-8 (os.fsdecode): spelt as that byte
        code -= 0xDC00
    if code < 0x100:
        return f"\\x{code:02x}"
    if code < 0x10000:
        return f"\\u{code:04x}"
    return f"\\U{code:08x}"


def _shown(character: str) -> str:
    if character.isprintable() or unicodedata.category(character) not in _HIDDEN_CATEGORIES:
        return character
    return _spelled(character)


def visible(text: str) -> str:
    """``text`` with every control, format or line-breaking character spelt out (``\\x1b``, ``\\n``).

    The result is one line of printable text: safe in a terminal message, a table cell or a comment of a
    generated file. A backslash is kept as it is, so ``visible`` is for showing, not for round trips.
    """
    if text.isprintable():
        return text
    return "".join(map(_shown, text))


def visible_lines(text: str) -> str:
    """As ``visible``, but ``\\n`` and ``\\t`` stay: for a text shown over several lines (a program)."""
    if text.isprintable():
        return text
    return "\n".join("\t".join(visible(part) for part in line.split("\t")) for line in text.split("\n"))


class ShownLines(str):
    """A message of several lines, each made ``visible``: its line breaks are the message's own, and a shower
    that spells out everything else keeps them (``ShownLines.of(["3 points cannot be reached:", reason])``)."""

    @classmethod
    def of(cls, lines: list[str]) -> ShownLines:
        return cls("\n".join(map(visible, lines)))


# The Unicode "control pictures": one printable symbol for each C0 control (␛ for ESC) and for DEL.
_CONTROL_PICTURES = {code: chr(0x2400 + code) for code in range(0x20)} | {0x7F: "\u2421"}
_OTHER_HIDDEN = "\ufffd"  # any other hidden character: the replacement character �


def hidden_characters(text: str) -> list[int]:
    """The positions in ``text`` of the characters ``visible`` spells out (new lines and tabs count)."""
    if text.isprintable():
        return []
    return [index for index, character in enumerate(text) if _shown(character) != character]


def visible_in_place(text: str) -> str:
    """``text`` with each hidden character replaced by one visible one (``␛`` for ESC, ``�`` beyond the
    control characters), so every other character keeps its position: for a text being edited (the
    program editor), whose cursor and styles are at character positions of the text itself."""
    positions = hidden_characters(text)
    if not positions:
        return text
    characters = list(text)
    for index in positions:
        characters[index] = _CONTROL_PICTURES.get(ord(characters[index]), _OTHER_HIDDEN)
    return "".join(characters)

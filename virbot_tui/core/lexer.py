"""The lexemes of the program language (REFERENCE §3): words, numbers, ``;``, comments, and what is none of them.

Command keywords (``GS``, ``GP``, ``GC``, ``HOME``, ``OPEN``, ``CLOSE``, ``SPEED``, ``WAIT``, any case) are
reserved: a word that is one starts a statement.
"""

from __future__ import annotations

import re
from typing import Literal, NamedTuple

KEYWORDS: tuple[str, ...] = ("GS", "GP", "GC", "HOME", "OPEN", "CLOSE", "SPEED", "WAIT")

# Within a line, every character that is not white space starts exactly one lexeme, so the lexemes and the
# white space between them tile the line. A token costs about a microsecond (a program can have a million):
# the lexemes come from one findall a line, their kinds from a look-up by text (a program repeats its words).
_LEXEME = re.compile(r"[\w.+\-]+|;|#.*|[^\s\w.+\-;#]+")
_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")
_NUMBER = re.compile(r"[+\-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+\-]?[0-9]+)?\Z")
_COMMAND_KEYWORDS = frozenset(KEYWORDS)

TokenKind = Literal["word", "number", "malformed", "stray", "semicolon", "comment"]


class Token(NamedTuple):
    kind: TokenKind
    text: str
    offset: int  # in the program text
    line0: int  # 0-based line in the program text
    col0: int  # 0-based column in that line
    is_command: bool  # a command keyword (a word), which starts a statement


_new_token = tuple.__new__  # a NamedTuple's own constructor costs three times as much


def _kind_of(lexeme: str) -> tuple[TokenKind, bool]:
    """A lexeme's kind, and whether it is a command keyword."""
    first = lexeme[0]
    if first == ";":
        return "semicolon", False
    if first == "#":
        return "comment", False
    if not (first.isalnum() or first in "_.+-"):
        return "stray", False
    if _NAME.match(lexeme):
        return "word", lexeme.upper() in _COMMAND_KEYWORDS
    return ("number" if _NUMBER.match(lexeme) else "malformed"), False


def tokenize(text: str) -> list[Token]:
    """Comments and significant tokens, line by line; white space only moves the position along."""
    tokens: list[Token] = []
    kinds: dict[str, tuple[TokenKind, bool]] = {}
    line_start = 0
    for line0, line in enumerate(text.split("\n")):
        col0 = 0
        for lexeme in _LEXEME.findall(line):
            col0 = line.find(lexeme, col0)  # only white space lies between two lexemes
            kind = kinds.get(lexeme) or kinds.setdefault(lexeme, _kind_of(lexeme))
            tokens.append(_new_token(Token, (kind[0], lexeme, line_start + col0, line0, col0, kind[1])))
            col0 += len(lexeme)
        line_start += len(line) + 1
    return tokens


__all__ = ["KEYWORDS", "Token", "TokenKind", "tokenize"]

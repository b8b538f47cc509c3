"""The words of a statement after its command (REFERENCE §3): its approach and its points, each given its
role for highlighting, and every mistake in them reported where it is; a part of ``language``'s parser.

An approach word (``FRONT``, ``UP``, ``BACK``, ``FIXED``, ``FREE``, any case) is read as the approach where one
goes (right after GS, and optionally after GP or GC) and refused where a point goes; a point is a name,
checked against the workspace's points when they are known.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .diagnostics import Span, did_you_mean, listed_names, shown_name
from .lexer import Token
from .statements import APPROACH_NAMES, Approach, PointRef

if TYPE_CHECKING:
    from collections.abc import Collection

    from .language import HighlightKind

UNKNOWN_POINT_NAMES_SHOWN = 8

_EXPECTED_APPROACHES = "FRONT, UP, BACK, FIXED or FREE"
_APPROACH_HINT = (
    "FRONT (pitch 0°), UP (from above, pointing down), BACK (pitch 180°), "
    "FIXED (keep the arm's pitch and roll) or FREE (the points' own pitch and roll)"
)

APPROACHES = {approach.value: approach for approach in Approach}


def describe_misplaced(token: Token) -> str:
    if token.kind == "number":
        return f"number {shown_name(token.text, quote='')}"
    return shown_name(token.text)


class StatementWords:
    """The reading of approaches and point names, a part of :class:`~.language.Parser`: it reports through
    its ``report``, places through its ``span_of`` and keeps each token's role in its ``roles``."""

    roles: dict[int, HighlightKind]
    known: frozenset[str] | None
    known_points: Collection[str] | None

    def _reads_as_point(self, token: Token) -> bool:
        """A word after GS that is a point rather than a misspelt approach (approach names have no digits)."""
        if token.kind != "word" or did_you_mean(token.text, APPROACH_NAMES, case_sensitive=False):
            return False
        if self.known is not None:
            return token.text in self.known
        return any(character.isdigit() for character in token.text)

    def gs_approach(self, token: Token) -> Approach | None:
        approach = APPROACHES.get(token.text.upper()) if token.kind == "word" else None
        if approach is not None:
            self.roles[token.offset] = "approach"
            return approach
        self.roles[token.offset] = "error"
        span = self.span_of(token)
        if token.kind != "word":
            self.report(
                span,
                "syntax",
                f"expected an approach after GS, got {describe_misplaced(token)}",
                f"write the approach right after GS: {_APPROACH_HINT}",
            )
        elif self._reads_as_point(token):
            self.roles[token.offset] = "point"
            self.report(
                span,
                "unknown-approach",
                f"GS needs an approach before its points, got point {shown_name(token.text)}; "
                f"expected {_EXPECTED_APPROACHES}",
                f"write for example 'GS FRONT {shown_name(token.text, quote='')} …;': {_APPROACH_HINT}",
            )
        else:
            self.report_unknown_approach(token)
        return None

    def report_unknown_approach(self, token: Token) -> None:
        self.roles[token.offset] = "error"
        message = f"unknown approach {shown_name(token.text)}; expected {_EXPECTED_APPROACHES}"
        suggestion = did_you_mean(token.text, APPROACH_NAMES, case_sensitive=False)
        if suggestion:
            message += f" (did you mean {suggestion}?)"
        self.report(self.span_of(token), "unknown-approach", message, _APPROACH_HINT)

    def optional_approach(self, arguments: list[Token], points: int) -> tuple[Approach | None, list[Token], bool]:
        """A leading approach of GP or GC (an approach word, which cannot name a point, or a misspelt one
        followed by more than ``points`` words): (approach, the point tokens, False when the leading word was
        reported as a misspelt approach)."""
        first = arguments[0] if arguments else None
        if first is None or first.kind != "word":
            return None, arguments, True
        approach = APPROACHES.get(first.text.upper())
        if approach is not None:
            self.roles[first.offset] = "approach"
            return approach, arguments[1:], True
        if (
            len(arguments) > points
            and arguments[1].kind == "word"
            and not (self.known is not None and first.text in self.known)
            and did_you_mean(first.text, APPROACH_NAMES, case_sensitive=False)
        ):
            self.report_unknown_approach(first)
            return None, arguments[1:], False
        return None, arguments, True

    def point_refs(self, tokens: list[Token], command: str) -> list[PointRef] | None:
        """The point references among ``tokens`` of a ``command``, or None when one of them is an error."""
        refs: list[PointRef] = []
        failed = False
        for token in tokens:
            span = self.span_of(token)
            if token.kind != "word" or token.text.upper() in APPROACHES:
                self.roles[token.offset] = "error"
                self.report_misplaced(token, span, command)
                failed = True
                continue
            self.roles.setdefault(token.offset, "point")
            if self.known is not None and token.text not in self.known:
                self.report_unknown_point(token, span)
                failed = True
                continue
            refs.append(PointRef(token.text, span))
        return None if failed else refs

    def report_misplaced(self, token: Token, span: Span, command: str) -> None:
        if token.kind == "word":  # an approach word, reserved
            message = f"{shown_name(token.text)} is an approach, not a point name"
            hint = f"write the approach once, right after {command}; {_EXPECTED_APPROACHES} cannot name a point"
        elif token.kind == "number":
            message = f"expected a point name, got number {shown_name(token.text, quote='')}"
            hint = "refer to a taught point by its name, e.g. P1"
        elif token.kind == "malformed":
            message = f"{shown_name(token.text)} is not a point name"
            hint = "a point name is a letter, then letters, digits or '_'"
            if not token.text.isascii():  # é is a letter to a student, not to the file format
                hint = "a point name is a letter A–Z or a–z, then such letters, digits 0–9 or '_'"
        else:
            message = f"unexpected {shown_name(token.text)}"
            hint = "separate point names with spaces and end the statement with ';'"
        self.report(span, "syntax", message, hint)

    def report_unknown_point(self, token: Token, span: Span) -> None:
        assert self.known_points is not None
        message = f"unknown point {shown_name(token.text)}; {self._known_points_summary()}"
        suggestion = did_you_mean(token.text, self.known_points, case_sensitive=False)
        if suggestion:
            message += f" (did you mean {suggestion}?)"
        hint = f"teach a point named {shown_name(token.text, quote='')} or correct the name"
        self.report(span, "unknown-point", message, hint)

    def _known_points_summary(self) -> str:
        if self._known_summary is None:
            assert self.known_points is not None
            names = list(self.known_points)
            if isinstance(self.known_points, (set, frozenset)):
                names.sort()
            if not names:
                self._known_summary = "the workspace defines no points"
            else:
                self._known_summary = f"the workspace defines {listed_names(names, UNKNOWN_POINT_NAMES_SHOWN)}"
        return self._known_summary

"""The program language of REFERENCE §3 and §7: ``GS``, ``GP``, ``GC``, ``HOME``, ``OPEN``, ``CLOSE``, ``SPEED`` and
``WAIT`` statements.

``parse_program`` never raises and never stops at the first problem: it reports every problem it finds as a
positioned :class:`Diagnostic` and returns only the statements that parsed without an error, so the planner
sees valid statements only.

Positions are those of the workspace file: the program text's first line is file line ``first_line`` and its
first character is at file column ``first_column`` (only the first line is shifted). Lines are separated by
``\\n``. For every diagnostic, with ``L`` the number of characters of its file line up to the end of the
program text on that line: ``first_line <= line <= first_line + text.count("\\n")`` and
``1 <= column < end_column <= L + 2`` (``L + 1`` is "just after the last character", where a missing ``;``
is reported).

Command keywords (``GS``, ``GP``, ``GC``, ``HOME``, ``OPEN``, ``CLOSE``, ``SPEED``, ``WAIT``, any case) are
reserved: wherever one appears it starts a new statement. Approach keywords (``FRONT``, ``UP``, ``BACK``,
``FIXED``, ``FREE``, any case) are reserved too: one right after GP or GC is the approach, one where a point
goes is refused (``statement_words`` reads both). Neither can name a point
(``workspace.place_checks.point_name_problem``).
"""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import dataclass, field
from typing import Literal

from .diagnostics import Diagnostic, Severity, Span, did_you_mean, listed_names, shown_name, sort_key
from .lexer import KEYWORDS, Token, tokenize
from .parameters import PARAMETERS, WAIT_SECONDS, ParameterRule
from .statement_words import APPROACHES, StatementWords, describe_misplaced
from .statements import GoCircular, GoPosition, GoSmooth, Gripper, Home, SetSpeed, Statement, Wait

MIN_GS_POINTS = 4
# The most statements a program may have; beyond, parsing stops with an error (see 'Limits' in docs/CHOICES.md).
MAX_STATEMENTS = 200_000

HighlightKind = Literal["command", "approach", "point", "number", "comment", "punctuation", "error"]

_EXPECTED_COMMANDS = f"{', '.join(KEYWORDS[:-1])} or {KEYWORDS[-1]}"
# The value each statement with one takes: what it is, its unit, the range it is checked against, an example.
_VALUES: dict[str, tuple[str, str, str, ParameterRule, str]] = {
    "SPEED": ("a TCP speed in mm/s", "the speed", "mm/s", PARAMETERS["speed"], "SPEED 50;"),
    "WAIT": ("a time in seconds", "the time", "s", WAIT_SECONDS, "WAIT 1.5;"),
}


@dataclass
class Parser(StatementWords):
    """One program's parse: its statements, diagnostics and the role of each token (used by highlighting)."""

    text: str
    first_line: int
    first_column: int
    known_points: Collection[str] | None
    statements: list[Statement] = field(default_factory=list)
    diagnostics: list[Diagnostic] = field(default_factory=list)
    # Token offset -> highlight kind, for the tokens whose role only the parser knows.
    roles: dict[int, HighlightKind] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.tokens = tokenize(self.text)
        self.significant = [token for token in self.tokens if token.kind != "comment"]
        self.known = frozenset(self.known_points) if self.known_points is not None else None
        self._known_summary: str | None = None
        self.error_count = 0
        self.command_count = 0

    # -- positions ---------------------------------------------------------------------------------

    def _column(self, line0: int, col0: int) -> int:
        return col0 + (self.first_column if line0 == 0 else 1)

    def span_of(self, first: Token, last: Token | None = None) -> Span:
        """From ``first`` through ``last`` (or through ``first``), clipped to ``first``'s line."""
        last = first if last is None or last.line0 != first.line0 else last
        shift = self.first_column if first.line0 == 0 else 1  # _column's, for the one line (twice a statement)
        return Span(self.first_line + first.line0, first.col0 + shift, last.col0 + len(last.text) + shift)

    def span_after(self, token: Token) -> Span:
        column = self._column(token.line0, token.col0 + len(token.text))
        return Span(self.first_line + token.line0, column, column + 1)

    def report(self, span: Span, code: str, message: str, hint: str, severity: Severity = "error") -> None:
        self.diagnostics.append(Diagnostic.at(span, severity, code, message, hint))
        self.error_count += severity == "error"

    # -- the program ---------------------------------------------------------------------------------

    def parse(self) -> None:
        tokens = self.significant
        index = 0
        while index < len(tokens):
            token = tokens[index]
            if token.is_command and self.command_count == MAX_STATEMENTS:
                self.too_many_statements(token)
                break
            if token.is_command:
                self.command_count += 1
                index = self.statement(index)
            elif token.kind == "semicolon":
                self.roles[token.offset] = "error"
                self.report(
                    self.span_of(token),
                    "syntax",
                    "empty statement: ';' with no command before it",
                    "remove the extra ';'",
                    severity="warning",
                )
                index += 1
            else:
                self.not_a_command(token)
                index = self.skip_to_next_statement(index + 1)
        self.diagnostics.sort(key=sort_key)

    def too_many_statements(self, token: Token) -> None:
        """Stop at the statement past the limit, with nothing to plan: a partial program would mislead."""
        self.report(
            self.span_of(token),
            "syntax",
            f"the program has more than {MAX_STATEMENTS:,} statements, the most virbot plans; this is the first "
            "one past that",
            "split the program over several workspaces",
        )
        self.statements.clear()

    def not_a_command(self, token: Token) -> None:
        self.roles[token.offset] = "error"
        span = self.span_of(token)
        if token.kind != "word":
            self.report(
                span,
                "syntax",
                f"expected a command ({_EXPECTED_COMMANDS}), got {describe_misplaced(token)}",
                f"every statement starts with {_EXPECTED_COMMANDS} and ends with ';'",
            )
            return
        suggestion = did_you_mean(token.text, KEYWORDS, case_sensitive=False)
        message = f"unknown command {shown_name(token.text)}; expected {_EXPECTED_COMMANDS}"
        if suggestion:
            message += f" (did you mean {suggestion}?)"
        if self.known is not None and token.text in self.known:
            point = shown_name(token.text, quote="")
            hint = f"{shown_name(token.text)} is a point; to move to it write 'GP {point};'"
        else:
            hint = f"every statement starts with {_EXPECTED_COMMANDS} and ends with ';'"
        self.report(span, "unknown-command", message, hint)

    def skip_to_next_statement(self, index: int) -> int:
        tokens = self.significant
        while index < len(tokens):
            token = tokens[index]
            if token.kind == "semicolon":
                return index + 1
            if token.is_command:
                return index
            index += 1
        return index

    def statement(self, index: int) -> int:
        """Parse the statement whose keyword is at ``index``; return the index after it."""
        tokens = self.significant
        keyword = tokens[index]
        self.roles[keyword.offset] = "command"
        end = index + 1
        while end < len(tokens) and tokens[end].kind != "semicolon" and not tokens[end].is_command:
            end += 1
        arguments = tokens[index + 1 : end]
        terminated = end < len(tokens) and tokens[end].kind == "semicolon"
        last = tokens[end] if terminated else (arguments[-1] if arguments else keyword)
        span = self.span_of(keyword, self._last_on_line(keyword, arguments, last))

        errors_before = self.error_count
        command = keyword.text.upper()
        built: Statement | None
        if command == "GS":
            built = self.go_smooth(keyword, arguments, span)
        elif command == "GP":
            built = self.go_position(keyword, arguments, span)
        elif command in _VALUES:
            built = self.with_value(keyword, arguments, span)
        elif command == "GC":
            built = self.go_circular(keyword, arguments, span)
        else:
            built = self.no_arguments(command, arguments, span)
        if not terminated:
            self.report(
                self.span_after(last),
                "missing-semicolon",
                f"missing ';' after {command} statement",
                "end every statement with ';'",
            )
        if built is not None and self.error_count == errors_before:
            self.statements.append(built)
        return end + 1 if terminated else end

    @staticmethod
    def _last_on_line(keyword: Token, arguments: list[Token], last: Token) -> Token:
        if last.line0 == keyword.line0:
            return last
        on_keyword_line = [token for token in arguments if token.line0 == keyword.line0]
        return on_keyword_line[-1] if on_keyword_line else keyword

    # -- statements --------------------------------------------------------------------------------

    def no_arguments(self, command: str, arguments: list[Token], span: Span) -> Statement | None:
        if arguments:
            for token in arguments:
                self.roles[token.offset] = "error"
            self.report(
                self.span_of(arguments[0]),
                "syntax",
                f"{command} takes no arguments, got {describe_misplaced(arguments[0])}",
                f"write '{command};'",
            )
            return None
        if command == "HOME":
            return Home(span)
        return Gripper(open=command == "OPEN", span=span)

    def with_value(self, keyword: Token, arguments: list[Token], span: Span) -> SetSpeed | Wait | None:
        """``SPEED <mm/s>;`` or ``WAIT <seconds>;``: one number, within its range."""
        command = keyword.text.upper()
        what, noun, unit, rule, example = _VALUES[command]
        if not arguments:  # where the number is missing
            self.report(self.span_after(keyword), "syntax", f"{command} needs {what}", f"write for example '{example}'")
            return None
        token, extra = arguments[0], arguments[1:]
        for other in extra:
            self.roles[other.offset] = "error"
        if extra:
            listed = listed_names((t.text for t in arguments), separator=" ")
            self.report(
                self.span_of(extra[0], extra[-1]),
                "syntax",
                f"{command} takes one value, got {len(arguments)} ({listed})",
                f"write for example '{example}'",
            )
        if token.kind != "number":
            self.roles[token.offset] = "error"
            self.report(
                self.span_of(token),
                "syntax",
                f"{command} needs {what}, got {describe_misplaced(token)}",
                f"write for example '{example}'",
            )
            return None
        self.roles[token.offset] = "number"
        value = float(token.text)
        try:
            value = rule.check(value)
        except ValueError:
            self.roles[token.offset] = "error"
            self.report(
                self.span_of(token),
                "invalid-parameter",
                f"{command} {shown_name(token.text, quote='')}: {noun} must be {rule.expectation} {unit}",
                f"write for example '{example}'",
            )
            return None
        if extra:
            return None
        return SetSpeed(value, span) if command == "SPEED" else Wait(value, span)

    def go_smooth(self, keyword: Token, arguments: list[Token], span: Span) -> GoSmooth | None:
        if not arguments:
            self.report(
                self.span_after(keyword),
                "syntax",
                f"GS needs an approach and at least {MIN_GS_POINTS} control points",
                "write for example 'GS FRONT P1 P2 P3 P4;'",
            )
            return None
        approach_token, point_tokens = arguments[0], arguments[1:]
        approach = self.gs_approach(approach_token)
        if approach is None and self._reads_as_point(approach_token):
            point_tokens = arguments  # the approach was left out: count its word as the first point
        points = self.point_refs(point_tokens, "GS")
        names = [token.text for token in point_tokens if token.kind == "word"]
        written = [token for token in point_tokens if token.kind != "stray"]
        if approach is not None and not point_tokens:  # where the points are missing
            self.report(
                self.span_after(approach_token),
                "gs-too-few-points",
                f"GS {approach_token.text} needs at least {MIN_GS_POINTS} control points after the approach, got none",
                f"write for example 'GS {approach_token.text} P1 P2 P3 P4;'",
            )
        elif len(written) < MIN_GS_POINTS:
            listed = f" ({' '.join(shown_name(name, quote='') for name in names)})" if names else ""
            self.report(
                span,
                "gs-too-few-points",
                f"GS needs at least {MIN_GS_POINTS} control points, got {len(names)}{listed}",
                "a smooth move needs 4 or more points; use GP for a straight move to one point",
            )
        if approach is None or points is None:
            return None
        return GoSmooth(approach, tuple(points), span)

    def go_position(self, keyword: Token, arguments: list[Token], span: Span) -> GoPosition | None:
        approach, rest, approach_ok = self.optional_approach(arguments, points=1)
        if not rest:  # reported where the point is missing
            if approach is None:
                self.report(
                    self.span_after(keyword), "syntax", "GP needs a point", "write for example 'GP P1;' or 'GP UP P1;'"
                )
            else:
                written = arguments[0].text
                self.report(
                    self.span_after(arguments[0]),
                    "syntax",
                    f"GP {written} needs a point after the approach",
                    f"write for example 'GP {written} P1;'",
                )
            return None
        points = self.point_refs(rest, "GP")
        words = [token for token in rest if token.kind == "word"]
        if len(words) > 1:
            listed = listed_names((token.text for token in words), separator=" ")
            self.report(
                self.span_of(words[1], words[-1]),
                "syntax",
                f"GP takes one point, got {len(words)} ({listed})",
                "use GS for a smooth move through several points, or one GP per point",
            )
            return None
        if points is None or not approach_ok:
            return None
        return GoPosition(approach, points[0], span)

    def go_circular(self, keyword: Token, arguments: list[Token], span: Span) -> GoCircular | None:
        """``GC [<approach>] END VIA;``."""
        approach, rest, approach_ok = self.optional_approach(arguments, points=2)
        points = self.point_refs(rest, "GC")
        if len(rest) != 2:
            head = f"GC {arguments[0].text}" if approach is not None else "GC"
            listed = listed_names((token.text for token in rest), separator=" ")
            if len(rest) > 2:
                got, place = f"got {len(rest)} ({listed})", self.span_of(rest[0], rest[-1])
            else:  # where the points are missing: after the command, its approach or the end point given
                got = f"got 1 ({listed})" if rest else "got none"
                place = self.span_after(rest[-1] if rest else arguments[0] if approach is not None else keyword)
            # the example keeps the end point written, the first point after the approach being END
            given = len(rest) == 1 and rest[0].kind == "word" and rest[0].text.upper() not in APPROACHES
            end = shown_name(rest[0].text, quote="") if given else "P2"
            via = "P1" if end != "P1" else "P2"
            also = "" if approach is not None else f", or 'GC UP {end} {via};'"
            self.report(
                place,
                "syntax",
                f"{head} needs END and VIA, the end point and a point the arc passes through, {got}",
                f"write '{head} {end} {via};' for the arc from where the arm is through {via} to {end}{also}",
            )
            return None
        if points is None or not approach_ok:
            return None
        return GoCircular(approach, points[0], points[1], span)


def parse_program(
    text: str,
    *,
    first_line: int = 1,
    first_column: int = 1,
    known_points: Collection[str] | None = None,
) -> tuple[list[Statement], list[Diagnostic]]:
    """Parse a program: the statements without errors, and every diagnostic sorted by position.

    ``known_points`` (when given) are the point names the workspace defines; a statement naming any other
    point gets an ``unknown-point`` error and is left out.
    """
    parser = Parser(text, first_line, first_column, known_points)
    parser.parse()
    return parser.statements, parser.diagnostics

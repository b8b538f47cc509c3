"""The program language: statements, positions in the workspace file, every diagnostic, robustness."""

from __future__ import annotations

import pytest
from fuzzing import mutations
from hypothesis import given, settings
from hypothesis import strategies as st

from virbot_tui.core.diagnostics import Diagnostic, Span
from virbot_tui.core.language import parse_program
from virbot_tui.core.lexer import KEYWORDS
from virbot_tui.core.program_text import rename_point_in_program, tokenize_for_highlight
from virbot_tui.core.statements import APPROACH_NAMES, Approach, GoPosition, GoSmooth, Gripper, Home, PointRef

POINTS = ["P1", "P2", "P3", "P4", "P5"]


def only(diagnostics: list[Diagnostic]) -> Diagnostic:
    assert len(diagnostics) == 1, diagnostics
    return diagnostics[0]


def covered(text: str, diagnostic: Diagnostic) -> str:
    """The program text a diagnostic covers (for programs parsed at line 1, column 1)."""
    line = text.split("\n")[diagnostic.line - 1]
    return line[diagnostic.column - 1 : diagnostic.end_column - 1]


def assert_inside(text: str, diagnostics: list[Diagnostic], first_line: int = 1, first_column: int = 1) -> None:
    lines = text.split("\n")
    for diagnostic in diagnostics:
        index = diagnostic.line - first_line
        assert 0 <= index < len(lines), diagnostic
        length = len(lines[index]) + (first_column - 1 if index == 0 else 0)
        assert 1 <= diagnostic.column < diagnostic.end_column <= length + 2, diagnostic


# -- valid programs ---------------------------------------------------------------------------------------


def test_the_reference_program_parses_into_its_statements():
    statements, diagnostics = parse_program("GS FRONT P1 P2 P3 P4;\nGP P5;\n", known_points=POINTS)
    assert diagnostics == []
    assert statements == [
        GoSmooth(
            Approach.FRONT,
            (
                PointRef("P1", Span(1, 10, 12)),
                PointRef("P2", Span(1, 13, 15)),
                PointRef("P3", Span(1, 16, 18)),
                PointRef("P4", Span(1, 19, 21)),
            ),
            Span(1, 1, 22),
        ),
        GoPosition(None, PointRef("P5", Span(2, 4, 6)), Span(2, 1, 7)),
    ]


def test_home_open_and_close_parse_with_their_spans():
    statements, diagnostics = parse_program("HOME; OPEN;CLOSE ;")
    assert diagnostics == []
    assert statements == [Home(Span(1, 1, 6)), Gripper(True, Span(1, 7, 12)), Gripper(False, Span(1, 12, 19))]


def test_keywords_and_approaches_are_case_insensitive():
    statements, diagnostics = parse_program("gs Free P1 P2 P3 P4; Gp uP P1; home;")
    assert diagnostics == []
    assert [type(statement) for statement in statements] == [GoSmooth, GoPosition, Home]
    assert statements[0].approach is Approach.FREE
    assert statements[1].approach is Approach.UP


def test_point_names_are_case_sensitive():
    _, diagnostics = parse_program("GP p1;", known_points=["P1"])
    diagnostic = only(diagnostics)
    assert diagnostic.code == "unknown-point"
    assert diagnostic.message == "unknown point 'p1'; the workspace defines P1 (did you mean P1?)"


def test_comments_run_to_the_end_of_the_line():
    statements, diagnostics = parse_program("# GS nothing;\nHOME; # OPEN;\n#\n")
    assert diagnostics == []
    assert statements == [Home(Span(2, 1, 6))]


def test_a_statement_may_span_lines_and_its_span_stays_on_the_keyword_line():
    text = "GS UP P1 P2   # first two\n   P3 P4\n;"
    statements, diagnostics = parse_program(text)
    assert diagnostics == []
    (statement,) = statements
    assert statement.span == Span(1, 1, 12)
    assert [ref.span for ref in statement.points] == [
        Span(1, 7, 9),
        Span(1, 10, 12),
        Span(2, 4, 6),
        Span(2, 7, 9),
    ]


def test_gp_with_an_approach_keeps_it():
    (statement,), diagnostics = parse_program("GP BACK P2;")
    assert diagnostics == []
    assert statement == GoPosition(Approach.BACK, PointRef("P2", Span(1, 9, 11)), Span(1, 1, 12))


def test_gs_takes_more_than_four_points():
    (statement,), diagnostics = parse_program("GS FIXED A B C D E F_2;")
    assert diagnostics == []
    assert [ref.name for ref in statement.points] == ["A", "B", "C", "D", "E", "F_2"]


def test_positions_are_those_of_the_workspace_file():
    text = "HOME; GP P1 P2;\nGP P1 P2;"
    _, diagnostics = parse_program(text, first_line=10, first_column=13)
    assert [(d.line, d.column, d.end_column) for d in diagnostics] == [(10, 25, 27), (11, 7, 9)]
    (statement,), _ = parse_program("HOME;", first_line=4, first_column=11)
    assert statement.span == Span(4, 11, 16)


def test_an_empty_program_has_no_statements_and_no_diagnostics():
    assert parse_program("") == ([], [])
    assert parse_program("  \n# only a comment\n") == ([], [])


# -- each diagnostic ---------------------------------------------------------------------------------------


def test_unknown_approach_speaks_in_the_reference_voice():
    text = "GS FRNT P1 P2 P3 P4;"
    statements, diagnostics = parse_program(text, first_line=15)
    diagnostic = only(diagnostics)
    assert diagnostic.format("mixed.toml") == (
        "mixed.toml:15:4: error[unknown-approach]: unknown approach 'FRNT'; "
        "expected FRONT, UP, BACK, FIXED or FREE (did you mean FRONT?)\n"
        f"    hint: {diagnostic.hint}"
    )
    assert diagnostic.end_column == 8
    assert statements == []


def test_gs_with_too_few_points_speaks_in_the_reference_voice():
    _, diagnostics = parse_program("GS FRONT P1 P2 P3;", first_line=14)
    diagnostic = only(diagnostics)
    assert diagnostic.format("mixed.toml").splitlines()[0] == (
        "mixed.toml:14:1: error[gs-too-few-points]: GS needs at least 4 control points, got 3 (P1 P2 P3)"
    )
    assert diagnostic.end_column == 19


def test_gs_with_no_points_at_all_says_so():
    diagnostic = only(parse_program("GS UP;")[1])
    assert (diagnostic.code, diagnostic.message) == (
        "gs-too-few-points",
        "GS UP needs at least 4 control points after the approach, got none",
    )


def test_gs_with_nothing_after_it_asks_for_an_approach_and_points():
    diagnostic = only(parse_program("GS;")[1])
    assert diagnostic.code == "syntax"
    assert "approach" in diagnostic.message and "4 control points" in diagnostic.message


def test_gs_whose_approach_is_a_point_name_asks_for_the_approach():
    text = "GS P1 P2 P3 P4;"
    for known in (POINTS, None):
        diagnostic = only(parse_program(text, known_points=known)[1])
        assert diagnostic.code == "unknown-approach"
        assert diagnostic.message.startswith("GS needs an approach before its points, got point 'P1'")
        assert covered(text, diagnostic) == "P1"


def test_gs_without_approach_and_with_too_few_points_reports_both():
    _, diagnostics = parse_program("GS P1 P2 P3;", known_points=POINTS)
    assert [d.code for d in diagnostics] == ["gs-too-few-points", "unknown-approach"]
    assert diagnostics[0].message == "GS needs at least 4 control points, got 3 (P1 P2 P3)"


def test_unknown_command_suggests_the_closest_keyword():
    text = "GOS FRONT P1 P2 P3 P4;"
    diagnostic = only(parse_program(text)[1])
    assert diagnostic.code == "unknown-command"
    assert diagnostic.message == (
        "unknown command 'GOS'; expected GS, GP, GC, HOME, OPEN, CLOSE, SPEED or WAIT (did you mean GS?)"
    )
    assert covered(text, diagnostic) == "GOS"


def test_unknown_command_without_a_close_keyword_makes_no_suggestion():
    diagnostic = only(parse_program("MOVE P1;")[1])
    assert diagnostic.message == "unknown command 'MOVE'; expected GS, GP, GC, HOME, OPEN, CLOSE, SPEED or WAIT"


def test_a_statement_starting_with_a_point_hints_at_gp():
    diagnostic = only(parse_program("P1;", known_points=POINTS)[1])
    assert diagnostic.code == "unknown-command"
    assert "GP P1;" in diagnostic.hint


def test_unknown_point_lists_the_workspace_points_and_suggests_one():
    text = "GP UP Pick1;"
    diagnostic = only(parse_program(text, known_points=["Pick", "Place"])[1])
    assert diagnostic.message == "unknown point 'Pick1'; the workspace defines Pick, Place (did you mean Pick?)"
    assert covered(text, diagnostic) == "Pick1"


def test_unknown_point_names_at_most_eight_points():
    known = [f"P{number}" for number in range(1, 11)]
    diagnostic = only(parse_program("GP Q;", known_points=known)[1])
    assert diagnostic.message == "unknown point 'Q'; the workspace defines P1, P2, P3, P4, P5, P6, P7, P8, …"


def test_unknown_point_in_a_workspace_without_points():
    diagnostic = only(parse_program("GP P7;", known_points=[])[1])
    assert diagnostic.message == "unknown point 'P7'; the workspace defines no points"


def test_points_are_not_checked_without_known_points():
    statements, diagnostics = parse_program("GP Anything;")
    assert diagnostics == [] and len(statements) == 1


def test_every_unknown_point_of_a_gs_is_reported():
    text = "GS FRONT P1 P7 P3 P8;"
    _, diagnostics = parse_program(text, known_points=POINTS)
    assert [covered(text, d) for d in diagnostics] == ["P7", "P8"]
    assert {d.code for d in diagnostics} == {"unknown-point"}


@pytest.mark.parametrize(
    ("text", "covers", "message"),
    [
        ("GP P1 P2;", "P2", "GP takes one point, got 2 (P1 P2)"),
        ("GP 3;", "3", "expected a point name, got number 3"),
        ("GS FRONT P1 P2 P3 2.5;", "2.5", "expected a point name, got number 2.5"),
        ("GP 1P;", "1P", "'1P' is not a point name"),
        ("GP P1-P2;", "P1-P2", "'P1-P2' is not a point name"),
        ("GS FRONT P1 P2 P3 P4 @;", "@", "unexpected '@'"),
        ("HOME P1;", "P1", "HOME takes no arguments, got 'P1'"),
        ("OPEN 1;", "1", "OPEN takes no arguments, got number 1"),
        ("GP;", ";", "GP needs a point"),  # where the point is missing
        ("GS 5 P1 P2 P3 P4;", "5", "expected an approach after GS, got number 5"),
        ("= HOME;", "=", "expected a command (GS, GP, GC, HOME, OPEN, CLOSE, SPEED or WAIT), got '='"),
    ],
)
def test_syntax_errors_name_the_offending_token(text: str, covers: str, message: str):
    statements, diagnostics = parse_program(text)
    diagnostic = only(diagnostics)
    assert (diagnostic.code, diagnostic.severity, diagnostic.message) == ("syntax", "error", message)
    assert covered(text, diagnostic) == covers
    assert diagnostic.hint
    assert not [s for s in statements if s.span.column == 1]


def test_a_lone_semicolon_is_only_a_warning():
    statements, diagnostics = parse_program("HOME;;")
    diagnostic = only(diagnostics)
    assert (diagnostic.code, diagnostic.severity, diagnostic.column) == ("syntax", "warning", 6)
    assert statements == [Home(Span(1, 1, 6))]


def test_missing_semicolon_at_the_end_is_reported_just_after_the_last_token():
    text = "HOME;\nGP P1   # no end"
    statements, diagnostics = parse_program(text, first_line=5)
    diagnostic = only(diagnostics)
    assert (diagnostic.code, diagnostic.line, diagnostic.column, diagnostic.end_column) == (
        "missing-semicolon",
        6,
        6,
        7,
    )
    assert diagnostic.message == "missing ';' after GP statement"
    assert diagnostic.hint == "end every statement with ';'"
    assert statements == [Home(Span(5, 1, 6))]


def test_missing_semicolon_before_the_next_keyword_recovers_and_keeps_parsing():
    text = "GS FRONT P1 P2 P3 P4\nGP P5;\nHOME OPEN;"
    statements, diagnostics = parse_program(text, known_points=POINTS)
    assert [(d.code, d.line, d.column) for d in diagnostics] == [
        ("missing-semicolon", 1, 21),
        ("missing-semicolon", 3, 5),
    ]
    assert [type(statement) for statement in statements] == [GoPosition, Gripper]


def test_one_call_reports_every_problem_and_keeps_the_valid_statements():
    text = "\n".join(
        [
            "GS FRNT P1 P2 P3 P4;",
            "GP P5;",
            "GS FRONT P1 P2 P3;",
            "GOS P1;",
            "HOME;",
            "GP P9;",
            "GP P1",
            "CLOSE;",
        ]
    )
    statements, diagnostics = parse_program(text, first_line=20, known_points=POINTS)
    assert [(d.line, d.code) for d in diagnostics] == [
        (20, "unknown-approach"),
        (22, "gs-too-few-points"),
        (23, "unknown-command"),
        (25, "unknown-point"),
        (26, "missing-semicolon"),
    ]
    assert [(type(s).__name__, s.span.line) for s in statements] == [
        ("GoPosition", 21),
        ("Home", 24),
        ("Gripper", 27),
    ]


def test_an_unknown_command_is_skipped_up_to_the_next_statement():
    text = "JUMP P1 P2\nHOME;"
    statements, diagnostics = parse_program(text)
    assert [d.code for d in diagnostics] == ["unknown-command"]
    assert statements == [Home(Span(2, 1, 6))]


def test_diagnostics_come_sorted_by_position():
    _, diagnostics = parse_program("GP 1 2;\nGS UP A B;\nFOO;")
    keys = [(d.line, d.column) for d in diagnostics]
    assert keys == sorted(keys)


def test_a_ten_thousand_line_program_parses():
    text = "".join(f"GS FRONT P1 P2 P3 P4; # line {i}\nGP UP P5;\n" for i in range(5_000))
    statements, diagnostics = parse_program(text, first_line=5, known_points=POINTS)
    assert diagnostics == []
    assert len(statements) == 10_000
    assert statements[-1].span.line == 5 + 9_999


def test_a_ten_thousand_line_broken_program_reports_every_line():
    text = "GS FRNT P1 P2 P3 P4;\n" * 10_000
    _, diagnostics = parse_program(text)
    assert len(diagnostics) == 10_000


# -- highlighting and renaming ------------------------------------------------------------------------------


def test_highlight_tokens_have_kinds_and_zero_based_positions():
    text = "GS FRONT P1 P2 P3 P4; # go\nGOS 3;"
    assert tokenize_for_highlight(text) == [
        (0, 0, 2, "command"),
        (0, 3, 8, "approach"),
        (0, 9, 11, "point"),
        (0, 12, 14, "point"),
        (0, 15, 17, "point"),
        (0, 18, 20, "point"),
        (0, 20, 21, "punctuation"),
        (0, 22, 26, "comment"),
        (1, 0, 3, "error"),
        (1, 4, 5, "error"),
        (1, 5, 6, "punctuation"),
    ]


def test_highlight_marks_a_misspelt_approach_and_keeps_gp_approach():
    kinds = [kind for *_, kind in tokenize_for_highlight("GS FRNT A B C D;GP UP A;")]
    gs_kinds = ["command", "error", "point", "point", "point", "point", "punctuation"]
    assert kinds == gs_kinds + ["command", "approach", "point", "punctuation"]


def test_highlight_lines_follow_str_splitlines_like_textual():
    text = "HOME;\u2028OPEN;\r\nCLOSE;"
    assert [(line, start, kind) for line, start, _, kind in tokenize_for_highlight(text)] == [
        (0, 0, "command"),
        (0, 4, "punctuation"),
        (1, 0, "command"),
        (1, 4, "punctuation"),
        (2, 0, "command"),
        (2, 5, "punctuation"),
    ]


def test_rename_changes_point_uses_but_not_comments_or_keywords():
    text = "GS FRONT P1 P2 P1 P10; # P1 stays\nGP P1;\nP1;"
    assert rename_point_in_program(text, "P1", "Pick") == ("GS FRONT Pick P2 Pick P10; # P1 stays\nGP Pick;\nP1;")


def test_exported_word_lists():
    assert KEYWORDS == ("GS", "GP", "GC", "HOME", "OPEN", "CLOSE", "SPEED", "WAIT")
    assert APPROACH_NAMES == ("FRONT", "UP", "BACK", "FIXED", "FREE")


# -- robustness ------------------------------------------------------------------------------------------

VALID_PROGRAM = """GS FRONT P1 P2 P3 P4;   # smooth
GP P5;
GS FREE P5 P4
   P3 P2 P1;
GP UP P1; OPEN; CLOSE;
HOME;
"""

PROGRAM_CHARACTERS = st.sampled_from(list("GSPHOMEFRNTUBCKXDL12345 ;#\n\t_-.,@=\"'")) | st.characters()


def mutated_program() -> st.SearchStrategy[str]:
    return mutations(VALID_PROGRAM, PROGRAM_CHARACTERS, max_edits=8)


@settings(max_examples=400, deadline=None)
@given(
    text=st.text() | mutated_program(),
    first_line=st.integers(1, 1000),
    first_column=st.integers(1, 80),
    known=st.none() | st.lists(st.sampled_from(POINTS)),
)
def test_no_text_raises_and_every_position_lies_inside_it(text, first_line, first_column, known):
    statements, diagnostics = parse_program(text, first_line=first_line, first_column=first_column, known_points=known)
    assert_inside(text, diagnostics, first_line, first_column)
    for statement in statements:
        assert_inside(text, [Diagnostic.at(statement.span, "error", "span", "")], first_line, first_column)
    if known is not None:
        for statement in statements:
            refs = statement.points if isinstance(statement, GoSmooth) else [getattr(statement, "point", None)]
            assert {ref.name for ref in refs if ref} <= set(known)
    for line, start, end, kind in tokenize_for_highlight(text):
        assert line >= 0 and 0 <= start <= end
        assert kind in {"command", "approach", "point", "number", "comment", "punctuation", "error"}


APPROACH = st.sampled_from([*APPROACH_NAMES, "front", "Up"])
# a point name: neither a command nor an approach word, both reserved
NAME = st.from_regex(r"[A-Za-z][A-Za-z0-9_]{0,5}", fullmatch=True).filter(
    lambda n: n.upper() not in (*KEYWORDS, *APPROACH_NAMES)
)


@st.composite
def valid_statement(draw: st.DrawFn) -> tuple[str, type]:
    kind = draw(st.sampled_from(["GS", "GP", "HOME", "OPEN", "CLOSE"]))
    if kind == "GS":
        names = draw(st.lists(NAME, min_size=4, max_size=7))
        return f"GS {draw(APPROACH)} {' '.join(names)};", GoSmooth
    if kind == "GP":
        approach = draw(st.none() | APPROACH)
        return f"GP {approach + ' ' if approach else ''}{draw(NAME)};", GoPosition
    return f"{kind.lower() if draw(st.booleans()) else kind};", Home if kind == "HOME" else Gripper


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(valid_statement(), st.sampled_from([" ", "\n", "  # c\n", "\n\n"]))))
def test_any_valid_program_parses_without_diagnostics(parts):
    text = "".join(statement + separator for (statement, _), separator in parts)
    statements, diagnostics = parse_program(text)
    assert diagnostics == []
    assert [type(statement) for statement in statements] == [kind for (_, kind), _ in parts]


def test_speed_and_wait_take_one_number_highlighted_as_a_value():
    statements, diagnostics = parse_program("SPEED 50;\nWAIT 1.5;  # settle\nspeed 2.5e1;")
    assert diagnostics == []
    assert [(type(s).__name__, getattr(s, "speed", getattr(s, "seconds", None))) for s in statements] == [
        ("SetSpeed", 50.0),
        ("Wait", 1.5),
        ("SetSpeed", 25.0),
    ]
    kinds = [kind for *_, kind in tokenize_for_highlight("SPEED 50;\nWAIT 1.5;")]
    assert kinds == ["command", "number", "punctuation", "command", "number", "punctuation"]


def test_a_misspelt_wait_or_speed_is_suggested_and_a_second_value_refused():
    (typo,) = parse_program("WIAT 2;")[1]
    assert typo.code == "unknown-command" and "(did you mean WAIT?)" in typo.message
    (extra,) = parse_program("SPEED 50 60;")[1]
    assert (extra.code, extra.column, extra.end_column) == ("syntax", 10, 12)
    assert "SPEED takes one value, got 2 (50 60)" in extra.message
    (missing,) = parse_program("WAIT;")[1]
    assert missing.code == "syntax" and "WAIT needs a time in s" in missing.message


@pytest.mark.parametrize(
    ("text", "approach"), [("GP FRONT;", "FRONT"), ("  GP UP ;", "UP"), ("GP BACK # P1\n;", "BACK")]
)
def test_a_gp_without_its_point_is_reported_where_the_point_is_missing(text: str, approach: str):
    diagnostic = only(parse_program(text, known_points=POINTS)[1])
    assert diagnostic.message == f"GP {approach} needs a point after the approach"
    assert diagnostic.line == 1 and diagnostic.column == text.index(approach) + len(approach) + 1
    assert covered(text, diagnostic) == text[text.index(approach) + len(approach)]  # the ';' or blank after it


# -- a missing argument: what the statement needs, where it is missing (issue 17) ------------------------------

GC_POINTS = "the end point and a point the arc passes through"


@pytest.mark.parametrize(
    ("text", "code", "message", "after"),
    [
        ("GC UP P1;", "syntax", f"GC UP needs END and VIA, {GC_POINTS}, got 1 (P1)", "P1"),
        ("GC UP;", "syntax", f"GC UP needs END and VIA, {GC_POINTS}, got none", "UP"),
        ("GC;", "syntax", f"GC needs END and VIA, {GC_POINTS}, got none", "GC"),
        ("GS;", "syntax", "GS needs an approach and at least 4 control points", "GS"),
        ("GS UP;", "gs-too-few-points", "GS UP needs at least 4 control points after the approach, got none", "UP"),
        ("GP;", "syntax", "GP needs a point", "GP"),
        ("GP free;", "syntax", "GP free needs a point after the approach", "free"),
        ("SPEED;", "syntax", "SPEED needs a TCP speed in mm/s", "SPEED"),
        ("WAIT ;", "syntax", "WAIT needs a time in seconds", "WAIT"),
    ],
)
def test_a_statement_missing_an_argument_says_what_it_needs_where_it_is_missing(
    text: str, code: str, message: str, after: str
):
    for known in (POINTS, None):
        statements, diagnostics = parse_program(text, known_points=known)
        diagnostic = only(diagnostics)
        assert (diagnostic.code, diagnostic.message) == (code, message)
        assert diagnostic.hint and statements == []
        # just after the word the missing argument should follow
        assert diagnostic.column == text.index(after) + len(after) + 1
        assert diagnostic.end_column == diagnostic.column + 1


def test_a_gc_with_its_via_point_forgotten_shows_the_approach_and_its_end_point_in_its_example():
    diagnostic = only(parse_program("GC FRONT P2;", known_points=POINTS)[1])
    assert diagnostic.hint == "write 'GC FRONT P2 P1;' for the arc from where the arm is through P1 to P2"
    # the point written is END, the first after the approach; the example's VIA is another point
    diagnostic = only(parse_program("GC UP P1;", known_points=POINTS)[1])
    assert diagnostic.hint == "write 'GC UP P1 P2;' for the arc from where the arm is through P2 to P1"
    diagnostic = only(parse_program("GC P3;", known_points=POINTS)[1])
    assert diagnostic.hint.startswith("write 'GC P3 P1;' ") and diagnostic.hint.endswith(", or 'GC UP P3 P1;'")


@pytest.mark.parametrize(
    ("text", "word"),
    [("GP UP UP;", "UP"), ("GS FRONT P1 P2 front P3 P4;", "front"), ("GC P1 FREE;", "FREE")],
)
def test_an_approach_word_where_a_point_goes_is_refused_as_a_point_name(text: str, word: str):
    for known in (POINTS, [*POINTS, word]):  # a workspace's point named so is refused where it is taught
        statements, diagnostics = parse_program(text, known_points=known)
        diagnostic = only(diagnostics)
        assert diagnostic.code == "syntax" and statements == []
        assert diagnostic.message == f"'{word}' is an approach, not a point name"
        assert covered(text, diagnostic) == word
        assert text.split()[0] in diagnostic.hint


def test_a_lone_approach_after_gp_is_the_approach_whatever_points_the_workspace_has():
    for known in (None, ["UP"], POINTS):
        diagnostic = only(parse_program("GP UP;", known_points=known)[1])
        assert diagnostic.message == "GP UP needs a point after the approach"

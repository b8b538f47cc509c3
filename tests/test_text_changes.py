"""The replacements that make one program text into another, as the editor makes a change from elsewhere."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from virbot_tui.tui.state.text_changes import LINE_DIFFED, Replacement, replacements


def applied(old: str, places: list[Replacement]) -> str:
    """``old`` with the replacements made from the last to the first, as the editor makes them."""
    lines = old.split("\n")
    offsets = [sum(len(line) + 1 for line in lines[:row]) for row in range(len(lines))]
    text = old
    for place in reversed(places):
        start = offsets[place.start[0]] + place.start[1]
        end = offsets[place.end[0]] + place.end[1]
        text = text[:start] + place.text + text[end:]
    return text


programs = st.text(alphabet="GPS P12;\n#", max_size=60)


@given(programs, programs)
def test_the_replacements_made_from_the_last_make_the_new_text(old, new):
    assert applied(old, replacements(old, new)) == new


def test_a_rename_is_made_at_each_place_of_the_name_and_nowhere_else():
    old = "GP P1;\nGS UP P1 P2;\n# P1 here\nHOME;"
    places = replacements(old, old.replace("P1", "start"))
    assert places == [
        Replacement((0, 3), (0, 5), "start"),
        Replacement((1, 6), (1, 8), "start"),
        Replacement((2, 2), (2, 4), "start"),
    ]


def test_a_line_written_below_the_last_is_one_insertion_at_the_end():
    assert replacements("GP P1;", "GP P1;\nGS UP P1 P2;") == [Replacement((0, 6), (0, 6), "\nGS UP P1 P2;")]


def test_a_long_changed_line_is_one_replacement_between_its_common_ends():
    old = "GP " + "P1 " * LINE_DIFFED + ";"
    new = old.replace("P1", "P2", 1)
    assert replacements(old, new) == [Replacement((0, 4), (0, 5), "2")]

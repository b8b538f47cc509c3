"""Text from a workspace is spelt out before it reaches a terminal or a generated file."""

import os

import pytest

from virbot_tui.core.visible import ShownLines, visible, visible_lines

LINE_BREAKS = ["\n", "\r", "\v", "\f", "\x1c", "\x1d", "\x1e", "\x85", "\u2028", "\u2029"]


@pytest.mark.parametrize("brk", LINE_BREAKS)
def test_every_line_break_python_yaml_or_matlab_knows_is_spelt_out(brk):
    shown = visible(f"x{brk}fopen('INJECTED.txt','w');%")
    assert brk not in shown
    assert len(shown.splitlines()) == 1
    assert shown.startswith("x\\")


def test_escape_sequences_and_bidi_overrides_are_spelt_out():
    assert visible("box\x1b]0;PWNED\x07") == "box\\x1b]0;PWNED\\x07"
    assert visible("a\u202eb") == "a\\u202eb"
    assert visible("\x9b31m") == "\\x9b31m"


def test_printable_text_is_left_as_it_is():
    text = "P1 — pièce à 30° (Ø 12 mm) \u00a0 日本"
    assert visible(text) == text


def test_visible_lines_keeps_new_lines_and_tabs():
    assert visible_lines("GS UP P1;\x1b[31m\n\tHOME;\r") == "GS UP P1;\\x1b[31m\n\tHOME;\\r"


def test_shown_lines_break_between_their_lines_only():
    shown = ShownLines.of(["2 points cannot be reached:", "Q\nR\x1b[31m is out of reach", "P2 is out of reach"])
    assert shown.split("\n") == ["2 points cannot be reached:", "Q\\nR\\x1b[31m is out of reach", "P2 is out of reach"]


def test_a_file_name_s_byte_that_is_not_utf8_is_spelt_as_the_byte_it_is():
    # os.fsdecode keeps the byte 0xff as the surrogate U+DCFF: the user gave \xff, not \udcff
    assert visible(os.fsdecode(b"caf\xe9 \xff.toml")) == "caf\\xe9 \\xff.toml"
    assert visible("\udcff\ud800") == "\\xff\\ud800"  # a surrogate of no byte is spelt as it is

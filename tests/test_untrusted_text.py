"""A workspace's text never reaches the terminal raw: the commands' messages spell control characters out.

Run for real: ``python -m virbot_tui`` in a subprocess, on files holding ESC and BEL wherever TOML lets a
string carry them (``\\u001b`` in a basic string).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import virbot

from virbot_tui.core.diagnostics import Diagnostic

ESC, BEL = "\\u001b", "\\u0007"  # as the TOML file writes them
TITLE = f"{ESC}]0;PWNED{BEL}"  # sets the terminal's title when printed raw

HOSTILE = f'''version = 1
robot = "er4pc"
control_points = ["P1{TITLE}", "Q"]
program = """
GP P1{ESC}[31m;
HOME;
{TITLE};
"""
[parameters]
elbow = "up{ESC}[2J"
[points]
"P1{TITLE}" = {{ joints = [0.0, 60.0, -30.0, -30.0, 0.0] }}
P1 = {{ joints = [0.0, 60.0, -30.0, -30.0, 0.0] }}
[[obstacles]]
name = "box{TITLE}"
min = [1e9, 0, 0]
max = [1, 1, 1]
'''


@pytest.mark.parametrize(
    "command",
    [("check",), ("run", "--out", "out.csv"), ("export", "--to", "ros2", "--out", "out.yaml"), ("plot",)],
    ids=lambda command: command[0],
)
def test_no_command_prints_the_workspace_s_control_characters(tmp_path: Path, command: tuple[str, ...]) -> None:
    (tmp_path / "hostile.toml").write_text(HOSTILE)
    result = virbot(command[0], "hostile.toml", *command[1:], cwd=tmp_path)
    said = result.stdout.decode() + result.stderr.decode()
    assert result.returncode == 1, said
    assert "\x1b" not in said and "\x07" not in said
    assert 'obstacle 1 has the name "box\\x1b]0;PWNED\\x07"' in said
    assert "unexpected '\\x1b['" in said  # a stray program token
    assert 'got "up\\x1b[2J"' in said  # a parameter string
    assert 'point name "P1\\x1b]0;PWNED\\x07"' in said


def test_a_file_name_with_control_characters_is_spelt_out(tmp_path: Path) -> None:
    name = "a\x1b]0;T\x07.toml"
    (tmp_path / name).write_text('version = 1\nrobot = "er4pc"\nprogram = "HOME;"\n')
    for args in (("check", name), ("export", "--to", "ros2", "--out", "o.yaml", name), ("check", "missing\x1b.toml")):
        result = virbot(*args, cwd=tmp_path)
        said = result.stderr.decode()
        assert "\x1b" not in said and "\x07" not in said, said
        assert "\\x1b" in said


def test_json_output_keeps_the_message_as_the_text_output_shows_it(tmp_path: Path) -> None:
    (tmp_path / "hostile.toml").write_text(HOSTILE)
    result = virbot("check", "--format", "json", "hostile.toml", cwd=tmp_path)
    assert "\x1b" not in result.stdout.decode()
    messages = [d["message"] for d in json.loads(result.stdout)[0]["diagnostics"]]
    assert (
        'obstacle 1 has the name "box\\x1b]0;PWNED\\x07": a name is 1 to 60 printable characters, not only spaces'
        in messages
    )


def test_every_diagnostic_is_made_visible_where_it_is_made() -> None:
    # the app's problem list and toasts read .message and .hint: they get the same visible text
    made = Diagnostic("error", "syntax", 1, 1, 2, "got '\x1b[2J'", "write \u202eP1")
    assert (made.message, made.hint) == ("got '\\x1b[2J'", "write \\u202eP1")
    assert made.format("a\x07.toml").startswith("a\\x07.toml:1:1:")

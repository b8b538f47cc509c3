"""What a first-time user of the headless side runs into: the places and words of the diagnostics for the files
people really write (programs written by TOML libraries, typos in the TOML, empty files), and the command line
reporting the same problems whichever strategy plans the program."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest
from conftest import virbot

from virbot_tui.core.check import check_file, check_workspace
from virbot_tui.core.diagnostics import Diagnostic
from virbot_tui.core.workspace import WorkspaceError, load_workspace, loads_workspace

DIAGNOSTIC_LINE = re.compile(r"^[^:]+:\d+:\d+: (error|warning)\[[a-z-]+\]: ")

POINTS = """
[points]
P1 = { xyz = [400.0, -100.0, 300.0], pitch = 0.0, roll = 0.0 }
P2 = { xyz = [420.0, -30.0, 320.0], pitch = 0.0, roll = 0.0 }
P3 = { xyz = [420.0, 30.0, 320.0], pitch = 0.0, roll = 0.0 }
P4 = { xyz = [400.0, 100.0, 300.0], pitch = 0.0, roll = 0.0 }
far = { xyz = [700.0, 0.0, 300.0], pitch = 0.0, roll = 0.0 }
table_right = { xyz = [240.0, -150.0, 200.0], pitch = 0.0, roll = 0.0 }
table_left = { xyz = [240.0, 150.0, 200.0], pitch = 0.0, roll = 0.0 }
"""
# What tomlkit.dumps or tomli_w write for a program: one basic string, its lines joined by \n escapes.
ONE_LINE_PROGRAM = 'version = 1\nprogram = "GP FRONT P1;\\nGP FRNT P2;\\n\\tGP FRONT P9;\\nGP FRONT far;"\n' + POINTS
# A backslash at a line's end joins two file lines into one program line; \t and \u are escapes too.
ESCAPED_PROGRAM = (
    'version = 1\nprogram = """\nGP FRONT P1; \\\n  GP FRNT P2;\nGP\\tFRONT P9;   # caf\\u00e9\n'
    'GS FRONT P2 P3 P4 P1;\nGP FRONT P1\n"""\n' + POINTS
)
ESCAPED_FINDINGS = {
    "unknown-approach": "FRNT",
    "unknown-point": "P9",
    "implicit-move": "GS FRONT P2 P3 P4 P1;",
    "missing-semicolon": "",
    # from HOME at 100 mm/s the shoulder's speed holds the TCP back near P1; the GS bends the base between P3
    # and P4 faster than its acceleration allows at 100 mm/s
    "speed-limited": ("GP FRONT P1;", "P3 P4"),
}


def text(result: subprocess.CompletedProcess, stream: str = "stdout") -> str:
    return getattr(result, stream).decode()


def written_at(file_text: str, diagnostic: Diagnostic) -> str:
    """The characters of the file a diagnostic points at."""
    line = file_text.split("\n")[diagnostic.line - 1]
    return line[diagnostic.column - 1 : diagnostic.end_column - 1]


def test_diagnostics_of_a_program_with_escapes_point_at_the_file(tmp_path: Path) -> None:
    for name, content, expected in (
        (
            "one_line.toml",
            ONE_LINE_PROGRAM,
            {
                "unknown-approach": "FRNT",
                "unknown-point": "P9",
                "unreachable-point": "far",
                "joint-jump": "GP FRONT far;",
                "speed-limited": "GP FRONT P1;",
            },
        ),  # near the edge of its reach, the elbow turns fast
        ("escaped.toml", ESCAPED_PROGRAM, ESCAPED_FINDINGS),
        # as a Windows editor saves it: a byte order mark (not a column), and \r\n line ends
        ("windows.toml", "\ufeff" + ESCAPED_PROGRAM.replace("\n", "\r\n"), ESCAPED_FINDINGS),
    ):
        path = tmp_path / name
        path.write_bytes(content.encode())
        content = content.removeprefix("\ufeff")
        result = check_file(path)
        # and those folded under them (the joint jump on the line to far, out of reach), moved with them
        found: dict[str, list[Diagnostic]] = {}
        for each in (each for d in result.diagnostics for each in (d, *d.caused)):
            found.setdefault(each.code, []).append(each)
        assert set(found) == set(expected), result.diagnostics
        for code, written in expected.items():
            if code == "missing-semicolon":  # just after the statement's last character, at the line's end
                (at,) = found[code]
                line = content.split("\n")[at.line - 1].rstrip("\r")
                assert (line, at.column) == ("GP FRONT P1", len(line) + 1)
            else:
                writtens = written if isinstance(written, tuple) else (written,)
                assert tuple(written_at(content, d) for d in found[code]) == writtens, (name, found[code])
    # the escapes join "GP FRNT P2" to the line of "GP FRONT P1": the file's line, not the program's
    assert found["unknown-approach"][0].line == ESCAPED_PROGRAM.split("\n").index("  GP FRNT P2;") + 1


def test_the_apps_editor_still_gets_the_program_texts_positions() -> None:
    """The app's editor shows the program text itself, so check_workspace keeps the text's places by default."""
    workspace, _ = loads_workspace(ONE_LINE_PROGRAM)
    (approach,) = [d for d in check_workspace(workspace).diagnostics if d.code == "unknown-approach"]
    assert (approach.line, approach.column) == (workspace.program_line + 1, len("GP ") + 1)
    (approach,) = [
        d for d in check_workspace(workspace, file_positions=True).diagnostics if d.code == "unknown-approach"
    ]
    assert written_at(ONE_LINE_PROGRAM, approach) == "FRNT"


def test_fused_reports_what_two_pass_reports_and_writes_nothing_on_errors(tmp_path: Path) -> None:
    # a program error found before the first sample, and a path error found only by planning the path
    (tmp_path / "both.toml").write_text(
        'version = 1\nprogram = """\nPAUSE 2;\nGP FRONT P1;\nGP FRONT table_right;\nGP FRONT table_left;\n"""\n'
        + POINTS
    )
    (tmp_path / "one_line.toml").write_text(ONE_LINE_PROGRAM)
    reports = {}
    for strategy in ("two-pass", "fused"):
        for name in ("both.toml", "one_line.toml"):
            result = virbot("run", name, "--strategy", strategy, "--out", "samples.csv", cwd=tmp_path)
            assert result.returncode == 1, text(result, "stderr")
            assert not (tmp_path / "samples.csv").exists()
            reports[strategy, name] = [
                line for line in text(result, "stderr").splitlines() if DIAGNOSTIC_LINE.match(line)
            ]
    for name in ("both.toml", "one_line.toml"):
        assert reports["two-pass", name] == reports["fused", name]
    assert [line.split(": ")[1] for line in reports["fused", "both.toml"]] == [
        "error[unknown-command]",
        "warning[speed-limited]",  # the GP from HOME, near the edge of the reach
        "error[joint-limit]",
    ]
    frnt = ONE_LINE_PROGRAM.split("\n")[1].index("FRNT") + 1
    assert any(
        line.startswith(f"one_line.toml:2:{frnt}: error[unknown-approach]")
        for line in reports["fused", "one_line.toml"]
    )
    # to stdout too, nothing at all leaves before the errors are reported
    streamed = virbot("run", "both.toml", "--strategy", "fused", cwd=tmp_path)
    assert (streamed.returncode, streamed.stdout) == (1, b"")


def test_run_lists_an_unusable_files_problems_as_check_does(tmp_path: Path) -> None:
    # the loader finds the version (line 2, fatal) before the robot (line 1)
    (tmp_path / "old.toml").write_text('robot = "er5"\nversion = 2\nprogram = ""\n')
    checked = virbot("check", "old.toml", cwd=tmp_path)
    ran = virbot("run", "old.toml", cwd=tmp_path)
    assert (checked.returncode, ran.returncode) == (1, 1)
    assert text(ran, "stderr").splitlines() == text(checked).splitlines()
    assert text(checked).startswith("old.toml:1:1: error[invalid-file]: unknown robot")


def test_plot_says_how_wide_the_views_need_to_be(tmp_path: Path) -> None:
    (tmp_path / "clean.toml").write_text('version = 1\nprogram = "GP FRONT P1;"\n' + POINTS)
    narrow = virbot("plot", "clean.toml", cwd=tmp_path, env={"COLUMNS": "20"})
    assert narrow.returncode == 2
    assert text(narrow, "stderr") == (
        "virbot: plot: the terminal (20 columns) is too narrow for three views side by side: give --width 34 or "
        "more, or one view with --view top, front or side\n"
    )
    assert virbot("plot", "clean.toml", "--width", "34", cwd=tmp_path).returncode == 0
    low = virbot("plot", "clean.toml", "--view", "top", "--height", "3", cwd=tmp_path)
    assert (low.returncode, text(low, "stderr")) == (
        2,
        "virbot: plot: --height 3 is too low for a view: give --height 4 or more\n",
    )


PROGRAM_OUTSIDE = 'this line is a statement of a program: a workspace holds its program in program = """ … """'
WRITE_VERSION_1 = "write 'version = 1' (no quotes, no decimal point)"


def only(diagnostics: list[Diagnostic]) -> Diagnostic:
    assert len(diagnostics) == 1, diagnostics
    return diagnostics[0]


@pytest.mark.parametrize(
    ("line", "message", "hint"),
    [
        ('version = "1"', 'version must be a whole number, got "1"', WRITE_VERSION_1),
        ("version = 1.0", "version must be a whole number, got 1.0", WRITE_VERSION_1),
        (
            "version = 3",
            "unknown workspace version 3; this virbot reads version 1",
            "write 'version = 1', or open the file with the virbot that wrote it",
        ),
    ],
)
def test_a_version_written_as_text_is_not_an_unknown_version(line: str, message: str, hint: str) -> None:
    workspace, diagnostics = loads_workspace(f'{line}\nprogram = ""\n')
    assert workspace is None
    assert (only(diagnostics).message, only(diagnostics).hint) == (message, hint)


def test_a_quoted_parameter_is_told_to_lose_its_quotes() -> None:
    _, diagnostics = loads_workspace(
        'version = 1\nprogram = ""\n[parameters]\ngranularity = "50"\ntension = "0.5"\n'
        'show_tcp = "yes"\nmax_joint_step = "lots"\n'
    )
    assert [(d.line, d.message, d.hint) for d in diagnostics] == [
        (4, 'granularity must be an integer from 1 to 100000, got "50"', "write it without quotes: granularity = 50"),
        (5, 'tension must be a number from -10 to 10, got "0.5"', "write it without quotes: tension = 0.5"),
        (6, 'show_tcp must be true or false, got "yes"', "write it without quotes: show_tcp = true"),
        (
            7,
            'max_joint_step must be a number greater than 0 and at most 360, got "lots"',
            "max_joint_step: degrees a joint may turn between two samples before a jump is reported",
        ),
    ]


@pytest.mark.parametrize(
    ("value", "column", "hint"),
    [
        ("elbow = up", 9, 'text needs quotes: "up"'),
        ("strategy = two-pass  # fast", 12, 'text needs quotes: "two-pass"'),
        ("show_tcp = True", 12, "TOML writes true and false in lower case: true"),
        ("tension = -.5", 11, "write a digit before the decimal point: -0.5"),
        ("tension = 0,5", 12, "a key holds one value: remove the ','; decimals are written with a point, as in 0.5"),
        ("tension = 0.5.1", 14, "fix the TOML syntax here (see https://toml.io)"),
        # a statement outside the program string (a program file given for a workspace, or after the """)
        ("GS FRONT P1 P2 P3 P4;", 4, PROGRAM_OUTSIDE),
        ("home;", 5, PROGRAM_OUTSIDE),
        ("gp = UP", 6, 'text needs quotes: "UP"'),
    ],
)
def test_the_usual_toml_slips_get_a_hint_that_names_the_fix(value: str, column: int, hint: str) -> None:
    _, diagnostics = loads_workspace(f'version = 1\nprogram = ""\n[parameters]\n{value}\n')
    diagnostic = only(diagnostics)
    assert (diagnostic.code, diagnostic.line, diagnostic.column, diagnostic.hint) == ("invalid-file", 4, column, hint)
    assert diagnostic.message.startswith("not valid TOML: ")


def test_an_unclosed_program_string_is_reported_where_it_opens() -> None:
    _, diagnostics = loads_workspace('version = 1\nprogram = """\nHOME;\n\n[points]\nP1 = { joints = [0, 0, 0, 0, 0] }')
    diagnostic = only(diagnostics)
    assert (diagnostic.line, diagnostic.column, diagnostic.end_column) == (2, 11, 14)
    assert diagnostic.message == 'the string opened here with """ is never closed'
    assert diagnostic.hint == 'close it with """ after its last line'


@pytest.mark.parametrize(
    ("text", "line", "column", "message", "example"),
    [
        ("P1 = { xyz = [350.0, 0.0, 150.0, pitch = -90.0 }", 5, 14, "list", ": [350.0, 0.0, 150.0]"),
        ("P1 = { xyz = [350.0, 0.0, 150.0 }", 5, 14, "list", ": [350.0, 0.0, 150.0]"),
        ("P1 = { xyz = [1.0, 2.0,\n  3.0\n# [ not a bracket ]\nP2 = 1", 5, 14, "list", ""),
        ("P1 = { xyz = [1.0, 2.0, 3.0]\nP2 = 1", 5, 6, "inline table", ": { xyz = [1.0, 2.0, 3.0] }"),
    ],
)
def test_an_unclosed_list_or_inline_table_is_reported_where_it_opens(
    text: str, line: int, column: int, message: str, example: str
) -> None:
    _, diagnostics = loads_workspace(f'version = 1\nprogram = """\n[HOME;\n"""\n{text}\n')
    diagnostic = only(diagnostics)
    assert (diagnostic.line, diagnostic.column, diagnostic.end_column) == (line, column, column + 1)
    bracket, closer = ("[", "]") if message == "list" else ("{", "}")
    assert diagnostic.message == f"the {message} opened here with '{bracket}' is never closed"
    assert diagnostic.hint == f"close it with '{closer}' after its last value{example}"


def test_a_bad_value_in_a_closed_list_is_still_reported_at_the_value() -> None:
    _, diagnostics = loads_workspace('version = 1\nprogram = ""\n[points]\nP1 = { xyz = [1.0, up, 3.0] }\n')
    diagnostic = only(diagnostics)
    assert (diagnostic.line, diagnostic.column, diagnostic.hint) == (4, 20, 'text needs quotes: "up"')


def test_an_empty_file_is_one_problem_not_two() -> None:
    for content, what in (
        ("", "the file is empty"),
        ("\n\n", "the file is empty"),
        ("# to do\n", "the file holds only comments"),
    ):
        workspace, diagnostics = loads_workspace(content)
        assert workspace is None
        assert only(diagnostics).message == f"{what}: a workspace needs at least a version and a program"


def test_a_utf16_file_is_named_for_what_it_is(tmp_path: Path) -> None:
    path = tmp_path / "windows.toml"
    path.write_bytes('version = 1\nprogram = ""\n'.encode("utf-16"))
    with pytest.raises(WorkspaceError) as raised:
        load_workspace(path)
    assert str(raised.value) == (
        f"{path}: UTF-16 text, not UTF-8: save it as UTF-8 (on Windows, PowerShell's '>' writes UTF-16)"
    )


def test_a_misspelt_pitch_says_what_the_point_gets_instead() -> None:
    workspace, diagnostics = loads_workspace(
        'version = 1\nprogram = ""\n[points]\nP5 = { xyz = [300.0, 100.0, 200.0], pich = -90.0, rol = 5 }\n'
        "J1 = { joints = [0, 90, 0, 0, 0], rol = 5 }\n"
    )
    assert [d.message for d in diagnostics] == [
        "unknown key 'pich' in points.P5 (did you mean pitch?), so P5's pitch is 0°",
        "unknown key 'rol' in points.P5 (did you mean roll?), so P5's roll is 0°",
        "unknown key 'rol' in points.J1 (did you mean roll?)",  # a joint point has no roll of its own to lose
    ]
    assert workspace.points["P5"].pitch == 0.0


def test_program_mistakes_get_one_diagnostic_each_in_words_a_student_follows(tmp_path: Path) -> None:
    content = (
        'version = 1\nprogram = """\nGP FRONT;\nGP Pé;\nGP too_far;\n"""\n[points]\n'
        "P1 = { joints = [0, 90, 0, 0, 0] }\nzeta = { joints = [0, 90, 0, 0, 0] }\n"
        "alpha = { joints = [0, 90, 0, 0, 0] }\n"
    )
    path = tmp_path / "mistakes.toml"
    path.write_text(content, encoding="utf-8")
    front, accented, unknown = check_file(path).diagnostics
    assert (front.line, front.column, front.code) == (3, len("GP FRONT") + 1, "syntax")  # where the point is missing
    assert front.message == "GP FRONT needs a point after the approach"
    assert front.hint == "write for example 'GP FRONT P1;'"
    assert (accented.line, written_at(content, accented), accented.message) == (4, "Pé", "'Pé' is not a point name")
    assert accented.hint == "a point name is a letter A–Z or a–z, then such letters, digits 0–9 or '_'"
    # the points are listed as the file lists them
    assert unknown.message == "unknown point 'too_far'; the workspace defines P1, zeta, alpha"

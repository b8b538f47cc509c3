"""The workspace file: loading with positioned diagnostics, editing in place, saving atomically."""

from __future__ import annotations

import os
import stat
import tomllib
import warnings
from pathlib import Path

import numpy as np
import pytest
from fuzzing import mutations, with_extreme_numbers
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from virbot_tui.core import ER4PC
from virbot_tui.core.collision import Obstacle
from virbot_tui.core.diagnostics import Diagnostic
from virbot_tui.core.language import parse_program
from virbot_tui.core.points import TaughtPoint
from virbot_tui.core.statements import Approach
from virbot_tui.core.workspace import (
    DEFAULT_PARAMETERS,
    NotEditable,
    SaveRefused,
    Workspace,
    WorkspaceError,
    check_save_target,
    load_workspace,
    loads_workspace,
    new_workspace,
    save_workspace,
)
from virbot_tui.core.workspace.shape import MOST_KEY_PARTS

# REFERENCE §3, verbatim: its control_points name P3 and P4, which its [points] does not define.
REFERENCE_EXAMPLE = '''version = 1
robot = "er4pc"
control_points = ["P1", "P2", "P3", "P4"]   # the Control Points list of the editor
program = """
GS FRONT P1 P2 P3 P4;
GP P5;
"""

[parameters]
elbow = "up"            # "up" | "down"
granularity = 50        # samples per segment, 1 … 100000
tension = 0.5
max_joint_step = 10.0   # degrees between two samples before a jump is reported
ghost_gripper = true
show_tcp = true
strategy = "two-pass"   # "two-pass" | "fused"

[points]
P1 = { joints = [0.0, 120.2, -95.0, -88.8, 0.0] }                 # base, shoulder, elbow, pitch, roll
P2 = { xyz = [300.0, 100.0, 200.0], pitch = -90.0, roll = 0.0 }   # taught in Cartesian space
'''

# The reference's example with every point it names defined, so that it loads without a diagnostic.
COMPLETE_EXAMPLE = REFERENCE_EXAMPLE + (
    "P3 = { xyz = [350.0, 0.0, 300.0] }\n"
    "P4 = { joints = [10, 100, -90, -80, 0] }   # integers are fine\n"
    "# the end of the points\n"
    "P5 = { xyz = [300.0, -100.0, 250.0], pitch = 0.0, roll = 45.0 }\n"
)


def load_text(text: str) -> tuple[Workspace | None, list[Diagnostic]]:
    return loads_workspace(text, "example.toml")


def loaded(text: str = COMPLETE_EXAMPLE) -> Workspace:
    workspace, diagnostics = load_text(text)
    assert workspace is not None and diagnostics == [], diagnostics
    return workspace


def only(diagnostics: list[Diagnostic]) -> Diagnostic:
    assert len(diagnostics) == 1, diagnostics
    return diagnostics[0]


def covered(text: str, diagnostic: Diagnostic) -> str:
    line = text.split("\n")[diagnostic.line - 1]
    return line[diagnostic.column - 1 : diagnostic.end_column - 1]


def assert_inside(text: str, diagnostics: list[Diagnostic]) -> None:
    lines = text.split("\n")
    for diagnostic in diagnostics:
        assert 1 <= diagnostic.line <= len(lines), diagnostic
        assert 1 <= diagnostic.column < diagnostic.end_column <= len(lines[diagnostic.line - 1]) + 2, diagnostic


def write(tmp_path: Path, text: str, name: str = "workspace.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8", newline="")
    return path


# -- loading ------------------------------------------------------------------------------------------


def test_the_complete_example_loads_points_in_file_order_and_in_their_own_form():
    workspace = loaded()
    assert list(workspace.points) == ["P1", "P2", "P3", "P4", "P5"]
    assert workspace.points["P1"] == TaughtPoint("P1", joints=(0.0, 120.2, -95.0, -88.8, 0.0))
    assert workspace.points["P2"] == TaughtPoint("P2", xyz=(300.0, 100.0, 200.0), pitch=-90.0, roll=0.0)
    assert workspace.points["P3"] == TaughtPoint("P3", xyz=(350.0, 0.0, 300.0))
    assert workspace.points["P4"].joints == (10.0, 100.0, -90.0, -80.0, 0.0)
    assert workspace.control_points == ["P1", "P2", "P3", "P4"]
    assert workspace.program == "GS FRONT P1 P2 P3 P4;\nGP P5;\n"
    assert workspace.parameters == DEFAULT_PARAMETERS
    assert workspace.path == Path("example.toml")


def test_the_reference_example_flags_the_control_points_it_does_not_define():
    workspace, diagnostics = load_text(REFERENCE_EXAMPLE)
    assert workspace is not None
    assert [(d.code, d.line, covered(REFERENCE_EXAMPLE, d)) for d in diagnostics] == [
        ("unknown-point", 3, '"P3"'),
        ("unknown-point", 3, '"P4"'),
    ]
    assert diagnostics[0].message == "control_points names unknown point 'P3'; the workspace defines P1, P2"
    assert workspace.control_points == ["P1", "P2"]


@pytest.mark.parametrize("text", [REFERENCE_EXAMPLE, COMPLETE_EXAMPLE])
def test_an_unmodified_workspace_dumps_byte_for_byte(text: str):
    workspace, _ = load_text(text)
    assert workspace is not None
    assert workspace.dumps() == text


def test_a_parser_diagnostic_lands_on_the_file_line_of_the_reference_example():
    workspace, _ = load_text(REFERENCE_EXAMPLE)
    assert workspace is not None
    assert (workspace.program_line, workspace.program_column) == (5, 1)
    _, diagnostics = parse_program(
        workspace.program,
        first_line=workspace.program_line,
        first_column=workspace.program_column,
        known_points=workspace.points,
    )
    assert [(d.line, covered(REFERENCE_EXAMPLE, d)) for d in diagnostics] == [(5, "P3"), (5, "P4"), (6, "P5")]


@pytest.mark.parametrize(
    ("program_source", "line", "column"),
    [
        ('"""\nHOME;\n"""', 5, 1),
        ('"""\r\nHOME;\r\n"""', 5, 1),
        ("'''\nHOME;\n'''", 5, 1),
        ('"""HOME;\nOPEN;"""', 4, 14),
        ('"HOME;"', 4, 12),
        ("  'HOME;'", 4, 14),
    ],
)
def test_program_position_is_where_the_string_content_starts(program_source: str, line: int, column: int):
    text = f'version = 1\nrobot = "er4pc"\ncontrol_points = []\nprogram = {program_source}\n'
    workspace = loaded(text)
    assert (workspace.program_line, workspace.program_column) == (line, column)
    _, diagnostics = parse_program(
        "GP Q;", first_line=workspace.program_line, first_column=workspace.program_column, known_points=[]
    )
    assert diagnostics[0].line == line


def test_a_diagnostic_in_a_one_line_program_points_at_the_word_in_the_file():
    text = 'version = 1\nprogram = "GS FRONT P1 P2 P3 P9;"\n[points]\n' + "".join(
        f"P{n} = {{ joints = [0, 90, 0, 0, 0] }}\n" for n in range(1, 5)
    )
    workspace = loaded(text)
    _, diagnostics = parse_program(
        workspace.program,
        first_line=workspace.program_line,
        first_column=workspace.program_column,
        known_points=workspace.points,
    )
    assert covered(text, only(diagnostics)) == "P9"


def test_an_empty_program_loads():
    workspace = loaded('version = 1\nprogram = """\n"""\n')
    assert workspace.program == ""
    assert workspace.points == {} and workspace.control_points == []


def test_a_missing_version_is_read_as_version_1_with_a_warning():
    workspace, diagnostics = load_text('program = ""\n')
    assert workspace is not None
    diagnostic = only(diagnostics)
    assert (diagnostic.severity, diagnostic.code) == ("warning", "invalid-file")


def test_points_may_be_written_as_sub_tables():
    workspace = loaded('version = 1\nprogram = ""\n[points.P1]\njoints = [1, 2, 3, 4, 5]\n')
    assert workspace.points["P1"].joints == (1.0, 2.0, 3.0, 4.0, 5.0)


P1_LINE = "P1 = { joints = [0.0, 120.2, -95.0, -88.8, 0.0] }"
CONTROL = '["P1", "P2", "P3", "P4"]'
PARAMETER, FILE = "invalid-parameter", "invalid-file"
LIMITS = "[points]\nP1"  # where a [limits] table goes in COMPLETE_EXAMPLE

# Each bad input: (text in COMPLETE_EXAMPLE, its replacement, code, severity, what the diagnostic covers,
# a part of its message).
# fmt: off
BAD_INPUTS = [
    ("granularity = 50", "granularity = 0", PARAMETER, "error", "granularity",
     "granularity must be an integer from 1 to 100000, got 0"),
    ("granularity = 50", "granularity = 100001", PARAMETER, "error", "granularity", "got 100001"),
    ("granularity = 50", "granularity = 50.0", PARAMETER, "error", "granularity", "got 50.0"),
    ("granularity = 50", 'granularity = "50"', PARAMETER, "error", "granularity", 'got "50"'),
    ("tension = 0.5", "tension = 1.5", PARAMETER, "warning", "tension", "outside the usual 0…1"),
    ("tension = 0.5", 'tension = "tight"', PARAMETER, "error", "tension",
     'tension must be a number from -10 to 10, got "tight"'),
    ("tension = 0.5", "tension = nan", PARAMETER, "error", "tension", "got nan"),
    # bounded where the planner's arithmetic stays finite (9e307 made NaN samples), huge integers included
    ("tension = 0.5", "tension = 9e307", PARAMETER, "error", "tension",
     "tension must be a number from -10 to 10, got 9e+307"),
    ("tension = 0.5", f"tension = -1{'0' * 400}", PARAMETER, "error", "tension", "got -1000000"),
    ("granularity = 50", f"granularity = {'9' * 309}", PARAMETER, "error", "granularity", "got 999999"),
    ("max_joint_step = 10.0", "max_joint_step = 361", PARAMETER, "error", "max_joint_step",
     "max_joint_step must be a number greater than 0 and at most 360, got 361"),
    ("max_joint_step = 10.0", f"max_joint_step = {'7' * 400}", PARAMETER, "error", "max_joint_step", "got 777"),
    ('elbow = "up"', 'elbow = "sideways"', PARAMETER, "error", "elbow",
     'elbow must be "up" or "down", got "sideways"'),
    ('strategy = "two-pass"', 'strategy = "fast"', PARAMETER, "error", "strategy",
     'strategy must be "two-pass" or "fused", got "fast"'),
    ("max_joint_step = 10.0", "max_joint_step = 0", PARAMETER, "error", "max_joint_step",
     "max_joint_step must be a number greater than 0 and at most 360, got 0"),
    ("max_joint_step = 10.0", "max_joint_step = inf", PARAMETER, "error", "max_joint_step", "got inf"),
    ("ghost_gripper = true", "ghost_gripper = 1", PARAMETER, "error", "ghost_gripper",
     "ghost_gripper must be true or false, got 1"),
    ("show_tcp = true", 'show_tcp = "yes"', PARAMETER, "error", "show_tcp", 'got "yes"'),
    ("tension = 0.5", "tension = 0.5\ntenshun = 2", PARAMETER, "warning", "tenshun",
     "unknown key 'tenshun' in parameters (did you mean tension?)"),
    ('robot = "er4pc"', 'robot = "er5"', FILE, "error", "robot", 'unknown robot "er5"'),
    ('robot = "er4pc"', 'robot = "er4pc"\nauthor = nan', FILE, "error", "author", "holds nan"),
    ('robot = "er4pc"', 'robot = "er4pc"\nauther = "me"', FILE, "warning", "auther", "unknown key 'auther'"),
    ("P5 = { xyz", "5P = { xyz", FILE, "error", "5P", 'point name "5P" must be a letter'),
    ("P5 = { xyz", "Home = { xyz", FILE, "error", "Home", "is the command HOME"),
    ("P5 = { xyz", "Up = { xyz", FILE, "error", "Up", "point name 'Up' is the approach UP, so a program could never"),
    (P1_LINE, "P1 = { joints = [0.0, 120.2, -95.0, -88.8] }", FILE, "error", "joints",
     "joints must be 5 finite numbers (base, shoulder, elbow, pitch, roll), got 4"),
    (P1_LINE, "P1 = { joints = [0.0, 120.2, -95.0, -88.8, inf] }", FILE, "error", "joints", "inf"),
    (P1_LINE, 'P1 = { joints = [0.0, "a", -95.0, -88.8, 0.0] }', FILE, "error", "joints", '"a"'),
    (P1_LINE, "P1 = { joints = [0.0, 120.2, -95.0, -88.8, 0.0], xyz = [1, 2, 3] }", FILE, "error", "P1",
     "point P1 has both joints and xyz"),
    (P1_LINE, "P1 = { jionts = [0.0, 120.2, -95.0, -88.8, 0.0] }", FILE, "error", "P1",
     "point P1 has neither joints nor xyz (it has jionts; did you mean joints?)"),
    (P1_LINE, "P1 = 5", FILE, "error", "P1", "point P1 must be a table, got 5"),
    (P1_LINE, "P1 = { joints = [0.0, 120.2, -95.0, -88.8, 0.0], pitch = 3 }", FILE, "warning", "pitch",
     "taught as joints, so its pitch 3 is ignored"),
    ("xyz = [300.0, 100.0, 200.0]", "xyz = [300.0, 100.0]", FILE, "error", "xyz",
     "point P2: xyz must be 3 finite numbers (x, y, z), got 2"),
    ("pitch = -90.0", 'pitch = "down"', FILE, "error", "pitch",
     'point P2: pitch must be a finite number of degrees, got "down"'),
    ("roll = 0.0", "roll = -inf", FILE, "error", "roll", "got -inf"),
    ("roll = 0.0", f"roll = {'9' * 309}", FILE, "error", "roll", "of at most ±1e+06, got 999"),
    ("xyz = [300.0, 100.0, 200.0]", f"xyz = [300.0, 1{'0' * 400}, 200.0]", FILE, "error", "xyz",
     "point P2: xyz value 1000000"),
    ("roll = 0.0", "roll = 0.0, colour = 1", FILE, "warning", "colour", "unknown key 'colour'"),
    (CONTROL, '["P1", "P10", "P3", "P4"]', "unknown-point", "error", '"P10"',
     "control_points names unknown point 'P10'; the workspace defines P1, P2, P3, P4, P5 (did you mean P1?)"),
    (CONTROL, '["P1", 2, "P3", "P4"]', FILE, "error", "2", "control_points must hold point names, got 2"),
    (CONTROL, '"P1 P2"', FILE, "error", "control_points",
     'control_points must be a list of point names, got "P1 P2"'),
    ("granularity = 50", "granularity = 50\nspeed = 700", PARAMETER, "error", "speed",
     "speed must be a number from 0.1 to 600, got 700"),
    ("granularity = 50", "granularity = 50\nacceleration = 0", PARAMETER, "error", "acceleration",
     "acceleration must be a number from 1 to 20000, got 0"),
    ("granularity = 50", "granularity = 50\njoint_speed = 101", PARAMETER, "error", "joint_speed",
     "joint_speed must be a number from 0.1 to 100, got 101"),
    (LIMITS, "[limits]\njoint_speed = [20, 26, 26, 80]\n\n" + LIMITS, PARAMETER, "error", "joint_speed",
     "limits.joint_speed must be 5 numbers (base, shoulder, elbow, pitch, roll), got 4"),
    (LIMITS, "[limits]\njoint_speed = 20\n\n" + LIMITS, PARAMETER, "error", "joint_speed", "got 20"),
    (LIMITS, '[limits]\njoint_speed = [20, 26, "fast", 80, 103]\n\n' + LIMITS, PARAMETER, "error",
     "joint_speed", 'limits.joint_speed must be finite numbers of deg/s, got "fast"'),
    (LIMITS, "[limits]\njoint_speed = [20, 26, nan, 80, 103]\n\n" + LIMITS, PARAMETER, "error",
     "joint_speed", "got nan"),
    (LIMITS, "[limits]\njoint_acceleration = [57, 57, 0, 172, 172]\n\n" + LIMITS, PARAMETER, "error",
     "joint_acceleration", "must be from 0.01 to 1e+06 deg/s², got 0"),
    (LIMITS, f"[limits]\njoint_acceleration = [57, 57, 57, 172, {'9' * 400}]\n\n" + LIMITS, PARAMETER,
     "error", "joint_acceleration", "got 9999"),
    (LIMITS, "[limits]\njoint_sped = [20, 26, 26, 80, 103]\n\n" + LIMITS, PARAMETER, "warning",
     "joint_sped", "unknown key 'joint_sped' in limits (did you mean joint_speed?)"),
]
# fmt: on


@pytest.mark.parametrize(
    ("old", "new", "code", "severity", "covers", "message"),
    BAD_INPUTS,
    ids=[new.split("\n")[-1][:40] for _, new, *_ in BAD_INPUTS],
)
def test_each_bad_value_gives_one_positioned_diagnostic(old, new, code, severity, covers, message):
    assert old in COMPLETE_EXAMPLE
    text = COMPLETE_EXAMPLE.replace(old, new, 1)
    workspace, diagnostics = load_text(text)
    diagnostic = only(diagnostics)
    assert (diagnostic.code, diagnostic.severity) == (code, severity)
    assert covered(text, diagnostic) == covers
    assert message in diagnostic.message
    assert diagnostic.hint
    assert workspace is not None
    assert workspace.dumps() == text


def test_limits_override_the_arms_speeds_and_slow_or_speed_the_plan():
    from virbot_tui.core.check import check_workspace

    program = COMPLETE_EXAMPLE.replace("GS FRONT P1 P2 P3 P4;\nGP P5;", "GP P3;\nHOME;")
    slower = program.replace(LIMITS, "[limits]\njoint_speed = [10, 13, 13, 40, 50]\n\n" + LIMITS)
    workspace = loaded(slower)
    assert workspace.robot().max_joint_speed == (10.0, 13.0, 13.0, 40.0, 50.0)
    assert workspace.robot().max_joint_acceleration == ER4PC().max_joint_acceleration  # the table's
    durations = [check_workspace(loaded(text)).plan.duration for text in (program, slower)]
    assert durations[1] > 1.5 * durations[0]


def test_a_bad_parameter_falls_back_to_its_default_and_the_rest_is_still_read():
    text = COMPLETE_EXAMPLE.replace("granularity = 50", "granularity = -3").replace("tension = 0.5", "tension = 0.3")
    workspace, diagnostics = load_text(text)
    assert workspace is not None
    assert workspace.parameters.granularity == DEFAULT_PARAMETERS.granularity
    assert workspace.parameters.tension == 0.3
    assert [d.code for d in diagnostics] == ["invalid-parameter"]


def test_a_bad_point_is_left_out_and_its_control_point_entry_too():
    text = COMPLETE_EXAMPLE.replace("xyz = [300.0, 100.0, 200.0]", "xyz = [300.0]")
    workspace, diagnostics = load_text(text)
    assert workspace is not None
    assert "P2" not in workspace.points
    assert workspace.control_points == ["P1", "P3", "P4"]
    assert len(diagnostics) == 1


@pytest.mark.parametrize(
    ("old", "new", "covers", "message"),
    [
        ("tension = 0.5", "tension = = 0.5", "=", "not valid TOML: Invalid value"),
        ("P2 = { xyz", "P1 = { xyz", "P1", "'P1' is defined twice"),
        ("[points]", "[points]\n[points]", "points", "table [points] is declared twice"),
        ("pitch = -90.0", "pitch = -90.0, pitch = 0.0", "", "'pitch' is defined twice in this inline table"),
        ("version = 1", "version = 2", "version", "unknown workspace version 2; this virbot reads version 1"),
        ("version = 1", 'version = "1"', "version", 'version must be a whole number, got "1"'),
        ('program = """', 'programme = """', "", "the workspace has no program"),
        (
            'program = """\nGS FRONT P1 P2 P3 P4;\nGP P5;\n"""',
            "program = 5",
            "program",
            "program must be a string",
        ),
    ],
)
def test_a_structural_problem_gives_no_workspace_and_a_positioned_error(old, new, covers, message):
    text = COMPLETE_EXAMPLE.replace(old, new, 1)
    workspace, diagnostics = load_text(text)
    assert workspace is None
    errors = [d for d in diagnostics if d.is_error]
    assert len(errors) == 1, diagnostics
    assert errors[0].code == "invalid-file"
    assert message in errors[0].message
    if covers:
        assert covered(text, errors[0]) == covers
    assert_inside(text, diagnostics)


@pytest.mark.parametrize("table", ["points", "parameters"])
def test_points_or_parameters_that_are_not_tables_give_no_workspace(table: str):
    text = f'version = 1\nprogram = ""\n{table} = 3\n'
    workspace, diagnostics = load_text(text)
    diagnostic = only(diagnostics)
    assert workspace is None
    assert diagnostic.message == f"{table} must be a table, got 3"
    assert covered(text, diagnostic) == table


def test_not_toml_is_reported_where_tomllib_found_it():
    text = "version = 1\nprogram = ''\n[parameters\n"
    workspace, diagnostics = load_text(text)
    diagnostic = only(diagnostics)
    assert workspace is None
    assert (diagnostic.code, diagnostic.line) == ("invalid-file", 3)
    assert diagnostic.message.startswith("not valid TOML: ")


def test_arrays_nested_deeper_than_python_reads_give_no_workspace_and_say_where():
    workspace, diagnostics = load_text("a = " + "[" * 5000 + "]" * 5000 + "\n")
    diagnostic = only(diagnostics)
    assert workspace is None and (diagnostic.line, diagnostic.column) == (1, 5 + 4999)
    assert diagnostic.message == "arrays or tables nested 5,000 deep here: too deep to read"


def test_an_integer_too_long_for_python_is_reported_at_the_integer():
    digits = "9" * 5000
    text = f'# {digits}\nrobot = "er4pc {digits}"\nnote = """\n{digits}\n"""\nversion = {digits}\nprogram = ""\n'
    workspace, diagnostics = load_text(text)
    diagnostic = only(diagnostics)
    assert workspace is None
    assert (diagnostic.line, diagnostic.column, diagnostic.end_column) == (6, 11, 5011)
    assert diagnostic.message == "'version' holds an integer of 5,000 digits, more than the 4,300 Python reads"


def test_a_key_defined_twice_is_reported_at_its_second_definition_even_after_a_long_string():
    text = 'version = 1\nprogram = """\nHOME;\n"""\nprogram = """\nOPEN;\n"""\n'
    diagnostic = only(load_text(text)[1])
    assert (diagnostic.line, diagnostic.column, diagnostic.end_column) == (5, 1, 8)
    assert diagnostic.message == "'program' is defined twice"


def test_a_key_of_five_thousand_parts_is_refused_at_the_key_when_read_and_when_edited():
    text = 'version = 1\nprogram = """\nHOME;\n"""\n[parameters]\n' + ".".join(["a"] * 5000) + " = 1\n"
    for editable in (False, True):
        workspace, diagnostics = loads_workspace(text, editable=editable)
        assert workspace is None
        assert [(d.line, d.column, d.message) for d in diagnostics] == [
            (6, 1, f"a dotted key of more than {MOST_KEY_PARTS} parts")
        ]


def test_a_long_name_is_shortened_in_every_message_about_it():
    name = "Q" * 100_000
    text = (
        f'version = 1\ncontrol_points = ["{name}"]\nprogram = "GP {name};"\n'
        f"[points]\n{name} = {{ joints = [0, 0, 0, 0, 0] }}\n"
    )
    workspace, diagnostics = load_text(text)
    shown = "'QQQQQQQQQQQQQQQQQQQQQQQQ…' (100,000 characters)"
    messages = [d.message for d in diagnostics]
    assert messages == [f"point name {shown} is too long: a name has at most 64 characters"]
    assert all(len(d.message) + len(d.hint) < 300 for d in diagnostics)
    with pytest.raises(ValueError, match="no point named 'QQQQQQQQQQQQQQQQQQQQQQQQ…' \\(100,000 characters\\)$"):
        workspace.delete_point(name)
    with pytest.raises(ValueError, match="is too long: a name has at most 64 characters$"):
        TaughtPoint(name, joints=(0.0, 0.0, 0.0, 0.0, 0.0))


def test_an_unterminated_string_is_reported_inside_the_file():
    text = 'version = 1\nprogram = """\nGS'
    workspace, diagnostics = load_text(text)
    assert workspace is None
    assert_inside(text, diagnostics)


def test_load_workspace_reads_a_real_file_past_its_byte_order_mark_and_a_save_keeps_the_mark(tmp_path: Path):
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + COMPLETE_EXAMPLE.encode())
    workspace, diagnostics = load_workspace(path)
    assert workspace is not None and diagnostics == []
    assert workspace.path == path and workspace.dumps() == COMPLETE_EXAMPLE
    workspace.set_parameter("tension", 0.4)
    save_workspace(workspace)
    assert path.read_bytes() == b"\xef\xbb\xbf" + COMPLETE_EXAMPLE.replace("tension = 0.5", "tension = 0.4").encode()


def test_a_directory_raises_workspace_error_with_one_line(tmp_path: Path):
    with pytest.raises(WorkspaceError) as raised:
        load_workspace(tmp_path)
    assert str(raised.value) == f"{tmp_path}: is a directory, not a workspace file"


def test_a_missing_file_raises_workspace_error(tmp_path: Path):
    with pytest.raises(WorkspaceError, match="no such file"):
        load_workspace(tmp_path / "absent.toml")


def test_a_file_that_is_not_utf8_raises_workspace_error_at_the_byte(tmp_path: Path):
    path = tmp_path / "latin1.toml"
    path.write_bytes('version = 1\nname = "é"; program = "caf\xe9"\n'.encode().replace(b"caf\xc3\xa9", b"caf\xe9"))
    with pytest.raises(WorkspaceError) as raised:
        load_workspace(path)
    assert str(raised.value) == f"{path}:2:27: not UTF-8 text (byte 0xe9)"  # columns in characters: é is one


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads files whatever their permissions")
def test_an_unreadable_file_raises_workspace_error(tmp_path: Path):
    path = write(tmp_path, COMPLETE_EXAMPLE)
    path.chmod(0)
    with pytest.raises(WorkspaceError, match="permission denied"):
        load_workspace(path)


# -- editing -------------------------------------------------------------------------------------------------


def test_set_parameter_edits_the_value_and_keeps_the_comment():
    workspace = loaded()
    assert workspace.set_parameter("granularity", "200") == 200
    assert workspace.parameters.granularity == 200
    assert "granularity = 200        # samples per segment, 1 … 100000\n" in workspace.dumps()
    with pytest.raises(ValueError, match="got 0"):
        workspace.set_parameter("granularity", 0)
    assert workspace.parameters.granularity == 200


def test_set_parameter_creates_the_table_when_the_file_has_none():
    workspace = loaded('version = 1\nprogram = ""\n')
    workspace.set_parameter("elbow", "down")
    assert tomllib.loads(workspace.dumps())["parameters"] == {"elbow": "down"}


def test_set_point_keeps_the_inline_form_and_the_comment():
    workspace = loaded()
    workspace.set_point(TaughtPoint("P1", joints=(1, 2, 3, 4, 5)))
    assert (
        "P1 = { joints = [1.0, 2.0, 3.0, 4.0, 5.0] }                 # base, shoulder, elbow, pitch, roll\n"
        in workspace.dumps()
    )
    workspace.set_point(TaughtPoint("P1", xyz=(1, 2, 3), pitch=-45))
    assert "P1 = { xyz = [1.0, 2.0, 3.0], pitch = -45.0, roll = 0.0 }" in workspace.dumps()
    assert workspace.points["P1"].is_cartesian


def test_a_new_point_goes_at_the_end_of_points():
    workspace = loaded()
    workspace.set_point(TaughtPoint("P6", xyz=(0, 300, 300)))
    assert list(tomllib.loads(workspace.dumps())["points"]) == ["P1", "P2", "P3", "P4", "P5", "P6"]
    assert list(workspace.points)[-1] == "P6"
    assert workspace.dumps().endswith("P6 = { xyz = [0.0, 300.0, 300.0], pitch = 0.0, roll = 0.0 }\n")


def test_a_new_point_stays_in_points_when_another_table_follows():
    text = 'version = 1\nprogram = ""\n\n[points]\nP1 = { joints = [0, 0, 0, 0, 0] }\n\n[parameters]\n'
    text += 'elbow = "up"\n'
    workspace = loaded(text)
    workspace.set_point(TaughtPoint("P2", joints=(1, 1, 1, 1, 1)))
    reread = tomllib.loads(workspace.dumps())
    assert list(reread["points"]) == ["P1", "P2"]
    assert reread["parameters"] == {"elbow": "up"}


def test_a_point_written_as_a_sub_table_stays_a_sub_table():
    workspace = loaded('version = 1\nprogram = ""\n[points.P1]\njoints = [1, 2, 3, 4, 5]  # taught\n')
    workspace.set_point(TaughtPoint("P1", joints=(5, 4, 3, 2, 1)))
    assert "[points.P1]\njoints = [5.0, 4.0, 3.0, 2.0, 1.0]\n" in workspace.dumps()
    assert loaded(workspace.dumps()).points["P1"].joints == (5.0, 4.0, 3.0, 2.0, 1.0)


def test_set_point_refuses_a_name_the_program_could_never_use():
    workspace = loaded()
    with pytest.raises(ValueError, match="is the command CLOSE"):
        workspace.set_point(TaughtPoint("close", joints=(0, 0, 0, 0, 0)))
    with pytest.raises(ValueError, match="is the approach BACK"):
        workspace.set_point(TaughtPoint("Back", joints=(0, 0, 0, 0, 0)))
    assert workspace.dumps() == COMPLETE_EXAMPLE


BAD_NUMBERS = [10**400, -(10**400), float("nan"), float("-inf"), 1e300, np.float32(1e38), 1 + 2j, "1", None, True]


@pytest.mark.parametrize("value", BAD_NUMBERS, ids=repr)
@pytest.mark.parametrize("field", ["joints", "xyz", "pitch", "roll"])
def test_a_point_refuses_any_value_a_file_could_not_hold_naming_the_field_and_the_value(field: str, value):
    fields = {"joints": dict(joints=(value, 0, 0, 0, 0)), "xyz": dict(xyz=(value, 0, 0))}
    given = fields.get(field, {"xyz": (300, 0, 300), field: value})
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # and no numpy warning on the way
        with pytest.raises(ValueError, match=rf"point P1: {field}(\[0\])? must be a finite number .* got "):
            TaughtPoint("P1", **given)


def test_a_point_keeps_what_it_is_given_as_floats():
    point = TaughtPoint("P1", joints=np.array([1, 2, 3, 4, 5], dtype=np.int64), pitch=np.float32(0.5))
    assert point.joints == (1.0, 2.0, 3.0, 4.0, 5.0) and all(type(value) is float for value in point.joints)
    assert TaughtPoint("P2", xyz=(10**6, -(10**6), 0)).xyz == (1e6, -1e6, 0.0)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda w: w.set_point("P1"), 'set_point takes a TaughtPoint, got "P1"'),
        (lambda w: w.set_parameter(5, 50), "a parameter name is text, got 5"),
        (
            lambda w: w.set_parameter("granularity", 10**400),
            "granularity must be an integer from 1 to 100000, got 1000",
        ),
        (lambda w: w.set_parameter("tension", 1 + 2j), r"tension must be a number from -10 to 10, got \(1\+2j\)"),
        (lambda w: w.set_parameter("tension", np.float64("nan")), "tension must be a finite number, got nan"),
        (lambda w: w.set_program(None), "the program must be text, got None"),
        (lambda w: w.set_program(b"GP P1;"), "the program must be text, got b'GP P1;'"),
        (lambda w: w.set_control_points("P1"), 'control points are a list of point names, got "P1"'),
        (lambda w: w.set_control_points(["P1", 5]), "a control point must be text, got 5"),
        (lambda w: w.rename_point(None, "Q1"), "the point to rename must be text, got None"),
        (lambda w: w.rename_point("P1", 7), "the new name must be text, got 7"),
        (lambda w: w.delete_point(["P1"]), r'the point to delete must be text, got \["P1"\]'),
    ],
)
def test_every_edit_of_the_api_refuses_bad_input_with_a_value_error_naming_it(edit, message: str):
    workspace = loaded()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match=message):
            edit(workspace)
    assert workspace.dumps() == COMPLETE_EXAMPLE


def test_rename_point_keeps_its_place_and_renames_its_uses():
    text = COMPLETE_EXAMPLE.replace("GP P5;", "GP P5; # P1 in a comment stays\nGP UP P1;")
    workspace = loaded(text)
    workspace.rename_point("P1", "Pick")
    expected = (
        text.replace('["P1",', '["Pick",')
        .replace("GS FRONT P1", "GS FRONT Pick")
        .replace("GP UP P1;", "GP UP Pick;")
        .replace("P1 = { joints", "Pick = { joints")
    )
    assert workspace.dumps() == expected
    assert list(workspace.points) == ["Pick", "P2", "P3", "P4", "P5"]
    assert workspace.points["Pick"].name == "Pick"
    assert workspace.control_points == ["Pick", "P2", "P3", "P4"]
    assert workspace.program.startswith("GS FRONT Pick P2")
    assert loaded(expected).points["Pick"] == workspace.points["Pick"]


def test_rename_point_renames_a_sub_table_header():
    workspace = loaded('version = 1\nprogram = ""\n[points.P1]\njoints = [1, 2, 3, 4, 5]\n')
    workspace.rename_point("P1", "Start")
    assert workspace.dumps() == 'version = 1\nprogram = ""\n[points.Start]\njoints = [1, 2, 3, 4, 5]\n'
    assert list(workspace.points) == ["Start"]


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("P9", "P10", "no point named 'P9'"),
        ("P1", "P2", "already exists"),
        ("P1", "2x", "must be a letter"),
        ("P1", "FRONT", "is the approach FRONT"),
        ("P1", "free", "is the approach FREE"),
        ("P1", "gs", "is the command GS"),
    ],
)
def test_rename_point_refuses_bad_names(old: str, new: str, message: str):
    workspace = loaded()
    with pytest.raises(ValueError, match=message):
        workspace.rename_point(old, new)
    assert workspace.dumps() == COMPLETE_EXAMPLE


def test_delete_point_removes_it_and_its_control_point_entries():
    workspace = loaded()
    workspace.delete_point("P2")
    assert "P2 =" not in workspace.dumps()
    assert workspace.control_points == ["P1", "P3", "P4"]
    assert "P2" not in workspace.points
    reloaded, diagnostics = load_text(workspace.dumps())
    assert reloaded is not None and diagnostics == []


def test_set_control_points_writes_the_list_and_refuses_unknown_points():
    workspace = loaded()
    workspace.set_control_points(["P5", "P4", "P3", "P2", "P1"])
    assert 'control_points = ["P5", "P4", "P3", "P2", "P1"]   # the Control Points list' in workspace.dumps()
    with pytest.raises(ValueError, match="unknown point 'P9'"):
        workspace.set_control_points(["P1", "P9"])
    assert workspace.control_points == ["P5", "P4", "P3", "P2", "P1"]


def test_set_program_writes_a_multi_line_string():
    workspace = loaded()
    workspace.set_program("HOME;\nGS UP P1 P2 P3 P4;\nOPEN;\n")
    assert 'program = """\nHOME;\nGS UP P1 P2 P3 P4;\nOPEN;\n"""\n' in workspace.dumps()
    assert (workspace.program_line, workspace.program_column) == (5, 1)
    assert loaded(workspace.dumps()).program == workspace.program


def test_set_program_moves_a_one_line_program_to_its_own_lines():
    workspace = loaded('version = 1\nprogram = "HOME;"\n')
    assert (workspace.program_line, workspace.program_column) == (2, 12)
    workspace.set_program("OPEN;")
    assert workspace.dumps() == 'version = 1\nprogram = """\nOPEN;"""\n'
    assert (workspace.program_line, workspace.program_column) == (3, 1)


def test_set_program_keeps_a_literal_string_literal():
    workspace = loaded("version = 1\nprogram = '''\nHOME;\n'''\n")
    workspace.set_program("OPEN; # a \\ backslash\n")
    assert workspace.dumps() == "version = 1\nprogram = '''\nOPEN; # a \\ backslash\n'''\n"


def test_set_program_escapes_what_a_basic_string_cannot_hold():
    workspace = loaded('version = 1\nprogram = """\n"""\n')
    text = 'HOME; # say """hi""" \\ "\n'
    workspace.set_program(text)
    assert loaded(workspace.dumps()).program == text


@settings(max_examples=150, deadline=None)
@given(st.text(st.characters(exclude_categories=["Cs"])))
def test_any_program_text_survives_a_dump_and_reload(text: str):
    workspace = new_workspace()
    workspace.set_program(text)
    assert loaded(workspace.dumps()).program == text


def test_a_program_that_cannot_be_stored_is_refused():
    workspace = new_workspace()
    with pytest.raises(ValueError, match="cannot store"):
        workspace.set_program("HOME; \ud800")
    assert workspace.program == ""


def test_new_workspace_is_empty_and_valid():
    workspace = new_workspace()
    assert workspace.path is None
    assert (workspace.points, workspace.control_points, workspace.program) == ({}, [], "")
    assert workspace.parameters == DEFAULT_PARAMETERS
    assert loaded(workspace.dumps()).parameters == DEFAULT_PARAMETERS


def test_reading_without_editing_skips_tomlkit_until_the_first_edit():
    nested = COMPLETE_EXAMPLE.replace("version = 1\n", "version = 1\nextra = " + "[" * 200 + "]" * 200 + "\n")
    workspace, diagnostics = loads_workspace(nested, editable=False)  # tomlkit refuses 200 nested arrays
    assert workspace is not None and [d.code for d in diagnostics] == ["invalid-file"]  # the unknown key's warning
    assert workspace.dumps() == nested and workspace.point_names() == ["P1", "P2", "P3", "P4", "P5"]
    with pytest.raises(NotEditable, match="the file cannot be edited safely: TOML value nested more than 100"):
        workspace.set_parameter("tension", 0.4)
    refused, diagnostics = loads_workspace(nested)
    assert refused is None and "cannot be edited safely" in only(diagnostics).message
    workspace = loaded()
    workspace.set_parameter("tension", 0.4)
    assert workspace.dumps() == COMPLETE_EXAMPLE.replace("tension = 0.5", "tension = 0.4")


# -- saving ------------------------------------------------------------------------------------------------


def test_save_writes_the_edited_document_and_keeps_comments(tmp_path: Path):
    path = write(tmp_path, COMPLETE_EXAMPLE)
    workspace, _ = load_workspace(path)
    assert workspace is not None
    workspace.set_parameter("tension", 0.4)
    assert save_workspace(workspace) == path
    assert path.read_text(encoding="utf-8") == COMPLETE_EXAMPLE.replace("tension = 0.5", "tension = 0.4")
    assert list(tmp_path.iterdir()) == [path]


def test_save_of_an_unmodified_workspace_gives_the_same_bytes(tmp_path: Path):
    data = COMPLETE_EXAMPLE.replace("\n", "\r\n").encode()
    path = tmp_path / "crlf.toml"
    path.write_bytes(data)
    workspace, diagnostics = load_workspace(path)
    assert workspace is not None and diagnostics == []
    save_workspace(workspace)
    assert path.read_bytes() == data


def test_save_keeps_the_file_mode(tmp_path: Path):
    path = write(tmp_path, COMPLETE_EXAMPLE)
    path.chmod(0o640)
    workspace, _ = load_workspace(path)
    assert workspace is not None
    save_workspace(workspace)
    assert stat.S_IMODE(path.stat().st_mode) == 0o640


def test_save_through_a_symlink_keeps_the_link_and_notices_a_change_to_what_it_points_to(tmp_path: Path):
    target = write(tmp_path, COMPLETE_EXAMPLE, "real.toml")
    link = tmp_path / "link.toml"
    link.symlink_to(target)
    workspace, _ = load_workspace(link)
    assert workspace is not None
    workspace.set_parameter("elbow", "down")
    save_workspace(workspace)
    assert link.is_symlink()
    assert 'elbow = "down"' in target.read_text(encoding="utf-8")
    target.write_text(COMPLETE_EXAMPLE + "# theirs\n", encoding="utf-8")
    with pytest.raises(SaveRefused, match="changed on disk"):
        save_workspace(workspace, target)


def test_save_writes_through_the_one_atomic_writer_that_keeps_owner_and_refuses_read_only(tmp_path: Path):
    path = write(tmp_path, COMPLETE_EXAMPLE)
    if os.geteuid() == 0:
        os.chown(path, 1234, 5678)
    path.chmod(0o444)
    workspace, _ = load_workspace(path)
    assert workspace is not None
    workspace.set_parameter("elbow", "down")
    with pytest.raises(WorkspaceError, match="read-only"):
        save_workspace(workspace)
    assert path.read_text(encoding="utf-8") == COMPLETE_EXAMPLE
    path.chmod(0o644)
    save_workspace(workspace)
    assert 'elbow = "down"' in path.read_text(encoding="utf-8")
    if os.geteuid() == 0:
        assert (path.stat().st_uid, path.stat().st_gid) == (1234, 5678)


def test_save_as_writes_a_new_file_and_remembers_it(tmp_path: Path):
    workspace = new_workspace()
    with pytest.raises(ValueError, match="give a path"):
        save_workspace(workspace)
    path = tmp_path / "new.toml"
    assert save_workspace(workspace, path) == path
    assert workspace.path == path
    reloaded, diagnostics = load_workspace(path)
    assert reloaded is not None and diagnostics == []


def test_a_file_that_failed_to_load_is_never_written_over(tmp_path: Path):
    broken = COMPLETE_EXAMPLE.replace("version = 1", "version = 7")
    path = write(tmp_path, broken)
    workspace, diagnostics = load_workspace(path)
    assert workspace is None and diagnostics
    with pytest.raises(ValueError, match="did not load"):
        save_workspace(workspace, path)  # type: ignore[arg-type]
    assert path.read_text(encoding="utf-8") == broken
    assert list(tmp_path.iterdir()) == [path]


@pytest.mark.parametrize(
    ("content", "why"),
    [
        (COMPLETE_EXAMPLE.replace("version = 1", "version = 7"), "1:1: unknown workspace version 7"),
        ("keep me\n", "1:6: not valid TOML: Expected '='"),
        (b"\xff\x00 binary", "not UTF-8 text"),
    ],
    ids=["another-version", "text", "binary"],
)
def test_a_save_onto_a_file_that_does_not_load_is_refused_unless_told_to_overwrite(
    tmp_path: Path, content: str | bytes, why: str
):
    path = tmp_path / "broken.toml"
    data = content if isinstance(content, bytes) else content.encode()
    path.write_bytes(data)
    other = loaded()
    with pytest.raises(SaveRefused, match=f"refusing to save over {path}: it is not a workspace .*{why}") as refusal:
        save_workspace(other, path)
    assert refusal.value.kind == "not-a-workspace"
    assert path.read_bytes() == data and list(tmp_path.iterdir()) == [path]
    assert other.path == Path("example.toml")
    save_workspace(other, path, overwrite=True)
    assert path.read_text(encoding="utf-8") == COMPLETE_EXAMPLE


def test_a_save_onto_another_workspace_an_empty_file_or_a_device_is_not_refused(tmp_path: Path):
    other = write(tmp_path, COMPLETE_EXAMPLE.replace("tension = 0.5", "tension = 0.25"), "other.toml")
    empty = write(tmp_path, "", "empty.toml")
    workspace = loaded()
    for path in (other, empty):
        check_save_target(workspace, path)
        save_workspace(workspace, path)
        assert path.read_text(encoding="utf-8") == COMPLETE_EXAMPLE
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    check_save_target(workspace, fifo)  # never read: a FIFO would block


def test_a_file_changed_on_disk_since_it_was_loaded_is_not_saved_over_unless_told(tmp_path: Path):
    path = write(tmp_path, COMPLETE_EXAMPLE)
    workspace, _ = load_workspace(path)
    assert workspace is not None
    theirs = COMPLETE_EXAMPLE.replace("tension = 0.5", "tension = 0.9")
    path.write_text(theirs, encoding="utf-8")
    workspace.set_parameter("granularity", 10)
    with pytest.raises(SaveRefused, match="has changed on disk since it was loaded or saved here") as refusal:
        save_workspace(workspace)
    assert refusal.value.kind == "changed-on-disk"
    assert path.read_text(encoding="utf-8") == theirs
    save_workspace(workspace, overwrite=True)
    assert "granularity = 10" in path.read_text(encoding="utf-8")
    workspace.set_parameter("granularity", 20)
    save_workspace(workspace)  # what it saved itself is no change on disk
    assert "granularity = 20" in path.read_text(encoding="utf-8")


def test_a_file_rewritten_with_the_same_bytes_or_removed_since_loading_saves_normally(tmp_path: Path):
    path = write(tmp_path, COMPLETE_EXAMPLE)
    workspace, _ = load_workspace(path)
    assert workspace is not None
    path.unlink()
    path.write_text(COMPLETE_EXAMPLE, encoding="utf-8")  # a new inode and time, the same content
    save_workspace(workspace)
    path.unlink()
    save_workspace(workspace)
    assert path.read_text(encoding="utf-8") == COMPLETE_EXAMPLE


def test_the_lines_an_edit_adds_to_a_crlf_file_end_in_crlf(tmp_path: Path):
    path = tmp_path / "crlf.toml"
    path.write_bytes(COMPLETE_EXAMPLE.replace("\n", "\r\n").encode())
    workspace, _ = load_workspace(path)
    assert workspace is not None
    workspace.set_point(TaughtPoint("P9", joints=(0.0, 90.0, -90.0, 0.0, 0.0)))
    workspace.set_program("GS FRONT P1 P2 P3 P4;\nGP P9;\n")
    save_workspace(workspace)
    data = path.read_bytes()
    assert b"P9 = { joints = [0.0, 90.0, -90.0, 0.0, 0.0] }\r\n" in data and b"GP P9;\r\n" in data
    assert data.count(b"\n") == data.count(b"\r\n")
    reloaded, _ = load_workspace(path)
    assert reloaded.program == "GS FRONT P1 P2 P3 P4;\nGP P9;\n"


def test_a_file_with_mixed_endings_keeps_each_line_s_and_adds_lines_with_the_dominant_one(tmp_path: Path):
    lines = COMPLETE_EXAMPLE.splitlines(keepends=True)
    mixed = "".join(line if index % 4 == 1 else line.replace("\n", "\r\n") for index, line in enumerate(lines))
    path = tmp_path / "mixed.toml"
    path.write_bytes(mixed.encode())
    workspace, _ = load_workspace(path)
    assert workspace is not None
    workspace.set_point(TaughtPoint("P9", joints=(0.0, 90.0, -90.0, 0.0, 0.0)))
    save_workspace(workspace)
    assert path.read_bytes() == (mixed + "P9 = { joints = [0.0, 90.0, -90.0, 0.0, 0.0] }\r\n").encode()
    lf_file = write(tmp_path, mixed.replace("\r\n", "\n").replace("version = 1\n", "version = 1\r\n"), "lf.toml")
    workspace, _ = load_workspace(lf_file)
    workspace.set_point(TaughtPoint("P9", joints=(0.0, 90.0, -90.0, 0.0, 0.0)))
    save_workspace(workspace)
    assert lf_file.read_bytes().endswith(b"0.0] }\n") and lf_file.read_bytes().startswith(b"version = 1\r\n")


def test_a_failed_save_leaves_no_temporary_file_and_the_target_untouched(tmp_path: Path):
    target = tmp_path / "occupied.toml"
    target.mkdir()
    (target / "inside").write_text("keep", encoding="utf-8")
    workspace = loaded()
    with pytest.raises(WorkspaceError, match="cannot save"):
        save_workspace(workspace, target)
    assert [path.name for path in tmp_path.iterdir()] == ["occupied.toml"]
    assert (target / "inside").read_text(encoding="utf-8") == "keep"
    assert workspace.path == Path("example.toml")


def test_saving_into_a_missing_folder_raises_workspace_error(tmp_path: Path):
    with pytest.raises(WorkspaceError, match="cannot save"):
        save_workspace(loaded(), tmp_path / "missing" / "w.toml")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_saving_into_a_read_only_folder_raises_and_leaves_the_file(tmp_path: Path):
    path = write(tmp_path, COMPLETE_EXAMPLE)
    workspace, _ = load_workspace(path)
    assert workspace is not None
    workspace.set_parameter("granularity", 10)
    tmp_path.chmod(0o555)
    try:
        with pytest.raises(WorkspaceError, match="cannot save"):
            save_workspace(workspace)
    finally:
        tmp_path.chmod(0o755)
    assert path.read_text(encoding="utf-8") == COMPLETE_EXAMPLE
    assert list(tmp_path.iterdir()) == [path]


# -- robustness ------------------------------------------------------------------------------------------

TOML_CHARACTERS = st.sampled_from(list("\"'[]{}=,.#\n ;xP0123456789-+eaintrufls\\")) | st.characters()


def mutated_example() -> st.SearchStrategy[str]:
    return mutations(COMPLETE_EXAMPLE, TOML_CHARACTERS, max_edits=6)


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.text() | mutated_example() | with_extreme_numbers(COMPLETE_EXAMPLE))
def test_no_text_makes_the_loader_raise_and_every_position_lies_inside_the_file(text: str):
    workspace, diagnostics = load_text(text)
    assert_inside(text, diagnostics)
    if workspace is not None:
        assert workspace.dumps() == text
        assert 1 <= workspace.program_line <= len(text.split("\n"))
        _, program_diagnostics = parse_program(
            workspace.program,
            first_line=workspace.program_line,
            first_column=workspace.program_column,
            known_points=workspace.points,
        )
        if '"""\n' in text and "\\" not in text:  # a verbatim program: its positions are exact
            assert_inside(text, program_diagnostics)


def test_a_coordinate_too_large_for_an_arm_is_refused_with_its_value():
    text = (
        'version = 1\nprogram = """\nGP UP P1;\n"""\n[points]\n'
        "P1 = { xyz = [1e300, 0.0, 150.0], pitch = -90.0, roll = 0.0 }\n"
    )
    workspace, diagnostics = loads_workspace(text)
    assert workspace is not None and "P1" not in workspace.points
    (diagnostic,) = diagnostics
    assert diagnostic.line == 6 and "1e+300 is too large" in diagnostic.message


def test_the_program_position_stays_right_through_every_kind_of_edit():
    from virbot_tui.core.workspace.source_map import SourceMap

    text = (
        'version = 1\ncontrol_points = ["P1"]\nprogram = "GP P1;"\n[parameters]\ngranularity = 50\n'
        "[points]\nP1 = { xyz = [300.0, 0.0, 300.0] }\n"
    )
    workspace, _ = loads_workspace(text)

    def assert_position_is_current():
        assert (workspace.program_line, workspace.program_column) == SourceMap(workspace.dumps()).program_start()

    assert_position_is_current()
    workspace.set_program("GP P1;\nHOME;\n")  # a one-line string becomes a multi-line one
    assert_position_is_current()
    workspace.set_program("GP P1;\n")
    assert_position_is_current()
    workspace.set_point(TaughtPoint("P2", joints=(0.0, 90.0, -90.0, 0.0, 0.0)))
    workspace.set_control_points(["P1", "P2"])
    workspace.set_parameter("granularity", 20)
    workspace.rename_point("P2", "Q2")
    workspace.delete_point("Q2")
    assert_position_is_current()
    workspace.document["control_points"].multiline(True)  # a list spread over lines moves the program down
    workspace.set_control_points(["P1", "P1"])  # a longer list is written again, on one line
    assert_position_is_current()


# -- the Control Points approach -------------------------------------------------------------------------------


def test_the_approach_is_read_in_any_case_and_is_none_when_the_file_has_none():
    assert loaded().approach is None
    with_key = COMPLETE_EXAMPLE.replace("program =", 'approach = "up"\nprogram =')
    assert loaded(with_key).approach is Approach.UP


@pytest.mark.parametrize(("value", "expected"), [('"FORNT"', "(did you mean FRONT?)"), ("3", "got 3")])
def test_a_bad_approach_is_an_error_at_its_key_and_is_left_out(value, expected):
    text = COMPLETE_EXAMPLE.replace("program =", f"approach = {value}\nprogram =")
    workspace, diagnostics = load_text(text)
    problem = only(diagnostics)
    assert workspace is not None and workspace.approach is None
    assert (problem.severity, problem.line, covered(text, problem)) == ("error", 4, "approach")
    assert (
        problem.message.startswith("approach must be one of FRONT, UP, BACK, FIXED, FREE")
        and expected in problem.message
    )


def test_set_approach_writes_the_key_before_the_tables_and_none_takes_it_out_again():
    workspace = loaded()
    workspace.set_approach(Approach.BACK)
    text = workspace.dumps()
    assert tomllib.loads(text)["approach"] == "BACK"
    assert text.index('approach = "BACK"') < text.index("[parameters]")
    reread = loaded(text)
    assert reread.approach is Approach.BACK and reread.program_line == workspace.program_line
    workspace.set_approach(None)
    assert workspace.dumps() == COMPLETE_EXAMPLE and workspace.approach is None


def test_a_new_workspace_says_its_approach():
    assert new_workspace().approach is Approach.FRONT


def test_a_reordered_control_points_list_keeps_its_layout_and_comments():
    text = COMPLETE_EXAMPLE.replace(
        'control_points = ["P1", "P2", "P3", "P4"]   # the Control Points list of the editor',
        'control_points = [\n  "P1",  # the start\n  "P2",\n  "P3",\n  "P4",\n]',
    )
    workspace = loaded(text)
    workspace.set_control_points(["P2", "P1", "P3", "P4"])
    assert 'control_points = [\n  "P2",  # the start\n  "P1",\n  "P3",\n  "P4",\n]' in workspace.dumps()
    assert tomllib.loads(workspace.dumps())["control_points"] == ["P2", "P1", "P3", "P4"]
    assert workspace.control_points == ["P2", "P1", "P3", "P4"]


def test_boxes_are_added_edited_and_deleted_in_the_file_keeping_its_comments():
    text = (
        new_workspace().dumps()
        + '\n[[obstacles]]  # the feeder\nname = "feeder"\nmin = [0.0, 0.0, 0.0]\nmax = [1.0, 1.0, 1.0]\n'
    )
    workspace, problems = loads_workspace(text)
    assert workspace is not None and not problems
    workspace.set_obstacle(None, Obstacle("wall", (0.0, 300.0, 0.0), (500.0, 320.0, 400.0)))
    workspace.set_obstacle(0, Obstacle("feeder", (0.0, 0.0, 0.0), (2.0, 2.0, 2.0)))
    with pytest.raises(ValueError, match="already exists"):
        workspace.set_obstacle(1, Obstacle("feeder", (0.0, 0.0, 0.0), (2.0, 2.0, 2.0)))
    with pytest.raises(ValueError, match="name"):
        workspace.set_obstacle(None, Obstacle(" ", (0.0, 0.0, 0.0), (2.0, 2.0, 2.0)))
    read, problems = loads_workspace(workspace.dumps())
    assert read.obstacles == workspace.obstacles and [box.high for box in read.obstacles] == [
        (2.0,) * 3,
        (500.0, 320.0, 400.0),
    ]
    assert "# the feeder" in workspace.dumps() and not problems
    workspace.delete_obstacle(0)
    workspace.delete_obstacle(0)
    assert "obstacles" not in tomllib.loads(workspace.dumps()) and workspace.obstacles == ()
    with pytest.raises(ValueError, match="no box 1"):
        workspace.delete_obstacle(0)


def test_boxes_written_inline_are_left_for_the_file():
    text = (
        new_workspace()
        .dumps()
        .replace("program =", 'obstacles = [{ name = "a", min = [0.0, 0.0, 0.0], max = [1.0, 1.0, 1.0] }]\nprogram =')
    )
    workspace, problems = loads_workspace(text)
    assert workspace is not None and len(workspace.obstacles) == 1, problems
    with pytest.raises(ValueError, match="edit them in the file"):
        workspace.set_obstacle(0, Obstacle("a", (0.0, 0.0, 0.0), (2.0, 2.0, 2.0)))

"""The ``virbot`` command, run for real in a subprocess on real files."""

from __future__ import annotations

import csv
import io
import json
import os
import re
import subprocess
import sys
import tempfile
import warnings
from pathlib import Path

import numpy as np
import pytest
from conftest import REPOSITORY, virbot
from fuzzing import EXTREME_NUMBERS, with_extreme_numbers
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import virbot_tui
from virbot_tui.cli import main
from virbot_tui.core.diagnostics import CODES
from virbot_tui.core.planning import CSV_COLUMNS

# file:line:col: severity[code]: message (REFERENCE §6)
DIAGNOSTIC_LINE = re.compile(
    r"^(?P<file>[^:]+):(?P<line>\d+):(?P<column>\d+): (?P<severity>error|warning)"
    r"\[(?P<code>[a-z-]+)\]: \S.*$"
)
DIAGNOSTIC_FIELDS = {"file", "severity", "code", "line", "column", "end_column", "message", "hint", "caused"}
INTEGER_COLUMNS = ("sample", "line", "statement", "segment", "gripper")

POINTS = """
[points]
P1 = { joints = [-18.4, 35.3, -88.3, 53.1, 0.0] }
P2 = { joints = [-6.1, 50.6, -89.8, 39.2, 0.0] }
P3 = { xyz = [470.0, 50.0, 380.0], pitch = 0.0, roll = 0.0 }
P4 = { xyz = [450.0, 150.0, 300.0], pitch = 0.0, roll = 0.0 }
far = { xyz = [700.0, 0.0, 300.0], pitch = 0.0, roll = 0.0 }
# both reachable, but the straight line between them passes too close to the base for the wrist
table_right = { xyz = [240.0, -150.0, 200.0], pitch = 0.0, roll = 0.0 }
table_left = { xyz = [240.0, 150.0, 200.0], pitch = 0.0, roll = 0.0 }
"""


def workspace(program: str, granularity: int = 50) -> str:
    return (
        f'version = 1\nrobot = "er4pc"\ncontrol_points = ["P1", "P2", "P3", "P4"]\n'
        f'program = """\n{program}\n"""\n\n[parameters]\ngranularity = {granularity}\nspeed = 40.0\n{POINTS}'
    )


# 1 HOME sample, g for the GP, (4 - 1)·g for the GS and 1 for CLOSE
CLEAN = workspace("GP FRONT P1;\nGS FRONT P1 P2 P3 P4;\nCLOSE;")
WARNING_ONLY = workspace("GS FRONT P1 P2 P3 P4;")  # implicit-move: the arm starts at HOME
WITH_ERRORS = workspace("GP FRONT P1;\nGS FRONT P1 P2 P3;\nGP FRONT far;")
# every control point reachable: only the path, found while streaming, is in error
LATE_PATH_ERROR = workspace("GP FRONT P1;\nGP FRONT table_right;\nGP FRONT table_left;")


def samples_of(granularity: int) -> int:
    return 1 + granularity + 3 * granularity + 1


def text(result: subprocess.CompletedProcess, stream: str = "stdout") -> str:
    return getattr(result, stream).decode()


def assert_no_traceback(result: subprocess.CompletedProcess) -> None:
    assert "Traceback" not in text(result, "stderr"), text(result, "stderr")


@pytest.fixture
def files(tmp_path: Path) -> Path:
    for name, content in (
        ("clean.toml", CLEAN),
        ("warning.toml", WARNING_ONLY),
        ("errors.toml", WITH_ERRORS),
        ("late.toml", LATE_PATH_ERROR),
    ):
        (tmp_path / name).write_text(content)
    return tmp_path


def read_csv(data: bytes) -> tuple[list[str], np.ndarray]:
    rows = list(csv.reader(io.StringIO(data.decode())))
    return rows[0], np.array(rows[1:], dtype=float)


# ---------------------------------------------------------------------------------------------------------
# check


def test_check_speaks_the_reference_voice_and_exits_by_severity(files: Path) -> None:
    result = virbot("check", "errors.toml", cwd=files)
    assert result.returncode == 1
    reported = [line for line in text(result).splitlines() if not line.startswith("    hint: ")]
    every = [line.removeprefix("    caused: ") for line in reported]  # a folded one too: its place, severity, code
    assert reported and all(DIAGNOSTIC_LINE.match(line) for line in every), reported
    assert {DIAGNOSTIC_LINE.match(line)["file"] for line in every} == {"errors.toml"}  # as typed
    codes = {DIAGNOSTIC_LINE.match(line)["code"] for line in every}
    assert {"gs-too-few-points", "unreachable-point", "joint-jump"} <= codes
    errors = sum(" error[" in line for line in reported if not line.startswith(" "))  # a folded one is not counted
    assert text(result, "stderr").splitlines()[-1] == f"{errors} errors, 0 warnings in 1 file"

    # warnings alone still pass
    result = virbot("check", "clean.toml", "warning.toml", cwd=files)
    assert result.returncode == 0
    assert DIAGNOSTIC_LINE.match(text(result).splitlines()[0])["code"] == "implicit-move"
    assert text(result, "stderr").splitlines()[-1] == "0 errors, 1 warning in 2 files"


def test_check_json_gives_every_field_of_every_diagnostic(files: Path) -> None:
    result = virbot("check", "--format", "json", "errors.toml", "clean.toml", cwd=files)
    assert result.returncode == 1
    reports = json.loads(result.stdout)
    assert [report["file"] for report in reports] == ["errors.toml", "clean.toml"]
    with_errors, clean = reports
    assert clean["diagnostics"] == [] and clean["errors"] == 0
    assert clean["duration_s"] > 0 and with_errors["duration_s"] is None  # a program with errors does not run
    assert with_errors["errors"] == len(with_errors["diagnostics"]) > 0
    for diagnostic in with_errors["diagnostics"]:
        assert set(diagnostic) == DIAGNOSTIC_FIELDS
        assert diagnostic["file"] == "errors.toml" and diagnostic["code"] in CODES
        assert diagnostic["severity"] in ("error", "warning") and diagnostic["message"] and diagnostic["hint"]
        assert 1 <= diagnostic["column"] < diagnostic["end_column"] and diagnostic["line"] >= 1


def test_check_json_gives_an_unreadable_file_every_field_of_a_report(files: Path) -> None:
    result = virbot("check", "--format", "json", "missing.toml", "clean.toml", cwd=files)
    assert result.returncode == 2
    unreadable, clean = json.loads(result.stdout)
    assert set(unreadable) == set(clean) | {"error"}  # a script reads duration_s of every report
    assert unreadable["duration_s"] is None and unreadable["errors"] == 1 and unreadable["diagnostics"] == []
    assert unreadable["error"] == "missing.toml: no such file"


# A point behind the base, below the table top, that the arm cannot reach: the line to it fails on its way too.
CASCADE = (
    'version = 1\nprogram = """\nGP UP P1;\nGP UP behind;\nHOME;\n"""\n[points]\n'
    "P1 = { xyz = [350.0, 0.0, 150.0], pitch = -90.0, roll = 0.0 }\n"
    "behind = { xyz = [-400.0, 0.0, -150.0], pitch = -90.0, roll = 0.0 }\n"
)


def test_check_folds_what_a_failure_causes_under_it_and_counts_it_once(tmp_path: Path) -> None:
    (tmp_path / "cascade.toml").write_text(CASCADE)
    result = virbot("check", "cascade.toml", cwd=tmp_path)
    assert result.returncode == 1
    lines = [line for line in text(result).splitlines() if not line.startswith("    hint: ")]
    assert [DIAGNOSTIC_LINE.match(line)["code"] for line in lines if not line.startswith(" ")] == [
        "speed-limited",
        "unreachable-point",
        "not-checked",
    ]
    first = lines.index(next(line for line in lines if "[unreachable-point]" in line))
    assert lines[first].startswith("cascade.toml:4:7: error[unreachable-point]: behind is out of reach")
    folded = [line.removeprefix("    caused: ") for line in lines[first + 1 : first + 4]]
    assert [DIAGNOSTIC_LINE.match(line)["code"] for line in folded] == ["joint-limit", "collision", "joint-jump"]
    assert all(line.startswith("cascade.toml:4:1: error[") for line in folded)
    assert lines[first + 4].startswith("cascade.toml:5:1: warning[not-checked]: not checked: the arm's pose")
    assert text(result, "stderr").splitlines()[-1] == "1 error, 2 warnings in 1 file"

    reports = json.loads(virbot("check", "--format", "json", "cascade.toml", cwd=tmp_path).stdout)
    (report,) = reports
    assert (report["errors"], report["warnings"]) == (1, 2)
    cause = next(d for d in report["diagnostics"] if d["code"] == "unreachable-point")
    assert [(d["line"], d["code"]) for d in cause["caused"]] == [
        (4, "joint-limit"),
        (4, "collision"),
        (4, "joint-jump"),
    ]
    assert all(set(d) == DIAGNOSTIC_FIELDS - {"file"} and d["caused"] == [] for d in cause["caused"])


def test_unreadable_files_exit_2_with_one_line_each(files: Path) -> None:
    (files / "latin1.toml").write_bytes("program = 'caf\xe9'".encode("latin-1"))
    result = virbot("check", "missing.toml", ".", "latin1.toml", "clean.toml", cwd=files)
    assert result.returncode == 2
    assert_no_traceback(result)
    lines = text(result, "stderr").splitlines()
    assert lines[:3] + lines[4:] == [
        "virbot: missing.toml: no such file",
        "virbot: .: is a directory, not a workspace file",
        "virbot: latin1.toml:1:15: not UTF-8 text (byte 0xe9)",
        "0 errors, 0 warnings in 1 file; 3 files could not be read",
    ]
    assert re.fullmatch(r"clean\.toml: the program takes \d+\.\d s", lines[3]), lines[3]
    for command in ("run", "plot"):
        result = virbot(command, "missing.toml", cwd=files)
        assert (result.returncode, text(result, "stderr")) == (2, "virbot: missing.toml: no such file\n")
    result = virbot("check", "", "missing.toml", "--format", "json", cwd=files)
    assert result.returncode == 2
    assert "virbot: an empty file name" in text(result, "stderr")
    reports = json.loads(text(result, "stdout"))
    assert [(r["file"], r["errors"], r["warnings"], r["diagnostics"]) for r in reports] == [
        ("", 1, 0, []),
        ("missing.toml", 1, 0, []),
    ]


@pytest.mark.parametrize(
    ("content", "reported"),
    [
        (
            'version = 1\nprogram = """\nHOME;\n"""\nprogram = """\nOPEN;\n"""\n',
            "bad.toml:5:1: error[invalid-file]: 'program' is defined twice",
        ),
        (
            'robot = "er4pc"\nversion = ' + "9" * 5000 + '\nprogram = ""\n',
            "bad.toml:2:11: error[invalid-file]: 'version' holds an integer of 5,000 digits, more than the 4,300 "
            "Python reads",
        ),
        (
            'version = 1\nprogram = "HOME;"\n[parameters]\n' + ".".join(["a"] * 5000) + " = 1\n",
            "bad.toml:4:1: error[invalid-file]: a dotted key of more than 32 parts",
        ),
        (
            'version = 1\nprogram = """\nGP ' + "P" * 5_000_000 + ';\n"""\n',
            "bad.toml:3:4: error[unknown-point]: unknown point 'PPPPPPPPPPPPPPPPPPPPPPPP…' (5,000,000 characters); "
            "the workspace defines no points",
        ),
    ],
    ids=["program-twice", "5000-digit-version", "5000-part-key", "5-MB-point-name"],
)
def test_check_reports_a_value_python_or_tomllib_balks_at_where_it_is_and_briefly(
    tmp_path: Path, content: str, reported: str
) -> None:
    (tmp_path / "bad.toml").write_text(content)
    result = virbot("check", "bad.toml", cwd=tmp_path)
    assert text(result).splitlines()[0] == reported
    assert len(result.stdout) + len(result.stderr) < 1000


# ---------------------------------------------------------------------------------------------------------
# run


def test_run_writes_the_csv_columns_and_every_sample(files: Path) -> None:
    result = virbot("run", "clean.toml", "--out", "samples.csv", cwd=files)
    assert result.returncode == 0, text(result, "stderr")
    assert result.stdout == b""
    assert f"{samples_of(50)} samples" in text(result, "stderr")
    data = (files / "samples.csv").read_bytes()
    header, table = read_csv(data)
    assert header == list(CSV_COLUMNS)
    assert len(table) == samples_of(50)
    first_row = data.decode().splitlines()[1].split(",")
    for name in INTEGER_COLUMNS:
        assert re.fullmatch(r"-?\d+", first_row[CSV_COLUMNS.index(name)])
    assert np.array_equal(table[:, 0], np.arange(len(table)))
    gs = table[table[:, CSV_COLUMNS.index("statement")] == 1]
    assert len(gs) == 3 * 50 and np.allclose(gs[:49, CSV_COLUMNS.index("u")], np.arange(1, 50) / 50)
    assert table[-1, CSV_COLUMNS.index("gripper")] == 0  # CLOSE

    result = virbot("run", "clean.toml", "--granularity", "20", cwd=files)  # to stdout
    assert result.returncode == 0
    assert len(read_csv(result.stdout)[1]) == samples_of(20)


def test_run_times_every_sample_and_speed_and_acceleration_override_the_file(files: Path) -> None:
    durations = []
    for options in ((), ("--speed", "20"), ("--speed", "20", "--acceleration", "50")):
        result = virbot("run", "clean.toml", *options, cwd=files)
        assert result.returncode == 0, text(result, "stderr")
        _, table = read_csv(result.stdout)
        t = table[:, CSV_COLUMNS.index("t")]
        assert CSV_COLUMNS.index("t") == CSV_COLUMNS.index("gripper") + 1
        assert t[0] == 0 and (np.diff(t) >= 0).all()
        durations.append(t[-1])
        assert re.search(r"3 statements taking \d+\.\d s", text(result, "stderr")), text(result, "stderr")
    assert durations[0] < durations[1] < durations[2]
    result = virbot("run", "clean.toml", "--speed", "0", cwd=files)
    assert result.returncode == 2 and "--speed" in text(result, "stderr")


def test_json_and_npz_agree_with_the_csv(files: Path) -> None:
    for name in ("samples.csv", "samples.json", "samples.npz"):  # the format follows the suffix
        assert virbot("run", "clean.toml", "--out", name, cwd=files).returncode == 0
    _, table = read_csv((files / "samples.csv").read_bytes())

    document = json.loads((files / "samples.json").read_text())
    assert set(document) == {"columns", "samples", "diagnostics", "summary"}
    assert document["columns"] == list(CSV_COLUMNS)
    assert np.array_equal(np.array(document["samples"], dtype=float), table)
    assert document["diagnostics"] == []
    assert document["summary"]["samples"] == len(table) and document["summary"]["statements"] == 3
    assert document["summary"]["path_length_mm"] > 0

    assert document["summary"]["duration_s"] == pytest.approx(table[-1, CSV_COLUMNS.index("t")], abs=1e-6)

    arrays = np.load(files / "samples.npz")
    assert set(arrays.files) == {"pose", "joints", "line", "statement", "segment", "u", "gripper", "status", "t"}
    columns = {name: table[:, i] for i, name in enumerate(CSV_COLUMNS)}
    assert np.allclose(arrays["pose"], table[:, 5:10], atol=1e-6)
    assert np.allclose(arrays["joints"], table[:, 10:15], atol=1e-6)
    assert np.allclose(arrays["u"], columns["u"], rtol=1e-5, atol=1e-9)
    assert np.allclose(arrays["t"], columns["t"], atol=1e-6)
    for name in ("line", "statement", "segment", "gripper"):
        assert np.array_equal(arrays[name], columns[name])
    assert (arrays["status"] == 0).all()


def test_fused_and_two_pass_write_identical_samples(files: Path) -> None:
    outputs = {}
    for strategy in ("two-pass", "fused"):
        result = virbot("run", "clean.toml", "--strategy", strategy, "--granularity", "2000", cwd=files)
        assert result.returncode == 0, text(result, "stderr")
        outputs[strategy] = result.stdout
    assert outputs["two-pass"] == outputs["fused"]
    assert len(outputs["fused"].splitlines()) == 1 + samples_of(2000)  # more than one fused chunk

    result = virbot("run", "clean.toml", "--strategy", "fused", "--format", "npz", cwd=files)
    assert np.load(io.BytesIO(result.stdout))["pose"].shape == (samples_of(50), 5)


def test_a_program_with_errors_writes_no_samples(files: Path) -> None:
    previous = files / "previous.csv"
    previous.write_text("the previous run\n")
    for program in ("errors.toml", "late.toml"):
        for strategy in ("two-pass", "fused"):
            result = virbot("run", program, "--strategy", strategy, "--out", "previous.csv", cwd=files)
            assert result.returncode == 1
            assert " error[" in text(result, "stderr")
    assert previous.read_text() == "the previous run\n"
    # streamed into a temporary file, which goes when the error turns up at the end
    result = virbot("run", "late.toml", "--strategy", "fused", "--out", "new.npz", cwd=files)
    assert result.returncode == 1
    assert sorted(path.name for path in files.iterdir()) == [
        "clean.toml",
        "errors.toml",
        "late.toml",
        "previous.csv",
        "warning.toml",
    ]  # no temporary file left

    result = virbot("run", "errors.toml", cwd=files)  # two-pass to stdout: nothing before validation ends
    assert (result.returncode, result.stdout) == (1, b"")


def test_bad_options_are_usage_errors(files: Path) -> None:
    for arguments, complaint in (
        (["run", "clean.toml", "--granularity", "0"], "granularity must be an integer from 1 to 100000"),
        (["run", "clean.toml", "--tension", "nan"], "tension must be a finite number, got nan"),
        # the NaN samples of 1e308 (issue 10): bounded where the arithmetic stays exact
        (["run", "clean.toml", "--tension=1e308"], "tension must be a number from -10 to 10, got 1e+308"),
        (["run", "clean.toml", "--tension=-1e308"], "got -1e+308"),
        (["run", "clean.toml", "--out", "no/such/folder/x.csv"], "cannot write no/such/folder/x.csv"),
        (["run", "clean.toml", "--out", "clean.toml"], "refusing to write samples over the workspace"),
        (
            ["plot", "clean.toml", "--width", "12"],
            "--width 12 is too narrow for three views side by side: give --width 34",
        ),
        (["clean.toml", "extra"], "unrecognized arguments: extra"),
        (["chek", "clean.toml"], "unknown command 'chek': did you mean 'check'?"),  # not a FILE: none is there
        # alone, not a new workspace named chek: the way to start one is said
        (["chek"], "did you mean 'check'? (no file 'chek' to open either); to start a new workspace of that name"),
        (["frobnicate", "a"], "the commands are check, run, export, plot, bench"),
        # an option virbot does not have, before any command: not "the arguments are required: COMMAND"
        (["--quiet"], "unknown option '--quiet': before a COMMAND, virbot takes --help and --version"),
        (["--verison"], "unknown option '--verison': did you mean '--version'?"),
        (["-x", "check", "clean.toml"], "unknown option '-x': before a COMMAND, virbot takes --help and --version"),
    ):
        result = virbot(*arguments, cwd=files)
        assert result.returncode == 2, arguments
        assert complaint in text(result, "stderr"), text(result, "stderr")
        assert_no_traceback(result)
    assert (files / "clean.toml").read_text() == CLEAN


def test_a_closed_pipe_ends_the_run_quietly(files: Path) -> None:
    command = [sys.executable, "-m", "virbot_tui", "run", "clean.toml", "--granularity", "5000"]
    process = subprocess.Popen(
        command,
        cwd=files,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env={**os.environ, "PYTHONPATH": str(REPOSITORY)},
    )
    assert process.stdout.readline().decode().strip() == ",".join(CSV_COLUMNS)
    process.stdout.close()  # as `head -1` does
    assert process.wait(timeout=120) == 1
    assert process.stderr.read() == b""
    process.stderr.close()


# ---------------------------------------------------------------------------------------------------------
# plot


@pytest.mark.parametrize("view", ["top", "front", "side", "all"])
def test_plot_draws_each_view_in_braille(files: Path, view: str) -> None:
    result = virbot("plot", "clean.toml", "--view", view, "--width", "90", cwd=files)
    assert result.returncode == 0, text(result, "stderr")
    drawing = text(result)
    assert any(0x2801 <= ord(character) <= 0x28FF for character in drawing)
    assert "\x1b[" not in drawing  # not a terminal: no colour codes
    lines = drawing.splitlines()
    assert max(len(line) for line in lines) <= 90
    titles = ("top", "front", "side") if view == "all" else (view,)
    assert all(f"{title} (" in lines[0] for title in titles)
    assert "gripper closed" in lines[-1]  # the program ends with CLOSE: the arm is drawn so


def test_plot_joints_draws_the_five_joints_against_time(files: Path) -> None:
    result = virbot("plot", "clean.toml", "--view", "joints", "--width", "90", cwd=files)
    assert result.returncode == 0, text(result, "stderr")
    lines = text(result).splitlines()
    assert len(lines) == 32 and max(len(line) for line in lines) <= 90
    titles = [line for line in lines if re.match(r"j\d ", line)]
    assert [title.split()[1] for title in titles] == ["base", "shoulder", "elbow", "pitch", "roll"]
    assert all("limits" in title and "% of" in title for title in titles)
    assert lines[-1].rstrip().endswith("s")
    result = virbot("plot", "clean.toml", "--view", "joints", "--height", "10", cwd=files)
    assert result.returncode == 2 and "--height 17 or more" in text(result, "stderr")


def test_plot_colours_when_forced_and_reports_errors(files: Path) -> None:
    colour = {"FORCE_COLOR": "1", "TERM": "xterm-256color"}
    result = virbot("plot", "errors.toml", "--width", "100", cwd=files, env=colour)
    assert result.returncode == 1  # drawn, with the unreachable point in red, and the errors listed
    assert "\x1b[" in text(result) and "●" in text(result)
    assert "error[unreachable-point]" in text(result, "stderr")


# ---------------------------------------------------------------------------------------------------------
# the command itself


def test_version_and_help() -> None:
    result = virbot("--version")
    assert (result.returncode, text(result)) == (0, f"virbot {virbot_tui.__version__}\n")
    result = virbot("--help")
    assert result.returncode == 0
    assert all(command in text(result) for command in ("check", "run", "plot", "bench"))
    for command in ("check", "run", "plot"):
        result = virbot(command, "--help")
        assert result.returncode == 0 and f"usage: virbot {command}" in text(result)


def test_headless_commands_never_import_textual(files: Path) -> None:
    script = (
        "import sys\n"
        "from virbot_tui.cli import main\n"
        "codes = [main(['check', 'clean.toml']), main(['run', 'clean.toml', '--out', 'x.csv']),\n"
        "         main(['plot', 'clean.toml', '--width', '60'])]\n"
        "loaded = [m for m in sys.modules if m.split('.')[0] == 'textual']\n"
        "print(codes, loaded, file=sys.stderr)\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", script],
        capture_output=True,
        cwd=files,
        timeout=120,
        env={**os.environ, "PYTHONPATH": str(REPOSITORY)},
    )
    assert text(result, "stderr").splitlines()[-1] == "[0, 0, 0] []"


def test_the_check_summary_comes_last_when_both_streams_go_to_one_pipe() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "virbot_tui", "check", str(REPOSITORY / "programs" / "errors.toml")],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        timeout=60,
    )
    lines = result.stdout.splitlines()
    assert lines[-1].endswith("in 1 file") and "error[" not in lines[-1]
    assert lines[-2].startswith("    hint: ")


# Every numeric field of a workspace: the parameters, and the points' joints, xyz, pitch and roll.
NUMBERS_TEMPLATE = workspace("GP FRONT P1;\nGS FRONT P1 P2 P3 P4;\nCLOSE;", granularity=5).replace(
    "granularity = 5\n", "granularity = 5\ntension = 0.5\nmax_joint_step = 90.0\n"
)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    content=with_extreme_numbers(NUMBERS_TEMPLATE),
    options=st.lists(st.tuples(st.sampled_from(["--tension", "--granularity"]), EXTREME_NUMBERS), max_size=2),
)
def test_no_run_that_exits_0_writes_a_non_finite_value(content: str, options, capsys) -> None:
    """Issue 10 #1, #6: huge integers and huge or tiny floats in any field end in a refusal or in finite
    samples, never in NaN written with exit 0 or in an internal error."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "extreme.toml"
        path.write_text(content)
        out = Path(folder) / "samples.npz"
        arguments = ["run", str(path), "--out", str(out), *(word for option in options for word in option)]
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # no numpy warning reaches the user either
            status = main(arguments)
        errors = capsys.readouterr().err
        assert status in (0, 1, 2) and "internal error" not in errors, errors
        assert (status == 0) == out.exists(), errors
        if status == 0:
            with np.load(out) as samples:
                assert all(np.isfinite(samples[name]).all() for name in ("pose", "joints", "u")), errors


def test_the_command_line_loads_no_numpy_before_a_command_needs_it() -> None:
    script = "import sys, virbot_tui.cli; print(sorted(m for m in ('numpy', 'rich', 'textual') if m in sys.modules))"
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, timeout=60, cwd=REPOSITORY)
    assert text(result).strip() == "[]", text(result, "stderr")

"""virbot export, whatever the format: exit codes as `virbot run`, nothing written on errors, options that the
format does not take refused."""

from __future__ import annotations

import os

import pytest
from export_helpers import PICK_PLACE, REPOSITORY, export, workspace

FORMATS = ("ros2", "kutzer", "csv")


@pytest.mark.parametrize("to", FORMATS)
def test_a_program_with_errors_exports_nothing_and_leaves_the_file_as_it_was(tmp_path, capsys, to):
    out = tmp_path / "robot.out"
    out.write_text("yesterday's export\n")
    out.chmod(0o600)
    code, stdout, err = export(capsys, REPOSITORY / "programs" / "errors.toml", "--to", to, "--out", out)
    assert (code, stdout) == (1, "")
    assert "errors.toml:23:1: error[gs-too-few-points]" in err
    assert out.read_text() == "yesterday's export\n" and out.stat().st_mode & 0o777 == 0o600
    assert os.listdir(tmp_path) == ["robot.out"]
    code, stdout, _ = export(capsys, REPOSITORY / "programs" / "errors.toml", "--to", to)
    assert (code, stdout) == (1, "")


@pytest.mark.parametrize("to", FORMATS)
def test_an_export_goes_to_stdout_or_replaces_the_file_keeping_its_mode(tmp_path, capsys, to):
    """(A program of one ROS 2 goal: several are a file each, see test_export_ros2.)"""
    program = workspace(tmp_path, "GP P6;\nGS FRONT P1 P2 P3 P4;\nHOME;\n") if to == "ros2" else PICK_PLACE
    code, stdout, err = export(capsys, program, "--to", to)
    assert code == 0 and stdout and f"({to}), the program taking" in err and err.rstrip().endswith("stdout")
    assert to == "ros2" or "the program taking 37.6 s" in err
    out = tmp_path / "robot.out"
    out.write_text("old\n")
    out.chmod(0o640)
    assert export(capsys, program, "--to", to, "--out", out)[0] == 0
    assert out.read_text() == stdout and out.stat().st_mode & 0o777 == 0o640


def test_a_fifo_is_written_through(tmp_path, capsys):
    import threading

    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got: list[bytes] = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()))
    reader.start()
    assert export(capsys, PICK_PLACE, "--to", "csv", "--rate", 1, "--out", fifo)[0] == 0
    reader.join(10)
    assert got[0].startswith(b"t,j1,") and fifo.exists()


@pytest.mark.parametrize(
    ("to", "option", "says"),
    [
        ("csv", ["--tolerance", "2"], "--to csv does not take --tolerance (it takes --rate and --max-rows)"),
        ("ros2", ["--max-rows", "5"], "--to ros2 does not take --max-rows"),
        ("csv", ["--max-rows", "0"], "max_rows must be an integer from 1 to 1000000000000, got 0"),
        ("ros2", ["--rate", "50"], "--to ros2 does not take --rate (it takes --tolerance and --joint-names)"),
        ("ros2", ["--sim"], "does not take --sim"),
        ("kutzer", ["--joint-names", "a,b,c,d,e"], "--to kutzer does not take --joint-names"),
        ("csv", ["--rate", "0"], "rate must be a number from 0.1 to 1000, got 0.0"),
        ("csv", ["--rate", "fast"], 'rate must be a number from 0.1 to 1000, got "fast"'),
        ("kutzer", ["--tolerance", "-1"], "tolerance must be a number from 0.01 to 50, got -1.0"),
        ("yaml", [], "invalid choice: 'yaml'"),
    ],
)
def test_an_option_the_format_does_not_take_or_a_bad_value_is_a_usage_error(tmp_path, capsys, to, option, says):
    out = tmp_path / "robot.out"
    code, stdout, err = export(capsys, PICK_PLACE, "--to", to, "--out", out, *option)
    assert (code, stdout) == (2, "") and says in err
    assert not out.exists()


def test_an_unreadable_file_or_an_unwritable_output_is_a_usage_error(tmp_path, capsys):
    code, _, err = export(capsys, tmp_path / "missing.toml", "--to", "csv")
    assert code == 2 and "missing.toml" in err
    code, _, err = export(capsys, PICK_PLACE, "--to", "csv", "--out", tmp_path / "no" / "such.csv")
    assert code == 2 and "does not exist" in err
    code, _, err = export(capsys, PICK_PLACE, "--to", "csv", "--out", PICK_PLACE)
    assert code == 2 and "refusing to write the export over the workspace" in err

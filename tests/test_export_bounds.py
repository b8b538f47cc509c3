"""What an export's format cannot hold is refused before a byte is written (exit 1, no file, a positioned
message): a ROS 2 goal longer than its int32 ``sec``, a fixed-rate CSV of more rows than ``--max-rows``."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
from export_helpers import REPOSITORY, export, planned, workspace

from virbot_tui.core.exports import row_count, trajectory_goals
from virbot_tui.core.exports.ros2 import LONGEST_GOAL_SECONDS

MOVES = "GP P6;\nGP FRONT P1;\nWAIT 2;\nCLOSE;\nGP UP P5;\n"


def tiny_limits(speed: str) -> str:
    """``[limits]`` of joints ``speed`` deg/s, after the [parameters] lines of the test workspace."""
    return f"\n[limits]\njoint_speed = [{speed}, {speed}, {speed}, {speed}, {speed}]"


def test_a_goal_longer_than_ros_s_int32_seconds_is_refused_at_its_statement(tmp_path):
    """Whatever let the plan through: its times scaled up past 2**31 s, the goals are refused, not cast."""
    result = planned(workspace(tmp_path, MOVES))
    samples, robot = result.plan.samples, result.workspace.robot()
    for scale, refused in ((LONGEST_GOAL_SECONDS / samples.duration * 0.999, False), (1e9, True), (1e300, True)):
        scaled = type(samples)(
            *(samples.t * scale if n == "t" else getattr(samples, n) for n in type(samples).__slots__)
        )
        with np.errstate(all="raise"):  # no cast of an out-of-range float may pass silently
            found = trajectory_goals(scaled, result.statements, robot, 1.0)
        assert bool(found.refusals) == refused, scale
        if refused:
            (error,) = found.refusals
            assert error.code == "export-refused" and error.line == 4  # the first GP, which takes the time
            assert "sec is a 32-bit integer, at most 2147483647 s" in error.message and not found.goals
        else:
            assert all(goal.nanoseconds[-1] < 2**31 * 10**9 for goal in found.goals)


@pytest.mark.parametrize("speed", ["1e-8", "1e-300"])
def test_tiny_joint_speeds_export_no_ros2_goal_and_no_csv_of_billions_of_rows(tmp_path, capsys, speed):
    """``joint_speed = [1e-8, …]`` made ``sec`` climb past int32 and end negative, exit 0; 1e-300 exported
    '0 points'. Refused now, by the checks or by the writer, with nothing written."""
    path = workspace(tmp_path, MOVES, parameters=tiny_limits(speed))
    for to in ("ros2", "csv"):
        out = tmp_path / f"out.{to}"
        code, stdout, err = export(capsys, path, "--to", to, "--out", out)
        assert (code, stdout) == (1, "") and "error[" in err and "Warning" not in err, err
        assert not out.exists() and not list(tmp_path.glob("out.*"))


def test_a_csv_of_more_rows_than_max_rows_is_refused_and_the_option_raises_it(tmp_path, capsys):
    path = workspace(tmp_path, MOVES)
    rows = row_count(planned(path).plan.samples, 100.0)
    out = tmp_path / "rows.csv"
    code, stdout, err = export(capsys, path, "--to", "csv", "--out", out, "--max-rows", rows - 1)
    assert (code, stdout) == (1, "") and not out.exists()
    assert f"would be {rows:,} rows of CSV" in err and f"more than --max-rows {rows - 1:,}" in err
    assert "hint: lower --rate, or raise --max-rows" in err
    assert export(capsys, path, "--to", "csv", "--out", out, "--max-rows", rows)[0] == 0
    assert len(out.read_text().splitlines()) == rows + 1  # and the header


def test_hours_of_waits_at_100_hz_are_refused_before_a_byte_is_written(tmp_path):
    """A clean program of WAIT 3600 after WAIT 3600 wrote hundreds of MB with no word (at 199,999 of them
    some 8 TB; so long a program is refused now, but 200 hours are within the longest plan); its rows are counted
    first, and the message says at which statement they pass the limit."""
    path = workspace(tmp_path, "GP P6;\n" + "WAIT 3600;\n" * 200)
    out = tmp_path / "waits.csv"
    result = subprocess.run(
        [sys.executable, "-m", "virbot_tui", "export", path.name, "--to", "csv", "--out", out.name],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(REPOSITORY)},
        timeout=120,
    )
    assert (result.returncode, result.stdout) == (1, ""), result.stderr
    rows = row_count(planned(path).plan.samples, 100.0)
    said = f"would be {rows:,} rows of CSV (about 8.64 GB), more than --max-rows 10,000,000; they pass it here"
    # 10,000,000 rows at 100 Hz: 100,000 s, in the 28th WAIT, on line 4 + 28
    assert f"cell.toml:{4 + 28}:1: error[export-refused]: at 100 Hz the program's 7.2e+05 s {said}" in result.stderr
    assert os.listdir(tmp_path) == ["cell.toml"]


def test_a_slow_rate_with_tiny_limits_ends_at_once(tmp_path):
    """``--rate 0.1`` with tiny limits hung: the rows of a near-infinite plan were counted one by one."""
    path = workspace(tmp_path, MOVES, parameters=tiny_limits("1e-300"))
    result = subprocess.run(
        [sys.executable, "-m", "virbot_tui", "export", path.name, "--to", "csv", "--rate", "0.1"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(REPOSITORY)},
        timeout=60,
    )
    assert (result.returncode, result.stdout) == (1, "") and "error[" in result.stderr

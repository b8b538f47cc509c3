"""virbot export --to csv: the trajectory at a fixed rate, compared with the plan interpolated in time."""

from __future__ import annotations

import io

import numpy as np
import pytest
from export_helpers import PICK_PLACE, export, joints_at, planned

from virbot_tui.core.exports import FIXED_RATE_COLUMNS


def rows_of(text: str) -> np.ndarray:
    header, _, body = text.partition("\n")
    assert header.split(",") == list(FIXED_RATE_COLUMNS)
    return np.loadtxt(io.StringIO(body), delimiter=",", ndmin=2)


@pytest.mark.parametrize("rate", [100.0, 7.0])
def test_rows_are_at_exact_time_steps_with_the_planned_joints_at_those_times(tmp_path, capsys, rate):
    code, text, err = export(capsys, PICK_PLACE, "--to", "csv", "--rate", rate)
    assert code == 0, err
    rows = rows_of(text)
    result = planned(PICK_PLACE)
    duration = result.plan.duration
    k = np.arange(len(rows) - 1)
    np.testing.assert_allclose(rows[:-1, 0], k / rate, rtol=0, atol=1e-9)
    assert rows[-1, 0] == pytest.approx(duration, abs=1e-9) and rows[-2, 0] < duration <= rows[-2, 0] + 1 / rate
    np.testing.assert_allclose(rows[:, 1:6], joints_at(result, rows[:, 0]), atol=2e-6)
    robot = result.workspace.robot()
    np.testing.assert_allclose(rows[:, 7:12], robot.fk(rows[:, 1:6]), atol=1e-5)


def test_the_gripper_switches_as_its_command_starts(capsys):
    rows = rows_of(export(capsys, PICK_PLACE, "--to", "csv", "--rate", 1000)[1])
    samples = planned(PICK_PLACE).plan.samples
    closed = np.flatnonzero(np.diff(samples.gripper) != 0) + 1  # the OPEN and CLOSE samples, 0.5 s after the rest
    switches = np.flatnonzero(np.diff(rows[:, 6]) != 0) + 1
    assert len(switches) == len(closed) == 2
    rests = samples.t[closed - 1]  # where the arm stopped before the command: the first row after it switches
    np.testing.assert_allclose(rows[switches, 0], np.floor(rests * 1000 + 1e-9) / 1000 + 0.001, atol=1e-9)
    assert rows[0, 6] == samples.gripper[0] and rows[-1, 6] == samples.gripper[-1]

"""What the export tests share: workspaces to export, exporting them through the command, and the planned
trajectory to compare with."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from conftest import REPOSITORY

from virbot_tui.cli import main
from virbot_tui.core.check import CheckResult, check_file

PICK_PLACE = REPOSITORY / "programs" / "pick_place.toml"  # SPEED, GP, CLOSE, WAIT, GS, OPEN, HOME

WORKSPACE = """version = 1
robot = "er4pc"
program = \"\"\"
{program}\"\"\"

[parameters]
elbow = "{elbow}"
granularity = {granularity}
max_joint_step = {max_joint_step}
{parameters}

[points]
P1 = {{ xyz = [380.0, -120.0, 300.0], pitch = 0.0, roll = 0.0 }}
P2 = {{ xyz = [420.0, -40.0, 360.0], pitch = 0.0, roll = 30.0 }}
P3 = {{ xyz = [420.0, 40.0, 360.0], pitch = 0.0, roll = 60.0 }}
P4 = {{ xyz = [380.0, 120.0, 300.0], pitch = 0.0, roll = 90.0 }}
P5 = {{ xyz = [300.0, 150.0, 150.0], pitch = -90.0, roll = 0.0 }}
P6 = {{ joints = [0.0, 60.0, -30.0, -30.0, 0.0] }}
"""


def workspace(
    folder: Path,
    program: str,
    *,
    elbow: str = "up",
    granularity: int = 50,
    max_joint_step: float = 10.0,
    parameters: str = "",
    name: str = "cell.toml",
) -> Path:
    """``folder / name``: the points above and ``program``, with ``parameters`` (TOML lines) added."""
    path = folder / name
    path.write_text(
        WORKSPACE.format(
            program=program,
            elbow=elbow,
            granularity=granularity,
            max_joint_step=max_joint_step,
            parameters=parameters,
        )
    )
    return path


def export(capsys, *args: object) -> tuple[int, str, str]:
    """``virbot export …`` in this process: its exit code, stdout and stderr."""
    code = main(["export", *map(str, args)])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def planned(path: Path) -> CheckResult:
    result = check_file(path)
    assert result.ok, [d.format(path.name) for d in result.errors]
    return result


def joints_at(result: CheckResult, times: np.ndarray) -> np.ndarray:
    """``(M, 5)`` degrees: the planned joints at ``times``, linear in time between samples (of samples at one
    time, the last)."""
    samples = result.plan.samples
    last_of_time = np.append(np.diff(samples.t) > 0, True)
    t, joints = samples.t[last_of_time], samples.joints[last_of_time]
    return np.stack([np.interp(times, t, joints[:, j]) for j in range(5)], axis=1)


def line_of(path: Path, text: str) -> int:
    """The line of the file where ``text`` first appears."""
    return next(n for n, line in enumerate(path.read_text().splitlines(), start=1) if text in line)

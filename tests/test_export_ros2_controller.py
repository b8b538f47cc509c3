"""The ROS 2 goals executed on a model of scorbot_ros2's controller (``controller_model``): the TCP the arm
really moves keeps within ``--tolerance`` + 2 mm of the planned path (its distance to the path, so that the
controller's lag along the path is allowed), and the model itself lags a goal that asks too much."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from controller_model import execute
from export_helpers import REPOSITORY, export, planned, workspace
from ros2_goals import (
    BUNDLED,
    GENTLE,
    SPEED_LIMIT,
    distance_to_path,
    goal_files,
    points_of,
    single_document,
    stretch_starts,
)

LAG = 2.0  # mm the controller may add to the tolerance


def executed_distances(capsys, program: Path, out: Path, tolerance: float) -> list[float]:
    """For each goal of ``program``'s export: how far (mm) the TCP the model moves strays from the planned path
    of that goal's stretch of the program, catching up with its last point included."""
    code, _, err = export(capsys, program, "--to", "ros2", "--tolerance", tolerance, "--out", out)
    assert code == 0, err
    result = planned(program)
    samples, robot = result.plan.samples, result.workspace.robot()
    goals = [points_of(single_document(path)) for path in goal_files(out)]
    starts = stretch_starts(samples, result.statements)
    distances = []
    for (times, _, _), start, trace in zip(goals, starts, execute(goals), strict=True):
        stretch = (samples.t >= start - 1e-9) & (samples.t <= start + times[-1] + 1e-9)
        moved = robot.fk(np.degrees(trace))[:, :3]
        distances.append(float(distance_to_path(moved, samples.pose[stretch, :3]).max()))
    return distances


@pytest.mark.parametrize("name", BUNDLED)
def test_every_bundled_program_executed_by_the_controller_stays_near_its_path(tmp_path, capsys, name):
    """0.93, 1.05, 1.19 and 0.98 mm now (the points' velocities chosen for the spline); before the time law
    honoured the joints' accelerations, demo.toml strayed 3.8 mm, mixed.toml 15 mm, pick_place.toml 4.5 mm
    (their plans asked for more than the ER-4pc gives)."""
    distances = executed_distances(capsys, REPOSITORY / "programs" / name, tmp_path / "goal.yaml", 1.0)
    assert max(distances) <= 1.0 + LAG, distances


@pytest.mark.parametrize("tolerance", [0.5, 1.0])
def test_a_plan_within_the_joint_limits_executed_by_the_controller_stays_near_its_path(tmp_path, capsys, tolerance):
    path = workspace(
        tmp_path, "GP P6;\nGP FRONT P1;\nCLOSE;\nGS FRONT P1 P2 P3 P4;\nGP UP P5;\nHOME;\n", parameters=GENTLE
    )
    distances = executed_distances(capsys, path, tmp_path / "goal.yaml", tolerance)
    assert len(distances) == 2 and max(distances) <= tolerance + LAG, distances


def test_the_model_follows_a_slow_goal_and_lags_one_beyond_the_joint_speeds():
    """Base and wrist pitch turn together by 0.5 rad: in 8 s the arm keeps to the joints' straight line and
    ends on the goal; in 1 s the base, clamped at 0.35 rad/s, falls behind the pitch (1.4 rad/s), leaves the
    line and, braking at 1 rad/s² only, overshoots."""
    end = np.array([0.5, 0.0, 0.0, 0.5, 0.0])
    for duration, follows in ((8.0, True), (1.0, False)):
        goal = (np.array([0.0, duration]), np.stack([np.zeros(5), end]), np.zeros((2, 5)))
        (trace,) = execute([goal], record_every=1)
        speeds = np.abs(np.diff(trace, axis=0)) / 0.001
        off_line = np.abs(trace[:, 0] - trace[:, 3]).max()  # rad away from base = pitch
        assert (speeds <= SPEED_LIMIT + 1e-9).all()
        assert (off_line < 0.01) == follows, off_line
        assert (np.abs(trace[-1] - end).max() < 1e-3) == follows, trace[-1]

"""virbot export --to ros2: FollowJointTrajectory goals, read back with PyYAML and checked against the plan."""

from __future__ import annotations

import numpy as np
import yaml
from export_helpers import PICK_PLACE, export, joints_at, line_of, planned, workspace

from virbot_tui.core.exports.decimation import hermite
from virbot_tui.core.planning.samples import Samples
from virbot_tui.core.statements import Gripper
from virbot_tui.output.exports import ROS2_JOINT_NAMES


def goals_of(text: str) -> tuple[list[dict], list[str]]:
    """The goal documents and the comment line right before each."""
    documents = [d for d in yaml.safe_load_all(text) if d is not None]
    comments = [next(line for line in part.splitlines() if line.startswith("# goal")) for part in text.split("---\n")]
    return documents, comments


def seconds(point: dict) -> float:
    return point["time_from_start"]["sec"] + point["time_from_start"]["nanosec"] / 1e9


def stretch_starts(samples: Samples, statements) -> list[float]:
    """When each stretch between gripper commands starts: the program's start, then each OPEN and CLOSE."""
    grips = [i for i, s in enumerate(samples.statement.tolist()) if s >= 0 and isinstance(statements[s], Gripper)]
    return [0.0, *samples.t[grips].tolist()]


def test_pick_and_place_is_one_goal_per_gripper_stretch_with_its_comment(tmp_path, capsys):
    out = tmp_path / "goals.yaml"
    code, _, err = export(capsys, PICK_PLACE, "--to", "ros2", "--out", out)
    assert code == 0, err
    documents, comments = goals_of(out.read_text())
    assert len(documents) == 3
    assert comments[0].startswith("# goal 1 of 3, from the program's start at HOME")
    assert f"after CLOSE at line {line_of(PICK_PLACE, 'CLOSE;')}" in comments[1]
    assert f"after OPEN at line {line_of(PICK_PLACE, 'OPEN;')}" in comments[2]
    assert f"line {line_of(PICK_PLACE, 'GS UP above_pick')}: GS UP above_pick lift over_wall above_place" in comments[1]


def test_the_goals_hold_the_planned_joints_in_radians_at_strictly_increasing_times(tmp_path, capsys):
    out = tmp_path / "goals.yaml"
    assert export(capsys, PICK_PLACE, "--to", "ros2", "--out", out)[0] == 0
    result = planned(PICK_PLACE)
    robot = result.workspace.robot()
    documents, _ = goals_of(out.read_text())
    for document, start in zip(documents, stretch_starts(result.plan.samples, result.statements), strict=True):
        trajectory = document["trajectory"]
        assert trajectory["joint_names"] == list(ROS2_JOINT_NAMES)
        points = trajectory["points"]
        nanoseconds = [p["time_from_start"]["nanosec"] for p in points]
        assert all(0 <= n <= 999_999_999 and isinstance(n, int) for n in nanoseconds)
        times = np.array([seconds(p) for p in points])
        assert times[0] == 0 and (np.diff(times) > 0).all()
        positions = np.array([p["positions"] for p in points])
        np.testing.assert_allclose(positions, np.radians(joints_at(result, start + times)), atol=1e-6)
        velocities = np.abs([p["velocities"] for p in points])
        assert (velocities <= np.radians(robot.max_joint_speed) + 1e-9).all()
        assert points[-1]["velocities"] == [0.0] * 5 and points[0]["velocities"] == [0.0] * 5


def test_the_controller_s_splines_through_the_points_keep_the_tcp_within_the_tolerance(tmp_path, capsys):
    path = workspace(tmp_path, "GP P6;\nGP FRONT P1;\nGS FRONT P1 P2 P3 P4;\nGP UP P5;\nHOME;\n", granularity=100)
    out = tmp_path / "goals.yaml"
    assert export(capsys, path, "--to", "ros2", "--tolerance", 0.5, "--out", out)[0] == 0
    result = planned(path)
    samples, robot = result.plan.samples, result.workspace.robot()
    (document,), _ = goals_of(out.read_text())
    points = document["trajectory"]["points"]
    times = np.array([seconds(p) for p in points])
    joints = np.degrees([p["positions"] for p in points])
    speeds = np.degrees([p["velocities"] for p in points])
    assert len(points) < len(samples) / 10  # thousands of samples, a few points
    for a in range(len(points) - 1):
        inside = (samples.t > times[a]) & (samples.t < times[a + 1])
        at, _ = hermite(times, joints, speeds, a, a + 1, samples.t[inside])
        distance = np.linalg.norm(robot.fk(at)[:, :3] - samples.pose[inside, :3], axis=1)
        assert distance.max(initial=0) <= 0.5 + 1e-6


def test_joint_names_are_the_ones_given_and_a_program_ending_with_a_gripper_says_so(tmp_path, capsys):
    path = workspace(tmp_path, "GP P6;\nCLOSE;\nOPEN;\nGP UP P5;\nCLOSE;\n")
    code, text, err = export(capsys, path, "--to", "ros2", "--joint-names", "a_1,b_2,c_3,d_4,e_5")
    assert code == 0, err
    documents, comments = goals_of(text)
    assert [d["trajectory"]["joint_names"] for d in documents] == [["a_1", "b_2", "c_3", "d_4", "e_5"]] * 2
    assert "after CLOSE at line 5 and OPEN at line 6" in comments[1]
    assert text.rstrip().splitlines()[-1] == "# after CLOSE at line 8: nothing moves after it; the program ends"


def test_bad_joint_names_are_a_usage_error(tmp_path, capsys):
    for names in ("a,b,c,d", "a,b,c,d,d", "a,b,c,d,9e"):
        code, out, err = export(capsys, PICK_PLACE, "--to", "ros2", "--joint-names", names)
        assert (code, out) == (2, "") and "--joint-names" in err

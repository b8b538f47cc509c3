"""virbot export --to ros2: FollowJointTrajectory goals, read back with PyYAML and checked against the plan."""

from __future__ import annotations

import os
import threading
from pathlib import Path

import numpy as np
import pytest
import yaml
from export_helpers import PICK_PLACE, REPOSITORY, export, joints_at, line_of, planned, workspace
from ros2_goals import (
    ACCELERATION_LIMIT,
    BUNDLED,
    GENTLE,
    SPEED_LIMIT,
    dense_times,
    distance_to_path,
    goal_files,
    points_of,
    single_document,
    spline,
    stretch_starts,
)

from virbot_tui.output.exports import ROS2_JOINT_NAMES


def goals_of(out: Path) -> tuple[list[dict], list[str]]:
    """The goal documents of an export to ``out``, and the header comment of each (its lines joined)."""
    files = goal_files(out)
    headers = ["\n".join(line for line in f.read_text().splitlines() if line.startswith("#")) for f in files]
    return [single_document(f) for f in files], headers


def seconds(point: dict) -> float:
    return point["time_from_start"]["sec"] + point["time_from_start"]["nanosec"] / 1e9


def test_pick_and_place_is_one_single_document_file_per_goal_with_its_header(tmp_path, capsys):
    out = tmp_path / "goals.yaml"
    code, _, err = export(capsys, PICK_PLACE, "--to", "ros2", "--out", out)
    assert code == 0, err
    assert sorted(os.listdir(tmp_path)) == ["goals.1.yaml", "goals.2.yaml", "goals.3.yaml", "goals.sh"]
    assert err.rstrip().endswith(f"-> {tmp_path}/goals.1.yaml … {tmp_path}/goals.3.yaml and {tmp_path}/goals.sh")
    documents, headers = goals_of(out)
    assert len(documents) == 3
    assert "goal 1 of 3" in headers[0] and "The program's start: the arm at its first pose (HOME)." in headers[0]
    assert f"After CLOSE at line {line_of(PICK_PLACE, 'CLOSE;')}: operate the gripper first" in headers[1]
    assert f"After OPEN at line {line_of(PICK_PLACE, 'OPEN;')}: operate the gripper first" in headers[2]
    assert f"line {line_of(PICK_PLACE, 'GS UP above_pick')}: GS UP above_pick lift over_wall above_place" in headers[1]
    for document, header, number in zip(documents, headers, (1, 2, 3), strict=True):
        assert "# Units: positions rad, velocities rad/s, time_from_start (sec, nanosec)" in header
        first = ", ".join(f"{value:.6f}" for value in document["trajectory"]["points"][0]["positions"])
        assert f"# The arm must stand at [{first}] rad (base, shoulder, elbow, wrist pitch, wrist roll)" in header
        assert f'"$(cat goals.{number}.yaml)"' in header
    result = planned(PICK_PLACE)
    home = np.radians(result.plan.samples.joints[0])
    np.testing.assert_allclose(documents[0]["trajectory"]["points"][0]["positions"], home, atol=1e-9)


def test_several_goals_are_refused_where_they_cannot_be_files_of_their_own(tmp_path, capsys):
    """stdout, a FIFO: one stream, which would be several YAML documents: refused, nothing written."""
    code, stdout, err = export(capsys, PICK_PLACE, "--to", "ros2")
    assert (code, stdout) == (1, "")
    assert f"pick_place.toml:{line_of(PICK_PLACE, 'CLOSE;')}:1: error[export-refused]: CLOSE at line" in err
    assert "splits the program into 3 ROS 2 goals" in err and "give --out a file's name" in err
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got: list[bytes] = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()))
    reader.start()
    code, stdout, err = export(capsys, PICK_PLACE, "--to", "ros2", "--out", fifo)
    reader.join(10)
    assert code == 1 and "which " + str(fifo) + " cannot hold" in err
    assert got == [b""] and os.listdir(tmp_path) == ["pipe"]


def test_the_goal_files_keep_the_kinds_and_modes_of_the_files_they_replace(tmp_path, capsys):
    out = tmp_path / "goals.yaml"
    (tmp_path / "goals.1.yaml").write_text("old\n")
    (tmp_path / "goals.1.yaml").chmod(0o600)
    elsewhere = tmp_path / "kept" / "second.yaml"
    elsewhere.parent.mkdir()
    elsewhere.write_text("old\n")
    (tmp_path / "goals.2.yaml").symlink_to(elsewhere)
    out.write_text("the given file is left as it was\n")
    assert export(capsys, PICK_PLACE, "--to", "ros2", "--out", out)[0] == 0
    assert (tmp_path / "goals.1.yaml").stat().st_mode & 0o777 == 0o600
    assert (tmp_path / "goals.2.yaml").is_symlink() and single_document(elsewhere)
    assert out.read_text() == "the given file is left as it was\n"
    assert not [name for name in os.listdir(tmp_path) if name.endswith(".tmp")]


def test_the_goal_files_made_beside_a_private_file_are_as_private(tmp_path, capsys):
    out = tmp_path / "secret.yaml"
    out.write_text("mine\n")
    out.chmod(0o600)
    assert export(capsys, PICK_PLACE, "--to", "ros2", "--out", out)[0] == 0
    made = sorted(set(os.listdir(tmp_path)) - {"secret.yaml"})
    assert "secret.1.yaml" in made and "secret.sh" in made
    assert {name: (tmp_path / name).stat().st_mode & 0o777 for name in made} == dict.fromkeys(made, 0o600)
    assert out.read_text() == "mine\n" and out.stat().st_mode & 0o777 == 0o600


def test_a_goal_file_that_cannot_be_written_is_named_and_leaves_every_file_as_it_was(tmp_path, capsys):
    out = tmp_path / "goals.yaml"
    (tmp_path / "goals.1.yaml").write_text("old\n")
    (tmp_path / "goals.3.yaml").mkdir()
    code, stdout, err = export(capsys, PICK_PLACE, "--to", "ros2", "--out", out)
    assert (code, stdout) == (1, "")
    assert f"cannot write {out}: {tmp_path}/goals.3.yaml, written beside it: it is a folder, not a file" in err
    assert (tmp_path / "goals.1.yaml").read_text() == "old\n"
    assert sorted(os.listdir(tmp_path)) == ["goals.1.yaml", "goals.3.yaml"]


@pytest.mark.parametrize("workspace_name", ["goals.2.yaml", "goals.sh"])
def test_a_goal_file_or_script_that_would_be_the_workspace_itself_is_refused(tmp_path, capsys, workspace_name):
    # --out goals.yaml names goals.1.yaml … and goals.sh: one of them may be the very file exported.
    exported = tmp_path / workspace_name
    exported.write_bytes(PICK_PLACE.read_bytes())
    code, stdout, err = export(capsys, exported, "--to", "ros2", "--out", tmp_path / "goals.yaml")
    assert (code, stdout) == (1, "")
    said = "written beside it: it is the workspace itself: export under another name"
    assert f"{tmp_path}/{workspace_name}, {said}" in err
    assert exported.read_bytes() == PICK_PLACE.read_bytes()
    assert os.listdir(tmp_path) == [workspace_name]


def test_the_goals_hold_the_planned_joints_in_radians_at_strictly_increasing_times(tmp_path, capsys):
    out = tmp_path / "goals.yaml"
    assert export(capsys, PICK_PLACE, "--to", "ros2", "--out", out)[0] == 0
    result = planned(PICK_PLACE)
    documents, _ = goals_of(out)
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
        assert (velocities <= SPEED_LIMIT + 1e-9).all()
        assert points[-1]["velocities"] == [0.0] * 5 and points[0]["velocities"] == [0.0] * 5


def test_the_controller_s_splines_through_the_points_keep_the_tcp_within_the_tolerance(tmp_path, capsys):
    path = workspace(tmp_path, "GP P6;\nGP FRONT P1;\nGS FRONT P1 P2 P3 P4;\nGP UP P5;\nHOME;\n", granularity=100)
    out = tmp_path / "goals.yaml"
    assert export(capsys, path, "--to", "ros2", "--tolerance", 0.5, "--out", out)[0] == 0
    result = planned(path)
    samples, robot = result.plan.samples, result.workspace.robot()
    (document,), _ = goals_of(out)
    times, positions, velocities = points_of(document)
    assert len(times) < len(samples) / 10  # thousands of samples, a few points
    inside = (samples.t > 0) & (samples.t < times[-1])
    at_samples, _, _ = spline(times, positions, velocities, samples.t[inside])
    distance = np.linalg.norm(robot.fk(np.degrees(at_samples))[:, :3] - samples.pose[inside, :3], axis=1)
    assert distance.max() <= 0.5 + 1e-6  # at every planned sample's time
    everywhere, _, _ = spline(times, positions, velocities, dense_times(times))
    assert distance_to_path(robot.fk(np.degrees(everywhere))[:, :3], samples.pose[:, :3]).max() <= 0.5 + 1e-6


@pytest.mark.parametrize("name", BUNDLED)
def test_on_every_bundled_program_the_spline_stays_within_the_tolerance_and_the_controller_s_speeds(
    tmp_path, capsys, name
):
    """mixed.toml's elbow reached 0.4558 rad/s between two kept points: the controller allows 0.45."""
    program = REPOSITORY / "programs" / name
    out = tmp_path / "goals.yaml"
    assert export(capsys, program, "--to", "ros2", "--out", out)[0] == 0
    result = planned(program)
    robot, path = result.workspace.robot(), result.plan.samples.pose[:, :3]
    for document in goals_of(out)[0]:
        times, positions, velocities = points_of(document)
        moved, rate, _ = spline(times, positions, velocities, dense_times(times))
        assert (np.abs(rate) <= SPEED_LIMIT * (1 + 1e-9)).all(), np.abs(rate).max(axis=0) / SPEED_LIMIT
        assert distance_to_path(robot.fk(np.degrees(moved))[:, :3], path).max() <= 1 + 1e-6


@pytest.mark.parametrize("name", BUNDLED)
def test_on_every_bundled_program_the_spline_stays_within_the_controller_s_accelerations(tmp_path, capsys, name):
    program = REPOSITORY / "programs" / name
    out = tmp_path / "goals.yaml"
    assert export(capsys, program, "--to", "ros2", "--out", out)[0] == 0
    for document in goals_of(out)[0]:
        times, positions, velocities = points_of(document)
        _, _, acceleration = spline(times, positions, velocities, dense_times(times))
        peak = np.abs(acceleration).max(axis=0)
        # room for rounding: the positions are written to 9 decimals of a radian, which moves a spline's
        # acceleration on the shortest intervals (30 ms) by a few millionths of the limit; and where the plan
        # starts from rest at a joint's limit, its first interval asks up to 1.4e-8 more than the limit (a
        # parabola from rest, which no velocity lowers)
        assert (peak <= ACCELERATION_LIMIT * (1 + 1e-5)).all(), peak / ACCELERATION_LIMIT


def test_where_the_plan_is_within_the_limits_the_spline_is_too_and_the_header_says_how_near(tmp_path, capsys):
    """A plan the ER-4pc can follow (slow, gentle): the spline between kept points stays within every
    speed and acceleration limit of the controller, and the header gives its peaks."""
    path = workspace(tmp_path, "GP P6;\nGP FRONT P1;\nGS FRONT P1 P2 P3 P4;\nGP UP P5;\nHOME;\n", parameters=GENTLE)
    out = tmp_path / "goals.yaml"
    assert export(capsys, path, "--to", "ros2", "--out", out)[0] == 0
    (document,), (header,) = goals_of(out)
    times, positions, velocities = points_of(document)
    _, rate, acceleration = spline(times, positions, velocities, dense_times(times))
    speed_share = (np.abs(rate).max(axis=0) / SPEED_LIMIT).max()
    acceleration_share = (np.abs(acceleration).max(axis=0) / ACCELERATION_LIMIT).max()
    assert speed_share <= 1 and acceleration_share <= 1
    said = f"reach {speed_share:.0%} of the ER-4pc controller's speed limit and {acceleration_share:.0%} of its"
    assert said in header and "lag" not in header


def test_joint_names_are_the_ones_given_and_a_program_ending_with_a_gripper_says_so(tmp_path, capsys):
    path = workspace(tmp_path, "GP P6;\nCLOSE;\nOPEN;\nGP UP P5;\nCLOSE;\n")
    out = tmp_path / "goals.yaml"
    code, _, err = export(capsys, path, "--to", "ros2", "--joint-names", "a_1,b_2,c_3,d_4,e_5", "--out", out)
    assert code == 0, err
    documents, headers = goals_of(out)
    assert [d["trajectory"]["joint_names"] for d in documents] == [["a_1", "b_2", "c_3", "d_4", "e_5"]] * 2
    assert "After CLOSE at line 5 and OPEN at line 6" in headers[1]
    last = (tmp_path / "goals.2.yaml").read_text().splitlines()
    assert "# After it, CLOSE at line 8: nothing moves after it; the program ends." in last


def test_bad_joint_names_are_a_usage_error(tmp_path, capsys):
    for names in ("a,b,c,d", "a,b,c,d,d", "a,b,c,d,9e"):
        code, out, err = export(capsys, PICK_PLACE, "--to", "ros2", "--joint-names", names)
        assert (code, out) == (2, "") and "--joint-names" in err


class _Flow(list):
    pass


class _FlowMap(dict):
    pass


class _PyYamlDumper(yaml.SafeDumper):
    pass


_PyYamlDumper.add_representer(_Flow, lambda d, data: d.represent_sequence("tag:yaml.org,2002:seq", data, True))
_PyYamlDumper.add_representer(_FlowMap, lambda d, data: d.represent_mapping("tag:yaml.org,2002:map", data, True))


def pyyaml_text(document: dict) -> str:
    """What PyYAML writes for a goal document: each point's rows and its time on one line."""
    trajectory = document["trajectory"]
    points = [
        {
            "positions": _Flow(p["positions"]),
            "velocities": _Flow(p["velocities"]),
            "time_from_start": _FlowMap(p["time_from_start"]),
        }
        for p in trajectory["points"]
    ]
    flowing = {"trajectory": {"joint_names": _Flow(trajectory["joint_names"]), "points": points}}
    return yaml.dump(flowing, Dumper=_PyYamlDumper, sort_keys=False, default_flow_style=False, width=1000)


@pytest.mark.parametrize("name", BUNDLED)
def test_each_goal_is_the_text_pyyaml_writes_for_it_even_with_names_yaml_would_read_as_values(tmp_path, capsys, name):
    out = tmp_path / "goal.yaml"
    names = "true,null,On,y,_x"
    code, _, err = export(capsys, REPOSITORY / "programs" / name, "--to", "ros2", "--joint-names", names, "--out", out)
    assert code == 0, err
    for file in goal_files(out):
        document = single_document(file)
        assert document["trajectory"]["joint_names"] == names.split(",")
        body = "".join(line for line in file.read_text().splitlines(keepends=True) if not line.startswith("#"))
        assert body == pyyaml_text(document)


def test_the_points_writer_writes_tiny_huge_and_negative_zero_floats_as_pyyaml_does_a_point_at_a_time_too(
    monkeypatch,
):
    from virbot_tui.core.exports import TrajectoryGoal
    from virbot_tui.output import ros2_yaml
    from virbot_tui.output.ros2_yaml import _points

    joints = np.degrees([[1e-9, 5e-9, -0.0, 1e16, 0.1], [2.5, -3.0, 1e-5, 123456.789, -1e-8]])
    goal = TrajectoryGoal(joints, -joints, np.array([0, 2_147_483_647_999_999_999]), np.zeros(5), np.zeros(5), (), ())
    text = "trajectory:\n  joint_names: [a, b, c, d, e]\n  points:\n" + "".join(_points(goal))
    document = yaml.safe_load(text)
    assert document["trajectory"]["points"][1]["time_from_start"] == {"sec": 2_147_483_647, "nanosec": 999_999_999}
    np.testing.assert_allclose(document["trajectory"]["points"][0]["positions"], [1e-9, 5e-9, 0, 1e16, 0.1])
    assert "[1.0e-09, 5.0e-09, -0.0, 1.0e+16, 0.1]" in text
    assert text == pyyaml_text(document)
    monkeypatch.setattr(ros2_yaml, "POINTS_PER_WRITE", 1)
    assert len(list(_points(goal))) == 2 and "".join(_points(goal)) == text.split("points:\n")[1]


@pytest.mark.parametrize("program", ["HOME;", "OPEN;\nCLOSE;"])
def test_a_program_where_nothing_moves_says_there_is_no_goal_not_goal_1_of_0(tmp_path, capsys, program):
    path = workspace(tmp_path, program)
    code, stdout, _ = export(capsys, path, "--to", "ros2")
    assert code == 0
    assert stdout.startswith(f"# {path}: nothing moves, so there is no control_msgs/action/FollowJointTrajectory ")
    assert "goal 1 of 0" not in stdout and "After it" not in stdout  # there is no goal for it to come after
    if "OPEN" in program:
        assert "# OPEN at line 4 and CLOSE at line 5 move the gripper alone: operate it by hand" in stdout

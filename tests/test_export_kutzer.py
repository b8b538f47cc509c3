"""virbot export --to kutzer: a script for Kutzer's ScorBot Toolbox, read back call by call and checked
against the plan by forward kinematics; and, where Octave is installed, run against a stand-in toolbox."""

from __future__ import annotations

import re

import numpy as np
import pytest
from export_helpers import PICK_PLACE, export, line_of, planned, workspace

from virbot_tui.core.exports import SMALLEST_MOVE_DEG, toolbox_joints
from virbot_tui.core.robot import ER4PC

CALL = re.compile(r"^(\w+)\((.*)\);$")
CHECKED = re.compile(r"^if ~(\w+)(?:\((.*)\))?, error\('virbot:stopped', virbot_stopped, '(\w+)', virbot_at\); end$")


def calls(script: str) -> list[tuple[str, str]]:
    """Each toolbox call of the script, in order: (function, arguments); every one is checked for false."""
    found = []
    for line in script.splitlines():
        if line.startswith("if ~Scor") and line != "if ~ScorIsReady":
            match = CHECKED.match(line)
            assert match and match.group(3) == match.group(1), f"not one checked call on its line: {line!r}"
            found.append((match.group(1), match.group(2) or ""))
        elif re.match(r"^\w+\(", line):
            match = CALL.match(line)
            assert match, f"not one call on its line: {line!r}"
            found.append((match.group(1), match.group(2)))
    return found


def sim_steps(script: str) -> np.ndarray:
    """``(K, 8)``: the rows of the simulator script's table: t, BSEPR (rad), gripper, program line."""
    table = script.split("virbot_steps = [\n")[1].split("\n];")[0]
    return np.array([[float(v) for v in row.split("%")[0].split(",")] for row in table.splitlines()])


def waypoints(script: str) -> np.ndarray:
    """``(K, 5)`` degrees: the joints of every ScorSetBSEPR (or of the simulator's table), in order."""
    if "virbot_steps = [" in script:
        steps = sim_steps(script)
        moved = np.append(True, np.abs(np.diff(steps[:, 1:6], axis=0)).max(axis=1) > 0)
        return np.degrees(steps[moved, 1:6])
    rows = re.findall(r"SetBSEPR\(\[([^\]]*)\]", script)
    return np.degrees([[float(value) for value in row.split(",")] for row in rows])


def script_of(tmp_path, capsys, path, *options) -> str:
    out = tmp_path / "program.m"
    code, _, err = export(capsys, path, "--to", "kutzer", "--out", out, *options)
    assert code == 0, err
    return out.read_text()


def test_every_move_and_gripper_command_is_followed_by_a_wait_in_program_order(tmp_path, capsys):
    script = script_of(tmp_path, capsys, PICK_PLACE)
    found = calls(script)
    assert found[0] == ("ScorSetSpeed", "50")  # ScorSetGripper.m sets the speed again: one must be set before
    assert [name for name, _ in found].count("ScorSetSpeed") == 1  # the first move; then each move's time
    for (name, arguments), (following, _) in zip(found, found[1:] + [("", "")], strict=True):
        if name in ("ScorSetBSEPR", "ScorSetGripper"):
            assert following == "ScorWaitForMove", name
        if name == "ScorSetBSEPR":
            assert arguments.endswith("], 'MoveType', 'LinearJoint'")
        if name == "ScorSetMoveTime":
            assert following == "ScorSetBSEPR" and float(arguments) >= 0.001
    assert [args for name, args in found if name == "ScorSetGripper"] == ["'Open'", "'Close'", "'Open'"]
    assert ("pause", "0.3") in found
    for text in ("GP UP pick", "CLOSE", "WAIT 0.3", "GS UP above_pick lift over_wall above_place", "OPEN"):
        assert f"% line {line_of(PICK_PLACE, text + ';')}: {text}\n" in script


def test_the_joint_linear_moves_between_waypoints_keep_the_tcp_within_the_tolerance(tmp_path, capsys):
    path = workspace(tmp_path, "GP P6;\nGP FRONT P1;\nGS FRONT P1 P2 P3 P4;\nGP UP P5;\nHOME;\n", granularity=100)
    result = planned(path)
    samples, robot = result.plan.samples, result.workspace.robot()
    for tolerance in (1.0, 0.2):
        kept = waypoints(script_of(tmp_path, capsys, path, "--tolerance", tolerance))
        assert len(kept) < len(samples) / 5
        # each waypoint is a planned sample (to the script's 6 decimals of a radian), in order
        at = [0]
        for q in kept[1:]:
            at.append(at[-1] + int(np.argmax(np.abs(samples.joints[at[-1] :] - q).max(axis=1) < 1e-4)))
        np.testing.assert_allclose(samples.joints[at], kept, atol=1e-4)
        assert at == sorted(at) and at[-1] == len(samples) - 1
        for a, b, qa, qb in zip(at, at[1:], kept, kept[1:], strict=False):
            move = robot.fk(qa + np.linspace(0, 1, 200)[:, None] * (qb - qa))[:, :3]
            path_points = samples.pose[a : b + 1, :3]
            assert distances(move, path_points).max() <= tolerance * 1.01 + 1e-3  # the move stays near the path
            assert distances(path_points, move).max() <= tolerance * 1.01 + 1e-3  # and leaves none of it out


def distances(points: np.ndarray, polyline: np.ndarray) -> np.ndarray:
    """``(M,)``: each point's distance to the polyline through ``polyline`` ``(K, 3)``."""
    if len(polyline) == 1:
        return np.linalg.norm(points - polyline[0], axis=1)
    start, step = polyline[:-1], np.diff(polyline, axis=0)
    share = np.einsum("mkd,kd->mk", points[:, None] - start, step) / np.maximum((step * step).sum(axis=1), 1e-12)
    nearest = start + np.clip(share, 0, 1)[..., None] * step
    return np.linalg.norm(points[:, None] - nearest, axis=2).min(axis=1)


def test_no_two_waypoints_are_closer_than_the_toolbox_moves_in_every_joint(tmp_path, capsys):
    # a fine, slow curve: its samples are a small fraction of a degree apart
    path = workspace(tmp_path, "GP P6;\nGP FRONT P1;\nGS FRONT P1 P2 P3 P4;\nHOME;\n", granularity=2000)
    for tolerance in (0.01, 1.0):
        kept = waypoints(script_of(tmp_path, capsys, path, "--tolerance", tolerance))
        assert (np.abs(np.diff(kept, axis=0)).max(axis=1) >= SMALLEST_MOVE_DEG - 1e-4).all()


def test_a_tolerance_the_toolbox_cannot_keep_is_a_warning_at_the_statement(tmp_path, capsys):
    path = workspace(tmp_path, "GP P6;\nGP FRONT P1;\nGS FRONT P1 P2 P3 P4;\nHOME;\n", granularity=5, max_joint_step=90)
    code, _, err = export(capsys, path, "--to", "kutzer", "--tolerance", 0.01, "--out", tmp_path / "p.m")
    assert code == 0
    assert re.search(
        r"cell\.toml:6:1: warning\[export-tolerance\]: the ScorBot Toolbox's moves keep this statement within "
        r"\d+\.\d\d mm of its path, not the 0\.01 mm asked",
        err,
    )


@pytest.mark.parametrize(
    ("program", "elbow", "points", "says"),
    [
        (
            "GP P7;\n",
            "down",
            "P7 = { joints = [0.0, 10.0, 40.0, -50.0, 0.0] }",
            "cell.toml:4:1: error[export-refused]: the ScorBot Toolbox refuses elbow-down postures (ScorSetBSEPR.m): "
            "the elbow is at +",
        ),
        (
            "GP P6;\nGP FRONT P1;\nGS FREE P1 R2 R3 R4;\n",  # the roll unwraps to 450°, beyond the toolbox's ±360°
            "up",
            "R2 = { xyz = [420.0, -40.0, 360.0], pitch = 0.0, roll = 150.0 }\n"
            "R3 = { xyz = [420.0, 40.0, 360.0], pitch = 0.0, roll = 300.0 }\n"
            "R4 = { xyz = [380.0, 120.0, 300.0], pitch = 0.0, roll = 90.0 }",
            "cell.toml:6:1: error[export-refused]: joint 5 (roll) reaches +360.",
        ),
    ],
)
def test_what_the_toolbox_refuses_is_a_positioned_error_and_nothing_is_written(
    tmp_path, capsys, program, elbow, points, says
):
    path = workspace(tmp_path, program, elbow=elbow)
    path.write_text(path.read_text() + points + "\n")
    out = tmp_path / "program.m"
    out.write_text("% the student's own edits\n")
    out.chmod(0o600)
    code, stdout, err = export(capsys, path, "--to", "kutzer", "--out", out)
    assert code == 1 and stdout == ""
    assert says in err
    assert out.read_text() == "% the student's own edits\n" and out.stat().st_mode & 0o777 == 0o600
    assert sorted(tmp_path.iterdir()) == sorted([path, out])  # no temporary file left behind


def test_the_toolbox_solves_our_postures_back_to_the_same_joints_but_not_a_reach_over_the_base():
    robot = ER4PC()
    postures = np.array([robot.home_joints, [30.0, 60.0, -30.0, -30.0, 45.0], [-100.0, 20.0, -90.0, 70.0, -200.0]])
    np.testing.assert_allclose(toolbox_joints(robot, postures), postures, atol=1e-9)
    over_the_base = np.array([[0.0, 120.0, -10.0, 0.0, 0.0]])  # the TCP behind the base axis
    assert abs(toolbox_joints(robot, over_the_base)[0, 0]) == pytest.approx(180.0)


def test_the_simulator_script_is_timed_by_the_plan(tmp_path, capsys):
    script = script_of(tmp_path, capsys, PICK_PLACE, "--sim")
    steps = sim_steps(script)
    assert steps[0, 0] == 0 and (np.diff(steps[:, 0]) >= 0).all()
    assert steps[-1, 0] == pytest.approx(planned(PICK_PLACE).plan.duration, abs=0.0005)
    gripper = steps[:, 6]
    assert gripper[np.append(True, np.diff(gripper) != 0)].tolist() == [1, 0, 1]  # open, CLOSE, OPEN
    assert steps[gripper == 0, 7][0] == line_of(PICK_PLACE, "CLOSE;")
    wait = steps[steps[:, 7] == line_of(PICK_PLACE, "WAIT 0.3;")]
    assert len(wait) == 1 and wait[0, 0] - steps[steps[:, 0] < wait[0, 0], 0].max() == pytest.approx(0.3, abs=1e-3)
    np.testing.assert_allclose(waypoints(script), waypoints(script_of(tmp_path, capsys, PICK_PLACE)))
    assert "'Instant'" in script and "'LinearJoint'" not in script.split("% Written by")[1]


def test_the_moves_keep_within_the_tolerance_of_the_curve_itself_not_of_the_chords_between_its_samples(
    tmp_path, capsys
):
    # the chords between pick_place's samples cut inside its curve: measured against them, the moves at
    # --tolerance 0.1 reached 0.106 mm from the curve
    kept = waypoints(script_of(tmp_path, capsys, PICK_PLACE, "--tolerance", 0.1))
    dense = tmp_path / "dense.toml"
    dense.write_text(PICK_PLACE.read_text().replace("granularity = 40", "granularity = 1000"))
    result = planned(dense)
    curve, robot = result.plan.samples.pose[:, :3], result.workspace.robot()
    shares = np.linspace(0, 1, 2000)[:, None]
    moves = np.concatenate([robot.fk(qa + shares * (qb - qa))[:, :3] for qa, qb in zip(kept, kept[1:], strict=False)])
    moves, curve = evenly(moves), evenly(curve)
    sagitta = 1e-3  # of the dense curve's own chords, 0.6 mm at most
    assert near_polyline(moves, curve).max() <= 0.1 + sagitta  # every move near the curve
    assert near_polyline(curve, moves).max() <= 0.1 + sagitta  # and no part of the curve left out


def evenly(polyline: np.ndarray, spacing: float = 0.05) -> np.ndarray:
    """The polyline's points every ``spacing`` mm along it (and its ends)."""
    along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(polyline, axis=0), axis=1))])
    at = np.append(np.arange(0, along[-1], spacing), along[-1])
    return np.stack([np.interp(at, along, polyline[:, d]) for d in range(3)], axis=1)


def near_polyline(points: np.ndarray, polyline: np.ndarray) -> np.ndarray:
    """As :func:`distances`, for long, evenly spaced polylines: to the segments at the polyline's vertices
    nearest each point (the nearest point of such a polyline lies on a segment at one of them)."""
    from scipy.spatial import cKDTree

    _, nearest = cKDTree(polyline).query(points, k=16)
    first = np.clip(np.concatenate([nearest - 1, nearest], axis=1), 0, len(polyline) - 2)  # (M, 16) segments
    start, step = polyline[first], polyline[first + 1] - polyline[first]
    share = np.einsum("mkd,mkd->mk", points[:, None] - start, step) / np.maximum((step * step).sum(axis=2), 1e-12)
    closest = start + np.clip(share, 0, 1)[..., None] * step
    return np.linalg.norm(points[:, None] - closest, axis=2).min(axis=1)


def test_the_curve_between_samples_bends_through_them_but_keeps_the_corner_where_the_arm_rests():
    from virbot_tui.core.exports.batch_fit import joint_linear_errors
    from virbot_tui.core.exports.decimation import dense_curve

    robot = ER4PC()
    start, corner = np.array([0.0, 60.0, -30.0, -30.0, 0.0]), np.array([20.0, 50.0, -40.0, -20.0, 10.0])
    legs = np.linspace(0, 1, 6)[:, None]
    joints = np.concatenate([start + legs * (corner - start), corner + legs[1:] * (start + 10 - corner)])
    rests = np.zeros(len(joints), dtype=bool)
    rests[[0, 5, 10]] = True  # a move ends at the corner: its straight legs stay straight
    curve = dense_curve(robot, joints, 0, 10, rests)
    assert (joint_linear_errors(robot, joints, curve, np.array([0, 5]), np.array([5, 10])) < 1e-9).all()
    # on a smooth joint path (no rest between), the cubic between samples is far nearer the path than chords
    wave = np.sin(np.linspace(0, 3, 41))[:, None] * np.array([10.0, 8.0, -6.0, 5.0, 20.0])
    exact, bent = robot.fk(start + wave)[:, :3], start + wave[::4]
    smooth = dense_curve(robot, bent, 0, 10, np.zeros(11, dtype=bool))
    chords = np.stack([np.interp(np.arange(41) / 4, np.arange(11), robot.fk(bent)[:, d]) for d in range(3)], axis=1)
    cubic_error = np.linalg.norm(smooth.tcp - exact, axis=1).max()
    assert cubic_error < np.linalg.norm(chords - exact, axis=1).max() / 5

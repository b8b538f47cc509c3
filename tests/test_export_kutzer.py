"""virbot export --to kutzer: a script for Kutzer's ScorBot Toolbox, read back call by call and checked
against the plan by forward kinematics; and, where Octave is installed, run against a stand-in toolbox."""

from __future__ import annotations

import re
import shutil
import subprocess

import numpy as np
import pytest
from export_helpers import PICK_PLACE, export, line_of, planned, workspace

from virbot_tui.core.exports import SMALLEST_MOVE_DEG, toolbox_joints
from virbot_tui.core.robot import ER4PC

CALL = re.compile(r"^(\w+)\((.*)\);$")


def calls(script: str) -> list[tuple[str, str]]:
    """Each call of the script, in order: (function, arguments)."""
    found = []
    for line in script.splitlines():
        if line and not line.startswith("%"):
            match = CALL.match(line) or re.match(r"^(\w+)()(?:\(\))?;$", line) or re.match(r"^(sim = \w+)()();$", line)
            assert match, f"not one call on its line: {line!r}"
            found.append((match.group(1), match.group(2)))
    return found


def waypoints(script: str) -> np.ndarray:
    """``(K, 5)`` degrees: the joints of every ScorSetBSEPR (or ScorSimSetBSEPR), in order."""
    rows = re.findall(r"SetBSEPR\((?:sim, )?\[([^\]]*)\]", script)
    return np.degrees([[float(value) for value in row.split(",")] for row in rows])


def script_of(tmp_path, capsys, path, *options) -> str:
    out = tmp_path / "program.m"
    code, _, err = export(capsys, path, "--to", "kutzer", "--out", out, *options)
    assert code == 0, err
    return out.read_text()


def test_every_move_and_gripper_command_is_followed_by_a_wait_in_program_order(tmp_path, capsys):
    script = script_of(tmp_path, capsys, PICK_PLACE)
    found = calls(script)
    assert found[0][0] == "ScorSetSpeed"  # ScorSetGripper.m sets the speed again: one must be set before
    for (name, arguments), (following, _) in zip(found, found[1:] + [("", "")], strict=True):
        if name in ("ScorSetBSEPR", "ScorSetGripper"):
            assert following == "ScorWaitForMove", name
        if name == "ScorSetBSEPR":
            assert arguments.endswith("], 'MoveType', 'LinearJoint'")
        if name == "ScorSetSpeed":
            assert 0 < int(arguments) <= 100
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
    found = calls(script)
    assert found[:2] == [("sim = ScorSimInit", ""), ("ScorSimPatch", "sim")]
    pauses = sum(float(args) for name, args in found if name == "pause")
    assert pauses == pytest.approx(planned(PICK_PLACE).plan.duration, abs=0.05)
    assert [args for name, args in found if name == "ScorSimSetGripper"] == [
        "sim, 'Open'",
        "sim, 'Close'",
        "sim, 'Open'",
    ]
    np.testing.assert_allclose(waypoints(script), waypoints(script_of(tmp_path, capsys, PICK_PLACE)))


# A stand-in for the toolbox: each function checks its arguments as the toolbox's own file does (the range of
# ScorSetSpeed.m, the five radians and the move types of ScorSetBSEPR.m and its two refusals, the words of
# ScorSetGripper.m) and logs the call, so the script runs in Octave as it would in MATLAB with the toolbox.
STAND_IN = {
    "ScorSetSpeed.m": """function ScorSetSpeed(p)
  if p <= 0 || p > 100, error('Percent speed must be greater than 0 and less than or equal to 100'); end
  log_call(sprintf('speed %d', round(p)));
end""",
    "ScorSetBSEPR.m": """function ScorSetBSEPR(q, name, value)
  if ~isnumeric(q) || numel(q) ~= 5, error('ScorSet:BadBSEPR', 'five joints'); end
  if ~strcmpi(name, 'MoveType') || ~any(strcmpi(value, {'LinearJoint', 'LinearTask'})), error('bad move'); end
  if abs(q(1)) >= pi || q(3) > 0, error('refused'); end
  log_call(sprintf('move %.6f %.6f %.6f %.6f %.6f', q));
end""",
    "ScorWaitForMove.m": "function ScorWaitForMove()\n  log_call('wait');\nend",
    "ScorSetGripper.m": """function ScorSetGripper(g)
  if ~any(strcmpi(g, {'Open', 'Close'})), error('Binary gripper commands must be either "Open" or "Close"'); end
  log_call(['gripper ' lower(g)]);
end""",
    "log_call.m": """function log_call(text)
  f = fopen('calls.log', 'a'); fprintf(f, '%s\\n', text); fclose(f);
end""",
}


@pytest.mark.skipif(shutil.which("octave-cli") is None, reason="Octave is not installed here")
def test_the_script_runs_in_octave_against_a_stand_in_toolbox(tmp_path, capsys):
    script = script_of(tmp_path, capsys, PICK_PLACE)
    for name, text in STAND_IN.items():
        (tmp_path / name).write_text(text + "\n")
    (tmp_path / "pause.m").write_text("function pause(s)\n  log_call(sprintf('pause %g', s));\nend\n")
    ran = subprocess.run(
        ["octave-cli", "--no-gui", "--quiet", "--norc", "program.m"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert ran.returncode == 0, ran.stderr
    log = (tmp_path / "calls.log").read_text().splitlines()
    moves = np.degrees([[float(v) for v in line.split()[1:]] for line in log if line.startswith("move")])
    np.testing.assert_allclose(moves, waypoints(script), atol=1e-9)
    assert [line for line in log if line.startswith("gripper")] == ["gripper open", "gripper close", "gripper open"]
    assert all(log[i + 1] == "wait" for i, line in enumerate(log) if line.startswith(("move", "gripper")))

"""virbot export --to ros2 of several goals: the script that sends them, run by the real shell against a
stand-in for `ros2` (there is no ROS here) that checks what it is given as `ros2 action send_goal` takes it;
and text from outside (file and folder names) that could break out of a YAML comment or a shell word."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from export_helpers import PICK_PLACE, REPOSITORY, line_of, workspace
from ros2_goals import goal_files, single_document

ACTION = "/joint_trajectory_controller/follow_joint_trajectory"
# Python's str.splitlines, YAML's line breaks (\n \r \x85 \u2028 \u2029) and MATLAB's, and controls that make
# YAML unparseable (ESC, \v, \f): none may reach a comment raw.
LINE_BREAKS = ["\n", "\r", "\r\n", "\v", "\f", "\x1c", "\x1d", "\x1e", "\x85", "\u2028", "\u2029"]
CONTROLS = ["\x1b[31m", "\x07", "\x7f", "\u202e", "\ufeff", "\t"]
# quotes, expansions and separators a shell would act on
SHELL_WORDS = "x'y\"z $(touch PWNED) `touch PWNED` $HOME ; & | *"

STAND_IN = """#!{python}
# `ros2 action send_goal ACTION TYPE GOAL`, as far as this test needs: GOAL must be one YAML document
import json, os, sys
import yaml
args = sys.argv[1:]
assert args[:2] == ["action", "send_goal"] and args[3] == "control_msgs/action/FollowJointTrajectory", args
documents = list(yaml.safe_load_all(args[4]))
assert len(documents) == 1 and list(documents[0]) == ["trajectory"], documents
with open(os.environ["SENT"], "a") as log:
    log.write(json.dumps({{"action": args[2], "goal": documents[0]}}) + "\\n")
count = sum(1 for _ in open(os.environ["SENT"]))
print("Goal accepted with ID: 0123")
status = "ABORTED" if str(count) == os.environ.get("ABORT", "") else "SUCCEEDED"
print("Result:\\n    error_code: 0\\n\\nGoal finished with status: " + status)
"""


def export(*args: object, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "virbot_tui", "export", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        env={**os.environ, "PYTHONPATH": str(REPOSITORY)},
        timeout=120,
    )


def send(script: Path, folder: Path, answers: str, *extra: str, abort: int | None = None):
    """``sh SCRIPT`` with the stand-in ``ros2`` first on PATH, ``answers`` on stdin; the goals it was sent."""
    bin_folder = folder / "bin"
    bin_folder.mkdir(exist_ok=True)
    (bin_folder / "ros2").write_text(STAND_IN.format(python=sys.executable))
    (bin_folder / "ros2").chmod(0o755)
    sent = folder / "sent.jsonl"
    sent.unlink(missing_ok=True)
    sent.touch()
    env = {**os.environ, "PATH": f"{bin_folder}{os.pathsep}{os.environ['PATH']}", "SENT": str(sent)}
    if abort is not None:
        env["ABORT"] = str(abort)
    result = subprocess.run(
        ["sh", str(script), *extra], input=answers, capture_output=True, text=True, env=env, cwd=folder, timeout=60
    )
    return result, [json.loads(line) for line in sent.read_text().splitlines()]


@pytest.fixture
def exported(tmp_path: Path) -> Path:
    out = tmp_path / "goal.yaml"
    result = export(PICK_PLACE, "--to", "ros2", "--out", out, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    return out


def test_the_script_sends_every_goal_in_turn_and_stops_at_each_gripper_command(exported: Path, tmp_path: Path):
    result, sent = send(exported.with_suffix(".sh"), tmp_path, "\n" * 3)
    assert result.returncode == 0, result.stderr
    assert [goal["goal"] for goal in sent] == [single_document(path) for path in goal_files(exported)]
    assert {goal["action"] for goal in sent} == {ACTION}
    said = result.stdout
    close, open_ = line_of(PICK_PLACE, "CLOSE;"), line_of(PICK_PLACE, "OPEN;")
    order = [
        "The arm must stand at the program's first pose (HOME), [",
        "goal 1 of 3 (",
        f"Now CLOSE at line {close}: close the gripper.",
        "goal 2 of 3 (",
        f"Now OPEN at line {open_}: open the gripper.",
        "goal 3 of 3 (",
        "the program is done",
    ]
    places = [said.index(text) for text in order]
    assert places == sorted(places), said
    assert said.count("press enter when it is done") == 3


def test_the_script_takes_the_action_of_a_named_arm(exported: Path, tmp_path: Path):
    named = "/left/joint_trajectory_controller/follow_joint_trajectory"
    result, sent = send(exported.with_suffix(".sh"), tmp_path, "\n" * 3, named)
    assert result.returncode == 0 and [goal["action"] for goal in sent] == [named] * 3


def test_the_script_stops_after_a_goal_that_does_not_succeed_or_when_no_one_answers(exported: Path, tmp_path: Path):
    result, sent = send(exported.with_suffix(".sh"), tmp_path, "\n" * 3, abort=2)
    assert result.returncode == 1 and len(sent) == 2
    assert "goal.2.yaml did not succeed: stopping here" in result.stderr
    assert "goal 3 of 3" not in result.stdout and "the program is done" not in result.stdout
    result, sent = send(exported.with_suffix(".sh"), tmp_path, "")  # stdin at its end: no one is there
    assert result.returncode != 0 and sent == []


def test_hostile_file_and_folder_names_stay_names_in_the_script_and_the_yaml(tmp_path: Path):
    folder = tmp_path / f"out {SHELL_WORDS}\n"
    folder.mkdir()
    name = f"cell {SHELL_WORDS}" + "".join(LINE_BREAKS) + "".join(CONTROLS) + ".toml"
    path = workspace(tmp_path, "GP P6;\nCLOSE;\nGP FRONT P1;\nOPEN;\nGP UP P5;\n", name=name)
    out = folder / f"goal {SHELL_WORDS}.yaml"
    result = export(path.name, "--to", "ros2", "--out", out, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    files = goal_files(out)
    assert len(files) == 3
    for file in files:
        single_document(file)
        header = file.read_text(encoding="utf-8").split("trajectory:")[0]
        assert all(line.startswith("# ") for line in header.splitlines()), header
        assert "\\n\\r\\r\\n\\x0b\\x0c\\x1c\\x1d\\x1e\\x85\\u2028\\u2029\\x1b[31m" in header
    script = out.with_suffix(".sh")
    result, sent = send(script, tmp_path, "\n" * 3)
    assert result.returncode == 0, result.stderr
    assert len(sent) == 3 and not list(tmp_path.rglob("PWNED"))


@pytest.mark.parametrize("break_", LINE_BREAKS + CONTROLS)
def test_a_line_break_or_control_in_the_workspace_s_name_stays_in_the_comment(tmp_path: Path, break_: str):
    """One goal, to stdout: the header's file name must not add keys or a document (YAML reads \\x85,
    \\u2028 and \\u2029 as line breaks too) nor make the YAML unparseable (ESC, \\v, \\f)."""
    name = f"cell{break_}trajectory: {{}}{break_}---{break_}x: 1.toml"
    path = workspace(tmp_path, "GP P6;\nGP FRONT P1;\n", name=name)
    result = export(path.name, "--to", "ros2", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    documents = list(yaml.safe_load_all(result.stdout))
    assert len(documents) == 1 and list(documents[0]) == ["trajectory"]
    header = result.stdout.split("\ntrajectory:")[0]
    assert all(line.startswith("# ") for line in header.splitlines())


def test_a_line_break_or_control_in_a_program_comment_adds_nothing_to_the_goal(tmp_path: Path):
    """A comment (TOML escapes put any character in one; a newline ends it, as it ends the program's line) is
    not written, so nothing in it can end the header's comment lines."""
    escaped = [f"\\u{ord(c):04x}" for c in "".join(LINE_BREAKS + CONTROLS) if c != "\n"]
    comment = "".join(f"c{e}trajectory: {{}}{e}---{e}" for e in escaped)
    path = workspace(tmp_path, f"GP P6; # {comment}\nGP FRONT P1; # {comment}\nCLOSE; # {comment}\n")
    result = export(path.name, "--to", "ros2", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    documents = list(yaml.safe_load_all(result.stdout))
    assert len(documents) == 1 and list(documents[0]) == ["trajectory"]
    header = result.stdout.split("\ntrajectory:")[0]
    assert all(line.startswith("# ") for line in header.splitlines()) and "c\\" not in header

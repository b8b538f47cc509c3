"""The ScorBot Toolbox scripts as MATLAB/Octave reads them: run in Octave (where it is installed) against a
stand-in toolbox whose functions check their arguments and return what the toolbox's own files return, and
written by the real ``python -m virbot_tui export`` from workspaces whose file names try to break out of the
script's comments and strings."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from export_helpers import PICK_PLACE, REPOSITORY, line_of, planned
from test_export_kutzer import sim_steps, waypoints

from virbot_tui.core.visible import visible

needs_octave = pytest.mark.skipif(shutil.which("octave-cli") is None, reason="Octave is not installed here")

# A stand-in for the toolbox: each function checks its arguments as the toolbox's own file does (the range of
# ScorSetSpeed.m, the five radians and the move types of ScorSetBSEPR.m and its two refusals, the words of
# ScorSetGripper.m), logs the call and returns true, or false where a test asks for a refusal: ScorIsReady
# while a file 'not_ready' exists, the n-th ScorSetBSEPR when 'refuse_move' holds n.
STAND_IN = {
    "ScorIsReady.m": """function ok = ScorIsReady()
  ok = ~exist('not_ready', 'file');
  log_call('ready');
end""",
    "ScorSetSpeed.m": """function ok = ScorSetSpeed(p)
  if p <= 0 || p > 100, error('Percent speed must be greater than 0 and less than or equal to 100'); end
  log_call(sprintf('speed %d', round(p))); ok = true;
end""",
    "ScorSetMoveTime.m": """function ok = ScorSetMoveTime(t)
  if ~isnumeric(t) || numel(t) ~= 1 || t <= 0, error('a move time in seconds'); end
  log_call(sprintf('time %.3f', t)); ok = true;
end""",
    "ScorSetBSEPR.m": """function ok = ScorSetBSEPR(q, name, value)
  persistent moves
  if isempty(moves), moves = 0; end
  if ~isnumeric(q) || numel(q) ~= 5, error('ScorSet:BadBSEPR', 'five joints'); end
  if ~strcmpi(name, 'MoveType') || ~any(strcmpi(value, {'LinearJoint', 'LinearTask'})), error('bad move'); end
  moves = moves + 1;
  ok = ~(abs(q(1)) >= pi || q(3) > 0) && ~(exist('refuse_move', 'file') && moves == load('refuse_move'));
  if ok, log_call(sprintf('move %.6f %.6f %.6f %.6f %.6f', q)); end
end""",
    "ScorWaitForMove.m": "function ok = ScorWaitForMove()\n  log_call('wait'); ok = true;\nend",
    "ScorSetGripper.m": """function ok = ScorSetGripper(g)
  if ~any(strcmpi(g, {'Open', 'Close'})), error('Binary gripper commands must be either "Open" or "Close"'); end
  log_call(['gripper ' lower(g)]); ok = true;
end""",
    "pause.m": "function pause(s)\n  log_call(sprintf('pause %.6f', s));\nend",
    "log_call.m": """function log_call(text)
  f = fopen('calls.log', 'a'); fprintf(f, '%s\\n', text); fclose(f);
end""",
}
# The simulator's, as ScorSimInit.m, ScorSimPatch.m, ScorSimSetBSEPR.m (its move types) and ScorSimSetGripper.m
# take them.
SIM_STAND_IN = {
    "ScorSimInit.m": "function sim = ScorSimInit()\n  sim = struct('Figure', 1);\n  log_call('init');\nend",
    "ScorSimPatch.m": "function ScorSimPatch(sim)\n  log_call('patch');\nend",
    "toc.m": "function s = toc(clock)\n  s = 0;\nend",  # with pause's stand-in, no time passes
    "ScorSimSetBSEPR.m": """function ok = ScorSimSetBSEPR(sim, q, name, value)
  if ~isstruct(sim) || ~isnumeric(q) || numel(q) ~= 5, error('ScorSimSet:BadBSEPR', 'five joints'); end
  if ~strcmpi(name, 'MoveType') || ~any(strcmpi(value, {'LinearJoint', 'LinearTask', 'Instant'}))
    error('bad move');
  end
  log_call(sprintf('frame %.9f %.9f %.9f %.9f %.9f', q)); ok = true;
end""",
    "ScorSimSetGripper.m": """function ScorSimSetGripper(sim, g)
  if ~any(strcmpi(g, {'Open', 'Close'})), error('Open or Close'); end
  log_call(['gripper ' lower(g)]);
end""",
}


def export_script(folder: Path, workspace: Path, *options: str) -> str:
    """``python -m virbot_tui export WORKSPACE --to kutzer --out program.m`` in ``folder``: the script."""
    ran = subprocess.run(
        [sys.executable, "-m", "virbot_tui", "export", workspace, "--to", "kutzer", "--out", "program.m", *options],
        cwd=folder,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert ran.returncode == 0, ran.stderr
    return (folder / "program.m").read_text()


def octave(folder: Path, stand_in: dict[str, str], *flags: str) -> tuple[subprocess.CompletedProcess, list[str]]:
    """The script ``program.m`` in ``folder`` run by Octave against ``stand_in``; the run and its calls."""
    for name, text in stand_in.items():
        (folder / name).write_text(text + "\n")
    for flag in flags:
        (folder / flag[0]).write_text(flag[1])
    ran = subprocess.run(
        ["octave-cli", "--no-gui", "--quiet", "--norc", "program.m"],
        cwd=folder,
        capture_output=True,
        text=True,
        timeout=300,
    )
    log = folder / "calls.log"
    return ran, log.read_text().splitlines() if log.exists() else []


@needs_octave
def test_the_script_runs_in_octave_against_a_stand_in_toolbox(tmp_path):
    script = export_script(tmp_path, PICK_PLACE)
    ran, log = octave(tmp_path, STAND_IN)
    assert ran.returncode == 0, ran.stderr
    assert log[0] == "ready"
    moves = np.degrees([[float(v) for v in line.split()[1:]] for line in log if line.startswith("move")])
    np.testing.assert_allclose(moves, waypoints(script), atol=1e-9)
    assert [line for line in log if line.startswith("gripper")] == ["gripper open", "gripper close", "gripper open"]
    assert all(log[i + 1] == "wait" for i, line in enumerate(log) if line.startswith(("move", "gripper")))
    # every move after the first (at the speed set) has its time just before it
    moved = [i for i, line in enumerate(log) if line.startswith("move")]
    assert all(log[i - 1].startswith("time") for i in moved[1:])


@needs_octave
def test_a_move_the_controller_refuses_stops_the_script_with_the_program_line(tmp_path):
    script = export_script(tmp_path, PICK_PLACE)
    refused = 14  # the 14th ScorSetBSEPR: which statement it belongs to, from the script itself
    blocks = re.split(r"\n(?=% )", script)
    count, statement = 0, ""
    for block in blocks:
        for _ in re.findall(r"ScorSetBSEPR\(\[", block):
            count += 1
            if count == refused:
                statement = block.splitlines()[0]
    line = int(re.match(r"% line (\d+): ", statement).group(1))
    ran, log = octave(tmp_path, STAND_IN, ("refuse_move", str(refused)))
    assert ran.returncode != 0
    text = statement.split(": ", 1)[1]
    assert f"ScorSetBSEPR returned false in {text} at line {line} of " in ran.stderr
    assert "the script stops here" in ran.stderr
    assert sum(entry.startswith("move") for entry in log) == refused - 1  # nothing after the refused move
    assert log[-1] != "wait"


@needs_octave
def test_the_script_refuses_to_start_unless_the_toolbox_is_ready_and_says_how(tmp_path):
    export_script(tmp_path, PICK_PLACE)
    ran, log = octave(tmp_path, STAND_IN, ("not_ready", ""))
    assert ran.returncode != 0
    assert "The ScorBot Toolbox is not ready (ScorIsReady is false)" in ran.stderr
    assert "ScorInit; ScorHome;" in ran.stderr
    assert log == ["ready"]  # no other call


def test_every_toolbox_call_of_the_script_is_checked_and_the_readiness_first(tmp_path):
    script = export_script(tmp_path, PICK_PLACE)
    code = [line for line in script.splitlines() if line and not line.startswith("%")]
    toolbox = [line for line in code if "Scor" in line and not line.startswith("virbot_")]
    assert toolbox[0] == "if ~ScorIsReady"
    for line in toolbox[3:]:  # the error naming ScorInit and ScorHome, then every call
        assert re.fullmatch(
            r"if ~Scor\w+(\(.*\))?, error\('virbot:stopped', virbot_stopped, '\w+', virbot_at\); end", line
        )


@needs_octave
def test_the_simulator_moves_the_arm_joint_linearly_frame_by_frame_in_real_time(tmp_path):
    script = export_script(tmp_path, PICK_PLACE, "--sim")
    ran, log = octave(tmp_path, {**STAND_IN, **SIM_STAND_IN})
    assert ran.returncode == 0, ran.stderr
    steps = sim_steps(script)
    frames = np.array([[float(v) for v in line.split()[1:]] for line in log if line.startswith("frame")])
    assert len(frames) > 10 * len(steps)  # not one jump per waypoint
    # every frame lies on the joint-linear move between two consecutive rows, in order
    row = 0
    for frame in frames[1:]:
        while not on_segment(frame, steps[row, 1:6], steps[min(row + 1, len(steps) - 1), 1:6]):
            row += 1
            assert row < len(steps), frame
    pauses = [float(line.split()[1]) for line in log if line.startswith("pause")]
    assert max(pauses) == pytest.approx(planned(PICK_PLACE).plan.duration, abs=1e-3)
    assert pauses == sorted(pauses)  # each frame shown when the plan reaches it
    assert [line for line in log if line.startswith("gripper")] == ["gripper open", "gripper close", "gripper open"]
    closed = log.index("gripper close")
    assert sum(line.startswith("frame") for line in log[:closed]) > 0
    assert steps[steps[:, 6] == 0, 7][0] == line_of(PICK_PLACE, "CLOSE;")


def on_segment(point: np.ndarray, a: np.ndarray, b: np.ndarray) -> bool:
    step = b - a
    share = float(np.clip((point - a) @ step / max(step @ step, 1e-18), 0, 1))
    return bool(np.abs(a + share * step - point).max() < 2e-6)


def test_each_header_names_only_calls_its_script_makes(tmp_path):
    for options in ((), ("--sim",)):
        script = export_script(tmp_path, PICK_PLACE, *options)
        header, code = script.split("\n\n", 1)
        code = re.sub(r"'[^'\n]*'", "''", code)  # the calls, not the words of the messages
        named = set(re.findall(r"\b(Scor\w+|pause|tic|toc)\b", header.split("% Calls:")[1]))
        called = set(re.findall(r"\b(Scor\w+|pause|tic|toc)\s*[(;,]", code)) | set(re.findall(r"~(Scor\w+)", code))
        assert named == called, options


# Every line terminator that Python (str.splitlines), YAML (LF, CR, NEL, U+2028, U+2029) or MATLAB (LF, CR)
# knows: a file name holding one must not end the comment it is written in.
TERMINATORS = ["\n", "\r", "\r\n", "\v", "\f", "\x1c", "\x1d", "\x1e", "\x85", "\u2028", "\u2029"]
ESCAPE = "fid=fopen('INJECTED.txt','w');fprintf(fid,'ran');fclose(fid);"


@pytest.mark.parametrize("sim", [False, True], ids=["arm", "sim"])
@pytest.mark.parametrize("terminator", TERMINATORS, ids=[visible(t) for t in TERMINATORS])
def test_a_file_name_that_breaks_the_line_stays_in_its_comment_and_its_string(tmp_path, terminator, sim):
    name = f"x{terminator}{ESCAPE}{terminator}%.toml"
    workspace = tmp_path / name
    shutil.copyfile(PICK_PLACE, workspace)
    script = export_script(tmp_path, Path(name), *(["--sim"] if sim else []))
    assert script.splitlines() == script.split("\n")[:-1]  # no line break but the script's own
    assert "virbot_program = '" + visible(name).replace("'", "''") + "';" in script
    assert all(line.startswith("%") for line in script.splitlines() if ESCAPE in line and "virbot_program" not in line)
    if shutil.which("octave-cli") and terminator in ("\n", "\r", "\r\n", "\u2028"):
        ran, _ = octave(tmp_path, {**STAND_IN, **SIM_STAND_IN})
        assert ran.returncode == 0, ran.stderr
        assert not (tmp_path / "INJECTED.txt").exists()


@needs_octave
def test_a_quote_in_the_file_name_stays_in_its_string(tmp_path):
    name = f"it's');{ESCAPE}%'.toml"
    shutil.copyfile(PICK_PLACE, tmp_path / name)
    export_script(tmp_path, Path(name))
    ran, _ = octave(tmp_path, STAND_IN, ("refuse_move", "1"))
    assert not (tmp_path / "INJECTED.txt").exists()
    assert f"in the move to HOME, where it starts, of {name}:" in ran.stderr  # the name as it is, in the message


def test_the_summary_on_the_terminal_spells_out_the_file_names_control_characters(tmp_path):
    name = "x\x1b]0;owned\x07\n.toml"
    shutil.copyfile(PICK_PLACE, tmp_path / name)
    ran = subprocess.run(
        [sys.executable, "-m", "virbot_tui", "export", name, "--to", "kutzer", "--out", "program.m"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, "PYTHONPATH": str(REPOSITORY)},
    )
    assert ran.returncode == 0
    assert "\x1b" not in ran.stderr and "x\\x1b]0;owned\\x07\\n.toml: " in ran.stderr

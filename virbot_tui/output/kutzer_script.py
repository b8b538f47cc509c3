"""``virbot export --to kutzer``: a MATLAB/Octave script for Kutzer's ScorBot Toolbox, one call per line with
its joint values, blocks named after the program's lines; ``--sim`` the same motion for the toolbox's
simulator, a dry run in real time as planned.

The calls are the toolbox's own (kutzer/ScorBotToolbox, ScorBotToolboxFunctions/): ScorIsReady (ScorIsReady.m:
false until ScorInit and ScorHome have run); ScorSetSpeed(percent), 0 < percent <= 100 (ScorSetSpeed.m);
ScorSetMoveTime(seconds) (ScorSetMoveTime.m); ScorSetBSEPR(BSEPR, 'MoveType', 'LinearJoint'), BSEPR the five
joints in radians (ScorSetBSEPR.m); ScorWaitForMove (ScorWaitForMove.m); ScorSetGripper('Open' | 'Close')
(ScorSetGripper.m). Each returns false instead of raising when the toolbox or the controller refuses, so the
script checks every one and stops with an error naming the program line. For the simulator: ScorSimInit and
ScorSimPatch (ScorSimInit.m, ScorSimPatch.m), ScorSimSetBSEPR(sim, BSEPR, 'MoveType', 'Instant')
(ScorSimSetBSEPR.m) frame by frame along each joint-linear move, and ScorSimSetGripper(sim, 'Open' | 'Close')
(ScorSimSetGripper.m).

Text from outside (the workspace's file name, the statements' text) reaches the script only through
:func:`matlab_comment` and :func:`matlab_text`: spelt out where it would break a line, quotes doubled.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator

import numpy as np

from ..core.diagnostics import counted
from ..core.exports import SMALLEST_MOVE_DEG, Hold, SetGripper, SetSpeed, Step, ToolboxScript, Waypoint, toolbox_script
from ..core.planning import Samples, format_duration
from ..core.visible import visible
from .exports import ExportRefused, ExportWriter

# Seconds between two frames of the simulator's dry run: smooth enough to watch, few enough to draw in time.
SIM_FRAME_S = 0.04
_STOPPED = "error('virbot:stopped', virbot_stopped, '{call}', virbot_at);"


def matlab_comment(text: str) -> str:
    """``text`` as one MATLAB comment line: every line break (LF, CR, VT, FF, NEL, U+2028, U+2029) and control
    character spelt out (``visible``), so nothing after it becomes code."""
    return f"% {visible(text)}"


def matlab_text(text: str) -> str:
    """``text`` as a MATLAB character vector literal, ``'it''s'``: on one line (``visible``), quotes doubled."""
    return "'" + visible(text).replace("'", "''") + "'"


def _bsepr(joints: np.ndarray) -> str:
    """``(5,)`` degrees -> ``[b, s, e, p, r]`` in radians, 6 decimals."""
    return "[" + ", ".join(f"{value:.6f}" for value in np.radians(joints).tolist()) + "]"


class ToolboxScriptWriter(ExportWriter):
    suffix = ".m"
    noun = "waypoint"

    def _export(self, samples: Samples, summary: dict) -> None:
        source = self.source
        script = toolbox_script(samples, source.statements, source.robot, self.options.tolerance, source.joint_speed)
        if script.refused:
            raise ExportRefused(script.diagnostics)
        self.warnings = script.diagnostics
        self.points = script.waypoints
        planned = format_duration(summary["duration_s"])
        lines = iter(self._simulated(script, planned) if self.options.sim else self._for_the_arm(script, planned))
        while chunk := list(itertools.islice(lines, _LINES_PER_WRITE)):  # a long script never whole in memory
            self.handle.write(("\n".join(chunk) + "\n").encode())

    def _for_the_arm(self, script: ToolboxScript, planned: str) -> Iterator[str]:
        name, tolerance = self.source.name, self.options.tolerance
        moving = sum(step.seconds for step in script.steps if isinstance(step, Waypoint))
        holding = sum(step.seconds for step in script.steps if isinstance(step, Hold))
        waypoints = counted(script.waypoints, "waypoint")
        yield from [
            matlab_comment(f"{name} for Kutzer's ScorBot Toolbox (MATLAB/Octave; ER-4U and ER-4PC on"),
            f"% Controller-USB): {waypoints}, joint-linear moves within {tolerance:g} mm of the planned curve, no",
            f"% two closer than {SMALLEST_MOVE_DEG} degrees in every joint (the toolbox skips smaller moves). The arm",
            "% stops at every waypoint: each move takes its planned time or, where stopping there needs longer, the",
            f"% least its joints allow from rest to rest: {format_duration(moving + holding)} of moves and waits "
            f"against the {planned} planned.",
            "% Joints: BSEPR in radians: base, shoulder, elbow, wrist pitch, wrist roll (ScorSetBSEPR.m).",
            "% Calls: ScorIsReady; ScorSetSpeed (percent, the first move only); ScorSetMoveTime (seconds, each move);",
            "% ScorSetBSEPR; ScorWaitForMove; ScorSetGripper; pause (WAIT). Each toolbox call returns false when the",
            "% toolbox or the controller refuses it: the script then stops with an error naming the program line.",
            "% Written by virbot export, to be read and edited line by line.",
            "",
            f"virbot_program = {matlab_text(name)};",
            "virbot_stopped = '%s returned false in %s: the ScorBot Toolbox or its controller refused it; "
            "the script stops here, the arm where it is';",
            "if ~ScorIsReady",
            "  error('virbot:notReady', '%s', ['The ScorBot Toolbox is not ready (ScorIsReady is false), so ' "
            "virbot_program ' does not run: initialise and home the arm first with  ScorInit; ScorHome;  "
            "then run this script again']);",
            "end",
        ]
        statement = None
        for step in script.steps:
            if step.statement != statement:
                statement = step.statement
                where = self.source.named(statement) if statement >= 0 else "the move to HOME, where it starts,"
                yield ""
                yield matlab_comment(self.source.label(statement))
                yield f"virbot_at = {matlab_text(f'{where} of {name}')};"
            yield from self._step(step)

    def _step(self, step: Step) -> list[str]:
        match step:
            case SetSpeed(percent=percent):
                return [_checked(f"ScorSetSpeed({percent})")]
            case Waypoint(joints=joints, seconds=seconds):
                timed = [_checked(f"ScorSetMoveTime({seconds:.3f})")] if seconds > 0 else []
                return [*timed, _checked(f"ScorSetBSEPR({_bsepr(joints)}, 'MoveType', 'LinearJoint')"), _WAIT]
            case SetGripper(open=is_open):
                return [_checked(f"ScorSetGripper({_gripper_word(is_open)})"), _WAIT]
            case Hold(seconds=seconds):
                return [f"pause({seconds:g});"]
        raise TypeError(step)

    def _simulated(self, script: ToolboxScript, planned: str) -> list[str]:
        """The dry run: a table of the steps (when the plan reaches each, its joints, the gripper, its program
        line) and one loop that moves the simulated arm joint-linearly from row to row, in real time."""
        name, tolerance = self.source.name, self.options.tolerance
        first_open = next(step.open for step in script.steps if isinstance(step, SetGripper))
        joints = next(step.joints for step in script.steps if isinstance(step, Waypoint))
        rows, gripper, block = [], int(first_open), None
        for step in script.steps[2:]:  # after the speed and the gripper as the program starts
            if isinstance(step, Waypoint):
                joints = step.joints
            if isinstance(step, SetGripper):
                gripper = int(step.open)
            line = self.source.lines[step.statement] if step.statement >= 0 else 0
            row = f"  {step.t:.3f}, {_bsepr(joints)[1:-1]}, {gripper}, {line}"
            if step.statement != block:
                block = step.statement
                row += "  " + matlab_comment(self.source.label(block))
            rows.append(row)
        return [
            matlab_comment(f"{name} for the simulator of Kutzer's ScorBot Toolbox (MATLAB/Octave): a dry run in"),
            f"% real time as planned ({planned}): {counted(script.waypoints, 'waypoint')}, the simulated arm moving",
            f"% joint-linearly from each to the next, as the arm does, within {tolerance:g} mm of the planned curve.",
            "% Calls: ScorSimInit; ScorSimPatch; ScorSimSetBSEPR, 'Instant' for each frame along a move (the",
            "% simulator's own 'LinearJoint' gives every move the same time, whatever its length); ScorSimSetGripper;",
            "% pause; tic and toc. For the arm itself: virbot export --to kutzer, without --sim.",
            "% Written by virbot export, to be read and edited line by line.",
            "",
            f"virbot_program = {matlab_text(name)};",
            "% Each row: when the plan reaches it (s); BSEPR in radians: base, shoulder, elbow, wrist pitch, wrist",
            "% roll (ScorSimSetBSEPR.m); the gripper from then on (1 open, 0 closed); its program line (0: the start).",
            "virbot_steps = [",
            *rows,
            "];",
            "virbot_grip = {'Close', 'Open'};",
            "sim = ScorSimInit;",
            "ScorSimPatch(sim);",
            f"ScorSimSetGripper(sim, {_gripper_word(first_open)});",
            "ScorSimSetBSEPR(sim, virbot_steps(1, 2:6), 'MoveType', 'Instant');",
            "virbot_clock = tic;",
            "for virbot_k = 2:size(virbot_steps, 1)",
            "  virbot_from = virbot_steps(virbot_k - 1, :);",
            "  virbot_to = virbot_steps(virbot_k, :);",
            "  if virbot_to(7) ~= virbot_from(7)  % the gripper moves as its OPEN or CLOSE starts",
            "    ScorSimSetGripper(sim, virbot_grip{virbot_to(7) + 1});",
            "  end",
            "  virbot_span = virbot_to(1) - virbot_from(1);",
            f"  virbot_frames = max(1, ceil(virbot_span / {SIM_FRAME_S:g}));",
            "  for virbot_share = (1:virbot_frames) / virbot_frames",
            "    virbot_q = virbot_from(2:6) + virbot_share * (virbot_to(2:6) - virbot_from(2:6));",
            "    if ~ScorSimSetBSEPR(sim, virbot_q, 'MoveType', 'Instant')",
            "      error('virbot:stopped', 'ScorSimSetBSEPR returned false at line %d of %s: the dry run stops here', "
            "virbot_to(8), virbot_program);",
            "    end",
            "    pause(max(0, virbot_from(1) + virbot_share * virbot_span - toc(virbot_clock)));",
            "  end",
            "end",
        ]


_LINES_PER_WRITE = 10_000
_WAIT = "if ~ScorWaitForMove, " + _STOPPED.format(call="ScorWaitForMove") + " end"


def _checked(call: str) -> str:
    """``call`` as a statement that stops the script when the toolbox returns false."""
    return f"if ~{call}, " + _STOPPED.format(call=call.split("(")[0]) + " end"


def _gripper_word(is_open: bool) -> str:
    return "'Open'" if is_open else "'Close'"

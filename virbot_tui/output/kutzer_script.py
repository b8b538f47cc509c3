"""``virbot export --to kutzer``: a MATLAB/Octave script for Kutzer's ScorBot Toolbox, one call per line with
its joint values, blocks named after the program's lines; ``--sim`` the same motion for the toolbox's
simulator, timed as planned.

The calls are the toolbox's own (kutzer/ScorBotToolbox, ScorBotToolboxFunctions/): ScorSetSpeed(percent),
0 < percent <= 100 (ScorSetSpeed.m); ScorSetBSEPR(BSEPR, 'MoveType', 'LinearJoint'), BSEPR the five joints in
radians (ScorSetBSEPR.m); ScorWaitForMove (ScorWaitForMove.m); ScorSetGripper('Open' | 'Close')
(ScorSetGripper.m); and for the simulator ScorSimInit and ScorSimPatch (ScorSimInit.m, ScorSimPatch.m),
ScorSimSetBSEPR(sim, BSEPR, 'MoveType', 'Instant') (ScorSimSetBSEPR.m), ScorSimSetGripper(sim, 'Open' |
'Close') (ScorSimSetGripper.m).
"""

from __future__ import annotations

import numpy as np

from ..core.diagnostics import counted
from ..core.exports import SMALLEST_MOVE_DEG, Hold, SetGripper, SetSpeed, Step, Waypoint, toolbox_script
from ..core.planning import Samples, format_duration
from .exports import ExportRefused, ExportWriter

_SHORTEST_PAUSE_S = 0.0005  # a pause that rounds to 0.000 s is left out


class ToolboxScriptWriter(ExportWriter):
    suffix = ".m"
    noun = "waypoint"

    def _export(self, samples: Samples, summary: dict) -> None:
        source, sim = self.source, self.options.sim
        script = toolbox_script(samples, source.statements, source.robot, self.options.tolerance, source.joint_speed)
        if script.refused:
            raise ExportRefused(script.diagnostics)
        self.warnings = script.diagnostics
        self.points = script.waypoints
        lines = self._header(script.waypoints, summary)
        if sim:
            lines += ["sim = ScorSimInit;", "ScorSimPatch(sim);"]
        statement, time = None, 0.0
        for step in script.steps:
            if step.statement != statement:
                statement = step.statement
                lines += ["", f"% {source.label(statement)}"]
            if sim and not isinstance(step, SetSpeed):
                if step.t - time >= _SHORTEST_PAUSE_S:
                    lines.append(f"pause({step.t - time:.3f});")
                time = step.t
            lines += self._step(step)
        self.handle.write(("\n".join(lines) + "\n").encode())

    def _header(self, count: int, summary: dict) -> list[str]:
        name, tolerance = self.source.name, self.options.tolerance
        planned, waypoints = format_duration(summary["duration_s"]), counted(count, "waypoint")
        if self.options.sim:
            what = [
                f"% {name} for the simulator of Kutzer's ScorBot Toolbox (MATLAB/Octave): a dry run, timed",
                f"% as planned ({planned}): {waypoints}, joint-linear moves within {tolerance:g} mm of the",
                "% planned path. For the arm itself: virbot export --to kutzer, without --sim.",
            ]
        else:
            what = [
                f"% {name} for Kutzer's ScorBot Toolbox (MATLAB/Octave; ER-4U and ER-4PC on Controller-USB):",
                f"% {waypoints}, joint-linear moves within {tolerance:g} mm of the planned path, no two",
                f"% closer than {SMALLEST_MOVE_DEG} degrees in every joint (the toolbox skips smaller moves). The arm",
                f"% stops at every waypoint, so it takes longer than the {planned} planned.",
                "% Once a session, before it: ScorInit; ScorHome;",
            ]
        return [
            *what,
            "% Joints: BSEPR in radians: base, shoulder, elbow, wrist pitch, wrist roll (ScorSetBSEPR.m).",
            "% Speeds: percent, 0 < percent <= 100 (ScorSetSpeed.m), each statement's fastest joint's share of",
            "% its maximum speed. Written by virbot export, to be read and edited line by line.",
        ]

    def _step(self, step: Step) -> list[str]:
        match step:
            case SetSpeed(percent=percent):
                return [] if self.options.sim else [f"ScorSetSpeed({percent});"]
            case Waypoint(joints=joints):
                values = ", ".join(f"{value:.6f}" for value in np.radians(joints).tolist())
                if self.options.sim:
                    return [f"ScorSimSetBSEPR(sim, [{values}], 'MoveType', 'Instant');"]
                return [f"ScorSetBSEPR([{values}], 'MoveType', 'LinearJoint');", "ScorWaitForMove;"]
            case SetGripper(open=is_open):
                return self._gripper(is_open)
            case Hold(seconds=seconds):
                return [] if self.options.sim else [f"pause({seconds:g});"]
        raise TypeError(step)

    def _gripper(self, is_open: bool) -> list[str]:
        state = "'Open'" if is_open else "'Close'"
        if self.options.sim:
            return [f"ScorSimSetGripper(sim, {state});"]
        return [f"ScorSetGripper({state});", "ScorWaitForMove;"]

"""``virbot export --to ros2``: FollowJointTrajectory goals as YAML, one single-document file per stretch
between gripper commands, each under a header that says what comes before it, where the arm must stand and
the units; with several goals, a shell script that sends them in turn and stops at each gripper command.

Layout: one goal is the file ``--out`` names (or stdout). Several goals need a regular file's name,
``goal.yaml``: they become ``goal.1.yaml``, ``goal.2.yaml`` … beside it, and ``goal.sh`` sends them (the file
``goal.yaml`` itself is left as it was). Written as PyYAML writes it (the points by our own writer, the same
text many times faster); every text from outside (the file name, the statements) goes into a comment through
``visible`` and into the script through ``shlex.quote``.
"""

from __future__ import annotations

import os
import shlex
from collections.abc import Iterator
from typing import BinaryIO

import numpy as np
import yaml

from ..core.diagnostics import EXPORT_REFUSED, Diagnostic
from ..core.exports import NANOSECONDS, TrajectoryGoal, TrajectoryGoals, trajectory_goals
from ..core.exports.ros2 import CONTROLLER_ACCELERATION_LIMIT, CONTROLLER_SPEED_LIMIT
from ..core.planning import Samples, format_duration
from ..core.visible import visible
from .exports import ROS2_ACTION, ExportRefused, ExportWriter

ACTION_TYPE = "control_msgs/action/FollowJointTrajectory"
# libyaml's emitter where PyYAML was built with it: the same YAML, written faster.
_BaseDumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


class _Flow(list):
    """A list written on one line, ``[a, b, c]``: a point's five joints read as one row."""


class _GoalDumper(_BaseDumper):  # type: ignore[misc, valid-type]
    pass


_GoalDumper.add_representer(
    _Flow, lambda dumper, data: dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=True)
)


def goal_files(path: str, count: int) -> tuple[list[str], str]:
    """The files of ``count`` goals exported to ``path`` (``goal.yaml``): ``goal.1.yaml`` …, and the script
    ``goal.sh`` that sends them, beside it."""
    root, suffix = os.path.splitext(path)
    return [f"{root}.{number}{suffix or '.yaml'}" for number in range(1, count + 1)], f"{root}.sh"


class TrajectoryGoalsYaml(ExportWriter):
    """Goals for ``ros2 action send_goal <controller>/follow_joint_trajectory
    control_msgs/action/FollowJointTrajectory``: ``trajectory.joint_names`` and ``points`` with positions
    (rad), velocities (rad/s) and ``time_from_start`` (sec, nanosec)."""

    suffix = ".yaml"
    noun = "point"

    def _export(self, samples: Samples, summary: dict) -> None:
        source = self.source
        found = trajectory_goals(samples, source.statements, source.robot, self.options.tolerance)
        if found.refusals:
            raise ExportRefused(found.refusals)
        self.points = found.points
        count = len(found.goals)
        if count <= 1:
            self.handle.write(self._header(found, 1, "").encode())
            if count == 1:
                self._document(self.handle, found.goals[0])
            return
        destination = self.destination
        if destination is None or not destination.atomic:
            raise ExportRefused([self._needs_files(found, destination.name if destination else "stdout")])
        paths, script = goal_files(destination.name, count)
        for number, path in enumerate(paths, start=1):
            handle = destination.beside(path).handle
            handle.write(self._header(found, number, os.path.basename(path)).encode())
            self._document(handle, found.goals[number - 1])
        destination.beside(script).handle.write(self._script(found, paths, script).encode())
        destination.instead()
        self.written = f"{paths[0]} … {paths[-1]} and {script}"

    def _needs_files(self, found: TrajectoryGoals, name: str) -> Diagnostic:
        """Why several goals cannot go to stdout, a FIFO or a device: at the gripper command that splits them."""
        split = found.goals[1].after[0]
        message = (
            f"{self.source.named(split)} splits the program into {len(found.goals)} ROS 2 goals, each written "
            f"to a file of its own with a script that sends them, which {visible(name)} cannot hold"
        )
        hint = "give --out a file's name, such as --out goal.yaml (for goal.1.yaml … and goal.sh)"
        return Diagnostic.at(self.source.statements[split].span, "error", EXPORT_REFUSED, message, hint)

    def _header(self, found: TrajectoryGoals, number: int, file_name: str) -> str:
        """The comment lines above goal ``number`` (of one file, or of the program's only goal)."""
        source, count = self.source, len(found.goals)
        if count == 0:
            lines = [
                f"# {visible(source.name)}: nothing moves, so there is no {ACTION_TYPE} goal to send to {ROS2_ACTION}."
            ]
            if found.trailing:
                done = " and ".join(source.named(index) for index in found.trailing)
                lines.append(
                    f"# {done} move the gripper alone: operate it by hand (scorbot_ros2 has no gripper controller)."
                )
            return "\n".join(lines) + "\n"
        lines = [
            f"# {visible(source.name)}: {ACTION_TYPE} goal {number} of {count} for {ROS2_ACTION} "
            f"(scorbot_ros2), the TCP within {self.options.tolerance:g} mm of the planned path."
        ]
        goal = found.goals[number - 1]
        start = ", ".join(f"{value:.6f}" for value in np.radians(goal.joints[0]).tolist())
        if goal.after:
            done = " and ".join(source.named(index) for index in goal.after)
            before = f"After {done}: operate the gripper first (scorbot_ros2 has no gripper controller)."
        else:
            before = "The program's start: the arm at its first pose (HOME)."
        runs = "; ".join(source.label(index) for index in goal.statements) or "the arm keeps still"
        lines += [
            f"# {before}",
            f"# The arm must stand at [{start}] rad (base, shoulder, elbow, wrist pitch, wrist roll)",
            f"# before it is sent. {len(goal.nanoseconds)} points, {format_duration(goal.duration)}: {runs}.",
            "# Units: positions rad, velocities rad/s, time_from_start (sec, nanosec) from the goal's start.",
            f"# {self._peaks(goal)}",
        ]
        if file_name:
            sent = visible(shlex.quote(file_name))
            lines.append(f'# Send it alone: ros2 action send_goal {ROS2_ACTION} {ACTION_TYPE} "$(cat {sent})"')
        if number == count:
            lines += self._trailing(found)
        return "\n".join(lines) + "\n"

    def _peaks(self, goal: TrajectoryGoal) -> str:
        """What the controller's spline asks of the joints, against the ER-4pc controller's limits."""
        speed = np.max(goal.peak_speed / np.asarray(CONTROLLER_SPEED_LIMIT))
        acceleration = np.max(goal.peak_acceleration / np.asarray(CONTROLLER_ACCELERATION_LIMIT))
        said = (
            f"On the controller's spline the joints reach {speed:.0%} of the ER-4pc controller's speed limit "
            f"and {acceleration:.0%} of its acceleration limit"
        )
        if max(speed, acceleration) > 1 + 1e-6:
            return said + " (more than that controller gives: it will lag the path there)."
        return said + "."

    def _trailing(self, found: TrajectoryGoals) -> list[str]:
        if not found.trailing:
            return []
        done = " and ".join(self.source.named(index) for index in found.trailing)
        return [f"# After it, {done}: nothing moves after it; the program ends."]

    def _document(self, handle: BinaryIO, goal: TrajectoryGoal) -> None:
        """The goal's YAML document, as PyYAML writes it (the joint names through PyYAML, which quotes a name
        it would read as something else, such as ``true``; the points by :func:`_points`, far faster), into
        ``handle`` a block of points at a time."""
        names = yaml.dump(_Flow(self.options.joint_names), Dumper=_GoalDumper, width=1000).rstrip("\n")
        handle.write(f"trajectory:\n  joint_names: {names}\n  points:\n".encode())
        for text in _points(goal):
            handle.write(text.encode())

    def _script(self, found: TrajectoryGoals, paths: list[str], script: str) -> str:
        """A POSIX shell script that sends every goal in turn from its file beside it, stops after any goal
        that does not succeed, and waits for enter at each gripper command."""
        source, count = self.source, len(found.goals)
        lines = [
            "#!/bin/sh",
            f"# {visible(source.name)}: sends its {count} {ACTION_TYPE} goals in turn to a running",
            "# joint_trajectory_controller (scorbot_ros2), each from its file beside this script, and stops",
            "# at every gripper command for you to operate the gripper (scorbot_ros2 has no gripper controller).",
            f"# Usage: sh {visible(shlex.quote(os.path.basename(script)))} [ACTION]",
            f"#   ACTION: the controller's action, default {ROS2_ACTION}",
            "#   (/<name>/joint_trajectory_controller/follow_joint_trajectory for a bringup with name:=<name>).",
            "set -eu",
            f"action=${{1:-{ROS2_ACTION}}}",
            'here=$(dirname -- "$0"; printf x) && here=${here%??}  # a folder name may end with a newline',
            "log=$(mktemp) && trap 'rm -f -- \"$log\"' EXIT",
            "send() {",
            "    printf '%s\\n' \"$2\"",
            f'    ros2 action send_goal "$action" {ACTION_TYPE} "$(cat -- "$here/$1")" | tee -- "$log"',
            "    if ! grep -q 'status: SUCCEEDED' \"$log\"; then",
            "        printf '%s did not succeed: stopping here\\n' \"$1\" >&2",
            "        exit 1",
            "    fi",
            "}",
            "gripper() {",
            "    printf '%s\\n' \"$1\"",
            "    printf 'press enter when it is done (ctrl+c stops): '",
            "    read -r _",
            "}",
        ]
        first = ", ".join(f"{value:.4f}" for value in np.radians(found.goals[0].joints[0]).tolist())
        lines.append("gripper " + shlex.quote(f"The arm must stand at the program's first pose (HOME), [{first}] rad."))
        for number, (goal, path) in enumerate(zip(found.goals, paths, strict=True), start=1):
            if goal.after:
                lines.append("gripper " + shlex.quote(self._operate(goal.after)))
            runs = "; ".join(source.label(index) for index in goal.statements) or "the arm keeps still"
            said = f"goal {number} of {count} ({format_duration(goal.duration)}): {runs}"
            lines.append(f"send {shlex.quote(os.path.basename(path))} {shlex.quote(said)}")
        if found.trailing:
            lines.append("gripper " + shlex.quote(self._operate(found.trailing) + " The program ends."))
        lines.append("printf 'the program is done\\n'")
        return "\n".join(lines) + "\n"

    def _operate(self, grips: tuple[int, ...]) -> str:
        """``Now CLOSE at line 13: close the gripper.``"""
        done = " then ".join(self.source.named(index) for index in grips)
        last = "open" if self.source.statements[grips[-1]].open else "close"
        return f"Now {done}: {last} the gripper."


# Points written at a time: the text of a long goal is never whole in memory.
POINTS_PER_WRITE = 10_000


def _points(goal: TrajectoryGoal) -> Iterator[str]:
    """The goal's ``points`` as block-sequence items, in the text PyYAML writes for them, ``POINTS_PER_WRITE``
    at a time: positions and velocities in radians rounded to 9 decimals, flow lists of floats written as
    PyYAML writes a float."""
    for first in range(0, len(goal.nanoseconds), POINTS_PER_WRITE):
        rows = slice(first, first + POINTS_PER_WRITE)
        positions = _floats(np.round(np.radians(goal.joints[rows]), 9))
        velocities = _floats(np.round(np.radians(goal.velocities[rows]), 9))
        seconds, nanoseconds = np.divmod(goal.nanoseconds[rows], NANOSECONDS)
        yield "".join(
            f"  - positions: [{p}]\n    velocities: [{v}]\n    time_from_start: {{sec: {s}, nanosec: {n}}}\n"
            for p, v, s, n in zip(positions, velocities, seconds.tolist(), nanoseconds.tolist(), strict=True)
        )


def _floats(values: np.ndarray) -> list[str]:
    """``(K, 5)`` -> ``K`` rows ``a, b, c, d, e``, each float as PyYAML's representer writes it: ``repr``, with
    ``.0`` before an exponent that has no dot (``1.0e-09``: YAML 1.1 reads ``1e-09`` as a string)."""
    return [", ".join(map(_float, row)) for row in values.tolist()]


def _float(value: float) -> str:
    if value != value:
        return ".nan"
    if value in (np.inf, -np.inf):
        return ".inf" if value > 0 else "-.inf"
    text = repr(value).lower()
    return text.replace("e", ".0e", 1) if "e" in text and "." not in text else text

"""``virbot export --to ros2``: FollowJointTrajectory goals as YAML documents, one per stretch between
gripper commands, each preceded by a comment saying what comes before it. Written with PyYAML."""

from __future__ import annotations

import numpy as np
import yaml

from ..core.diagnostics import counted
from ..core.exports import NANOSECONDS, TrajectoryGoal, trajectory_goals
from ..core.planning import Samples, format_duration
from .exports import ROS2_ACTION, ExportWriter

# libyaml's emitter where PyYAML was built with it: the same YAML, written faster.
_BaseDumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


class _Flow(list):
    """A list written on one line, ``[a, b, c]``: a point's five joints read as one row."""


class _FlowMap(dict):
    """A mapping written on one line, ``{sec: 1, nanosec: 500000000}``."""


class _GoalDumper(_BaseDumper):  # type: ignore[misc, valid-type]
    pass


_GoalDumper.add_representer(
    _Flow, lambda dumper, data: dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=True)
)
_GoalDumper.add_representer(
    _FlowMap, lambda dumper, data: dumper.represent_mapping("tag:yaml.org,2002:map", data, flow_style=True)
)


class TrajectoryGoalsYaml(ExportWriter):
    """Goals for ``ros2 action send_goal <controller>/follow_joint_trajectory
    control_msgs/action/FollowJointTrajectory``: ``trajectory.joint_names`` and ``points`` with positions
    (rad), velocities (rad/s) and ``time_from_start`` (sec, nanosec)."""

    suffix = ".yaml"
    noun = "point"

    def _export(self, samples: Samples, summary: dict) -> None:
        source = self.source
        found = trajectory_goals(samples, source.statements, source.robot, self.options.tolerance)
        count = len(found.goals)
        lines = [
            f"# {source.name}: {counted(count, 'control_msgs/action/FollowJointTrajectory goal')}"
            f" for {ROS2_ACTION} (scorbot_ros2),",
            "# one per stretch between gripper commands, the TCP within "
            f"{self.options.tolerance:g} mm of the planned path at every planned sample's time.",
            "# Send them in order: each starts where the one before ends.",
        ]
        documents = []
        for number, goal in enumerate(found.goals, start=1):
            documents.append(self._comment(goal, number, count) + self._document(goal))
        text = "\n".join(lines) + "\n" + "---\n".join(documents)
        if found.trailing:
            done = " and ".join(source.named(index) for index in found.trailing)
            text += f"# after {done}: nothing moves after it; the program ends\n"
        self.handle.write(text.encode())
        self.points = found.points

    def _comment(self, goal: TrajectoryGoal, number: int, count: int) -> str:
        source = self.source
        if goal.after:
            done = " and ".join(source.named(index) for index in goal.after)
            before = f"after {done} (operate the gripper first)"
        else:
            before = "from the program's start at HOME"
        runs = "; ".join(source.label(index) for index in goal.statements) or "the arm keeps still"
        return (
            f"# goal {number} of {count}, {before}: {len(goal.nanoseconds)} points, "
            f"{format_duration(goal.duration)}; {runs}\n"
        )

    def _document(self, goal: TrajectoryGoal) -> str:
        positions = np.round(np.radians(goal.joints), 9).tolist()
        velocities = np.round(np.radians(goal.velocities), 9).tolist()
        seconds, nanoseconds = np.divmod(goal.nanoseconds, NANOSECONDS)
        points = [
            {
                "positions": _Flow(p),
                "velocities": _Flow(v),
                "time_from_start": _FlowMap(sec=s, nanosec=n),
            }
            for p, v, s, n in zip(positions, velocities, seconds.tolist(), nanoseconds.tolist(), strict=True)
        ]
        document = {"trajectory": {"joint_names": _Flow(self.options.joint_names), "points": points}}
        return yaml.dump(document, Dumper=_GoalDumper, sort_keys=False, default_flow_style=False, width=1000)

"""Exports of a clean plan (REFERENCE §8), Textual-free: the algorithms that the formats of ``virbot_tui.output``
write out. ``ros2``: trajectory goals per gripper stretch; ``kutzer``: the ScorBot Toolbox's steps and its
refusals; ``resample``: fixed-rate rows; ``decimation``: the fewest points within a tolerance, shared."""

from .kutzer import (
    SMALLEST_MOVE_DEG,
    TOOLBOX_LIMITS_DEG,
    Hold,
    SetGripper,
    SetSpeed,
    Step,
    ToolboxScript,
    Waypoint,
    toolbox_joints,
    toolbox_script,
)
from .resample import COLUMNS as FIXED_RATE_COLUMNS
from .resample import FixedRateRows, fixed_rate_rows, row_count
from .ros2 import NANOSECONDS, TrajectoryGoal, TrajectoryGoals, trajectory_goals

__all__ = [
    "FIXED_RATE_COLUMNS",
    "NANOSECONDS",
    "SMALLEST_MOVE_DEG",
    "TOOLBOX_LIMITS_DEG",
    "FixedRateRows",
    "Hold",
    "SetGripper",
    "SetSpeed",
    "Step",
    "ToolboxScript",
    "TrajectoryGoal",
    "TrajectoryGoals",
    "Waypoint",
    "fixed_rate_rows",
    "row_count",
    "toolbox_joints",
    "toolbox_script",
    "trajectory_goals",
]

"""Planning: motion statements -> validated samples (REFERENCE §4).

A program is laid out statement by statement into moves (``layout``: cheap, only control points are
solved), then sampled (``sampling``), solved by IK and validated (``validation``), by one of the two
``strategies``: ``two-pass`` interpolates the whole path and solves all of it, ``fused`` interpolates and
solves chunk by chunk and streams the chunks out. Both evaluate every sample with the same elementwise
arithmetic, so they give identical samples.
"""

from .control_points import Postures, approach_pose, check_control_points, describe_point_failure, resolve_poses
from .laws import GRIPPER_SECONDS, Trapezoid, format_duration, joint_trapezoid
from .samples import (
    COLLISION,
    CSV_COLUMNS,
    GRIPPER_CLOSED,
    GRIPPER_OPEN,
    SAMPLE_STATUS_NAMES,
    ControlPointCheck,
    PathTooLong,
    Plan,
    PlanParameters,
    Samples,
)
from .strategies import BYTES_PER_SAMPLE, DEFAULT_CHUNK, PlanStream, count_samples, plan, plan_stream
from .validation import DIAGNOSTIC_CODE_OF_STATUS, joint_jumps

__all__ = [
    "GRIPPER_SECONDS",
    "Trapezoid",
    "format_duration",
    "joint_trapezoid",
    "BYTES_PER_SAMPLE",
    "COLLISION",
    "CSV_COLUMNS",
    "DEFAULT_CHUNK",
    "DIAGNOSTIC_CODE_OF_STATUS",
    "GRIPPER_CLOSED",
    "GRIPPER_OPEN",
    "ControlPointCheck",
    "PathTooLong",
    "Plan",
    "PlanParameters",
    "PlanStream",
    "Postures",
    "SAMPLE_STATUS_NAMES",
    "Samples",
    "approach_pose",
    "check_control_points",
    "count_samples",
    "describe_point_failure",
    "joint_jumps",
    "plan",
    "plan_stream",
    "resolve_poses",
]

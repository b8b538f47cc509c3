"""The Textual-free core: the arm, curves, planning, validation, the language, workspace files, the plot.

>>> from virbot_tui.core import ER4PC, catmull_rom
>>> robot = ER4PC()
>>> robot.fk([0, 0, 0, 0, 0]).round(3).tolist()
[603.125, 0.0, 349.0, 0.0, 0.0]
"""

from .curves import catmull_rom, line, unwrap_degrees
from .diagnostics import Diagnostic, Span
from .errors import EditRefused, VirbotError
from .planning import (
    CSV_COLUMNS,
    ControlPointCheck,
    PathTooLong,
    Plan,
    PlanParameters,
    Samples,
    check_control_points,
    plan,
    plan_stream,
    resolve_poses,
)
from .points import TaughtPoint
from .robot import ER4PC, IKSolution, RobotModel
from .statements import Approach, GoPosition, GoSmooth, Gripper, Home, PointRef

__all__ = [
    "CSV_COLUMNS",
    "ER4PC",
    "Approach",
    "ControlPointCheck",
    "Diagnostic",
    "EditRefused",
    "GoPosition",
    "GoSmooth",
    "Gripper",
    "Home",
    "IKSolution",
    "PathTooLong",
    "Plan",
    "PlanParameters",
    "PointRef",
    "RobotModel",
    "Samples",
    "Span",
    "TaughtPoint",
    "VirbotError",
    "catmull_rom",
    "check_control_points",
    "line",
    "plan",
    "plan_stream",
    "resolve_poses",
    "unwrap_degrees",
]

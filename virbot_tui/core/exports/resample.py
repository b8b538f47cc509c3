"""The timed trajectory resampled at a fixed rate (REFERENCE §8's CSV), for anything that streams set-points.

Row k is at exactly ``k / rate`` seconds, and the last row at the program's end. The joints are interpolated
linearly in time between the two samples around each row (samples of one time: the last of them, the state
the arm leaves it in); the pose is the forward kinematics of those joints; the gripper is a step that
switches when its OPEN or CLOSE starts, so that it has the command's 0.5 s to move.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from ..planning import Samples
from ..robot import RobotModel

COLUMNS = ("t", "j1", "j2", "j3", "j4", "j5", "gripper", "x", "y", "z", "pitch", "roll")


@dataclass(frozen=True)
class FixedRateRows:
    """Rows ``t`` ``(M,)`` s, ``joints`` ``(M, 5)`` degrees, ``gripper`` ``(M,)`` (1 open), ``pose`` ``(M, 5)``."""

    t: np.ndarray
    joints: np.ndarray
    gripper: np.ndarray
    pose: np.ndarray


def row_count(samples: Samples, rate: float) -> int:
    """How many rows ``rate`` Hz gives: every ``k / rate`` before the end, and the end."""
    duration = samples.duration
    steps = int(np.ceil(duration * rate - 1e-9))  # k / rate < duration for k < steps
    while steps > 0 and (steps - 1) / rate >= duration:
        steps -= 1
    return steps + 1


def fixed_rate_rows(samples: Samples, robot: RobotModel, rate: float, block: int) -> Iterator[FixedRateRows]:
    """The rows at ``rate`` Hz, ``block`` at a time."""
    total = row_count(samples, rate)
    t = samples.t - samples.t[0]
    for first in range(0, total, block):
        k = np.arange(first, min(first + block, total))
        at = k / rate
        at[k == total - 1] = t[-1]
        after = np.clip(np.searchsorted(t, at, side="right") - 1, 0, len(t) - 1)
        following = np.minimum(after + 1, len(t) - 1)
        span = t[following] - t[after]
        share = np.divide(at - t[after], span, out=np.zeros_like(at), where=span > 0)
        joints = samples.joints[after] + share[:, None] * (samples.joints[following] - samples.joints[after])
        commanded = np.minimum(np.searchsorted(t, at, side="left"), len(t) - 1)
        yield FixedRateRows(at, joints, samples.gripper[commanded], robot.fk(joints).reshape(-1, 5))

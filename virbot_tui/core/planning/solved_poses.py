"""The IK of a layout's control points, solved ahead in one call and looked up as the layout asks.

One IK call costs some 150 µs of set-up whatever its size, and a layout asks two or three per statement:
100,000 statements spent half a minute there. Their poses are all known before the layout starts (a
target depends on where the arm is, never on how it stands), so they are solved together, once each.
"""

from __future__ import annotations

import numpy as np

from ..robot import SINGULAR_RADIUS_MM, IKSolution, RobotModel

# Poses this close to the base axis are always solved as asked: there the base angle is the one held
# before, which a pose solved ahead cannot know (the margin keeps rounding on the IK's own test out of it).
_AXIS_MARGIN_MM = 2 * SINGULAR_RADIUS_MM


class SolvedPoses:
    """IK solutions of ``elbow`` looked up by pose (its exact bytes), or solved when not solved ahead.

    A pose off the base axis has one solution, whichever poses are solved with it (the IK's promise), so a
    looked-up row is, to the bit, what a call of its own would give.
    """

    def __init__(self, robot: RobotModel, elbow: str) -> None:
        self.robot = robot
        self.elbow = elbow
        self._row_of: dict[bytes, int] = {}
        self._solution: IKSolution | None = None

    def solve_ahead(self, poses: np.ndarray) -> None:
        """Solve ``(N, 5)`` poses (mm, degrees) at once, each distinct one once, for ``solve`` to find."""
        poses = np.ascontiguousarray(poses, dtype=float).reshape(-1, 5)
        off_axis = np.sqrt(poses[:, 0] * poses[:, 0] + poses[:, 1] * poses[:, 1]) >= _AXIS_MARGIN_MM
        rows: list[int] = []
        for index in np.flatnonzero(off_axis):
            if self._row_of.setdefault(poses[index].tobytes(), len(rows)) == len(rows):
                rows.append(index)
        if rows:
            self._solution = self.robot.ik(poses[rows], elbow=self.elbow)

    def solve(self, poses: np.ndarray, seed_base: float) -> IKSolution:
        """The IK of ``(k, 5)`` poses as ``robot.ik(poses, elbow, seed_base)`` gives it."""
        poses = np.ascontiguousarray(poses, dtype=float)
        rows = [self._row_of.get(pose.tobytes()) for pose in poses]
        if self._solution is None or None in rows:
            return self.robot.ik(poses, elbow=self.elbow, seed_base=seed_base)
        found = self._solution
        index = np.array(rows)
        return IKSolution(
            self.robot,
            found.joints[index],
            found.code[index],
            found.reach_distance[index],
            found.limit_joint[index],
            found.too_close[index],
        )

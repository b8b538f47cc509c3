"""The postures of a layout's control points, solved ahead in one call and looked up as the layout asks.

One IK call costs some 150 µs of set-up whatever its size, and so does a collision check; a layout asks for
two or three of each per statement: 100,000 statements spent half a minute there. Their poses are all known
before the layout starts (a target depends on where the arm is, never on how it stands), so they are solved
and checked together, once each.
"""

from __future__ import annotations

import numpy as np

from ..collision import Contacts, World
from ..robot import SINGULAR_RADIUS_MM, IKSolution, RobotModel
from .control_points import Postures

# Poses this close to the base axis are always solved as asked: there the base angle is the one held
# before, which a pose solved ahead cannot know (the margin keeps rounding on the IK's own test out of it).
_AXIS_MARGIN_MM = 2 * SINGULAR_RADIUS_MM


class SolvedPoses:
    """Postures of ``elbow`` in ``world`` looked up by pose (its exact bytes), or found when not solved ahead.

    A pose off the base axis has one solution whichever poses are solved with it (the IK's promise), and
    its contacts are its own, so a looked-up row is, to the bit, what a call of its own would give.
    """

    def __init__(self, robot: RobotModel, elbow: str, world: World) -> None:
        self.robot = robot
        self.elbow = elbow
        self.world = world
        self._row_of: dict[bytes, int] = {}
        self._solution: IKSolution | None = None
        self._contact_of: np.ndarray = np.empty(0, dtype=np.int64)  # per row: its contact's index, or -1
        self._contacts = Contacts.none()

    def solve_ahead(self, poses: np.ndarray) -> None:
        """Solve ``(N, 5)`` poses (mm, degrees) at once, each distinct one once, for ``postures`` to find."""
        poses = np.ascontiguousarray(poses, dtype=float).reshape(-1, 5)
        off_axis = np.sqrt(poses[:, 0] * poses[:, 0] + poses[:, 1] * poses[:, 1]) >= _AXIS_MARGIN_MM
        rows: list[int] = []
        for index in np.flatnonzero(off_axis):
            if self._row_of.setdefault(poses[index].tobytes(), len(rows)) == len(rows):
                rows.append(index)
        if not rows:
            return
        postures = Postures.of(poses[rows], self.robot, self.elbow, self.world)
        self._solution, self._contacts = postures.solution, postures.contacts
        self._contact_of = np.full(len(rows), -1, dtype=np.int64)
        self._contact_of[postures.contacts.rows] = np.arange(len(postures.contacts))

    def postures(self, poses: np.ndarray, seed_base: float) -> Postures:
        """The postures at ``(k, 5)`` poses as ``Postures.of(poses, robot, elbow, world, seed_base)`` finds them."""
        poses = np.ascontiguousarray(poses, dtype=float)
        rows = [self._row_of.get(pose.tobytes()) for pose in poses]
        if None in rows:
            return Postures.of(poses, self.robot, self.elbow, self.world, seed_base=seed_base)
        found, index = self._solution, np.array(rows)
        solution = IKSolution(
            self.robot,
            found.joints[index],
            found.code[index],
            found.reach_distance[index],
            found.limit_joint[index],
            found.too_close[index],
        )
        which = self._contact_of[index]
        hits = np.flatnonzero(which >= 0)
        k = which[hits]
        contacts = Contacts(
            hits.astype(np.int64), self._contacts.link[k], self._contacts.target[k], self._contacts.depth[k]
        )
        return Postures(solution, contacts, self.world)

    def solve(self, poses: np.ndarray, seed_base: float) -> IKSolution:
        """The IK of ``(k, 5)`` poses as ``robot.ik(poses, elbow, seed_base)`` gives it."""
        return self.postures(poses, seed_base).solution

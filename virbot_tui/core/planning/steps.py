"""The clock's per-sample stage (REFERENCE §7, see ``timing``): each row's step from the row before it, the TCP's
distance ``d`` (mm), the time its fastest joint needs at its maximum speed ``r`` (s) and each joint's turn ``dq``
(degrees, signed: the joints' accelerations come from it).

A step depends on its two rows alone, so it has the same bits whichever block or thread computes it (the same
operations in the same order on every element). A long feed of rows (two-pass: the whole path) has its steps
computed by a thread of the pool a few blocks ahead of the clock, which meanwhile runs the sequential stage
(the scans) on the blocks before: the two stages on two cores. A short one has them computed as the clock
reaches them.
"""

from __future__ import annotations

import threading
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from ..parallel import background_pool

# Rows of a block of steps, and of the clock's blocks (timing._BLOCK, which says why this many).
STEP_BLOCK = 65_536
# The numbers of a step: d, r, and the five joints' turns.
STEPS = 7
# Feeds of more rows than this have their steps computed on another thread: shorter ones would wait for it.
AHEAD_ABOVE = 2 * STEP_BLOCK
# Blocks of steps the thread may compute ahead of those the clock is at: the arrays of that many blocks,
# reused (a few MB: they stay in the cache and fault no fresh pages, which steps for the whole feed did).
_BLOCKS_AHEAD = 3


class StepsAsNeeded:
    """The steps of a feed's rows ``pose``, ``joints`` ``(n, 5)`` (mm, degrees), computed as they are asked
    for, in order: by :meth:`fill` into the caller's arrays, or by :meth:`rows` into one block's, whose views
    are good until the next call. Row 0's step is from
    ``previous_pose`` and ``previous_joints`` ``(5,)``; ``seconds_per_degree`` ``(5,)`` is 1 / each joint's
    maximum speed (deg/s)."""

    def __init__(
        self,
        pose: np.ndarray,
        joints: np.ndarray,
        previous_pose: np.ndarray,
        previous_joints: np.ndarray,
        seconds_per_degree: np.ndarray,
    ) -> None:
        self.pose_t, self.joints_t = pose.T, joints.T
        self.seconds_per_degree = seconds_per_degree
        self.first = _first_step(pose, joints, previous_pose, previous_joints, seconds_per_degree)
        size = min(STEP_BLOCK, len(pose))
        self._rows_out = np.empty((STEPS, size))
        self._scratch = np.empty(size)

    def rows(self, a: int, b: int) -> np.ndarray:
        """``(STEPS, b-a)``: ``d`` mm, ``r`` s and ``dq`` (5 rows, degrees) of rows a … b-1 (at most STEP_BLOCK
        of them)."""
        block = self._rows_out[:, : b - a]
        self.fill(block, a)
        return block

    def fill(self, out: np.ndarray, a: int) -> None:
        """The steps of rows a … a+k-1 into ``out`` ``(STEPS, k)`` (k at most STEP_BLOCK)."""
        self._compute(out, a, self._scratch)

    def _compute(self, out: np.ndarray, a: int, scratch: np.ndarray) -> None:
        if a == 0:
            out[:, 0] = self.first
            out, a = out[:, 1:], 1
        _fill(out, self.pose_t, self.joints_t, self.seconds_per_degree, a, scratch)

    def close(self) -> None:
        """The feed is over (done, or failed)."""


class StepsAhead(StepsAsNeeded):
    """:class:`StepsAsNeeded` whose blocks a thread of the pool computes in order, at most _BLOCKS_AHEAD ahead
    of the one last asked for, and :meth:`fill` copies; :meth:`close` it when the feed is over."""

    def __init__(self, pool: ThreadPoolExecutor, *args) -> None:
        super().__init__(*args)
        n = self.pose_t.shape[1]
        self._blocks = -(-n // STEP_BLOCK)
        self._ring = np.empty((_BLOCKS_AHEAD + 1, STEPS, STEP_BLOCK))  # and the block being read
        self._worker_scratch = np.empty(STEP_BLOCK)
        self._done = 0  # blocks computed
        self._reading = 0  # the first block the clock may still read
        self._closed = False
        self._changed = threading.Condition()
        self._future = pool.submit(self._compute_ahead)

    def _compute_ahead(self) -> None:
        """The thread's work: the blocks in order, each once its slot of the ring is free."""
        try:
            for block in range(self._blocks):
                with self._changed:
                    self._changed.wait_for(lambda block=block: self._closed or block <= self._reading + _BLOCKS_AHEAD)
                    if self._closed:
                        return
                a = block * STEP_BLOCK
                out = self._ring[block % len(self._ring), :, : min(STEP_BLOCK, self.pose_t.shape[1] - a)]
                self._compute(out, a, self._worker_scratch)
                with self._changed:
                    self._done = block + 1
                    self._changed.notify_all()
        finally:
            with self._changed:
                self._closed = True
                self._changed.notify_all()

    def _block(self, block: int) -> np.ndarray:
        """Block ``block``'s ``(STEPS, rows)`` steps, once computed."""
        with self._changed:
            self._changed.wait_for(lambda: self._done > block or self._closed)
        if self._done <= block:
            self._future.result()  # the thread's error
            raise RuntimeError("the steps' thread stopped before their rows")  # pragma: no cover
        return self._ring[block % len(self._ring)]

    def fill(self, out: np.ndarray, a: int) -> None:
        b = a + out.shape[1]
        first, last = a // STEP_BLOCK, (b - 1) // STEP_BLOCK
        with self._changed:  # the blocks before ``first`` are done with
            self._reading = first
            self._changed.notify_all()
        for block in range(first, last + 1):
            start, stop = max(a, block * STEP_BLOCK), min(b, (block + 1) * STEP_BLOCK)
            steps = self._block(block)[:, start - block * STEP_BLOCK : stop - block * STEP_BLOCK]
            out[:, start - a : stop - a] = steps

    def close(self) -> None:
        with self._changed:
            self._closed = True
            self._changed.notify_all()
        self._future.result()


def steps_for(
    pose: np.ndarray,
    joints: np.ndarray,
    previous_pose: np.ndarray,
    previous_joints: np.ndarray,
    seconds_per_degree: np.ndarray,
) -> StepsAsNeeded:
    """The steps of a feed's rows (see :class:`StepsAsNeeded`): computed ahead on another thread if it is
    long."""
    pool = background_pool() if len(pose) > AHEAD_ABOVE else None
    if pool is None:
        return StepsAsNeeded(pose, joints, previous_pose, previous_joints, seconds_per_degree)
    return StepsAhead(pool, pose, joints, previous_pose, previous_joints, seconds_per_degree)


def _first_step(
    pose: np.ndarray,
    joints: np.ndarray,
    previous_pose: np.ndarray,
    previous_joints: np.ndarray,
    seconds_per_degree: np.ndarray,
) -> np.ndarray:
    """Row 0's ``(STEPS,)`` step from the row before (the arithmetic of :func:`_fill`, for its bits)."""
    gap = pose[0, :3] - previous_pose[:3]
    square = gap * gap
    turn = joints[0] - previous_joints
    return np.array([np.sqrt(square[0] + square[1] + square[2]), (np.abs(turn) * seconds_per_degree).max(), *turn])


def _fill(
    out: np.ndarray,
    pose_t: np.ndarray,
    joints_t: np.ndarray,
    seconds_per_degree: np.ndarray,
    a: int,
    scratch: np.ndarray,
) -> None:
    """The steps ``out`` ``(STEPS, k)`` of rows a … a+k-1 (a ≥ 1) of ``pose_t``, ``joints_t`` ``(5, n)``."""
    d, r, dq = out[0], out[1], out[2:]
    b = a + len(d)
    step = scratch[: b - a]
    for axis in range(3):
        row = pose_t[axis]
        square = step if axis else d
        np.subtract(row[a:b], row[a - 1 : b - 1], out=square)
        square *= square
        if axis:
            d += step
    np.sqrt(d, out=d)
    for joint, row in enumerate(joints_t):
        this = step if joint else r
        np.subtract(row[a:b], row[a - 1 : b - 1], out=dq[joint])
        np.abs(dq[joint], out=this)
        this *= seconds_per_degree[joint]
        if joint:
            np.maximum(r, step, out=r)


__all__ = ["STEPS", "STEP_BLOCK", "StepsAhead", "StepsAsNeeded", "steps_for"]

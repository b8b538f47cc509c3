"""The greedy search of ``decimation`` for many stretches of a path at once: a program of 100 000 short moves
is searched in a few hundred numpy passes (one per probe of the doubling and bisection, for every stretch
still searching), not in a Python call per move and probe.

Units: joints degrees, positions mm; arrays document their shapes. A stretch is a pair of sample indexes
``first < last``; its arrays are ``(K,)`` int64.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..robot import RobotModel
from .decimation import CURVE_POINTS_PER_STEP, DenseCurve, tcp_positions


def ragged(starts: np.ndarray, stops: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The indexes ``starts[k] … stops[k]-1`` of every group ``k``, one after the other: ``(flat, group,
    offsets)``, ``flat`` and ``group`` ``(sum of lengths,)``, ``offsets`` ``(K,)`` where each group begins."""
    lengths = np.maximum(stops - starts, 0)
    offsets = np.concatenate([[0], np.cumsum(lengths)[:-1]]).astype(np.int64)
    group = np.repeat(np.arange(len(starts)), lengths)
    flat = np.arange(int(lengths.sum()), dtype=np.int64) - offsets[group] + starts[group]
    return flat, group, offsets


def group_max(values: np.ndarray, offsets: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """``(K,)``: the largest of ``values`` in each group (``offsets``, ``lengths``), -inf for an empty one."""
    found = np.full(len(offsets), -np.inf)
    filled = lengths > 0
    if filled.any():
        found[filled] = np.maximum.reduceat(values, offsets[filled])
    return found


def furthest_fits(
    first: np.ndarray, last: np.ndarray, fits: Callable[[np.ndarray, np.ndarray], np.ndarray]
) -> np.ndarray:
    """:func:`~.decimation.furthest_fit` for every stretch at once: ``fits(a, b)`` answers ``(M,)`` bool for
    ``(M,)`` pairs. The same probes in the same order per stretch, so the same answers."""
    good = first + 1
    found = np.where(good >= last, last, -1)
    step = np.full(len(first), 2, dtype=np.int64)
    bad = np.zeros(len(first), dtype=np.int64)
    doubling = found < 0
    while doubling.any():  # each pass probes every stretch still doubling, at twice its last reach
        k = np.flatnonzero(doubling)
        probe = np.minimum(first[k] + step[k], last[k])
        ok = fits(first[k], probe)
        good[k[ok]] = probe[ok]
        reached = k[ok & (probe == last[k])]
        found[reached] = last[reached]
        step[k[ok]] *= 2
        bad[k[~ok]] = probe[~ok]
        doubling[k[~ok]] = False
        doubling[reached] = False
    while True:  # then bisects between the last fit and the first misfit
        k = np.flatnonzero((found < 0) & (bad - good > 1))
        if len(k) == 0:
            break
        middle = (good[k] + bad[k]) // 2
        ok = fits(first[k], middle)
        good[k[ok]] = middle[ok]
        bad[k[~ok]] = middle[~ok]
    return np.where(found < 0, good, found)


def joint_linear_errors(
    robot: RobotModel, joints: np.ndarray, curve: DenseCurve, a: np.ndarray, b: np.ndarray
) -> np.ndarray:
    """``(M,)`` mm: for each joint-linear move from sample ``a`` to sample ``b`` (``(M,)``, ``a < b``; every
    joint turning at once, in proportion, as a controller's joint move does), the largest distance between
    its TCP and the planned ``curve`` (:func:`~.decimation.dense_curve`) through ``joints`` ``(N, 5)`` degrees.

    Each point of the curve between is compared with the move where it has done the same share of its joint
    travel: a bound on how far either path strays from the other (every point of each has one of the other
    within it)."""
    lo = (a - curve.first) * CURVE_POINTS_PER_STEP
    hi = (b - curve.first) * CURVE_POINTS_PER_STEP
    point, group, offsets = ragged(lo, hi + 1)
    travel = curve.travel[point] - curve.travel[lo][group]
    whole = (curve.travel[hi] - curve.travel[lo])[group]
    share = np.divide(travel, whole, out=np.zeros_like(travel), where=whole > 0)
    start = joints[a][group]
    moved = start + share[:, None] * (joints[b][group] - start)
    distance = np.linalg.norm(tcp_positions(robot, moved) - curve.tcp[point], axis=1)
    return np.maximum.reduceat(distance, offsets)

"""Fewer points along a planned path, within a tolerance: the greedy search that the ROS 2 goals and the
ScorBot Toolbox's waypoints share, for many stretches of the path at once, and the fits it asks about
(``decimation`` measures them).

A planned path has a sample every few millimetres (thousands on a fine curve); a controller interpolates
between the points it is given, so most samples can go. From each kept point the search keeps the furthest
sample whose interpolation from it stays within the tolerance of the plan in between: it doubles the reach
while the interpolation fits, then bisects between the last fit and the first misfit. That is the greedy
furthest reach, found by bisection: every kept stretch is checked and fits, but the count is not always the
smallest possible (a shorter first reach can sometimes allow fewer points later, and a misfit between two
fits can hide a further fit).

Every stretch still searching is probed in the same numpy pass, so a program of 100 000 short moves takes a
few hundred passes (one per probe of the doubling and bisection), not a Python call per move and probe.

Units: joints degrees, times seconds, positions mm; arrays document their shapes. A stretch is a pair of
sample (or point) indexes ``first < last``; its arrays are ``(K,)`` int64.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..robot import RobotModel
from .decimation import CURVE_POINTS_PER_STEP, DenseCurve, SplineStretch, hermite, tcp_positions, within_limits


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
    first: np.ndarray,
    last: np.ndarray,
    fits: Callable[[np.ndarray, np.ndarray], np.ndarray],
    guess: np.ndarray | None = None,
) -> np.ndarray:
    """For every stretch, the furthest ``b`` in ``first + 1 … last`` for which ``fits(first, b)`` (the
    interpolation from ``first`` to ``b`` stays within tolerance), found by doubling and bisection; ``first + 1``
    when nothing fits, since the next sample is the nearest point there is. ``fits(a, b)`` answers ``(M,)``
    bool for ``(M,)`` pairs.

    ``guess`` ``(K,)``: a reach to try first where it is above 0 (the one before along the path: reaches
    change slowly), then one sample, two, four… further while it fits, or nearer while it does not, before
    the bisection: about two probes where the reach stays the same, instead of a doubling from the start."""
    guess = np.zeros(len(first), dtype=np.int64) if guess is None else guess
    good, bad = first + 1, last + 1  # good fits (the next sample, by convention); bad: the nearest misfit known
    searching = np.flatnonzero(good < last)
    good[good >= last] = last[good >= last]
    if len(searching) == 0:
        return good
    probe = np.minimum(first + np.where(guess > 0, np.maximum(guess, 2), 2), last)
    further = np.where(guess > 0, 1, probe - first)  # from a fit: each probe's step, doubled after each
    ok = fits(first[searching], probe[searching])
    good[searching[ok]], bad[searching[~ok]] = probe[searching[ok]], probe[searching[~ok]]
    rising = searching[ok & (probe[searching] < last[searching])]
    falling = searching[~ok]  # the first probe missed: step back from it
    while len(rising):  # each probe costs its reach: doubling keeps the total within twice the furthest fit
        probe = np.minimum(good[rising] + further[rising], last[rising])
        further[rising] *= 2
        ok = fits(first[rising], probe)
        good[rising[ok]], bad[rising[~ok]] = probe[ok], probe[~ok]
        rising = rising[ok & (probe < last[rising])]
    nearer = np.ones(len(first), dtype=np.int64)
    while len(falling):
        probe = bad[falling] - nearer[falling]
        nearer[falling] *= 2
        inside = probe > first[falling] + 1
        falling, probe = falling[inside], probe[inside]
        if len(falling) == 0:
            break
        ok = fits(first[falling], probe)
        good[falling[ok]], bad[falling[~ok]] = probe[ok], probe[~ok]
        falling = falling[~ok]
    while True:  # then bisects between the last fit and the first misfit
        k = np.flatnonzero(bad - good > 1)
        if len(k) == 0:
            break
        middle = (good[k] + bad[k]) // 2
        ok = fits(first[k], middle)
        good[k[ok]] = middle[ok]
        bad[k[~ok]] = middle[~ok]
    return good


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


# Points whose stretches ``greedy_points`` searches together: bounds the memory of the probes.
POINTS_PER_BLOCK = 20_000


def stretch_blocks(starts: np.ndarray, stops: np.ndarray) -> list[tuple[int, int]]:
    """The stretches ``starts[k] … stops[k]`` (``(K,)``, in order) in blocks of about ``POINTS_PER_BLOCK``
    points: ``(first, stop)``, the stretches ``first … stop-1``, each block at least one stretch."""
    blocks, first = [], 0
    while first < len(starts):
        stop = max(int(np.searchsorted(stops, starts[first] + POINTS_PER_BLOCK, side="right")), first + 1)
        blocks.append((first, stop))
        first = stop
    return blocks


def greedy_points(
    starts: np.ndarray, stops: np.ndarray, reach: Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]
) -> np.ndarray:
    """The points kept from each ``starts[k]`` to its ``stops[k]`` (``(K,)``, in order, each stretch from one
    rest of the arm to the next): each the one that ``reach(first, last, guess)`` picks after the one before
    (``(M,)`` each: the furthest that fits, :func:`furthest_fits`; ``guess`` the reach before in the same
    stretch, 0 at its start), the stretches of about ``POINTS_PER_BLOCK`` points at once; ``(P,)`` sorted, the
    starts and stops among them."""
    kept = [starts, stops]
    for first, stop in stretch_blocks(starts, stops):
        at, ends = starts[first:stop].copy(), stops[first:stop]
        before = np.zeros(len(at), dtype=np.int64)
        going = np.flatnonzero(at < ends)
        while len(going):  # a pass per point kept in the longest stretch
            found = reach(at[going], ends[going], before[going])
            before[going] = found - at[going]
            at[going] = found
            kept.append(found)
            going = going[found < ends[going]]
    return np.unique(np.concatenate(kept))


def hermite_fits(
    stretch: SplineStretch,
    tolerance: float,
    a: np.ndarray,
    b: np.ndarray,
    *,
    allowed: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """``(M,)`` bool: for each pair of points ``a < b`` ``(M,)`` of ``stretch``, whether the controller's
    spline from ``a`` to ``b`` (:func:`~.decimation.hermite`) puts the TCP within ``tolerance`` mm of the plan
    at every point's time between and halfway between two points, and keeps every joint within its speed
    and acceleration limits anywhere on it (:func:`~.decimation.within_limits`, in closed form): the
    stretch's, or ``allowed``'s, speeds and accelerations ``(K, 5)`` for the pairs from each point.
    The spline to the next point fits, as the nearest there is."""
    fits = np.ones(len(a), dtype=bool)
    between = np.flatnonzero(b - a > 1)
    if len(between):
        limits = None if allowed is None else (allowed[0][a[between]], allowed[1][a[between]])
        fits[between] = within_limits(stretch, a[between], b[between], limits)
        between = between[fits[between]]
    if len(between) == 0:
        return fits
    a, b = a[between], b[between]
    inside, inside_group, _ = ragged(a + 1, b)  # the points between
    halves, halves_group, _ = ragged(a, b)  # each interval's middle
    times = stretch.times
    at = np.concatenate([times[inside], 0.5 * (times[halves] + times[halves + 1])])
    group = np.concatenate([inside_group, halves_group])
    moved, _ = hermite(times, stretch.joints, stretch.velocities, a[group], b[group], at)
    planned = np.concatenate([stretch.positions[inside], stretch.middles[halves]])
    strays = np.linalg.norm(tcp_positions(stretch.robot, moved) - planned, axis=1) > tolerance
    fits[between] = np.bincount(group, weights=strays, minlength=len(between)) == 0
    return fits

"""Path moves timed whole (REFERENCE §7, see ``timing``): M moves of n rows each at once, the same kernels in the
same order as the clock's move-by-move path, so that a move has the same bits whichever way it is timed; and
the bound a move starts with, at rest. Units: mm, seconds, degrees.
"""

from __future__ import annotations

import numpy as np

from .profiles import (
    Scratch,
    backward_pass,
    forward_pass,
    hold_to_bends,
    interval_caps,
    interval_times,
    joint_terms,
    sample_bounds,
    sample_caps,
)
from .steps import STEPS

# A sample runs "at" its joint cap when its squared speed is this close to the cap's.
AT_CAP = 1.0 - 1e-9


def start_bound(dq: np.ndarray, d: np.ndarray, max_acceleration: np.ndarray, acceleration) -> np.ndarray:
    """``(..., 1)`` the most the TCP may speed up (mm/s²) at the start of moves, at rest, whose first intervals
    turn the joints by ``dq`` ``(5, ..., 1)`` degrees over ``d`` ``(..., 1)`` mm: ``sample_bounds`` of a sample
    with no interval before it (its q′ the first interval's own: the central one of the sample after it is
    a mean with the second interval's, and may ask a few percent more of a joint). At rest no q″ term counts,
    so it is the sample's least bound at rest, min(acceleration, d·min α/|dq|) (``joint_terms``' ``at_rest``, here
    in doubles), the TCP's where it does not move."""
    alpha = np.reshape(max_acceleration, (5,) + (1,) * (dq.ndim - 1))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # a joint that does not turn: inf
        least = np.fmin.reduce(np.divide(alpha, np.abs(dq)), axis=0)
        least *= d
    bound = np.fmin(least, acceleration)
    np.copyto(bound, acceleration, where=d < np.finfo(float).tiny)
    return bound


def time_path_moves(
    speed: np.ndarray,
    acceleration: np.ndarray,
    steps: np.ndarray,
    max_acceleration: np.ndarray,
    scratch: Scratch,
    counts: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """M whole path moves of n rows each, from rest to rest: their rows' steps ``(STEPS, M, n)`` -> each
    interval's seconds ``(M, n)``, the mask of the rows a joint holds back ``(M, n)``, the TCP's speed there
    ``(k,)`` and whether a joint's acceleration holds it ``(k,)``; ``speed``, ``acceleration`` ``(M, 1)``. The
    move-by-move path's steps (``timing.Clock``'s _feed_path, _know and _release, all of a move at once) on every move
    together. The seconds and the mask are arrays of ``scratch``, good until its next use.

    ``counts`` ``(M,)``: each move's rows, where moves of fewer rows than n are padded to n with rows of no
    length and no turn (one call for moves of a few lengths: a call's numpy calls are most of a short move's
    cost). A move ends at rest at its own last row; the padding after it changes none of its bits (its terms
    are those of the last row, at rest, and a minimum or a running sum over equal terms gives the same)."""
    d, r = steps[0], steps[1]
    m, n = d.shape
    ends = None if counts is None else np.arange(n) >= np.asarray(counts)[:, None] - 1  # a move's last row, on

    def at_ends(array: np.ndarray, value: float | bool) -> None:
        if ends is None:
            array[:, -1] = value
        else:
            array[ends] = value

    def take(name: str, shape: tuple[int, ...] = (m, n), dtype: type = float) -> np.ndarray:
        return scratch.take(("path moves", name), shape, dtype)  # fresh pages would cost more than the work

    w_interval_caps = interval_caps(d, r, speed, take("w_interval_caps"))
    after = take("after", (STEPS, m, n))  # the interval after each sample: none after the last
    after[:, :, :-1] = steps[:, :, 1:]
    after[:, :, -1] = 0.0
    back_before, back_after = take("back_before"), take("back_after")
    bends, span, at_rest = take("bends"), take("span"), take("at_rest")
    terms = joint_terms(
        steps[2:], after[2:], d, after[0], max_acceleration, acceleration, bends, span, at_rest, back_before,
        back_after, scratch,
    )  # fmt: skip
    caps = np.minimum(w_interval_caps, back_before, out=take("caps"))
    np.minimum(caps[:, 1:], back_after[:, :-1], out=caps[:, 1:])
    w_caps = take("w_caps")
    sample_caps(caps, w_caps[:, :-1])
    at_ends(w_caps, 0.0)  # a move ends at rest
    uncurved = take("uncurved")  # the caps of the joints' speeds alone
    sample_caps(w_interval_caps, uncurved[:, :-1])
    at_ends(uncurved, 0.0)
    at_ends(bends, np.inf)  # at rest by the move's end: no bend
    hold_to_bends(w_caps, bends, np.inf, np.inf)
    up_at, down_at = take("up_at"), take("down_at")
    sample_bounds(terms, span, at_rest, w_caps, up_at, down_at, scratch)
    curved = np.less(w_caps, uncurved, out=take("curved", dtype=bool))
    up, down = take("up"), take("down")
    up[:, :1], down[:, :1] = up_at[:, :1], down_at[:, :1]
    np.minimum(up_at[:, 1:], up_at[:, :-1], out=up[:, 1:])
    np.minimum(down_at[:, 1:], down_at[:, :-1], out=down[:, 1:])
    start = start_bound(steps[2:, :, :1], d[:, :1], max_acceleration, acceleration)
    np.minimum(up[:, :1], start, out=up[:, :1])
    trapezoid_caps = take("trapezoid_caps")
    np.maximum(w_caps[:, 1:], w_caps[:, :-1], out=trapezoid_caps[:, 1:])
    trapezoid_caps[:, 0] = np.inf  # no sample before the first
    at_ends(trapezoid_caps, np.inf)  # at rest by the move's end, not by a cap: its interval's own cap
    np.minimum(trapezoid_caps, caps, out=trapezoid_caps)
    sums = take("sums", dtype=complex)
    np.multiply(up, d, out=sums.real)
    np.multiply(down, d, out=sums.imag)
    sums *= 2.0
    np.cumsum(sums, axis=1, out=sums)
    s_up, s_down = take("s_up"), take("s_down")
    s_up[...], s_down[...] = sums.real, sums.imag
    top = speed * speed
    forward = take("forward")
    forward_pass(w_caps, s_up, top, top, forward, take("forward work"))
    w = take("w", (m, n + 1))
    w[:, 0] = 0.0  # and starts at rest
    np.minimum(backward_pass(w_caps, s_down, n, take("backward")), forward, out=w[:, 1:])
    limited = np.less(w_caps, top, out=take("limited", dtype=bool))
    limited &= w[:, 1:] >= w_caps * AT_CAP
    at_ends(limited, False)  # at rest because the move ends there
    v = np.sqrt(w, out=take("v", (m, n + 1)))
    dt = interval_times(w, v, trapezoid_caps, d, r, up, down, forward, take("timing work", (3, m, n)))
    return dt, limited, v[:, 1:][limited], curved[limited]


__all__ = ["AT_CAP", "start_bound", "time_path_moves"]

"""The time law's array kernels (SPEC §7, see ``timing``): elementwise steps and exact scans over the samples
of moves, on arrays of any leading shape ``(..., n)``: one move's samples ``(n,)`` as the clock streams them,
or ``(M, n)`` for M moves of n samples each, timed at once. A kernel does the same operations in the same
order on every row, so a move has the same bits whichever way it is timed.

Units: mm, seconds, degrees; every function writes into the arrays it is given (temporaries of a block's
size would cost page faults).
"""

from __future__ import annotations

import numpy as np

# Below any speed the arm can reach (mm/s): an interval of no length at rest takes no time.
_SLOWEST = 1e-300
_TINY = np.finfo(float).tiny


def interval_caps(d: np.ndarray, r: np.ndarray, speed: float | np.ndarray, out: np.ndarray) -> np.ndarray:
    """``(..., n)`` the square of the highest speed along each interval of ``d`` mm whose fastest joint needs
    ``r`` s: ``min(speed, d / r)²``, ``speed²`` (``speed`` a number, or ``(..., 1)``) where no joint moves.
    Squared once here: the squares keep the caps' order, and the kernels after this one want them."""
    with np.errstate(divide="ignore", invalid="ignore"):
        np.divide(d, r, out=out)
    np.fmin(out, speed, out=out)
    return np.multiply(out, out, out=out)


def sample_caps(w_interval_caps: np.ndarray, out: np.ndarray) -> np.ndarray:
    """``(..., n)`` each sample's squared cap: the lower of the squared caps ``w_interval_caps``
    ``(..., n+1)`` of the intervals before and after it."""
    return np.minimum(w_interval_caps[..., :-1], w_interval_caps[..., 1:], out=out)


def forward_pass(
    w_caps: np.ndarray,
    twice_a_s: np.ndarray,
    offset: float | np.ndarray,
    carry: float | np.ndarray,
    out: np.ndarray,
    scratch: np.ndarray,
) -> float | np.ndarray:
    """The squared speed each sample can reach accelerating from the samples before it, into ``out``
    ``(..., n)``: ``min_{k<=i}(w_caps[k] + 2a(s[i] − s[k]))``, with ``twice_a_s`` = 2a·s ``(..., n)``.
    ``offset`` is at least every ``w_cap`` (the move's speed²) and ``carry`` the running maximum of
    ``2a·s + offset − w_cap`` before the first sample (``offset`` at the move's start, at rest); both numbers
    or ``(..., 1)``. Returns the running maximum after the last sample; ``scratch`` ``(..., ≥ n)``.

    The terms are non-negative floats, whose order is that of their integer view: its running maximum is
    several times faster than a float's, and gives the same numbers.
    """
    n = out.shape[-1]
    shifted = np.add(twice_a_s, offset, out=scratch[..., :n])
    terms = np.subtract(shifted, w_caps, out=out)
    if n:  # the carry joins the running maximum at the first term (a maximum: exact in any order)
        np.maximum(terms[..., :1], carry, out=terms[..., :1])
    running = terms.view(np.int64)
    np.maximum.accumulate(running, axis=-1, out=running)
    last = terms[..., -1].copy() if n else carry
    np.subtract(shifted, terms, out=terms)
    np.minimum(terms, w_caps, out=terms)
    return last


def backward_pass(w_caps: np.ndarray, twice_a_s: np.ndarray, count: int, out: np.ndarray) -> np.ndarray:
    """``(..., count)`` the squared speed from which samples 0 … count−1 can still brake for the samples
    after them among ``w_caps``, ``twice_a_s`` ``(..., n)``: ``min_{k>=i}(w_caps[k] + 2a(s[k] − s[i]))``, into
    ``out`` ``(..., n)`` (the running minimum of non-negative floats on their integer view, backwards)."""
    terms = np.add(w_caps, twice_a_s, out=out)
    running = terms.view(np.int64)[..., ::-1]
    np.minimum.accumulate(running, axis=-1, out=running)
    suffix = terms[..., :count]
    suffix -= twice_a_s[..., :count]
    return suffix


# The share of a sample's least acceleration bound (the TCP's, or its joints' at rest) that its speed cap keeps
# for speeding up and slowing down: a sample at its cap can still leave it (SPEC §7, docs/CHOICES.md).
ACCELERATION_KEPT = 0.3


# q″ as the law takes it, over its central difference: beside a sharp bend, where the samples' spacing and the
# TCP's speed both change fast (near a cusp of a curve), the intervals' mean speeds ask a few percent more of a
# joint than the samples' own speeds (docs/CHOICES.md).
BEND_MARGIN = 1.04


# Samples the joints' kernels take at a time: their (5, n) arrays stay in the core's cache (the work is a few
# operations an element, bound by memory on whole blocks: measured 2-3 times slower).
CHUNK = 2048


def _chunks(n: int):
    return (slice(a, min(a + CHUNK, n)) for a in range(0, n, CHUNK))


def joint_terms(
    dq_before: np.ndarray,
    dq_after: np.ndarray,
    d_before: np.ndarray,
    d_after: np.ndarray,
    max_acceleration: np.ndarray,
    acceleration: float | np.ndarray,
    bends: np.ndarray,
    over: np.ndarray,
    pull: np.ndarray,
) -> None:
    """``_joint_terms``, CHUNK samples at a time."""
    for part in _chunks(d_before.shape[-1]):
        _joint_terms(
            dq_before[..., part], dq_after[..., part], d_before[..., part], d_after[..., part], max_acceleration,
            acceleration, bends[..., part], over[..., part], pull[..., part],
        )  # fmt: skip


def sample_bounds(
    over: np.ndarray,
    pull: np.ndarray,
    w_caps: np.ndarray,
    acceleration: float | np.ndarray,
    up: np.ndarray,
    down: np.ndarray,
) -> None:
    """``_sample_bounds``, CHUNK samples at a time."""
    for part in _chunks(w_caps.shape[-1]):
        _sample_bounds(
            over[..., part], pull[..., part], w_caps[..., part], acceleration, up[..., part], down[..., part]
        )


def reversal_caps(
    dq_before: np.ndarray,
    dq_after: np.ndarray,
    d_before: np.ndarray,
    d_after: np.ndarray,
    max_acceleration: np.ndarray,
    before: np.ndarray,
    after: np.ndarray,
) -> None:
    """``_reversal_caps``, CHUNK samples at a time."""
    for part in _chunks(d_before.shape[-1]):
        _reversal_caps(
            dq_before[..., part], dq_after[..., part], d_before[..., part], d_after[..., part], max_acceleration,
            before[..., part], after[..., part],
        )  # fmt: skip


def _joint_terms(
    dq_before: np.ndarray,
    dq_after: np.ndarray,
    d_before: np.ndarray,
    d_after: np.ndarray,
    max_acceleration: np.ndarray,
    acceleration: float | np.ndarray,
    bends: np.ndarray,
    over: np.ndarray,
    pull: np.ndarray,
) -> None:
    """Each sample's joint terms of q̈ = q′·s̈ + q″·ṡ² (SPEC §7, along the arc length s), from the turns
    ``dq_before``, ``dq_after`` ``(5, ..., n)`` degrees over the intervals beside it, ``d_before``, ``d_after``
    ``(..., n)`` mm long: q′ and q″ are their central differences (0 where the TCP does not move), q″ taken
    BEND_MARGIN above it. Into ``over`` ``(5, ..., n)`` α / |q′| (mm/s², the TCP's acceleration at which the
    joint alone reaches its α ``max_acceleration`` ``(5,)`` deg/s²), ``pull`` ``(5, ..., n)`` q″ / q′ (1/mm: the
    joint's q′·q″·ṡ² over q′², > 0 where it speeds up along the path by itself), and ``bends`` ``(..., n)`` the
    squared TCP speed cap (mm²/s², inf where nothing bends) at which no joint's q″·ṡ² leaves less than
    ACCELERATION_KEPT of the least acceleration bound there (the TCP's ``acceleration``, a number or
    ``(..., 1)``, or a joint's α / |q′|)."""
    alpha = np.reshape(max_acceleration, (5,) + (1,) * (dq_before.ndim - 1))
    span = d_before + d_after
    inverse_span, inverse_before, inverse_after = (_inverse(x) for x in (span, d_before, d_after))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # 0 and denormal slopes: inf, nan
        slope = np.add(dq_before, dq_after, out=over)
        slope *= inverse_span  # q′
        bend = np.multiply(dq_after, inverse_after)
        bend -= np.multiply(dq_before, inverse_before)
        bend *= (2.0 * BEND_MARGIN) * inverse_span  # q″
        turn = np.abs(slope)
        np.divide(bend, slope, out=pull)
        np.abs(bend, out=bend)
        np.divide(alpha, turn, out=over)
        at_rest = np.fmin(np.fmin.reduce(over, axis=0), acceleration)  # the least bound: ṡ = 0
        limit = np.multiply(turn, ACCELERATION_KEPT * at_rest, out=turn)
        np.subtract(alpha, limit, out=limit)
        limit /= bend
        np.fmin.reduce(limit, axis=0, out=bends)


def _sample_bounds(
    over: np.ndarray,
    pull: np.ndarray,
    w_caps: np.ndarray,
    acceleration: float | np.ndarray,
    up: np.ndarray,
    down: np.ndarray,
) -> None:
    """The most the TCP may speed up and slow down at each sample (mm/s², at most ``acceleration``, a number or
    ``(..., 1)``), into ``up`` and ``down`` ``(..., n)``, for every speed up to its squared cap ``w_caps``
    ``(..., n)`` (held to the bends), from its joint terms ``over``, ``pull`` ``(5, ..., n)`` (``joint_terms``):
    the joint whose q′ grows along the path limits speeding up to ``α / |q′| − (q″ / q′)·cap²`` and lets it slow
    down by at least ``α / |q′|``, and the other way round. A sample at rest (cap 0) has no q″ term."""
    with np.errstate(invalid="ignore"):  # a joint that does not move: no bound (nan, skipped)
        pulled = np.multiply(pull, w_caps)
        limit = np.maximum(pulled, 0.0)
        np.subtract(over, limit, out=limit)
        np.fmin(np.fmin.reduce(limit, axis=0), acceleration, out=up)
        np.minimum(pulled, 0.0, out=limit)
        limit += over
        np.fmin(np.fmin.reduce(limit, axis=0), acceleration, out=down)
    np.maximum(up, 0.0, out=up)
    np.maximum(down, 0.0, out=down)


def hold_to_bends(w_caps: np.ndarray, bends: np.ndarray, before: float | np.ndarray, after: float | np.ndarray) -> None:
    """Lower the samples' squared caps ``w_caps`` ``(..., n)`` in place to their own bend caps ``bends``
    ``(..., n)`` and their neighbours' (``before`` and ``after`` those of the samples beside the first and the
    last, numbers or ``(..., 1)``; inf: none): an interval's mean speed, which the joints' finite differences
    see, then keeps both its samples' bends."""
    np.minimum(w_caps, bends, out=w_caps)
    np.minimum(w_caps[..., 1:], bends[..., :-1], out=w_caps[..., 1:])
    np.minimum(w_caps[..., :-1], bends[..., 1:], out=w_caps[..., :-1])
    np.minimum(w_caps[..., :1], before, out=w_caps[..., :1])
    np.minimum(w_caps[..., -1:], after, out=w_caps[..., -1:])


def _reversal_caps(
    dq_before: np.ndarray,
    dq_after: np.ndarray,
    d_before: np.ndarray,
    d_after: np.ndarray,
    max_acceleration: np.ndarray,
    before: np.ndarray,
    after: np.ndarray,
) -> None:
    """Where a joint turns back at a sample (its turns ``dq_before``, ``dq_after`` ``(5, ..., n)`` degrees of
    opposite signs, over ``d_before``, ``d_after`` ``(..., n)`` mm), the TCP's mean speed on each side is at most
    the one from which the joint stops at its maximum acceleration α within half the interval,
    ``ω² ≤ α·|dq| / 2`` (its speed then changes by ``|ω_before| + |ω_after|`` ≤ α times half the two intervals'
    times). Where the path turns back on itself (a cusp), q″ is unbounded and its central difference alone does
    not hold the intervals beside it. The squared TCP speed caps of the intervals before and after each sample,
    ``(..., n)`` mm²/s² (inf where no joint turns back), into ``before`` and ``after``; worked out only at the
    samples where a joint turns back (few)."""
    alpha = np.reshape(max_acceleration, (5,) + (1,) * (dq_before.ndim - 1))
    back = np.multiply(dq_before, dq_after) < 0
    before.fill(np.inf)
    after.fill(np.inf)
    at = np.nonzero(np.logical_or.reduce(back, axis=0))
    if not len(at[0]):
        return
    joints = (slice(None), *at)
    with np.errstate(over="ignore", divide="ignore"):  # a denormal turn: no cap (inf)
        for out, dq, d in ((before, dq_before, d_before), (after, dq_after, d_after)):
            cap = alpha.reshape(5, 1) * 0.5 * (d[at] * d[at]) / np.abs(dq[joints])
            cap[~back[joints]] = np.inf
            out[at] = np.min(cap, axis=0)


def _inverse(lengths: np.ndarray) -> np.ndarray:
    """``1 / lengths``, 0 where a length is 0 or below the least normal float, whose inverse overflows (no
    length: no slope)."""
    inverse = np.zeros_like(lengths)
    np.divide(1.0, lengths, out=inverse, where=lengths >= _TINY)
    return inverse


def interval_times(
    w: np.ndarray,
    v: np.ndarray,
    w_interval_caps: np.ndarray,
    d: np.ndarray,
    r: np.ndarray,
    up: np.ndarray,
    down: np.ndarray,
    out: np.ndarray,
    scratch: np.ndarray,
) -> np.ndarray:
    """``(..., n)`` seconds of each interval, from speed ``v[k]`` to ``v[k+1]`` ``(..., n+1)`` mm/s (``w =
    v²``) over ``d`` ``(..., n)`` mm: up at ``up`` (mm/s²) to the peak ``sqrt(min(cap², reach²))``, ``reach² =
    (b·w0 + a·w1 + 2ab·d) / (a + b)`` (a = up, b = down, ``(..., n)`` or numbers; ``w_interval_caps`` the
    intervals' cap²), cruise, down at ``down`` (the fastest motion within the interval), and never shorter than
    ``r`` s, the time its fastest joint needs: ``(p − v0)/a + (p − v1)/b + (reach² − p²)(a + b)/(2ab·p)`` (the
    cruise, never negative: the peak p is the lower of the two). Into ``out`` (written once, at the end: it
    may be a strided view), with ``scratch`` ``(3, ..., ≥ n)`` for the work."""
    n = d.shape[-1]
    reach2, peak2, cruise = scratch[0][..., :n], scratch[1][..., :n], scratch[2][..., :n]
    both = np.add(up, down)
    product = np.multiply(up, down)
    np.multiply(w[..., :-1], down, out=reach2)
    reach2 += np.multiply(w[..., 1:], up, out=cruise)
    reach2 += np.multiply(d, 2.0 * product, out=cruise)
    reach2 /= both
    np.minimum(reach2, w_interval_caps, out=peak2)
    np.subtract(reach2, peak2, out=cruise)
    peak = np.sqrt(peak2, out=peak2)
    cruise *= both
    cruise /= np.maximum(peak, _SLOWEST, out=reach2)  # no length and no speed: no time, not 0/0
    cruise /= 2.0 * product
    rising = np.subtract(peak, v[..., :-1], out=reach2)
    cruise += np.divide(rising, up, out=rising)
    falling = np.subtract(peak, v[..., 1:], out=reach2)
    cruise += np.divide(falling, down, out=falling)
    return np.maximum(cruise, r, out=out)


def trapezoid_times(
    s: np.ndarray,
    length: float | np.ndarray,
    peak: float | np.ndarray,
    ramp: float | np.ndarray,
    duration: float | np.ndarray,
    acceleration: float | np.ndarray,
) -> np.ndarray:
    """Seconds at which rest-to-rest trapezoids (``laws.Trapezoid``: numbers, or arrays that broadcast with
    ``s``) reach ``s`` (0 … length): the ramp up, the cruise, the ramp down, each inverted in closed form.
    A trapezoid of no peak (no length) takes no time."""
    a = acceleration
    ahead = np.maximum(length - s, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):  # the branches not taken, and peak 0
        t = np.where(
            s <= ramp,
            np.sqrt(2 * np.maximum(s, 0.0) / a),
            np.where(ahead <= ramp, duration - np.sqrt(2 * ahead / a), peak / a + (s - ramp) / peak),
        )
    return np.where(np.greater(peak, 0), t, 0.0)

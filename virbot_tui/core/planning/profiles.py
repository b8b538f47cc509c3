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


def sample_bounds(
    dq_before: np.ndarray,
    dq_after: np.ndarray,
    d_before: np.ndarray,
    d_after: np.ndarray,
    w_caps: np.ndarray,
    max_acceleration: np.ndarray,
    acceleration: float | np.ndarray,
    up: np.ndarray,
    down: np.ndarray,
) -> None:
    """Each sample's joint acceleration bounds on the TCP (SPEC §7: q̈ = q′·s̈ + q″·ṡ² along the arc length s).

    ``dq_before``, ``dq_after`` ``(5, ..., n)`` degrees each joint turns over the intervals before and after the
    sample, ``d_before``, ``d_after`` ``(..., n)`` their lengths (mm): q′ and q″ are their central differences.
    ``w_caps`` ``(..., n)`` the samples' squared speed caps (mm²/s²) is lowered, in place, to where no joint's
    q″·ṡ² leaves less than ACCELERATION_KEPT of the least acceleration bound; ``up`` and ``down`` ``(..., n)``
    receive the most the TCP may speed up and slow down there (mm/s², at most ``acceleration``, a number or
    ``(..., 1)``), for every speed up to that cap: the joint whose q′ grows (q″ along q′) limits speeding up
    by ``(α − |q″|·cap²) / |q′|`` and lets it slow down by at least ``α / |q′|``, and the other way round.
    ``max_acceleration`` ``(5,)`` deg/s². A sample at rest (cap 0) has no q″ term.
    """
    alpha = np.reshape(max_acceleration, (5,) + (1,) * (dq_before.ndim - 1))
    span = d_before + d_after
    with np.errstate(divide="ignore", invalid="ignore"):
        slope = np.add(dq_before, dq_after) / span  # q′, deg/mm
        bend = np.where(d_after > 0, dq_after / d_after, 0.0)
        bend -= np.where(d_before > 0, dq_before / d_before, 0.0)
        bend *= 2.0 / span  # q″, deg/mm²
        np.nan_to_num(slope, copy=False, nan=0.0, posinf=0.0, neginf=0.0)
        np.nan_to_num(bend, copy=False, nan=0.0, posinf=0.0, neginf=0.0)
        turn = np.abs(slope)
        at_rest = np.minimum(np.min(alpha / turn, axis=0), acceleration)  # the least bound: ṡ = 0
        kept = ACCELERATION_KEPT * at_rest
        cap = np.min((alpha - kept * turn) / np.abs(bend), axis=0)
        np.minimum(w_caps, cap, out=w_caps)
        along = np.sign(slope) * bend  # > 0: the joint speeds up along the path by itself
        growing = np.maximum(along, 0.0) * w_caps
        np.subtract(alpha, growing, out=growing)
        growing /= turn
        np.minimum(np.min(growing, axis=0), acceleration, out=up)
        shrinking = np.maximum(-along, 0.0) * w_caps
        np.subtract(alpha, shrinking, out=shrinking)
        shrinking /= turn
        np.minimum(np.min(shrinking, axis=0), acceleration, out=down)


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

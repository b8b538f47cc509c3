"""The time law's array kernels (REFERENCE §7, see ``timing``): elementwise steps and exact scans over the samples
of moves, on arrays of any leading shape ``(..., n)``: one move's samples ``(n,)`` as the clock streams them,
or ``(M, n)`` for M moves of n samples each, timed at once. A kernel does the same operations in the same
order on every row, so a move has the same bits whichever way it is timed.

Units: mm, seconds, degrees; every function writes into the arrays it is given (temporaries of a block's
size would cost page faults).
"""

from __future__ import annotations

import math
import threading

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
# for speeding up and slowing down: a sample at its cap can still leave it (REFERENCE §7, docs/CHOICES.md).
ACCELERATION_KEPT = 0.3


# q″ as the law takes it, over its central difference: beside a sharp bend, where the samples' spacing and the
# TCP's speed both change fast (near a cusp of a curve), the intervals' mean speeds ask a few percent more of a
# joint than the samples' own speeds (docs/CHOICES.md).
BEND_MARGIN = 1.04


# The joints' bounds' precision: single, whose arrays take half the memory and twice the numbers an instruction
# (the work is bound by memory); a bound's rounding (6e-8 of it) is far within the law's margins. What cancels
# (the change of the turns a mm, Γ) and what the TCP's limits are checked on (its own acceleration) stay doubles.
BOUNDS = np.float32


# The bend caps a little lower than single precision gives them: at its own bend cap a joint whose q′ is small
# leaves the TCP a bound that is a small difference of two large numbers (α/|q′| and its q″·ṡ² over q′), which
# rounding could take below 0 (the TCP could then never leave the sample); 2^-19 below the cap, it keeps more
# than its rounding error. The joint's own acceleration feels that rounding as 1e-7 of its α.
_BEND_ROUNDED = 1.0 - 2.0**-19


# Samples the joints' kernels take at a time: their (5, n) arrays stay near the core (the work is a few
# operations an element, bound by memory on whole blocks), and a chunk's numbers outweigh its forty-odd numpy
# calls. Measured on 200,000 samples, the whole timing pass, sizes alternating (medians of 15): in doubles 2048
# 48.5 ms, 4096 50.6, 8192 31.5, 16384 33.9 (CPU time); in single precision (BOUNDS) 4096 27-28 ms, 8192 24,
# 16384 43 (wall time: at 16384 a chunk's work arrays no longer fit a core's 512 KiB cache).
CHUNK = 8192


def _chunks(n: int):
    return (slice(a, min(a + CHUNK, n)) for a in range(0, n, CHUNK))


class Scratch:
    """Work arrays of the joints' kernels, made once and reused (fresh pages for each block's temporaries cost
    more than the work): :meth:`take` a C-contiguous array of a shape under a name, a view of the name's buffer,
    grown when a larger one is asked for. A view is good until the name is taken again."""

    def __init__(self) -> None:
        self._buffers: dict[object, np.ndarray] = {}
        # each name's last view, by its shape and dtype: timed again with the same sizes (an edit that keeps the
        # samples, the bench's loops), a plan of short moves takes its forty-odd views as they were
        self._views: dict[object, tuple[tuple[int, ...], type, np.ndarray]] = {}

    def take(self, name: object, shape: tuple[int, ...], dtype: type = float) -> np.ndarray:
        last = self._views.get(name)
        if last is not None and last[0] == shape and last[1] is dtype:
            return last[2]
        size = math.prod(shape)
        buffer = self._buffers.get(name)
        if buffer is None or buffer.size < size or buffer.dtype != dtype:
            buffer = self._buffers[name] = np.empty(max(size, 1), dtype=dtype)
        view = buffer[:size].reshape(shape)
        self._views[name] = (shape, dtype, view)
        return view


_THREADS = threading.local()


def thread_scratch() -> Scratch:
    """This thread's :class:`Scratch`, kept from one clock to the next: planned again and again in one thread (a
    script's loop, the bench), a move of 20,000 samples spent as long in the page faults of fresh work arrays as
    in its timing. The kernels' work arrays hold nothing from one call to the next, so the clocks of one thread
    share them; each thread has its own, freed with it."""
    scratch = getattr(_THREADS, "scratch", None)
    if scratch is None:
        scratch = _THREADS.scratch = Scratch()
    return scratch


def joint_terms(
    dq_before: np.ndarray,
    dq_after: np.ndarray,
    d_before: np.ndarray,
    d_after: np.ndarray,
    max_acceleration: np.ndarray,
    acceleration: float | np.ndarray,
    bends: np.ndarray,
    span: np.ndarray,
    at_rest: np.ndarray,
    back_before: np.ndarray,
    back_after: np.ndarray,
    scratch: Scratch,
) -> list[tuple[np.ndarray, np.ndarray]]:
    """``_joint_terms`` CHUNK samples at a time, then ``_reversal_caps`` once for all (its few samples' work
    costs as much as the numbers of a chunk); ``dq_after`` and ``d_after`` are ``dq_before`` and
    ``d_before`` a sample on (the intervals in order: each sample's after is the next one's before). Returns
    each chunk's joint terms (over, pull), for ``sample_bounds``: arrays of ``scratch``, good until the next
    call with it."""
    n = d_before.shape[-1]
    lead = d_before.shape[:-1]
    lengths = scratch.take("lengths", (*lead, n + 1))
    lengths[..., :n] = d_before
    lengths[..., n:] = d_after[..., -1:]
    inverse, standing = _inverse(lengths, scratch.take("inverse", lengths.shape))
    back = scratch.take("back", dq_before.shape, bool)
    terms = []
    for index, part in enumerate(_chunks(n)):
        ends = slice(part.start, part.stop + 1)
        terms.append(
            _joint_terms(
                dq_before[..., part],
                dq_after[..., part],
                lengths[..., ends],
                inverse[..., ends],
                max_acceleration,
                acceleration,
                bends[..., part],
                span[..., part],
                at_rest[..., part],
                back[..., part],
                standing,
                scratch,
                index,
            )  # fmt: skip
        )
    _reversal_caps(back, dq_before, dq_after, d_before, d_after, max_acceleration, back_before, back_after)
    return terms


def sample_bounds(
    terms: list[tuple[np.ndarray, np.ndarray]],
    span: np.ndarray,
    at_rest: np.ndarray,
    w_caps: np.ndarray,
    up: np.ndarray,
    down: np.ndarray,
    scratch: Scratch,
) -> None:
    """``_sample_bounds``, CHUNK samples at a time, from ``terms`` (``joint_terms``'s: of as many samples, or
    one more)."""
    for part, (over, pull) in zip(_chunks(w_caps.shape[-1]), terms, strict=False):
        _sample_bounds(
            over, pull, span[..., part], at_rest[..., part], w_caps[..., part], up[..., part], down[..., part],
            scratch,
        )  # fmt: skip


def _joint_terms(
    dq_before: np.ndarray,
    dq_after: np.ndarray,
    lengths: np.ndarray,
    inverse: np.ndarray,
    max_acceleration: np.ndarray,
    acceleration: float | np.ndarray,
    bends: np.ndarray,
    span: np.ndarray,
    at_rest: np.ndarray,
    back: np.ndarray,
    standing: bool,
    scratch: Scratch,
    chunk: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Each sample's joint terms of q̈ = q′·s̈ + q″·ṡ² (REFERENCE §7, along the arc length s), from the turns
    ``dq_before``, ``dq_after`` ``(5, ..., n)`` degrees over the intervals beside it, ``lengths``
    ``(..., n+1)`` mm long (``inverse`` their inverses, 0 for no length): q′ = Σ / L and
    q″ = 2·BEND_MARGIN·Γ / L are the central differences, with Σ the two turns' sum, Γ the change of the
    turns a mm (0 over an interval of no length) and L = ``span`` ``(..., n)`` the two intervals' length
    (no slope where L is 0). Written in the terms that save the most array operations a joint (L, a
    sample's, factors out of every joint's bound): returns (over, pull) ``(5, ..., n+1)`` (the last column
    no sample's), over α / |Σ| (α:
    ``max_acceleration`` ``(5,)`` deg/s²; L·α/|Σ| = α / |q′| is the TCP's acceleration at which the joint
    alone reaches its α) and pull Γ / Σ (2·BEND_MARGIN·Γ / Σ = q″ / q′: the joint's q′·q″·ṡ² over q′²,
    > 0 where it speeds up along the path by itself), into ``at_rest`` ``(..., n)`` the least bound at ṡ = 0
    (the TCP's ``acceleration``, a number or ``(..., 1)``, or a joint's α / |q′|), into ``bends``
    ``(..., n)`` the squared TCP speed cap (mm²/s², inf where nothing bends) at which no joint's q″·ṡ²
    leaves less than ACCELERATION_KEPT of ``at_rest``: the least over the joints of
    L·(α − KEPT·at_rest/L·|Σ|) / (2·MARGIN·|Γ|), and into ``back`` ``(5, ..., n)`` whether the joint turns
    back there (its two turns of opposite signs). Samples where the TCP does not move are looked for only where
    ``standing`` says an interval has no length.

    The bounds are worked out in BOUNDS' single precision (``over`` and ``pull`` too) but for Γ, the difference of
    two near slopes, which is in doubles; where Σ cancels (a joint that nearly stands still) its bound is far
    above any other's. ``at_rest`` and ``bends`` are doubles, ``at_rest`` never above the TCP's ``acceleration``.

    The work is on the intervals laid out contiguously, a joint's n+1 turns after another's: flat, an
    interval's successor is the next element, so every operation is one pass over contiguous memory (numpy's
    loops over strided 2-D views cost 2.5 times as much); the column where a joint's last interval meets the
    next joint's first is dropped."""
    k = dq_before.shape[-1]
    lead = dq_before.shape[1:-1]
    padded, row = (5, *lead, k + 1), (*lead, k + 1)
    alpha = np.reshape(max_acceleration, (5,) + (1,) * len(lead) + (1,)).astype(BOUNDS)
    turns = scratch.take("turns", padded, BOUNDS)
    turns[..., :k] = dq_before
    turns[..., k] = dq_after[..., -1]
    flat, flat_lengths = turns.reshape(-1), lengths.reshape(-1)
    spans = scratch.take("spans", row)
    flat_spans = spans.reshape(-1)
    np.add(flat_lengths[:-1], flat_lengths[1:], out=flat_spans[:-1])
    flat_spans[-1] = 1.0
    total = scratch.take(("over", chunk), padded, BOUNDS)
    change = scratch.take(("pull", chunk), padded, BOUNDS)
    slopes = scratch.take("slopes", padded)
    size, turn = scratch.take("size", padded, BOUNDS), scratch.take("turn", padded, BOUNDS)
    least, kept, bend = (scratch.take(name, row, BOUNDS) for name in ("least", "kept", "bend"))
    rest = scratch.take("rest", row)
    flat_total, flat_change, flat_slopes = total.reshape(-1), change.reshape(-1), slopes.reshape(-1)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # 0 and denormal slopes: inf, nan
        np.add(flat[:-1], flat[1:], out=flat_total[:-1])  # Σ
        flat_total[-1] = 0.0
        np.multiply(dq_before, inverse[..., :k], out=slopes[..., :k])  # each interval's turns a mm
        np.multiply(dq_after[..., -1], inverse[..., k], out=slopes[..., k])
        np.subtract(flat_slopes[1:], flat_slopes[:-1], out=flat_change[:-1])  # Γ, a difference: in doubles
        flat_change[-1] = 0.0
        np.abs(change, out=size)  # |Γ|
        change /= total  # Γ / Σ
        np.abs(total, out=turn)
        np.divide(alpha, turn, out=total)  # α / |Σ|
        np.fmin.reduce(total, axis=0, out=least)
        np.multiply(least, spans, out=rest)
        np.fmin(rest, acceleration, out=rest)  # in doubles: the TCP's own bound, exactly
        np.divide(rest, spans, out=kept)
        kept *= ACCELERATION_KEPT
        turn *= kept
        np.subtract(alpha, turn, out=turn)
        turn /= size
        np.fmin.reduce(turn, axis=0, out=bend)
        bends[...] = bend[..., :k]
        bends *= spans[..., :k]
        bends *= _BEND_ROUNDED / (2.0 * BEND_MARGIN)
    span[...] = spans[..., :k]
    at_rest[...] = rest[..., :k]
    if standing:  # where the TCP does not move: no slope, no bound but the TCP's (masks: cheaper than indices)
        still = np.less(span, _TINY, out=scratch.take("still", span.shape, bool))
        np.copyto(total[..., :k], np.inf, where=still)
        np.copyto(change[..., :k], np.nan, where=still)
        np.copyto(bends, np.inf, where=still)
        np.copyto(at_rest, acceleration, where=still)
    products = scratch.take("products", padded, BOUNDS)  # where a joint turns back
    flat_products = products.reshape(-1)
    np.multiply(flat[:-1], flat[1:], out=flat_products[:-1])
    flat_products[-1] = 0.0
    np.less(products[..., :k], 0.0, out=back)
    return total, change


def _sample_bounds(
    over: np.ndarray,
    pull: np.ndarray,
    span: np.ndarray,
    at_rest: np.ndarray,
    w_caps: np.ndarray,
    up: np.ndarray,
    down: np.ndarray,
    scratch: Scratch,
) -> None:
    """The most the TCP may speed up and slow down at each sample (mm/s², at most its ``at_rest``), into ``up``
    and ``down`` ``(..., n)``, for every speed up to its squared cap ``w_caps`` ``(..., n)`` (held to the
    bends), from its joint terms ``over``, ``pull`` ``(5, ..., ≥ n)`` (``_joint_terms``'s, contiguous), ``span``
    and ``at_rest`` ``(..., n)``: the joint whose q′ grows along the path limits speeding up to
    ``α / |q′| − (q″ / q′)·cap²`` and lets it slow down by at least ``α / |q′|`` (``at_rest`` holds that), and
    the other way round; L factors out: ``L·min(α/|Σ| ∓ (Γ/Σ)·2·MARGIN·cap²/L)``. A sample at rest (cap 0) has
    no q″ term."""
    n = w_caps.shape[-1]
    scale = scratch.take("scale", over.shape[1:], BOUNDS)
    scale[..., n:] = 0.0
    pulled, limit = scratch.take("pulled", over.shape, BOUNDS), scratch.take("limit", over.shape, BOUNDS)
    least = scratch.take("least", over.shape[1:], BOUNDS)
    with np.errstate(invalid="ignore", divide="ignore"):  # a joint that does not move: no bound (nan, skipped)
        np.divide(w_caps, span, out=scale[..., :n])
        scale *= 2.0 * BEND_MARGIN
        np.multiply(pull, scale, out=pulled)
        for bound, pulled_by in ((up, np.subtract), (down, np.add)):
            pulled_by(over, pulled, out=limit)
            np.fmin.reduce(limit, axis=0, out=least)
            np.multiply(least[..., :n], span, out=bound)
            np.fmin(bound, at_rest, out=bound)
            np.maximum(bound, 0.0, out=bound)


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
    back: np.ndarray,
    dq_before: np.ndarray,
    dq_after: np.ndarray,
    d_before: np.ndarray,
    d_after: np.ndarray,
    max_acceleration: np.ndarray,
    before: np.ndarray,
    after: np.ndarray,
) -> None:
    """Where a joint turns back at a sample (``back`` ``(5, ..., n)``: its turns ``dq_before``, ``dq_after``
    ``(5, ..., n)`` degrees of opposite signs, over ``d_before``, ``d_after`` ``(..., n)`` mm), the TCP's mean
    speed on each side is at most the one from which the joint stops at its maximum acceleration α within half
    the interval, ``ω² ≤ α·|dq| / 2`` (its speed then changes by ``|ω_before| + |ω_after|`` ≤ α times half the
    two intervals' times). Where the path turns back on itself (a cusp), q″ is unbounded and its central
    difference alone does not hold the intervals beside it. The squared TCP speed caps of the intervals before
    and after each sample, ``(..., n)`` mm²/s² (inf where no joint turns back), into ``before`` and ``after``;
    worked out only at the samples where a joint turns back (few)."""
    half = np.reshape(max_acceleration, (5, 1)) * 0.5
    before.fill(np.inf)
    after.fill(np.inf)
    at = np.nonzero(np.logical_or.reduce(back, axis=0))
    if not len(at[0]):
        return
    joints = (slice(None), *at)
    passing = ~back[joints]
    with np.errstate(over="ignore", divide="ignore"):  # a denormal turn: no cap (inf)
        for out, dq, d in ((before, dq_before, d_before), (after, dq_after, d_after)):
            cap = np.abs(dq[joints])
            np.divide(half, cap, out=cap)
            cap[passing] = np.inf
            length = d[at]
            length *= length
            out[at] = np.min(cap, axis=0) * length


def _inverse(lengths: np.ndarray, out: np.ndarray) -> tuple[np.ndarray, bool]:
    """``1 / lengths`` into ``out``, 0 where a length is 0 or below the least normal float, whose inverse
    overflows (no length: no slope); and whether there is such a length (where there is none, no sample's
    span is below it either)."""
    with np.errstate(divide="ignore", over="ignore"):
        np.divide(1.0, lengths, out=out)
    short = lengths < _TINY
    out[short] = 0.0
    return out, bool(short.any())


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

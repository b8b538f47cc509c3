"""The batched search finds, for many stretches at once, what the one-stretch search finds for each, and the
spline's peaks that it checks, for many segments at once, are those of each segment."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROBOT

from virbot_tui.core.exports.batch_fit import furthest_fits, group_max, ragged
from virbot_tui.core.exports.decimation import SplineStretch, hermite, spline_peaks, within_limits


def furthest_fit(first: int, last: int, fits) -> int:
    """The search for one stretch, a probe at a time, as its docstring says: double the reach while it fits,
    then bisect between the last fit and the first misfit."""
    good, step = first + 1, 2
    if good >= last:
        return last
    while True:
        probe = min(first + step, last)
        if not fits(probe):
            bad = probe
            break
        good = probe
        if probe == last:
            return last
        step *= 2
    while bad - good > 1:
        middle = (good + bad) // 2
        good, bad = (middle, bad) if fits(middle) else (good, middle)
    return good


@pytest.mark.parametrize("seed", range(20))
def test_every_stretch_searched_together_gets_the_reach_it_gets_alone(seed):
    rng = np.random.default_rng(seed)
    stretches = 30
    first = np.arange(stretches) * 3  # distinct: a probe's first names its stretch
    last = first + rng.integers(0, 70, size=stretches)
    # fits up to a threshold, then holes below it and islands beyond it: not monotone, as a path's fit is not
    threshold = rng.integers(0, 40, size=stretches)
    flipped = rng.random((stretches, 200)) < 0.2

    def fits_one(k: int, b: int) -> bool:
        return bool((b - first[k] <= threshold[k]) != flipped[k, b])

    def fits(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.array([fits_one(x // 3, y) for x, y in zip(a.tolist(), b.tolist(), strict=True)], dtype=bool)

    found = furthest_fits(first, last, fits)
    alone = [furthest_fit(int(first[k]), int(last[k]), lambda b, k=k: fits_one(k, b)) for k in range(stretches)]
    assert found.tolist() == alone


@pytest.mark.parametrize("seed", range(20))
def test_a_search_that_starts_from_a_guess_ends_at_a_fit_whose_next_sample_misfits(seed):
    rng = np.random.default_rng(seed)
    first = np.arange(40) * 3
    last = first + rng.integers(0, 70, size=40)
    fitting = rng.random((40, 200)) < np.linspace(1.2, -0.2, 200)  # fits near, misfits far, holes in between
    guess = rng.integers(0, 80, size=40)

    def fits(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return fitting[a // 3, b - a]

    found = furthest_fits(first, last, fits, guess)
    reach = found - first
    k = np.arange(40)
    short = last <= first + 1  # nothing to search: the last is the next sample, or the first itself
    assert (found[short] == last[short]).all()
    assert ((found[~short] > first[~short]) & (found[~short] <= last[~short])).all()
    assert (fitting[k, reach] | (reach == 1) | short).all()
    assert ((found >= last) | ~fitting[k, np.minimum(reach + 1, 199)]).all()


def test_ragged_groups_list_each_range_in_turn_and_an_empty_one_has_no_maximum():
    flat, group, offsets = ragged(np.array([3, 7, 0]), np.array([6, 7, 2]))
    assert flat.tolist() == [3, 4, 5, 0, 1]
    assert group.tolist() == [0, 0, 0, 2, 2]
    assert offsets.tolist() == [0, 3, 3]
    assert group_max(np.array([1.0, 5.0, 2.0, -1.0, -3.0]), offsets, np.array([3, 0, 2])).tolist() == [5, -np.inf, -1]


def test_the_spline_s_peaks_of_many_segments_at_once_are_the_largest_a_dense_sampling_finds():
    rng = np.random.default_rng(3)
    times = np.cumsum(rng.uniform(0.05, 0.5, size=30))
    joints = np.cumsum(rng.normal(0, 2, size=(30, 5)), axis=0)
    velocities = rng.normal(0, 10, size=(30, 5))
    stretch = SplineStretch.of(ROBOT, times, joints, velocities, np.full(5, 20.0), np.full(5, 200.0))
    a = rng.integers(0, 29, size=40)
    b = np.minimum(a + rng.integers(1, 5, size=40), 29)
    speed, acceleration = spline_peaks(stretch, a, b)
    s = np.linspace(0, 1, 2001)
    for k in range(len(a)):
        at = times[a[k]] + s * (times[b[k]] - times[a[k]])
        _, rate = hermite(times, joints, velocities, int(a[k]), int(b[k]), at)
        slope = np.diff(rate, axis=0) / np.diff(at)[:, None]
        np.testing.assert_allclose(speed[k], np.abs(rate).max(axis=0), rtol=1e-5, atol=1e-9)
        np.testing.assert_allclose(acceleration[k], np.abs(slope).max(axis=0), rtol=2e-3, atol=1e-6)
    fits = within_limits(stretch, a, b)
    assert (fits == ((speed <= 20.0) & (acceleration <= 200.0)).all(axis=1)).all()
    assert fits.any() and not fits.all()

"""Catmull-Rom with tension as the paper writes it, straight lines, unwrapping (REFERENCE §2)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from virbot_tui.core import catmull_rom, line, unwrap_degrees
from virbot_tui.core.curves import CurveSampler, catmull_rom_coefficients

finite = st.floats(-1000, 1000, allow_nan=False, allow_infinity=False)
point_sets = st.integers(2, 12).flatmap(lambda n: arrays(np.float64, (n, 3), elements=finite))


@settings(max_examples=100, deadline=None)
@given(point_sets, st.integers(1, 40), st.floats(-2, 2))
def test_the_curve_passes_through_every_control_point(points, g, tension):
    samples = catmull_rom(points, granularity=g, tension=tension)
    assert samples.shape == ((len(points) - 1) * g + 1, 3)
    np.testing.assert_array_equal(samples[::g], points)  # exactly, u = 0 of every segment and the last sample


@settings(max_examples=100, deadline=None)
@given(point_sets, st.floats(0, 1))
def test_the_tangent_is_continuous_at_every_inner_control_point(points, tension):
    c = catmull_rom_coefficients(points, tension)  # (segments, 4, d); p'(u) = c1 + 2 c2 u + 3 c3 u²
    leaving = c[1:, 1]
    arriving = c[:-1, 1] + 2 * c[:-1, 2] + 3 * c[:-1, 3]
    np.testing.assert_allclose(leaving, arriving, atol=1e-7 * (1 + np.abs(points).max()))
    # and the tangent is T·(p(i+1) − p(i−1)), as the paper defines it
    np.testing.assert_allclose(leaving, tension * (points[2:] - points[:-2]), atol=1e-7 * (1 + np.abs(points).max()))


def test_tension_one_half_is_the_cubic_hermite_with_central_tangents():
    rng = np.random.default_rng(4)
    points = rng.uniform(-300, 300, (9, 2))
    g = 17
    samples = catmull_rom(points, granularity=g, tension=0.5)
    padded = np.concatenate([points[:1], points, points[-1:]])
    tangents = (padded[2:] - padded[:-2]) / 2
    u = np.arange(g) / g
    h00, h10, h01, h11 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u, -2 * u**3 + 3 * u**2, u**3 - u**2
    for k in range(len(points) - 1):
        expected = (
            np.outer(h00, points[k])
            + np.outer(h10, tangents[k])
            + np.outer(h01, points[k + 1])
            + np.outer(h11, tangents[k + 1])
        )
        np.testing.assert_allclose(samples[k * g : (k + 1) * g], expected, atol=1e-9)


def test_evenly_spaced_collinear_points_give_evenly_spaced_samples():
    points = np.outer(np.arange(6), [10.0, -5.0, 2.0])
    samples = catmull_rom(points, granularity=8)
    steps = np.linalg.norm(np.diff(samples, axis=0), axis=1)
    # the repeated end points slow the first and last segment; the inner ones are uniform
    inner = steps[8:-8]
    np.testing.assert_allclose(inner, inner[0], rtol=1e-12)
    np.testing.assert_allclose(inner[0], np.linalg.norm([10, -5, 2]) / 8, rtol=1e-12)


def test_tension_zero_gives_the_straight_polygon():
    points = np.array([[0.0, 0.0], [100.0, 0.0], [100.0, 50.0], [0.0, 80.0]])
    samples = catmull_rom(points, granularity=10, tension=0.0)
    for k in range(3):
        segment = samples[k * 10 : (k + 1) * 10 + 1]
        direction = points[k + 1] - points[k]
        offsets = segment - points[k]
        cross = offsets[:, 0] * direction[1] - offsets[:, 1] * direction[0]
        np.testing.assert_allclose(cross, 0.0, atol=1e-9)


def test_any_dimension_works():
    for d in (1, 2, 5, 7):
        points = np.random.default_rng(d).uniform(size=(5, d))
        assert catmull_rom(points, granularity=3).shape == (13, d)


def test_unwrapping_turns_the_short_way():
    np.testing.assert_allclose(unwrap_degrees([170.0, -170.0, 160.0]), [170.0, 190.0, 160.0])
    angles = unwrap_degrees([170.0, -170.0])
    samples = catmull_rom(np.array([[0.0], [0.0]]) + angles[:, None], granularity=4)
    assert np.abs(np.diff(samples[:, 0])).max() <= 20.0


def test_a_straight_line_has_both_ends_and_even_steps():
    samples = line(np.array([0.0, 0.0, 0.0]), np.array([30.0, 0.0, -30.0]), 3)
    np.testing.assert_allclose(samples, [[0, 0, 0], [10, 0, -10], [20, 0, -20], [30, 0, -30]])


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        (dict(points=np.zeros((1, 3))), ["points", "at least 2", "1"]),
        (dict(points=np.zeros(3)), ["points", "(3,)"]),
        (dict(points=np.array([[0, 0], [np.nan, 1]])), ["points", "nan"]),
        (dict(points=np.array([[0, 0], [np.inf, 1]])), ["points", "inf"]),
        (dict(points=np.zeros((3, 2)), granularity=0), ["granularity", "0"]),
        (dict(points=np.zeros((3, 2)), granularity=-5), ["granularity", "-5"]),
        (dict(points=np.zeros((3, 2)), granularity=2.5), ["granularity", "2.5"]),
        (dict(points=np.zeros((3, 2)), tension=float("nan")), ["tension", "nan"]),
        (dict(points=np.zeros((3, 2)), tension="tight"), ["tension", "tight"]),
    ],
)
def test_bad_input_raises_value_error_naming_argument_and_value(kwargs, words):
    with pytest.raises(ValueError) as info:
        catmull_rom(**kwargs)
    for word in words:
        assert word in str(info.value)


def reference_samples(coefficients: np.ndarray, g: int) -> np.ndarray:
    """Each sample from its own polynomial, the plain way: (s·g, d)."""
    u = np.arange(g) / g
    return np.concatenate([np.polynomial.polynomial.polyval(u, c).T for c in coefficients])


@pytest.mark.parametrize(
    ("segments", "g", "d"),
    [(40, 1, 3), (30, 7, 5), (9, 1000, 3), (3, 2500, 2), (2, 100_000, 5), (5, 33, 12)],
    ids=["g=1", "g=7", "g=1000", "g=2500", "g=100000", "12-dimensions"],
)
def test_the_sampler_gives_the_same_bits_for_any_range_and_layout(segments, g, d):
    rng = np.random.default_rng(segments * g + d)
    coefficients = catmull_rom_coefficients(rng.uniform(-500, 500, (segments + 1, d)))
    sampler = CurveSampler(coefficients, g)
    whole = np.empty((sampler.count, d))
    sampler.sample(0, sampler.count, whole)
    np.testing.assert_allclose(whole, reference_samples(coefficients, g), rtol=0, atol=1e-9)
    for first, stop in [
        (0, 1),
        (g - 1, g + 2),
        (sampler.count // 3, sampler.count // 2 + 7),
        (sampler.count - 5, sampler.count),
    ]:
        stop = min(stop, sampler.count)
        rows = np.empty((stop - first, d))
        sampler.sample(first, stop, rows)
        columns = [np.empty(stop - first) for _ in range(d)]
        sampler.sample(first, stop, columns)
        np.testing.assert_array_equal(rows, whole[first:stop])
        np.testing.assert_array_equal(np.stack(columns, axis=1), whole[first:stop])


def test_catmull_rom_is_row_major_and_the_samplers_bits_split_into_tiles_or_not():
    rng = np.random.default_rng(5)
    points = rng.uniform(-300, 300, (400, 5))
    samples = catmull_rom(points, granularity=1000)  # long enough to be split over the threads
    assert samples.flags.c_contiguous and samples.shape == (399_001, 5)
    sampler = CurveSampler(catmull_rom_coefficients(points), 1000)
    for start in range(0, sampler.count, 77_777):
        stop = min(start + 77_777, sampler.count)
        part = np.empty((stop - start, 5))
        sampler.sample(start, stop, part)
        np.testing.assert_array_equal(part, samples[start:stop])
    assert [sampler.tile_start(k) for k in (0, 1, 32_000, 32_001, sampler.count)] == [
        0,
        0,
        32_000,
        32_000,
        sampler.count,
    ]


def test_the_sampler_refuses_ranges_and_widths_it_does_not_have():
    sampler = CurveSampler(catmull_rom_coefficients(np.zeros((3, 2))), 4)
    for first, stop, out in ((0, 9, np.empty((9, 2))), (2, 1, np.empty((0, 2))), (0, 2, np.empty((2, 3)))):
        with pytest.raises(ValueError, match="the curve has 8 samples of 2 dimensions"):
            sampler.sample(first, stop, out)

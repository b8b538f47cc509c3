"""Centripetal and chordal Catmull-Rom curves (REFERENCE §2): against an independent Barry–Goldman pyramid, the
uniform curve unchanged, no cusp where the uniform curve loops, FREE's angles on the positions' knots, and
duplicate points and an ignored tension reported."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import plan_program
from hypothesis import given, settings
from hypothesis import strategies as st

from virbot_tui.core import TaughtPoint, catmull_rom
from virbot_tui.core.curves import catmull_rom_coefficients, smooth_curve, spline_coefficients
from virbot_tui.core.workspace import loads_workspace

EXPONENT = {"centripetal": 0.5, "chordal": 1.0}


def barry_goldman(points: np.ndarray, exponent: float, granularity: int) -> np.ndarray:
    """The curve the direct way, one sample at a time: knots from the distances, the ends reflected, and the
    Barry–Goldman pyramid of three linear interpolations, two, then one, at g equal steps of each segment's
    knot interval."""
    p = [2 * points[0] - points[1], *points, 2 * points[-1] - points[-2]]
    t = [0.0]
    for a, b in zip(p[:-1], p[1:], strict=True):
        t.append(t[-1] + float(np.linalg.norm(b[:3] - a[:3])) ** exponent)

    def lerp(a, b, ta, tb, x):
        return (tb - x) / (tb - ta) * a + (x - ta) / (tb - ta) * b

    samples = []
    for i in range(1, len(p) - 2):
        t0, t1, t2, t3 = t[i - 1], t[i], t[i + 1], t[i + 2]
        for k in range(granularity):
            x = t1 + k / granularity * (t2 - t1)
            a1, a2, a3 = (
                lerp(p[i - 1], p[i], t0, t1, x),
                lerp(p[i], p[i + 1], t1, t2, x),
                lerp(p[i + 1], p[i + 2], t2, t3, x),
            )
            b1, b2 = lerp(a1, a2, t0, t2, x), lerp(a2, a3, t1, t3, x)
            samples.append(lerp(b1, b2, t1, t2, x))
    samples.append(points[-1])
    return np.array(samples)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(4, 9), st.sampled_from(["centripetal", "chordal"]))
def test_centripetal_and_chordal_match_an_independent_barry_goldman_pyramid(seed, count, kind) -> None:
    rng = np.random.default_rng(seed)
    points = rng.uniform(-300, 300, (count, 3)) * rng.uniform(0.01, 1.0, (count, 1))  # unevenly spaced
    g = 13
    ours = smooth_curve(points, g, parameterization=kind)
    assert np.abs(ours - barry_goldman(points, EXPONENT[kind], g)).max() < 1e-6
    np.testing.assert_allclose(ours[::g], points, atol=1e-9)  # through every control point


def test_the_uniform_curve_is_the_papers_unchanged() -> None:
    points = np.random.default_rng(7).uniform(-300, 300, (6, 5))
    np.testing.assert_array_equal(spline_coefficients(points, 0.3, "uniform"), catmull_rom_coefficients(points, 0.3))
    np.testing.assert_array_equal(smooth_curve(points, 20, 0.3, "uniform"), catmull_rom(points, 20, 0.3))


def _crossings(curve: np.ndarray) -> int:
    """How many pairs of non-adjacent pieces of a plane polyline cross."""
    a, b = curve[:-1, None, :], curve[1:, None, :]
    c, d = curve[None, :-1, :], curve[None, 1:, :]

    def side(p, q, r):
        return np.sign(
            (q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0])
        )

    cross = (side(a, b, c) * side(a, b, d) < 0) & (side(c, d, a) * side(c, d, b) < 0)
    far = np.abs(np.arange(len(curve) - 1)[:, None] - np.arange(len(curve) - 1)[None, :]) > 1
    return int((cross & far).sum()) // 2


def test_centripetal_has_no_cusp_or_loop_where_the_uniform_curve_loops() -> None:
    # Yuksel, Schaefer and Keyser's example: a short middle segment between two long ones
    points = np.array([[0.0, 0.0, 0.0], [100.0, 100.0, 0.0], [110.0, 100.0, 0.0], [210.0, 0.0, 0.0]])
    g = 400
    uniform, centripetal = smooth_curve(points, g), smooth_curve(points, g, parameterization="centripetal")
    middle = slice(g, 2 * g + 1)
    assert _crossings(uniform[middle]) >= 1  # the uniform curve loops inside the middle segment
    assert _crossings(centripetal) == 0
    steps = np.linalg.norm(np.diff(centripetal, axis=0), axis=1)
    assert steps.min() > 0.05 * steps.mean()  # and never stops (a cusp) on the way
    # it also stays between the points' heights: no overshoot beyond y = 100 in the middle
    assert centripetal[middle, 1].max() < uniform[middle, 1].max()


POINTS = {
    "A": TaughtPoint("A", xyz=(300.0, -150.0, 250.0), pitch=-60.0, roll=0.0),
    "B": TaughtPoint("B", xyz=(330.0, -130.0, 260.0), pitch=-30.0, roll=40.0),
    "C": TaughtPoint("C", xyz=(400.0, 100.0, 300.0), pitch=-10.0, roll=-20.0),
    "D": TaughtPoint("D", xyz=(350.0, 160.0, 280.0), pitch=-45.0, roll=10.0),
}


def planned(program: str, **params):
    return plan_program(program, POINTS, granularity=10, max_joint_step=90.0, **params)


@pytest.mark.parametrize("kind", ["centripetal", "chordal"])
def test_free_pitch_and_roll_follow_the_knots_of_the_positions(kind: str) -> None:
    result = planned("GP FREE A;\nGS FREE A B C D;", parameterization=kind)
    assert result.ok, result.diagnostics
    curve = result.samples.pose[result.samples.line == 2]
    poses = np.array([[*POINTS[n].xyz, POINTS[n].pitch, POINTS[n].roll] for n in "ABCD"])
    expected = smooth_curve(poses, 10, parameterization=kind, knot_points=poses[:, :3])[1:]
    np.testing.assert_allclose(curve, expected, atol=1e-9)
    # the angles' own distances would give other knots: the positions' knots are the ones used
    own = smooth_curve(poses, 10, parameterization=kind)[1:]
    assert np.abs(curve[:, 3:] - own[:, 3:]).max() > 0.1


@pytest.mark.parametrize("kind", ["centripetal", "chordal"])
def test_two_pass_and_fused_agree_to_the_bit_on_a_non_uniform_curve(kind: str) -> None:
    two_pass = planned("GP FREE A;\nGS FREE A B C D;", parameterization=kind)
    fused = planned("GP FREE A;\nGS FREE A B C D;", parameterization=kind, strategy="fused")
    np.testing.assert_array_equal(two_pass.samples.pose, fused.samples.pose)
    np.testing.assert_array_equal(two_pass.samples.joints, fused.samples.joints)


def test_a_duplicate_point_is_a_warning_on_the_uniform_curve_and_an_error_on_the_others() -> None:
    program = "GP FREE A;\nGS FREE A B B C D;"
    (uniform,) = [d for d in planned(program).diagnostics if d.code == "duplicate-point"]
    assert (uniform.severity, uniform.line, uniform.column) == ("warning", 2, 13)
    assert uniform.message == "B is listed twice: the arm stops there, inside the smooth move"
    result = planned(program, parameterization="centripetal")
    (error,) = [d for d in result.diagnostics if d.code == "duplicate-point"]
    assert error.severity == "error" and not result.ok
    assert error.message == "B is listed twice: a centripetal curve has no knot interval between them"
    assert np.isfinite(result.samples.pose).all()  # still laid out (uniformly) to be drawn


def test_a_tension_with_a_non_uniform_curve_is_ignored_with_a_warning_at_the_tension() -> None:
    text = 'version = 1\nprogram = ""\n[parameters]\ntension = 0.8\nparameterization = "chordal"\n'
    workspace, diagnostics = loads_workspace(text)
    assert workspace is not None and workspace.parameters.parameterization == "chordal"
    (warning,) = diagnostics
    assert (warning.severity, warning.code, warning.line) == ("warning", "invalid-parameter", 4)
    assert (
        warning.message == 'tension 0.8 is ignored: it shapes only the uniform curve, and parameterization is "chordal"'
    )
    _, none = loads_workspace(text.replace("0.8", "0.5"))
    assert none == []

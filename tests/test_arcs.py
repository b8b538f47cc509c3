"""GC, Go Circular (REFERENCE §2): the arc from where the arm is through a via point to an end point, its samples,
its orientation, its degenerate cases and its place in the language."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import plan_program
from hypothesis import given, settings
from hypothesis import strategies as st

from virbot_tui.core import TaughtPoint
from virbot_tui.core.curves import DegenerateArc, arc_frame, circular_arc
from virbot_tui.core.language import parse_program
from virbot_tui.core.program_text import tokenize_for_highlight
from virbot_tui.core.statements import Approach, GoCircular

POINTS = {
    "START": TaughtPoint("START", xyz=(420.0, -120.0, 220.0), pitch=-90.0, roll=0.0),
    "VIA": TaughtPoint("VIA", xyz=(380.0, 60.0, 300.0), pitch=-60.0, roll=30.0),
    "END": TaughtPoint("END", xyz=(300.0, 200.0, 260.0), pitch=-45.0, roll=90.0),
    "LINE": TaughtPoint("LINE", xyz=(420.0, -120.0, 260.0), pitch=-90.0, roll=0.0),
    "ABOVE": TaughtPoint("ABOVE", xyz=(420.0, -120.0, 300.0), pitch=-90.0, roll=0.0),
    "FAR": TaughtPoint("FAR", xyz=(700.0, 0.0, 300.0), pitch=0.0, roll=0.0),
}


def circle_of(start: np.ndarray, via: np.ndarray, end: np.ndarray) -> tuple[np.ndarray, float, np.ndarray]:
    """Centre, radius and unit normal of the circle through three points, solved as a linear system."""
    normal = np.cross(via - start, end - start)
    normal /= np.linalg.norm(normal)
    # |c - p|² equal for the three points, and c in their plane
    matrix = np.array([2 * (via - start), 2 * (end - start), normal])
    rhs = np.array([via @ via - start @ start, end @ end - start @ start, normal @ start])
    centre = np.linalg.solve(matrix, rhs)
    return centre, float(np.linalg.norm(start - centre)), normal


def check_arc(samples: np.ndarray, start: np.ndarray, via: np.ndarray, end: np.ndarray) -> None:
    centre, radius, normal = circle_of(start, via, end)
    assert np.abs(np.linalg.norm(samples - centre, axis=1) - radius).max() < 1e-6  # on the circle
    assert np.abs((samples - start) @ normal).max() < 1e-6  # in the plane of the three points
    np.testing.assert_array_equal(samples[-1], end)  # ending at the end
    # through via: from the start, the samples' angles about the normal grow to the end's, past the via's
    first = (start - centre) / radius
    second = np.cross(normal, first)

    def angle(points: np.ndarray) -> np.ndarray:
        return np.arctan2((points - centre) @ second, (points - centre) @ first) % (2 * np.pi)

    angles = angle(samples[1:])
    assert (np.diff(angles) > 0).all()
    assert 0 < angle(via[None])[0] < angles[-1]


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(3, 200))
def test_every_arc_sample_is_on_the_circle_in_the_plane_through_via_ending_at_end(seed: int, g: int) -> None:
    rng = np.random.default_rng(seed)
    start, via, end = rng.uniform(-400, 400, (3, 3))
    try:
        samples = circular_arc(start, via, end, g)
    except DegenerateArc:
        return
    check_arc(samples, start, via, end)


def test_an_arc_can_turn_more_than_half_a_circle() -> None:
    # via right past the start: the arc goes the long way round to the end, which lies just behind the start
    start, via, end = (
        np.array([100.0, 0, 0]),
        np.array([0.0, 100, 0]),
        np.array([100.0 * np.cos(-0.1), 100 * np.sin(-0.1), 0]),
    )
    _, _, sweep = arc_frame(start, via, end)
    assert sweep == pytest.approx(2 * np.pi - 0.1)
    check_arc(circular_arc(start, via, end, 100), start, via, end)


@pytest.mark.parametrize(
    ("start", "via", "end", "why"),
    [
        ((0, 0, 0), (50, 0, 0), (100, 0, 0), "line"),
        ((0, 0, 0), (150, 0, 0), (100, 0, 0), "line"),  # via beyond the end, still on the line
        ((0, 0, 0), (50, 50, 0), (0, 0, 0), "end"),
        ((0, 0, 0), (0, 0, 0), (100, 0, 0), "via"),
        ((0, 0, 0), (100, 0, 0), (100, 0, 0), "via-end"),
    ],
)
def test_points_on_a_line_or_at_one_place_are_a_degenerate_arc(start, via, end, why) -> None:
    with pytest.raises(DegenerateArc, match=why):
        arc_frame(np.array(start, float), np.array(via, float), np.array(end, float))


def planned(program: str, **params):
    return plan_program(program, POINTS, granularity=30, max_joint_step=90.0, **params)


def test_a_gc_samples_the_arc_with_granularity_samples_and_turns_the_gripper_as_gp() -> None:
    result = planned("GP START;\nGC END VIA;")
    assert result.ok, result.diagnostics
    arc = result.samples.line == 2
    assert arc.sum() == 30
    poses = result.samples.pose[arc]
    start = np.array(POINTS["START"].xyz)
    check_arc(np.vstack([start, poses[:, :3]]), start, np.array(POINTS["VIA"].xyz), np.array(POINTS["END"].xyz))
    u = result.samples.u[arc]
    np.testing.assert_allclose(u, np.arange(1, 31) / 30)
    np.testing.assert_allclose(poses[:, 3], -90.0 + u * 45.0)  # the end's pitch and roll, turned linearly
    np.testing.assert_allclose(poses[:, 4], u * 90.0)
    assert (result.samples.segment[arc] == 0).all()


def test_a_gc_with_an_approach_holds_its_pitch_and_checks_both_points() -> None:
    result = planned("GP UP START;\nGC UP END VIA;")
    assert result.ok, result.diagnostics
    np.testing.assert_array_equal(result.samples.pose[result.samples.line == 2, 3], -90.0)
    assert [(c.statement, c.ref.name) for c in result.control_points] == [(0, "START"), (1, "VIA"), (1, "END")]


def test_two_pass_and_fused_agree_to_the_bit_on_an_arc() -> None:
    two_pass, fused = planned("GP START;\nGC END VIA;"), planned("GP START;\nGC END VIA;", strategy="fused")
    np.testing.assert_array_equal(two_pass.samples.pose, fused.samples.pose)


@pytest.mark.parametrize(
    ("program", "start"),
    [
        ("GP START;\nGC ABOVE LINE;", "lie on one line"),
        ("GP START;\nGC START VIA;", "the arc's end START is the arm's position (x 420.0, y -120.0, z 220.0 mm)"),
        ("GP START;\nGC END START;", "START, the point the arc passes through, is the arm's position"),
        ("GP START;\nGC END END;", "END, the point the arc passes through, is its end END"),
    ],
)
def test_a_degenerate_arc_is_an_error_at_its_statement(program: str, start: str) -> None:
    result = planned(program)
    (error,) = [d for d in result.diagnostics if d.is_error]
    assert (error.code, error.line, error.column) == ("degenerate-arc", 2, 1)
    assert start in error.message
    assert np.array_equal(result.samples.pose[-1, :3], POINTS[program.split()[3]].xyz)  # planned straight on


def test_an_unreachable_via_point_is_reported_at_the_via_point() -> None:
    result = planned("GP START;\nGC END FAR;")
    (error,) = [d for d in result.diagnostics if d.is_error]
    assert (error.code, error.column) == ("unreachable-point", 8)
    assert error.message.startswith("FAR is out of reach with its own pitch and roll")


def test_the_language_reads_gc_with_or_without_an_approach() -> None:
    (statement,), diagnostics = parse_program("gc free END VIA;", known_points=POINTS)
    assert not diagnostics
    assert isinstance(statement, GoCircular) and statement.approach is Approach.FREE
    assert (statement.end.name, statement.via.name) == ("END", "VIA")
    (statement,), _ = parse_program("GC END VIA;", known_points=POINTS)
    assert statement.approach is None
    assert [kind for *_, kind in tokenize_for_highlight("GC UP END VIA; # round")] == [
        "command",
        "approach",
        "point",
        "point",
        "punctuation",
        "comment",
    ]


@pytest.mark.parametrize(
    ("program", "code", "message"),
    [
        ("GC END;", "syntax", "GC needs END and VIA, the end point and a point the arc passes through, got 1 (END)"),
        (
            "GC END VIA START;",
            "syntax",
            "GC needs END and VIA, the end point and a point the arc passes through, got 3 (END VIA START)",
        ),
        (
            "GC UPP END VIA;",
            "unknown-approach",
            "unknown approach 'UPP'; expected FRONT, UP, BACK, FIXED or FREE (did you mean UP?)",
        ),
        ("GC END NOWHERE;", "unknown-point", "unknown point 'NOWHERE'"),
        (
            "GCC END VIA;",
            "unknown-command",
            "unknown command 'GCC'; expected GS, GP, GC, HOME, OPEN, CLOSE, SPEED or WAIT (did you mean GC?)",
        ),
    ],
)
def test_a_bad_gc_is_reported_in_the_languages_voice(program: str, code: str, message: str) -> None:
    statements, diagnostics = parse_program(program, known_points=POINTS)
    assert statements == []
    assert diagnostics[0].code == code and diagnostics[0].message.startswith(message)

"""The time law under the joints' accelerations (REFERENCE §7), checked on the output: finite differences of the
samples' joints and TCP against their ``t``, for every bundled program and for generated ones; and TOPP-RA's
durations of the same path moves, where it is installed."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from virbot_tui.core import ER4PC, PlanParameters, TaughtPoint, plan
from virbot_tui.core.check import check_file, plan_parameters
from virbot_tui.core.language import parse_program
from virbot_tui.core.planning import Samples

PROGRAMS = Path(__file__).resolve().parents[1] / "programs"
BUNDLED = ["demo.toml", "mixed.toml", "pick_place.toml", "deburr.toml"]
ROBOT = ER4PC()
# The discretisation's share (docs/CHOICES.md): the law is exact for the samples' central differences, the
# check takes those of the intervals' mean speeds
TOLERANCE = 0.03


def finite_differences(samples: Samples) -> tuple[np.ndarray, np.ndarray]:
    """``(N-1, 5)`` deg/s of each interval and ``(N-2, 5)`` deg/s² at each sample between two: the change of
    the two intervals' speeds over half their times."""
    dt = np.diff(samples.t)
    moving = dt > 0
    speed = np.zeros((len(dt), 5))
    speed[moving] = np.diff(samples.joints, axis=0)[moving] / dt[moving, None]
    half = (dt[1:] + dt[:-1]) / 2
    acceleration = np.zeros((len(half), 5))
    acceleration[half > 0] = np.diff(speed, axis=0)[half > 0] / half[half > 0, None]
    return speed, acceleration


def assert_within_the_joints_limits(samples: Samples, robot=ROBOT) -> None:
    assert np.isfinite(samples.t).all() and (np.diff(samples.t) >= 0).all()
    speed, acceleration = finite_differences(samples)
    assert (np.abs(speed) / np.array(robot.max_joint_speed)).max() <= 1 + 1e-9
    ratio = np.abs(acceleration) / np.array(robot.max_joint_acceleration)
    assert ratio.max() <= 1 + TOLERANCE, (ratio.max(), np.unravel_index(ratio.argmax(), ratio.shape))


@pytest.mark.parametrize("name", BUNDLED)
def test_no_joint_of_a_bundled_program_passes_its_speed_or_its_acceleration(name):
    checked = check_file(PROGRAMS / name)
    assert checked.plan is not None and checked.plan.ok
    assert_within_the_joints_limits(checked.plan.samples, checked.workspace.robot())


POINTS = {
    "NEAR_RIGHT": TaughtPoint("NEAR_RIGHT", xyz=(100.0, -250.0, 400.0), pitch=-90.0),
    "NEAR_LEFT": TaughtPoint("NEAR_LEFT", xyz=(100.0, 250.0, 400.0), pitch=-90.0),
    "HERE": TaughtPoint("HERE", xyz=(380.0, 0.0, 350.0), pitch=-30.0, roll=0.0),
    "TURNED": TaughtPoint("TURNED", xyz=(390.0, 0.0, 350.0), pitch=-60.0, roll=90.0),
}


def planned(program: str, **params):
    statements, diagnostics = parse_program(program, known_points=POINTS.keys())
    assert not [d for d in diagnostics if d.is_error], diagnostics
    return plan(statements, POINTS, PlanParameters(**params))


@pytest.mark.parametrize(
    "program",
    [
        "GP UP NEAR_RIGHT;\nGP UP NEAR_LEFT;",  # past the base axis: the base asked 3.4× its acceleration before
        "GP HERE;\nGP TURNED;",  # a short GP that turns the wrist: pitch and roll asked 7-14× before
    ],
)
def test_the_issues_paths_keep_the_joints_within_their_accelerations(program):
    assert_within_the_joints_limits(planned(program, granularity=300).samples)


def test_the_tcp_keeps_its_speed_and_its_path_acceleration():
    s = planned("GP UP NEAR_RIGHT;\nGP UP NEAR_LEFT;", granularity=300, speed=100.0, acceleration=500.0).samples
    steps = np.linalg.norm(np.diff(s.pose[:, :3], axis=0), axis=1)
    dt = np.diff(s.t)
    speed = steps / dt
    assert speed.max() <= 100.0 * (1 + 1e-9)
    half = (dt[1:] + dt[:-1]) / 2
    assert (np.abs(np.diff(speed)) / half).max() <= 500.0 * (1 + TOLERANCE)


def test_where_a_joints_acceleration_binds_the_warning_says_so():
    # deburr.toml runs at 45 mm/s: at 50 its curve bends the elbow faster than the elbow's acceleration allows
    checked = check_file(PROGRAMS / "deburr.toml", speed=50.0)
    (warning,) = [d for d in checked.diagnostics if d.code == "speed-limited"]
    assert "the TCP slows to 48.2 mm/s of the 50 mm/s asked on the GS UP path between above_edge and edge_east" in (
        warning.message
    )
    assert "joint 3 (elbow) holds it, its acceleration binds" in warning.message
    assert "of its maximum 57.30°/s² (1 rad/s²)" in warning.message
    assert_within_the_joints_limits(checked.plan.samples)
    slower = planned("GP UP NEAR_RIGHT;\nGP UP NEAR_LEFT;", granularity=300, speed=100.0)
    (by_speed,) = [d for d in slower.diagnostics if d.code == "speed-limited" and d.line == 2]
    assert "joint 1 (base) holds it, its speed binds" in by_speed.message
    assert "20.05°/s (0.35 rad/s)" in by_speed.message


def test_a_path_that_turns_back_on_itself_stops_its_joints_within_their_accelerations():
    # a GS through a point twice: its curve leaves the point and comes back to it, a cusp where the TCP and the
    # shoulder turn back (q″ unbounded); asked 1.28× the shoulder's acceleration before
    points = {
        "A": TaughtPoint("A", xyz=(250.0, 0.0, 150.0), pitch=-20.0),
        "B": TaughtPoint("B", xyz=(250.0, 0.0, 151.0), pitch=-20.0),
    }
    statements, _ = parse_program("GP UP A;\nGS UP A A A B;", known_points=points.keys())
    result = plan(statements, points, PlanParameters(granularity=100, speed=20.0, acceleration=100.0))
    assert result.ok
    assert_within_the_joints_limits(result.samples)


@pytest.mark.parametrize("chunk", [1, 7, 1000])
def test_a_cusp_has_the_same_bits_planned_fused_in_any_chunks(chunk):
    points = {
        "A": TaughtPoint("A", xyz=(250.0, 0.0, 150.0), pitch=-20.0),
        "B": TaughtPoint("B", xyz=(250.0, 0.0, 151.0), pitch=-20.0),
        "C": TaughtPoint("C", xyz=(390.0, 150.0, 150.0), pitch=-20.0),
    }
    statements, _ = parse_program("GP UP A;\nGS UP A A A B;\nGS UP B C A B;", known_points=points.keys())
    params = PlanParameters(granularity=100, speed=20.0, acceleration=100.0)
    two_pass = plan(statements, points, params)
    fused = plan(statements, points, replace(params, strategy="fused"), chunk=chunk)
    np.testing.assert_array_equal(two_pass.samples.t, fused.samples.t)
    assert two_pass.diagnostics == fused.diagnostics


REACHABLE = st.tuples(
    st.floats(-300.0, 300.0), st.floats(250.0, 420.0), st.floats(150.0, 450.0), st.floats(-90.0, -20.0)
)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    st.lists(REACHABLE, min_size=4, max_size=7),
    st.sampled_from([20.0, 60.0, 150.0, 400.0]),
    st.sampled_from([100.0, 500.0, 3000.0]),
    st.booleans(),
)
def test_generated_programs_keep_the_joints_within_their_speeds_and_accelerations(places, speed, acceleration, smooth):
    # points in front of the arm, in a ring around it (y may pass the base axis' side), GS or GP through them
    points = {
        f"P{i}": TaughtPoint(f"P{i}", xyz=(x, y, z), pitch=pitch)
        for i, (y, x, z, pitch) in enumerate(places)  # x from 250 mm: never on the base axis
    }
    names = " ".join(points)
    program = f"GP UP P0;\nGS UP {names};" if smooth else "\n".join(f"GP UP {name};" for name in points)
    statements, _ = parse_program(program, known_points=points.keys())
    result = plan(statements, points, PlanParameters(granularity=100, speed=speed, acceleration=acceleration))
    if result.ok:
        assert_within_the_joints_limits(result.samples)


def test_our_durations_are_toppras_on_the_same_paths_and_limits():
    pytest.importorskip("toppra")
    from virbot_tui.topp_reference import compare, logs_quiet

    logs_quiet()
    for name in BUNDLED:
        checked = check_file(PROGRAMS / name)
        workspace = checked.workspace
        moves = compare(
            checked.plan, checked.statements, workspace.points, plan_parameters(workspace), workspace.robot()
        )
        assert moves
        for move in moves:
            # within 1 % of the optimum, and never shorter than it by more than its sampling
            assert 0.99 <= move.ratio <= 1.01, (name, move)
    statements, _ = parse_program("GP UP NEAR_RIGHT;\nGP UP NEAR_LEFT;", known_points=POINTS.keys())
    params = PlanParameters(granularity=300)
    for move in compare(plan(statements, POINTS, params), statements, POINTS, params, ROBOT):
        assert 0.99 <= move.ratio <= 1.01, move


@pytest.mark.xfail(
    strict=True,
    reason="the law's bounds hold for every speed up to a sample's cap: it never runs where only slowing down "
    "offsets a bend's pull on a joint, as TOPP-RA does (docs/CHOICES.md); measured 1.14 on its long move",
)
def test_on_a_long_winding_curve_our_durations_are_within_3_percent_of_toppras():
    """The bench's generated GS FREE through 40 random places (granularity 50): the curve winds tightly."""
    pytest.importorskip("toppra")
    from virbot_tui.bench import program_for, reachable_control_points
    from virbot_tui.topp_reference import compare, logs_quiet

    logs_quiet()
    statements, points = program_for(reachable_control_points(40))
    params = PlanParameters(granularity=50, max_joint_step=180.0)
    result = plan(statements, points, params, ROBOT)
    assert_within_the_joints_limits(result.samples)
    for move in compare(result, statements, points, params, ROBOT):
        assert 0.99 <= move.ratio <= 1.03, move

"""Planning programs into validated samples: approaches, joins, strategies, diagnostics (REFERENCE §3, §4, §10)."""

from __future__ import annotations

import threading
import tracemalloc

import numpy as np
import pytest
from conftest import ROBOT

from virbot_tui.core import ER4PC, PlanParameters, Samples, TaughtPoint, plan, plan_stream
from virbot_tui.core.collision import Obstacle, World
from virbot_tui.core.diagnostics import CODES
from virbot_tui.core.language import parse_program
from virbot_tui.core.planning import (
    DIAGNOSTIC_CODE_OF_STATUS,
    SAMPLE_STATUS_NAMES,
    PathTooLong,
    check_control_points,
    count_samples,
)
from virbot_tui.core.planning.control_points import resolve_poses
from virbot_tui.core.planning.layout import lay_out
from virbot_tui.core.robot import JOINT_LIMIT, OK, OUT_OF_REACH, SINGULAR, STATUS_NAMES
from virbot_tui.core.statements import Approach

HOME = ROBOT.home_pose

POINTS = {
    "P1": TaughtPoint("P1", xyz=(350.0, -100.0, 400.0), pitch=-30.0, roll=0.0),
    "P2": TaughtPoint("P2", xyz=(400.0, -30.0, 380.0), pitch=-45.0, roll=20.0),
    "P3": TaughtPoint("P3", xyz=(380.0, 60.0, 420.0), pitch=-20.0, roll=-30.0),
    "P4": TaughtPoint("P4", xyz=(330.0, 130.0, 400.0), pitch=-10.0, roll=0.0),
    "P5": TaughtPoint("P5", joints=(20.0, 80.0, -90.0, -20.0, 0.0)),
    "HOMEISH": TaughtPoint("HOMEISH", xyz=tuple(HOME[:3]), pitch=float(HOME[3]), roll=0.0),
    "FAR": TaughtPoint("FAR", xyz=(700.0, 0.0, 300.0), pitch=0.0, roll=0.0),
}


def planned(program: str, points=POINTS, **params) -> tuple:
    statements, diagnostics = parse_program(program, known_points=points.keys())
    assert not [d for d in diagnostics if d.is_error], diagnostics
    return plan(statements, points, PlanParameters(**params)), statements


def codes(result) -> list[str]:
    return [d.code for d in result.diagnostics]


def with_folded(diagnostics) -> list:
    """Every diagnostic, and those folded under it."""
    return [each for d in diagnostics for each in (d, *d.caused)]


# Four points on a straight line over the base, from one side of it to the other.
ACROSS_THE_BASE_AXIS = {
    name: TaughtPoint(name, xyz=(d, d, 600.0), pitch=0.0)
    for name, d in zip("ABCD", (-150.0, -50.0, 50.0, 150.0), strict=True)
}

MIXED = """GP P1;
GS FRONT P1 P2 P3 P4;
CLOSE;
GP P5;
GS FREE P5 P4 P3 P2 P1;
OPEN;
GS UP P1 P2 P3 P4;
HOME;
"""


# Many short statements: blocks of rows that cross dozens of moves, filled together.
SHORT_STATEMENTS = "GP P1;\nHOME;\nOPEN;\nGP FRONT P2;\nCLOSE;\nGS FRONT P1 P2 P3 P4;\nGP P5;\n" * 20


@pytest.mark.parametrize("program", [MIXED, SHORT_STATEMENTS], ids=["mixed", "short-statements"])
@pytest.mark.parametrize("chunk", [1, 7, 1000, 65_536])
def test_two_pass_and_fused_give_identical_samples(chunk, program):
    statements, _ = parse_program(program, known_points=POINTS.keys())
    two_pass = plan(statements, POINTS, PlanParameters(granularity=23))
    fused = plan(statements, POINTS, PlanParameters(granularity=23, strategy="fused"), chunk=chunk)
    for name in Samples.__slots__:
        np.testing.assert_array_equal(getattr(two_pass.samples, name), getattr(fused.samples, name), err_msg=name)
    assert two_pass.diagnostics == fused.diagnostics


def test_rows_filled_together_are_those_each_move_fills_alone():
    statements, _ = parse_program(SHORT_STATEMENTS, known_points=POINTS.keys())
    params = PlanParameters(granularity=3)
    layout = lay_out(statements, resolve_poses(POINTS, ER4PC()), params, ER4PC(), World())
    together = plan(statements, POINTS, params).samples.view(1, layout.total)
    for move, first in zip(layout.moves, layout.move_starts, strict=True):
        alone = Samples.empty(move.count)
        joints_set = move.fill(0, move.count, alone, ER4PC())
        rows = together.view(first, first + move.count)
        for name in ("pose", "u", "segment") + (("joints",) if joints_set else ()):
            np.testing.assert_array_equal(getattr(alone, name), getattr(rows, name), err_msg=f"{move.label}: {name}")


@pytest.mark.parametrize(
    ("program", "points"),
    [
        (SHORT_STATEMENTS + "GP FAR;\n", POINTS),  # joint moves, lines, stands and a pose out of reach
        # a sample on the base axis, after a joint move: all rows are solved, as one sequence
        ("GS FREE A B C D;\nHOME;\nGS FREE D C B A;\nHOME;\n", ACROSS_THE_BASE_AXIS),
    ],
    ids=["short-statements", "base-axis"],
)
def test_solving_only_the_rows_no_move_set_gives_the_solution_of_every_row(program, points):
    from virbot_tui.core.planning.sampling import fill, solve

    statements, _ = parse_program(program, known_points=points.keys())
    params, robot = PlanParameters(granularity=10), ER4PC()
    layout = lay_out(statements, resolve_poses(points, robot), params, robot, World())
    rows = Samples.empty(layout.total - 1)
    has_joints = fill(layout, 0, len(rows), rows, robot, np.empty(len(rows), dtype=np.int32))
    assert 0 < has_joints.sum() < len(rows)
    set_by_moves = rows.joints[has_joints].copy()
    sol = solve(rows, has_joints, robot, params, float(robot.home_joints[0]))
    every = robot.ik(rows.pose, elbow="up", seed_base=float(robot.home_joints[0]))  # the definition
    np.testing.assert_array_equal(rows.joints[~has_joints], every.joints[~has_joints])
    np.testing.assert_array_equal(rows.joints[has_joints], set_by_moves)
    np.testing.assert_array_equal(sol.code[~has_joints], every.code[~has_joints])
    np.testing.assert_array_equal(rows.status, sol.code)
    out = sol.code == OUT_OF_REACH
    np.testing.assert_array_equal(sol.reach_distance[out], every.reach_distance[out])


def _laid_out(moves, checks, diagnostics, reported, gripper) -> list:
    """What a layout holds, comparable with np.testing.assert_equal."""
    starts_and_ends = ("start", "end", "pose")
    moves = [
        (type(m).__name__, m.statement, m.count, m.label, *(getattr(m, n, None) for n in starts_and_ends))
        for m in moves
    ]
    checks = [(c.statement, c.ref.name, c.pose.tobytes(), c.status, c.reason) for c in checks]
    return [moves, checks, diagnostics, reported, gripper]


# A box round P2: the arm's gripper is in it there.
AROUND_P2 = World([Obstacle("fixture", (380.0, -50.0, 360.0), (420.0, -10.0, 400.0))])


@pytest.mark.parametrize("elbow", ["up", "down"])
@pytest.mark.parametrize(
    ("program", "points"),
    [
        (SHORT_STATEMENTS, POINTS),
        (MIXED + "GP FAR;\nOPEN;\nGC FRONT P3 P2;\nGP FRONT P1;\nGC P4 P3;\nCLOSE;\n", POINTS),
        (
            "GP A;\nGP UP TOP;\nHOME;\nGS FRONT A B C D;\nGP UP TOP;\nCLOSE;\nHOME;\n",
            {**ACROSS_THE_BASE_AXIS, "TOP": TaughtPoint("TOP", xyz=(0.3, 0.0, 700.0), pitch=-90.0)},
        ),
    ],
    ids=["short-statements", "unreachable-colliding-arcs", "base-axis"],
)
def test_a_layout_with_its_targets_solved_ahead_is_the_one_solved_statement_by_statement(program, points, elbow):
    from virbot_tui.core.planning.layout import _LayoutBuilder

    statements, _ = parse_program(program, known_points=points.keys())
    params, robot = PlanParameters(granularity=4, elbow=elbow), ER4PC()
    poses = resolve_poses(points, robot)
    one_by_one = _LayoutBuilder(poses, params, robot, AROUND_P2)
    one_by_one.lay_out(statements)  # every pose solved when asked, as before the look-ahead
    b = one_by_one
    expected = _laid_out(b.moves, b.checks, b.diagnostics, b.reported, b.gripper_during)
    a = lay_out(statements, poses, params, robot, AROUND_P2)
    got = _laid_out(a.moves, a.control_points, a.diagnostics, a.reported, a.gripper_after)
    for part, want in zip(got, expected, strict=True):
        np.testing.assert_equal(part, want)


def test_a_program_starts_at_home_and_each_statement_adds_its_samples_without_its_start():
    program = "GS FREE HOMEISH P2 P3 P4;\nGP P5;\nOPEN;"
    result, _ = planned(program, granularity=10)
    s = result.samples
    assert len(s) == 1 + 3 * 10 + 10 + 1 == count_samples(*_args(program, 10))
    assert "implicit-move" not in codes(result)
    np.testing.assert_allclose(s.joints[0], ROBOT.home_joints)
    assert (s.statement[0], s.line[0], s.segment[0]) == (-1, 0, -1)
    assert list(np.unique(s.line[1:])) == [1, 2, 3]
    assert list(np.unique(s.statement[1:])) == [0, 1, 2]


def _args(program: str, g: int):
    statements, _ = parse_program(program, known_points=POINTS.keys())
    return statements, POINTS, PlanParameters(granularity=g)


def test_the_gs_path_passes_through_its_control_points_with_the_approach():
    result, _ = planned("GP FRONT P1;\nGS FRONT P1 P2 P3 P4;", granularity=8, max_joint_step=30)
    s = result.samples
    gs = s.statement == 1
    at_points = s.pose[gs][(s.u[gs] == 0) | (s.u[gs] == 1)]
    expected = np.array([[*POINTS[n].xyz] for n in ("P2", "P3", "P4")])
    np.testing.assert_allclose(at_points[:, :3], expected, atol=1e-9)
    np.testing.assert_array_equal(s.pose[gs][:, 3], 0.0)  # FRONT: pitch 0 all along
    # the points' roll is interpolated
    np.testing.assert_allclose(at_points[:, 4], [20.0, -30.0, 0.0], atol=1e-9)
    assert result.ok, result.diagnostics


@pytest.mark.parametrize(("approach", "pitch"), [("UP", -90.0), ("BACK", 180.0)])
def test_fixed_pitch_approaches_hold_their_pitch(approach, pitch):
    x, z = (300.0, 200.0) if approach == "UP" else (120.0, 300.0)
    points = {f"B{i}": TaughtPoint(f"B{i}", xyz=(x + 10 * i, 20.0 * i, z + 10 * i), roll=40.0 * i) for i in range(4)}
    statements, _ = parse_program(f"GS {approach} B0 B1 B2 B3;", known_points=points.keys())
    result = plan(statements, points, PlanParameters(granularity=5, max_joint_step=90))
    s = result.samples
    curve = s.segment >= 0
    np.testing.assert_allclose(s.pose[curve, 3], pitch)
    np.testing.assert_allclose(s.pose[curve][s.u[curve] == 0, 4], [40.0, 80.0])  # the points' roll
    assert result.ok, result.diagnostics


def test_fixed_keeps_the_pitch_and_roll_the_arm_has_when_the_statement_starts():
    result, _ = planned("GP P5;\nGS FIXED P5 P2 P3 P4;", granularity=6)
    s = result.samples
    start = s.pose[s.statement == 0][-1]
    gs = s.pose[s.statement == 1]
    np.testing.assert_allclose(gs[:, 3:], np.broadcast_to(start[3:], gs[:, 3:].shape), atol=1e-9)


def test_free_interpolates_the_points_own_pitch_and_roll():
    result, _ = planned("GP P1;\nGS FREE P1 P2 P3 P4;", granularity=4)
    s = result.samples
    gs = s.statement == 1
    ends = s.pose[gs][s.u[gs] == 0]
    np.testing.assert_allclose(ends[:, 3:], [[-45.0, 20.0], [-20.0, -30.0]], atol=1e-9)
    assert np.ptp(s.pose[gs][:, 3]) > 20


def test_gp_is_a_straight_line_ending_exactly_on_the_point():
    result, _ = planned("GP P1;", granularity=10)
    s = result.samples
    np.testing.assert_array_equal(s.pose[-1], [350.0, -100.0, 400.0, -30.0, 0.0])
    offsets = s.pose[:, :3] - HOME[:3]
    direction = s.pose[-1, :3] - HOME[:3]
    np.testing.assert_allclose(np.cross(offsets, direction), 0.0, atol=1e-9)
    np.testing.assert_allclose(np.diff(s.u[1:]), 0.1)


def test_a_gs_that_does_not_start_where_the_arm_is_gets_an_implicit_move_and_a_warning():
    result, _ = planned("GS FRONT P1 P2 P3 P4;", granularity=10)
    warning = next(d for d in result.diagnostics if d.code == "implicit-move")
    assert warning.severity == "warning" and warning.line == 1 and "P1" in warning.message
    s = result.samples
    assert (s.segment[s.statement == 0] == -1).sum() == 10
    assert len(s) == 1 + 10 + 30
    result, _ = planned("GP FRONT P1;\nGS FRONT P1 P2 P3 P4;", granularity=10)
    assert "implicit-move" not in codes(result)


def test_home_is_a_straight_joint_move_back_to_home():
    result, _ = planned("GP P5;\nHOME;", granularity=5)
    s = result.samples
    home = s.statement == 1
    np.testing.assert_allclose(s.joints[-1], ROBOT.home_joints)
    steps = np.diff(s.joints[home], axis=0)
    np.testing.assert_allclose(steps, np.broadcast_to(steps[0], steps.shape), atol=1e-9)
    np.testing.assert_allclose(s.pose[home], ROBOT.fk(s.joints[home]), atol=1e-9)


def test_open_and_close_are_recorded_in_the_gripper_column():
    result, _ = planned("CLOSE;\nGP P5;\nOPEN;\nGP P1;", granularity=3)
    s = result.samples
    assert s.gripper[0] == 1
    assert list(s.gripper[s.line == 2]) == [0, 0, 0]
    assert list(s.gripper[s.line == 4]) == [1, 1, 1]


def test_an_unreachable_control_point_is_reported_at_the_point_with_the_distance():
    result, _ = planned("GP P1;\nGS FRONT P1 FAR P3 P4;", granularity=5)
    error = next(d for d in result.diagnostics if d.code == "unreachable-point" and d.message.startswith("FAR"))
    assert (error.column, error.end_column) == (13, 16)
    assert error.message.startswith("FAR is out of reach with approach FRONT, elbow up: ")
    assert error.message.endswith("mm too far")
    assert not result.ok
    check = next(c for c in result.control_points if c.ref.name == "FAR")
    assert not check.ok and check.status == "out_of_reach"


def test_every_failing_sample_status_has_one_diagnostic_code():
    assert set(DIAGNOSTIC_CODE_OF_STATUS) == set(range(len(SAMPLE_STATUS_NAMES))) - {OK}
    assert set(DIAGNOSTIC_CODE_OF_STATUS.values()) <= set(CODES)


@pytest.mark.parametrize(
    ("point", "status"),
    [
        (TaughtPoint("FAR", xyz=(700.0, 0.0, 300.0), pitch=0.0), OUT_OF_REACH),
        (TaughtPoint("BEHIND", xyz=(-300.0, 0.0, 300.0), pitch=0.0), JOINT_LIMIT),
        (TaughtPoint("AXIS", xyz=(0.0, 0.0, 700.0), pitch=90.0), SINGULAR),
    ],
)
def test_a_failing_control_point_is_reported_once_with_the_code_of_its_status(point: TaughtPoint, status: int):
    points = {point.name: point}
    statements, _ = parse_program(f"GP FRONT {point.name};", known_points=points.keys())
    result = plan(statements, points, PlanParameters(granularity=10, max_joint_step=360))
    code = DIAGNOSTIC_CODE_OF_STATUS[status]
    (check,) = result.control_points
    assert check.status == STATUS_NAMES[status]
    (at_point,) = (d for d in result.diagnostics if d.code == code)
    assert (at_point.column, at_point.message.split()[0]) == (10, point.name)  # not again along the path


def test_open_and_close_where_a_motion_left_the_arm_beyond_a_limit_add_no_error_of_their_own():
    # issue 11 #8: elbow down, the feeder of pick_place.toml needs the shoulder beyond -35°
    points = {
        "above": TaughtPoint("above", xyz=(350.0, -200.0, 180.0), pitch=-90.0),
        "pick": TaughtPoint("pick", xyz=(350.0, -200.0, 80.0), pitch=-90.0),
    }
    statements, _ = parse_program("GP UP above;\nGP UP pick;\nCLOSE;\nOPEN;\nHOME;\nCLOSE;", known_points=points)
    result = plan(statements, points, PlanParameters(elbow="down", granularity=10, max_joint_step=360))
    errors = [(d.line, d.code, d.message.split()[0]) for d in result.diagnostics if d.is_error]
    assert errors == [(2, "joint-limit", "pick")]
    gripper_rows = np.isin(result.samples.line, (3, 4))
    assert (result.samples.status_names()[gripper_rows] == "joint_limit").all()  # the samples still say so


def test_a_curve_that_bulges_out_of_reach_between_reachable_points_says_where():
    points = {
        "A": TaughtPoint("A", xyz=(300.0, -500.0, 349.0), pitch=0.0),
        "B": TaughtPoint("B", xyz=(570.0, -80.0, 349.0), pitch=0.0),
        "C": TaughtPoint("C", xyz=(570.0, 80.0, 349.0), pitch=0.0),
        "D": TaughtPoint("D", xyz=(300.0, 500.0, 349.0), pitch=0.0),
    }
    statements, _ = parse_program("GP FRONT A;\nGS FRONT A B C D;", known_points=points.keys())
    result = plan(statements, points, PlanParameters(granularity=20, tension=1.5, max_joint_step=90))
    assert all(c.ok for c in result.control_points)
    error = next(d for d in result.diagnostics if d.code == "unreachable-point")
    assert error.line == 2
    assert "between" in error.message and "u = " in error.message and "mm too far" in error.message


def test_a_path_through_the_base_axis_reports_the_base_flip():
    points = ACROSS_THE_BASE_AXIS
    statements, _ = parse_program("GS FREE A B C D;", known_points=points.keys())
    result = plan(statements, points, PlanParameters(granularity=50, max_joint_step=10))
    jump = next(d for d in with_folded(result.diagnostics) if d.code == "joint-jump")
    assert "joint 1 (base)" in jump.message and "between B and C" in jump.message


def test_the_control_points_pane_validation_names_each_point():
    checks = check_control_points(["P1", "FAR", "NOPE"], POINTS, Approach.FRONT, "up", ROBOT)
    assert [(name, ok) for name, ok, _ in checks] == [("P1", True), ("FAR", False), ("NOPE", False)]
    assert "mm too far" in checks[1][2]


def test_fused_planning_streams_with_memory_that_does_not_grow_with_the_path():
    statements, _ = parse_program("GP P1;\nGS FREE P1 P2 P3 P4 P3 P2 P1;", known_points=POINTS.keys())
    params = PlanParameters(granularity=200_000 // 6 * 2, strategy="fused")
    stream = plan_stream(statements, POINTS, params, chunk=16_384)
    assert stream.total > 400_000
    tracemalloc.start()
    seen = sum(len(chunk) for chunk in stream)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert seen == stream.total
    # Two-pass would hold ~120 bytes a sample (55 MB here); the stream holds a few chunks, and the rows within
    # one look-ahead of the time law (20 mm of path: two chunks of this one's 830 samples a mm).
    assert peak < 20 * 2**20, peak


@pytest.mark.filterwarnings("error")
def test_a_finely_sampled_winding_curve_has_finite_times_where_a_nearly_still_joint_bends():
    # 466,663 samples: somewhere a joint that hardly turns bends, and its bound at its own bend cap, a small
    # difference of two large numbers, once rounded below 0 in the bounds' single precision (nan times)
    statements, _ = parse_program("GP P1;\nGS FREE P1 P2 P3 P4 P3 P2 P1;", known_points=POINTS.keys())
    t = plan(statements, POINTS, PlanParameters(granularity=66_666)).samples.t
    assert np.isfinite(t).all() and (np.diff(t) >= 0).all()


def test_a_fused_plan_waiting_for_its_next_chunk_works_on_a_later_one_but_leaves_the_last_to_the_pool(monkeypatch):
    # the next chunk is being solved by a worker, two more wait: this thread takes the first of those, and
    # waits rather than take the last one too (the worker, done, would find nothing left to do)
    from collections import deque
    from concurrent.futures import Future

    from virbot_tui.core.planning import strategies

    begun, waiting, last = Future(), Future(), Future()
    begun.set_running_or_notify_cancel()
    ran = []

    def job(name):
        ran.append(name)
        return (name,)

    monkeypatch.setattr(strategies, "_sampled_rows", job)
    ahead = deque(
        strategies._Ahead(future, (name,), None)
        for future, name in ((begun, "next"), (waiting, "second"), (last, "third"))
    )
    worker = threading.Timer(0.05, begun.set_result, [("next chunk",)])  # it finishes later
    worker.start()
    assert strategies._next_ready(ahead) == ("next chunk",)
    worker.join()
    assert ran == ["second"] and ahead[2].waits()
    # a next chunk that no worker has begun is solved here, whatever is left
    alone = deque([strategies._Ahead(Future(), ("only",), None)])
    assert strategies._next_ready(alone) == ("only",)


def test_a_two_pass_path_larger_than_memory_is_refused_with_a_hint_to_stream():
    points = {f"Q{i}": TaughtPoint(f"Q{i}", xyz=(300.0 + i, 0.0, 300.0), pitch=-45.0) for i in range(2000)}
    statements, _ = parse_program("GS FRONT " + " ".join(points) + ";", known_points=points.keys())
    with pytest.raises(PathTooLong, match="--strategy fused"):
        plan(statements, points, PlanParameters(granularity=100_000))


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        (dict(granularity=0), ["granularity", "0"]),
        (dict(granularity=-3), ["granularity", "-3"]),
        (dict(elbow="sideways"), ["elbow", "sideways"]),
        (dict(tension=float("inf")), ["tension", "inf"]),
        (dict(max_joint_step=0), ["max_joint_step", "0"]),
        (dict(strategy="three-pass"), ["strategy", "three-pass"]),
    ],
)
def test_bad_parameters_raise_value_error_naming_the_parameter_and_value(kwargs, words):
    with pytest.raises(ValueError) as info:
        PlanParameters(**kwargs)
    for word in words:
        assert word in str(info.value)


def test_an_elbow_down_program_leaves_home_in_joint_space_with_a_warning():
    points = {f"E{i}": TaughtPoint(f"E{i}", xyz=(350.0 - 10 * i, 40.0 * i, 500.0 - 10 * i)) for i in range(4)}
    statements, _ = parse_program("GP E0;\nGS FREE E0 E1 E2 E3;\nHOME;", known_points=points.keys())
    result = plan(statements, points, PlanParameters(elbow="down", granularity=50))
    assert result.ok, result.diagnostics
    warning = next(d for d in result.diagnostics if d.code == "implicit-move")
    assert warning.line == 1 and "elbow up" in warning.message and "joint space" in warning.message
    s = result.samples
    first = s.statement == 0
    steps = np.diff(s.joints[first], axis=0)
    np.testing.assert_allclose(steps, np.broadcast_to(steps[0], steps.shape), atol=1e-9)  # a joint move
    assert (s.joints[1:, 2][s.statement[1:] == 1] > 0).all()  # the curve runs elbow down


def test_a_slow_sweep_is_not_called_a_flip_but_a_jump_of_one_sample_is():
    coarse = plan(*_args("GP P5;", 1)[:2], PlanParameters(granularity=2)).diagnostics
    jump = next(d for d in coarse if d.code == "joint-jump")
    assert "far apart" in jump.message and "raise granularity" in jump.hint
    points = ACROSS_THE_BASE_AXIS
    statements, _ = parse_program("GS FREE A B C D;", known_points=points.keys())
    diagnostics = plan(statements, points, PlanParameters(granularity=50)).diagnostics
    flip = next(d for d in with_folded(diagnostics) if d.code == "joint-jump")
    assert "a base flip" in flip.message and "more samples do not help" in flip.hint


# -- problems that point at their cause (issue 17) -------------------------------------------------------------

# Above the table in front of the arm, and one behind the base below the table top that the arm cannot reach.
CASCADE = {
    "P1": TaughtPoint("P1", xyz=(350.0, 0.0, 150.0), pitch=-90.0),
    "P2": TaughtPoint("P2", xyz=(350.0, 50.0, 150.0), pitch=-90.0),
    "P3": TaughtPoint("P3", xyz=(350.0, 100.0, 150.0), pitch=-90.0),
    "P4": TaughtPoint("P4", xyz=(350.0, 150.0, 150.0), pitch=-90.0),
    "BAD": TaughtPoint("BAD", xyz=(-400.0, 0.0, -150.0), pitch=-90.0),
}


def both_strategies(program: str, points=CASCADE, **params) -> list:
    statements, _ = parse_program(program, known_points=points.keys())
    two_pass = plan(statements, points, PlanParameters(**params))
    fused = plan(statements, points, PlanParameters(strategy="fused", **params), chunk=7)
    assert two_pass.diagnostics == fused.diagnostics
    return two_pass.diagnostics


def test_a_gp_to_an_unreachable_point_is_one_error_with_what_it_causes_folded_under_it():
    diagnostics = both_strategies("GP UP P1;\nGP UP BAD;")
    (error,) = [d for d in diagnostics if d.is_error]
    assert (error.line, error.column, error.code) == (2, 7, "unreachable-point")
    assert error.message.startswith("BAD is out of reach")
    # along the line to it: a joint beyond its limit, the gripper in the base, the base flipping
    assert [(d.line, d.code) for d in error.caused] == [(2, "joint-limit"), (2, "collision"), (2, "joint-jump")]
    assert "on the GP line to BAD" in error.caused[0].message


def test_the_motion_after_a_failed_one_is_not_checked_and_says_so_and_a_stand_there_says_nothing():
    diagnostics = both_strategies("GP UP P1;\nGP UP BAD;\nWAIT 1;\nOPEN;\nHOME;\nGP UP P1;")
    assert [(d.line, d.severity, d.code) for d in diagnostics if d.code != "speed-limited"] == [
        (2, "error", "unreachable-point"),
        (5, "warning", "not-checked"),  # not "joint 1 (base) reaches 176.4°" from a pose the arm never takes
    ]
    (note,) = [d for d in diagnostics if d.code == "not-checked"]
    assert note.message == "not checked: the arm's pose before this line is unknown because line 2 failed"
    assert "fix line 2 first" in note.hint
    assert [d.code for d in diagnostics if d.line == 6] == ["speed-limited"]  # checked again from HOME


def test_a_gs_after_a_failed_motion_checks_its_curve_but_not_the_move_to_its_first_point():
    diagnostics = both_strategies("GP UP BAD;\nGS UP P2 P3 P4 P1;")
    assert [(d.line, d.code) for d in diagnostics if d.line == 2] == [(2, "implicit-move"), (2, "not-checked")]
    assert diagnostics[-1].message.startswith("the move to P2 is not checked: ")
    # the curve itself is checked: with P3 out of reach, it says so
    far = {**CASCADE, "P3": TaughtPoint("P3", xyz=(700.0, 100.0, 150.0), pitch=-90.0)}
    errors = [(d.line, d.code) for d in both_strategies("GP UP BAD;\nGS UP P2 P3 P4 P1;", far) if d.is_error]
    assert errors == [(1, "unreachable-point"), (2, "unreachable-point")]


def test_a_statement_whose_own_point_fails_after_a_failed_one_gets_its_error_and_no_not_checked_note():
    diagnostics = both_strategies("GP UP BAD;\nGP FRONT BAD;\nHOME;")
    assert [(d.line, d.code) for d in diagnostics] == [
        (1, "unreachable-point"),
        (2, "unreachable-point"),
        (3, "not-checked"),
    ]
    assert "because line 2 failed" in diagnostics[-1].message


def test_a_path_failure_folds_the_failures_it_causes_by_the_one_table():
    from virbot_tui.core.planning.validation import CAUSES

    assert {code for cause, caused in CAUSES.items() for code in (cause, *caused)} <= set(CODES)
    # a curve over the base axis, every control point reachable: the base turns at once on the axis
    across = {
        n: TaughtPoint(n, xyz=(d, d, 400.0), pitch=-90.0) for n, d in zip("ABCD", (-250, -150, 150, 250), strict=True)
    }
    diagnostics = both_strategies("GP FREE A;\nGS FREE A B C D;", across, granularity=50)
    on_axis = next(d for d in diagnostics if d.code == "singular")
    assert [d.code for d in on_axis.caused] == ["joint-jump"]
    assert "joint 1 (base) jumps 180.0°" in on_axis.caused[0].message
    assert "joint-jump" not in [d.code for d in diagnostics]
    # a joint limit along the same curve is not caused by the axis: it stays an error of its own
    assert [d.code for d in diagnostics if d.line == 2] == ["joint-limit", "singular"]

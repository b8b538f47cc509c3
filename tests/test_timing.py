"""Time (REFERENCE §7): TCP speed by arc length with ramps, joint speed limits, synchronised joint moves, holds,
and the same times from both strategies."""

from __future__ import annotations

import functools
import tracemalloc
import warnings
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from conftest import ROBOT, plan_program

from virbot_tui.core import PlanParameters, TaughtPoint, plan, plan_stream
from virbot_tui.core.language import parse_program
from virbot_tui.core.planning import Samples, Trapezoid, joint_trapezoid, steps
from virbot_tui.core.planning.laws import PathLaw
from virbot_tui.core.planning.profiles import Scratch, interval_times
from virbot_tui.core.planning.steps import STEP_BLOCK, STEPS, StepsAhead, StepsAsNeeded
from virbot_tui.core.planning.timing import _BLOCK, Clock

MAX_SPEED = np.array(ROBOT.max_joint_speed)
MAX_ACCELERATION = np.array(ROBOT.max_joint_acceleration)
# An arm whose joints' accelerations never bind: the TCP's own law, alone
STRONG = ROBOT.with_limits(max_joint_acceleration=(1e6,) * 5)

POINTS = {
    # a straight line across the front of the arm, far from the base axis and from the edge of the reach
    "A": TaughtPoint("A", xyz=(380.0, -100.0, 350.0), pitch=-30.0),
    "B": TaughtPoint("B", xyz=(380.0, 100.0, 350.0), pitch=-30.0),
    # a line that passes 100 mm from the base axis
    "NEAR_RIGHT": TaughtPoint("NEAR_RIGHT", xyz=(100.0, -250.0, 400.0), pitch=-90.0),
    "NEAR_LEFT": TaughtPoint("NEAR_LEFT", xyz=(100.0, 250.0, 400.0), pitch=-90.0),
    # control points of a GS, 10, 60, 15 and 80 mm apart
    "G1": TaughtPoint("G1", xyz=(350.0, -80.0, 300.0), pitch=-90.0),
    "G2": TaughtPoint("G2", xyz=(350.0, -70.0, 300.0), pitch=-90.0),
    "G3": TaughtPoint("G3", xyz=(370.0, -13.0, 300.0), pitch=-90.0),
    "G4": TaughtPoint("G4", xyz=(375.0, 1.0, 300.0), pitch=-90.0),
    "G5": TaughtPoint("G5", xyz=(360.0, 80.0, 300.0), pitch=-90.0),
}


def planned(program: str, robot=ROBOT, **params):
    return plan_program(program, POINTS, robot=robot, **params)


def rows_of(samples: Samples, statement: int) -> np.ndarray:
    """The statement's rows, with the row before them (where its first move starts)."""
    rows = np.flatnonzero(samples.statement == statement)
    return np.r_[rows[0] - 1, rows]


def tcp_speeds(samples: Samples, rows: np.ndarray) -> np.ndarray:
    """(len(rows)-1,) mm/s between consecutive rows: the finite differences of the output."""
    steps = np.linalg.norm(np.diff(samples.pose[rows, :3], axis=0), axis=1)
    return steps / np.diff(samples.t[rows])


def joint_speed_ratios(samples: Samples) -> np.ndarray:
    """(N-1, 5) each joint's finite-difference speed over its maximum, between consecutive samples."""
    dt = np.diff(samples.t)
    moving = dt > 0
    ratios = np.zeros((len(dt), 5))
    ratios[moving] = np.abs(np.diff(samples.joints, axis=0))[moving] / dt[moving, None] / MAX_SPEED
    return ratios


def codes(result) -> list[str]:
    return [d.code for d in result.diagnostics]


def second_statement(program: str, robot=ROBOT, **params) -> tuple[Samples, np.ndarray, np.ndarray]:
    """The samples of a clean plan, the rows of its second statement (see rows_of) and the TCP's speeds."""
    result = planned(program, robot, **params)
    assert result.ok and "speed-limited" not in codes(result), result.diagnostics
    rows = rows_of(result.samples, 1)
    return result.samples, rows, tcp_speeds(result.samples, rows)


def test_a_straight_gp_at_50_mm_s_runs_at_50_mm_s_and_takes_l_over_v_plus_v_over_a():
    s, rows, speeds = second_statement("GP A;\nGP B;", STRONG, granularity=100, speed=50.0, acceleration=500.0)
    assert speeds[len(speeds) // 2] == pytest.approx(50.0, rel=0.02)
    length = float(np.linalg.norm(s.pose[rows[-1], :3] - s.pose[rows[0], :3]))
    assert s.t[rows[-1]] - s.t[rows[0]] == pytest.approx(length / 50.0 + 50.0 / 500.0, rel=0.03)


def test_a_gs_through_unevenly_spaced_points_keeps_its_speed_along_the_curve():
    s, rows, speeds = second_statement("GP UP G1;\nGS UP G1 G2 G3 G4 G5;", STRONG, granularity=40, speed=40.0)
    travelled = np.cumsum(np.linalg.norm(np.diff(s.pose[rows, :3], axis=0), axis=1))
    ramp = 40.0**2 / (2 * 500.0)
    away_from_the_ends = (travelled > 2 * ramp) & (travelled < travelled[-1] - 2 * ramp)
    assert away_from_the_ends.sum() > 0.8 * len(speeds)
    np.testing.assert_allclose(speeds[away_from_the_ends], 40.0, rtol=0.03)
    # timing by u would not: the samples of the 10 mm segment are six times closer than the 60 mm one's
    steps = np.diff(travelled)
    assert steps.max() > 4 * steps.min()


def test_a_line_100_mm_from_the_base_axis_slows_the_tcp_just_enough_for_the_base():
    result = planned("SPEED 20;\nGP UP NEAR_RIGHT;\nSPEED 100;\nGP UP NEAR_LEFT;", granularity=400, acceleration=500.0)
    assert result.ok, result.diagnostics
    s = result.samples
    ratios = joint_speed_ratios(s)
    assert ratios.max() <= 1 + 1e-9  # no joint above its maximum, anywhere
    line = rows_of(s, 3)
    assert ratios[line[1:] - 1, 0].max() >= 0.95  # the base at its limit where the line passes the axis
    (warning,) = [d for d in result.diagnostics if d.code == "speed-limited"]
    assert warning.severity == "warning" and warning.line == 4
    # statement, place, joint and the speed reached, in the words of REFERENCE §7
    assert "on the GP line to NEAR_LEFT at u = 0.50" in warning.message
    assert "joint 1 (base) holds it, its speed binds" in warning.message
    assert "of its maximum 20.05°/s (0.35 rad/s)" in warning.message
    # the TCP slows to the base's 0.35 rad/s at 100 mm from its axis: 35 mm/s
    assert "the TCP slows to 35.0 mm/s of the 100 mm/s asked" in warning.message
    speeds = tcp_speeds(s, line)
    assert speeds[len(speeds) // 2] == pytest.approx(100.0 * 0.35, rel=0.01)


def test_home_is_a_synchronised_joint_move_that_takes_the_slowest_joints_time():
    result = planned("GP A;\nHOME;", granularity=50, joint_speed=50.0)
    s = result.samples
    rows = rows_of(s, 1)
    start, end = s.joints[rows[0]], s.joints[rows[-1]]
    moving = np.abs(end - start) > 1.0
    progress = (s.joints[rows][:, moving] - start[moving]) / (end - start)[moving]
    np.testing.assert_allclose(progress, np.broadcast_to(progress[:, :1], progress.shape), atol=1e-9)
    # all joints start and stop together, each within half its maximum speed
    speeds = np.abs(np.diff(s.joints[rows], axis=0)) / np.diff(s.t[rows])[:, None]
    assert (speeds <= 0.5 * MAX_SPEED + 1e-9).all()
    alone = [
        Trapezoid(abs(float(end[j] - start[j])), 0.5 * MAX_SPEED[j], ROBOT.max_joint_acceleration[j]).duration
        for j in range(5)
    ]
    slowest = int(np.argmax(alone))
    delta = np.abs(end - start)
    # the slowest joint is the one with least speed and acceleration per degree to go: the move takes its time
    assert slowest == np.argmin(MAX_SPEED / np.maximum(delta, 1e-12))
    assert slowest == np.argmin(np.array(ROBOT.max_joint_acceleration) / np.maximum(delta, 1e-12))
    assert s.t[rows[-1]] - s.t[rows[0]] == pytest.approx(max(alone), rel=1e-9)


def test_the_speed_statement_and_the_speed_parameter_agree():
    by_statement = planned("SPEED 40;\nGP A;\nGP B;", granularity=30)
    by_parameter = planned("GP A;\nGP B;", granularity=30, speed=40.0)
    np.testing.assert_array_equal(by_statement.samples.t, by_parameter.samples.t)
    assert by_statement.duration > planned("GP A;\nGP B;", granularity=30).duration


def test_wait_and_the_gripper_add_their_times_exactly():
    s = planned("GP A;\nCLOSE;\nWAIT 1.25;\nOPEN;\nWAIT 0;", granularity=20).samples
    end = int(np.flatnonzero(s.statement == 0)[-1])
    assert list(s.statement[end + 1 :]) == [1, 2, 3, 4]
    assert s.t[end + 1] == s.t[end] + 0.5
    assert s.t[end + 2] == s.t[end + 1] + 1.25
    assert s.t[end + 3] == s.t[end + 2] + 0.5
    assert s.t[end + 4] == s.t[end + 3]
    np.testing.assert_array_equal(s.pose[end + 1 :], np.broadcast_to(s.pose[end], (4, 5)))


def test_time_starts_at_zero_and_never_goes_back():
    s = planned("GP A;\nGS UP G1 G2 G3 G4 G5;\nOPEN;\nHOME;", granularity=25).samples
    assert s.t[0] == 0.0 and (np.diff(s.t) >= 0).all()


@pytest.mark.parametrize(
    ("program", "column", "words"),
    [
        ("SPEED 0;", 7, ["SPEED 0", "the speed must be a number from 0.1 to 600 mm/s"]),
        ("SPEED 601;", 7, ["SPEED 601"]),
        ("GP A;\nWAIT -2;", 6, ["WAIT -2", "from 0 to 3600 s"]),
        ("SPEED fast;", 7, ["SPEED needs a TCP speed in mm/s, got 'fast'"]),
    ],
)
def test_bad_speed_and_wait_values_are_errors_at_the_value(program, column, words):
    _, diagnostics = parse_program(program)
    (error,) = diagnostics
    assert error.is_error and error.line == program.count("\n") + 1 and error.column == column
    assert error.code == ("syntax" if "fast" in program else "invalid-parameter")
    for word in words:
        assert word in error.message


@pytest.mark.parametrize(
    "params",
    [
        dict(speed=0.1, acceleration=1.0, joint_speed=0.1),
        dict(speed=600.0, acceleration=20_000.0, joint_speed=100.0),
        dict(speed=0.1, acceleration=20_000.0),
        dict(speed=600.0, acceleration=1.0),
    ],
)
def test_the_extreme_parameters_give_finite_times_and_no_numpy_warning(params):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        s = planned("GP A;\nWAIT 3600;\nGS UP G1 G2 G3 G4 G5;\nHOME;", granularity=3, **params).samples
    assert np.isfinite(s.t).all() and (np.diff(s.t) >= 0).all() and s.t[-1] >= 3600


def test_stronger_joints_make_the_same_program_faster():
    program = "SPEED 20;\nGP UP NEAR_RIGHT;\nSPEED 100;\nGP UP NEAR_LEFT;\nHOME;"
    default = planned(program, granularity=100)
    stronger = planned(program, ROBOT.with_limits(max_joint_speed=(60.0, 60.0, 60.0, 160.0, 200.0)), granularity=100)
    assert stronger.duration < default.duration
    assert "speed-limited" in codes(default) and "speed-limited" not in codes(stronger)


@pytest.mark.parametrize("chunk", [1, 7, 1000, 65_536])
def test_two_pass_and_fused_give_bit_identical_times(chunk):
    program = (
        "SPEED 20;\nGP UP NEAR_RIGHT;\nSPEED 100;\nGP UP NEAR_LEFT;\nCLOSE;\nWAIT 0.2;\nGS UP G1 G2 G3 G4 G5;\nHOME;"
    )
    statements, _ = parse_program(program, known_points=POINTS.keys())
    two_pass = plan(statements, POINTS, PlanParameters(granularity=37))
    fused = plan(statements, POINTS, PlanParameters(granularity=37, strategy="fused"), chunk=chunk)
    np.testing.assert_array_equal(two_pass.samples.t, fused.samples.t)
    assert two_pass.diagnostics == fused.diagnostics


def test_the_fused_clock_holds_back_only_the_look_ahead_and_memory_stays_bounded():
    there_and_back = " ".join(["G1 G2 G3 G4 G5 G4 G3 G2"] * 10) + " G1"
    statements, _ = parse_program(f"GP UP G1;\nGS UP {there_and_back};", known_points=POINTS.keys())
    params = PlanParameters(granularity=5_000, strategy="fused")
    stream = plan_stream(statements, POINTS, params, chunk=16_384)
    assert stream.total > 400_000
    tracemalloc.start()
    seen = 0
    waiting = []
    for chunk in stream:
        seen += len(chunk)
        waiting.append(stream.timekeeper.clock.waiting)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert seen == stream.total and stream.duration > 0
    # the look-ahead, 2·speed² of the distance in slowing down (2a·d summed: 20 mm at the TCP's own 500 mm/s²,
    # longer where the joints' accelerations slow it down less), spans a few of the path's 80 segments, however
    # long it is
    assert max(waiting) <= 3 * 5_000 < stream.total / 25
    # two-pass would hold over 100 bytes a sample (40 MB here); the stream holds a few chunks
    assert peak < 15 * 2**20, peak


def test_timing_a_long_path_in_one_feed_keeps_its_work_arrays_a_block_long():
    # the rows waiting for their look-ahead share the block with the next rows: the window never grows
    there_and_back = " ".join(["G1 G2 G3 G4 G5 G4 G3 G2"] * 6) + " G1"
    statements, _ = parse_program(f"GP UP G1;\nGS UP {there_and_back};", known_points=POINTS.keys())
    params = PlanParameters(granularity=5_000)
    result = plan(statements, POINTS, params)
    stream = plan_stream(statements, POINTS, params)
    body = result.samples.view(1, len(result.samples))
    assert len(body) > 2 * _BLOCK
    stream.timekeeper.feed(body)
    assert stream.timekeeper.take(body) == len(body)
    assert stream.timekeeper.clock._window.capacity == _BLOCK


def test_a_plan_of_short_moves_gives_its_clock_work_arrays_as_short_as_its_longest_path_move():
    # a block's arrays for a plan of 200 samples cost more to allocate than its timing
    statements, _ = parse_program("GP UP G1;\nGS UP G1 G2 G3;\nGP G4;", known_points=POINTS.keys())
    params = PlanParameters(granularity=50)
    result = plan(statements, POINTS, params)
    stream = plan_stream(statements, POINTS, params)
    clock = stream.timekeeper.clock
    longest = max(count for law, count in zip(clock.laws, clock.counts, strict=True) if isinstance(law, PathLaw))
    assert clock._window.capacity == longest + 1 < _BLOCK
    body = result.samples.view(1, len(result.samples))
    planned = body.t.copy()
    body.t[:] = np.nan
    stream.timekeeper.feed(body)
    assert stream.timekeeper.take(body) == len(body)
    np.testing.assert_array_equal(body.t, planned)


def test_a_clock_fed_row_by_row_gives_the_bits_of_one_fed_at_once():
    n = 300
    u = np.arange(1, n + 1) / n
    start, end = np.array([100.0, -250.0, 400.0, -90.0, 0.0]), np.array([100.0, 250.0, 400.0, -90.0, 0.0])
    pose = start + u[:, None] * (end - start)
    joints = ROBOT.ik(pose).joints
    times = []
    for step in (1, 13, n):
        clock = Clock([PathLaw(100.0, 200.0)], [n], start, ROBOT.ik(start).joints[0], 1 / MAX_SPEED, MAX_ACCELERATION)
        t = np.full(n, np.nan)
        for a in range(0, n, step):
            clock.feed(pose[a : a + step], joints[a : a + step], t[a : a + step])
        assert sum(part.count for part in clock.take()) == n
        times.append(t)
    np.testing.assert_array_equal(times[0], times[1])
    np.testing.assert_array_equal(times[0], times[2])


def _line_rows(start: np.ndarray, end: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    pose = start + (np.arange(1, n + 1) / n)[:, None] * (end - start)
    return pose, ROBOT.ik(pose).joints


def _clock_from(start: np.ndarray, n: int) -> Clock:
    return Clock([PathLaw(100.0, 200.0)], [n], start, ROBOT.ik(start).joints[0], 1 / MAX_SPEED, MAX_ACCELERATION)


def test_clocks_fed_in_turn_in_one_thread_give_the_bits_of_each_fed_alone():
    # the clocks of a thread share its kernels' work arrays: nothing in them may outlive a call
    n = 20_000
    lines = [
        (np.array([100.0, -250.0, 400.0, -90.0, 0.0]), np.array([100.0, 250.0, 400.0, -90.0, 0.0])),
        (np.array([380.0, 0.0, 350.0, -30.0, 0.0]), np.array([200.0, 300.0, 200.0, -60.0, 90.0])),
    ]
    rows = [_line_rows(start, end, n) for start, end in lines]
    alone = []
    for (start, _), (pose, joints) in zip(lines, rows, strict=True):
        t = np.full(n, np.nan)
        _clock_from(start, n).feed(pose, joints, t)
        alone.append(t)
    clocks = [_clock_from(start, n) for start, _ in lines]
    in_turn = [np.full(n, np.nan) for _ in lines]
    for a in range(0, n, 7_001):
        for clock, (pose, joints), t in zip(clocks, rows, in_turn, strict=True):
            clock.feed(pose[a : a + 7_001], joints[a : a + 7_001], t[a : a + 7_001])
    for t, t_alone in zip(in_turn, alone, strict=True):
        np.testing.assert_array_equal(t, t_alone)


def test_a_work_array_taken_again_is_the_same_memory_until_its_name_needs_a_larger_one():
    scratch = Scratch()
    first = scratch.take("a", (3, 4))
    assert scratch.take("a", (3, 4)) is first  # timed again with the same sizes: the view as it was
    larger = scratch.take("a", (5, 4))
    again = scratch.take("a", (3, 4))
    assert np.shares_memory(again, larger) and not np.shares_memory(again, first)
    single = scratch.take("a", (3, 4), np.float32)
    assert single.dtype == np.float32 and single.shape == (3, 4)
    assert scratch.take("a", (3, 4)).dtype == float


def test_plans_on_two_threads_at_once_give_the_bits_of_one_plan_alone():
    # each thread has its own work arrays
    statements, _ = parse_program("GS UP G1 G2 G3 G4 G5 G4 G3 G2 G1;", known_points=POINTS.keys())
    params = PlanParameters(granularity=3_000)
    alone = plan(statements, POINTS, params).samples.t
    with ThreadPoolExecutor(2) as pool:
        both = list(pool.map(lambda _: plan(statements, POINTS, params).samples.t, range(4)))
    for t in both:
        np.testing.assert_array_equal(t, alone)


def test_a_single_interval_from_rest_to_rest_takes_the_trapezoids_time():
    # granularity 1: one interval, at rest at both ends
    result = planned("GP A;\nGP B;", STRONG, granularity=1, speed=50.0, acceleration=500.0)
    s = result.samples
    assert s.t[-1] - s.t[-2] == pytest.approx(Trapezoid(200.0, 50.0, 500.0).duration, rel=1e-12)
    assert Trapezoid(200.0, 50.0, 500.0).duration == pytest.approx(200.0 / 50.0 + 50.0 / 500.0)


def test_a_trapezoid_too_short_to_reach_its_speed_is_a_triangle_and_time_at_inverts_it():
    triangle = Trapezoid(1.0, 10.0, 4.0)
    assert triangle.peak == pytest.approx(2.0) and triangle.duration == pytest.approx(1.0)
    t = triangle.time_at(np.array([0.0, 0.125, 0.5, 0.875, 1.0]))
    np.testing.assert_allclose(t, [0.0, 0.25, 0.5, 0.75, 1.0])
    synchronised = joint_trapezoid(np.array([10.0, 0, 0, 0, 0]), MAX_SPEED, np.array([57.0] * 5), 100.0)
    assert synchronised.duration == pytest.approx(Trapezoid(10.0, MAX_SPEED[0], 57.0).duration)


def test_joint_velocities_are_zero_at_rest_and_within_the_limits():
    s = planned("SPEED 20;\nGP UP NEAR_RIGHT;\nSPEED 100;\nGP UP NEAR_LEFT;\nOPEN;\nHOME;", granularity=80).samples
    velocities = s.joint_velocities()
    assert velocities.shape == (len(s), 5)
    ends = [0, *(np.flatnonzero(np.diff(s.statement)) + 0).tolist(), len(s) - 1]
    np.testing.assert_array_equal(velocities[ends], 0.0)
    assert (np.abs(velocities) <= MAX_SPEED * (1 + 1e-9)).all()
    assert (np.abs(velocities[:, 0]) >= 0.95 * MAX_SPEED[0]).any()


def test_a_gp_that_only_turns_the_gripper_is_timed_as_a_joint_move():
    points = {
        "HERE": TaughtPoint("HERE", xyz=(380.0, 0.0, 350.0), pitch=-30.0, roll=0.0),
        "TURNED": TaughtPoint("TURNED", xyz=(380.0, 0.0, 350.0), pitch=-60.0, roll=90.0),
    }
    statements, _ = parse_program("GP HERE;\nGP TURNED;", known_points=points.keys())
    s = plan(statements, points, PlanParameters(granularity=40, joint_speed=50.0)).samples
    rows = rows_of(s, 1)
    np.testing.assert_allclose(s.pose[rows, :3], np.broadcast_to(s.pose[rows[0], :3], (len(rows), 3)), atol=1e-9)
    speeds = np.abs(np.diff(s.joints[rows], axis=0)) / np.diff(s.t[rows])[:, None]
    assert s.t[rows[-1]] - s.t[rows[0]] > 1.0  # the roll alone turns 90° at half its 103°/s
    assert (speeds <= 0.5 * MAX_SPEED * 1.01).all()  # at joint_speed percent, as its 64 samples measured
    assert (speeds / MAX_SPEED).max() >= 0.45  # the slowest joint for its turn near its share


def timed_in_steps(
    laws: list[PathLaw], counts: list[int], start: np.ndarray, pose: np.ndarray, joints: np.ndarray, step: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A clock's times of ``pose``, ``joints`` fed ``step`` rows at a time from ``start``: ``t``, the rows
    its joints hold back (counted from the first row) and the TCP's speeds there."""
    clock = Clock(laws, counts, start, ROBOT.ik(start).joints[0], 1 / MAX_SPEED, MAX_ACCELERATION)
    t = np.full(len(pose), np.nan)
    for a in range(0, len(pose), step):
        clock.feed(pose[a : a + step], joints[a : a + step], t[a : a + step])
    parts = clock.take()
    offsets = np.cumsum([0] + [part.count for part in parts[:-1]])
    limited = np.concatenate([offset + part.limited for offset, part in zip(offsets, parts, strict=True)])
    return t, limited, np.concatenate([part.speed for part in parts])


def test_a_clock_fed_blocks_at_once_gives_the_bits_and_the_limited_rows_of_one_fed_a_block_at_a_time():
    # 2.5 blocks of a line past the base axis: fed at once, each block's times are summed alongside the next
    # block's arc length; fed a block's rows at a time, alone
    n = 5 * _BLOCK // 2
    u = np.arange(1, n + 1) / n
    start, end = np.array([100.0, -250.0, 400.0, -90.0, 0.0]), np.array([100.0, 250.0, 400.0, -90.0, 0.0])
    pose = start + u[:, None] * (end - start)
    joints = ROBOT.ik(pose).joints
    law = [PathLaw(100.0, 500.0)], [n], start
    t, limited, speed = timed_in_steps(*law, pose, joints, n)
    t_alone, limited_alone, speed_alone = timed_in_steps(*law, pose, joints, _BLOCK // 3)
    np.testing.assert_array_equal(t, t_alone)
    assert len(limited) > 0 and np.diff(t).min() > 0
    np.testing.assert_array_equal(limited, limited_alone)
    np.testing.assert_array_equal(speed, speed_alone)


def test_path_moves_of_several_lengths_timed_together_give_the_bits_of_each_streamed_alone():
    # fed at once, the three moves are padded to the longest and timed in one call; fed 7 rows at a time, each
    # is streamed through the window on its own
    corners = [
        np.array([100.0, -250.0, 400.0, -90.0, 0.0]),
        np.array([100.0, 250.0, 400.0, -90.0, 0.0]),
        np.array([380.0, 0.0, 350.0, -30.0, 0.0]),
    ]
    counts = [30, 90, 61]
    pose = np.concatenate(
        [
            start + (np.arange(1, count + 1) / count)[:, None] * (end - start)
            for start, end, count in zip(corners, corners[1:] + corners[:1], counts, strict=True)
        ]
    )
    joints = ROBOT.ik(pose).joints
    laws = [PathLaw(100.0, 500.0)] * 3, counts, corners[0]
    t, limited, speed = timed_in_steps(*laws, pose, joints, len(pose))
    t_streamed, limited_streamed, speed_streamed = timed_in_steps(*laws, pose, joints, 7)
    assert np.isfinite(t).all() and len(limited) > 0
    np.testing.assert_array_equal(t, t_streamed)
    np.testing.assert_array_equal(limited, limited_streamed)
    np.testing.assert_array_equal(speed, speed_streamed)


def test_a_long_two_pass_plan_gives_the_bits_of_a_fused_one():
    # over 200 000 rows, whose IK runs on every core, in blocks other than the fused chunks
    program = "SPEED 20;\nGP UP NEAR_RIGHT;\nSPEED 100;\nGP UP NEAR_LEFT;\nOPEN;\nGP UP NEAR_RIGHT;"
    statements, _ = parse_program(program, known_points=POINTS.keys())
    two_pass = plan(statements, POINTS, PlanParameters(granularity=80_000))
    fused = plan(statements, POINTS, PlanParameters(granularity=80_000, strategy="fused"), chunk=50_000)
    assert len(two_pass.samples) > 200_000
    np.testing.assert_array_equal(two_pass.samples.t, fused.samples.t)
    assert two_pass.diagnostics == fused.diagnostics
    assert [d.code for d in two_pass.diagnostics] == ["speed-limited", "speed-limited"]


# The thread a long feed's steps are computed on (the planner's pool, but on a machine of one core).
POOL = ThreadPoolExecutor(max_workers=1, thread_name_prefix="test-steps")


def _steps_of(kind, pose, joints, seconds_per_degree, requests):
    steps = kind(pose, joints, pose[0] - 1.0, joints[0] + 2.0, seconds_per_degree)
    out = np.empty((STEPS, len(pose)))
    try:
        for a, b in requests:
            steps.fill(out[:, a:b], a)
    finally:
        steps.close()
    return out


def test_steps_computed_ahead_on_another_thread_have_the_bits_of_steps_computed_as_needed():
    # a feed of 3.4 blocks, asked for in pieces that straddle the blocks the thread computes
    n = 17 * STEP_BLOCK // 5
    rng = np.random.default_rng(7)
    pose, joints = rng.normal(size=(2, 5, n)) * 100.0
    pose, joints = pose.T, joints.T  # column-major, as a plan's
    edges = [0, 1, 1000, STEP_BLOCK - 3, STEP_BLOCK + 5, 2 * STEP_BLOCK, 3 * STEP_BLOCK - 1, n]
    requests = list(zip(edges, edges[1:], strict=False))
    as_needed = _steps_of(StepsAsNeeded, pose, joints, 1 / MAX_SPEED, requests)
    ahead = _steps_of(functools.partial(StepsAhead, POOL), pose, joints, 1 / MAX_SPEED, requests)
    np.testing.assert_array_equal(as_needed, ahead)
    # row 0's step is from the row before the feed; the others from the row before each
    assert ahead[0][0] == pytest.approx(np.sqrt(3.0)) and ahead[1][0] == pytest.approx((2.0 / MAX_SPEED).max())
    np.testing.assert_allclose(ahead[0][1:], np.linalg.norm(np.diff(pose[:, :3], axis=0), axis=1), rtol=1e-12)
    np.testing.assert_array_equal(ahead[2:, 1:], np.diff(joints, axis=0).T)  # each joint's turn, signed


def test_a_feed_that_fails_stops_its_steps_thread_and_the_threads_error_reaches_the_clock(monkeypatch):
    n = 3 * STEP_BLOCK
    pose, joints = np.zeros((n, 5)), np.zeros((n, 5))
    early = StepsAhead(POOL, pose, joints, pose[0], joints[0], 1 / MAX_SPEED)
    early.fill(np.empty((STEPS, 10)), 0)
    early.close()  # before the thread is done: it stops, rather than wait for a reader that has gone
    assert early._future.done()
    computed = steps._fill

    def fill_but_the_second_block(out, pose_t, joints_t, seconds_per_degree, a, scratch):
        if a >= STEP_BLOCK:
            raise MemoryError("no room for the second block")
        computed(out, pose_t, joints_t, seconds_per_degree, a, scratch)

    monkeypatch.setattr(steps, "_fill", fill_but_the_second_block)
    failing = StepsAhead(POOL, pose, joints, pose[0], joints[0], 1 / MAX_SPEED)
    failing.fill(np.empty((STEPS, 10)), 0)
    with pytest.raises(MemoryError, match="second block"):
        failing.fill(np.empty((STEPS, 10)), STEP_BLOCK + 10)
    with pytest.raises(MemoryError):
        failing.close()
    monkeypatch.undo()
    clock = Clock([PathLaw(100.0, 500.0)], [n - 1], pose[0], joints[0], 1 / MAX_SPEED, MAX_ACCELERATION)
    with pytest.raises(ValueError, match="1 rows more than the moves have"):
        clock.feed(pose, joints, np.empty(n))


def test_a_long_feed_has_its_steps_computed_ahead_where_a_second_core_is_and_in_line_where_not(monkeypatch):
    from virbot_tui.core import parallel

    n = steps.AHEAD_ABOVE + 1
    rows = (np.zeros((n, 5)), np.zeros((n, 5)), np.zeros(5), np.zeros(5), 1 / MAX_SPEED)
    short = (np.zeros((n - 1, 5)), np.zeros((n - 1, 5)), *rows[2:])
    monkeypatch.setattr(parallel, "_CORES", 2)
    ahead = steps.steps_for(*rows)
    ahead.close()
    assert type(ahead) is StepsAhead and type(steps.steps_for(*short)) is StepsAsNeeded
    monkeypatch.setattr(parallel, "_CORES", 1)
    assert type(steps.steps_for(*rows)) is StepsAsNeeded


def test_an_interval_takes_the_time_of_the_fastest_ramp_cruise_and_ramp_between_its_speeds_or_its_joints():
    rng = np.random.default_rng(5)
    a, n = 400.0, 2000
    d = rng.uniform(0.0, 5.0, n)
    d[:50] = 0.0  # no length: at rest, no time but the joints'
    v0 = rng.uniform(0.0, 150.0, n)
    # an end speed the acceleration can reach from the start over the interval, either way
    v1 = np.sqrt(np.clip(v0**2 + rng.uniform(-2, 2, n) * a * d, 0.0, None))
    v1[:50] = v0[:50] = 0.0
    cap = np.maximum(np.maximum(v0, v1) * rng.uniform(1.0, 1.5, n), 1e-9)
    r = np.where(rng.random(n) < 0.2, rng.uniform(0.0, 0.2, n), 0.0)
    w = np.empty((2, n))
    w[0], w[1] = v0**2, v1**2
    times = np.empty(n)
    # each interval on its own (n = 1 each), as a list of independent moves
    interval_times(
        w.T, np.sqrt(w.T), cap[:, None] ** 2, d[:, None], r[:, None], a, a, times[:, None], np.empty((3, n, 1))
    )
    for k in range(n):  # the textbook trapezoid, one interval at a time
        peak = min(cap[k], np.sqrt((v0[k] ** 2 + v1[k] ** 2) / 2 + a * d[k]))
        cruise = max(d[k] - (2 * peak**2 - v0[k] ** 2 - v1[k] ** 2) / (2 * a), 0.0)
        expected = (2 * peak - v0[k] - v1[k]) / a + (cruise / peak if peak > 0 else 0.0)
        assert times[k] == pytest.approx(max(expected, r[k]), rel=1e-9, abs=1e-12), k

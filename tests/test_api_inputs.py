"""Bad input to the public API: a ValueError naming the argument, the value and its place, or a finite answer;
never a NaN, an OverflowError or TypeError, a dropped imaginary part or a numpy warning (issue 10 #9)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import warnings

import numpy as np
import pytest
from conftest import REPOSITORY, ROBOT
from hypothesis import given, settings
from hypothesis import strategies as st

from virbot_tui.core import RobotModel, catmull_rom, line, unwrap_degrees
from virbot_tui.core.robot import ER4PC_TABLE, DHRow

GOOD_POSE = [300.0, 50.0, 400.0, -30.0, 10.0]
GOOD_JOINTS = [10.0, 60.0, -60.0, -20.0, 5.0]

# Values no function of the arm accepts in an array, and what each must say about them.
NOT_NUMBERS = st.one_of(
    st.complex_numbers(allow_nan=False, allow_infinity=False).filter(lambda z: z.imag != 0),
    st.booleans(),
    st.none(),
    st.text(max_size=4),
    st.integers(min_value=2**1024, max_value=10**400) | st.integers(min_value=-(10**400), max_value=-(2**1024)),
)
NOT_FINITE = st.sampled_from([float("nan"), float("inf"), float("-inf")])
TOO_LARGE = st.floats(1.0000001e9, 1.7e308) | st.floats(-1.7e308, -1.0000001e9) | st.integers(10**10, 2**1023)
BAD_ELEMENT = st.one_of(NOT_NUMBERS, NOT_FINITE, TOO_LARGE)


def call_quietly(call):
    """Call with every warning an error: numpy's RuntimeWarning and ComplexWarning must not escape."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return call()


def assert_refused(call, name: str, where: str) -> str:
    with pytest.raises(ValueError) as info:
        call_quietly(call)
    message = str(info.value)
    assert name in message and where in message, message
    return message


def table_with(rows: int, good: list[float], row: int, column: int, value: object) -> list[list[object]]:
    table: list[list[object]] = [list(good) for _ in range(rows)]
    table[row][column] = value
    return table


@settings(max_examples=80, deadline=None)
@given(BAD_ELEMENT, st.integers(1, 4), st.data())
def test_a_bad_value_in_joints_or_poses_is_refused_at_its_row_and_column(value, rows, data):
    row, column = data.draw(st.integers(0, rows - 1)), data.draw(st.integers(0, 4))
    where = f"row {row}, column {column}"
    assert_refused(lambda: ROBOT.fk(table_with(rows, GOOD_JOINTS, row, column, value)), "joints", where)
    assert_refused(lambda: ROBOT.fk_frames(table_with(rows, GOOD_JOINTS, row, column, value)), "joints", where)
    assert_refused(lambda: ROBOT.ik(table_with(rows, GOOD_POSE, row, column, value)), "poses", where)


@pytest.mark.parametrize("order", ["C", "F"])
@pytest.mark.parametrize("value", [np.nan, -np.inf, 2e9])
def test_a_bad_value_deep_in_a_long_table_of_poses_is_refused_at_its_row_and_column(value, order):
    # the IK looks at the range a block at a time on both cores: the first bad value must still be the one named
    poses = np.tile(np.asarray(GOOD_POSE, dtype=float), (300_000, 1))
    poses[250_123, 3] = poses[290_000, 0] = value
    message = assert_refused(lambda: ROBOT.ik(np.asarray(poses, order=order)), "poses", "row 250123, column 3")
    assert ("finite" if not np.isfinite(value) else "1e9") in message


def test_the_message_names_the_offending_value():
    assert "1e+12" in assert_refused(lambda: ROBOT.ik([[0, 0, 0, 0, 1e12]]), "poses", "row 0, column 4")
    assert "(1+2j)" in assert_refused(lambda: ROBOT.fk([0, 0, 1 + 2j, 0, 0]), "joints", "index 2")
    assert "True" in assert_refused(lambda: ROBOT.fk([0.0, True, 0.0, 0.0, 0.0]), "joints", "index 1")
    assert "'12'" in assert_refused(lambda: ROBOT.ik([300.0, 0.0, "12", 0.0, 0.0]), "poses", "index 2")
    huge = assert_refused(lambda: ROBOT.fk([10**400, 0, 0, 0, 0]), "joints", "index 0")
    assert "401 digits" in huge and len(huge) < 200  # never the 401 digits themselves


@pytest.mark.parametrize(
    "array",
    [np.zeros((3, 5), dtype=complex), np.ones((2, 5), dtype=bool), np.array([["1"] * 5]), np.full((1, 5), None)],
    ids=["complex-with-zero-imaginary-part", "bool-array", "string-array", "object-array"],
)
def test_arrays_of_other_kinds_than_real_numbers_are_refused(array):
    assert_refused(lambda: ROBOT.fk(array), "joints", "")
    assert_refused(lambda: ROBOT.ik(array), "poses", "")


@settings(max_examples=40, deadline=None)
@given(st.lists(st.integers(0, 7), min_size=0, max_size=3).filter(lambda shape: shape[-1:] != [5] or len(shape) > 2))
def test_wrong_shapes_are_refused_with_the_shape(shape):
    array = np.zeros(shape)
    message = assert_refused(lambda: ROBOT.ik(array), "poses", "")
    assert str(tuple(shape)) in message or array.ndim == 1


def test_empty_tables_give_empty_answers():
    assert call_quietly(lambda: ROBOT.fk(np.empty((0, 5)))).shape == (0, 5)
    assert call_quietly(lambda: ROBOT.fk_frames(np.empty((0, 5)))).shape == (0, 6, 3)
    sol = call_quietly(lambda: ROBOT.ik(np.empty((0, 5))))
    assert sol.joints.shape == (0, 5) and len(sol) == 0


@settings(max_examples=60, deadline=None)
@given(st.floats(-1e9, 1e9), st.integers(0, 4), st.sampled_from(["up", "down"]))
def test_any_pose_value_within_range_gives_finite_joints_without_a_warning(value, column, elbow):
    pose = list(GOOD_POSE)
    pose[column] = value
    sol = call_quietly(lambda: ROBOT.ik([pose, [0.0, 0.0, value, 0.0, 0.0]], elbow=elbow))
    assert np.isfinite(sol.joints).all() and np.isfinite(sol.reach_distance).all()
    assert set(sol.status) <= {"ok", "out_of_reach", "joint_limit", "singular"}
    assert call_quietly(lambda: ROBOT.fk(np.array(pose))).shape == (5,)


@pytest.mark.parametrize(
    ("call", "words"),
    [
        (lambda: ROBOT.ik(GOOD_POSE, elbow=["up"]), ["elbow", "['up']"]),
        (lambda: ROBOT.ik(GOOD_POSE, seed_base=1 + 1j), ["seed_base", "(1+1j)"]),
        (lambda: ROBOT.ik(GOOD_POSE, seed_base=10**400), ["seed_base", "401 digits"]),
        (lambda: ROBOT.ik(GOOD_POSE, seed_base=float("nan")), ["seed_base", "nan"]),
        (lambda: ROBOT.ik(GOOD_POSE, out=[[0.0] * 5]), ["out", "[[0.0"]),
        (lambda: ROBOT.ik(GOOD_POSE, out=np.zeros((1, 5), dtype=np.float32)), ["out", "float32"]),
        (lambda: ROBOT.ik([GOOD_POSE]).describe(1), ["i", "0 to 0", "1"]),
        (lambda: ROBOT.ik([GOOD_POSE]).describe(2**70), ["i", "1180591620717411303424"]),
    ],
)
def test_bad_keyword_arguments_are_refused_by_name(call, words):
    with pytest.raises(ValueError) as info:
        call_quietly(call)
    for word in words:
        assert word in str(info.value)


@pytest.mark.parametrize(
    ("change", "words"),
    [
        (dict(limits_deg=((0, 1),) * 4), ["limits_deg", "shape (4, 2)"]),
        (dict(limits_deg=((10.0, -10.0),) * 5), ["joint 1", "low < high"]),
        (dict(home_joints_deg=(0, float("nan"), 0, 0, 0)), ["home_joints_deg", "nan", "index 1"]),
        (dict(dh=ER4PC_TABLE["dh"][:4] + (DHRow("roll", d=1e400, a=0.0, alpha=0.0),)), ["dh", "inf", "row 4"]),
        (
            dict(dh=ER4PC_TABLE["dh"][:1] + (DHRow("shoulder", d=0.0, a=0.0, alpha=0.0),) + ER4PC_TABLE["dh"][2:]),
            ["a2"],
        ),
    ],
)
def test_a_robot_table_with_bad_values_is_refused(change, words):
    table = {**ER4PC_TABLE, "home_joints_deg": (0.0, 90.0, 0.0, 0.0, 0.0), **change}
    with pytest.raises(ValueError) as info:
        call_quietly(lambda: RobotModel(**table))
    for word in words:
        assert word in str(info.value)


# -- curves --------------------------------------------------------------------------------------------------


@settings(max_examples=60, deadline=None)
@given(st.one_of(NOT_NUMBERS, NOT_FINITE), st.integers(2, 5), st.data())
def test_a_bad_control_point_is_refused_at_its_row_and_column(value, rows, data):
    row, column = data.draw(st.integers(0, rows - 1)), data.draw(st.integers(0, 2))
    points = table_with(rows, [1.0, 2.0, 3.0], row, column, value)
    assert_refused(lambda: catmull_rom(points, 4), "points", f"row {row}, column {column}")


@settings(max_examples=60, deadline=None)
@given(
    st.floats(-1.7e308, 1.7e308, allow_nan=False) | st.integers(-(2**1023), 2**1023),
    st.floats(-1e308, 1e308, allow_nan=False),
    st.integers(1, 5),
)
def test_huge_points_or_tension_give_a_finite_curve_or_a_value_error(value, tension, g):
    points = [[0.0, 1.0], [value, -1.0], [2.0, value], [3.0, 0.0]]
    try:
        samples = call_quietly(lambda: catmull_rom(points, g, tension))
    except ValueError as error:
        assert "points and tension" in str(error) and "float64" in str(error)
    else:
        assert np.isfinite(samples).all() and samples.shape == (3 * g + 1, 2)


@pytest.mark.parametrize(
    ("call", "words"),
    [
        (lambda: catmull_rom([[0.0], [1.0]], 4, 1 + 2j), ["tension", "(1+2j)"]),
        (lambda: catmull_rom([[0.0], [1.0]], 4, 10**400), ["tension", "401 digits"]),
        (lambda: catmull_rom([[0.0], [1.0]], 4, True), ["tension", "True"]),
        (lambda: catmull_rom([[0.0], [1.0]], 10**30), ["granularity", "1000000000000000000000000000000"]),
        (lambda: catmull_rom([[0.0], [1.0]], np.float64(3)), ["granularity", "3.0"]),
        (lambda: catmull_rom(np.empty((0, 3)), 4), ["points", "at least 2"]),
        (lambda: catmull_rom(np.empty((4, 0)), 4), ["points", "(4, 0)"]),
        (lambda: line([0.0, 1.0], [1.0], 3), ["start and end", "(2,)", "(1,)"]),
        (lambda: line([-1e308, 0.0], [1e308, 0.0], 3), ["too far apart", "index 0"]),
        (lambda: line([0.0, np.nan], [1.0, 1.0], 3), ["start", "nan", "index 1"]),
        (lambda: line([0.0, 1j], [1.0, 1.0], 3), ["start", "1j", "index 1"]),
        (lambda: line([], [], 3), ["start", "(0,)"]),
        (lambda: unwrap_degrees([0.0, 1e300]), ["angles", "1e+300", "index 1"]),
        (lambda: unwrap_degrees([[0.0, 1 + 1j]]), ["angles", "row 0, column 1"]),
        (lambda: unwrap_degrees(5.0), ["angles", "sequence"]),
        (lambda: unwrap_degrees([1.0, 2.0], axis=1), ["axis", "-1 to 0", "1"]),
        (lambda: unwrap_degrees([1.0, 2.0], axis=0.5), ["axis", "0.5"]),
    ],
)
def test_bad_curve_arguments_are_refused_by_name(call, words):
    with pytest.raises(ValueError) as info:
        call_quietly(call)
    for word in words:
        assert word in str(info.value), str(info.value)


def test_curves_of_empty_sequences_are_empty():
    assert call_quietly(lambda: unwrap_degrees(np.empty(0))).shape == (0,)
    assert call_quietly(lambda: unwrap_degrees(np.empty((0, 2)))).shape == (0, 2)


# -- the planner's path: no checks, but a status for every pose --------------------------------------------


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.tuples(st.integers(0, 39), st.integers(0, 4), NOT_FINITE | TOO_LARGE.map(float)), max_size=6),
    st.booleans(),
)
def test_the_planners_ik_answers_a_pose_that_is_not_a_finite_number_out_of_reach(bad, elbow_up):
    rng = np.random.default_rng(7)
    joints = rng.uniform(ROBOT.limits[:, 0] / 2, ROBOT.limits[:, 1] / 2, (40, 5))
    poses = np.asfortranarray(ROBOT.fk(joints))
    clean = ROBOT.ik(poses, elbow="up" if elbow_up else "down")
    for row, column, value in bad:
        poses[row, column] = value
    out = np.empty((5, 40)).T
    sol = call_quietly(lambda: ROBOT.solve_trusted(poses, elbow_up, 0.0, out))
    broken = sorted({row for row, _, _ in bad})
    assert np.isfinite(sol.joints).all()
    assert (sol.status[broken] == "out_of_reach").all() and np.isinf(sol.reach_distance[broken]).all()
    assert all(re.search("not a finite number within ±1e9", sol.describe(i)) for i in broken)
    fine = np.setdiff1d(np.arange(40), broken)
    np.testing.assert_array_equal(sol.code[fine], clean.code[fine])
    np.testing.assert_array_equal(sol.joints[fine], clean.joints[fine])


# -- the command line on extreme but valid workspace values: no warning reaches stderr -----------------------

EXTREME_WORKSPACE = """version = 1
robot = "er4pc"
program = \"\"\"
GS FREE P1 P2 P3 P4;
GP FRONT P5;
GS UP P1 P6 P5 P2;
\"\"\"

[parameters]
tension = 10
granularity = 200

[points]
P1 = { xyz = [1000000.0, -1000000.0, 1000000.0], pitch = 1000000.0, roll = -1000000.0 }
P2 = { xyz = [-1000000.0, 1000000.0, -1000000.0], pitch = -1000000.0, roll = 1000000.0 }
P3 = { xyz = [0.0, 0.0, 0.0], pitch = 0.0, roll = 0.0 }
P4 = { xyz = [0.0, 0.0, 1e-300], pitch = 1e-300, roll = 5e-324 }
P5 = { joints = [1000000.0, -1000000.0, 1000000.0, -1000000.0, 1000000.0] }
P6 = { xyz = [1e-320, 300.0, 300.0], pitch = 0.0, roll = 0.0 }
"""


@pytest.mark.parametrize("command", [["check"], ["run", "--strategy", "fused"], ["run"], ["plot", "--width", "90"]])
def test_extreme_workspace_values_give_diagnostics_and_no_numpy_warning(tmp_path, command):
    (tmp_path / "extreme.toml").write_text(EXTREME_WORKSPACE)
    name, *options = command
    result = subprocess.run(
        [sys.executable, "-m", "virbot_tui", name, "extreme.toml", *options],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env={**os.environ, "PYTHONPATH": str(REPOSITORY), "PYTHONWARNINGS": "error"},
        timeout=120,
    )
    assert result.returncode == 1, result.stderr
    assert "Warning" not in result.stderr and "internal error" not in result.stderr
    assert "error[unreachable-point]" in result.stderr + result.stdout


def test_masked_arrays_are_refused_rather_than_computed_at_their_hidden_values():
    hidden = np.ma.masked_array([GOOD_JOINTS, [1e20, 0, 0, 0, 0]], mask=[[False] * 5, [True] * 5])
    message = assert_refused(lambda: ROBOT.fk(hidden), "joints", "the first at row 1, column 0")
    assert "masked array" in message
    assert_refused(lambda: ROBOT.ik(np.ma.masked_array(GOOD_POSE)), "poses", "not a masked array")
    points = np.ma.masked_array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]], mask=[[0, 0], [0, 1], [0, 0]])
    assert_refused(lambda: catmull_rom(points, 10, 0.5), "points", "the first at row 1, column 1")

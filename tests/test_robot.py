"""The arm: forward kinematics from the DH table, analytic IK, statuses (REFERENCE §1)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROBOT
from hypothesis import given, settings
from hypothesis import strategies as st

from virbot_tui.core import RobotModel
from virbot_tui.core.robot import ER4PC_TABLE, DHRow, wrap_degrees


def dh_matrix(theta: float, d: float, a: float, alpha: float) -> np.ndarray:
    """Rz(θ)·Tz(d)·Tx(a)·Rx(α), written out as four separate matrices."""
    ct, st_, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    rz = np.array([[ct, -st_, 0, 0], [st_, ct, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    tz = np.eye(4)
    tz[2, 3] = d
    tx = np.eye(4)
    tx[0, 3] = a
    rx = np.array([[1, 0, 0, 0], [0, ca, -sa, 0], [0, sa, ca, 0], [0, 0, 0, 1]])
    return rz @ tz @ tx @ rx


def random_joints(rng: np.random.Generator, n: int) -> np.ndarray:
    return rng.uniform(ROBOT.limits[:, 0], ROBOT.limits[:, 1], (n, 5))


def test_fk_equals_the_product_of_the_dh_matrices():
    rng = np.random.default_rng(1)
    joints = random_joints(rng, 200)
    poses = ROBOT.fk(joints)
    for q, pose in zip(joints, poses, strict=True):
        h = np.eye(4)
        for row, angle in zip(ROBOT.dh, q, strict=True):
            h = h @ dh_matrix(np.radians(angle + row.theta_offset), row.d, row.a, np.radians(row.alpha))
        np.testing.assert_allclose(pose[:3], h[:3, 3], atol=1e-9)
        # pitch is θ2 + θ3 + θ4 wrapped; roll is θ5
        assert pose[3] == pytest.approx(float(wrap_degrees(q[1] + q[2] + q[3])), abs=1e-9)
        assert pose[4] == q[4]


def product_fk(robot: RobotModel, joints: np.ndarray) -> np.ndarray:
    """``(N, 5)`` poses from the product of the table's DH matrices, written out: the definition of FK."""
    poses = []
    for q in joints:
        h = np.eye(4)
        for row, angle in zip(robot.dh, q, strict=True):
            h = h @ dh_matrix(np.radians(angle + row.theta_offset), row.d, row.a, np.radians(row.alpha))
        base = np.radians(q[0])
        radial = h[0, 2] * np.cos(base) + h[1, 2] * np.sin(base)
        poses.append([*h[:3, 3], np.degrees(np.arctan2(h[2, 2], radial)), q[4]])
    return np.array(poses)


OTHER_TABLES = {
    # mirrored axes, offsets on every pitch joint, links offset along the pitch axes
    "offsets": (
        DHRow("base", d=300.0, a=20.0, alpha=-90.0),
        DHRow("shoulder", d=15.0, a=200.0, alpha=0.0, theta_offset=10.0),
        DHRow("elbow", d=-4.0, a=180.0, alpha=0.0, theta_offset=-20.0),
        DHRow("pitch", d=7.0, a=0.0, alpha=90.0, theta_offset=90.0),
        DHRow("roll", d=120.0, a=0.0, alpha=0.0, theta_offset=30.0),
    ),
    "tool the other way": (
        DHRow("base", d=300.0, a=20.0, alpha=90.0),
        DHRow("shoulder", d=0.0, a=200.0, alpha=0.0),
        DHRow("elbow", d=0.0, a=180.0, alpha=0.0, theta_offset=5.0),
        DHRow("pitch", d=0.0, a=0.0, alpha=-90.0),
        DHRow("roll", d=120.0, a=0.0, alpha=0.0),
    ),
    # not of the family (a twisted forearm): the DH matrices themselves
    "twisted": (
        DHRow("base", d=349.0, a=16.0, alpha=90.0),
        DHRow("shoulder", d=0.0, a=221.0, alpha=0.0),
        DHRow("elbow", d=0.0, a=221.0, alpha=30.0),
        DHRow("pitch", d=0.0, a=0.0, alpha=90.0, theta_offset=90.0),
        DHRow("roll", d=145.125, a=0.0, alpha=0.0),
    ),
}


@pytest.mark.parametrize("name", [*OTHER_TABLES, "er4pc"])
def test_fk_of_any_5r_table_is_the_product_of_its_dh_matrices(name):
    robot = RobotModel(**{**ER4PC_TABLE, "dh": OTHER_TABLES.get(name, ER4PC_TABLE["dh"])}, home_joints_deg=(0.0,) * 5)
    assert (robot.chain is None) == (name == "twisted")  # the family's closed form, or the matrices
    joints = random_joints(np.random.default_rng(4), 300)
    poses, expected = robot.fk(joints), product_fk(robot, joints)
    np.testing.assert_allclose(poses[:, :3], expected[:, :3], atol=1e-9)
    assert np.abs(wrap_degrees(poses[:, 3] - expected[:, 3])).max() < 1e-9
    assert ((poses[:, 3] > -180.0) & (poses[:, 3] <= 180.0)).all()
    np.testing.assert_array_equal(poses[:, 4], joints[:, 4])


def test_check_values_of_the_reference():
    np.testing.assert_allclose(ROBOT.fk(np.zeros(5)), [603.125, 0, 349, 0, 0], atol=1e-9)
    np.testing.assert_allclose(ROBOT.fk([0, 90, 0, 0, 0])[:3], [16, 0, 936.125], atol=1e-9)
    np.testing.assert_allclose(ROBOT.home_pose, [169.3, 0, 504.328, -63.5477, 0], atol=1e-9)
    np.testing.assert_allclose(ROBOT.home_joints[:4], [0, 120.22, -94.96, -88.80], atol=0.01)


def test_fk_frames_end_at_the_tcp_and_start_on_the_floor():
    joints = random_joints(np.random.default_rng(2), 50)
    frames = ROBOT.fk_frames(joints)
    assert frames.shape == (50, 6, 3)
    np.testing.assert_allclose(frames[:, -1], ROBOT.fk(joints)[:, :3], atol=1e-9)
    np.testing.assert_allclose(frames[:, 0], 0.0)
    np.testing.assert_allclose(frames[:, 1, 2], 349.0)  # the shoulder sits d1 above the floor
    assert ROBOT.fk_frames(joints[0]).shape == (6, 3)


reachable_joints = st.tuples(
    st.floats(-155, 155), st.floats(-35, 130), st.floats(-130, 130), st.floats(-130, 130), st.floats(-570, 570)
)


@settings(max_examples=300, deadline=None)
@given(reachable_joints)
def test_ik_inverts_fk_for_reachable_poses_with_both_elbows(q):
    joints = np.array(q)
    pose = ROBOT.fk(joints)
    elbow = "up" if joints[2] <= 0 else "down"
    x, y = pose[0], pose[1]
    # Poses behind the base axis or on it are another arm configuration; the round trip holds in front of it.
    radial = x * np.cos(np.radians(joints[0])) + y * np.sin(np.radians(joints[0]))
    if radial < 1.0:
        return
    sol = ROBOT.ik(pose, elbow=elbow)
    if not sol.ok[0]:
        return  # the other elbow's solution may lie outside the limits
    back = ROBOT.fk(sol.joints[0])
    np.testing.assert_allclose(back[:3], pose[:3], atol=1e-6)
    assert abs(float(wrap_degrees(back[3] - pose[3]))) < 1e-6
    assert abs(back[4] - pose[4]) < 1e-6
    # Joints themselves are ill-conditioned where the arm is stretched straight (a square root's slope).
    np.testing.assert_allclose(sol.joints[0], joints, atol=1e-4)


def test_ik_round_trip_over_a_million_random_poses_is_exact_where_ok():
    rng = np.random.default_rng(3)
    joints = random_joints(rng, 200_000)
    poses = ROBOT.fk(joints)
    for elbow in ("up", "down"):
        sol = ROBOT.ik(poses, elbow=elbow)
        assert sol.ok.mean() > 0.3
        back = ROBOT.fk(sol.joints[sol.ok])
        np.testing.assert_allclose(back[:, :3], poses[sol.ok, :3], atol=1e-6)
        assert np.abs(wrap_degrees(back[:, 3] - poses[sol.ok, 3])).max() < 1e-6
        assert np.isfinite(sol.joints).all()


def test_the_two_elbows_reach_the_same_pose_differently():
    pose = np.array([300.0, 50.0, 400.0, -30.0, 10.0])
    up, down = ROBOT.ik(pose, elbow="up"), ROBOT.ik(pose, elbow="down")
    assert up.ok[0] and down.ok[0]
    assert up.joints[0, 2] < 0 < down.joints[0, 2]
    np.testing.assert_allclose(ROBOT.fk(up.joints[0]), ROBOT.fk(down.joints[0]), atol=1e-9)


def test_a_pose_beyond_reach_is_out_of_reach_with_the_distance():
    # Wrist centre 500 mm straight out from the shoulder: 58 mm more than the two links together.
    pose = np.array([16 + 500 + 145.125, 0, 349, 0, 0])
    sol = ROBOT.ik(pose)
    assert sol.status[0] == "out_of_reach"
    assert sol.reach_distance[0] == pytest.approx(500 - 442, abs=1e-9)
    assert "58.0 mm too far" in sol.describe(0)
    assert np.isfinite(sol.joints).all()


def test_a_pose_inside_the_inner_hole_is_out_of_reach():
    table = dict(ER4PC_TABLE)
    dh = list(table["dh"])
    dh[2] = DHRow("elbow", d=0.0, a=121.0, alpha=0.0)  # a forearm shorter than the upper arm leaves a hole
    robot = RobotModel(**{**table, "dh": tuple(dh)}, home_joints_deg=(0, 90, 0, 0, 0))
    pose = np.array([16 + 50 + 145.125, 0, 349, 0, 0])  # wrist centre 50 mm from the shoulder, hole is 100 mm
    sol = robot.ik(pose)
    assert sol.status[0] == "out_of_reach"
    assert sol.too_close[0]
    assert sol.reach_distance[0] == pytest.approx(50, abs=1e-9)
    assert "too close" in sol.describe(0)


@pytest.mark.parametrize(
    ("joints", "joint"),
    [
        ((160, 60, -60, -30, 0), 0),
        ((0, 140, -150, 0, 0), 1),
        ((0, 20, -140, 60, 0), 2),
        ((0, 60, -20, -140, 0), 3),
    ],
)
def test_a_pose_over_each_joint_limit_names_the_joint(joints, joint):
    q = np.array(joints, dtype=float)
    pose = ROBOT.fk(np.clip(q, -1000, 1000))
    sol = ROBOT.ik(pose, elbow="up" if q[2] <= 0 else "down")
    assert sol.status[0] == "joint_limit"
    assert sol.limit_joint[0] == joint
    assert f"joint {joint + 1}" in sol.describe(0)


def test_a_pose_on_the_base_axis_is_singular_and_keeps_the_previous_base_angle():
    poses = np.array([[250.0, 250.0, 400.0, -90.0, 0.0], [0.3, 0.2, 675.0, -30.0, 0.0], [0.0, 0.0, 680.0, -30.0, 0.0]])
    sol = ROBOT.ik(poses)
    assert list(sol.status) == ["ok", "singular", "singular"]
    np.testing.assert_allclose(sol.joints[1:, 0], 45.0)
    assert ROBOT.ik(poses[2], seed_base=-30.0).joints[0, 0] == pytest.approx(-30.0)
    assert "base axis" in sol.describe(1)


def test_wrist_angles_are_shifted_by_whole_turns_into_their_limits():
    pose = np.array([350.0, 0.0, 300.0, -45.0, -400.0])
    sol = ROBOT.ik(pose)
    assert sol.ok[0] and sol.joints[0, 4] == pytest.approx(-400.0)
    sol = ROBOT.ik(np.array([350.0, 0.0, 300.0, -45.0, 700.0]))  # 700 is over +570: 340 is the same roll
    assert sol.ok[0] and sol.joints[0, 4] == pytest.approx(340.0)
    # The pitch joint has a 260° range: a wrist angle of 230° is the same as -130°.
    pose = ROBOT.fk(np.array([0.0, 60.0, -60.0, -130.0, 0.0]))
    pose[3] += 360.0
    sol = ROBOT.ik(pose)
    assert sol.ok[0] and sol.joints[0, 3] == pytest.approx(-130.0)


def test_the_roll_has_more_than_a_turn_of_range_so_it_never_hits_its_limit():
    rolls = np.linspace(-2000, 2000, 101)
    poses = np.tile([350.0, 0.0, 300.0, -45.0, 0.0], (101, 1))
    poses[:, 4] = rolls
    sol = ROBOT.ik(poses)
    assert sol.ok.all()
    assert np.abs(sol.joints[:, 4]).max() <= 570
    np.testing.assert_allclose(np.mod(sol.joints[:, 4] - rolls, 360.0) % 360.0, 0.0, atol=1e-9)


@pytest.mark.parametrize(
    ("call", "words"),
    [
        (lambda: ROBOT.fk(np.zeros((3, 4))), ["joints", "(3, 4)"]),
        (lambda: ROBOT.fk([0, 0, np.nan, 0, 0]), ["joints", "nan"]),
        (lambda: ROBOT.ik([0, 0, np.inf, 0, 0]), ["poses", "inf"]),
        (lambda: ROBOT.ik(np.zeros((2, 5)), elbow="sideways"), ["elbow", "sideways"]),
        (lambda: ROBOT.ik(np.zeros((2, 2, 5))), ["poses", "(2, 2, 5)"]),
        (lambda: ROBOT.fk("abc"), ["joints"]),
    ],
)
def test_bad_input_raises_value_error_naming_argument_and_value(call, words):
    with pytest.raises(ValueError) as info:
        call()
    for word in words:
        assert word in str(info.value)


def test_ik_of_any_split_of_the_poses_gives_the_same_bits():
    rng = np.random.default_rng(11)
    poses = ROBOT.fk(random_joints(rng, 70_000))
    poses[::7, 3] = -90.0  # runs of one pitch and of many, on and off the base axis
    poses[30_000:40_000, 3] = 0.0
    poses[100:110, :2] = 0.2
    whole = ROBOT.ik(poses)
    for cut in (1, 4_097, 33_333, 69_999):
        parts = [ROBOT.ik(poses[:cut]), ROBOT.ik(poses[cut:], seed_base=ROBOT.ik(poses[:cut]).joints[-1, 0])]
        joints = np.concatenate([part.joints for part in parts])
        codes = np.concatenate([part.code for part in parts])
        # the base angle held on the base axis depends on the pose before: compare everything else exactly
        np.testing.assert_array_equal(codes, whole.code)
        np.testing.assert_array_equal(joints[100:110, 1:], whole.joints[100:110, 1:])
        np.testing.assert_array_equal(
            np.delete(joints, range(100, 110), axis=0), np.delete(whole.joints, range(100, 110), axis=0)
        )


def test_ik_writes_any_layout_of_out_and_reads_any_layout_of_poses():
    rng = np.random.default_rng(12)
    poses = ROBOT.fk(random_joints(rng, 500))
    expected = ROBOT.ik(poses).joints
    assert expected.flags.c_contiguous
    for layout in (poses, np.asfortranarray(poses), np.repeat(poses, 2, axis=0)[::2]):
        for out in (np.empty((500, 5)), np.empty((5, 500)).T, np.empty((500, 10))[:, ::2]):
            sol = ROBOT.ik(layout, out=out)
            assert sol.joints is out
            np.testing.assert_array_equal(out, expected)

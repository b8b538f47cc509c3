"""Collisions (REFERENCE §9): the distance kernels and the arm's contacts against brute-force references, and the
planner's `collision` errors at control points and along the path, in both strategies."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from conftest import PROGRAMS, ROBOT, plan_program
from hypothesis import given, settings
from hypothesis import strategies as st

from virbot_tui.core import TaughtPoint, catmull_rom
from virbot_tui.core.check import check_file
from virbot_tui.core.collision import BASE, LINK_NAMES, TABLE, Obstacle, World
from virbot_tui.core.geometry import segment_axis_distance, segment_box_distance_squared
from virbot_tui.core.planning import COLLISION, check_control_points
from virbot_tui.core.statements import Approach
from virbot_tui.tui.state.run_controller import failure_reason, first_failure

MODEL = ROBOT.collision
# Samples along a segment for the brute-force references: the nearest of them is at most half a step of the
# segment (0.06 mm for the longest link) farther than the segment itself.
STEPS = np.linspace(0.0, 1.0, 2001)
ARM_STEPS = np.linspace(0.0, 1.0, 801)  # the arm's links: the nearest point within 0.14 mm of the link's

seeds = st.integers(min_value=0, max_value=2**32 - 1)


def along(a: np.ndarray, b: np.ndarray, steps: np.ndarray = STEPS) -> np.ndarray:
    """``(N, 3)`` segments -> ``(N, steps, 3)`` points along each."""
    return a[:, None, :] + steps[None, :, None] * (b - a)[:, None, :]


def point_box_distance(points: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    outside = np.maximum(np.maximum(low - points, points - high), 0.0)
    return np.sqrt((outside**2).sum(axis=-1))


def random_boxes(rng: np.random.Generator, count: int, near: np.ndarray) -> list[Obstacle]:
    """Boxes about some of the ``(n, 3)`` points ``near``, where the arm passes."""
    centres = near[rng.integers(0, len(near), count)] + rng.uniform(-100, 100, (count, 3))
    sizes = rng.uniform(10, 120, (count, 3))
    return [
        Obstacle(f"box{i}", tuple(c - s / 2), tuple(c + s / 2))
        for i, (c, s) in enumerate(zip(centres, sizes, strict=True))
    ]


# -- the distance kernels ---------------------------------------------------------------------------------


@settings(max_examples=40, deadline=None)
@given(seeds)
def test_segment_box_distance_matches_a_brute_force_reference(seed: int) -> None:
    rng = np.random.default_rng(seed)
    a, b = rng.uniform(-300, 300, (2, 50, 3))
    b[:5] = a[:5]  # some segments are single points
    b[5:10, 2] = a[5:10, 2]  # and some lie flat
    low = rng.uniform(-150, 50, 3)
    high = low + rng.uniform(1, 200, 3)
    exact = np.sqrt(segment_box_distance_squared(a, b, low, high))
    reference = point_box_distance(along(a, b), low, high).min(axis=1)
    slack = np.linalg.norm(b - a, axis=1) * (STEPS[1] / 2) + 1e-9
    assert (exact <= reference + 1e-9).all()
    assert (exact >= reference - slack).all()


@settings(max_examples=40, deadline=None)
@given(seeds)
def test_segment_distance_to_the_base_axis_matches_a_brute_force_reference(seed: int) -> None:
    rng = np.random.default_rng(seed)
    p, q = rng.uniform(-300, 400, (2, 50, 2))
    height = float(rng.uniform(10, 300))
    exact = segment_axis_distance(p, q, height)
    points = p[:, None, :] + STEPS[None, :, None] * (q - p)[:, None, :]
    reference = np.hypot(points[..., 0], points[..., 1] - np.clip(points[..., 1], 0, height)).min(axis=1)
    slack = np.linalg.norm(q - p, axis=1) * (STEPS[1] / 2) + 1e-9
    assert (exact <= reference + 1e-9).all()
    assert (exact >= reference - slack).all()


# -- the arm against the world ----------------------------------------------------------------------------


def brute_force_depth(joints: np.ndarray, boxes: list[Obstacle]) -> np.ndarray:
    """The deepest contact of each posture, from fk_frames and points along every capsule: ``(N,)`` mm."""
    frames = ROBOT.fk_frames(joints)
    shoulder, elbow, wrist, tcp = frames[:, 1], frames[:, 2], frames[:, 3], frames[:, 5]
    fingertips = tcp - MODEL.gripper_radius * (tcp - wrist) / ROBOT.d5
    links = ((shoulder, elbow), (elbow, wrist), (wrist, fingertips))
    top = MODEL.base_height - MODEL.base_radius
    deepest = np.full(len(joints), -np.inf)
    for link, ((a, b), radius) in enumerate(zip(links, MODEL.link_radii, strict=True)):
        points = along(a, b, ARM_STEPS)
        deepest = np.maximum(deepest, radius - points[..., 2].min(axis=1))  # the capsule against the table
        if link != 0:  # the forearm and the gripper against the base column
            axis = np.zeros_like(points)
            axis[..., 2] = np.clip(points[..., 2], 0, top)
            column = np.linalg.norm(points - axis, axis=-1).min(axis=1)
            deepest = np.maximum(deepest, MODEL.base_radius + radius - column)
        for box in boxes:
            distance = point_box_distance(points, np.array(box.low), np.array(box.high)).min(axis=1)
            deepest = np.maximum(deepest, radius - distance)
    return deepest


@settings(max_examples=15, deadline=None)
@given(seeds)
def test_the_arms_contacts_with_the_table_its_base_and_boxes_match_a_brute_force_reference(seed: int) -> None:
    rng = np.random.default_rng(seed)
    joints = rng.uniform(ROBOT.limits[:, 0], ROBOT.limits[:, 1], (150, 5))
    boxes = random_boxes(rng, 4, ROBOT.fk_frames(joints)[:, 2:].reshape(-1, 3))
    contacts = World(boxes).contacts(ROBOT, joints)
    depth = np.full(len(joints), -np.inf)
    depth[contacts.rows] = contacts.depth
    reference = brute_force_depth(joints, boxes)
    hit = reference > 1e-6
    assert set(np.flatnonzero(hit)) <= set(contacts.rows.tolist())
    # the reference's points lie up to half a step (0.14 mm) from the capsule axis's nearest point
    assert (depth[contacts.rows] >= reference[contacts.rows] - 1e-9).all()
    assert (depth[contacts.rows] <= reference[contacts.rows] + 0.14).all()
    assert hit.any()  # boxes where the arm passes: something is hit


@settings(max_examples=6, deadline=None)
@given(seeds)
def test_along_a_dense_smooth_path_the_screen_drops_no_contact(seed: int) -> None:
    # consecutive samples close together: the screen bounds groups of them tightly, which must stay safe
    rng = np.random.default_rng(seed)
    joints = catmull_rom(rng.uniform(ROBOT.limits[:, 0] * 0.8, ROBOT.limits[:, 1] * 0.8, (4, 5)), 150)
    poses = ROBOT.fk(joints)
    boxes = random_boxes(rng, 5, ROBOT.fk_frames(joints[::37])[:, 2:].reshape(-1, 3))
    contacts = World(boxes).contacts(ROBOT, joints, poses)
    reference = brute_force_depth(joints, boxes)
    assert set(np.flatnonzero(reference > 1e-6)) <= set(contacts.rows.tolist())
    assert (contacts.depth <= reference[contacts.rows] + 0.14).all()


def test_contacts_name_the_link_and_what_it_hits() -> None:
    world = World([Obstacle("jig", (350.0, -50.0, 0.0), (450.0, 50.0, 100.0))])
    poses = np.array(
        [
            [300.0, 0.0, -20.0, -90.0, 0.0],  # the fingertips 20 mm into the table
            [400.0, 0.0, 80.0, -90.0, 0.0],  # the fingertips 20 mm into the jig's top
            [90.0, 0.0, 150.0, -90.0, 0.0],  # the gripper against the base column
            [300.0, 0.0, 300.0, -90.0, 0.0],  # clear of everything
        ]
    )
    joints = ROBOT.ik(poses).joints
    contacts = world.contacts(ROBOT, joints, poses)
    assert contacts.rows.tolist() == [0, 1, 2]
    assert [LINK_NAMES[link] for link in contacts.link] == ["gripper"] * 3
    assert contacts.target.tolist() == [TABLE, 0, BASE]
    np.testing.assert_allclose(contacts.depth[:2], [20.0, 20.0], atol=1e-9)
    assert world.describe(contacts, 0) == "the gripper hits the table by 20.0 mm"
    assert world.describe(contacts, 1) == "the gripper hits box 'jig' by 20.0 mm"
    assert world.describe(contacts, 2).startswith("the gripper hits the arm's base by ")


# -- the planner ------------------------------------------------------------------------------------------

POINTS = {
    "ABOVE": TaughtPoint("ABOVE", xyz=(300.0, 0.0, 150.0), pitch=-90.0, roll=0.0),
    "BELOW": TaughtPoint("BELOW", xyz=(300.0, 0.0, -50.0), pitch=-90.0, roll=0.0),
    "LEFT": TaughtPoint("LEFT", xyz=(350.0, 150.0, 150.0), pitch=-90.0, roll=0.0),
    "RIGHT": TaughtPoint("RIGHT", xyz=(350.0, -150.0, 150.0), pitch=-90.0, roll=0.0),
}
POST = Obstacle("post", (320.0, -20.0, 0.0), (380.0, 20.0, 200.0))


def planned(program: str, world: World | None = None, **params):
    return plan_program(program, POINTS, world=world, granularity=20, **params)


def test_a_gp_to_a_reachable_pose_below_the_table_is_a_collision_at_its_line_naming_the_table() -> None:
    result = planned("GP UP ABOVE;\nGP UP BELOW;")
    assert ROBOT.ik(np.array([300.0, 0.0, -50.0, -90.0, 0.0])).ok[0]  # reachable: only the table is in the way
    (error,) = [d for d in result.diagnostics if d.is_error]
    assert (error.code, error.line, error.column) == ("collision", 2, 7)
    assert error.message == "BELOW is in collision with approach UP, elbow up: the gripper hits the table by 50.0 mm"
    (check,) = [c for c in result.control_points if c.ref.name == "BELOW"]
    assert (check.ok, check.status, check.reason) == (False, "collision", error.message)


def test_a_box_in_the_way_of_a_straight_line_is_a_collision_naming_the_box_where_it_starts() -> None:
    result = planned("GP UP LEFT;\nGP UP RIGHT;", world=World([POST]))
    assert all(check.ok for check in result.control_points)
    (error,) = [d for d in result.diagnostics if d.is_error]
    assert (error.code, error.line) == ("collision", 2)
    assert error.message.startswith("the gripper hits box 'post' by ")
    # the gripper (40 mm) first reaches the post (y 20 mm) at y 45 mm: u = 0.35, then 6 more samples to y -45
    assert error.message.endswith(
        " on the GP line to RIGHT at u = 0.35 (x 350.0, y 45.0, z 150.0 mm) (and 6 more samples of this statement)"
    )
    assert "box 'post'" in error.hint
    line = result.samples.line == 2
    np.testing.assert_array_equal(
        result.samples.u[line][result.samples.status[line] == COLLISION], np.arange(7, 14) / 20
    )


def test_without_the_box_the_same_line_is_clear() -> None:
    result = planned("GP UP LEFT;\nGP UP RIGHT;")
    assert result.ok and not (result.samples.status == COLLISION).any()


def test_two_pass_and_fused_agree_on_every_collision() -> None:
    world = World([POST])
    program = "GP UP LEFT;\nGP UP RIGHT;\nGP UP BELOW;\nGS UP ABOVE LEFT RIGHT ABOVE;"
    two_pass = planned(program, world=world)
    fused = planned(program, world=world, strategy="fused")
    np.testing.assert_array_equal(two_pass.samples.status, fused.samples.status)
    assert two_pass.diagnostics == fused.diagnostics
    assert (two_pass.samples.status == COLLISION).any()


def test_the_papers_fig_7_program_with_a_box_elsewhere_has_no_collision(tmp_path: Path) -> None:
    text = (PROGRAMS / "mixed.toml").read_text()
    behind = '\n[[obstacles]]\nname = "shelf"\nmin = [-400.0, -200.0, 0.0]\nmax = [-250.0, 200.0, 400.0]\n'
    path = tmp_path / "mixed.toml"
    path.write_text(text.replace("\n[parameters]", behind + "\n[parameters]", 1))
    result = check_file(path)
    assert result.workspace.obstacles == (Obstacle("shelf", (-400.0, -200.0, 0.0), (-250.0, 200.0, 400.0)),)
    assert result.diagnostics == []
    assert not (result.plan.samples.status == COLLISION).any()


def test_the_run_stops_at_the_first_colliding_sample_with_the_cores_reason() -> None:
    result = planned("GP UP LEFT;\nGP UP RIGHT;", world=World([POST]))
    index = first_failure(result.samples, 10.0)
    assert result.samples.status[index] == COLLISION and not (result.samples.status[:index] == COLLISION).any()
    assert failure_reason(result.samples, index, result.diagnostics).startswith("the gripper hits box 'post'")


def test_the_control_points_validation_gives_a_collision_its_reason() -> None:
    rows = check_control_points(["ABOVE", "BELOW"], POINTS, Approach.UP, "up", ROBOT)
    assert rows[0] == ("ABOVE", True, "reachable")
    assert rows[1][:2] == ("BELOW", False)
    assert rows[1][2].endswith("the gripper hits the table by 50.0 mm")


def test_an_arm_without_a_collision_model_hits_nothing() -> None:
    from dataclasses import replace

    bare = replace(ROBOT, collision=None)
    poses = np.array([[300.0, 0.0, -50.0, -90.0, 0.0]])
    assert len(World().contacts(bare, bare.ik(poses).joints, poses)) == 0


def test_a_link_nearly_parallel_to_a_box_face_is_measured_without_a_numpy_warning(tmp_path: Path) -> None:
    # the base at 1e-308°: each link's y extent is subnormal, and a face's crossing overflows to infinity
    (tmp_path / "w.toml").write_text(
        'version = 1\nprogram = "GP P1;"\n[points]\nP1 = { joints = [1e-308, 30, -60, -60, 0] }\n'
        '[[obstacles]]\nname = "box"\nmin = [250, -50, 250]\nmax = [300, 50, 300]\n'
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        result = check_file(tmp_path / "w.toml")
    assert [d.code for d in result.diagnostics if d.severity == "error"] == []
    a, b = np.array([[0.0, 0.0, 0.0]]), np.array([[10.0, 1e-308, 0.0]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        distance2 = segment_box_distance_squared(a, b, np.array([20.0, -50.0, -1.0]), np.array([30.0, 50.0, 1.0]))
    assert distance2 == pytest.approx([100.0])

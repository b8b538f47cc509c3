"""The joint convention of the ROS 2 export, checked against the scorbot_ros2 packages' URDF of the ER-4pc.

The chain below is copied from talos-rit/scorbot_ros2, scorbot_description/config/er_4pc_kinematics.yaml
(commit 27f4d5d903fb4d518c2f957cb93fc08b7669b449), which scorbot_description/urdf/scorbot_macro.xacro turns
into the URDF: each joint's origin (xyz in metres, rpy) in its parent link and its axis, then the fixed
tool0 frame on the flange. tool0 sits where the wrist's axes cross (the flange has no length in that model:
xyz 0 0 0), with its z axis out along the tool, so our TCP is tool0 moved by the gripper's length (our
d5, 145.125 mm) along its z axis.

The two models' lengths differ: the shoulder is 345.99 mm above the base there (349 here), 29 mm ahead of the
base axis (16 here), and the upper arm and forearm are 220 mm (221 here). So the two TCPs can be at most
3.01 + 13 + 1 + 1 = 18.01 mm apart, and that is the figure checked. A joint turning the other way, or zero
elsewhere, would put them hundreds of millimetres apart (the last test shows it).
"""

from __future__ import annotations

import numpy as np
import pytest
from export_helpers import PICK_PLACE, export, workspace
from ros2_goals import goal_files, points_of, single_document

from virbot_tui.core.robot import ER4PC

# joint: (xyz m, rpy rad, axis), base first; then tool0 on the flange.
URDF_CHAIN = (
    ((0.0, 0.0, 0.14833), (0.0, 0.0, 0.0), (0.0, 0.0, 1.0)),  # base_joint: base_link -> turret_link
    ((0.029, 0.0, 0.19766), (0.0, 0.0, 0.0), (0.0, -1.0, 0.0)),  # shoulder_joint -> upper_arm_link
    ((0.22, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, -1.0, 0.0)),  # elbow_joint -> forearm_link
    ((0.22, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, -1.0, 0.0)),  # wrist_pitch_joint -> wrist_link
    ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (1.0, 0.0, 0.0)),  # wrist_roll_joint -> flange_link
)
TOOL0 = ((0.0, 0.0, 0.0), (0.0, 1.5707963, 0.0))  # flange_link-tool0, fixed
LENGTHS_DIFFER_MM = abs(345.99 - 349.0) + abs(29.0 - 16.0) + abs(220.0 - 221.0) * 2


def rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues: the rotation by ``angle`` rad about the unit ``axis``."""
    x, y, z = axis
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """URDF's fixed-axis roll, pitch, yaw: Rz(yaw) Ry(pitch) Rx(roll)."""
    return rotation((0, 0, 1), yaw) @ rotation((0, 1, 0), pitch) @ rotation((1, 0, 0), roll)


def transform(xyz, rotation_matrix) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3] = rotation_matrix
    out[:3, 3] = xyz
    return out


def urdf_tool0(positions: np.ndarray, chain=URDF_CHAIN) -> np.ndarray:
    """The tool0 frame (4×4, mm) in base_link for the five joint positions (rad), as robot_state_publisher
    computes it: each joint's origin, then its rotation about its axis."""
    frame = np.eye(4)
    for (xyz, angles, axis), q in zip(chain, positions, strict=True):
        frame = frame @ transform(xyz, rpy(*angles)) @ transform((0, 0, 0), rotation(np.array(axis), q))
    frame = frame @ transform(*TOOL0[:1], rpy(*TOOL0[1]))
    frame[:3, 3] *= 1000.0
    return frame


def exported_positions(tmp_path, capsys, path) -> np.ndarray:
    out = tmp_path / f"{path.stem}.yaml"
    assert export(capsys, path, "--to", "ros2", "--out", out)[0] == 0
    return np.concatenate([points_of(single_document(goal))[1] for goal in goal_files(out)])


@pytest.fixture
def postures(tmp_path, capsys) -> np.ndarray:
    """Exported positions (rad): the pick and place (base, shoulder, elbow, pitch and roll all turn) and a
    curve in front whose roll turns from 0 to 90°."""
    curve = workspace(tmp_path, "GP P6;\nGP FRONT P1;\nGS FRONT P1 P2 P3 P4;\nHOME;\n")
    return np.concatenate(
        [exported_positions(tmp_path, capsys, PICK_PLACE), exported_positions(tmp_path, capsys, curve)]
    )


def test_our_tcp_is_the_urdf_tool_frame_within_the_length_difference_of_the_two_models(postures):
    robot = ER4PC()
    frames = np.array([urdf_tool0(q) for q in postures])
    urdf_tcp = frames[:, :3, 3] + robot.d5 * frames[:, :3, 2]
    ours = robot.fk(np.degrees(postures))[:, :3]
    distance = np.linalg.norm(urdf_tcp - ours, axis=1)
    assert distance.max() <= LENGTHS_DIFFER_MM
    assert np.ptp(postures, axis=0).min() > np.radians(5)  # every joint turned: each sign was tried


def test_the_gripper_points_and_rolls_the_same_way_in_both_models(postures):
    robot = ER4PC()
    ours = robot.frames(np.degrees(postures))[:, 5, :3, :3]
    theirs = np.array([urdf_tool0(q)[:3, :3] for q in postures])
    np.testing.assert_allclose(theirs[:, :, 2], ours[:, :, 2], atol=1e-6)  # the tool axis
    # the same roll: the fingers' frame differs by one fixed turn about the tool axis, whatever the posture
    relative = np.einsum("nji,njk->nik", ours, theirs)
    np.testing.assert_allclose(relative, np.broadcast_to(relative[0], relative.shape), atol=1e-6)
    assert np.ptp(postures[:, 4]) > np.radians(45)


@pytest.mark.parametrize("joint", range(5))
def test_a_joint_turning_the_other_way_would_not_pass(postures, joint):
    robot = ER4PC()
    flipped = [
        (xyz, angles, tuple(-a for a in axis)) if i == joint else (xyz, angles, axis)
        for i, (xyz, angles, axis) in enumerate(URDF_CHAIN)
    ]
    frames = np.array([urdf_tool0(q, flipped) for q in postures])
    ours = robot.frames(np.degrees(postures))[:, 5]
    tcp_apart = np.linalg.norm(frames[:, :3, 3] + robot.d5 * frames[:, :3, 2] - ours[:, :3, 3], axis=1)
    axes_apart = np.abs(np.einsum("nij,nij->n", frames[:, :3, :3], ours[:, :3, :3]) - 3)
    assert tcp_apart.max() > 2 * LENGTHS_DIFFER_MM or axes_apart.max() > 0.1

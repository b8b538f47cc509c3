"""The ROS 2 points' velocities chosen for the controller's spline (``core/exports/knot_velocities``): the
cubic between every two neighbouring points keeps within the joints' accelerations wherever a motion through
the points can, rests keep velocity 0, and where the estimate already fits nothing moves."""

from __future__ import annotations

import numpy as np

from virbot_tui.core.exports.knot_velocities import quadratic_velocities, spline_velocities

SPEED = np.full(5, 1000.0)  # deg/s: out of the way
ACCELERATION = np.array([10.0, 20.0, 30.0, 40.0, 50.0])  # deg/s²


def end_accelerations(times: np.ndarray, joints: np.ndarray, velocities: np.ndarray) -> np.ndarray:
    """``(K-1, 5)``: the larger of each cubic Hermite segment's two end accelerations (its largest)."""
    h = np.diff(times)[:, None]
    d = np.diff(joints, axis=0)
    first = (6 * d / h - 4 * velocities[:-1] - 2 * velocities[1:]) / h
    last = (-6 * d / h + 2 * velocities[:-1] + 4 * velocities[1:]) / h
    return np.maximum(np.abs(first), np.abs(last))


def ramp_up_and_down() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each joint from rest at its full acceleration, then braking at it to rest, sampled as the time law
    samples a move: long intervals beside the rests, short ones in between; the turn at a sample."""
    times = np.array([0.0, 0.4, 0.5, 0.55, 0.6, 0.7, 0.8, 0.9, 1.0, 1.05, 1.1, 1.2, 1.6])
    half = np.minimum(times, 1.6 - times)
    shape = np.where(times <= 0.8, half**2 / 2, 0.64 - half**2 / 2)  # 0.8² / 2 · 2 at the end
    joints = shape[:, None] * ACCELERATION
    rests = np.zeros(len(times), dtype=bool)
    rests[[0, -1]] = True
    return times, joints, rests


def test_beside_rests_the_chosen_velocities_keep_the_spline_within_the_accelerations_where_central_differences_do_not():
    times, joints, rests = ramp_up_and_down()
    central = np.zeros_like(joints)
    central[1:-1] = (joints[2:] - joints[:-2]) / (times[2:] - times[:-2])[:, None]
    assert (end_accelerations(times, joints, central) / ACCELERATION).max() > 1.3
    chosen = spline_velocities(times, joints, rests, SPEED, ACCELERATION)
    assert (end_accelerations(times, joints, chosen) <= ACCELERATION * (1 + 1e-7)).all()
    assert (chosen[rests] == 0).all()
    # a motion at the limits throughout: the only velocities that fit are its own
    exact = np.where(times <= 0.8, times, 1.6 - times)[:, None] * ACCELERATION
    np.testing.assert_allclose(chosen, exact, atol=1e-6 * ACCELERATION.max())


def test_where_the_estimate_fits_the_velocities_are_the_estimate_and_never_above_the_speeds():
    times, joints, rests = ramp_up_and_down()
    gentle = 0.5 * joints  # half the acceleration: the three-point estimate (twice the slope at rests) fits
    estimate = quadratic_velocities(times, gentle, rests)
    np.testing.assert_array_equal(spline_velocities(times, gentle, rests, SPEED, ACCELERATION), estimate)
    slow = np.full(5, 2.0)
    capped = spline_velocities(times, joints, rests, slow, ACCELERATION)
    assert (np.abs(capped) <= slow).all() and (capped[rests] == 0).all()


def test_a_rest_between_two_moves_keeps_velocity_0_and_both_moves_keep_within_the_accelerations():
    times, joints, rests = ramp_up_and_down()
    twice_times = np.concatenate([times, times[1:] + times[-1]])
    twice_joints = np.concatenate([joints, joints[1:] + joints[-1]])
    twice_rests = np.concatenate([rests, rests[1:]])
    chosen = spline_velocities(twice_times, twice_joints, twice_rests, SPEED, ACCELERATION)
    assert (chosen[twice_rests] == 0).all() and twice_rests[len(times) - 1]
    assert (end_accelerations(twice_times, twice_joints, chosen) <= ACCELERATION * (1 + 1e-7)).all()

"""A model of how scorbot_ros2 runs a FollowJointTrajectory goal on the ER-4pc, from its sources
(talos-rit/scorbot_ros2): ``joint_trajectory_controller`` updates at 100 Hz (controllers.yaml,
``update_rate``) and commands the position of its spline one period ahead (position command interface); the
controller in position mode (scorbot_esp_sim/src/controller_sim.cpp, ``stepJoints``) sets each joint's
velocity to 10 × (target − position) per second, clamped to the joint's maximum speed, and changes it by at
most the maximum acceleration × dt, at 1 ms ticks (er_4pc_calibration.yaml's limits).

A simulation needs its loop over ticks; everything else is over joints and goals at once."""

from __future__ import annotations

import numpy as np
from ros2_goals import ACCELERATION_LIMIT, SPEED_LIMIT, spline

UPDATE_PERIOD = 0.01  # s: the controller manager's 100 Hz
TICK = 0.001  # s: the ESP32's control loop
GAIN = 10.0  # 1/s: controller_sim.cpp's position mode
SETTLE = 1.0  # s run after a goal's end, the arm catching up with its last point


def execute(goals: list[tuple[np.ndarray, np.ndarray, np.ndarray]], record_every: int = 10) -> list[np.ndarray]:
    """The joints (rad) the arm goes through for each goal ``(times, positions, velocities)`` (s, rad, rad/s),
    each starting at rest on its first point, recorded every ``record_every`` ticks: ``(M, 5)`` per goal.

    The goals run side by side: ``(G, 5)`` arrays, one loop over the ticks of the longest."""
    ends = np.array([times[-1] for times, _, _ in goals])
    updates = int(np.ceil((ends.max() + SETTLE) / UPDATE_PERIOD))
    # every goal's commanded positions at every update, one period ahead (the last point once it is over)
    commanded = np.stack(
        [spline(times, q, v, (np.arange(updates) + 1) * UPDATE_PERIOD)[0] for times, q, v in goals], axis=1
    )  # (updates, G, 5)
    position = np.stack([q[0] for _, q, _ in goals])
    velocity = np.zeros_like(position)
    step = ACCELERATION_LIMIT * TICK
    ticks_per_update = round(UPDATE_PERIOD / TICK)
    recorded = []
    for update in range(updates):
        target = commanded[update]
        for tick in range(ticks_per_update):
            wanted = np.clip(GAIN * (target - position), -SPEED_LIMIT, SPEED_LIMIT)
            velocity += np.clip(wanted - velocity, -step, step)
            position += velocity * TICK
            if (update * ticks_per_update + tick) % record_every == 0:
                recorded.append(position.copy())
    trace = np.stack(recorded)  # (M, G, 5)
    rows = np.arange(len(trace)) * record_every * TICK
    return [trace[rows <= end + SETTLE, g] for g, end in enumerate(ends)]

"""Reading the ROS 2 export back as the controller takes it: the goal files of an export, their points, and
the cubic spline that ``joint_trajectory_controller`` interpolates between two points (positions and
velocities given), in radians."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import yaml

from virbot_tui.core.planning.samples import Samples
from virbot_tui.core.statements import Gripper, Statement

BUNDLED = ("demo.toml", "mixed.toml", "pick_place.toml", "deburr.toml")
GENTLE = "speed = 20.0\nacceleration = 40.0\njoint_speed = 20.0"  # [parameters] of a plan within every joint limit
# scorbot_ros2's ER-4pc controller (er_4pc_calibration.yaml: max_velocity_rad_s, max_accel_rad_s2)
SPEED_LIMIT = np.array([0.35, 0.45, 0.45, 1.4, 1.8])  # rad/s
ACCELERATION_LIMIT = np.array([1.0, 1.0, 1.0, 3.0, 3.0])  # rad/s²


def goal_files(out: Path) -> list[Path]:
    """The files an export to ``out`` wrote: ``out`` for one goal, ``out.1.yaml`` … for several."""
    numbered = sorted(out.parent.glob(f"{out.stem}.*{out.suffix}"), key=lambda p: int(p.suffixes[-2][1:]))
    return numbered or [out]


def single_document(path: Path) -> dict:
    """The one YAML document of a goal file (as ``"$(cat FILE)"`` hands it to ``ros2 action send_goal``)."""
    text = path.read_text(encoding="utf-8")
    assert len(list(yaml.compose_all(text))) == 1, f"{path.name} is not one YAML document"
    document = yaml.safe_load(text)
    assert list(document) == ["trajectory"], document
    return document


def points_of(document: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``times`` ``(K,)`` s, ``positions`` and ``velocities`` ``(K, 5)`` rad and rad/s of a goal."""
    points = document["trajectory"]["points"]
    times = np.array([p["time_from_start"]["sec"] + p["time_from_start"]["nanosec"] / 1e9 for p in points])
    return times, np.array([p["positions"] for p in points]), np.array([p["velocities"] for p in points])


def spline(times: np.ndarray, positions: np.ndarray, velocities: np.ndarray, at: np.ndarray):
    """The controller's piecewise cubic Hermite spline at the times ``at`` ``(M,)``, clamped to the goal:
    positions, velocities and accelerations ``(M, 5)``."""
    at = np.clip(at, times[0], times[-1])
    k = np.clip(np.searchsorted(times, at, side="right") - 1, 0, len(times) - 2)
    span = (times[k + 1] - times[k])[:, None]
    s = (at - times[k])[:, None] / span
    p0, p1 = positions[k], positions[k + 1]
    m0, m1 = velocities[k] * span, velocities[k + 1] * span
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
    position = h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1
    rate = ((6 * s**2 - 6 * s) * (p0 - p1) + (3 * s**2 - 4 * s + 1) * m0 + (3 * s**2 - 2 * s) * m1) / span
    acceleration = ((12 * s - 6) * (p0 - p1) + (6 * s - 4) * m0 + (6 * s - 2) * m1) / span**2
    return position, rate, acceleration


def stretch_starts(samples: Samples, statements: Sequence[Statement]) -> list[float]:
    """When each stretch between gripper commands starts (s): the program's start, then each OPEN and CLOSE."""
    grips = [i for i, s in enumerate(samples.statement.tolist()) if s >= 0 and isinstance(statements[s], Gripper)]
    return [0.0, *samples.t[grips].tolist()]


def dense_times(times: np.ndarray, per_segment: int = 200) -> np.ndarray:
    """``per_segment`` equal steps across every segment between two points, both ends included."""
    steps = np.linspace(0.0, 1.0, per_segment + 1)
    return (times[:-1, None] + np.diff(times)[:, None] * steps).reshape(-1)


def distance_to_path(points: np.ndarray, path: np.ndarray, block: int = 512) -> np.ndarray:
    """``(M,)`` mm: how far each of ``points`` ``(M, 3)`` lies from the polyline ``path`` ``(S, 3)``."""
    a, b = path[:-1], path[1:]
    chord = b - a
    length2 = np.maximum((chord * chord).sum(axis=1), 1e-300)
    found = []
    for first in range(0, len(points), block):
        p = points[first : first + block, None, :]
        share = np.clip(((p - a) * chord).sum(axis=2) / length2, 0.0, 1.0)
        found.append(np.linalg.norm(p - (a + share[..., None] * chord), axis=2).min(axis=1))
    return np.concatenate(found)

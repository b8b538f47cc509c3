"""What a braille plot shows, and how a view projects it: the scene (path, control points, arm, ghost
grippers, TCP, obstacles, table) with its shapes checked, its bounding box, and the mapping from millimetres
to the dots and cells of one view (:mod:`plot` draws it). Pure numpy: no rich, no Textual.

The scale is one mm per dot on both axes: a braille cell has 2 × 4 dots and a terminal cell is about twice
as tall as it is wide, so the dots are close to square and shapes keep their proportions.

Units: millimetres for every coordinate; pitch in degrees.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

VIEWS = ("top", "front", "side")

# view -> (horizontal axis index, vertical axis index); vertical grows upward on screen
VIEW_AXES = {"top": (0, 1), "front": (0, 2), "side": (1, 2)}
AXIS_NAMES = "xyz"


def _as_points(value: object, name: str) -> np.ndarray:
    points = np.asarray(value, dtype=float)
    if points.size == 0:
        return points.reshape(0, 3)
    if points.ndim != 2 or points.shape[1] != 3:
        raise ValueError(f"{name} must have shape (N, 3) in mm, got {points.shape}")
    return points


def _as_point_pairs(value: object, name: str, count: str) -> np.ndarray:
    """``(count, 2, 3)`` mm: two points a row (a ghost's ends, a box's lowest and highest corners)."""
    pairs = np.asarray(value, dtype=float)
    if pairs.size == 0:
        return pairs.reshape(0, 2, 3)
    if pairs.ndim != 3 or pairs.shape[1:] != (2, 3):
        raise ValueError(f"{name} must have shape ({count}, 2, 3) in mm, got {pairs.shape}")
    return pairs


@dataclass
class Scene:
    """What a plot shows. Coordinates in mm; non-finite rows are skipped (a NaN row breaks a polyline).

    path:           (N, 3) the sampled TCP path, drawn as a polyline; may be empty.
    control_points: (M, 3) drawn as one-cell markers.
    control_ok:     (M,) bool, green when True, red when False; None means all reachable.
    arm:            (K, 3) joint positions from the base to the TCP (stick figure), or None.
    ghosts:         (G, 2, 3) start and end of each ghost-gripper stroke (see ``ghost_strokes``), or None.
    tcp:            (3,) the current TCP, or None.
    labels:         M names drawn right of their control point where the cells are free, or None.
    obstacles:      (B, 2, 3) boxes, each [[x, y, z min], [x, y, z max]], outlined in every view, or None.
    table:          draw the table top (z = 0) as a line in the front and side views.
    gripper:        with ``arm``: its jaws at the TCP, open (True) or closed (False); None draws none.
    taught:         (T, 3) taught points, drawn as one-cell markers under the control points.
    taught_labels:  T names drawn beside the taught points where the cells are free, or None.
    """

    path: np.ndarray = field(default_factory=lambda: np.empty((0, 3)))
    control_points: np.ndarray = field(default_factory=lambda: np.empty((0, 3)))
    control_ok: np.ndarray | None = None
    arm: np.ndarray | None = None
    ghosts: np.ndarray | None = None
    tcp: np.ndarray | None = None
    labels: Sequence[str] | None = None
    obstacles: np.ndarray | None = None
    table: bool = False
    gripper: bool | None = None
    taught: np.ndarray = field(default_factory=lambda: np.empty((0, 3)))
    taught_labels: Sequence[str] | None = None

    def __post_init__(self) -> None:
        self.path = _as_points(self.path, "path")
        self.taught = _as_points(self.taught, "taught")
        if self.taught_labels is not None and len(self.taught_labels) != len(self.taught):
            raise ValueError(
                f"taught_labels must name the {len(self.taught)} taught points, got {len(self.taught_labels)}"
            )
        self.control_points = _as_points(self.control_points, "control_points")
        count = len(self.control_points)
        self.control_ok = (
            np.ones(count, dtype=bool) if self.control_ok is None else np.asarray(self.control_ok, dtype=bool)
        )
        if self.control_ok.shape != (count,):
            raise ValueError(f"control_ok must have shape ({count},), got {self.control_ok.shape}")
        if self.arm is not None:
            self.arm = _as_points(self.arm, "arm")
        if self.ghosts is not None:
            self.ghosts = _as_point_pairs(self.ghosts, "ghosts", "G")
        if self.tcp is not None:
            self.tcp = np.asarray(self.tcp, dtype=float)
            if self.tcp.shape != (3,):
                raise ValueError(f"tcp must have shape (3,) in mm, got {self.tcp.shape}")
        if self.labels is not None and len(self.labels) != count:
            raise ValueError(f"labels must name the {count} control points, got {len(self.labels)}")
        if self.obstacles is not None:
            self.obstacles = _as_point_pairs(self.obstacles, "obstacles", "B")

    def _point_sets(self) -> list[np.ndarray]:
        """Every (n, 3) mm array the plot draws."""
        sets = [self.path, self.control_points, self.taught]
        if self.arm is not None:
            sets.append(arm_with_jaws(self.arm, self.gripper))
        if self.ghosts is not None:
            sets.append(self.ghosts.reshape(-1, 3))
        if self.tcp is not None:
            sets.append(self.tcp[None, :])
        if self.obstacles is not None:
            sets.append(self.obstacles.reshape(-1, 3))
        return sets


JAW_LENGTH_MM = 30.0
JAW_OPENING_MM = {True: 40.0, False: 8.0}  # between the jaws, open and closed (wide enough to see at a glance)


def gripper_jaws(arm: np.ndarray, open_: bool) -> np.ndarray:
    """The gripper's jaws at the end of the arm, as a polyline ``(4, 3)`` mm: a U from beside the TCP back
    ``JAW_LENGTH_MM`` along one jaw, across the palm, and forward along the other jaw.

    arm: ``(K, 3)`` joint positions, the TCP last. The jaws close across the gripper, horizontally (the roll
    is not drawn: the width of the U is what shows whether they are open).
    """
    tcp = arm[-1]
    axis = tcp - arm[-2]
    length = np.linalg.norm(axis)
    direction = axis / length if length > 0 else np.array([0.0, 0.0, -1.0])
    across = np.cross(direction, [0.0, 0.0, 1.0])
    if np.linalg.norm(across) < 1e-9:  # pointing straight up or down: across the plane through the base axis
        base_angle = np.arctan2(tcp[1], tcp[0])
        across = np.array([-np.sin(base_angle), np.cos(base_angle), 0.0])
    across *= JAW_OPENING_MM[open_] / 2 / np.linalg.norm(across)
    palm = tcp - JAW_LENGTH_MM * direction
    return np.array([tcp + across, palm + across, palm - across, tcp - across])


def arm_with_jaws(arm: np.ndarray, gripper: bool | None) -> np.ndarray:
    """The arm's polyline ``(K, 3)`` mm, with its gripper's jaws after a break when ``gripper`` says how they are."""
    if gripper is None or len(arm) < 2:
        return arm
    return np.concatenate([arm, np.full((1, 3), np.nan), gripper_jaws(arm, gripper)])


def ghost_strokes(poses: np.ndarray, length_mm: float = 40.0) -> np.ndarray:
    """The gripper body at each pose, as a stroke ending at the TCP.

    poses: (M, 5) [x, y, z mm, pitch deg, roll deg]. A 5-axis arm points its gripper in the vertical plane
    through the base axis: direction = (cos p·cos θ1, cos p·sin θ1, sin p) with θ1 = atan2(y, x), so pitch 0
    points away from the base and -90 straight down. Returns (M, 2, 3) mm: [tcp - length·direction, tcp].
    """
    poses = np.asarray(poses, dtype=float).reshape(-1, 5)
    tcp = poses[:, :3]
    base_angle = np.arctan2(tcp[:, 1], tcp[:, 0])
    pitch = np.radians(poses[:, 3])
    direction = np.stack(
        [np.cos(pitch) * np.cos(base_angle), np.cos(pitch) * np.sin(base_angle), np.sin(pitch)], axis=1
    )
    return np.stack([tcp - length_mm * direction, tcp], axis=1)


def _finite_extremes(points: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """(3,) min and (3,) max over the finite rows of (n, 3) points, or None when there are none."""
    # column by column: numpy reduces a long (n, 3) array along axis 0 many times slower
    low = np.array([points[:, axis].min() for axis in range(3)])
    high = np.array([points[:, axis].max() for axis in range(3)])
    if not (np.isfinite(low).all() and np.isfinite(high).all()):
        # fmin/fmax pass over NaN, the rows that break a path, without copying the array.
        low = np.array([np.fmin.reduce(points[:, axis]) for axis in range(3)])
        high = np.array([np.fmax.reduce(points[:, axis]) for axis in range(3)])
    if np.isfinite(low).all() and np.isfinite(high).all():
        return low, high
    finite = points[np.isfinite(points).all(axis=1)]
    return (finite.min(axis=0), finite.max(axis=0)) if len(finite) else None


def scene_bounds(scene: Scene, padding: float = 0.05, minimum_span_mm: float = 10.0) -> np.ndarray:
    """A (2, 3) mm box [[x, y, z min], [x, y, z max]] holding every finite point of the scene.

    Each side is padded by ``padding`` × the largest span (the same mm on every axis) and every span is at
    least ``minimum_span_mm``. One box serves all three views: pass it as ``bounds`` to keep the scale still
    while only the arm moves. An empty scene gets a box of ``minimum_span_mm`` around the origin.
    """
    extremes = [_finite_extremes(points) for points in scene._point_sets() if len(points)]
    extremes = [pair for pair in extremes if pair is not None]
    if not extremes:
        return np.array([[-0.5, -0.5, -0.5], [0.5, 0.5, 0.5]]) * minimum_span_mm
    low = np.min([pair[0] for pair in extremes], axis=0)
    high = np.max([pair[1] for pair in extremes], axis=0)
    centre = (low + high) / 2
    half = np.maximum((high - low) / 2, minimum_span_mm / 2) + padding * (high - low).max()
    return np.stack([centre - half, centre + half])


@dataclass(frozen=True)
class Projection:
    """Maps mm in one view to continuous pixel coordinates, with the same mm per pixel on both axes."""

    horizontal_axis: int
    vertical_axis: int
    left_mm: float
    top_mm: float
    mm_per_pixel: float

    @classmethod
    def fit(cls, view: str, bounds: np.ndarray, width_px: int, height_px: int) -> Projection:
        h_axis, v_axis = VIEW_AXES[view]
        low, high = bounds
        h_span, v_span = high[h_axis] - low[h_axis], high[v_axis] - low[v_axis]
        mm_per_pixel = max(h_span / width_px, v_span / height_px)
        if not np.isfinite(mm_per_pixel) or mm_per_pixel <= 0:
            mm_per_pixel = 1.0
        h_centre, v_centre = (low[h_axis] + high[h_axis]) / 2, (low[v_axis] + high[v_axis]) / 2
        return cls(
            h_axis,
            v_axis,
            left_mm=h_centre - width_px * mm_per_pixel / 2,
            top_mm=v_centre + height_px * mm_per_pixel / 2,
            mm_per_pixel=mm_per_pixel,
        )

    def to_pixels(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(N, 3) mm -> (N,) columns and (N,) rows in continuous pixel coordinates."""
        scale = 1.0 / self.mm_per_pixel
        columns = points[:, self.horizontal_axis] - self.left_mm
        columns *= scale
        rows = self.top_mm - points[:, self.vertical_axis]
        rows *= scale
        return columns, rows

    def to_cells(self, points: np.ndarray, cols: int, rows: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(N, 3) mm -> (cell row, cell column, visible), each (N,), for one-cell markers."""
        x, y = self.to_pixels(points)
        visible = (x >= 0) & (x <= 2 * cols) & (y >= 0) & (y <= 4 * rows)  # False for NaN
        cell_col = np.minimum(np.where(visible, x, 0).astype(np.intp) // 2, cols - 1)
        cell_row = np.minimum(np.where(visible, y, 0).astype(np.intp) // 4, rows - 1)
        return cell_row, cell_col, visible


def validate_view(view: str) -> None:
    if view not in VIEW_AXES:
        raise ValueError(f"unknown view {view!r}; expected top, front or side")


def validated_bounds(bounds: np.ndarray) -> np.ndarray:
    box = np.asarray(bounds, dtype=float)
    if box.shape != (2, 3) or not np.isfinite(box).all() or (box[0] > box[1]).any():
        raise ValueError(f"bounds must be a finite (2, 3) mm box [[x, y, z min], [x, y, z max]], got {bounds!r}")
    return box

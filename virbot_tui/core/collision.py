"""Collisions (REFERENCE §9): the arm's capsules against the table, its own base column and the workspace's boxes.

The arm's links all lie in the vertical plane through the base axis at the base angle θ1, so each sample's
capsules are found in that plane from three angles (θ1, the shoulder's θ2 and the pitch) and the TCP:
shoulder S, elbow E, wrist W and the gripper's end G at (r, z), r along (cos θ1, sin θ1). The table
(z = 0) and the base column (on the axis r = 0) are checked in that plane, exactly. Boxes are checked in
three steps, each on fewer samples: the base angles from which the arm can reach a box at all (a table of
angle bins, one look-up a sample), the distance from the axis and height the arm spans, and last the exact
capsule–box distance (:func:`~virbot_tui.core.geometry.segment_box_distance_squared`).

Shapes and units: joints and poses ``(N, 5)`` (mm, degrees, as everywhere); distances in mm.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .arrays import check_range, real_array
from .geometry import segment_axis_distance, segment_box_distance_squared
from .parallel import for_row_ranges
from .robot import CollisionModel, RobotModel, cos_sin_degrees, wrap_degrees

LINK_NAMES = ("upper arm", "forearm", "gripper")
UPPER_ARM, FOREARM, GRIPPER = range(3)
# What a link hits, besides the index of a box: the table, the arm's own base column.
TABLE, BASE = -1, -2
# A link touches what it comes closer to than its radius less this (rounding, at a tangent).
CONTACT_TOLERANCE_MM = 1e-6
# The screen's angle bins (see _Screen): 0.1° wide, from -1080° to 1080°, so that no angle a sample has
# needs wrapping first; and how many consecutive samples it bounds together.
_BIN_DEG = 0.1
_BIN_SPAN_DEG = 1080.0
_ANGLE_BINS = round(2 * _BIN_SPAN_DEG / _BIN_DEG)
_BIN_CENTRES = np.radians((np.arange(_ANGLE_BINS) + 0.5) * _BIN_DEG - _BIN_SPAN_DEG)
_BIN_COS, _BIN_SIN = np.cos(_BIN_CENTRES), np.sin(_BIN_CENTRES)
_GROUP = 64
# Rows the screen takes at once: its few passes a sample are cheap, and longer blocks halve its fixed cost
# per call (measured: 131072 rows took two thirds of the time of 65536, longer ones no less).
_BLOCK_ROWS = 131_072


@dataclass(frozen=True, slots=True)
class Obstacle:
    """An axis-aligned box in the base frame: corners ``low`` and ``high`` (mm), low below high on each axis."""

    name: str
    low: tuple[float, float, float]
    high: tuple[float, float, float]

    def __post_init__(self) -> None:
        corners = real_array([self.low, self.high], f"obstacle {self.name!r}: low and high")
        if corners.shape != (2, 3):
            raise ValueError(f"obstacle {self.name!r}: low and high must be 3 numbers each (x, y, z mm)")
        check_range(corners, f"obstacle {self.name!r}: low and high")
        if not (corners[0] < corners[1]).all():
            raise ValueError(f"obstacle {self.name!r}: low {self.low} must be below high {self.high} on every axis")


def corners_apart(low: Sequence[float], high: Sequence[float]) -> str | None:
    """What keeps the corners ``low`` and ``high`` (x, y, z mm) from making a box, in the words the file and the
    app use for them (min and max): None when each of min's values is below max's."""
    flat = [axis for axis in range(3) if not low[axis] < high[axis]]
    if not flat:
        return None
    axis = flat[0]
    return f"min {'xyz'[axis]} {low[axis]:g} is not below max {'xyz'[axis]} {high[axis]:g} mm"


@dataclass(frozen=True, slots=True)
class Contacts:
    """The samples whose arm hits something, in increasing order, each with its deepest contact.

    rows ``(K,)`` int64 sample indices; link ``(K,)`` int8 (index into LINK_NAMES); target ``(K,)`` int32 (a
    box's index, TABLE or BASE); depth ``(K,)`` mm, how far the link's capsule reaches into what it hits.
    """

    rows: np.ndarray
    link: np.ndarray
    target: np.ndarray
    depth: np.ndarray

    @classmethod
    def none(cls) -> Contacts:
        return cls(np.empty(0, np.int64), np.empty(0, np.int8), np.empty(0, np.int32), np.empty(0))

    def __len__(self) -> int:
        return len(self.rows)

    def find(self, row: int) -> int | None:
        """The position of sample ``row`` among the contacts, or None when it hits nothing."""
        k = int(np.searchsorted(self.rows, row))
        return k if k < len(self.rows) and self.rows[k] == row else None


class World:
    """What the arm must not touch: the table (the plane z = 0) always, and the workspace's boxes."""

    def __init__(self, obstacles: Sequence[Obstacle] = ()) -> None:
        self.obstacles = tuple(obstacles)
        self._low = np.array([o.low for o in self.obstacles], dtype=float).reshape(-1, 3)
        self._high = np.array([o.high for o in self.obstacles], dtype=float).reshape(-1, 3)

    def what(self, target: int) -> str:
        """``target`` in words: "the table", "the arm's base", "box 'fixture'"."""
        if target == TABLE:
            return "the table"
        if target == BASE:
            return "the arm's base"
        return f"box '{self.obstacles[target].name}'"

    def describe(self, contacts: Contacts, k: int) -> str:
        """Contact ``k`` in words: "the gripper hits the table by 12.3 mm"."""
        link, target, depth = LINK_NAMES[contacts.link[k]], int(contacts.target[k]), contacts.depth[k]
        return f"the {link} hits {self.what(target)} by {_millimetres(depth)} mm"

    def advice(self, target: int, what: str = "the control points") -> str:
        """What to do about a contact with ``target``, moving ``what``."""
        if target == TABLE:
            return f"raise {what} or turn the gripper so the arm stays above the table (z = 0)"
        if target == BASE:
            return f"move {what} farther from the base axis, so the arm clears its own base"
        return f"move {what} so the arm clears {self.what(target)}, or move the box"

    def contacts(self, robot: RobotModel, joints: np.ndarray, poses: np.ndarray | None = None) -> Contacts:
        """Which of the arm's ``(N, 5)`` postures (degrees) hit something; ``poses`` ``(N, 5)`` are their FK
        (computed when not given). An arm without a collision model hits nothing."""
        joints = _rows(joints, "joints")
        poses = robot.fk(joints) if poses is None else _rows(poses, "poses")
        if poses.shape != joints.shape:
            raise ValueError(f"poses must be the joints' FK, one a posture: got {len(poses)} for {len(joints)}")
        return self.contacts_trusted(robot, joints, poses)

    def contacts_trusted(self, robot: RobotModel, joints: np.ndarray, poses: np.ndarray) -> Contacts:
        """:meth:`contacts` without argument checks, for the planner's own ``(N, 5)`` finite arrays."""
        model = robot.collision
        if model is None or len(joints) == 0:
            return Contacts.none()
        screen = _Screen(self, robot, model)
        found: list[tuple[int, Contacts]] = []

        def check(a: int, b: int) -> None:
            rows, boxes = screen.candidates(joints[a:b], poses[a:b])
            if not len(rows):
                return
            arm = _ArmInPlane.of(robot, model, joints[a:b][rows], poses[a:b][rows])
            parts = [arm.against_table(), arm.against_base(model)]
            if len(self.obstacles):
                parts.append(arm.against_boxes(self, screen, boxes))
            merged = _deepest(parts)
            if len(merged):
                found.append((a, Contacts(rows[merged.rows] + a, merged.link, merged.target, merged.depth)))

        for_row_ranges(len(joints), check, _BLOCK_ROWS)
        found.sort(key=lambda part: part[0])
        return _concatenate([part for _, part in found])


class _Screen:
    """The cheap first look: which samples may touch the table, the base column or a box.

    Each group of _GROUP consecutive samples is bounded per link (its least and greatest r and z in the
    arm's plane, see _group_bounds) and per base angle; the TCP's r comes from the base angle's cosine and sine
    read from a table of 0.1° bins instead of computed, which puts it within ``margin`` (0.1 % of the arm's
    reach, under a millimetre) of where it is. A group whose bounds keep every link farther than its radius
    plus ``margin`` from everything is done with; the samples of the other groups are checked exactly, against
    the boxes their group may reach.
    """

    def __init__(self, world: World, robot: RobotModel, model: CollisionModel) -> None:
        self.robot, self.model = robot, model
        self.radii = np.asarray(model.link_radii)[:, None]  # (3, 1): upper arm, forearm, gripper
        self.margin = 1e-3 * (robot.a1 + robot.a2 + robot.a3 + robot.d5) + 1e-6
        self.thickest = float(self.radii.max())
        low, high = world._low, world._high
        self.box_low, self.box_high = low[:, :, None], high[:, :, None]  # (B, 3, 1)
        # The base angles from which the arm reaches each box: around the angle of the box's footprint, grown by
        # the thickest link, as far as its corners (every angle when the grown footprint holds the base axis).
        grow = self.thickest + self.margin
        corners = np.stack(
            [
                np.stack([low[:, 0] - grow, low[:, 1] - grow], axis=1),
                np.stack([high[:, 0] + grow, low[:, 1] - grow], axis=1),
                np.stack([high[:, 0] + grow, high[:, 1] + grow], axis=1),
                np.stack([low[:, 0] - grow, high[:, 1] + grow], axis=1),
            ],
            axis=1,
        )  # (B, 4, 2)
        centre = np.degrees(np.arctan2(corners[..., 1].mean(axis=1), corners[..., 0].mean(axis=1)))
        angles = np.degrees(np.arctan2(corners[..., 1], corners[..., 0]))
        offsets = (angles - centre[:, None] + 180.0) % 360.0 - 180.0
        around_axis = (corners[:, 0] <= 0).all(axis=1) & (corners[:, 2] >= 0).all(axis=1)
        self.box_angle = (centre + (offsets.max(axis=1) + offsets.min(axis=1)) / 2)[:, None]  # (B, 1) degrees
        self.box_half_angle = np.where(around_axis, 360.0, (offsets.max(axis=1) - offsets.min(axis=1)) / 2)[:, None]
        # How far from the base axis each footprint lies, nearest and farthest.
        nearest = np.stack([np.clip(0.0, low[:, 0], high[:, 0]), np.clip(0.0, low[:, 1], high[:, 1])], axis=1)
        farthest = np.maximum(np.abs(low[:, :2]), np.abs(high[:, :2]))
        self.axis_near, self.axis_far = np.hypot(*nearest.T), np.hypot(*farthest.T)  # (B,) mm
        self.box_near, self.box_far = self.axis_near[:, None, None], self.axis_far[:, None, None]

    def candidates(self, joints: np.ndarray, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The rows of a block that may touch something, and for each a ``(k, B)`` bool of the boxes it may."""
        robot, model, margin = self.robot, self.model, self.margin
        n = len(joints)
        starts = np.arange(0, n, _GROUP)
        points = _group_bounds(robot, joints, poses, starts)  # (3, groups) each: elbow, wrist, TCP
        # per link (point k to point k + 1): the least and greatest r and z of its two ends in the group
        r_low = _link_bounds(np.minimum, points.r_low, robot.a1)
        r_high = _link_bounds(np.maximum, points.r_high, robot.a1)
        z_low = _link_bounds(np.minimum, points.z_low, robot.d1)
        reach = self.radii + margin  # (3, 1)
        maybe = (z_low < reach).any(axis=0)  # the table
        column = model.base_radius + reach[1:]  # the forearm and the gripper against the base column
        maybe |= ((r_low[1:] < column) & (r_high[1:] > -column) & (z_low[1:] < model.base_height + reach[1:])).any(
            axis=0
        )
        boxes = np.zeros((len(self.box_angle), len(starts)), dtype=bool)
        if len(boxes):
            z_high = _link_bounds(np.maximum, points.z_high, robot.d1)
            base_low, base_high = points.base_low, points.base_high
            middle, half = (base_low + base_high) / 2, (base_high - base_low) / 2
            within = self.box_half_angle + half
            facing = np.abs((middle - self.box_angle + 180.0) % 360.0 - 180.0) <= within
            behind = (r_low.min(axis=0) < self.thickest + margin) & (
                np.abs((middle - self.box_angle) % 360.0 - 180.0) <= within
            )
            crosses = (r_low < 0) & (r_high > 0)
            axis_near = np.where(crosses, 0.0, np.minimum(np.abs(r_low), np.abs(r_high))) - reach  # (3, groups)
            axis_far = np.maximum(np.abs(r_low), np.abs(r_high)) + reach
            close = (
                (axis_near <= self.box_far)
                & (axis_far >= self.box_near)
                & (z_low - reach <= self.box_high[:, 2:3])
                & (z_high + reach >= self.box_low[:, 2:3])
            )  # (B, 3, groups)
            boxes = (facing | behind) & close.any(axis=1)
            maybe |= boxes.any(axis=0)
        groups = np.flatnonzero(maybe)
        if not len(groups):
            return np.empty(0, np.intp), np.zeros((0, len(boxes)), dtype=bool)
        rows = (groups[:, None] * _GROUP + np.arange(_GROUP)).ravel()
        keep = rows < n
        return rows[keep], np.repeat(boxes[:, groups].T, _GROUP, axis=0)[keep]


@dataclass(frozen=True, slots=True)
class _ArmInPlane:
    """Postures in the arm's plane, exactly: r ``(n, 4)`` and z ``(n, 4)`` mm of the shoulder, elbow, wrist
    and gripper end (the capsules S–E, E–W, W–G), with the base angle's cosine and sine ``(n,)``."""

    r: np.ndarray
    z: np.ndarray
    cos_base: np.ndarray
    sin_base: np.ndarray
    radii: tuple[float, float, float]

    @classmethod
    def of(cls, robot: RobotModel, model: CollisionModel, joints: np.ndarray, poses: np.ndarray) -> _ArmInPlane:
        cos_base, sin_base = cos_sin_degrees(joints[:, 0])
        cos_shoulder, sin_shoulder = cos_sin_degrees(joints[:, 1])
        cos_pitch, sin_pitch = cos_sin_degrees(poses[:, 3])
        # points of the plane as complex numbers r + i·z
        shoulder = complex(robot.a1, robot.d1)
        tcp = poses[:, 0] * cos_base + poses[:, 1] * sin_base + 1j * poses[:, 2]
        gripper = cos_pitch + 1j * sin_pitch  # the direction from the wrist to the TCP
        points = np.stack(
            [
                np.full(len(joints), shoulder),
                shoulder + robot.a2 * (cos_shoulder + 1j * sin_shoulder),
                tcp - robot.d5 * gripper,
                tcp - model.gripper_radius * gripper,
            ],
            axis=1,
        )
        r, z = points.real.copy(), points.imag.copy()
        return cls(r, z, cos_base, sin_base, model.link_radii)

    def against_table(self) -> Contacts:
        lowest = np.minimum(self.z[:, :3], self.z[:, 1:])  # (n, 3) each capsule's lowest axis point
        depth = np.asarray(self.radii) - lowest
        deepest = depth.max(axis=1)
        rows = np.flatnonzero(deepest > CONTACT_TOLERANCE_MM)
        link = depth[rows].argmax(axis=1)
        return Contacts(rows, link.astype(np.int8), np.full(len(rows), TABLE, np.int32), deepest[rows])

    def against_base(self, model: CollisionModel) -> Contacts:
        top = model.base_height - model.base_radius  # the column's axis ends a radius below its top
        parts = []
        for link in (FOREARM, GRIPPER):  # the upper arm is mounted on the column's top
            reach = model.base_radius + self.radii[link]
            r, z = self.r[:, link : link + 2], self.z[:, link : link + 2]
            near = (r.min(axis=1) < reach) & (r.max(axis=1) > -reach) & (z.min(axis=1) < top + reach)
            rows = np.flatnonzero(near)
            if not len(rows):
                continue
            depth = reach - segment_axis_distance(
                np.stack([r[rows, 0], z[rows, 0]], axis=1), np.stack([r[rows, 1], z[rows, 1]], axis=1), top
            )
            hit = depth > CONTACT_TOLERANCE_MM
            count = int(hit.sum())
            parts.append(Contacts(rows[hit], np.full(count, link, np.int8), np.full(count, BASE, np.int32), depth[hit]))
        return _deepest(parts)

    def against_boxes(self, world: World, screen: _Screen, boxes: np.ndarray) -> Contacts:
        """The boxes ``boxes`` ``(n, B)`` marks, for the samples near enough to touch them."""
        margin = max(self.radii)
        r, z = self.r, self.z
        crosses = (r.min(axis=1) < 0) & (r.max(axis=1) > 0)
        axis_near = np.where(crosses, 0.0, np.abs(r).min(axis=1)) - margin
        axis_far = np.abs(r).max(axis=1) + margin
        z_low, z_high = z.min(axis=1) - margin, z.max(axis=1) + margin
        parts = []
        for box in range(len(world.obstacles)):  # a few boxes, each over all its candidate samples at once
            low, high = world._low[box], world._high[box]
            near = (
                boxes[:, box]
                & (axis_near <= screen.axis_far[box])
                & (axis_far >= screen.axis_near[box])
                & (z_low <= high[2])
                & (z_high >= low[2])
            )
            picked = np.flatnonzero(near)
            if len(picked):
                parts.append(self._box_contacts(picked, box, low, high))
        return _deepest(parts)

    def _box_contacts(self, rows: np.ndarray, box: int, low: np.ndarray, high: np.ndarray) -> Contacts:
        c, s = self.cos_base[rows, None], self.sin_base[rows, None]
        points = np.stack([self.r[rows] * c, self.r[rows] * s, self.z[rows]], axis=2)  # (k, 4, 3)
        parts = []
        for link in range(3):
            distance2 = segment_box_distance_squared(points[:, link], points[:, link + 1], low, high)
            depth = self.radii[link] - np.sqrt(distance2)
            hit = depth > CONTACT_TOLERANCE_MM
            count = int(hit.sum())
            if count:
                parts.append(
                    Contacts(rows[hit], np.full(count, link, np.int8), np.full(count, box, np.int32), depth[hit])
                )
        return _deepest(parts)


def _rows(values: object, name: str) -> np.ndarray:
    rows = real_array(values, name)
    rows = rows.reshape(1, -1) if rows.ndim == 1 else rows
    if rows.ndim != 2 or rows.shape[1] != 5:
        raise ValueError(f"{name} must have shape (N, 5) or (5,), got {np.shape(values)}")
    check_range(rows, name)
    return rows


def _link_bounds(pick: np.ufunc, points: np.ndarray, shoulder: float) -> np.ndarray:
    """Per link (upper arm, forearm, gripper), ``pick`` of its two ends' ``(3, groups)`` bounds -> ``(3, groups)``;
    the gripper's from the wrist to the TCP, which hold its whole capsule axis between them."""
    return np.stack([pick(shoulder, points[0]), pick(points[0], points[1]), pick(points[1], points[2])])


@dataclass(frozen=True, slots=True)
class _Bounds:
    """Per group of samples, the least and greatest r and z (mm) of the elbow, the wrist and the TCP:
    ``(3, groups)`` each, and of the base angle (degrees): ``(groups,)`` each."""

    r_low: np.ndarray
    r_high: np.ndarray
    z_low: np.ndarray
    z_high: np.ndarray
    base_low: np.ndarray
    base_high: np.ndarray


def _group_bounds(robot: RobotModel, joints: np.ndarray, poses: np.ndarray, starts: np.ndarray) -> _Bounds:
    """The bounds of the groups of samples that begin at ``starts``, within the screen's margin.

    Only the TCP's r is computed per sample (with the base angle's binned cosine and sine); the elbow and the
    wrist are bounded from the group's range of the shoulder angle and the pitch, whose cosine and sine
    ranges over an interval are exact.
    """
    base = joints[:, 0]
    base_range = _range(base, starts)
    if base_range[0].min() <= -_BIN_SPAN_DEG or base_range[1].max() >= _BIN_SPAN_DEG:  # beyond the table
        base = wrap_degrees(base)
        base_range = _range(base, starts)
    cos_base, sin_base = _binned_cos_sin(base)
    cos_base *= poses[:, 0]
    sin_base *= poses[:, 1]
    cos_base += sin_base  # the TCP's r
    tcp_r = _range(cos_base, starts)
    tcp_z = _range(poses[:, 2], starts)
    shoulder_cos, shoulder_sin = _cos_sin_ranges(*_range(joints[:, 1], starts))
    pitch_cos, pitch_sin = _cos_sin_ranges(*_range(poses[:, 3], starts))
    d5, a2 = robot.d5, robot.a2
    return _Bounds(
        np.stack([robot.a1 + a2 * shoulder_cos[0], tcp_r[0] - d5 * pitch_cos[1], tcp_r[0]]),
        np.stack([robot.a1 + a2 * shoulder_cos[1], tcp_r[1] - d5 * pitch_cos[0], tcp_r[1]]),
        np.stack([robot.d1 + a2 * shoulder_sin[0], tcp_z[0] - d5 * pitch_sin[1], tcp_z[0]]),
        np.stack([robot.d1 + a2 * shoulder_sin[1], tcp_z[1] - d5 * pitch_sin[0], tcp_z[1]]),
        *base_range,
    )


def _range(values: np.ndarray, starts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each group's least and greatest of ``(n,)`` values."""
    return np.minimum.reduceat(values, starts), np.maximum.reduceat(values, starts)


def _cos_sin_ranges(low: np.ndarray, high: np.ndarray) -> tuple[tuple[np.ndarray, ...], tuple[np.ndarray, ...]]:
    """The least and greatest cosine, and the least and greatest sine, over each interval of degrees."""

    def cos_range(low: np.ndarray, high: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        ends = np.cos(np.radians(low)), np.cos(np.radians(high))
        least, greatest = np.minimum(*ends), np.maximum(*ends)
        least[np.ceil((low - 180.0) / 360.0) * 360.0 + 180.0 <= high] = -1.0  # passes a half turn
        greatest[np.ceil(low / 360.0) * 360.0 <= high] = 1.0  # passes a whole turn
        return least, greatest

    return cos_range(low, high), cos_range(low - 90.0, high - 90.0)  # sin x = cos(x − 90°)


def _binned_cos_sin(degrees: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(n,)`` degrees within ±_BIN_SPAN_DEG -> their cosine and sine at the centre of their 0.1° bin (each
    within 9e-4 of the true value)."""

    index = degrees * (1.0 / _BIN_DEG)
    index += _BIN_SPAN_DEG / _BIN_DEG
    bins = index.astype(np.intp)
    return _BIN_COS.take(bins, mode="clip"), _BIN_SIN.take(bins, mode="clip")


def _concatenate(parts: Sequence[Contacts]) -> Contacts:
    if not parts:
        return Contacts.none()
    if len(parts) == 1:
        return parts[0]
    return Contacts(*(np.concatenate([getattr(p, name) for p in parts]) for name in Contacts.__slots__))


def _deepest(parts: Sequence[Contacts]) -> Contacts:
    """The contacts of ``parts`` merged, one a sample (the deepest), in increasing sample order."""
    merged = _concatenate([p for p in parts if len(p)])
    if len(parts) <= 1 or len(merged) == 0:
        return merged
    order = np.lexsort((-merged.depth, merged.rows))
    rows = merged.rows[order]
    first = np.r_[True, rows[1:] != rows[:-1]]
    keep = order[first]
    return Contacts(merged.rows[keep], merged.link[keep], merged.target[keep], merged.depth[keep])


def _millimetres(value: float) -> str:
    """A depth with one decimal, or as many as it takes not to read "0.0"."""
    return f"{value:.1f}" if value >= 0.05 else f"{value:.1g}"


__all__ = ["BASE", "LINK_NAMES", "TABLE", "Contacts", "Obstacle", "World", "corners_apart"]

"""The analytic IK of REFERENCE §1 over many poses at once, block by block, and its per-pose statuses.

Each block of poses is solved in a few dozen whole-array numpy operations on ``(b,)`` columns that stay in
the core's cache. Three arctangents and one tangent per pose are the whole transcendental cost: each angle
is the direction of a vector that is built without another angle (the upper arm is the wrist direction
turned by the shoulder's triangle angle, the forearm the wrist direction turned by the wrist's), which also
makes the forearm point exactly at the wrist where a stretched arm leaves the angles ill-conditioned.

Every result of one pose depends on that pose alone (and, on the base axis, on the base angle before it),
never on the block it was solved in: chunked and whole-path solutions agree to the bit.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .arrays import LARGEST_MAGNITUDE, bound, show
from .parallel import for_row_ranges

if TYPE_CHECKING:
    from .robot import RobotModel

STATUS_NAMES = ("ok", "out_of_reach", "joint_limit", "singular")
OK, OUT_OF_REACH, JOINT_LIMIT, SINGULAR = range(4)
JOINT_NAMES = ("base", "shoulder", "elbow", "pitch", "roll")

# The TCP closer than this to the base axis leaves the base angle undefined (REFERENCE §1).
SINGULAR_RADIUS_MM = 1.0
# Room for rounding when a value sits exactly on a limit or on the edge of the reach.
_LIMIT_TOLERANCE_DEG = 1e-9
_REACH_TOLERANCE_MM = 1e-9
# A wrist centre exactly on the shoulder has no direction: it is taken this far in front of it.
_NEAREST_WRIST_MM = 1e-9
# Poses solved at once: long enough that each numpy call's overhead is small, short enough that a block's
# temporaries stay a few MB (measured on 400,000 poses: 4096 took 1.26x as long; 16384, 65536 and the whole
# array came within 2 % of this).
BLOCK_POSES = 32_768

_DEG = 180.0 / np.pi
_RAD = np.pi / 180.0


@dataclass(frozen=True, slots=True)
class IKSolution:
    """Joints for each pose, with a status per pose (never a silent NaN).

    joints ``(N, 5)`` degrees; code ``(N,)`` uint8 index into STATUS_NAMES; reach_distance ``(N,)`` mm, how far
    the wrist centre lies outside the reachable shell (0 inside; infinite for a pose that is not a finite
    number within ±1e9, which only :meth:`RobotModel.solve_trusted` lets through); limit_joint ``(N,)``
    int8, the first joint outside its limits (0-based, -1 none).
    """

    robot: RobotModel
    joints: np.ndarray
    code: np.ndarray
    reach_distance: np.ndarray
    limit_joint: np.ndarray
    too_close: np.ndarray

    @property
    def ok(self) -> np.ndarray:
        return self.code == OK

    @property
    def status(self) -> np.ndarray:
        """``(N,)`` str status codes: "ok", "out_of_reach", "joint_limit" or "singular"."""
        return np.asarray(STATUS_NAMES)[self.code]

    def __len__(self) -> int:
        return len(self.code)

    def describe(self, i: int) -> str:
        """Why pose ``i`` has its status, in words with the values involved."""
        if isinstance(i, (bool, np.bool_)) or not isinstance(i, (int, np.integer)) or not -len(self) <= i < len(self):
            raise ValueError(f"i must be a pose index from 0 to {len(self) - 1}, got {show(i)}")
        code = int(self.code[i])
        if code == OUT_OF_REACH:
            if np.isinf(self.reach_distance[i]):
                return f"out of reach: the pose is not a finite number within ±{bound(LARGEST_MAGNITUDE)}"
            side = "too close to the shoulder" if self.too_close[i] else "too far"
            return f"out of reach: {self.reach_distance[i]:.1f} mm {side}"
        if code == JOINT_LIMIT:
            j = int(self.limit_joint[i])
            value = self.joints[i, j]
            lo, hi = self.robot.limits[j]
            limit = hi if value > hi else lo
            return (
                f"joint {j + 1} ({JOINT_NAMES[j]}) at {value:.1f}° is beyond its limit of {limit:+.0f}° "
                f"({lo:+.0f}° … {hi:+.0f}°)"
            )
        if code == SINGULAR:
            return f"on the base axis (within {SINGULAR_RADIUS_MM:g} mm): base angle held at {self.joints[i, 0]:.1f}°"
        return "reachable"


@dataclass(slots=True)
class _Columns:
    """The outputs of some poses: joints as ``(5, b)`` rows of degrees, and the per-pose status arrays."""

    joints_t: np.ndarray
    code: np.ndarray  # (b,) uint8
    reach_distance: np.ndarray  # (b,) mm
    limit_joint: np.ndarray  # (b,) int8
    too_close: np.ndarray  # (b,) bool

    @classmethod
    def empty(cls, n: int) -> _Columns:
        return cls(np.empty((5, n)), np.empty(n, np.uint8), np.empty(n), np.empty(n, np.int8), np.empty(n, bool))


def solve(
    robot: RobotModel, poses: np.ndarray, elbow_up: bool, seed_deg: float, joints: np.ndarray | None
) -> tuple[IKSolution, bool]:
    """IK of ``(N, 5)`` float64 poses (any memory layout) into ``joints`` (``(N, 5)``, any layout, or new), and
    whether any pose was unusable: not finite numbers within ±1e9. Those are answered out of reach at an
    infinite distance instead of being computed with. The look is made a block at a time, while the block
    is in cache: a separate pass over the poses first would cost a tenth of the whole solve.
    """
    n = len(poses)
    joints = np.empty((n, 5)) if joints is None else joints
    out = _Columns(joints.T, np.empty(n, np.uint8), np.empty(n), np.empty(n, np.int8), np.empty(n, bool))
    joints_by_column = joints.strides[0] == joints.itemsize
    poses_by_column = poses.strides[0] == poses.itemsize
    singular_blocks: list[tuple[int, np.ndarray]] = []
    screened: list[int] = []  # the blocks holding an unusable pose, by their first row

    def solve_range(start: int, stop: int) -> None:
        size = min(BLOCK_POSES, stop - start)
        work = _Scratch(size)
        joint_scratch = None if joints_by_column else np.empty((5, size))
        pose_scratch = None if poses_by_column else np.empty((5, size))
        for a in range(start, stop, BLOCK_POSES):
            b = min(a + BLOCK_POSES, stop)
            pose_t = poses[a:b].T
            if pose_scratch is not None:  # rows side by side: each column read would touch the whole block
                pose_t = pose_scratch[:, : b - a]
                np.copyto(pose_t, poses[a:b].T)
            unusable = _unusable_rows(pose_t)
            if unusable is not None:
                screened.append(a)
                pose_t = pose_t.copy()
                pose_t[:, unusable] = robot.home_pose[:, None]
            part = _Columns(
                out.joints_t[:, a:b] if joints_by_column else joint_scratch[:, : b - a],
                out.code[a:b],
                out.reach_distance[a:b],
                out.limit_joint[a:b],
                out.too_close[a:b],
            )
            singular = _solve_block(robot, pose_t, elbow_up, part, work if b - a == size else work.rows(b - a))
            if unusable is not None:
                part.code[unusable] = OUT_OF_REACH
                part.reach_distance[unusable] = np.inf
                part.too_close[unusable] = False
                part.limit_joint[unusable] = -1
            if not joints_by_column:
                joints[a:b] = part.joints_t.T
            if singular is not None:
                singular_blocks.append((a, singular))

    for_row_ranges(n, solve_range)
    if singular_blocks:
        _solve_singular(robot, poses, elbow_up, seed_deg, singular_blocks, joints, out)
    return IKSolution(robot, joints, out.code, out.reach_distance, out.limit_joint, out.too_close), bool(screened)


def _unusable_rows(pose_t: np.ndarray) -> np.ndarray | None:
    """The columns of ``(5, b)`` poses holding a value that is not finite or beyond ±1e9, or None (two
    reductions settle the usual case: NaN fails them too)."""
    if pose_t.min() >= -LARGEST_MAGNITUDE and pose_t.max() <= LARGEST_MAGNITUDE:
        return None
    return ~(np.abs(pose_t) <= LARGEST_MAGNITUDE).all(axis=0)


def _solve_singular(
    robot: RobotModel,
    poses: np.ndarray,
    elbow_up: bool,
    seed_deg: float,
    blocks: list[tuple[int, np.ndarray]],
    joints: np.ndarray,
    out: _Columns,
) -> None:
    """On the base axis atan2 means nothing: solve those poses again with the base angle of the pose before
    them (or the seed)."""
    singular = np.zeros(len(poses), dtype=bool)
    for start, mask in blocks:
        singular[start : start + len(mask)] = mask
    rows = np.flatnonzero(singular)
    held = _hold_previous(out.joints_t[0], singular, seed_deg)[rows]
    pose_t = np.ascontiguousarray(poses[rows].T)
    c, s = cos_sin_degrees(held)
    work = _Scratch(len(rows))
    np.copyto(work.a, pose_t[0] * c + pose_t[1] * s - robot.a1)  # the reach along the held base direction
    part = _Columns.empty(len(rows))
    part.joints_t[0] = held
    _solve_arm(robot, pose_t, elbow_up, part, work)
    # With the base angle made up, a joint limit there means nothing: the base axis is the problem.
    part.code[part.code != OUT_OF_REACH] = SINGULAR
    joints[rows] = part.joints_t.T
    out.code[rows] = part.code
    out.reach_distance[rows] = part.reach_distance
    out.limit_joint[rows] = part.limit_joint
    out.too_close[rows] = part.too_close


class _Scratch:
    """Work arrays for solving up to ``n`` poses at once, made once per call and thread and used for every
    block: numpy temporaries this large would each be fresh memory from the allocator, and cost page faults."""

    __slots__ = ("a", "b", "c", "d", "e", "f", "g", "h", "mask")

    def __init__(self, n: int) -> None:
        for name in self.__slots__[:-1]:
            setattr(self, name, np.empty(n))
        self.mask = np.empty(n, dtype=bool)

    def rows(self, count: int) -> _Scratch:
        part = object.__new__(_Scratch)
        for name in self.__slots__:
            setattr(part, name, getattr(self, name)[:count])
        return part


def _solve_block(
    robot: RobotModel, pose_t: np.ndarray, elbow_up: bool, out: _Columns, w: _Scratch
) -> np.ndarray | None:
    """Joints of ``(5, b)`` finite poses into ``out``; returns the mask of poses on the base axis, or None."""
    x, y = pose_t[0], pose_t[1]
    r = np.multiply(x, x, out=w.a)
    r += np.multiply(y, y, out=w.b)
    np.sqrt(r, out=r)
    singular = r < SINGULAR_RADIUS_MM if r.min() < SINGULAR_RADIUS_MM else None
    _direction_degrees(x, y, out.joints_t[0], w.b, w.mask)  # NaN on the axis itself: solved again after
    r -= robot.a1
    _solve_arm(robot, pose_t, elbow_up, out, w)
    return singular


def _solve_arm(robot: RobotModel, pose_t: np.ndarray, elbow_up: bool, out: _Columns, w: _Scratch) -> None:
    """Joints 2–5 and the statuses of ``(5, b)`` poses, given joint 1 in ``out`` and in ``w.a`` each TCP's
    reach (mm) along the base direction. Every step writes into the work arrays ``w`` (their roles below)."""
    z, pitch, roll = pose_t[2], pose_t[3], pose_t[4]
    a2, a3, d5 = robot.a2, robot.a3, robot.d5
    # The wrist centre, d5 back from the TCP along the pitch: reach r − d5·cos, height z − d1 − d5·sin, with the
    # cosine and sine from the half-angle tangent t: cos = (1 − t²)/(1 + t²), sin = 2t/(1 + t²).
    one_pitch = len(pitch) > 0 and pitch.min() == pitch.max()  # FRONT, UP, BACK, FIXED: one tangent a block
    angles = pitch[:1] if one_pitch else pitch
    t = np.multiply(angles, 0.5 * _RAD, out=w.b[: len(angles)])
    np.tan(t, out=t)
    t2 = np.multiply(t, t, out=w.c[: len(angles)])
    inverse = np.add(t2, 1.0, out=w.d[: len(angles)])
    np.divide(-d5, inverse, out=inverse)  # -d5 / (1 + t²)
    along = np.subtract(1.0, t2, out=t2)
    along *= inverse
    across = t
    across *= inverse
    across *= 2.0
    if one_pitch:  # the same operations on the one value: the same bits as in a block of many pitches
        along, across = along[0], across[0]
    wrist_r = np.add(w.a, along, out=w.c)
    wrist_z = np.add(z, across, out=w.b)
    wrist_z -= robot.d1
    m2 = np.multiply(wrist_r, wrist_r, out=w.a)
    m2 += np.multiply(wrist_z, wrist_z, out=w.d)
    m = np.sqrt(m2, out=w.e)
    nearest, farthest = m.min(), m.max()
    if nearest < _NEAREST_WRIST_MM:
        on_shoulder = m < _NEAREST_WRIST_MM
        wrist_r[on_shoulder], wrist_z[on_shoulder] = _NEAREST_WRIST_MM, 0.0
        m2[on_shoulder], m[on_shoulder] = _NEAREST_WRIST_MM**2, _NEAREST_WRIST_MM
    outside = _reach(m, a2, a3, nearest >= abs(a2 - a3) and farthest <= a2 + a3, out)

    # The shoulder's angle β of the triangle shoulder–elbow–wrist; clipping keeps unreachable poses finite:
    # they get the nearest stretched or folded arm, and a status.
    cos_beta = m2
    cos_beta += a2 * a2 - a3 * a3
    cos_beta /= m
    cos_beta *= 1.0 / (2.0 * a2)
    np.clip(cos_beta, -1.0, 1.0, out=cos_beta)
    sin_beta = np.subtract(1.0, cos_beta, out=w.d)
    sin_beta *= np.add(cos_beta, 1.0, out=w.f)
    np.sqrt(sin_beta, out=sin_beta)
    if not elbow_up:  # elbow up turns the upper arm above the wrist direction, elbow down below it
        np.negative(sin_beta, out=sin_beta)
    # The upper arm: the wrist direction turned by ±β.
    _turned_direction(wrist_r, wrist_z, cos_beta, sin_beta, out.joints_t[1], w)
    # The forearm, from the elbow to the wrist: (m − a2·cos β, a2·sin β) is (cos γ, sin γ) times the forearm's
    # length, γ the wrist's angle; the wrist direction turned by ∓γ.
    cos_beta *= -a2
    cos_beta += m
    sin_beta *= -a2
    forearm = out.joints_t[2]
    _turned_direction(wrist_r, wrist_z, cos_beta, sin_beta, forearm, w)
    np.subtract(pitch, forearm, out=out.joints_t[3])
    forearm -= out.joints_t[1]
    if not (forearm.min() > -180.0 and forearm.max() <= 180.0):  # the difference of two directions
        forearm[forearm > 180.0] -= 360.0
        forearm[forearm <= -180.0] += 360.0
    out.joints_t[4] = roll
    _check_limits(robot.limits, out)
    if outside:
        out_of_reach = out.reach_distance > _REACH_TOLERANCE_MM
        out.code[out_of_reach] = OUT_OF_REACH
        np.logical_and(m < a2 + a3, out_of_reach, out=out.too_close)


def _reach(m: np.ndarray, a2: float, a3: float, all_inside: bool, out: _Columns) -> bool:
    """How far each wrist distance ``m`` from the shoulder lies outside the shell the two links reach (mm),
    into ``out``; True when any is out of reach."""
    out.too_close.fill(False)
    reach = out.reach_distance
    if all_inside:
        reach.fill(0.0)
        return False
    np.subtract(m, a2 + a3, out=reach)
    np.maximum(reach, abs(a2 - a3) - m, out=reach)
    np.maximum(reach, 0.0, out=reach)
    return bool(reach.max() > _REACH_TOLERANCE_MM)


def _turned_direction(x: np.ndarray, y: np.ndarray, c: np.ndarray, s: np.ndarray, out: np.ndarray, w: _Scratch) -> None:
    """The direction (degrees) of the vectors (x, y) turned by the angles whose cosine and sine are
    proportional to (c, s), which must not all be zero (work arrays: ``w.f``, ``w.g``, ``w.h``)."""
    turned_x = np.multiply(x, c, out=w.f)
    turned_x -= np.multiply(y, s, out=w.g)
    turned_y = np.multiply(y, c, out=w.g)
    turned_y += np.multiply(x, s, out=w.h)
    _direction_degrees(turned_x, turned_y, out, w.h, w.mask)


def _direction_degrees(c: np.ndarray, s: np.ndarray, out: np.ndarray, work: np.ndarray, mask: np.ndarray) -> None:
    """atan2(s, c) in degrees into ``out``, from a single arctangent: atan(s / c), half a turn added behind.

    The quotient costs nothing in accuracy (the arctangent's slope is at most 1), and one arctangent is half
    the price of numpy's arctan2. c = ±0 gives ±inf and ±90°; c = s = 0 gives NaN.
    """
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        np.divide(s, c, out=out)
    np.arctan(out, out=out)
    out *= _DEG
    if not c.min() > 0.0:
        np.signbit(c, out=mask)  # -0.0 is behind too
        np.add(out, np.copysign(180.0, s, out=work), out=out, where=mask)


def _check_limits(limits: np.ndarray, out: _Columns) -> None:
    """Joint codes: OK, or JOINT_LIMIT with the lowest joint outside its limits after whole turns."""
    out.code.fill(OK)
    out.limit_joint.fill(-1)
    for j in reversed(range(5)):  # the lowest joint over its limit is the one reported
        values = out.joints_t[j]
        lo, hi = limits[j, 0] - _LIMIT_TOLERANCE_DEG, limits[j, 1] + _LIMIT_TOLERANCE_DEG
        if values.min() >= lo and values.max() <= hi:
            continue
        outside = _shift_into_limits(values, lo, hi)
        if outside is not None:
            out.limit_joint[outside] = j
            out.code[outside] = JOINT_LIMIT


def cos_sin_degrees(degrees: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Cosine and sine of ``(n,)`` degrees through the half-angle tangent.

    numpy's float64 tangent costs less than its sine and cosine together, and this is as exact (a few ulp)
    for any angle.
    """
    t = np.multiply(degrees, 0.5 * _RAD)
    np.tan(t, out=t)
    t2 = t * t
    inverse = 1.0 + t2
    np.reciprocal(inverse, out=inverse)
    np.subtract(1.0, t2, out=t2)
    t2 *= inverse
    t *= 2.0
    t *= inverse
    return t2, t


def _hold_previous(base: np.ndarray, singular: np.ndarray, seed: float) -> np.ndarray:
    """Replace the base angle of singular poses by the last defined one before them (or ``seed``)."""
    index = np.where(singular, -1, np.arange(len(base)))
    np.maximum.accumulate(index, out=index)
    return np.where(index < 0, seed, base[np.maximum(index, 0)])


def _shift_into_limits(values: np.ndarray, lo: float, hi: float) -> np.ndarray | None:
    """Move one joint's ``(n,)`` degrees by a multiple of 360° into [lo, hi] where one exists (in place).

    Returns the mask of values still outside the limits, or None when all are inside.
    """
    inside = values >= lo
    inside &= values <= hi
    if inside.all():
        return None
    # The whole turn of the value nearest to it that lands inside, from whichever side it is out.
    turned = np.where(
        values < lo, values + 360.0 * np.ceil((lo - values) / 360.0), values - 360.0 * np.ceil((values - hi) / 360.0)
    )
    outside = (turned < lo) | (turned > hi)
    outside |= inside  # values already inside stay as they are
    np.copyto(values, turned, where=~outside)
    outside &= ~inside
    return outside if outside.any() else None

"""The arm: a 5R model kept as data (DH table, limits, HOME), vectorised FK and analytic IK.

Shapes and units: joints are ``(N, 5)`` degrees (base, shoulder, elbow, wrist pitch, wrist roll); poses are
``(N, 5)`` ``[x, y, z]`` mm, ``[pitch, roll]`` degrees. A single ``(5,)`` row is accepted wherever ``(N, 5)``
is, and the result then has the same single-row shape.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from .parallel import for_row_ranges

STATUS_NAMES = ("ok", "out_of_reach", "joint_limit", "singular")
OK, OUT_OF_REACH, JOINT_LIMIT, SINGULAR = range(4)
ELBOWS = ("up", "down")
JOINT_NAMES = ("base", "shoulder", "elbow", "pitch", "roll")

# The TCP closer than this to the base axis leaves the base angle undefined (SPEC §1).
SINGULAR_RADIUS_MM = 1.0
# Room for rounding when a value sits exactly on a limit or on the edge of the reach.
_LIMIT_TOLERANCE_DEG = 1e-9
_REACH_TOLERANCE_MM = 1e-9


@dataclass(frozen=True, slots=True)
class DHRow:
    """One link of a standard Denavit–Hartenberg chain: H = Rz(θ + theta_offset)·Tz(d)·Tx(a)·Rx(alpha)."""

    joint: str
    d: float  # mm
    a: float  # mm
    alpha: float  # degrees
    theta_offset: float = 0.0  # degrees


@dataclass(frozen=True)
class RobotModel:
    """A 5R arm of the Scorbot family: a base joint, three parallel pitch joints, a wrist roll.

    The analytic IK below holds for any table of this shape (d1, a1 on the base; a2, a3 the arm links;
    d5 the tool length), so another such arm is a new table, not new code.
    """

    name: str
    dh: tuple[DHRow, ...]
    limits_deg: tuple[tuple[float, float], ...]
    home_joints_deg: tuple[float, ...]
    # How fast the arm may go (SPEC §7): per joint deg/s and deg/s², and the TCP along a path, mm/s.
    max_joint_speed: tuple[float, ...]
    max_joint_acceleration: tuple[float, ...]
    max_tcp_speed: float
    limits: np.ndarray = field(init=False, repr=False)
    home_joints: np.ndarray = field(init=False, repr=False)
    home_pose: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if len(self.dh) != 5 or len(self.limits_deg) != 5 or len(self.home_joints_deg) != 5:
            raise ValueError(f"robot {self.name!r}: a 5R model needs 5 DH rows, 5 limits and 5 home joints")
        for name in ("max_joint_speed", "max_joint_acceleration"):
            values = getattr(self, name)
            if len(values) != 5 or not all(np.isfinite(v) and v > 0 for v in values):
                raise ValueError(f"robot {self.name!r}: {name} must be 5 positive numbers, got {values!r}")
        if not (np.isfinite(self.max_tcp_speed) and self.max_tcp_speed > 0):
            raise ValueError(
                f"robot {self.name!r}: max_tcp_speed must be a positive number, got {self.max_tcp_speed!r}"
            )
        object.__setattr__(self, "limits", np.array(self.limits_deg, dtype=float))
        object.__setattr__(self, "home_joints", np.array(self.home_joints_deg, dtype=float))
        object.__setattr__(self, "home_pose", self.fk(self.home_joints))

    # -- geometry named after the analytic IK --------------------------------------------------------------
    @property
    def d1(self) -> float:
        return self.dh[0].d

    @property
    def a1(self) -> float:
        return self.dh[0].a

    @property
    def a2(self) -> float:
        return self.dh[1].a

    @property
    def a3(self) -> float:
        return self.dh[2].a

    @property
    def d5(self) -> float:
        return self.dh[4].d

    # -- forward kinematics ---------------------------------------------------------------------------------
    def link_transforms(self, joints: np.ndarray) -> np.ndarray:
        """``(N, 5)`` degrees -> ``(N, 5, 4, 4)``: each link's DH matrix, straight from the table."""
        q = np.radians(_as_rows(joints, "joints") + [row.theta_offset for row in self.dh])
        ct, st = np.cos(q), np.sin(q)
        alpha = np.radians([row.alpha for row in self.dh])
        ca, sa = np.cos(alpha), np.sin(alpha)
        h = np.zeros(q.shape + (4, 4))
        h[..., 0, 0] = ct
        h[..., 0, 1] = -st * ca
        h[..., 0, 2] = st * sa
        h[..., 0, 3] = ct * [row.a for row in self.dh]
        h[..., 1, 0] = st
        h[..., 1, 1] = ct * ca
        h[..., 1, 2] = -ct * sa
        h[..., 1, 3] = st * [row.a for row in self.dh]
        h[..., 2, 1] = sa
        h[..., 2, 2] = ca
        h[..., 2, 3] = [row.d for row in self.dh]
        h[..., 3, 3] = 1.0
        return h

    def frames(self, joints: np.ndarray) -> np.ndarray:
        """``(N, 5)`` degrees -> ``(N, 6, 4, 4)``: the base frame, then each link's frame in world coordinates."""
        links = self.link_transforms(joints)
        out = np.empty(links.shape[:1] + (6, 4, 4))
        out[:, 0] = np.eye(4)
        for i in range(5):  # five matrix products along the chain, each over all N poses at once
            out[:, i + 1] = out[:, i] @ links[:, i]
        return out

    def fk_frames(self, joints: np.ndarray) -> np.ndarray:
        """Joint positions for drawing the arm.

        ``(N, 5)`` degrees -> ``(N, 6, 3)`` mm: floor under the base, shoulder, elbow, wrist, wrist (roll
        frame, same point) and TCP. A ``(5,)`` input gives ``(6, 3)``.
        """
        single = np.ndim(joints) == 1
        f = self.frames(joints)
        points = f[:, :, :3, 3].copy()
        points[:, 0] = 0.0  # the base column stands on the floor below the shoulder's frame
        return points[0] if single else points

    def fk(self, joints: np.ndarray) -> np.ndarray:
        """``(N, 5)`` joints, degrees -> ``(N, 5)`` poses: x, y, z mm, pitch (wrapped to (-180, 180]), roll degrees."""
        single = np.ndim(joints) == 1
        q = _as_rows(joints, "joints")
        tool = self.frames(q)[:, 5]
        base = np.radians(q[:, 0])
        approach = tool[:, :3, 2]  # the tool's z axis points out of the gripper
        radial = approach[:, 0] * np.cos(base) + approach[:, 1] * np.sin(base)
        poses = np.empty((len(q), 5))
        poses[:, :3] = tool[:, :3, 3]
        poses[:, 3] = wrap_degrees(np.degrees(np.arctan2(approach[:, 2], radial)))
        poses[:, 4] = q[:, 4]
        return poses[0] if single else poses

    # -- inverse kinematics ---------------------------------------------------------------------------------
    def ik(
        self, poses: np.ndarray, elbow: str = "up", seed_base: float | None = None, out: np.ndarray | None = None
    ) -> IKSolution:
        """Analytic IK of SPEC §1 for ``(N, 5)`` poses -> :class:`IKSolution` with ``(N, 5)`` degrees.

        ``seed_base`` (degrees) is the base angle held on the base axis before any defined one; by default
        HOME's. Singular poses keep the previous pose's base angle. ``out``, an ``(N, 5)`` float64 array whose
        columns are contiguous (column-major), receives the joints.
        """
        if elbow not in ELBOWS:
            raise ValueError(f"elbow must be 'up' or 'down', got {elbow!r}")
        p = _as_rows(poses, "poses")
        seed = float(self.home_joints[0] if seed_base is None else seed_base)
        if not np.isfinite(seed):
            raise ValueError(f"seed_base must be a finite angle in degrees, got {seed_base!r}")
        if out is not None and (out.shape != p.shape or out.dtype != np.float64 or out.strides[0] != 8):
            raise ValueError(f"out must be a column-major float64 array of shape {p.shape}")
        return _solve(self, p, elbow == "up", np.radians(seed), out)

    def solve_trusted(self, poses: np.ndarray, elbow_up: bool, seed_base: float, out: np.ndarray) -> IKSolution:
        """:meth:`ik` without argument checks, for poses the planner made itself (finite, ``(N, 5)``)."""
        return _solve(self, poses, elbow_up, np.radians(seed_base), out)

    def with_limits(
        self,
        max_joint_speed: tuple[float, ...] | None = None,
        max_joint_acceleration: tuple[float, ...] | None = None,
    ) -> RobotModel:
        """The same arm with other joint speed (deg/s) and acceleration (deg/s²) limits (a workspace's
        ``[limits]``); None keeps the table's."""
        return replace(
            self,
            max_joint_speed=tuple(max_joint_speed or self.max_joint_speed),
            max_joint_acceleration=tuple(max_joint_acceleration or self.max_joint_acceleration),
        )

    def __repr__(self) -> str:
        return f"RobotModel({self.name!r})"


@dataclass(frozen=True, slots=True)
class IKSolution:
    """Joints for each pose, with a status per pose (never a silent NaN).

    joints ``(N, 5)`` degrees; code ``(N,)`` uint8 index into STATUS_NAMES; reach_distance ``(N,)`` mm, how far
    the wrist centre lies outside the reachable shell (0 inside); limit_joint ``(N,)`` int8, the first joint
    outside its limits (0-based, -1 none).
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
        code = int(self.code[i])
        if code == OUT_OF_REACH:
            side = "too close to the shoulder" if self.too_close[i] else "too far"
            return f"out of reach: {self.reach_distance[i]:.1f} mm {side}"
        if code == JOINT_LIMIT:
            j = int(self.limit_joint[i])
            value = self.joints[i, j]
            lo, hi = self.robot.limits[j]
            bound = hi if value > hi else lo
            return (
                f"joint {j + 1} ({JOINT_NAMES[j]}) at {value:.1f}° is beyond its limit of {bound:+.0f}° "
                f"({lo:+.0f}° … {hi:+.0f}°)"
            )
        if code == SINGULAR:
            return f"on the base axis (within {SINGULAR_RADIUS_MM:g} mm): base angle held at {self.joints[i, 0]:.1f}°"
        return "reachable"


_DEG = 180.0 / np.pi
_RAD = np.pi / 180.0


@dataclass(slots=True)
class _IKArrays:
    """The output columns of one IK call, written block by block."""

    joints_t: np.ndarray  # (5, n) degrees
    code: np.ndarray  # (n,) uint8
    reach_distance: np.ndarray  # (n,) mm
    limit_joint: np.ndarray  # (n,) int8
    too_close: np.ndarray  # (n,) bool

    @classmethod
    def empty(cls, n: int) -> _IKArrays:
        return cls(
            np.empty((5, n)),
            np.empty(n, dtype=np.uint8),
            np.empty(n),
            np.empty(n, dtype=np.int8),
            np.empty(n, dtype=bool),
        )

    def rows(self, part: slice) -> _IKArrays:
        return _IKArrays(
            self.joints_t[:, part],
            self.code[part],
            self.reach_distance[part],
            self.limit_joint[part],
            self.too_close[part],
        )

    def scatter(self, rows: np.ndarray, part: _IKArrays) -> None:
        self.joints_t[:, rows] = part.joints_t
        self.code[rows] = part.code
        self.reach_distance[rows] = part.reach_distance
        self.limit_joint[rows] = part.limit_joint
        self.too_close[rows] = part.too_close


def _solve(robot: RobotModel, p: np.ndarray, elbow_up: bool, seed: float, joints: np.ndarray | None) -> IKSolution:
    n = len(p)
    # Column-major: every step below reads and writes contiguous memory.
    pose_t = p.T if p.strides[0] == p.itemsize else np.asfortranarray(p).T
    out = _IKArrays(
        np.empty((5, n)) if joints is None else joints.T,
        np.empty(n, dtype=np.uint8),
        np.empty(n),
        np.empty(n, dtype=np.int8),
        np.empty(n, dtype=bool),
    )
    singular = np.empty(n, dtype=bool)

    def solve_rows(a: int, b: int) -> None:
        x, y = pose_t[0, a:b], pose_t[1, a:b]
        rxy = x * x
        rxy += y * y
        np.sqrt(rxy, out=rxy)
        np.less(rxy, SINGULAR_RADIUS_MM, out=singular[a:b])
        rxy -= robot.a1
        _solve_rows(robot, pose_t[:, a:b], np.arctan2(y, x), rxy, elbow_up, out.rows(slice(a, b)))

    for_row_ranges(n, solve_rows)
    if singular.any():
        # On the base axis atan2 means nothing: keep the base angle of the pose before (or the seed) instead.
        rows = np.flatnonzero(singular)
        held = _hold_previous(out.joints_t[0], singular, seed * _DEG)[rows]
        c, s = cos_sin_degrees(held)
        r = pose_t[0, rows] * c + pose_t[1, rows] * s - robot.a1
        part = _IKArrays.empty(len(rows))
        _solve_rows(robot, pose_t[:, rows], held * _RAD, r, elbow_up, part)
        # With the base angle made up, a joint limit there means nothing: the base axis is the problem.
        part.code[part.code != OUT_OF_REACH] = SINGULAR
        out.scatter(rows, part)
    return IKSolution(robot, out.joints_t.T, out.code, out.reach_distance, out.limit_joint, out.too_close)


def _solve_rows(
    robot: RobotModel, pose_t: np.ndarray, base: np.ndarray, r: np.ndarray, elbow_up: bool, out: _IKArrays
) -> None:
    """Joints of ``(5, b)`` poses into ``out``, given their base angle (radians) and reach ``r`` (mm) along it."""
    z, pitch_deg, roll = pose_t[2], pose_t[3], pose_t[4]
    cos_pitch, sin_pitch = cos_sin_degrees(pitch_deg)
    wrist_r = cos_pitch
    wrist_r *= -robot.d5
    wrist_r += r
    wrist_z = sin_pitch
    wrist_z *= -robot.d5
    wrist_z += z
    wrist_z -= robot.d1
    m2 = wrist_r * wrist_r
    m2 += wrist_z * wrist_z
    m = np.sqrt(m2)

    a2, a3 = robot.a2, robot.a3
    reach = out.reach_distance
    np.maximum(m - (a2 + a3), abs(a2 - a3) - m, out=reach)
    np.maximum(reach, 0.0, out=reach)
    out_of_reach = reach > _REACH_TOLERANCE_MM

    # Clipping keeps unreachable poses finite: they get the nearest stretched or folded arm, and a status.
    cos_beta = m2
    cos_beta += a2 * a2 - a3 * a3
    cos_beta /= np.maximum(m, 1e-12)
    cos_beta *= 1.0 / (2.0 * a2)
    np.clip(cos_beta, -1.0, 1.0, out=cos_beta)
    shoulder = np.arctan2(wrist_z, wrist_r)
    beta = np.arccos(cos_beta)  # the triangle's angle at the shoulder
    # The angle at the wrist comes from the elbow's place, not from a second arccos: the forearm then points
    # exactly at the wrist even where a stretched arm makes the angles ill-conditioned.
    sin_beta = 1.0 - cos_beta
    sin_beta *= 1.0 + cos_beta
    np.sqrt(sin_beta, out=sin_beta)
    sin_beta *= a2
    cos_beta *= -a2
    cos_beta += m
    elbow = np.arctan2(sin_beta, cos_beta)
    elbow += beta
    if elbow_up:
        shoulder += beta
        np.negative(elbow, out=elbow)
    else:
        shoulder -= beta

    joints = out.joints_t
    np.multiply(base, _DEG, out=joints[0])
    np.multiply(shoulder, _DEG, out=joints[1])
    np.multiply(elbow, _DEG, out=joints[2])
    np.subtract(pitch_deg, joints[1], out=joints[3])
    joints[3] -= joints[2]
    joints[4] = roll

    out.code.fill(OK)
    out.limit_joint.fill(-1)
    for j in reversed(range(5)):  # the lowest joint over its limit is the one reported
        outside = _shift_into_limits(joints[j], robot.limits[j])
        if outside is not None:
            out.limit_joint[outside] = j
            out.code[outside] = JOINT_LIMIT
    if out_of_reach.any():
        out.code[out_of_reach] = OUT_OF_REACH
        np.logical_and(m < a2 + a3, out_of_reach, out=out.too_close)
    else:
        out.too_close.fill(False)


def cos_sin_degrees(degrees: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Cosine and sine of ``(n,)`` degrees through the half-angle tangent.

    numpy's float64 tangent is vectorised while its sine and cosine are not: this is several times faster and
    as exact (a few ulp) for any angle.
    """
    t = np.multiply(degrees, 0.5 * _RAD)
    np.tan(t, out=t)
    t2 = t * t
    inverse = 1.0 + t2
    np.reciprocal(inverse, out=inverse)
    t2 *= -1.0
    t2 += 1.0
    t2 *= inverse
    t *= 2.0
    t *= inverse
    return t2, t


def _hold_previous(base: np.ndarray, singular: np.ndarray, seed: float) -> np.ndarray:
    """Replace the base angle of singular poses by the last defined one before them (or ``seed``)."""
    index = np.where(singular, -1, np.arange(len(base)))
    np.maximum.accumulate(index, out=index)
    return np.where(index < 0, seed, base[np.maximum(index, 0)])


def _shift_into_limits(values: np.ndarray, limits: np.ndarray) -> np.ndarray | None:
    """Move one joint's ``(n,)`` degrees by a multiple of 360° into its limits where one exists (in place).

    Returns the mask of values still outside the limits, or None when all are inside.
    """
    lo, hi = limits[0] - _LIMIT_TOLERANCE_DEG, limits[1] + _LIMIT_TOLERANCE_DEG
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


def wrap_degrees(angles: np.ndarray) -> np.ndarray:
    """Angles in degrees wrapped to (-180, 180]."""
    return angles - 360.0 * np.ceil((np.asarray(angles) - 180.0) / 360.0)


def _as_rows(values: np.ndarray, name: str) -> np.ndarray:
    """Validate a ``(5,)`` or ``(N, 5)`` finite array and return it as ``(N, 5)`` float64."""
    try:
        a = np.asarray(values, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numbers, got {values!r:.80}") from exc
    if a.ndim == 1:
        a = a[None, :]
    if a.ndim != 2 or a.shape[1] != 5:
        raise ValueError(f"{name} must have shape (N, 5) or (5,), got {np.shape(values)}")
    if not np.isfinite(a).all():
        bad = np.argwhere(~np.isfinite(a))[0]
        raise ValueError(f"{name} must be finite, got {a[bad[0], bad[1]]} at row {bad[0]}, column {bad[1]}")
    return a


ER4PC_TABLE = dict(
    name="er4pc",
    dh=(
        DHRow("base", d=349.0, a=16.0, alpha=90.0),
        DHRow("shoulder", d=0.0, a=221.0, alpha=0.0),
        DHRow("elbow", d=0.0, a=221.0, alpha=0.0),
        DHRow("pitch", d=0.0, a=0.0, alpha=90.0, theta_offset=90.0),
        DHRow("roll", d=145.125, a=0.0, alpha=0.0),
    ),
    # ER-4PC user manual
    limits_deg=((-155.0, 155.0), (-35.0, 130.0), (-130.0, 130.0), (-130.0, 130.0), (-570.0, 570.0)),
    # The ER-4pc joint limits of the ROS 2 scorbot_ros2 MoveIt configuration (joint_limits.yaml), conservative:
    # 0.35, 0.45, 0.45, 1.4, 1.8 rad/s and 1, 1, 1, 3, 3 rad/s², in whole degrees.
    max_joint_speed=(20.0, 26.0, 26.0, 80.0, 103.0),
    max_joint_acceleration=(57.0, 57.0, 57.0, 172.0, 172.0),
    # ER-4u user manual: the maximum path velocity.
    max_tcp_speed=600.0,
)


def _er4pc_home() -> tuple[float, ...]:
    """HOME is defined by its pose (SPEC §1); its joints are the elbow-up solution of that pose."""
    provisional = RobotModel(**ER4PC_TABLE, home_joints_deg=(0.0, 120.22, -94.96, -88.80, 0.0))
    solution = provisional.ik(np.array([169.3, 0.0, 504.328, -63.5477, 0.0]), elbow="up")
    return tuple(float(v) for v in solution.joints[0])


_ER4PC_HOME = _er4pc_home()


def ER4PC() -> RobotModel:  # noqa: N802 - reads as the arm's name, like a class
    """The Scorbot ER-4PC (SPEC §1)."""
    return RobotModel(**ER4PC_TABLE, home_joints_deg=_ER4PC_HOME)

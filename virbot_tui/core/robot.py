"""The arm: a 5R model kept as data (DH table, limits, HOME), vectorised FK and analytic IK.

Shapes and units: joints are ``(N, 5)`` degrees (base, shoulder, elbow, wrist pitch, wrist roll); poses are
``(N, 5)`` ``[x, y, z]`` mm, ``[pitch, roll]`` degrees. A single ``(5,)`` row is accepted wherever ``(N, 5)``
is, and the result then has the same single-row shape.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from .arrays import LARGEST_MAGNITUDE, check_range, real_array, real_scalar, show
from .ik import (  # noqa: F401 - the statuses are the arm's vocabulary: importable from here
    JOINT_LIMIT,
    JOINT_NAMES,
    OK,
    OUT_OF_REACH,
    SINGULAR,
    SINGULAR_RADIUS_MM,
    STATUS_NAMES,
    IKSolution,
    cos_sin_degrees,
    solve,
)
from .parallel import for_row_ranges

ELBOWS = ("up", "down")


@dataclass(frozen=True, slots=True)
class DHRow:
    """One link of a standard Denavit–Hartenberg chain: H = Rz(θ + theta_offset)·Tz(d)·Tx(a)·Rx(alpha)."""

    joint: str
    d: float  # mm
    a: float  # mm
    alpha: float  # degrees
    theta_offset: float = 0.0  # degrees


@dataclass(frozen=True, slots=True)
class PlanarChain:
    """The closed-form FK of a 5R table of the Scorbot family, read from the table: a base joint about the
    vertical (α1 = ±90°, no offset), three pitch joints about parallel horizontal axes (α2 = α3 = 0, α4 =
    ±90°, a4 = 0) and a roll about the tool axis (α5 = 0, a5 = 0). Any lengths d1 … d5, a1 … a3 and angle
    offsets of joints 2 … 5.

    The arm then lies in the vertical plane of the base angle, shifted sideways by ``lateral`` (d2 + d3 + d4),
    and its three pitch links make angles with the horizontal that are sums of joint angles, so that a
    pose is four cosines and sines and a few products, not five 4×4 matrix products (some 20× faster; they
    agree to a few ulp). In that plane the upper arm is at ``side·θ2 + shoulder`` degrees, the forearm at
    ``side·(θ2 + θ3) + elbow`` and the tool, the pitch, at ``side·(θ2 + θ3 + θ4) + pitch``.
    """

    d1: float
    a1: float
    a2: float
    a3: float
    d5: float
    lateral: float  # mm along the pitch axes, from the base's plane
    side: float  # +1 when α1 = +90° (the pitch axes point along -y at base angle 0), -1 when α1 = -90°
    shoulder: float  # degrees: the constant parts of the three link angles
    elbow: float
    pitch: float

    @classmethod
    def of(cls, dh: tuple[DHRow, ...]) -> PlanarChain | None:
        base, upper, fore, wrist, roll = dh
        if not (
            abs(base.alpha) == 90.0
            and base.theta_offset == 0.0
            and upper.alpha == fore.alpha == roll.alpha == 0.0
            and abs(wrist.alpha) == 90.0
            and wrist.a == roll.a == 0.0
        ):
            return None
        side = 1.0 if base.alpha > 0 else -1.0
        tool = 1.0 if wrist.alpha > 0 else -1.0
        # The tool axis is frame 4's z: Rx(α4) turns it a quarter turn back from the link direction.
        return cls(
            d1=base.d,
            a1=base.a,
            a2=upper.a,
            a3=fore.a,
            d5=roll.d,
            lateral=upper.d + fore.d + wrist.d,
            side=side,
            shoulder=side * upper.theta_offset,
            elbow=side * (upper.theta_offset + fore.theta_offset),
            pitch=side * (upper.theta_offset + fore.theta_offset + wrist.theta_offset - 90.0 * tool),
        )

    def poses(self, joints: np.ndarray, out: np.ndarray) -> None:
        """``(n, 5)`` degrees (any layout) -> ``(n, 5)`` poses into ``out`` (x, y, z mm, pitch wrapped to
        (-180, 180], roll degrees)."""
        q = joints.T
        arm = np.add(q[1], q[2])
        upper = np.multiply(q[1], self.side)
        upper += self.shoulder
        fore = np.multiply(arm, self.side)
        fore += self.elbow
        arm += q[3]
        arm *= self.side
        arm += self.pitch  # the tool's angle with the horizontal, unwrapped
        out_t = out.T
        radial, z = out_t[0], out_t[2]
        np.copyto(z, self.d1)
        radial[:] = self.a1
        for length, angle in ((self.a2, upper), (self.a3, fore), (self.d5, arm)):
            c, s = cos_sin_degrees(angle)
            c *= length
            s *= length
            radial += c
            z += s
        out_t[3] = wrap_degrees(arm)
        out_t[4] = q[4]
        c, s = cos_sin_degrees(q[0])
        x, y = out_t[0], out_t[1]
        np.multiply(radial, s, out=y)  # radial is x's column: y first
        x *= c
        if self.lateral:
            shift = self.side * self.lateral  # the pitch axes' direction at the base angle is side·(s, -c)
            x += shift * s
            y -= shift * c


@dataclass(frozen=True, slots=True)
class CollisionModel:
    """The arm's volume for collision checks (mm): a capsule (a segment with a radius) along each moving link,
    and the base column standing on the table.

    The capsules run shoulder → elbow (upper arm), elbow → wrist (forearm) and wrist → TCP (gripper); the
    gripper's is shortened by its radius so that its rounded end is the fingertips, at the TCP. The base
    column is a vertical capsule on the base axis from the table (z = 0) up to ``base_height``, rounded end
    included.
    """

    upper_arm_radius: float
    forearm_radius: float
    gripper_radius: float
    base_radius: float
    base_height: float

    def __post_init__(self) -> None:
        values = {name: getattr(self, name) for name in self.__slots__}
        bad = [name for name, value in values.items() if not (isinstance(value, (int, float)) and 0 < value < 1e4)]
        if bad:
            raise ValueError(
                f"collision model: {bad[0]} must be a length in mm above 0 and below 10000, got {values[bad[0]]!r}"
            )
        if self.base_height < self.base_radius:
            raise ValueError(
                f"collision model: base_height {self.base_height:g} mm is below the base's radius "
                f"{self.base_radius:g} mm"
            )

    @property
    def link_radii(self) -> tuple[float, float, float]:
        """Upper arm, forearm, gripper."""
        return (self.upper_arm_radius, self.forearm_radius, self.gripper_radius)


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
    # How fast the arm may go (REFERENCE §7): per joint deg/s and deg/s², and the TCP along a path, mm/s.
    max_joint_speed: tuple[float, ...]
    max_joint_acceleration: tuple[float, ...]
    max_tcp_speed: float
    collision: CollisionModel | None = None  # None: the arm is not checked against the world
    # The closed form of the table's FK, None when the table is not of the family (the DH matrices then).
    chain: PlanarChain | None = field(init=False, repr=False, compare=False)
    limits: np.ndarray = field(init=False, repr=False)
    home_joints: np.ndarray = field(init=False, repr=False)
    home_pose: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        who = f"robot {show(self.name)}"
        if len(self.dh) != 5 or not all(isinstance(row, DHRow) for row in self.dh):
            raise ValueError(f"{who}: a 5R model needs 5 DHRow rows, got {show(self.dh)}")
        table = real_array([[row.d, row.a, row.alpha, row.theta_offset] for row in self.dh], f"{who}: dh")
        check_range(table, f"{who}: dh (columns d, a, alpha, theta_offset)")
        if not (self.a2 > 0 and self.a3 > 0):
            raise ValueError(f"{who}: the arm links need lengths a2, a3 > 0, got {self.a2:g} and {self.a3:g}")
        limits = real_array(self.limits_deg, f"{who}: limits_deg")
        if limits.shape != (5, 2):
            raise ValueError(f"{who}: limits_deg must be 5 (low, high) pairs, got shape {limits.shape}")
        check_range(limits, f"{who}: limits_deg", unit=" degrees")
        if not (limits[:, 0] < limits[:, 1]).all():
            j = int(np.argmin(limits[:, 0] < limits[:, 1]))
            raise ValueError(f"{who}: joint {j + 1}'s limits must be low < high, got {limits[j].tolist()}")
        home = real_array(self.home_joints_deg, f"{who}: home_joints_deg")
        if home.shape != (5,):
            raise ValueError(f"{who}: home_joints_deg must be 5 angles, got shape {home.shape}")
        check_range(home, f"{who}: home_joints_deg", unit=" degrees")
        for name in ("max_joint_speed", "max_joint_acceleration"):
            values = real_array(getattr(self, name), f"{who}: {name}")
            check_range(values, f"{who}: {name}")
            if values.shape != (5,) or not (values > 0).all():
                raise ValueError(f"{who}: {name} must be 5 positive numbers, got {show(getattr(self, name))}")
        if not real_scalar(self.max_tcp_speed, f"{who}: max_tcp_speed", LARGEST_MAGNITUDE) > 0:
            raise ValueError(f"{who}: max_tcp_speed must be a positive number, got {show(self.max_tcp_speed)}")
        object.__setattr__(self, "chain", PlanarChain.of(self.dh))
        object.__setattr__(self, "limits", limits.copy())
        object.__setattr__(self, "home_joints", home.copy())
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
    def frames(self, joints: np.ndarray) -> np.ndarray:
        """``(N, 5)`` degrees -> ``(N, 6, 4, 4)``: the base frame, then each link's frame in world coordinates."""
        return self._frames(_as_rows(joints, "joints")[0])

    def fk_frames(self, joints: np.ndarray) -> np.ndarray:
        """Joint positions for drawing the arm.

        Parameters
        ----------
        joints : array_like, (N, 5) or (5,)
            Joint angles in degrees (base, shoulder, elbow, pitch, roll), finite and within ±1e9.

        Returns
        -------
        ndarray, (N, 6, 3) or (6, 3)
            Points in mm: the floor under the base, shoulder, elbow, wrist, wrist again (the roll frame, the
            same point) and the TCP.

        Raises
        ------
        ValueError
            ``joints`` of another shape, not real numbers, or a value not finite or beyond ±1e9, named with its
            row and column.
        """
        q, single = _as_rows(joints, "joints")
        points = self._frames(q)[:, :, :3, 3].copy()
        points[:, 0] = 0.0  # the base column stands on the floor below the shoulder's frame
        return points[0] if single else points

    def fk(self, joints: np.ndarray) -> np.ndarray:
        """Forward kinematics: the TCP's pose for each row of joints.

        Parameters
        ----------
        joints : array_like, (N, 5) or (5,)
            Joint angles in degrees (base, shoulder, elbow, pitch, roll), finite and within ±1e9.

        Returns
        -------
        ndarray, (N, 5) or (5,)
            Poses: x, y, z in mm, pitch in degrees wrapped to (-180, 180], roll in degrees.

        Raises
        ------
        ValueError
            ``joints`` of another shape, not real numbers (a masked array too), or a value not finite or beyond
            ±1e9, named with its row and column.

        Examples
        --------
        >>> ER4PC().fk([0, 0, 0, 0, 0]).round(3).tolist()
        [603.125, 0.0, 349.0, 0.0, 0.0]
        """
        q, single = _as_rows(joints, "joints")
        poses = self.fk_trusted(q)
        return poses[0] if single else poses

    def fk_trusted(self, joints: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """:meth:`fk` without argument checks, for the core's own ``(N, 5)`` float64 joints (any layout), into
        ``out`` (``(N, 5)``, any layout) or a new array.

        An arm of the family (:class:`PlanarChain`) is solved in closed form, over the cores in cache-sized
        blocks; any other table by the product of its DH matrices."""
        out = np.empty((len(joints), 5)) if out is None else out
        chain = self.chain
        if chain is None:
            out[:] = self._fk_by_matrices(joints)
        else:
            for_row_ranges(len(joints), lambda a, b: chain.poses(joints[a:b], out[a:b]))
        return out

    def _fk_by_matrices(self, q: np.ndarray) -> np.ndarray:
        tool = self._frames(q)[:, 5]
        base = np.radians(q[:, 0])
        approach = tool[:, :3, 2]  # the tool's z axis points out of the gripper
        radial = approach[:, 0] * np.cos(base) + approach[:, 1] * np.sin(base)
        poses = np.empty((len(q), 5))
        poses[:, :3] = tool[:, :3, 3]
        poses[:, 3] = wrap_degrees(np.degrees(np.arctan2(approach[:, 2], radial)))
        poses[:, 4] = q[:, 4]
        return poses

    def _link_transforms(self, q_deg: np.ndarray) -> np.ndarray:
        """``(N, 5)`` degrees -> ``(N, 5, 4, 4)``: each link's DH matrix, straight from the table."""
        q = np.radians(q_deg + [row.theta_offset for row in self.dh])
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

    def _frames(self, q_deg: np.ndarray) -> np.ndarray:
        links = self._link_transforms(q_deg)
        out = np.empty(links.shape[:1] + (6, 4, 4))
        out[:, 0] = np.eye(4)
        for i in range(5):  # five matrix products along the chain, each over all N poses at once
            out[:, i + 1] = out[:, i] @ links[:, i]
        return out

    # -- inverse kinematics ---------------------------------------------------------------------------------
    def ik(
        self, poses: np.ndarray, elbow: str = "up", seed_base: float | None = None, out: np.ndarray | None = None
    ) -> IKSolution:
        """Inverse kinematics in closed form (REFERENCE §1): the joints that put the TCP at each pose.

        Parameters
        ----------
        poses : array_like, (N, 5) or (5,)
            x, y, z in mm, pitch and roll in degrees; every value finite and within ±1e9.
        elbow : {"up", "down"}
            Which of the two solutions of the elbow to take.
        seed_base : float, optional
            The base angle (degrees) held on the base axis, where it is undefined, before any defined one;
            HOME's by default. Later singular poses keep the previous pose's base angle.
        out : ndarray, (N, 5) float64, optional
            Receives the joints (any memory layout); after a ValueError it may hold some rows' joints.

        Returns
        -------
        IKSolution
            ``joints`` (N, 5) degrees (one row for a single pose) and, per pose, a status (``code``: ok,
            unreachable, joint limit, singular), how far outside the reach it is (mm) and the first joint
            beyond its limits. An unreachable pose is a status, never an exception or a silent NaN.

        Raises
        ------
        ValueError
            ``elbow`` not "up" or "down", ``out`` unfit, or ``poses`` of another shape, not real numbers, or
            with a value not finite or beyond ±1e9, named with its row and column.

        Examples
        --------
        >>> robot = ER4PC()
        >>> robot.ik(robot.fk([10, 40, -60, -70, 5])).joints.round(6).tolist()
        [[10.0, 40.0, -60.0, -70.0, 5.0]]
        """
        if not isinstance(elbow, str) or elbow not in ELBOWS:
            raise ValueError(f"elbow must be 'up' or 'down', got {show(elbow)}")
        p, _ = _as_rows(poses, "poses", ranged=False)  # the range is looked at block by block by the solve
        seed = self.home_joints[0] if seed_base is None else real_scalar(seed_base, "seed_base", LARGEST_MAGNITUDE)
        if out is not None and not (
            isinstance(out, np.ndarray) and out.shape == p.shape and out.dtype == np.float64 and out.flags.writeable
        ):
            got = f"{out.dtype} {out.shape}" if isinstance(out, np.ndarray) else show(out)
            raise ValueError(f"out must be a writeable float64 array of shape {p.shape}, got {got}")
        solution, screened = solve(self, p, elbow == "up", float(seed), out)
        if screened:
            check_range(p, "poses")  # raises, naming the first unusable value and its place
        return solution

    def solve_trusted(self, poses: np.ndarray, elbow_up: bool, seed_base: float, out: np.ndarray) -> IKSolution:
        """:meth:`ik` without argument checks, for the planner's own ``(N, 5)`` float64 poses and ``out``.

        A pose with a value that is not finite or beyond ±1e9 gets no error here but a status: out of reach,
        at an infinite distance (its joints are those of HOME's pose).
        """
        return solve(self, poses, elbow_up, seed_base, out)[0]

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


def joint_rate(degrees: float, unit: str = "s") -> str:
    """A joint's speed (``unit`` "s", deg/s) or acceleration ("s²", deg/s²) as a person reads it, in both units
    to two decimals and three digits: "25.78°/s (0.45 rad/s)"."""
    return f"{degrees:.2f}°/{unit} ({np.radians(degrees):.3g} rad/{unit})"


def wrap_degrees(angles: np.ndarray) -> np.ndarray:
    """Angles in degrees wrapped to (-180, 180]."""
    return angles - 360.0 * np.ceil((np.asarray(angles) - 180.0) / 360.0)


def _as_rows(values: object, name: str, ranged: bool = True) -> tuple[np.ndarray, bool]:
    """A ``(5,)`` or ``(N, 5)`` array of numbers as ``(N, 5)`` float64, and whether it was a single row;
    ValueError naming ``name``, the value and its place otherwise. The numbers must be finite and within
    ±1e9 unless ``ranged`` is False (the caller looks at the range itself)."""
    a = real_array(values, name)
    single = a.ndim == 1
    rows = a[None, :] if single else a
    if rows.ndim != 2 or rows.shape[1] != 5:
        raise ValueError(f"{name} must have shape (N, 5) or (5,), got {a.shape}")
    if ranged:
        check_range(rows, name)
    return rows, single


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
    # The ER-4pc joint limits of the ROS 2 scorbot_ros2 MoveIt configuration (joint_limits.yaml, the same as
    # its er_4pc_calibration.yaml), exactly as given there in rad/s and rad/s²: never rounded up (26°/s would be
    # above the 0.45 rad/s, 25.78°/s, that the controller enforces).
    max_joint_speed=tuple(np.degrees((0.35, 0.45, 0.45, 1.4, 1.8)).tolist()),
    max_joint_acceleration=tuple(np.degrees((1.0, 1.0, 1.0, 3.0, 3.0)).tolist()),
    # ER-4u user manual: the maximum path velocity.
    max_tcp_speed=600.0,
    # Estimated from the ER-4u/ER-4PC manual's photographs and overall drawing (no drawing gives the link
    # widths), each rounded up, so the checks err on the side of a collision:
    collision=CollisionModel(
        upper_arm_radius=45.0,  # the upper arm's casing, about 80 mm across
        forearm_radius=40.0,  # the forearm, about 70 mm across
        # the gripper body and its open fingers: the manual gives a 75 mm opening without the pads
        gripper_radius=40.0,
        # The base housing under the shoulder, about 160 mm across; it stops well below the shoulder axis
        # (349 mm), where the turning upper body is narrower and the upper arm's own capsule begins.
        base_radius=80.0,
        base_height=220.0,
    ),
)


def _er4pc_home() -> tuple[float, ...]:
    """HOME is defined by its pose (REFERENCE §1); its joints are the elbow-up solution of that pose."""
    provisional = RobotModel(**ER4PC_TABLE, home_joints_deg=(0.0, 120.22, -94.96, -88.80, 0.0))
    solution = provisional.ik(np.array([169.3, 0.0, 504.328, -63.5477, 0.0]), elbow="up")
    return tuple(float(v) for v in solution.joints[0])


_ER4PC_HOME = _er4pc_home()


def ER4PC() -> RobotModel:  # noqa: N802 - reads as the arm's name, like a class
    """The Scorbot ER-4PC (REFERENCE §1)."""
    return RobotModel(**ER4PC_TABLE, home_joints_deg=_ER4PC_HOME)

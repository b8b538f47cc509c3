"""The app's planning jobs, Textual-free: the program's full check, and the draft curve of the Control Points list.

``program_job`` and ``draft_job`` capture a session's inputs on the UI thread and return the work, which the
app runs outside its key handlers (``tui.latest_only.LatestOnly``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ...core import Approach, RobotModel, TaughtPoint
from ...core.collision import World
from ...core.curves import CoincidentPoints, smooth_curve
from ...core.diagnostics import Diagnostic
from ...core.language import MIN_GS_POINTS
from ...core.planning.control_points import NO_SUCH_POINT, solve_control_points
from ...core.plot import Scene, ghost_strokes, scene_bounds
from ...core.workspace import Workspace

if TYPE_CHECKING:
    from ...core.check import CheckResult
    from .session import Session

SMALL_DRAFT_SAMPLES = 100_000  # a draft this small takes a few milliseconds: no thread for it


@dataclass(frozen=True, eq=False)
class Layer:
    """What one source puts in the views: a path and the poses its control points ask for, with their state.

    The bounds and the distance along the path are worked out once per layer (in the planning thread for a
    draft), not at every frame.
    """

    path: np.ndarray  # (N, 3) mm
    poses: np.ndarray  # (M, 5)
    ok: np.ndarray  # (M,) bool
    names: list[str]
    bounds: np.ndarray | None  # (2, 3) mm, None when empty
    along: np.ndarray  # (N,) mm from the path's first sample to each sample

    @classmethod
    def of(cls, path: np.ndarray, poses: np.ndarray, ok: np.ndarray, names: list[str]) -> Layer:
        poses = np.asarray(poses, dtype=float).reshape(-1, 5)
        path = np.asarray(path, dtype=float).reshape(-1, 3)
        empty = not len(path) and not len(poses)
        bounds = (
            None
            if empty
            else scene_bounds(
                Scene(path=path, control_points=poses[:, :3], ghosts=ghost_strokes(poses) if len(poses) else None)
            )
        )
        along = np.zeros(len(path))
        if len(path) > 1:
            steps = path[1:] - path[:-1]
            lengths = np.einsum("ij,ij->i", steps, steps)  # half the time of np.linalg.norm on a million rows
            np.cumsum(np.sqrt(lengths, out=lengths), out=along[1:])
        return cls(path, poses, np.asarray(ok, dtype=bool), names, bounds, along)

    def path_thinned(self, step_mm: float) -> np.ndarray:
        """The path through samples at most about ``step_mm`` apart along it, ``(K, 3)`` mm, both ends kept.

        Drawn with a step under half a dot the picture is the one of every sample, and a million-sample path
        costs what a few thousand do. A path whose samples are farther apart than that keeps them all.
        """
        count = len(self.path)
        if count <= 2 or not step_mm > 0 or self.along[-1] / step_mm >= count:
            return self.path
        kept = np.searchsorted(self.along, np.arange(0.0, self.along[-1], step_mm))
        return self.path[np.unique(np.append(kept, count - 1))]

    @classmethod
    def of_plan(cls, result: CheckResult) -> Layer:
        if result.plan is None:
            return EMPTY
        checks = result.plan.control_points
        return cls.of(
            result.plan.samples.pose[:, :3],
            np.array([check.pose for check in checks]),
            np.array([check.ok for check in checks]),
            [check.ref.name for check in checks],
        )


EMPTY = Layer(np.empty((0, 3)), np.empty((0, 5)), np.zeros(0, dtype=bool), [], None, np.zeros(0))


# The Control Points column's words for an IK status (the reason in full is the core's, under the list).
SHORT_STATUS = {
    "ok": "reachable",
    "out_of_reach": "out of reach",
    "joint_limit": "joint limit",
    "singular": "on the base axis",
    "collision": "collision",
}


@dataclass(frozen=True, eq=False)
class Draft:
    """The Control Points list checked for one approach and elbow, and the GS curve through it.

    Compared by identity: each draft is news.
    """

    names: tuple[str, ...]
    approach: Approach
    elbow: str
    reachable: np.ndarray  # (M,) bool
    reasons: tuple[str, ...]  # "reachable", or the core's reason, which names the point
    statuses: tuple[str, ...]  # a few words: "reachable", "out of reach", …
    layer: Layer  # the GS curve (empty below MIN_GS_POINTS points) and the pose each point asks for

    @property
    def unreachable(self) -> list[tuple[str, str]]:
        return [
            (name, reason) for name, ok, reason in zip(self.names, self.reachable, self.reasons, strict=True) if not ok
        ]


def compute_draft(
    names: Sequence[str],
    points: Mapping[str, TaughtPoint],
    approach: Approach,
    elbow: str,
    granularity: int,
    tension: float,
    robot: RobotModel,
    parameterization: str = "uniform",
    world: World | None = None,
) -> Draft:
    """Validate each listed point as a GS from HOME would ask for it, in ``world`` (the table alone by default),
    and sample the curve through them."""
    solved = solve_control_points(names, points, approach, elbow, robot, world=world)
    checks, known, targets, postures = solved.checks(), solved.known, solved.targets, solved.postures
    words = {name: postures.status(i) for i, name in enumerate(known)} if postures is not None else {}
    statuses = tuple(SHORT_STATUS[words[name]] if name in words else NO_SUCH_POINT for name in names)
    reachable = np.array([ok for _, ok, _ in checks], dtype=bool)
    # Only the path's shape is drawn here: the program's plan validates the samples themselves.
    curve = np.empty((0, 3))
    if len(known) >= MIN_GS_POINTS and len(known) == len(names):
        try:
            curve = smooth_curve(targets[:, :3], granularity, tension, parameterization)
        except CoincidentPoints:  # no knots: the program's check says so
            curve = smooth_curve(targets[:, :3], granularity, tension)
    return Draft(
        tuple(names),
        approach,
        elbow,
        reachable,
        tuple(reason for _, _, reason in checks),
        statuses,
        Layer.of(curve, targets, reachable[[name in points for name in names]], known),
    )


def check_program(
    snapshot: Workspace, file_diagnostics: list[Diagnostic], robot: RobotModel, *, standing_in: bool = False
) -> CheckResult:
    """Every diagnostic of the workspace and the whole plan at full granularity.

    The app keeps the whole path for the preview and the run, so it always plans in two passes, which
    also refuses a path too long for memory; fused planning gives the same samples. ``standing_in``: the
    workspace stands in for a file that could not be opened, whose problems ``file_diagnostics`` are; its
    own empty program is not one of them.
    """
    from ...core.check import check_workspace, plan_parameters  # planning starts after the first frame

    # the arm with the speed limits of the workspace's [limits] table, as check and run plan it
    arm = robot.with_limits(**snapshot.limits)
    result = check_workspace(
        snapshot, file_diagnostics, params=plan_parameters(snapshot, strategy="two-pass"), robot=arm
    )
    if standing_in and not snapshot.program.strip():
        result.diagnostics = list(file_diagnostics)
    return result


def program_job(session: Session) -> Callable[[], CheckResult]:
    """The check of the session's program as it is now, to run in a thread (its inputs captured here)."""
    snapshot, diagnostics, robot = session.planning_snapshot(), list(session.file_diagnostics), session.robot
    standing_in = session.failed_file is not None
    return lambda: check_program(snapshot, diagnostics, robot, standing_in=standing_in)


def draft_job(session: Session) -> Callable[[], Draft]:
    """The draft of the session's Control Points list as it is now, to run in a thread."""
    workspace = session.workspace
    names, points, parameters = list(workspace.control_points), dict(workspace.points), workspace.parameters
    approach, robot, world = session.approach, session.robot, World(workspace.obstacles)
    return lambda: compute_draft(
        names,
        points,
        approach,
        parameters.elbow,
        parameters.granularity,
        parameters.tension,
        robot,
        parameters.parameterization,
        world,
    )


def draft_is_small(session: Session) -> bool:
    """Whether the draft is quick enough to plan right after the handler that asks, without a thread."""
    workspace = session.workspace
    return len(workspace.control_points) * workspace.parameters.granularity <= SMALL_DRAFT_SAMPLES

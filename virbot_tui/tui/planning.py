"""Planning off the UI thread: the program's full check, and the draft curve of the Control Points list.

Each kind of job runs in a worker thread, one at a time: requests made while one runs collapse into a
single rerun with the newest inputs, and the result of a job overtaken by a newer request is dropped,
so the screen only ever shows the latest state and a slow plan never queues up behind itself.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Generic, TypeVar

import numpy as np
from textual.app import App
from textual.timer import Timer

from ..core import Approach, RobotModel, TaughtPoint, resolve_poses
from ..core.check import CheckResult, check_workspace, plan_parameters
from ..core.collision import World
from ..core.curves import smooth_curve
from ..core.diagnostics import Diagnostic
from ..core.language import MIN_GS_POINTS
from ..core.planning import Postures, approach_pose
from ..core.plot import Scene, ghost_strokes, scene_bounds
from ..core.workspace import Workspace

Output = TypeVar("Output")


@dataclass(frozen=True)
class Layer:
    """What one source puts in the views: a path and the poses its control points ask for, with their state.

    The bounds are worked out once per layer, not at every frame.
    """

    path: np.ndarray  # (N, 3) mm
    poses: np.ndarray  # (M, 5)
    ok: np.ndarray  # (M,) bool
    names: list[str]
    bounds: np.ndarray | None  # (2, 3) mm, None when empty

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
        return cls(path, poses, np.asarray(ok, dtype=bool), names, bounds)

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


EMPTY = Layer(np.empty((0, 3)), np.empty((0, 5)), np.zeros(0, dtype=bool), [], None)


@dataclass(frozen=True)
class Draft:
    """The Control Points list checked for one approach and elbow, and the GS curve through it."""

    names: tuple[str, ...]
    approach: Approach
    elbow: str
    reachable: np.ndarray  # (M,) bool
    reasons: tuple[str, ...]  # "reachable", or why not, without the point's name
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
    """Validate each listed point as the GS would ask for it (from HOME), in ``world`` (the table alone by
    default), and sample the curve through them."""
    poses = resolve_poses({name: points[name] for name in set(names)}, robot)
    targets = np.array([approach_pose(poses[name], approach, robot.home_pose) for name in names]).reshape(-1, 5)
    if len(names):
        postures = Postures.of(targets, robot, elbow, world or World())
        reachable = postures.ok
        reasons = tuple(postures.reason(i) for i in range(len(names)))
    else:
        reachable, reasons = np.zeros(0, dtype=bool), ()
    # Only the path's shape is drawn here: the program's plan validates the samples themselves.
    curve = np.empty((0, 3))
    if len(names) >= MIN_GS_POINTS:
        try:
            curve = smooth_curve(targets[:, :3], granularity, tension, parameterization)
        except ValueError:  # two points at one place leave no knots: the program's check says so
            curve = smooth_curve(targets[:, :3], granularity, tension)
    return Draft(tuple(names), approach, elbow, reachable, reasons, Layer.of(curve, targets, reachable, list(names)))


def check_program(snapshot: Workspace, file_diagnostics: list[Diagnostic]) -> CheckResult:
    """Every diagnostic of the workspace and the whole plan at full granularity, with the arm's limits as
    its [limits] table sets them.

    The app keeps the whole path for the preview and the run, so it always plans in two passes, which
    also refuses a path too long for memory; fused planning gives the same samples.
    """
    return check_workspace(snapshot, file_diagnostics, params=plan_parameters(snapshot, strategy="two-pass"))


class LatestOnly(Generic[Output]):
    """Runs jobs in a worker thread one at a time, delivering only the newest request's result.

    ``prepare`` runs on the UI thread and captures the inputs, returning the work for the thread;
    ``deliver`` gets the output back on the UI thread; ``failed`` gets an unexpected exception's text.
    When ``small`` says the job is cheap it runs on the UI thread at once.
    """

    def __init__(
        self,
        app: App,
        name: str,
        prepare: Callable[[], Callable[[], Output]],
        deliver: Callable[[Output], None],
        failed: Callable[[str], None],
        small: Callable[[], bool] = lambda: False,
    ) -> None:
        self._app = app
        self._name = name
        self._prepare = prepare
        self._small = small
        self._deliver = deliver
        self._failed = failed
        self._running = False
        self._rerun = False
        self._timer: Timer | None = None

    @property
    def busy(self) -> bool:
        """A request is waiting for its delay, running, or queued behind the running one."""
        return self._running or self._rerun or self._timer is not None

    def request(self, delay: float = 0.0) -> None:
        """Plan again with the inputs as they are then, after ``delay`` seconds without another request."""
        if self._timer is not None:
            self._timer.stop()
            self._timer = None
        if delay > 0:
            self._timer = self._app.set_timer(delay, self._start, name=f"{self._name}-debounce")
        else:
            self._start()

    def _start(self) -> None:
        self._timer = None
        if self._running:
            self._rerun = True
            return
        self._running = True
        work = self._prepare()
        if self._small():
            # Quicker than a thread's round trip: the result makes it into the frame that shows the edit.
            self._finish(*self._outcome(work))
            return
        self._app.run_worker(
            lambda: self._app.call_from_thread(self._finish, *self._outcome(work)),
            name=self._name,
            group=self._name,
            thread=True,
            exit_on_error=False,
        )

    @staticmethod
    def _outcome(work: Callable[[], Output]) -> tuple[Output | None, str | None]:
        try:
            return work(), None
        except Exception as error:  # a planning bug must not take the editor and the user's work with it
            return None, f"{type(error).__name__}: {error}"

    def _finish(self, output: Output | None, error: str | None) -> None:
        self._running = False
        if self._rerun:
            self._rerun = False
            self._start()
        elif error is not None:
            self._failed(error)
        else:
            self._deliver(output)  # type: ignore[arg-type]

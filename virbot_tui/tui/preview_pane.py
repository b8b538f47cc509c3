"""The Preview pane: the core's braille projection of the program's path, the draft curve, the arm.

Everything is drawn at full granularity (the plot rasterises a million samples in a few array operations,
so unlike the paper's preview there is no cap). The views keep their scale while the arm moves inside
them and only grow when it leaves them, so jogging does not make the picture jump.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.widget import Widget

from ..core.plot import MIN_HEIGHT, MIN_WIDTH, Scene, ghost_strokes, render_views, scene_bounds
from .messages import DraftUpdated, PlanUpdated, PostureChanged, WorkspaceUpdated
from .pane import Pane
from .planning import EMPTY, Draft, Layer

VIEW_SETS = (("top", "side"), ("top", "front"), ("front", "side"), ("top", "front", "side"))
_BREAK = np.full((1, 3), np.nan)  # a NaN row keeps two polylines apart


def arrangement(views: int, width: int, height: int) -> bool | None:
    """True to stack the views, False to put them side by side, None when neither fits.

    A braille dot is about as wide as it is tall, so a cell is one unit wide and two tall: pick the
    arrangement whose views are least squashed.
    """
    stacked_fits = width >= MIN_WIDTH and height // views >= MIN_HEIGHT
    side_fits = (width - 2 * (views - 1)) // views >= MIN_WIDTH and height >= MIN_HEIGHT
    if not (stacked_fits or side_fits):
        return None
    stacked_score = min(width, 2 * height / views) if stacked_fits else -1
    side_score = min(width / views, 2 * height) if side_fits else -1
    return stacked_score >= side_score


class PathView(Widget):
    """The views, sized to the widget."""

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.scene = Scene()
        self.bounds: np.ndarray | None = None
        self.views: tuple[str, ...] = VIEW_SETS[0]

    def show(self, scene: Scene, bounds: np.ndarray) -> None:
        self.scene, self.bounds = scene, bounds
        self.refresh()

    def render(self) -> Text:
        width, height = self.content_size
        stacked = arrangement(len(self.views), width, height)
        if stacked is None:
            return Text("the preview needs more room", style="dim")
        return render_views(self.scene, self.views, width, height, self.bounds, stacked=stacked)


class PreviewPane(Pane):
    PANE_ID = "preview"
    PANE_TITLE = "Preview"
    PANE_KEY = "f5"
    can_focus = True
    BINDINGS = [
        Binding(
            "v",
            "cycle_views",
            "Views",
            id="preview.views",
            tooltip="show top+side, top+front, front+side or all three views",
        ),
    ]

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.program = EMPTY
        self.draft_layer = EMPTY
        self.draft: Draft | None = None
        self.samples = 0
        self._static: Scene | None = None
        self._static_bounds: np.ndarray | None = None
        self._joined: np.ndarray | None = None
        self._joined_program: np.ndarray | None = None
        self._bounds: np.ndarray | None = None

    def compose(self) -> ComposeResult:
        yield PathView(id="path-view")

    @property
    def view(self) -> PathView:
        return self.query_one("#path-view", PathView)

    def on_mount(self) -> None:
        self.redraw()

    @on(PlanUpdated)
    def plan_updated(self, event: PlanUpdated) -> None:
        self.program = Layer.of_plan(event.result)
        self.samples = len(event.result.plan.samples) if event.result.plan else 0
        self.content_changed()

    @on(DraftUpdated)
    def draft_updated(self, event: DraftUpdated) -> None:
        self.draft = event.draft
        self.draft_layer = event.draft.layer
        self.content_changed()

    @on(WorkspaceUpdated)
    def workspace_updated(self, event: WorkspaceUpdated) -> None:
        if event.parts & {"parameters", "file"}:
            self.content_changed()

    @on(PostureChanged)
    def posture_changed(self) -> None:
        self.redraw()

    def action_cycle_views(self) -> None:
        self.view.views = VIEW_SETS[(VIEW_SETS.index(self.view.views) + 1) % len(VIEW_SETS)]
        self.redraw()

    def content_changed(self) -> None:
        """The path or the control points changed: build the still part of the scene and fit the views."""
        program, draft = self.program, self.draft_layer
        poses = np.concatenate([draft.poses, program.poses])
        ghosts = ghost_strokes(poses) if self.session.workspace.parameters.ghost_gripper and len(poses) else None
        self._static = Scene(
            path=self._joined_path(),
            control_points=poses[:, :3],
            control_ok=np.concatenate([draft.ok, program.ok]),
            ghosts=ghosts,
            labels=draft.names + program.names,
            obstacles=[(box.low, box.high) for box in self.session.workspace.obstacles],
            table=True,
        )
        self._static_bounds = _union(program.bounds, draft.bounds)
        self._bounds = None
        self.redraw()

    def _joined_path(self) -> np.ndarray:
        """The program's path, a break, the draft curve: in one buffer that a new draft of the same length
        overwrites in place (a fresh array of a million rows costs more to allocate than to fill)."""
        program, draft = self.program.path, self.draft_layer.path
        if not len(draft):
            return program
        size = len(program) + 1 + len(draft)
        if self._joined is None or len(self._joined) != size or self._joined_program is not program:
            self._joined = np.empty((size, 3))
            self._joined[: len(program)] = program
            self._joined[len(program)] = _BREAK
            self._joined_program = program
        self._joined[len(program) + 1 :] = draft
        return self._joined

    def redraw(self) -> None:
        if self._static is None:
            self.content_changed()
            return
        arm = self.session.robot.fk_frames(self.session.posture)
        show_tcp = self.session.workspace.parameters.show_tcp
        scene = replace(self._static, arm=arm, tcp=arm[-1] if show_tcp else None)
        if self._bounds is None or not _inside(arm, self._bounds):
            self._bounds = _union(self._static_bounds, scene_bounds(Scene(path=arm)))
        self.view.show(scene, self._bounds)
        views = "+".join(self.view.views)
        self.set_subtitle(f"{views} · {self.samples:,} samples" if self.samples else views)


def _union(bounds: np.ndarray | None, other: np.ndarray | None) -> np.ndarray | None:
    if bounds is None or other is None:
        return other if bounds is None else bounds
    return np.stack([np.minimum(bounds[0], other[0]), np.maximum(bounds[1], other[1])])


def _inside(points: np.ndarray, bounds: np.ndarray) -> bool:
    return bool(np.all(points >= bounds[0]) and np.all(points <= bounds[1]))

"""The Preview pane: the core's braille projection of the program's path, the draft curve, the arm.

Paths are drawn through their samples under half a dot apart at the views' scale: the picture every sample
would give, at the cost of a few thousand samples however long the path (unlike the paper's preview, which
caps the samples it draws). The views keep their scale while the arm moves inside
them and only grow when it leaves them, so jogging does not make the picture jump.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np
from rich.segment import Segment
from rich.style import Style
from textual.app import ComposeResult
from textual.binding import Binding
from textual.reactive import var
from textual.strip import Strip
from textual.widget import Widget
from textual.widgets import Static

from ..core import RobotModel
from ..core.collision import Obstacle
from ..core.plot import MIN_HEIGHT, MIN_WIDTH, Scene, ghost_strokes, legend, render_lines, scene_bounds
from ..core.workspace import Parameters
from .pane import Pane
from .planning import EMPTY, Draft, Layer

if TYPE_CHECKING:
    from ..core.check import CheckResult

VIEW_SETS = (("top", "side"), ("top", "front"), ("front", "side"), ("top", "front", "side"))
LEGEND_LINES = 3  # enough for every mark in the 36 columns the preview has at 120×40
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
    """The views, sized to the widget, drawn line by line from the plot's segments (a ``Text`` of the whole
    picture would cost Textual several times the plot's own time to take apart into lines again)."""

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.scene = Scene()
        self.bounds: np.ndarray | None = None
        self.views: tuple[str, ...] = VIEW_SETS[0]
        self._strips: list[Strip] = []
        self._drawn_for: tuple[int, int] | None = None  # the size the strips were drawn at

    def show(self, scene: Scene, bounds: np.ndarray) -> None:
        self.scene, self.bounds = scene, bounds
        self._drawn_for = None
        self.refresh()

    def render_line(self, y: int) -> Strip:
        width, height = self.content_size
        if self._drawn_for != (width, height):
            self._strips = self._draw(width, height)
            self._drawn_for = (width, height)
        return self._strips[y] if y < len(self._strips) else Strip.blank(width)

    def _draw(self, width: int, height: int) -> list[Strip]:
        stacked = arrangement(len(self.views), width, height)
        if stacked is None:
            return [Strip([Segment("the preview needs more room"[:width], Style(dim=True))])]
        lines = render_lines(self.scene, self.views, width, height, self.bounds, stacked=stacked)
        return [Strip(line, width) for line in lines]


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

    # From the app:
    plan: var[CheckResult | None] = var(None, init=False)
    draft: var[Draft | None] = var(None, init=False)
    posture: var[tuple[float, ...]] = var(tuple, init=False)
    parameters: var[Parameters] = var(Parameters, init=False)
    obstacles: var[tuple[Obstacle, ...]] = var(tuple, init=False)
    gripper: var[bool | None] = var(None, init=False)  # open or closed during a run; None: not shown

    def __init__(self, robot: RobotModel, **kwargs) -> None:
        super().__init__(**kwargs)
        self.robot = robot
        self.program = EMPTY
        self.draft_layer = EMPTY
        self.samples = 0
        self._static: Scene | None = None
        self._static_bounds: np.ndarray | None = None
        self._bounds: np.ndarray | None = None
        self._thinned_for: tuple[Layer, Layer, float] | None = None  # what the scene's path was thinned for
        self._legend = ""

    def compose(self) -> ComposeResult:
        yield PathView(id="path-view")
        yield Static(id="legend")

    @property
    def view(self) -> PathView:
        return self.query_one("#path-view", PathView)

    def on_mount(self) -> None:
        self.content_changed()

    def watch_plan(self, result: CheckResult | None) -> None:
        self.program = Layer.of_plan(result) if result is not None else EMPTY
        self.samples = len(result.plan.samples) if result is not None and result.plan else 0
        self.content_changed()

    def watch_draft(self, draft: Draft | None) -> None:
        self.draft_layer = draft.layer if draft is not None else EMPTY
        self.content_changed()

    def watch_parameters(self, old: Parameters, new: Parameters) -> None:
        if (old.ghost_gripper, old.show_tcp) != (new.ghost_gripper, new.show_tcp):
            self.content_changed()

    def watch_obstacles(self) -> None:
        self.content_changed()

    def watch_posture(self) -> None:
        self.redraw()

    def watch_gripper(self) -> None:
        self.redraw()

    def on_resize(self) -> None:
        if self._static is not None:
            self.redraw()  # the key below the views fits itself to the width

    def action_cycle_views(self) -> None:
        self.view.views = VIEW_SETS[(VIEW_SETS.index(self.view.views) + 1) % len(VIEW_SETS)]
        self.redraw()

    def content_changed(self) -> None:
        """The path or the control points changed: build the still part of the scene and fit the views."""
        program, draft = self.program, self.draft_layer
        poses = np.concatenate([draft.poses, program.poses])
        ghosts = ghost_strokes(poses) if self.parameters.ghost_gripper and len(poses) else None
        self._static = Scene(
            control_points=poses[:, :3],
            control_ok=np.concatenate([draft.ok, program.ok]),
            ghosts=ghosts,
            labels=draft.names + program.names,
            obstacles=[(box.low, box.high) for box in self.obstacles],
            table=True,
        )
        self._static_bounds = _union(program.bounds, draft.bounds)
        self._bounds = None
        self._thinned_for = None
        self.redraw()

    def redraw(self) -> None:
        """Put the arm where it is into the still scene, growing the views only when it leaves them."""
        assert self._static is not None
        joints = np.array(self.posture) if self.posture else self.robot.home_joints
        arm = self.robot.fk_frames(joints)
        if self._bounds is None or not _inside(arm, self._bounds):
            self._bounds = _union(self._static_bounds, scene_bounds(Scene(path=arm)))
        self._thin_paths()
        scene = replace(self._static, arm=arm, tcp=arm[-1] if self.parameters.show_tcp else None, gripper=self.gripper)
        self.view.show(scene, self._bounds)
        key = legend(scene, self.view.size.width or None, LEGEND_LINES)
        if key.plain != self._legend:  # the arm moves thirty times a second while running: the key rarely changes
            self._legend = key.plain
            self.query_one("#legend", Static).update(key)  # it may take another line
        views = "+".join(self.view.views)
        samples = f" · {self.samples:,} sample{'s' if self.samples != 1 else ''}" if self.samples else ""
        self.set_subtitle(views + samples)

    def _thin_paths(self) -> None:
        """The program's path and the draft curve, a break between them, each through samples under half a
        dot apart at the scale of the views: only when that scale or the paths changed."""
        assert self._static is not None and self._bounds is not None
        width, height = self.view.content_size
        spans = np.sort(self._bounds[1] - self._bounds[0])
        # Every view shows two of the three axes, so at least the middle span, on at most this many dots.
        step = spans[1] / max(2 * width, 4 * height, 1) / 2
        done = self._thinned_for
        if done is not None and done[0] is self.program and done[1] is self.draft_layer and done[2] <= step:
            return  # the same paths, thinned for this scale or a finer one
        program, draft = (layer.path_thinned(step) for layer in (self.program, self.draft_layer))
        self._static = replace(self._static, path=np.concatenate([program, _BREAK, draft]) if len(draft) else program)
        self._thinned_for = (self.program, self.draft_layer, step)


def _union(bounds: np.ndarray | None, other: np.ndarray | None) -> np.ndarray | None:
    if bounds is None or other is None:
        return other if bounds is None else bounds
    return np.stack([np.minimum(bounds[0], other[0]), np.maximum(bounds[1], other[1])])


def _inside(points: np.ndarray, bounds: np.ndarray) -> bool:
    return bool(np.all(points >= bounds[0]) and np.all(points <= bounds[1]))

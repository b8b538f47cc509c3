"""The Preview pane: the core's braille projection of the program's path, the draft curve, the arm; or the
Joints view, the joints against time with the run's cursor.

Paths are drawn through their samples under half a dot apart at the views' scale: the picture every sample
would give, at the cost of a few thousand samples however long the path (unlike the paper's preview, which
caps the samples it draws). The views keep their scale while the arm moves inside
them and only grow when it leaves them, so jogging does not make the picture jump. What does not move is
rasterised once (the core's StillViews, JointsPlot): a frame of a run draws the arm, or the cursor, alone.
"""

from __future__ import annotations

import textwrap
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np
from rich.segment import Segment
from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.reactive import var
from textual.strip import Strip
from textual.widget import Widget
from textual.widgets import Static

from ...core import RobotModel
from ...core.collision import Obstacle
from ...core.diagnostics import counted
from ...core.joints_plot import MIN_JOINTS_HEIGHT, MIN_JOINTS_WIDTH, JointsPlot, joints_legend
from ...core.planning import Samples
from ...core.plot import MIN_HEIGHT, MIN_WIDTH, NOT_OK_STYLE, Scene, StillViews, ghost_strokes, legend, scene_bounds
from ...core.workspace import Parameters
from ..state.draft import EMPTY, Draft, Layer
from ..state.run_controller import IDLE, RunState, played
from .pane import Pane

if TYPE_CHECKING:
    from ...core.check import CheckResult

JOINTS = ("joints",)
VIEW_SETS = (("top", "side"), ("top", "front"), ("front", "side"), ("top", "front", "side"), JOINTS)
_BREAK = np.full((1, 3), np.nan)  # a NaN row keeps two polylines apart
LEGEND_LINES = 3  # enough for every mark in the 36 columns the preview has at 120×40
NOTE_LINES = 2  # why a run stops short, under the joints: the rest is in the program's diagnostics
SWEEP_SAMPLES = 2000  # the postures of a program whose arm the views are fitted to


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


class _LineView(Widget):
    """A view drawn line by line (Textual's line API) from the core's rich Segments, made once a frame: a
    frame of a run costs the core's drawing and the strips, with no ``Text`` for Textual to lay out again
    (measured: that took more than the drawing itself). ``render`` says why there is nothing to draw."""

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self._strips: list[Strip] | None = None  # this frame's lines
        self._message = False  # this frame is render()'s message

    def redraw(self) -> None:
        self._strips, self._message = None, False
        self.refresh()

    def on_resize(self) -> None:
        self._strips, self._message = None, False

    def segment_lines(self, width: int, height: int) -> list[list[Segment]] | None:
        """The lines at this size, or None where there is nothing to draw."""
        raise NotImplementedError

    def render_line(self, y: int) -> Strip:
        width, height = self.content_size
        if self._strips is None and not self._message:
            lines = self.segment_lines(width, height)
            self._message = lines is None
            self._strips = None if lines is None else [Strip(line, width) for line in lines]
        if self._strips is None:
            return super().render_line(y)
        return self._strips[y] if y < len(self._strips) else Strip.blank(width)


class PathView(_LineView):
    """The views, sized to the widget: the still scene laid out once per size, the arm drawn over it."""

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.scene = Scene()
        self.bounds: np.ndarray | None = None
        self.views: tuple[str, ...] = VIEW_SETS[0]
        self.arm: np.ndarray | None = None
        self.tcp: np.ndarray | None = None
        self.gripper: bool | None = None
        self._still: StillViews | None = None
        self._still_for: tuple[tuple[str, ...], int, int] | None = None  # the views and size it was laid out for

    def show(self, scene: Scene, bounds: np.ndarray) -> None:
        """A new still scene (without the arm) or new bounds."""
        self.scene, self.bounds = scene, bounds
        self._still = None
        self.redraw()

    def move(self, arm: np.ndarray, tcp: np.ndarray | None, gripper: bool | None = None) -> None:
        self.arm, self.tcp, self.gripper = arm, tcp, gripper
        self.redraw()

    def render(self) -> Text:
        return Text("the preview needs more room", style="dim")

    def segment_lines(self, width: int, height: int) -> list[list[Segment]] | None:
        stacked = arrangement(len(self.views), width, height)
        if stacked is None:
            return None
        if self._still is None or self._still_for != (self.views, width, height):
            self._still = StillViews(self.scene, self.views, width, height, bounds=self.bounds, stacked=stacked)
            self._still_for = (self.views, width, height)
        return self._still.segment_lines(self.arm, self.tcp, self.gripper)


class JointsView(_LineView):
    """The Joints view of the samples a run plays, sized to the widget, with the cursor at the run's time."""

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.samples: Samples | None = None
        self.robot: RobotModel | None = None
        self.absent = ""  # why there are no samples to show
        self.cursor_t: float | None = None
        self._plot: JointsPlot | None = None

    def show(self, samples: Samples | None, robot: RobotModel | None, absent: str = "") -> None:
        self.samples, self.robot, self.absent = samples, robot, absent
        self._plot = None
        self.redraw()

    def move(self, cursor_t: float | None) -> None:
        if cursor_t != self.cursor_t:
            self.cursor_t = cursor_t
            self.redraw()

    def render(self) -> Text:
        if self.samples is None:
            return Text(f"no joints to show: {self.absent}", style="dim")
        return Text(f"the joints need {MIN_JOINTS_WIDTH} × {MIN_JOINTS_HEIGHT} cells", style="dim")

    def segment_lines(self, width: int, height: int) -> list[list[Segment]] | None:
        if self.samples is None or self.robot is None or width < MIN_JOINTS_WIDTH or height < MIN_JOINTS_HEIGHT:
            return None
        plot = self._plot
        if plot is None or (plot.width, len(plot.lines)) != (width, height):
            plot = self._plot = JointsPlot(self.samples, self.robot, width, height)
        return plot.segment_lines(self.cursor_t)


class PreviewPane(Pane):
    PANE_ID = "preview"
    PANE_TITLE = "Preview"
    PANE_KEY = "f5"
    DEFAULT_CSS = """
    PreviewPane:focus {
        border: round $accent;
        border-title-color: $text;
        border-title-style: bold;
    }
    #path-view, #joints-view {
        height: 1fr;
        width: 1fr;
    }
    #joints-view {
        display: none;  /* until `v` gets to it */
    }
    """
    can_focus = True
    BINDINGS = [
        Binding(
            "v",
            "cycle_views",
            "Views",
            id="preview.views",
            tooltip="show top+side, top+front, front+side, all three views, or the joints against time",
        ),
    ]

    # From the app:
    plan: var[CheckResult | None] = var(None, init=False)
    draft: var[Draft | None] = var(None, init=False)
    posture: var[tuple[float, ...]] = var(tuple, init=False)
    parameters: var[Parameters] = var(Parameters, init=False)
    obstacles: var[tuple[Obstacle, ...]] = var(tuple, init=False)
    run_state: var[RunState] = var(IDLE, init=False)

    def __init__(self, robot: RobotModel, **kwargs) -> None:
        super().__init__(**kwargs)
        self.robot = robot
        self.program = EMPTY
        self.draft_layer = EMPTY
        self.samples = 0
        self._static: Scene | None = None
        self._static_bounds: np.ndarray | None = None
        self._sweep: np.ndarray | None = None  # (2, 3) mm: the box the arm sweeps along the program
        self._bounds: np.ndarray | None = None
        self._thinned_for: tuple[Layer, Layer, float] | None = None  # what the scene's path was thinned for
        self._legend = ""
        self._views_key: Text | None = None  # the key under the views, and what it was made for
        self._views_key_for: tuple | None = None
        self.views: tuple[str, ...] = VIEW_SETS[0]
        self._joints_of: CheckResult | None = None  # the plan the Joints view shows

    def compose(self) -> ComposeResult:
        yield PathView(id="path-view")
        yield JointsView(id="joints-view")
        yield Static(id="legend")

    @property
    def view(self) -> PathView:
        return self.query_one("#path-view", PathView)

    @property
    def joints_view(self) -> JointsView:
        return self.query_one("#joints-view", JointsView)

    def on_mount(self) -> None:
        self.content_changed()

    def watch_plan(self, result: CheckResult | None) -> None:
        self.program = Layer.of_plan(result) if result is not None else EMPTY
        self.samples = len(result.plan.samples) if result is not None and result.plan else 0
        self._sweep = self._arm_sweep(result.plan.samples) if result is not None and result.plan else None
        self.content_changed()

    def _arm_sweep(self, samples: Samples) -> np.ndarray | None:
        """The box the arm's joints sweep along ``samples`` (at a few thousand of them), so that the views
        hold the arm wherever a run takes it and need not grow, and be laid out again, during the run."""
        if not len(samples):
            return None
        postures = samples.joints[:: max(len(samples) // SWEEP_SAMPLES, 1)]
        return scene_bounds(Scene(path=self.robot.fk_frames(postures).reshape(-1, 3)))

    def watch_draft(self, draft: Draft | None) -> None:
        self.draft_layer = draft.layer if draft is not None else EMPTY
        self.content_changed()

    def watch_parameters(self, old: Parameters, new: Parameters) -> None:
        if (old.ghost_gripper, old.show_tcp) != (new.ghost_gripper, new.show_tcp):
            self.content_changed()

    def watch_obstacles(self) -> None:
        self.content_changed()

    def watch_posture(self) -> None:
        if self.views != JOINTS:
            self.redraw()

    def watch_run_state(self, state: RunState) -> None:
        if self.views == JOINTS:
            self.joints_view.move(None if state.phase == "idle" else state.t)
        elif self.gripper() != self.view.gripper:  # an OPEN or a CLOSE: the arm stands still meanwhile
            self.redraw()

    def gripper(self) -> bool | None:
        """Open or closed where the run is, in the samples it plays; None when no run is on screen."""
        state, result = self.run_state, self.plan
        samples = result.plan.samples if result is not None and result.plan is not None else None
        if state.phase == "idle" or samples is None or not 0 <= state.index < len(samples):
            return None
        return bool(samples.gripper[state.index])

    def on_resize(self) -> None:
        if self._static is not None:
            self.redraw()  # the key below the views fits itself to the width

    def action_cycle_views(self) -> None:
        self.views = VIEW_SETS[(VIEW_SETS.index(self.views) + 1) % len(VIEW_SETS)]
        self.view.display = self.views != JOINTS
        self.joints_view.display = self.views == JOINTS
        if self.views != JOINTS:
            self.view.views = self.views
            self.query_one("#legend", Static).display = True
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
        self._static_bounds = _union(_union(program.bounds, draft.bounds), self._sweep)
        self._bounds = None
        self._thinned_for = None
        self.redraw()

    def redraw(self) -> None:
        """Draw what is shown: the views with their key under them, or the joints with what they show."""
        samples = counted(self.samples, "sample") if self.samples else ""
        if self.views == JOINTS:
            key, subtitle = self._draw_joints(samples)
        else:
            key, subtitle = self._draw_views(), " · ".join(filter(None, ["+".join(self.views), samples]))
        if key.plain != self._legend:  # the arm moves thirty times a second while running: the key rarely changes
            taller = key.plain.count("\n") != self._legend.count("\n")
            self._legend = key.plain
            self.query_one("#legend", Static).update(key, layout=taller)
        self.set_subtitle(subtitle)

    def _draw_views(self) -> Text:
        """Put the arm where it is over the still scene, growing the views only when it leaves them."""
        assert self._static is not None
        joints = np.array(self.posture) if self.posture else self.robot.home_joints
        arm = self.robot.fk_frames(joints)
        grown = self._bounds is None or not _inside(arm, self._bounds)
        if grown:
            self._bounds = _union(self._static_bounds, scene_bounds(Scene(path=arm)))
        if self._thin_paths() or grown:
            self.view.show(self._static, self._bounds)
        tcp = arm[-1] if self.parameters.show_tcp else None
        gripper = self.gripper()
        self.view.move(arm, tcp, gripper)
        # the key names the marks on screen, not where they are: made again only when they change, not every
        # frame of a run
        width = self.content_size.width or None
        made_for = self._views_key_for
        if self._views_key is None or made_for[0] is not self._static or made_for[1:] != (tcp is None, gripper, width):
            scene = replace(self._static, arm=arm, tcp=tcp, gripper=gripper)
            self._views_key = legend(scene, width, LEGEND_LINES)
            self._views_key_for = (self._static, tcp is None, gripper, width)
        return self._views_key

    def _draw_joints(self, samples: str) -> tuple[Text, str]:
        """The samples the run plays against time, the cursor at the run's time; under them, when the run
        stops short, when, where and why in a line or two (the subtitle says it shorter, for when there is no room
        under the plot; the program's diagnostics say it whole)."""
        joints = self.joints_view
        result = self.plan
        if result is not self._joints_of:
            self._joints_of = result
            played_samples, note = played(result)
            robot = result.workspace.robot() if played_samples is not None and result.workspace else None
            joints.show(played_samples, robot, note)
        state = self.run_state
        joints.move(None if state.phase == "idle" else state.t)
        # the plot first: the line under it goes where both do not fit (80×24)
        self.query_one("#legend", Static).display = self.content_size.height > MIN_JOINTS_HEIGHT
        if joints.samples is None:
            return Text(), "joints"
        if not joints.absent:
            return joints_legend(self.content_size.width or None), f"joints · {samples}"
        line = int(joints.samples.line[-1])
        subtitle = f"joints · line {line} fails · {len(joints.samples):,} of {samples}"
        width = self.content_size.width
        note = (
            "\n".join(textwrap.wrap(joints.absent, width, max_lines=NOTE_LINES, placeholder=" …"))
            if width
            else joints.absent
        )
        return Text(note, style=NOT_OK_STYLE), subtitle

    def _thin_paths(self) -> bool:
        """The program's path and the draft curve, a break between them, each through samples under half a
        dot apart at the scale of the views: only when that scale or the paths changed (then True)."""
        assert self._static is not None and self._bounds is not None
        width, height = self.view.content_size
        spans = np.sort(self._bounds[1] - self._bounds[0])
        # Every view shows two of the three axes, so at least the middle span, on at most this many dots.
        step = spans[1] / max(2 * width, 4 * height, 1) / 2
        done = self._thinned_for
        if done is not None and done[0] is self.program and done[1] is self.draft_layer and done[2] <= step:
            return False  # the same paths, thinned for this scale or a finer one
        program, draft = (layer.path_thinned(step) for layer in (self.program, self.draft_layer))
        self._static = replace(self._static, path=np.concatenate([program, _BREAK, draft]) if len(draft) else program)
        self._thinned_for = (self.program, self.draft_layer, step)
        return True


def _union(bounds: np.ndarray | None, other: np.ndarray | None) -> np.ndarray | None:
    if bounds is None or other is None:
        return other if bounds is None else bounds
    return np.stack([np.minimum(bounds[0], other[0]), np.maximum(bounds[1], other[1])])


def _inside(points: np.ndarray, bounds: np.ndarray) -> bool:
    return bool(np.all(points >= bounds[0]) and np.all(points <= bounds[1]))

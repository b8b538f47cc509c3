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
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np
from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.cache import LRUCache
from textual.reactive import var
from textual.widgets import Static

from ...core import RobotModel, TaughtPoint, resolve_poses
from ...core.collision import Obstacle
from ...core.diagnostics import counted
from ...core.joints_plot import MIN_JOINTS_HEIGHT, joints_legend
from ...core.planning import Samples
from ...core.plot import NOT_OK_STYLE, Scene, ghost_strokes, legend, scene_bounds
from ...core.workspace import Parameters
from ..dialogs.obstacles_dialog import ObstaclesScreen
from ..state.draft import EMPTY, Draft, Layer
from ..state.run_controller import ArmFrame, played
from ..widgets.preview_views import JOINTS, VIEW_SETS, JointsView, PathView
from .pane import Pane

if TYPE_CHECKING:
    from ...core.check import CheckResult

_BREAK = np.full((1, 3), np.nan)  # a NaN row keeps two polylines apart
LEGEND_LINES = 3  # enough for every mark in the 36 columns the preview has at 120×40
NOTE_LINES = 2  # why a run stops short, under the joints: the rest is in the program's diagnostics
SWEEP_SAMPLES = 2000  # the postures of a program whose arm the views are fitted to


@dataclass(frozen=True, eq=False)
class _Marks:
    """What a plan and a draft put in the views but their paths: the control points, the ghost grippers, the
    names, the taught points shown and the obstacles, with the box that holds them and the arm along the program."""

    scene: Scene
    bounds: np.ndarray | None  # (2, 3) mm


@dataclass(frozen=True, eq=False)
class _Thinned:
    """The program's path and the draft curve, a break between them, thinned for views of ``step`` mm a dot."""

    path: np.ndarray  # (N, 3) mm
    step: float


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
        Binding(
            "p",
            "toggle_taught",
            "Taught points",
            show=False,  # the footer keeps its room for the run's keys (F8 at 80×24): F1 and the palette list it
            id="preview.taught",
            tooltip="show or hide every taught point (○ and its name), not only those of the program and the list",
        ),
        Binding(
            "o",
            "obstacles",
            "Obstacles",
            show=False,
            id="preview.obstacles",
            tooltip="add, edit and delete the boxes the arm must keep clear of (ctrl+z undoes)",
        ),
    ]

    # From the app:
    plan: var[CheckResult | None] = var(None, init=False)
    draft: var[Draft | None] = var(None, init=False)
    arm: var[ArmFrame] = var(ArmFrame, init=False)  # where the arm is, and the run that put it there
    parameters: var[Parameters] = var(Parameters, init=False)
    obstacles: var[tuple[Obstacle, ...]] = var(tuple, init=False)
    points: var[dict[str, TaughtPoint]] = var(dict, init=False)
    # The pane's own: the views shown, or JOINTS; every taught point drawn too (p).
    views: var[tuple[str, ...]] = var(VIEW_SETS[0], init=False)
    show_taught: var[bool] = var(False, init=False)

    def __init__(self, robot: RobotModel, **kwargs) -> None:
        super().__init__(**kwargs)
        self.robot = robot
        # What is drawn, made from the attributes above when they are drawn, each kept by what it was made
        # from (by identity: each plan, draft and layer is news): the watchers only ask for a drawing, so
        # a point edit whose plan and draft both arrive before the screen is drawn builds its scene once.
        self.plan_cache: LRUCache[int, tuple[CheckResult | None, Layer, np.ndarray | None]] = LRUCache(2)
        self.scene_cache: LRUCache[tuple, tuple[tuple, _Marks]] = LRUCache(2)
        self.path_cache: LRUCache[tuple, tuple[tuple, _Thinned]] = LRUCache(2)
        self.key_cache: LRUCache[tuple, tuple[Scene, Text]] = LRUCache(4)  # the key under the views
        self._bounds: np.ndarray | None = None  # the views' box: grown when the arm leaves it
        self._bounds_of: _Marks | None = None  # the marks it was grown from
        self._still: Scene | None = None  # the still scene shown, with its paths
        self._still_of: tuple[_Marks, _Thinned] | None = None
        self._legend = ""
        self._joints_of: CheckResult | None = None  # the plan the Joints view shows
        self._draw_asked = False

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

    @property
    def program(self) -> Layer:
        """The plan's path and control points."""
        return self._plan_layer()[1]

    @property
    def draft_layer(self) -> Layer:
        """The draft curve and the Control Points list's points."""
        return self.draft.layer if self.draft is not None else EMPTY

    @property
    def samples(self) -> int:
        result = self.plan
        return len(result.plan.samples) if result is not None and result.plan else 0

    def on_mount(self) -> None:
        self.draw()

    # -- what the app sends: each asks for a drawing, made once for all that arrived before it ---------------

    def watch_plan(self) -> None:
        self.ask_to_draw()

    def watch_draft(self) -> None:
        self.ask_to_draw()

    def watch_parameters(self, old: Parameters, new: Parameters) -> None:
        if (old.ghost_gripper, old.show_tcp) != (new.ghost_gripper, new.show_tcp):
            self.ask_to_draw()

    def watch_obstacles(self) -> None:
        self.ask_to_draw()

    def watch_points(self) -> None:
        if self.show_taught:
            self.ask_to_draw()

    def watch_show_taught(self) -> None:
        self.ask_to_draw()

    def action_obstacles(self) -> None:
        self.app.push_screen(ObstaclesScreen())

    def action_toggle_taught(self) -> None:
        self.show_taught = not self.show_taught
        if not self.show_taught:
            self.app.notify("only the program's and the Control Points list's points shown")
            return
        # said, as the bundled demo's points are all in its program: p would seem to do nothing
        extra = len(set(self.points) - {*self.draft_layer.names, *self.program.names})
        beside = f"{extra} beside the program's and the list's" if extra else "all of them are drawn already"
        self.app.notify(f"every taught point shown (○): {beside}")

    def watch_arm(self, old: ArmFrame, new: ArmFrame) -> None:
        if self.views != JOINTS or old.run is not new.run:
            self.draw()  # a frame of a run: one attribute, drawn at once, before the screen is

    def watch_views(self, views: tuple[str, ...]) -> None:
        self.view.display = views != JOINTS
        self.joints_view.display = views == JOINTS
        if views != JOINTS:
            self.query_one("#legend", Static).display = True
        self.draw()

    def on_resize(self) -> None:
        self.ask_to_draw()  # the key below the views fits itself to the width

    def action_cycle_views(self) -> None:
        self.views = VIEW_SETS[(VIEW_SETS.index(self.views) + 1) % len(VIEW_SETS)]

    def ask_to_draw(self) -> None:
        """Draw once the app's handler that changed what is shown is done, with whatever else it changed.

        Right after that handler (``call_next`` on the app), not after this pane's queue (``call_later``): the
        screen would be drawn in between, once without the news and once with it."""
        if not self._draw_asked:
            self._draw_asked = True
            self.app.call_next(self.draw)

    def gripper(self) -> bool | None:
        """Open or closed where the run is, in the samples it plays; None when no run is on screen."""
        state, result = self.arm.run, self.plan
        samples = result.plan.samples if result is not None and result.plan is not None else None
        if state.phase == "idle" or samples is None or not 0 <= state.index < len(samples):
            return None
        return bool(samples.gripper[state.index])

    # -- drawing -------------------------------------------------------------------------------------------

    def draw(self) -> None:
        """Draw what is shown: the views with their key under them, or the joints with what they show."""
        self._draw_asked = False
        if not self.is_attached:
            return  # asked for just before the pane went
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

    def _plan_layer(self) -> tuple[CheckResult | None, Layer, np.ndarray | None]:
        """The plan's layer and the box the arm sweeps along its samples."""
        result = self.plan
        made = self.plan_cache.get(id(result))
        if made is None or made[0] is not result:
            planned = result is not None and result.plan is not None
            layer = Layer.of_plan(result) if planned else EMPTY
            made = (result, layer, self._arm_sweep(result.plan.samples) if planned else None)
            self.plan_cache.set(id(result), made)
        return made

    def _arm_sweep(self, samples: Samples) -> np.ndarray | None:
        """The box the arm's joints sweep along ``samples`` (at a few thousand of them), so that the views
        hold the arm wherever a run takes it and need not grow, and be laid out again, during the run."""
        if not len(samples):
            return None
        postures = samples.joints[:: max(len(samples) // SWEEP_SAMPLES, 1)]
        return scene_bounds(Scene(path=self.robot.fk_frames(postures).reshape(-1, 3)))

    def _marks(self) -> _Marks:
        """The still scene but its paths, and the box that fits it: made again when the plan, the draft, the
        obstacles, the taught points shown (p) or the ghosts' switch changed."""
        _, program, sweep = self._plan_layer()
        draft, ghosts = self.draft_layer, self.parameters.ghost_gripper
        sources = (program, draft, self.obstacles, sweep, self.points if self.show_taught else None)
        key = (*map(id, sources), ghosts)
        made = self.scene_cache.get(key)
        if made is not None and all(a is b for a, b in zip(made[0], sources, strict=True)):
            return made[1]
        poses = np.concatenate([draft.poses, program.poses])
        taught = resolve_poses(self.points, self.robot) if self.show_taught else {}
        for name in (*draft.names, *program.names):  # drawn and named already, as the list's or the program's
            taught.pop(name, None)
        taught_xyz = np.array([pose[:3] for pose in taught.values()]).reshape(-1, 3)
        scene = Scene(
            taught=taught_xyz,
            taught_labels=list(taught),
            control_points=poses[:, :3],
            control_ok=np.concatenate([draft.ok, program.ok]),
            ghosts=ghost_strokes(poses) if ghosts and len(poses) else None,
            labels=draft.names + program.names,
            obstacles=[(box.low, box.high) for box in self.obstacles],
            table=True,
        )
        bounds = _union(_union(program.bounds, draft.bounds), sweep)
        if len(taught_xyz) or self.obstacles:  # a box or a point the user just added is in sight
            bounds = _union(bounds, scene_bounds(Scene(taught=taught_xyz, obstacles=scene.obstacles)))
        marks = _Marks(scene, bounds)
        self.scene_cache.set(key, (sources, marks))  # the sources kept with it: their ids stay theirs
        return marks

    def _draw_views(self) -> Text:
        """Put the arm where it is over the still scene, growing the views only when it leaves them."""
        marks = self._marks()
        posture = self.arm.posture
        arm = self.robot.fk_frames(np.array(posture) if posture else self.robot.home_joints)
        if self._bounds_of is not marks or self._bounds is None or not _inside(arm, self._bounds):
            self._bounds = _union(marks.bounds, scene_bounds(Scene(path=arm)))
            self._bounds_of = marks
        thinned = self._thinned(self._bounds)
        if self._still is None or self._still_of != (marks, thinned):  # by identity
            self._still, self._still_of = replace(marks.scene, path=thinned.path), (marks, thinned)
        self.view.show(self._still, self._bounds, self.views)
        tcp = arm[-1] if self.parameters.show_tcp else None
        gripper = self.gripper()
        self.view.move(arm, tcp, gripper)
        # the key names the marks on screen, not where they are: made again only when they change, not every
        # frame of a run
        width = self.content_size.width or None
        key = (id(self._still), tcp is None, gripper, width)
        made = self.key_cache.get(key)
        if made is None or made[0] is not self._still:
            made = (self._still, legend(replace(self._still, arm=arm, tcp=tcp, gripper=gripper), width, LEGEND_LINES))
            self.key_cache.set(key, made)
        return made[1]

    def _thinned(self, bounds: np.ndarray) -> _Thinned:
        """The program's path and the draft curve, a break between them, each through samples under half a
        dot apart at the scale of the views: made again only when that scale or the paths changed."""
        width, height = self.view.content_size
        spans = np.sort(bounds[1] - bounds[0])
        # Every view shows two of the three axes, so at least the middle span, on at most this many dots.
        step = spans[1] / max(2 * width, 4 * height, 1) / 2
        program, draft = self.program, self.draft_layer
        made = self.path_cache.get((id(program), id(draft)))
        if made is not None and made[0] == (program, draft) and made[1].step <= step:
            return made[1]  # the same paths, thinned for this scale or a finer one
        paths = [layer.path_thinned(step) for layer in (program, draft)]
        thinned = _Thinned(np.concatenate([paths[0], _BREAK, paths[1]]) if len(paths[1]) else paths[0], step)
        self.path_cache.set((id(program), id(draft)), ((program, draft), thinned))
        return thinned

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
        state = self.arm.run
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


def _union(bounds: np.ndarray | None, other: np.ndarray | None) -> np.ndarray | None:
    if bounds is None or other is None:
        return other if bounds is None else bounds
    return np.stack([np.minimum(bounds[0], other[0]), np.maximum(bounds[1], other[1])])


def _inside(points: np.ndarray, bounds: np.ndarray) -> bool:
    return bool(np.all(points >= bounds[0]) and np.all(points <= bounds[1]))

"""The Preview pane's two views, drawn line by line from the core's rich Segments: the braille projection of the
path with the arm (PathView), and the joints against time with the run's cursor (JointsView)."""

from __future__ import annotations

import numpy as np
from rich.segment import Segment
from rich.text import Text
from textual.cache import LRUCache
from textual.strip import Strip
from textual.widget import Widget

from ...core import RobotModel
from ...core.joints_plot import MIN_JOINTS_HEIGHT, MIN_JOINTS_WIDTH, JointsPlot
from ...core.planning import Samples
from ...core.plot import MIN_HEIGHT, MIN_WIDTH, Scene, StillViews

JOINTS = ("joints",)
VIEW_SETS = (("top", "side"), ("top", "front"), ("front", "side"), ("top", "front", "side"), JOINTS)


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
        # The scene laid out and rasterised, by the scene, its bounds, the views and the size: a new scene
        # (or new bounds) makes a new key, the views and the size shown before theirs.
        self.layout_cache: LRUCache[tuple, tuple[Scene, np.ndarray | None, StillViews]] = LRUCache(4)

    def show(self, scene: Scene, bounds: np.ndarray, views: tuple[str, ...]) -> None:
        """A still scene (without the arm), its bounds and the views to show it in."""
        if scene is not self.scene or bounds is not self.bounds or views != self.views:  # each scene is news
            self.scene, self.bounds, self.views = scene, bounds, views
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
        key = (id(self.scene), id(self.bounds), self.views, width, height)
        made = self.layout_cache.get(key)
        if made is None or made[0] is not self.scene or made[1] is not self.bounds:
            still = StillViews(self.scene, self.views, width, height, bounds=self.bounds, stacked=stacked)
            made = (self.scene, self.bounds, still)  # the scene and bounds kept with it: their ids stay theirs
            self.layout_cache.set(key, made)
        return made[2].segment_lines(self.arm, self.tcp, self.gripper)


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

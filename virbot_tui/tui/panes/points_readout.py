"""The Points pane's readout, under its table: where the arm is, what a jog does, what the highlighted point is."""

from __future__ import annotations

import numpy as np
from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

from ...core import RobotModel
from ...core.robot import JOINT_NAMES
from ..state.jog import POSE_AXES, STEP_SIZES
from ..state.point_facts import PointInfo, fixed


class Readout(Widget):
    """Under the table: the arm's joints and TCP, what a jog does, and what the highlighted point is."""

    COMPONENT_CLASSES = {"readout--joint", "readout--bad"}
    DEFAULT_CSS = """
    Readout {
        height: 3;
        padding: 0 1;
        background: $boost;
    }
    Readout .readout--joint {
        background: $accent;
        color: $text;
        text-style: bold;
    }
    Readout .readout--bad {
        color: $error;
    }
    """
    posture: reactive[tuple[float, ...]] = reactive(tuple, init=False)
    joint = reactive(0, init=False)  # the joint, or the pose's axis, that + and - jog
    cartesian = reactive(False, init=False)  # jogging along x y z pitch roll rather than the joints
    step_index = reactive(1, init=False)
    highlighted: reactive[PointInfo | None] = reactive(None, init=False)

    def __init__(self, robot: RobotModel, **kwargs) -> None:
        super().__init__(**kwargs)
        self.robot = robot

    def render(self) -> Text:
        joints = np.array(self.posture) if self.posture else self.robot.home_joints
        chosen = self.get_component_rich_style("readout--joint")
        line = Text()
        for index, value in enumerate(joints):
            style = chosen if index == self.joint and not self.cartesian else ""
            line.append(f"J{index + 1} {fixed(value, 2)}°", style=style)
            line.append("  " if index < 4 else "\n")
        line.append("TCP ")
        for index, (axis, value) in enumerate(zip(POSE_AXES, self.robot.fk(joints), strict=True)):
            unit = " mm  " if index == 2 else "°  " if index == 3 else "°" if index == 4 else "  "
            line.append(f"{axis} {fixed(value, 2)}", style=chosen if index == self.joint and self.cartesian else "")
            line.append(unit)
        step = STEP_SIZES[self.step_index]
        if self.cartesian:
            unit = "mm" if self.joint < 3 else "°"
            jog = f"jog {POSE_AXES[self.joint]} ±{step:g}{unit} (j: joints) · "
        else:
            jog = f"jog J{self.joint + 1} {JOINT_NAMES[self.joint]} ±{step:g}° (j: x y z) · "
        line.append("\n" + jog)
        room = max(self.size.width - len(jog), 1) if self.size.width else 1_000
        info = self.highlighted
        if info is not None and not info.ok:
            words = f"{info.point.name}: {info.reason}"
            fitted = words if len(words) <= room else words[: room - 1] + "…"
            line.append(fitted, style=self.get_component_rich_style("readout--bad"))
        elif info is not None:
            form = "joints" if info.point.joints is not None else "Cartesian"
            name = info.point.name
            # the longest that fits: a long name leaves out the form, then the word "reachable"
            sayings = (f"{name} ({form}) is reachable: enter goes there", f"{name}: enter goes there")
            line.append(next((words for words in sayings if len(words) <= room), sayings[-1][: room - 1] + "…"))
        else:
            line.append("r records the posture as a new point")
        return line

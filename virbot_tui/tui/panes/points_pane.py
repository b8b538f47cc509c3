"""The Points pane: the taught points, and jogging the arm like a teach pendant.

The arm's posture is the app's: the pane asks for moves (a jog is a step, of a joint or of the gripper along
x, y, z, pitch or roll, applied to wherever the arm is by then, so no press is lost) and shows the posture it
is given, so a run, a jog and a "go to" all drive the same readout.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.events import Resize
from textual.message import Message
from textual.reactive import var

from ...core import RobotModel, TaughtPoint
from ...core.collision import Obstacle, World
from ...core.diagnostics import counted
from ...core.robot import JOINT_NAMES
from ...core.workspace import Parameters
from ..dialogs.point_forms import delete_question, edit_form, go_to_form
from ..dialogs.screens import Choice, ConfirmScreen, prompt
from ..state import edits
from ..state.jog import POSE_AXES, STEP_SIZES
from ..state.point_facts import PointInfo, describe_points, fixed
from ..state.session import ProgramText
from ..widgets.row_table import Column, RowTable
from .pane import Pane
from .points_readout import Readout

NUMBER_COLUMNS = ("J1", "J2", "J3", "J4", "J5", "X", "Y", "Z", "pitch", "roll")
# A number's width by its decimals: "-155.0" and a space, or "-155" and a space where one decimal would cut the
# names short (telling the points apart matters more than a tenth; the readout has every digit).
NUMBER_WIDTH = {1: 7, 0: 5}
STATUS_WIDTH = 2  # "✓ "
JOG = Binding.Group("Jog")  # - and + side by side in the footer
NAME_WIDTH = (5, 12)  # "name " at least; names are cut short beyond what the room leaves (the readout has them)


class PointsPane(Pane):
    PANE_ID = "points"
    PANE_TITLE = "Points"
    PANE_KEY = "f2"
    COMPONENT_CLASSES = {"points--ok", "points--bad", "points--derived", "points--marked"}
    DEFAULT_CSS = """
    #points-table {
        height: auto;
        max-height: 9;
        overflow-x: hidden;
    }
    PointsPane .points--ok {
        color: $success;
    }
    PointsPane .points--bad {
        color: $error;
    }
    PointsPane .points--derived {
        color: $text-muted;
    }
    PointsPane .points--marked {
        color: $accent;
        text-style: bold;
    }
    """
    # Priority bindings run as the app reads each key, in the order typed, however fast (see keys.py).
    BINDINGS = [
        *(
            Binding(
                str(index + 1),
                f"choose_joint({index})",
                f"Choose joint {index + 1} ({name}) or {axis}",
                show=False,
                id=f"points.joint{index + 1}",
                tooltip=f"the joint that - and + jog, or in Cartesian jog the axis {axis}",
                priority=True,
            )
            for index, (name, axis) in enumerate(zip(JOINT_NAMES, POSE_AXES, strict=True))
        ),
        Binding(
            "j",
            "toggle_cartesian",
            "Joint/XYZ jog",
            show=False,  # the readout says it: "(j: x y z)"
            id="points.jog_space",
            tooltip="jog the joints, or the gripper along x, y, z and about its pitch and roll (by IK)",
            priority=True,
        ),
        Binding(
            "minus",
            "jog(-1)",
            "Jog −",
            key_display="-",
            group=JOG,
            id="points.jog_down",
            tooltip="turn the chosen joint down by the step (or move the gripper back along the axis)",
            priority=True,
        ),
        Binding(
            "plus,equals_sign",
            "jog(1)",
            "Jog +",
            key_display="+",
            group=JOG,
            id="points.jog_up",
            tooltip="turn the chosen joint up by the step (or move the gripper along the axis)",
            priority=True,
        ),
        Binding(
            "left_square_bracket",
            "step_size(-1)",
            "Smaller step",
            key_display="[",
            show=False,
            id="points.step_down",
            priority=True,
        ),
        Binding(
            "right_square_bracket",
            "step_size(1)",
            "Larger step",
            key_display="]",
            show=False,
            id="points.step_up",
            priority=True,
        ),
        # The table would take enter for itself, too.
        Binding(
            "enter",
            "move_to_point",
            "Move to the point",
            show=False,
            key_display="enter",
            priority=True,
            id="points.move_to",
            tooltip="move the arm to the highlighted point",
        ),
        Binding(
            "r", "record", "Record", id="points.record", tooltip="record the posture as a new point P<n>", priority=True
        ),
        Binding(
            "R",
            "toggle_record_form",
            "Switch r: joints/XYZ",
            show=False,
            id="points.record_form",
            tooltip="switch what r records: the posture as joints, or as a Cartesian pose (records nothing itself; "
            "remembered while the app runs)",
            priority=True,
        ),
        Binding(
            "D",
            "duplicate",
            "Duplicate",
            show=False,
            id="points.duplicate",
            tooltip="copy the highlighted point under the next free name P<n>",
            priority=True,
        ),
        Binding(
            "g",
            "go_to",
            "Go to xyz",
            show=False,
            id="points.go_to",
            tooltip="move the arm to a Cartesian pose (IK)",
            priority=True,
        ),
        Binding("h", "home", "Home", show=False, id="points.home", tooltip="move the arm to HOME", priority=True),
        Binding(
            "space",
            "mark",
            "Mark",
            show=False,
            id="points.mark",
            tooltip="mark or unmark the point, to send several to Control points",
            priority=True,
        ),
        Binding(
            "c",
            "send",
            "To control pts",
            id="points.send",
            tooltip="append the marked points (or the highlighted one) to the Control Points list",
            priority=True,
        ),
        Binding("e", "edit", "Edit", id="points.edit", tooltip="edit the highlighted point's values", priority=True),
        Binding(
            "n",
            "rename",
            "Rename",
            show=False,
            id="points.rename",
            tooltip="rename the point everywhere: the program, the control points",
            priority=True,
        ),
        Binding(
            "d,delete",
            "delete",
            "Delete",
            key_display="d",
            show=False,
            id="points.delete",
            tooltip="delete the highlighted point (asks first, and says where it is used)",
            priority=True,
        ),
    ]

    HELP_ALSO = RowTable.HELP  # home and end in the table

    @dataclass
    class Jogged(Message):
        """Turn ``axis`` (a joint, 0-based) by ``amount`` degrees, or with ``cartesian`` move the gripper along
        pose axis ``axis`` (x, y, z mm, pitch, roll degrees), from wherever the arm is when the app applies it."""

        axis: int
        amount: float
        cartesian: bool = False

    class RecordRequested(Message):
        """Record the posture as a new point, in the form the app's state says (joints or Cartesian)."""

    class RecordFormToggled(Message):
        """Record joints from now on instead of Cartesian poses, or the other way round."""

    @dataclass
    class MoveRequested(Message):
        """Move the arm to these joints (degrees)."""

        joints: tuple[float, ...]

    # From the app:
    points: var[dict[str, TaughtPoint]] = var(dict, init=False)
    parameters: var[Parameters] = var(Parameters, init=False)
    posture: var[tuple[float, ...]] = var(tuple, init=False)
    control_points: var[tuple[str, ...]] = var(tuple, init=False)  # these two say where a point is used
    program: var[ProgramText | None] = var(None, init=False)
    obstacles: var[tuple[Obstacle, ...]] = var(tuple, init=False)  # a pose to go to must not touch them
    record_cartesian = var(False, init=False)
    # The pane's own:
    joint = var(0)
    cartesian = var(False)
    step_index = var(1)
    marked: var[frozenset[str]] = var(frozenset, init=False)
    highlighted: var[PointInfo | None] = var(None)

    def __init__(self, robot: RobotModel, **kwargs) -> None:
        super().__init__(**kwargs)
        self.robot = robot
        self.infos: list[PointInfo] = []
        self.name_width, self.decimals = NAME_WIDTH[0], 1

    def compose(self) -> ComposeResult:
        yield RowTable(self.columns(), cell_padding=0, id="points-table")
        yield Readout(self.robot, id="readout").data_bind(
            PointsPane.posture,
            PointsPane.joint,
            PointsPane.cartesian,
            PointsPane.step_index,
            PointsPane.highlighted,
        )

    @property
    def table(self) -> RowTable:
        return self.query_one("#points-table", RowTable)

    @property
    def main_widget(self) -> RowTable:
        return self.table

    @property
    def step(self) -> float:
        return STEP_SIZES[self.step_index]

    # -- drawing what the app sends ----------------------------------------------------------------------

    def watch_points(self, old: dict[str, TaughtPoint], new: dict[str, TaughtPoint]) -> None:
        self.marked &= set(new)
        self.describe()
        added = [row for row, name in enumerate(new) if name not in old]
        if added and old:  # a recorded, renamed or restored point: show it
            self.table.move_cursor(row=added[0])

    def watch_parameters(self, old: Parameters, new: Parameters) -> None:
        if old.elbow != new.elbow or not self.infos:
            self.describe()

    def watch_obstacles(self) -> None:
        self.describe()

    def watch_marked(self) -> None:
        self.draw_rows()

    def describe(self) -> None:
        """Work out each point's joints, pose and whether the arm can stand there, then draw them."""
        self.infos = describe_points(self.points, self.robot, self.parameters.elbow, World(self.obstacles))
        self.draw_rows()

    def draw_rows(self) -> None:
        fitted = self.fitted_columns()
        if fitted != (self.name_width, self.decimals):
            self.name_width, self.decimals = fitted
            self.table.set_columns(self.columns())
        keys = [(info.point, info.point.name in self.marked, info.ok) for info in self.infos]
        self.table.show(keys, lambda row: self.row(self.infos[row]))
        self.draw_subtitle()
        self.highlighted = self.highlighted_info()

    def draw_subtitle(self) -> None:
        count = len(self.infos)
        marked = f" · {len(self.marked)} marked (c sends them)" if self.marked else ""
        form = "x y z" if self.record_cartesian else "joints"
        self.set_subtitle(f"{counted(count, 'point')}{marked} · r records {form} (R switches)")

    def watch_record_cartesian(self) -> None:
        self.draw_subtitle()

    def fitted_columns(self) -> tuple[int, int]:
        """The name column's width and the numbers' decimals for the pane's width and the longest name."""
        longest = max((len(info.point.name) for info in self.infos), default=0) + 2  # the mark and a space
        width = self.table.size.width or self.app.size.width - 2  # before the first layout: the screen's
        room = {decimals: width - STATUS_WIDTH - sum(_number_widths(decimals)) for decimals in NUMBER_WIDTH}
        decimals = 1 if room[1] >= min(longest, NAME_WIDTH[1]) else 0
        return max(NAME_WIDTH[0], min(longest, room[decimals])), decimals

    def columns(self) -> list[Column]:
        """The columns for the name width (the rows are drawn again with them)."""
        return [
            Column("name", Text("name"), self.name_width),
            # Reachability next to the name: at 80 columns the last columns are off the edge.
            Column("status", Text("ok"), STATUS_WIDTH),
            *(
                Column(label, Text(label, justify="right"), width)
                for label, width in zip(NUMBER_COLUMNS, _number_widths(self.decimals), strict=True)
            ),
        ]

    def on_resize(self, event: Resize) -> None:
        if self.fitted_columns() != (self.name_width, self.decimals):
            self.draw_rows()

    def row(self, info: PointInfo) -> list[Text]:
        derived = self.component_style("points--derived")
        marked = info.point.name in self.marked
        cartesian = info.point.joints is None
        joints = (
            [_number(value, self.decimals, derived if cartesian else "") for value in info.joints]
            if info.joints is not None
            else [Text("—", justify="right", style=derived)] * 5
        )
        pose = [_number(value, self.decimals, derived if not cartesian else "") for value in info.pose]
        status = Text("✓" if info.ok else "✗", style=self.component_style("points--ok" if info.ok else "points--bad"))
        name = f"{'•' if marked else ' '}{info.point.name}"
        if len(name) >= self.name_width:
            name = name[: self.name_width - 2] + "…"
        return [Text(name, style=self.component_style("points--marked") if marked else ""), status, *joints, *pose]

    @on(RowTable.RowHighlighted)
    def row_highlighted(self) -> None:
        self.highlighted = self.highlighted_info()

    def highlighted_info(self) -> PointInfo | None:
        row = self.table.cursor_row
        return self.infos[row] if 0 <= row < len(self.infos) and self.table.row_count else None

    # -- moving the arm --------------------------------------------------------------------------------------

    def action_choose_joint(self, joint: int) -> None:
        self.joint = joint

    def action_step_size(self, direction: int) -> None:
        self.step_index = min(max(self.step_index + direction, 0), len(STEP_SIZES) - 1)

    def action_toggle_cartesian(self) -> None:
        self.cartesian = not self.cartesian

    def action_jog(self, direction: int) -> None:
        self.ask(self.Jogged(self.joint, direction * self.step, self.cartesian))

    def action_home(self) -> None:
        self.ask(self.MoveRequested(tuple(self.robot.home_joints.tolist())))

    def action_move_to_point(self) -> None:
        info = self.highlighted_info()
        if info is None:
            return
        if not info.ok or info.joints is None:  # out of reach, beyond a limit, or in the table or a box
            self.notify(f"{info.point.name}: {info.reason}; the arm stays where it is", severity="warning")
            return
        self.ask(self.MoveRequested(tuple(info.joints.tolist())))

    async def action_go_to(self) -> None:
        posture = np.array(self.posture) if self.posture else self.robot.home_joints

        def move(joints: tuple[float, ...]) -> None:
            self.ask(self.MoveRequested(joints))

        await self.open_dialog(go_to_form(self.robot, posture, self.parameters.elbow, self.obstacles, move))

    # -- points ----------------------------------------------------------------------------------------------

    def action_record(self) -> None:
        self.ask(self.RecordRequested())

    def action_toggle_record_form(self) -> None:
        self.ask(self.RecordFormToggled())

    def action_duplicate(self) -> None:
        info = self.highlighted_info()
        if info is not None:
            self.request_edit(edits.duplicate_point(info.point.name))

    def action_mark(self) -> None:
        info = self.highlighted_info()
        if info is not None:
            self.marked ^= {info.point.name}

    def action_send(self) -> None:
        names = [info.point.name for info in self.infos if info.point.name in self.marked]
        highlighted = self.highlighted_info()
        if not names and highlighted is not None:
            names = [highlighted.point.name]
        if not names:
            self.notify("there are no points to send: record one with r", severity="warning")
            return
        self.request_edit(edits.append_control_points(names))
        self.marked = frozenset()

    async def action_edit(self) -> None:
        info = self.highlighted_info()
        if info is None:
            return

        async def submit(edited: TaughtPoint) -> str | None:
            return await self.edit_outcome(edits.set_point(edited))

        await self.open_dialog(edit_form(info.point, self.robot, self.parameters.elbow, submit))

    async def action_rename(self) -> None:
        info = self.highlighted_info()
        if info is None:
            return
        old = info.point.name

        async def rename(new: str) -> str | None:
            new = new.strip()
            problem = await self.edit_outcome(edits.rename_point(old, new))
            if problem is None and old in self.marked:
                self.marked = (self.marked - {old}) | {new}
            return problem

        await self.open_dialog(
            prompt(f"Rename {old}", "new name", old, rename, note="The program and the control points are renamed too.")
        )

    async def action_delete(self) -> None:
        info = self.highlighted_info()
        if info is None:
            return
        name = info.point.name
        await self.open_dialog(
            ConfirmScreen(
                f"Delete {name}?",
                delete_question(name, self.program, self.control_points),
                [Choice("Delete", True, "error"), Choice("Cancel", False)],
                cancel=False,
                focus=1,
            ),
            lambda confirmed: self.request_edit(edits.delete_point(name)) if confirmed else None,
        )


def _number_widths(decimals: int) -> list[int]:
    """Each number column's width: its numbers' or its label's ("pitch"), and a space."""
    return [max(NUMBER_WIDTH[decimals], len(label) + 1) for label in NUMBER_COLUMNS]


def _number(value: float, decimals: int, style) -> Text:
    return Text(f"{fixed(value, decimals):>{NUMBER_WIDTH[decimals]}}", style=style, justify="right")

"""The Points pane: the taught points, and jogging the arm like a teach pendant.

The arm's posture lives in the session; the pane changes it by posting ArmMoved and shows it when the app
says it changed, so a run, a jog and a "go to" all drive the same readout.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.widgets import DataTable, Static

from ..core import RobotModel, TaughtPoint, resolve_poses
from ..core.collision import World
from ..core.language import tokenize_for_highlight
from ..core.planning import Postures
from ..core.robot import JOINT_NAMES
from .messages import ArmMoved, PostureChanged, WorkspaceUpdated
from .pane import Pane, RowTable
from .screens import Choice, ConfirmScreen, Field, FormScreen, prompt

STEP_SIZES = (0.1, 1.0, 5.0, 10.0)
POSE_FIELDS = ("x mm", "y mm", "z mm", "pitch °", "roll °")
JOINT_FIELDS = tuple(f"J{index + 1} {name} °" for index, name in enumerate(JOINT_NAMES))
RECORDED_DECIMALS = 3  # a thousandth of a degree: finer than the arm, short in the file


@dataclass(frozen=True)
class PointInfo:
    """A point as the table shows it: the values it was taught with and the ones derived from them."""

    point: TaughtPoint
    joints: np.ndarray | None  # None for a Cartesian point the arm cannot reach
    pose: np.ndarray
    ok: bool
    reason: str


def describe_points(points: Mapping[str, TaughtPoint], robot: RobotModel, elbow: str) -> list[PointInfo]:
    """Joints and pose of every point (IK for Cartesian ones with ``elbow``, FK for joint ones)."""
    if not points:
        return []
    poses = resolve_poses(points, robot)
    solution = robot.ik(np.array([poses[name] for name in points]), elbow=elbow)
    infos = []
    for index, (name, point) in enumerate(points.items()):
        if point.joints is None:
            ok = bool(solution.ok[index])
            joints = solution.joints[index] if ok else None
            reason = solution.describe(index)
        else:
            joints = np.array(point.joints)
            reason = limit_problem(joints, robot) or "reachable"
            ok = reason == "reachable"
        infos.append(PointInfo(point, joints, poses[name], ok, reason))
    return infos


def limit_problem(joints: np.ndarray, robot: RobotModel) -> str | None:
    for index, (value, (low, high)) in enumerate(zip(joints, robot.limits, strict=True)):
        if not low <= value <= high:
            return (
                f"J{index + 1} ({JOINT_NAMES[index]}) at {value:.1f}° is beyond its limits {low:+.0f}° … {high:+.0f}°"
            )
    return None


def first_free_name(points: Mapping[str, TaughtPoint]) -> str:
    number = 1
    while f"P{number}" in points:
        number += 1
    return f"P{number}"


def lines_using(program: str, name: str, first_line: int) -> list[int]:
    """File lines where the program names point ``name`` (comments do not count)."""
    lines = program.splitlines()
    return sorted(
        {
            first_line + line0
            for line0, start, end, kind in tokenize_for_highlight(program)
            if kind == "point" and lines[line0][start:end] == name
        }
    )


def parse_numbers(values: list[str], labels: tuple[str, ...]) -> tuple[float, ...] | str:
    """The typed numbers, or what is wrong with the first one that is not a finite number."""
    numbers = []
    for label, value in zip(labels, values, strict=True):
        try:
            number = float(value)
        except ValueError:
            return f"{label.split()[0]} must be a number, got {value!r}"
        if not np.isfinite(number):
            return f"{label.split()[0]} must be a finite number, got {value!r}"
        numbers.append(number)
    return tuple(numbers)


class PointsPane(Pane):
    PANE_ID = "points"
    PANE_TITLE = "Points"
    PANE_KEY = "f2"
    COMPONENT_CLASSES = {"points--ok", "points--bad", "points--derived", "points--marked", "points--joint"}
    BINDINGS = [
        *(
            Binding(
                str(index + 1),
                f"choose_joint({index})",
                f"Choose joint {index + 1} ({name})",
                show=False,
                id=f"points.joint{index + 1}",
            )
            for index, name in enumerate(JOINT_NAMES)
        ),
        Binding(
            "minus",
            "jog(-1)",
            "Jog −",
            key_display="-",
            id="points.jog_down",
            tooltip="turn the chosen joint down by the step",
        ),
        Binding(
            "plus,equals_sign",
            "jog(1)",
            "Jog +",
            key_display="+",
            id="points.jog_up",
            tooltip="turn the chosen joint up by the step",
        ),
        Binding(
            "left_square_bracket", "step_size(-1)", "Smaller step", key_display="[", show=False, id="points.step_down"
        ),
        Binding(
            "right_square_bracket", "step_size(1)", "Larger step", key_display="]", show=False, id="points.step_up"
        ),
        Binding("r", "record", "Record", id="points.record", tooltip="record the posture as a new point P<n>"),
        Binding("g", "go_to", "Go to xyz", id="points.go_to", tooltip="move the arm to a Cartesian pose (IK)"),
        Binding("h", "home", "Home", show=False, id="points.home", tooltip="move the arm to HOME"),
        Binding(
            "space",
            "mark",
            "Mark",
            show=False,
            id="points.mark",
            tooltip="mark or unmark the point, to send several to Control points",
        ),
        Binding(
            "c",
            "send",
            "To control pts",
            id="points.send",
            tooltip="append the marked points (or the highlighted one) to the Control Points list",
        ),
        Binding("e", "edit", "Edit", id="points.edit", tooltip="edit the highlighted point's values"),
        Binding(
            "n",
            "rename",
            "Rename",
            id="points.rename",
            tooltip="rename the point everywhere: the program, the control points",
        ),
        Binding(
            "delete,d",
            "delete",
            "Delete",
            key_display="del",
            id="points.delete",
            tooltip="delete the highlighted point (asks first when it is in use)",
        ),
    ]

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.joint = 0
        self.step_index = 1
        self.marked: set[str] = set()
        self.infos: list[PointInfo] = []

    def compose(self) -> ComposeResult:
        table = RowTable(cursor_type="row", cell_padding=0, id="points-table")
        table.add_column("name", key="name")
        # Reachability next to the name: at 80 columns the last columns are off the edge.
        table.add_column(Text("ok"), key="status", width=3)
        for label in ("J1", "J2", "J3", "J4", "J5", "X", "Y", "Z", "pitch", "roll"):
            table.add_column(Text(label, justify="right"), key=label, width=7)
        yield table
        yield Static(id="readout")

    @property
    def table(self) -> RowTable:
        return self.query_one("#points-table", RowTable)

    @property
    def main_widget(self) -> RowTable:
        return self.table

    @property
    def step(self) -> float:
        return STEP_SIZES[self.step_index]

    def on_mount(self) -> None:
        self.refresh_points()
        self.show_readout()

    # -- what the app tells the pane ----------------------------------------------------------------------

    @on(WorkspaceUpdated)
    def workspace_updated(self, event: WorkspaceUpdated) -> None:
        if event.parts & {"points", "parameters", "file"}:
            self.marked &= set(self.session.workspace.points)
            self.refresh_points()

    @on(PostureChanged)
    def posture_changed(self) -> None:
        self.show_readout()

    @on(DataTable.RowHighlighted)
    def row_highlighted(self) -> None:
        self.show_readout()

    @on(DataTable.RowSelected)
    def row_selected(self) -> None:
        """Enter on a point moves the arm there."""
        info = self.highlighted
        if info is None:
            return
        if info.joints is None:
            self.notify(f"{info.point.name} is {info.reason}; the arm stays where it is", severity="warning")
            return
        self.post_message(ArmMoved(info.joints))

    # -- drawing ---------------------------------------------------------------------------------------------

    def refresh_points(self) -> None:
        workspace = self.session.workspace
        elbow = workspace.parameters.elbow
        self.infos = describe_points(workspace.points, self.session.robot, elbow)
        keys = [(info.point, info.point.name in self.marked, elbow) for info in self.infos]
        self.table.show(keys, lambda row: self.row(self.infos[row]))
        marked = f" · {len(self.marked)} marked (c sends them)" if self.marked else ""
        self.set_subtitle(f"{len(self.infos)} point{'s' if len(self.infos) != 1 else ''}{marked}")
        self.show_readout()

    def row(self, info: PointInfo) -> list[Text]:
        derived = self.component_style("points--derived")
        name_style = self.component_style("points--marked") if info.point.name in self.marked else ""
        cartesian = info.point.joints is None
        joints = (
            [_number(value, derived if cartesian else "") for value in info.joints]
            if info.joints is not None
            else [Text("—", justify="right", style=derived)] * 5
        )
        pose = [_number(value, derived if not cartesian else "") for value in info.pose]
        status = Text("✓" if info.ok else "✗", style=self.component_style("points--ok" if info.ok else "points--bad"))
        marker = "•" if info.point.name in self.marked else " "
        return [Text(f"{marker}{info.point.name} ", style=name_style), status, *joints, *pose]

    def show_readout(self) -> None:
        robot = self.session.robot
        joints = self.session.posture
        pose = robot.fk(joints)
        line = Text()
        for index, value in enumerate(joints):
            style = self.component_style("points--joint") if index == self.joint else ""
            line.append(f"J{index + 1} {_fixed(value, 2)}°", style=style)
            line.append("  " if index < 4 else "\n")
        x, y, z, pitch, roll = (_fixed(value, 2) for value in pose)
        line.append(f"TCP x {x}  y {y}  z {z} mm  pitch {pitch}°  roll {roll}°\n")
        line.append(f"jog J{self.joint + 1} {JOINT_NAMES[self.joint]} ±{self.step:g}° · ")
        info = self.highlighted
        if info is not None and not info.ok:
            line.append(f"{info.point.name}: {info.reason}", style=self.component_style("points--bad"))
        elif info is not None:
            form = "joints" if info.point.joints is not None else "Cartesian"
            line.append(f"{info.point.name} ({form}) is reachable: enter goes there")
        else:
            line.append("r records the posture as a new point")
        self.query_one("#readout", Static).update(line, layout=False)  # a fixed size: no reflow

    @property
    def highlighted(self) -> PointInfo | None:
        row = self.table.cursor_row
        return self.infos[row] if 0 <= row < len(self.infos) and self.table.row_count else None

    # -- jogging ---------------------------------------------------------------------------------------------

    def action_choose_joint(self, joint: int) -> None:
        self.joint = joint
        self.show_readout()

    def action_step_size(self, direction: int) -> None:
        self.step_index = min(max(self.step_index + direction, 0), len(STEP_SIZES) - 1)
        self.show_readout()

    def action_jog(self, direction: int) -> None:
        joints = self.session.posture.copy()
        low, high = self.session.robot.limits[self.joint]
        target = joints[self.joint] + direction * self.step
        limit = high if direction > 0 else low
        if joints[self.joint] == limit:
            self.notify(
                f"J{self.joint + 1} ({JOINT_NAMES[self.joint]}) is at its limit {limit:+.0f}°", severity="warning"
            )
            return
        joints[self.joint] = min(max(target, low), high)
        self.post_message(ArmMoved(joints))

    def action_home(self) -> None:
        self.post_message(ArmMoved(self.session.robot.home_joints))

    def action_go_to(self) -> None:
        robot = self.session.robot
        pose = robot.fk(self.session.posture)
        elbow = self.session.workspace.parameters.elbow

        def solve(values: list[str]) -> str | None:
            numbers = parse_numbers(values, POSE_FIELDS)
            if isinstance(numbers, str):
                return numbers
            world = World(self.session.workspace.obstacles)
            postures = Postures.of(np.array(numbers), robot, elbow, world, seed_base=float(self.session.posture[0]))
            if not postures.ok[0]:
                return f"the arm cannot go there with elbow {elbow}: {postures.reason(0)}"
            self.post_message(ArmMoved(postures.solution.joints[0]))
            return None

        fields = [Field(label, _fixed(value, 2)) for label, value in zip(POSE_FIELDS, pose, strict=True)]
        self.app.push_screen(
            FormScreen(
                "Go to a Cartesian pose", fields, solve, note=f"Solved by inverse kinematics with elbow {elbow}."
            )
        )

    # -- points ----------------------------------------------------------------------------------------------

    def action_record(self) -> None:
        name = first_free_name(self.session.workspace.points)
        joints = tuple(round(float(value), RECORDED_DECIMALS) for value in self.session.posture)
        if not self.edit_or_notify(lambda workspace: workspace.set_point(TaughtPoint(name, joints=joints)), "points"):
            return
        self.refresh_points()
        self.table.move_cursor(row=len(self.infos) - 1)
        self.notify(f"recorded {name}")

    def action_mark(self) -> None:
        info = self.highlighted
        if info is not None:
            self.marked ^= {info.point.name}
            self.refresh_points()

    def action_send(self) -> None:
        names = [info.point.name for info in self.infos if info.point.name in self.marked]
        if not names and self.highlighted is not None:
            names = [self.highlighted.point.name]
        if not names:
            self.notify("there are no points to send: record one with r", severity="warning")
            return
        if self.edit_or_notify(
            lambda workspace: workspace.set_control_points([*workspace.control_points, *names]), "control_points"
        ):
            self.marked.clear()
            self.refresh_points()
            self.notify(f"added {' '.join(names)} to the control points")

    def action_edit(self) -> None:
        info = self.highlighted
        if info is None:
            return
        point = info.point
        if point.joints is not None:
            labels, values = JOINT_FIELDS, point.joints
        else:
            labels, values = POSE_FIELDS, (*point.xyz, point.pitch, point.roll)  # type: ignore[misc]

        def apply(typed: list[str]) -> str | None:
            numbers = parse_numbers(typed, labels)
            if isinstance(numbers, str):
                return numbers
            if point.joints is not None:
                problem = limit_problem(np.array(numbers), self.session.robot)
                if problem:
                    return problem
                edited = TaughtPoint(point.name, joints=numbers)  # type: ignore[arg-type]
            else:
                edited = TaughtPoint(point.name, xyz=numbers[:3], pitch=numbers[3], roll=numbers[4])  # type: ignore[arg-type]
            return self.edit_workspace(lambda workspace: workspace.set_point(edited), "points")

        form = "joints, in degrees" if point.joints is not None else "a Cartesian pose, in mm and degrees"
        fields = [Field(label, f"{value:g}") for label, value in zip(labels, values, strict=True)]
        self.app.push_screen(FormScreen(f"Edit {point.name}", fields, apply, note=f"{point.name} is taught as {form}."))

    def action_rename(self) -> None:
        info = self.highlighted
        if info is None:
            return
        old = info.point.name

        def rename(new: str) -> str | None:
            new = new.strip()
            problem = self.edit_workspace(
                lambda workspace: workspace.rename_point(old, new), "points", "control_points", "program"
            )
            if problem is None:
                self.marked = {new if name == old else name for name in self.marked}
            return problem

        self.app.push_screen(
            prompt(f"Rename {old}", "new name", old, rename, note="The program and the control points are renamed too.")
        )

    def action_delete(self) -> None:
        info = self.highlighted
        if info is None:
            return
        name = info.point.name
        workspace = self.session.workspace
        uses = []
        lines = lines_using(self.session.program_text, name, workspace.program_line)
        if lines:
            uses.append(f"the program (line{'s' if len(lines) > 1 else ''} {', '.join(map(str, lines))})")
        if name in workspace.control_points:
            uses.append("the Control Points list")
        if not uses:
            self._delete(name)
            return
        message = (
            f"{name} is used by {' and '.join(uses)}.\nDelete it anyway? It leaves the Control Points "
            "list; the program keeps its name and shows where it is missing."
        )
        choices = [Choice("Delete", True, "error"), Choice("Cancel", False)]
        self.app.push_screen(
            ConfirmScreen(f"Delete {name}?", message, choices, False),
            lambda confirmed: self._delete(name) if confirmed else None,
        )

    def _delete(self, name: str) -> None:
        if self.edit_or_notify(lambda workspace: workspace.delete_point(name), "points", "control_points"):
            self.marked.discard(name)
            self.refresh_points()
            self.notify(f"deleted {name}")


def _number(value: float, style) -> Text:
    return Text(f"{_fixed(value, 1):>7}", style=style, justify="right")


def _fixed(value: float, digits: int) -> str:
    """``value`` with ``digits`` decimals, never "-0.00" for a value that rounds to zero."""
    return f"{round(float(value), digits) + 0.0:.{digits}f}"

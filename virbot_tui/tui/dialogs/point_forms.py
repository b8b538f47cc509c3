"""The Points pane's dialogs: going to a Cartesian pose, editing a point's values, and what deleting one costs.

Each form checks what is typed and says what is wrong in place; what it does with good values is the pane's
(it asks the app), passed in as a function.
"""

from __future__ import annotations

from collections.abc import Awaitable, Callable

import numpy as np

from ...core import RobotModel, TaughtPoint
from ...core.collision import Obstacle, World
from ...core.planning import Postures
from ...core.robot import JOINT_NAMES
from ..state.point_facts import fixed, limit_problem, lines_using, parse_numbers
from ..state.session import ProgramText
from .screens import Field, FormScreen, Switch

POSE_FIELDS = ("x mm", "y mm", "z mm", "pitch °", "roll °")
JOINT_FIELDS = tuple(f"J{index + 1} {name} °" for index, name in enumerate(JOINT_NAMES))
FORMS = (("joints", "joints"), ("Cartesian (x y z pitch roll)", "cartesian"))


def go_to_form(
    robot: RobotModel,
    posture: np.ndarray,
    elbow: str,
    obstacles: tuple[Obstacle, ...],
    move: Callable[[tuple[float, ...]], None],
) -> FormScreen:
    """A form of the pose to go to, filled with the arm's; ``move`` gets the joints IK found for it."""

    def solve(values: list[str]) -> str | None:
        numbers = parse_numbers(values, POSE_FIELDS)
        if isinstance(numbers, str):
            return numbers
        postures = Postures.of(np.array(numbers), robot, elbow, World(obstacles), seed_base=float(posture[0]))
        if not postures.ok[0]:
            return f"the arm cannot go there with elbow {elbow}: {postures.reason(0)}"
        move(tuple(postures.solution.joints[0].tolist()))
        return None

    fields = [Field(label, fixed(value, 2)) for label, value in zip(POSE_FIELDS, robot.fk(posture), strict=True)]
    return FormScreen("Go to a Cartesian pose", fields, solve, note=f"Solved by inverse kinematics with elbow {elbow}.")


def edit_form(
    point: TaughtPoint, robot: RobotModel, elbow: str, submit: Callable[[TaughtPoint], Awaitable[str | None]]
) -> FormScreen:
    """A form of the point's values, as joints or as a pose (a switch converts what is typed); ``submit`` gets
    the edited point and answers why it was refused, or None."""
    taught = "joints" if point.joints is not None else "cartesian"
    form = [taught]  # as the switch leaves it
    # The fields' values as shown and unrounded: a value left as shown converts back from the unrounded one,
    # so joints and back give the pose's own numbers (y -100, not the -99.997 of the joints' three decimals).
    shown: list[tuple[str, float]] = []

    def fields_for(chosen: str, typed: list[str] | None = None) -> list[Field] | str:
        """The fields for ``chosen``, converted from what is typed (or from the point itself)."""
        if typed is None:
            values = point.joints if point.joints is not None else (*point.xyz, point.pitch, point.roll)  # type: ignore[misc]
        else:
            numbers = parse_numbers(typed, JOINT_FIELDS if form[0] == "joints" else POSE_FIELDS)
            if isinstance(numbers, str):
                return numbers
            exact = [
                value if text == was else number
                for text, number, (was, value) in zip(typed, numbers, shown, strict=True)
            ]
            values = converted(np.array(exact), chosen)
            if isinstance(values, str):
                return values
        form[0] = chosen
        labels = JOINT_FIELDS if chosen == "joints" else POSE_FIELDS
        shown[:] = [(f"{round(value, 3) + 0.0:g}", float(value)) for value in values]
        return [Field(label, text) for label, (text, _) in zip(labels, shown, strict=True)]

    def converted(numbers: np.ndarray, chosen: str) -> tuple[float, ...] | str:
        if chosen == "cartesian":
            return tuple(robot.fk(numbers).tolist())
        solution = robot.ik(numbers[None], elbow=elbow)
        if not solution.ok[0]:
            return f"{point.name} cannot be taught as joints with elbow {elbow}: {solution.describe(0)}"
        return tuple(solution.joints[0].tolist())

    async def apply(typed: list[str]) -> str | None:
        labels = JOINT_FIELDS if form[0] == "joints" else POSE_FIELDS
        numbers = parse_numbers(typed, labels)
        if isinstance(numbers, str):
            return numbers
        if form[0] == "joints":
            problem = limit_problem(np.array(numbers), robot)
            if problem:
                return problem
            edited = TaughtPoint(point.name, joints=numbers)  # type: ignore[arg-type]
        else:
            edited = TaughtPoint(point.name, xyz=numbers[:3], pitch=numbers[3], roll=numbers[4])  # type: ignore[arg-type]
        return await submit(edited)

    fields = fields_for(taught)
    assert not isinstance(fields, str)
    switch = Switch("taught as", FORMS, taught, lambda chosen, typed: fields_for(chosen, typed))
    note = (
        f"Joints in degrees, or a pose in mm and degrees (solved by IK with elbow {elbow}): ↑ to 'taught as', "
        "then ← → switch."
    )
    return FormScreen(f"Edit {point.name}", fields, apply, note=note, switch=switch)


def delete_question(name: str, program: ProgramText | None, control_points: tuple[str, ...]) -> str:
    """What deleting point ``name`` does to the program and the Control Points list, asked before it is done."""
    uses = []
    lines = lines_using(program.text, name, program.line) if program else []
    if lines:
        uses.append(f"the program (line{'s' if len(lines) > 1 else ''} {', '.join(map(str, lines))})")
    if name in control_points:
        uses.append("the Control Points list")
    if not uses:
        return f"{name} is not used by the program or the Control Points list. (ctrl+z undoes a delete.)"
    after = []
    if name in control_points:
        after.append("it leaves the Control Points list")
    if lines:
        after.append("the program keeps its name and shows where it is missing")
    consequences = "; ".join(after)
    return f"{name} is used by {' and '.join(uses)}.\nDelete it anyway? {consequences[0].upper()}{consequences[1:]}."

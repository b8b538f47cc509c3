"""Every change a pane can ask of the workspace, as a value the app applies in one place, in the order asked.

An edit is worked out when the app applies it, from the workspace and the arm as they are then, not as the
pane last saw them: two quick presses of "record" make two points, and two of "move down" move a point two
rows. Each edit that changes something says what it did, in the imperative ("delete P6"), for the user and
for an undo history.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import tomlkit

from ..core import TaughtPoint
from ..core.workspace import Workspace

# What an edit can change; "file": another workspace was opened.
Part = Literal["points", "control_points", "parameters", "program", "file"]
RECORDED_DECIMALS = 3  # a thousandth of a degree: finer than the arm, short in the file


@dataclass(frozen=True)
class Done:
    label: str  # what was done, in the imperative: "delete P6"
    announce: str = ""  # what to tell the user, for a change that may not be in sight


# Changes the workspace given the arm's joints (degrees); None when there was nothing to change.
# A ValueError is a refusal, with the reason.
Change = Callable[[Workspace, np.ndarray], Done | None]


@dataclass(frozen=True)
class Edit:
    parts: frozenset[Part]
    change: Change


def _edit(*parts: Part) -> Callable[[Change], Edit]:
    return lambda change: Edit(frozenset(parts), change)


def first_free_name(points: Mapping[str, object]) -> str:
    number = 1
    while f"P{number}" in points:
        number += 1
    return f"P{number}"


def record_point() -> Edit:
    """The arm's posture as a new joint point, named P<n> with the first free n."""

    @_edit("points")
    def record(workspace: Workspace, posture: np.ndarray) -> Done:
        name = first_free_name(workspace.points)
        joints = tuple(round(float(value), RECORDED_DECIMALS) for value in posture)
        workspace.set_point(TaughtPoint(name, joints=joints))  # type: ignore[arg-type]
        return Done(f"record {name}", f"recorded {name}")

    return record


def set_point(point: TaughtPoint) -> Edit:
    @_edit("points")
    def change(workspace: Workspace, posture: np.ndarray) -> Done:
        workspace.set_point(point)
        return Done(f"edit {point.name}")

    return change


def rename_point(old: str, new: str) -> Edit:
    @_edit("points", "control_points", "program")
    def rename(workspace: Workspace, posture: np.ndarray) -> Done | None:
        if new == old:
            return None
        workspace.rename_point(old, new)
        return Done(f"rename {old} to {new}")

    return rename


def delete_point(name: str) -> Edit:
    @_edit("points", "control_points")
    def delete(workspace: Workspace, posture: np.ndarray) -> Done:
        workspace.delete_point(name)
        return Done(f"delete {name}", f"deleted {name}")

    return delete


def _list_edit(change: Callable[[list[str]], Done | None]) -> Edit:
    """An edit of the Control Points list: ``change`` rearranges a copy of it and says what it did."""

    @_edit("control_points")
    def edit(workspace: Workspace, posture: np.ndarray) -> Done | None:
        names = list(workspace.control_points)
        done = change(names)
        if done is not None:
            workspace.set_control_points(names)
        return done

    return edit


def append_control_points(added: Sequence[str]) -> Edit:
    def append(names: list[str]) -> Done:
        names.extend(added)
        listed = " ".join(added)
        return Done(f"add {listed} to the control points", f"added {listed} to the control points")

    return _list_edit(append)


def insert_control_point(index: int, name: str) -> Edit:
    def insert(names: list[str]) -> Done:
        names.insert(index, name)
        return Done(f"add {name} to the control points")

    return _list_edit(insert)


def remove_control_point(index: int) -> Edit:
    def remove(names: list[str]) -> Done | None:
        if not 0 <= index < len(names):
            return None
        return Done(f"remove {names.pop(index)} from the control points")

    return _list_edit(remove)


def move_control_point(index: int, offset: int) -> Edit:
    """Swap entry ``index`` with the one ``offset`` (±1) away; nothing past either end of the list."""

    def move(names: list[str]) -> Done | None:
        target = index + offset
        if not (0 <= index < len(names) and 0 <= target < len(names)):
            return None
        names[index], names[target] = names[target], names[index]
        return Done(f"move {names[target]} {'down' if offset > 0 else 'up'}")

    return _list_edit(move)


def set_parameter(name: str, value: object) -> Edit:
    @_edit("parameters")
    def change(workspace: Workspace, posture: np.ndarray) -> Done | None:
        if getattr(workspace.parameters, name) == value and type(getattr(workspace.parameters, name)) is type(value):
            return None
        workspace.set_parameter(name, value)
        return Done(f"set {name} to {spelled(value)}")

    return change


def spelled(value: object) -> str:
    """A value as the workspace file writes it: false, not False; "up" with its quotes."""
    return tomlkit.item(value).as_string()

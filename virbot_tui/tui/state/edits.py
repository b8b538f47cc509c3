"""Every change a pane can ask of the workspace, as a value the app applies in one place, in the order asked.

An edit is worked out when the app applies it, from the workspace and the arm as they are then, not as the
pane last saw them: two quick presses of "record" make two points, and two of "move down" move a point two
rows. Each edit that changes something says what it did, in the imperative ("delete P6"), and hands back its
inverse: the edit that puts back what it changed, worked out from what was there. Applying an inverse hands
back the inverse of that, so undo and redo are the same operation, and any step can be undone and redone
again (:class:`History`).

Most inverses put the old values back through the workspace's own edits (an edited point its old values, a
reordered list its old order), which costs what the edit did. A deleted point takes its comment and its
place in the file with it, and the entries the Control Points list had of it: deleting keeps the file's text
as it was and the inverse reads it back, keeping the program as typed since.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from ...core import Approach, RobotModel, TaughtPoint
from ...core.collision import Obstacle
from ...core.diagnostics import show_value
from ...core.errors import EditRefused
from ...core.workspace import Workspace, loads_workspace

# What an edit can change; "file": another workspace was opened.
Part = Literal["points", "control_points", "parameters", "approach", "obstacles", "program", "file"]
RECORDED_DECIMALS = 3  # a thousandth of a degree or of a mm: finer than the arm, short in the file
HISTORY_STEPS = 200  # the oldest steps go beyond this: a deletion keeps the file's text


@dataclass(frozen=True)
class Done:
    label: str  # what was done, in the imperative: "delete P6"
    undo: Edit  # puts back what this did; applying it hands back this again, to redo
    announce: str = ""  # what to tell the user, for a change that may not be in sight
    workspace: Workspace | None = None  # a workspace read back from an earlier text, to use from now on


# Changes the workspace given the arm's joints (degrees); None when there was nothing to change.
# An EditRefused is a refusal, with the reason.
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


# -- points ----------------------------------------------------------------------------------------------------


def record_point(cartesian: RobotModel | None = None) -> Edit:
    """The arm's posture as a new point named P<n> (the first free n): its joints, or with ``cartesian``
    the pose that robot's gripper has there (x, y, z, pitch, roll)."""

    @_edit("points")
    def record(workspace: Workspace, posture: np.ndarray) -> Done:
        name = first_free_name(workspace.points)
        if cartesian is None:
            point = TaughtPoint(name, joints=_rounded(posture))  # type: ignore[arg-type]
        else:
            x, y, z, pitch, roll = _rounded(cartesian.fk(posture))
            point = TaughtPoint(name, xyz=(x, y, z), pitch=pitch, roll=roll)
        done = _add_point(point).change(workspace, posture)
        form = "joints" if cartesian is None else "a Cartesian pose"
        return replace(done, label=f"record {name}", announce=f"recorded {name} as {form}")  # type: ignore[arg-type]

    return record


def _rounded(values: np.ndarray) -> tuple[float, ...]:
    return tuple(round(float(value), RECORDED_DECIMALS) + 0.0 for value in values)  # + 0.0: no -0.0


def duplicate_point(name: str) -> Edit:
    """A copy of point ``name`` under the first free name P<n>, last in the list."""

    @_edit("points")
    def duplicate(workspace: Workspace, posture: np.ndarray) -> Done:
        if name not in workspace.points:
            raise EditRefused(f"no point named {name!r}")
        copy = replace(workspace.points[name], name=first_free_name(workspace.points))
        done = _add_point(copy).change(workspace, posture)
        return replace(done, label=f"duplicate {name} as {copy.name}", announce=f"{copy.name} is a copy of {name}")  # type: ignore[arg-type]

    return duplicate


def set_point(point: TaughtPoint) -> Edit:
    """Give a point these values (and form), or add it last when there is none of that name."""

    @_edit("points")
    def change(workspace: Workspace, posture: np.ndarray) -> Done | None:
        old = workspace.points.get(point.name)
        if old is None:
            return _add_point(point).change(workspace, posture)
        if old == point:
            return None
        workspace.set_point(point)
        return Done(f"edit {point.name}", set_point(old))

    return change


def _add_point(point: TaughtPoint) -> Edit:
    @_edit("points")
    def add(workspace: Workspace, posture: np.ndarray) -> Done:
        workspace.set_point(point)
        return Done(f"add {point.name}", _take_back(point.name))

    return add


def _take_back(name: str) -> Edit:
    """Remove a point that was just added (so no Control Points entry or comment of it is lost)."""

    @_edit("points")
    def take_back(workspace: Workspace, posture: np.ndarray) -> Done:
        point = workspace.points[name]
        workspace.delete_point(name)
        return Done(f"remove {name}", _add_point(point))

    return take_back


def rename_point(old: str, new: str, program_after: tuple[str, str] | None = None) -> Edit:
    """Rename a point everywhere. ``program_after``: (the program this rename's inverse was made with, the
    program before that rename) — the inverse puts that program back as it was when nothing was typed since,
    including any use of the new name the program had before (otherwise the typed program is renamed)."""

    @_edit("points", "control_points", "program")
    def rename(workspace: Workspace, posture: np.ndarray) -> Done | None:
        if new == old:
            return None
        before = workspace.program
        workspace.rename_point(old, new)
        if program_after is not None and before == program_after[0]:
            workspace.set_program(program_after[1])
        return Done(f"rename {old} to {new}", rename_point(new, old, (workspace.program, before)))

    return rename


def delete_point(name: str) -> Edit:
    """Remove a point and its Control Points entries (the program keeps the name and shows it missing)."""

    @_edit("points", "control_points")
    def delete(workspace: Workspace, posture: np.ndarray) -> Done:
        text = workspace.dumps()
        workspace.delete_point(name)
        return Done(f"delete {name}", _read_back(text, delete_point(name)), f"deleted {name}")

    return delete


def _read_back(text: str, redo: Edit) -> Edit:
    """The workspace that ``text`` holds, with the program as it is now; ``redo`` does again what ``text``
    was saved before."""

    @_edit("points", "control_points", "parameters", "approach", "obstacles")
    def read_back(workspace: Workspace, posture: np.ndarray) -> Done:
        # Read, not parsed for editing: an undo after another costs no tomlkit, the next edit parses it.
        restored, problems = loads_workspace(text, workspace.path, editable=False)
        if restored is None:  # the text was this app's own workspace: only a bug gets here
            raise EditRefused(f"cannot read the earlier workspace back: {problems[0].message}")
        restored.form, restored.disk = workspace.form, workspace.disk  # the same file as before
        restored.set_program(workspace.program)
        return Done("put back the workspace", redo, workspace=restored)

    return read_back


# -- the Control Points list -----------------------------------------------------------------------------------


def _list_edit(change: Callable[[list[str]], tuple[str, str] | None]) -> Edit:
    """An edit of the Control Points list: ``change`` rearranges a copy of it and says what it did (a label
    and what to tell the user), or None when it changed nothing; the inverse puts the old list back."""

    @_edit("control_points")
    def edit(workspace: Workspace, posture: np.ndarray) -> Done | None:
        old = list(workspace.control_points)
        names = list(old)
        said = change(names)
        if said is None:
            return None
        workspace.set_control_points(names)
        label, announce = said
        return Done(label, _list_edit(lambda listed: _replaced(listed, old)), announce)

    return edit


def _replaced(names: list[str], old: list[str]) -> tuple[str, str]:
    names[:] = old
    return "put back the list", ""


def append_control_points(added: Sequence[str]) -> Edit:
    def append(names: list[str]) -> tuple[str, str]:
        names.extend(added)
        listed = " ".join(added)
        return f"add {listed} to the control points", f"added {listed} to the control points"

    return _list_edit(append)


def insert_control_point(index: int, name: str) -> Edit:
    def insert(names: list[str]) -> tuple[str, str]:
        names.insert(index, name)
        return f"add {name} to the control points", ""

    return _list_edit(insert)


def remove_control_points(indices: Sequence[int]) -> Edit:
    """Take the entries at these rows out of the list (the points stay)."""

    def remove(names: list[str]) -> tuple[str, str] | None:
        rows = sorted({index for index in indices if 0 <= index < len(names)}, reverse=True)
        if not rows:
            return None
        removed = [names.pop(row) for row in rows][::-1]
        return f"remove {' '.join(removed)} from the control points", ""

    return _list_edit(remove)


def move_control_points(indices: Sequence[int], offset: int) -> Edit:
    """Move the entries at these rows one row up (``offset`` -1) or down (+1), keeping their order: a
    block moves as one; nothing moves when one of them would leave the list."""

    def move(names: list[str]) -> tuple[str, str] | None:
        moved = rows_moved(names, indices, offset)
        if moved is None:
            return None
        names[:] = moved
        entries = " ".join(moved[row + offset] for row in sorted(set(indices)))
        return f"move {entries} {'down' if offset > 0 else 'up'}", ""

    return _list_edit(move)


def rows_moved(names: Sequence[str], rows: Sequence[int], offset: int) -> list[str] | None:
    """``names`` with the entries at ``rows`` one row up (-1) or down (+1); None when one would leave it."""
    chosen = sorted(set(rows), reverse=offset > 0)
    if not chosen or not all(0 <= row < len(names) and 0 <= row + offset < len(names) for row in chosen):
        return None
    moved = list(names)
    for row in chosen:
        moved[row], moved[row + offset] = moved[row + offset], moved[row]
    return moved


# -- the obstacles ----------------------------------------------------------------------------------------------


def set_obstacle(index: int | None, box: Obstacle) -> Edit:
    """Give box ``index`` (0-based) these values, or add the box last (None)."""

    @_edit("obstacles")
    def change(workspace: Workspace, posture: np.ndarray) -> Done | None:
        if index is None:
            workspace.set_obstacle(None, box)
            added = len(workspace.obstacles) - 1
            return Done(f"add the box {box.name}", delete_obstacle(added), f"added the box {box.name}")
        old = workspace.obstacles[index]
        if old == box:
            return None
        workspace.set_obstacle(index, box)
        return Done(f"edit the box {box.name}", set_obstacle(index, old))

    return change


def delete_obstacle(index: int) -> Edit:
    """Remove box ``index`` (0-based); undone, the file's text comes back as it was, with the box's comments."""

    @_edit("obstacles")
    def delete(workspace: Workspace, posture: np.ndarray) -> Done:
        text = workspace.dumps()
        name = workspace.obstacles[index].name if 0 <= index < len(workspace.obstacles) else str(index + 1)
        workspace.delete_obstacle(index)
        return Done(f"delete the box {name}", _read_back(text, delete_obstacle(index)), f"deleted the box {name}")

    return delete


# -- parameters and the approach -------------------------------------------------------------------------------


def set_parameter(name: str, value: object) -> Edit:
    @_edit("parameters")
    def change(workspace: Workspace, posture: np.ndarray) -> Done | None:
        old = getattr(workspace.parameters, name)
        if old == value and type(old) is type(value):
            return None
        workspace.set_parameter(name, value)
        return Done(f"set {name} to {show_value(value)}", set_parameter(name, old))

    return change


def set_approach(approach: Approach | None) -> Edit:
    """The approach the Control Points list is checked with and GS writes, kept in the workspace."""

    @_edit("approach")
    def change(workspace: Workspace, posture: np.ndarray) -> Done | None:
        old = workspace.approach
        if old is approach:
            return None
        workspace.set_approach(approach)
        label = f"set the approach to {approach.value}" if approach else "take the approach out of the file"
        return Done(label, set_approach(old))

    return change


def next_approach(shown: Approach) -> Edit:
    """The approach after the workspace's in FRONT, UP, BACK, FIXED, FREE (after ``shown``, the one the
    pane shows, when the file has none), worked out when applied, so that each quick press moves on one."""

    @_edit("approach")
    def cycle(workspace: Workspace, posture: np.ndarray) -> Done | None:
        approaches = list(Approach)
        current = workspace.approach or shown
        return set_approach(approaches[(approaches.index(current) + 1) % len(approaches)]).change(workspace, posture)

    return cycle


# -- undo and redo -----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Step:
    """One edit in the history: what it did, and the edit that crosses it from state ``start`` to ``end``
    (back on the undo list, forward again on the redo list)."""

    label: str
    edit: Edit
    start: int
    end: int


class History:
    """Undo and redo of the workspace edits: each step holds the inverse of what it did.

    The states between the edits are numbered, so that a save can say which one is on disk (undoing back
    to it leaves no unsaved change). Textual-free: the session keeps it.
    """

    def __init__(self) -> None:
        self.undoable: list[Step] = []
        self.redoable: list[Step] = []
        self.state = 0
        self._states = 0

    def did(self, done: Done) -> None:
        """A new edit: it can be undone; what was undone before it can no longer be redone."""
        self._states += 1
        self.undoable.append(Step(done.label, done.undo, self._states, self.state))
        self.state = self._states
        del self.undoable[:-HISTORY_STEPS]
        self.redoable.clear()

    def undo(self, apply: Callable[[Edit], Done | None]) -> Step | None:
        """Undo the last step with ``apply``: the step, or None when there is nothing to undo. An EditRefused
        from ``apply`` leaves the history as it was."""
        return self._cross(self.undoable, self.redoable, apply)

    def redo(self, apply: Callable[[Edit], Done | None]) -> Step | None:
        return self._cross(self.redoable, self.undoable, apply)

    def _cross(self, taken: list[Step], other: list[Step], apply: Callable[[Edit], Done | None]) -> Step | None:
        if not taken:
            return None
        step = taken[-1]
        done = apply(step.edit)
        taken.pop()
        if done is not None:  # an inverse always changes something; None would leave nothing to cross back
            other.append(Step(step.label, done.undo, step.end, step.start))
        self.state = step.end
        return step

"""Undo and redo of every workspace edit, on the session (no app): each edit undone gives back the workspace's
values and its text, and redone gives the edited ones again."""

from __future__ import annotations

import shutil
import tomllib
from pathlib import Path

import numpy as np
import pytest
from conftest import DATA, ROBOT

from virbot_tui.core import Approach, TaughtPoint
from virbot_tui.tui.state import edits
from virbot_tui.tui.state.edits import HISTORY_STEPS
from virbot_tui.tui.state.session import Session, open_session

# The same points written by hand: sub-tables, integers, comments, a comment line between two points.
HAND_WRITTEN_POINTS = """[points]
P1 = { xyz = [380, -120, 300], pitch = 0, roll = 0 }   # the first
# the middle ones
P2 = {xyz=[420,-40,360],pitch=0,roll=0}
P3 = { xyz = [420.0, 40.0, 360.0], pitch = 0.0, roll = 0.0 }
P4 = { xyz = [380.0, 120.0, 300.0], pitch = 0.0, roll = 0.0 }
P5 = { xyz = [300.0, 150.0, 150.0], pitch = -90.0, roll = 0.0 }
FAR = { xyz = [900.0, 0.0, 300.0], pitch = 0.0, roll = 0.0 }

[points.P6]   # a point as a table of its own
joints = [0, 60, -30, -30, 0]
"""


def workspace_copy(tmp_path: Path, hand_written: bool = False) -> Path:
    path = tmp_path / "cell.toml"
    shutil.copyfile(DATA / "tui_workspace.toml", path)
    if hand_written:
        text = path.read_text()
        path.write_text(text[: text.index("[points]")] + HAND_WRITTEN_POINTS)
    return path


def state(session: Session) -> tuple:
    """Everything an edit can change, as values: compared before and after an undo."""
    workspace = session.workspace
    return (
        workspace.dumps(),
        list(workspace.points.items()),
        list(workspace.control_points),
        workspace.parameters,
        workspace.approach,
        session.program_text,
        (workspace.program_line, workspace.program_column),
    )


EDITS = {
    "record joints": lambda: edits.record_point(),
    "record cartesian": lambda: edits.record_point(ROBOT),
    "duplicate": lambda: edits.duplicate_point("P3"),
    "edit a point": lambda: edits.set_point(TaughtPoint("P1", xyz=(390.0, -110.0, 290.0), pitch=10.0, roll=5.0)),
    "edit as joints": lambda: edits.set_point(TaughtPoint("P2", joints=(0.0, 60.0, -30.0, -30.0, 0.0))),
    "edit a table point": lambda: edits.set_point(TaughtPoint("P6", joints=(5.0, 60.0, -30.0, -30.0, 0.0))),
    "add a point": lambda: edits.set_point(TaughtPoint("NEW", joints=(5.0, 60.0, -30.0, -30.0, 0.0))),
    "rename": lambda: edits.rename_point("P1", "pick"),
    "delete a used point": lambda: edits.delete_point("P2"),
    "delete a table point": lambda: edits.delete_point("P6"),
    "append control points": lambda: edits.append_control_points(["P5", "FAR"]),
    "insert a control point": lambda: edits.insert_control_point(1, "P5"),
    "remove control points": lambda: edits.remove_control_points([0, 2]),
    "move control points": lambda: edits.move_control_points([1, 2], 1),
    "set a parameter": lambda: edits.set_parameter("granularity", 20),
    "set a choice": lambda: edits.set_parameter("elbow", "down"),
    "set the approach": lambda: edits.set_approach(Approach.UP),
    "cycle the approach": lambda: edits.next_approach(Approach.FRONT),
}


@pytest.mark.parametrize("hand_written", [False, True], ids=["app-written", "hand-written"])
@pytest.mark.parametrize("kind", list(EDITS))
def test_every_edit_undone_gives_the_workspace_back_and_redone_gives_the_edit_again(tmp_path, kind, hand_written):
    session = open_session(workspace_copy(tmp_path, hand_written))
    session.posture = np.array([10.0, 100.0, -80.0, -60.0, 15.0])
    before = state(session)
    done = session.apply(EDITS[kind]())
    assert done is not None
    after = state(session)
    assert after != before
    step = session.undo()
    assert step is not None and step.label == done.label
    undone = state(session)
    if hand_written and kind.startswith("edit"):
        # The point's numbers come back as the app writes them: the values, the comment, the place are the same.
        assert tomllib.loads(undone[0]) == tomllib.loads(before[0]) and undone[1:] == before[1:]
        assert "# the first" in undone[0] and "[points.P6]   # a point as a table of its own" in undone[0]
    else:
        assert undone == before
    assert session.redo().label == done.label
    assert state(session) == after
    assert session.undo() is not None and state(session) == undone


def test_many_edits_undone_in_turn_give_the_opened_file_back_byte_for_byte(tmp_path):
    path = workspace_copy(tmp_path)
    session = open_session(path)
    opened = path.read_text()
    labels = [session.apply(make()).label for kind, make in EDITS.items() if not kind.startswith("cycle")]
    final = state(session)
    undone = [session.undo().label for _ in labels]
    assert undone == labels[::-1]
    assert session.workspace.dumps() == opened
    assert session.undo() is None
    assert [session.redo().label for _ in labels] == labels
    assert state(session) == final and session.redo() is None


def test_a_new_edit_after_an_undo_drops_what_could_be_redone(tmp_path):
    session = open_session(workspace_copy(tmp_path))
    session.apply(edits.set_parameter("granularity", 20))
    session.undo()
    session.apply(edits.set_parameter("tension", 0.25))
    assert session.redo() is None
    assert session.workspace.parameters.granularity == 50


def test_undoing_a_delete_keeps_what_was_typed_since(tmp_path):
    session = open_session(workspace_copy(tmp_path))
    session.apply(edits.delete_point("P2"))
    typed = session.program_text + "GP P5;\n"
    session.type_program(typed)
    session.undo()
    assert "P2" in session.workspace.points and session.workspace.control_points == ["P1", "P2", "P3", "P4"]
    assert session.program_text == typed


def test_undoing_a_rename_renames_back_in_the_program_as_typed_since(tmp_path):
    session = open_session(workspace_copy(tmp_path))
    original = session.program_text
    session.apply(edits.rename_point("P1", "pick"))
    session.undo()
    assert session.program_text == original  # nothing typed: exactly the program it had
    session.redo()
    session.type_program(session.program_text + "GP pick;\n")
    session.undo()
    assert session.program_text == original + "GP P1;\n"  # what was typed with the new name follows the point


def test_undo_back_to_the_saved_state_leaves_nothing_unsaved_and_the_history_survives_the_save(tmp_path):
    session = open_session(workspace_copy(tmp_path))
    session.apply(edits.set_parameter("granularity", 20))
    session.save()
    assert not session.dirty
    session.undo()
    assert session.dirty and session.workspace.parameters.granularity == 50
    session.redo()
    assert not session.dirty


def test_the_history_keeps_its_newest_steps(tmp_path):
    session = open_session(workspace_copy(tmp_path))
    for step in range(HISTORY_STEPS + 5):
        session.apply(edits.set_parameter("granularity", 10 + step))
    while session.undo() is not None:
        pass
    assert session.workspace.parameters.granularity == 10 + 4


def test_an_edit_that_changes_nothing_is_not_a_step(tmp_path):
    session = open_session(workspace_copy(tmp_path))
    assert session.apply(edits.set_parameter("granularity", 50)) is None
    assert session.apply(edits.move_control_points([0], -1)) is None
    assert session.undo() is None and not session.dirty


def test_moving_marked_rows_moves_them_as_a_block_in_their_order():
    assert edits.rows_moved(["a", "b", "c", "d"], [1, 2], 1) == ["a", "d", "b", "c"]
    assert edits.rows_moved(["a", "b", "c", "d"], [1, 3], -1) == ["b", "a", "d", "c"]
    assert edits.rows_moved(["a", "b", "c", "d"], [0, 1], -1) is None  # the first cannot go higher

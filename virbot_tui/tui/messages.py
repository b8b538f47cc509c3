"""How the panes and the app talk.

Changes to the session (the workspace, the approach, typing) reach the app at once through the session's
listener. Upward (a pane asks the app; these bubble): move the arm, put a statement in the program.
Downward (the app tells every pane; these do not bubble): the workspace changed, a new plan or draft is
ready, the arm moved, the run advanced.
"""

from __future__ import annotations

import numpy as np
from textual.message import Message

from ..core.check import CheckResult
from .planning import Draft
from .run_controller import RunState
from .session import Part


class ArmMoved(Message):
    """A pane moved the arm to these joints (degrees)."""

    def __init__(self, joints: np.ndarray) -> None:
        super().__init__()
        self.joints = np.array(joints, dtype=float)


class InsertStatement(Message):
    """Put this statement into the program at the editor's cursor."""

    def __init__(self, statement: str) -> None:
        super().__init__()
        self.statement = statement


class WorkspaceUpdated(Message, bubble=False):
    """These parts of the workspace changed ("file": another workspace was opened)."""

    def __init__(self, parts: frozenset[Part]) -> None:
        super().__init__()
        self.parts = parts


class PlanUpdated(Message, bubble=False):
    def __init__(self, result: CheckResult) -> None:
        super().__init__()
        self.result = result


class DraftUpdated(Message, bubble=False):
    def __init__(self, draft: Draft) -> None:
        super().__init__()
        self.draft = draft


class PostureChanged(Message, bubble=False):
    def __init__(self, joints: np.ndarray) -> None:
        super().__init__()
        self.joints = joints


class RunUpdated(Message, bubble=False):
    def __init__(self, state: RunState) -> None:
        super().__init__()
        self.state = state

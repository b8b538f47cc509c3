"""One error family: what virbot refuses on purpose is a VirbotError (an edit, a value or a save an
EditRefused), so that the app and the command line tell a refusal from a bug."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from conftest import DATA

from virbot_tui.core import ER4PC, PathTooLong, TaughtPoint
from virbot_tui.core.curves import CoincidentPoints, DegenerateArc, arc_frame, smooth_curve
from virbot_tui.core.errors import EditRefused, VirbotError
from virbot_tui.core.parameters import validate_parameter
from virbot_tui.core.workspace import NotEditable, SaveRefused, WorkspaceError, load_workspace, save_workspace
from virbot_tui.output.writer import OutputRefused


def workspace_copy(tmp_path: Path):
    path = tmp_path / "cell.toml"
    shutil.copyfile(DATA / "tui_workspace.toml", path)
    workspace, _ = load_workspace(path)
    return workspace


@pytest.mark.parametrize(
    "kind", [EditRefused, NotEditable, WorkspaceError, SaveRefused, OutputRefused, PathTooLong, DegenerateArc]
)
def test_every_refusal_is_a_virbot_error(kind):
    assert issubclass(kind, VirbotError)


@pytest.mark.parametrize("kind", [EditRefused, NotEditable, OutputRefused, PathTooLong, DegenerateArc])
def test_a_refused_value_is_still_a_value_error_for_callers_that_catch_those(kind):
    assert issubclass(kind, ValueError)


@pytest.mark.parametrize(
    ("edit", "reason"),
    [
        (lambda w: w.rename_point("P1", "P2"), "already exists"),
        (lambda w: w.rename_point("P9", "Q"), "no point named"),
        (lambda w: w.delete_point("P9"), "no point named"),
        (lambda w: w.set_control_points(["P1", 7]), "must be text"),
        (lambda w: w.set_parameter("granularity", 0), "granularity must be"),
        (lambda w: w.set_parameter("granularty", 50), "did you mean granularity"),
        (lambda w: w.set_point("P1"), "takes a TaughtPoint"),
    ],
)
def test_a_workspace_edit_it_refuses_raises_edit_refused_and_changes_nothing(tmp_path, edit, reason):
    workspace = workspace_copy(tmp_path)
    before = workspace.dumps()
    with pytest.raises(EditRefused, match=reason):
        edit(workspace)
    assert workspace.dumps() == before


def test_a_parameter_typed_in_that_is_out_of_range_is_refused():
    with pytest.raises(EditRefused, match="tension"):
        validate_parameter("tension", "not a number")


def test_saving_a_workspace_that_did_not_load_is_refused(tmp_path):
    with pytest.raises(EditRefused, match="did not load"):
        save_workspace(None, tmp_path / "x.toml")  # type: ignore[arg-type]


def test_curve_errors_from_bad_points_name_their_kind():
    with pytest.raises(CoincidentPoints, match="are equal"):
        smooth_curve(np.array([[0.0, 0, 0], [0, 0, 0], [1, 0, 0], [2, 0, 0]]), 10, 0.5, "centripetal")
    with pytest.raises(DegenerateArc):
        arc_frame(np.zeros(3), np.array([1.0, 0, 0]), np.array([2.0, 0, 0]))


def test_an_api_argument_of_the_wrong_shape_is_a_plain_value_error_not_a_refusal():
    with pytest.raises(ValueError) as raised:
        ER4PC().fk(np.zeros(4))
    assert not isinstance(raised.value, VirbotError)
    assert TaughtPoint  # the public names the examples use stay importable

"""The workspace's [[obstacles]] (REFERENCE §9): read, checked with positioned errors, kept through edits and saves,
drawn by the plot, and the command line's parameterization option."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest
from conftest import REPOSITORY, virbot

from virbot_tui.core.collision import Obstacle
from virbot_tui.core.plot import OBSTACLE_STYLE, TABLE_STYLE, Scene, render_view
from virbot_tui.core.workspace import loads_workspace, new_workspace, save_workspace

HEAD = 'version = 1\nprogram = """\nHOME;\n"""\n'
GOOD = """# the cell
[[obstacles]]
name = "jig"            # clamped to the table
min = [250.0, -50.0, 0.0]
max = [350.0, 50.0, 80.0]

[[obstacles]]
name = "post"
min = [-300, 100, 0]
max = [-200, 200, 300]
"""


def test_obstacles_are_read_in_file_order_and_the_file_survives_edits_byte_for_byte(tmp_path: Path) -> None:
    workspace, diagnostics = loads_workspace(HEAD + GOOD)
    assert diagnostics == []
    assert workspace.obstacles == (
        Obstacle("jig", (250.0, -50.0, 0.0), (350.0, 50.0, 80.0)),
        Obstacle("post", (-300.0, 100.0, 0.0), (-200.0, 200.0, 300.0)),
    )
    assert workspace.dumps() == HEAD + GOOD
    workspace.set_parameter("granularity", 20)
    path = save_workspace(workspace, tmp_path / "cell.toml")
    text = path.read_text()
    assert GOOD in text and "granularity = 20" in text
    again, _ = loads_workspace(text)
    assert again.obstacles == workspace.obstacles


def test_a_new_workspace_shows_how_to_write_an_obstacle() -> None:
    lines = new_workspace().dumps().splitlines()
    first = lines.index("# [[obstacles]]")
    example = lines[first : lines.index("", first)]
    uncommented = HEAD + "\n".join(line.removeprefix("# ") for line in example) + "\n"
    workspace, diagnostics = loads_workspace(uncommented)
    assert diagnostics == [] and workspace.obstacles == (Obstacle("fixture", (250.0, -50.0, 0.0), (350.0, 50.0, 80.0)),)


def box(**keys: str) -> str:
    fields = {"name": '"jig"', "min": "[250.0, -50.0, 0.0]", "max": "[350.0, 50.0, 80.0]", **keys}
    return "[[obstacles]]\n" + "".join(f"{key} = {value}\n" for key, value in fields.items() if value is not None)


@pytest.mark.parametrize(
    ("table", "line", "column", "message"),
    [
        (box(max="[350.0, 50.0, -10.0]"), 8, 1, "obstacle 'jig': min z 0 is not below max z -10 mm"),
        (
            box(min="[250.0, -50.0]"),
            7,
            1,
            "obstacle 'jig': min must be 3 finite numbers (x, y, z), got 2 ([250.0, -50.0])",
        ),
        (box(max='["a", 1, 2]'), 8, 1, "obstacle 'jig': max must be 3 finite numbers (x, y, z), got [\"a\", 1, 2]"),
        (
            box(min="[nan, 0.0, 0.0]"),
            7,
            1,
            "obstacle 'jig': min must be 3 finite numbers (x, y, z), got [nan, 0.0, 0.0]",
        ),
        (box(max="[1e9, 50.0, 80.0]"), 8, 1, "obstacle 'jig': max value 1000000000.0 is too large (at most ±1e+06 mm)"),
        (box(name=None), 5, 3, "obstacle 1 has no name"),
        (
            box(name='"  "'),
            6,
            1,
            'obstacle 1 has the name "  ": a name is 1 to 60 printable characters, not only spaces',
        ),
        (box(max=None), 5, 3, "obstacle 'jig' has no max"),
        (box() + "\n" + box(), 11, 1, "obstacle 2 is named 'jig', like an obstacle before it"),
    ],
)
def test_a_bad_box_is_an_error_at_its_place_and_is_left_out(table: str, line: int, column: int, message: str) -> None:
    workspace, diagnostics = loads_workspace(HEAD + table)
    (error,) = [d for d in diagnostics if d.is_error]
    assert (error.code, error.line, error.column, error.message) == ("invalid-file", line, column, message)
    assert workspace is not None  # the rest of the workspace is still usable
    assert len(workspace.obstacles) == (1 if "like an obstacle before it" in message else 0)


def test_an_unknown_key_in_a_box_is_a_warning_that_suggests_the_known_one() -> None:
    workspace, diagnostics = loads_workspace(HEAD + box(mxa="3"))
    (warning,) = diagnostics
    assert warning.severity == "warning" and warning.line == 9
    assert warning.message == "unknown key 'mxa' in obstacle 'jig' (did you mean max?)"
    assert len(workspace.obstacles) == 1


def test_obstacles_that_are_not_a_list_of_tables_are_reported() -> None:
    workspace, diagnostics = loads_workspace(HEAD + "obstacles = 3\n")
    assert [d.message for d in diagnostics] == ["obstacles must be a list of boxes, got 3"]
    _, diagnostics = loads_workspace(HEAD + "obstacles = [1]\n")
    assert diagnostics[0].message == "obstacle 1 must be a table with a name, min and max, got 1"


def test_inline_boxes_are_read_too() -> None:
    inline = 'obstacles = [{ name = "a", min = [0, 0, 0], max = [1, 1, 1] }]\n'
    workspace, diagnostics = loads_workspace(HEAD + inline)
    assert diagnostics == [] and workspace.obstacles[0].name == "a"


# -- the plot ---------------------------------------------------------------------------------------------


def styled_cells(text, style: str) -> int:
    return sum(span.end - span.start for span in text.spans if span.style == style)


def test_the_plot_outlines_each_box_in_every_view_and_the_table_in_the_front_and_side_views() -> None:
    scene = Scene(
        path=np.array([[0.0, 0.0, 0.0], [400.0, 300.0, 500.0]]),
        obstacles=np.array([[[100.0, 100.0, 50.0], [300.0, 200.0, 250.0]]]),
        table=True,
    )
    for view in ("top", "front", "side"):
        text = render_view(scene, view, 60, 24)
        assert styled_cells(text, OBSTACLE_STYLE) > 20, view
        assert (styled_cells(text, TABLE_STYLE) > 0) == (view != "top"), view


def test_the_boxes_are_inside_the_plots_bounds() -> None:
    from virbot_tui.core.plot import scene_bounds

    scene = Scene(path=np.zeros((2, 3)), obstacles=[[[-500.0, -10.0, 0.0], [-400.0, 10.0, 30.0]]])
    low, high = scene_bounds(scene)
    assert low[0] <= -500 and high[2] >= 30


# -- the command line -------------------------------------------------------------------------------------


def test_run_takes_the_parameterization_and_warns_of_an_ignored_tension(tmp_path: Path) -> None:
    deburr = REPOSITORY / "programs" / "deburr.toml"
    outputs = {}
    for kind in ("centripetal", "chordal"):
        result = virbot("run", deburr, "--parameterization", kind, "--out", tmp_path / f"{kind}.csv", cwd=tmp_path)
        assert result.returncode == 0, result.stderr.decode()
        outputs[kind] = np.loadtxt(tmp_path / f"{kind}.csv", delimiter=",", skiprows=1)
    assert np.abs(outputs["centripetal"][:, 5:8] - outputs["chordal"][:, 5:8]).max() > 1.0
    result = virbot("run", deburr, "--tension", "0.7", "--out", tmp_path / "t.csv", cwd=tmp_path)
    assert result.returncode == 0
    ignored = 'tension 0.7 is ignored: it shapes only the uniform curve, and parameterization is "centripetal"'
    assert f"warning: --tension: {ignored}" in result.stderr.decode()
    result = virbot("run", deburr, "--parameterization", "uniform", "--out", tmp_path / "u.csv", cwd=tmp_path)
    assert result.returncode == 1 and b"error[unreachable-point]" in result.stderr  # the uniform curve overshoots
    result = virbot("run", deburr, "--parameterization", "spline", cwd=tmp_path)
    assert result.returncode == 2 and b"invalid choice: 'spline'" in result.stderr


def test_plot_draws_a_files_obstacles(tmp_path: Path) -> None:
    result = virbot("plot", REPOSITORY / "programs" / "deburr.toml", "--width", "120", cwd=tmp_path)
    assert result.returncode == 0, result.stderr.decode()
    assert tomllib.loads((REPOSITORY / "programs" / "deburr.toml").read_text())["obstacles"]

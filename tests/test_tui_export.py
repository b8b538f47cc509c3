"""Exporting from the app: F9 or the command palette, the dialog's format and file, the result or the refusal."""

from __future__ import annotations

import numpy as np
import pytest
from tui_helpers import messages, settle

from virbot_tui.tui.dialogs.export_dialog import ExportScreen

pytestmark = pytest.mark.tui


async def choose(pilot, steps: int, path) -> None:
    """In the open dialog: step the format ``steps`` times, type the file and press enter."""
    for _ in range(steps):
        await pilot.press("right")
    field = pilot.app.screen.query_one("#export-path")
    field.value = str(path)
    field.focus()
    await pilot.press("enter")
    await pilot.pause()


async def test_f9_exports_the_program_as_csv_and_says_how_many_rows(app_pilot, tmp_path):
    pilot = app_pilot
    await pilot.press("f9")
    assert isinstance(pilot.app.screen, ExportScreen)
    assert pilot.app.screen.query_one("#export-path").value.endswith("cell.yaml")
    await pilot.press("right", "right", "right")  # ros2 -> kutzer -> its simulator -> csv
    assert pilot.app.screen.query_one("#export-path").value.endswith("cell.csv")  # the name follows the format
    await choose(pilot, 0, tmp_path / "cell_100hz.csv")
    assert not isinstance(pilot.app.screen, ExportScreen)
    rows = np.loadtxt(tmp_path / "cell_100hz.csv", delimiter=",", skiprows=1)
    assert rows[1, 0] == pytest.approx(0.01) and rows[-1, 0] == pytest.approx(pilot.app.plan.plan.duration)
    assert messages(pilot.app)[-1] == f"cell_100hz.csv: {len(rows):,} rows (csv)"


async def test_enter_on_the_format_exports_to_the_file_named_after_the_workspace(app_pilot, workspace_file):
    pilot = app_pilot
    await pilot.press("f9", "enter")  # the format has the focus as the dialog opens
    await pilot.pause()
    assert not isinstance(pilot.app.screen, ExportScreen)
    # the program closes and opens the gripper: a goal file per stretch, and the script that sends them
    first, script = workspace_file.with_suffix(".1.yaml"), workspace_file.with_suffix(".sh")
    assert first.read_text().startswith("#") and script.read_text().startswith("#!/bin/sh")
    assert not workspace_file.with_suffix(".yaml").exists()
    assert messages(pilot.app)[-1].startswith(f"{first} … ") and messages(pilot.app)[-1].endswith(" points (ros2)")


async def test_the_palette_exports_a_toolbox_script(app_pilot, tmp_path):
    pilot = app_pilot
    await pilot.press("ctrl+p")
    await pilot.press(*"export")
    await pilot.pause(0.3)
    await pilot.press("enter")
    await pilot.pause()
    assert isinstance(pilot.app.screen, ExportScreen)
    await choose(pilot, 1, tmp_path / "cell.m")
    script = (tmp_path / "cell.m").read_text()
    assert "ScorSetBSEPR([" in script and "% line 9: GS FRONT P1 P2 P3 P4" in script
    assert messages(pilot.app)[-1].startswith("cell.m: ") and messages(pilot.app)[-1].endswith(" waypoints (kutzer)")


@pytest.mark.app(program="GP P6;\nGP FAR;\n")
async def test_a_program_with_errors_is_not_exported_and_the_dialog_says_why(app_pilot, tmp_path):
    pilot = app_pilot
    out = tmp_path / "robot.yaml"
    out.write_text("yesterday's goals\n")
    await pilot.press("f9")
    await choose(pilot, 0, out)
    screen = pilot.app.screen
    assert isinstance(screen, ExportScreen)  # still open, saying why
    said = str(screen.query_one("#form-error").render())
    assert said.startswith("Nothing was written:\ncell.toml:") and "FAR" in said and "error[" in said
    assert out.read_text() == "yesterday's goals\n"
    assert not messages(pilot.app)  # the dialog says it: no toast over it (at 80×24 one hid half of the reasons)
    await pilot.press("escape")
    await settle(pilot)
    assert not isinstance(pilot.app.screen, ExportScreen)


@pytest.mark.app(program="GP P6;\nGP FAR;\nGP P6;\nGP FRONT FAR;\nGP P6;\nGP UP FAR;\n", size=(80, 24))
async def test_at_80x24_the_refusal_scrolls_inside_the_dialog_and_its_buttons_stay_on_screen(app_pilot, tmp_path):
    pilot = app_pilot
    await pilot.press("f9")
    await choose(pilot, 0, tmp_path / "robot.yaml")
    screen = pilot.app.screen
    assert isinstance(screen, ExportScreen)
    await pilot.pause()
    said = screen.query_one("#form-error")
    part = said.parent
    assert said.size.height > part.size.height > 0  # longer than the room the dialog has: it scrolls …
    box = screen.query_one(".dialog-box").region
    for button in screen.query("Button"):  # … and Export and Cancel are whole inside the box, on the screen
        assert box.contains_region(button.region) and screen.region.contains_region(button.region)
    await pilot.press("tab")  # from the file (typed in) to the refusal, to read the rest
    assert screen.focused is part
    await pilot.press("pagedown")
    await pilot.pause()
    assert part.scroll_y > 0


async def test_a_symlink_loop_for_the_file_is_refused_in_the_dialog_with_the_systems_reason(app_pilot, tmp_path):
    pilot = app_pilot
    (tmp_path / "loop.csv").symlink_to("round.csv")
    (tmp_path / "round.csv").symlink_to("loop.csv")
    await pilot.press("f9")
    await choose(pilot, 3, tmp_path / "loop.csv")  # csv
    screen = pilot.app.screen
    assert isinstance(screen, ExportScreen)  # still open, saying why
    said = str(screen.query_one("#form-error").render())
    assert said == f"cannot write {tmp_path / 'loop.csv'}: too many levels of symbolic links"

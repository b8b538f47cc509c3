"""The app as a whole: the layout at both sizes, pane keys, the help, the command palette, run_app."""

from __future__ import annotations

import inspect
import io
from pathlib import Path

from textual.command import CommandPalette

from virbot_tui.core import Approach
from virbot_tui.tui import app as app_module
from virbot_tui.tui.app import VirbotApp, run_app
from virbot_tui.tui.benchmark import build_workspace, time_edits
from virbot_tui.tui.commands import ActionsProvider, all_actions
from virbot_tui.tui.pane import Pane
from virbot_tui.tui.screens import HelpScreen
from virbot_tui.tui.session import open_session

PANE_KEYS = {"f2": "points", "f3": "control_points", "f4": "program", "f5": "preview", "f6": "parameters"}


def visible_panes(app) -> set[str]:
    return {pane.id for pane in app.query(Pane) if pane.region.area}


async def test_everything_is_visible_at_120_by_40(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        assert not app.narrow
        assert visible_panes(app) == set(PANE_KEYS.values())
        for pane in app.query(Pane):
            assert pane.region.right <= 120 and pane.region.bottom <= 40
        for pane in app.query(Pane):  # the key is on screen: in a str title "[F2]" would be markup, and vanish
            top = pane.render_lines(pane.region.reset_offset)[0].text
            assert f"{pane.PANE_TITLE} [{pane.PANE_KEY.upper()}]" in top


async def test_one_pane_at_a_time_at_80_by_24_and_the_keys_switch(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(80, 24)) as pilot:
        await settle(pilot)
        assert app.narrow
        assert visible_panes(app) == {"points"}
        for key, pane_id in PANE_KEYS.items():
            await pilot.press(key)
            await pilot.pause()
            assert visible_panes(app) == {pane_id}
            assert app.pane(pane_id).region.height >= 18
            focused = app.focused
            assert focused is not None and (focused is app.pane(pane_id) or app.pane(pane_id) in focused.ancestors)
        await pilot.resize_terminal(120, 40)
        await pilot.pause()
        assert not app.narrow and visible_panes(app) == set(PANE_KEYS.values())


async def test_the_tabs_switch_panes_with_the_mouse(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(80, 24)) as pilot:
        await settle(pilot)
        await pilot.click("#tab-preview")
        await pilot.pause()
        assert visible_panes(app) == {"preview"}


async def test_the_help_lists_every_pane_s_keys(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        await pilot.press("f1")
        await pilot.pause()
        assert isinstance(app.screen, HelpScreen)
        titles = [group.title for group in app.screen.groups]
        assert titles == ["Global", "Points", "Control points", "Program", "Preview"]
        keys = {keys for group in app.screen.groups for keys, _, _ in group.rows}
        assert {"F7", "^s", "r", "⇧↑", "^n"} <= keys
        await pilot.press("escape")
        await pilot.pause()
        assert not isinstance(app.screen, HelpScreen)


def test_every_binding_with_a_description_is_a_palette_action():
    actions = {
        (action.pane.__name__ if action.pane else "App", action.binding.action) for action in all_actions(VirbotApp)
    }
    assert ("App", "save") in actions and ("PointsPane", "record") in actions
    assert ("ControlPointsPane", "write_gs") in actions and ("PreviewPane", "cycle_views") in actions
    assert len(actions) >= 30


async def test_the_palette_runs_a_pane_action(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        assert ActionsProvider in app.COMMANDS
        await pilot.press("ctrl+p")
        await pilot.pause()
        assert isinstance(app.screen, CommandPalette)
        await pilot.press(*"points: record")
        await pilot.pause(0.3)
        await pilot.press("enter")
        await settle(pilot)
        assert "P7" in app.session.workspace.points


def test_run_app_has_the_signature_the_cli_calls():
    parameters = inspect.signature(run_app).parameters
    assert list(parameters) == ["path", "bundled_demo"]
    assert parameters["bundled_demo"].kind is inspect.Parameter.KEYWORD_ONLY
    assert app_module.run_app is run_app


async def test_the_title_shows_only_the_file_name(workspace_file: Path, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        assert app.sub_title == "cell.toml"
        assert str(workspace_file.parent) not in app.sub_title


def test_run_app_without_a_terminal_says_so(monkeypatch, capsys, workspace_file):
    monkeypatch.setattr("sys.stdin", io.StringIO(""))
    assert run_app(workspace_file, bundled_demo=False) == 2
    assert "the app needs a terminal" in capsys.readouterr().err


def test_typing_back_to_the_saved_program_is_not_a_change(workspace_file):
    session = open_session(workspace_file)
    saved = session.workspace.program
    session.type_program(saved + "GP P5;\n")
    assert session.dirty
    session.type_program(saved)
    assert not session.dirty


def test_the_control_points_start_with_the_program_s_first_approach(workspace_file):
    text = workspace_file.read_text().replace("GS FRONT P1 P2 P3 P4;", "GS BACK P1 P2 P3 P4;")
    workspace_file.write_text(text)
    assert open_session(workspace_file).approach is Approach.BACK


async def test_the_benchmark_measures_an_edit(tmp_path):
    path = build_workspace(tmp_path / "bench.toml", 6, 5)
    [seconds] = await time_edits(path, edits=1)
    assert 0 < seconds < 30

"""The app as a whole: the layout at both sizes, pane keys, the help, the command palette, how it is started."""

from __future__ import annotations

import io

import pytest
from textual.command import CommandPalette
from textual.content import Content
from textual.widgets import Footer
from textual.widgets._footer import FooterKey, FooterLabel
from tui_helpers import messages, running, screen_lines, settle

from virbot_tui import cli
from virbot_tui.core import Approach
from virbot_tui.core.language import KEYWORDS
from virbot_tui.demo import demo_path
from virbot_tui.tui import app as app_module
from virbot_tui.tui.app import VirbotApp, run_app
from virbot_tui.tui.benchmark import build_workspace, time_edits, time_frames
from virbot_tui.tui.benchmark import main as benchmark_main
from virbot_tui.tui.commands import INTRODUCTION, ActionsProvider, all_actions
from virbot_tui.tui.dialogs.screens import Choice, ConfirmScreen, HelpScreen
from virbot_tui.tui.panes.editor_pane import ProgramEditor
from virbot_tui.tui.panes.pane import Pane
from virbot_tui.tui.panes.preview_pane import PreviewPane
from virbot_tui.tui.state.session import open_session

pytestmark = pytest.mark.tui
PANE_KEYS = {"f2": "points", "f3": "control_points", "f4": "program", "f5": "preview", "f6": "parameters"}


def visible_panes(app) -> set[str]:
    return {pane.id for pane in app.query(Pane) if pane.region.area}


async def test_everything_is_visible_at_120_by_40_and_the_editor_has_the_width(app_pilot):
    app = app_pilot.app
    assert not app.pane_layout.narrow
    assert visible_panes(app) == set(PANE_KEYS.values())
    for pane in app.query(Pane):
        assert pane.region.right <= 120 and pane.region.bottom <= 40
        # the key is on screen: in a str title "[F2]" would be markup, and vanish
        assert f"{pane.PANE_TITLE} [{pane.PANE_KEY.upper()}]" in screen_lines(pane)[0]
    editor = app.query_one(ProgramEditor)
    assert editor.size.width >= 80 and editor.size.height >= 8
    line = "GP FRONT P1;   # a comment that a student writes to say where the arm goes"
    editor.insert(line + "\n", (0, 0))
    await app_pilot.pause()
    assert line in screen_lines(editor)[0]


@pytest.mark.app(size=(80, 24))
async def test_one_pane_at_a_time_at_80_by_24_and_the_keys_switch(app_pilot):
    app = app_pilot.app
    assert app.pane_layout.narrow
    assert visible_panes(app) == {"points"}
    for key, pane_id in PANE_KEYS.items():
        await app_pilot.press(key)
        assert visible_panes(app) == {pane_id}
        pane = app.pane_layout.pane(pane_id)
        assert pane.region.height >= 18
        focused = app.focused
        assert focused is not None and (focused is pane or pane in focused.ancestors)
    await app_pilot.resize_terminal(120, 40)
    assert not app.pane_layout.narrow and visible_panes(app) == set(PANE_KEYS.values())


async def test_a_terminal_shrunk_to_80_by_24_shows_the_pane_that_has_the_focus(app_pilot):
    # the first small size makes the tabs, whose first tab (Points) activates as they mount
    app = app_pilot.app
    await app_pilot.press("f4")
    await app_pilot.resize_terminal(80, 24)
    await settle(app_pilot)
    assert visible_panes(app) == {"program"}
    assert app.focused is app.query_one(ProgramEditor)
    assert app.query_one("#pane-tabs").active == "tab-program"


@pytest.mark.app(size=(80, 24))
async def test_the_tabs_switch_panes_with_the_mouse(app_pilot):
    await app_pilot.click("#tab-preview")
    assert visible_panes(app_pilot.app) == {"preview"}


async def test_the_help_lists_every_pane_s_keys_as_the_readme_does(app_pilot):
    app = app_pilot.app
    await app_pilot.press("f1")
    assert isinstance(app.screen, HelpScreen)
    titles = [group.title for group in app.screen.groups]
    assert titles == ["Global", "Points", "Control points", "Program", "Preview", "Parameters"]
    rows = {group.title: {keys: what for keys, what, _ in group.rows} for group in app.screen.groups}
    assert {"F7", "^s"} <= set(rows["Global"])
    assert rows["Points"]["enter"] == "Move to the point" and rows["Points"]["d"] == "Delete"
    assert rows["Program"]["enter"] == "Go to the problem" and "^n" in rows["Program"]
    assert "⇧↑" in rows["Control points"]
    await app_pilot.press("escape")
    assert not isinstance(app.screen, HelpScreen)


@pytest.mark.parametrize("size", [(120, 40), (80, 24)], ids=["120x40", "80x24"])
async def test_the_footer_shows_help_run_and_the_rate_whole_before_the_pane_s_keys_at_both_sizes(size, workspace_file):
    async with running(VirbotApp(workspace_file), size) as pilot:
        app = pilot.app
        for key, pane_id in PANE_KEYS.items():
            await pilot.press(key)
            await pilot.pause()
            footer = app.query_one(Footer)
            palette = footer.query_one(".-command-palette")
            keys = [item for item in footer.query(FooterKey) if item is not palette]
            assert all(item.region.right <= palette.region.x for item in keys), (pane_id, "runs off the footer")
            shown = {item.key_display: item.description for item in keys}
            assert shown["F1"] == "Help" and shown["F7"] == "Run/pause", pane_id
            labels = [str(label.render()) for label in footer.query(FooterLabel)]
            # the editor types < and > (they are the rate's only while a run plays)
            assert pane_id == "program" or ("<" in shown and "Playback ×1" in labels), pane_id
            if size == (120, 40):
                assert "F8" in shown, pane_id
        await pilot.press("f2")
        await pilot.pause()
        assert "Jog" in [str(label.render()) for label in app.query_one(Footer).query(FooterLabel)]
        await pilot.resize_terminal(60, 24)  # narrower than both: fitted again
        await pilot.pause(0.1)
        footer = app.query_one(Footer)
        assert all(item.region.right <= footer.region.right for item in footer.query(FooterKey))
        assert "F7" in {item.key_display for item in footer.query(FooterKey)}


@pytest.mark.app(size=(80, 24))
async def test_the_help_s_word_on_the_language_names_every_statement_in_lines_that_fit_80_columns(app_pilot):
    statements = [line for line in INTRODUCTION.split("\n\n")[1].splitlines() if line.startswith("  ")]
    assert set(KEYWORDS) <= {word.strip(";[") for line in statements for word in line.split()}
    await app_pilot.press("f1")
    await app_pilot.pause()
    shown = [line.rstrip() for line in screen_lines(app_pilot.app.screen.query_one(".help-introduction"))]
    assert all(statement in shown for statement in statements)  # each whole on a line of its own: none wraps


def test_every_binding_with_a_description_is_a_palette_action():
    actions = {
        (action.pane.__name__ if action.pane else "App", action.binding.action) for action in all_actions(VirbotApp)
    }
    assert ("App", "save") in actions and ("PointsPane", "record") in actions
    assert ("ControlPointsPane", "write_gs") in actions and ("PreviewPane", "cycle_views") in actions
    assert len(actions) >= 30


async def palette(pilot, query: str) -> None:
    await pilot.press("ctrl+p")
    assert isinstance(pilot.app.screen, CommandPalette)
    await pilot.press(*query)
    await pilot.pause(0.3)
    await pilot.press("enter")
    await settle(pilot)


async def test_the_palette_names_each_action_s_key(app_pilot):
    provider = ActionsProvider(app_pilot.app.screen)
    helps = {hit.text: Content.from_markup(hit.help).plain async for hit in provider.discover()}  # shown as markup
    assert helps["Points: Record"].startswith("r · record the posture")
    assert helps["Points: Smaller step"] == "[" and helps["Global: Save"].startswith("^s · ")


async def test_the_palette_runs_a_pane_action(app_pilot):
    assert ActionsProvider in app_pilot.app.COMMANDS
    await palette(app_pilot, "points: record")
    assert "P7" in app_pilot.app.session.workspace.points


async def test_the_palette_and_the_help_have_the_playback_rate_s_keys(app_pilot):
    app = app_pilot.app
    await palette(app_pilot, "faster playback")
    assert app.playback_rate == 2.0
    await app_pilot.press("f1")
    rows = {keys: what for group in app.screen.groups if group.title == "Global" for keys, what, _ in group.rows}
    assert rows["<"] == "Slower playback" and rows[">"] == "Faster playback"


async def test_validate_from_the_palette_says_what_it_found_from_any_pane(app_pilot):
    app = app_pilot.app
    assert app.focused.id == "points-table"
    await palette(app_pilot, "control points: validate")
    assert "all 4 control points are reachable with approach FRONT, elbow up" in messages(app)


async def test_the_title_shows_only_the_file_name(app_pilot, workspace_file):
    assert app_pilot.app.sub_title == "cell.toml"


def test_the_command_line_opens_the_app_on_the_file_or_on_the_bundled_demo(monkeypatch, workspace_file):
    opened = []
    monkeypatch.setattr(app_module, "run_app", lambda path, *, bundled_demo: opened.append((path, bundled_demo)) or 0)
    assert cli.main([str(workspace_file)]) == 0
    assert cli.main([]) == 0
    assert opened == [(workspace_file, False), (demo_path(), True)]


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


async def test_the_benchmark_times_an_edit_with_its_re_plan_inside_it(tmp_path):
    path = build_workspace(tmp_path / "bench.toml", 6, 5)
    [edit], [replan], [built] = await time_edits(path, edits=1)
    assert 0 < replan <= edit < 30  # the redrawn preview comes after the re-plan it shows
    assert built == (1, 1)  # the still scene built once, laid out and rasterised once


@pytest.mark.parametrize("joints", [False, True], ids=["views", "joints"])
async def test_the_benchmark_times_the_frames_of_a_run(tmp_path, joints):
    path = build_workspace(tmp_path / "bench.toml", 6, 5)
    frames = await time_frames(path, joints, frames=3)
    assert len(frames) == 3 and all(0 < frame < 30 for frame in frames)


def test_the_benchmark_s_help_names_it_and_says_what_it_times_whole(capsys):
    with pytest.raises(SystemExit):
        benchmark_main(["--help"])
    said = " ".join(capsys.readouterr().out.split())
    assert said.startswith("usage: python -m virbot_tui.tui.benchmark ")
    assert "and a frame of a run." in said  # not cut at the end of the docstring's first line


def test_the_benchmark_refuses_no_start_ups(capsys):
    with pytest.raises(SystemExit):  # 0 start-ups had no median: a traceback after minutes of measuring
        benchmark_main(["--runs", "0"])
    assert "--runs: a whole number from 1 to 1,000, got '0'" in capsys.readouterr().err


async def test_the_workspace_s_obstacles_reach_the_preview_and_the_go_to_form(workspace_file):
    workspace_file.write_text(
        workspace_file.read_text()
        + '\n[[obstacles]]\nname = "jig"\nmin = [330.0, -20.0, 0.0]\nmax = [370.0, 20.0, 100.0]\n'
    )
    async with running(VirbotApp(workspace_file)) as pilot:
        preview = pilot.app.query_one(PreviewPane)
        assert preview.view.scene.obstacles.tolist() == [[[330.0, -20.0, 0.0], [370.0, 20.0, 100.0]]]
        await pilot.press("g")
        for index, value in enumerate(["350", "0", "60", "-90", "0"]):  # inside the jig
            pilot.app.screen.query_one(f"#field-{index}").value = value
        await pilot.press("enter")
        assert "box 'jig'" in str(pilot.app.screen.query_one("#form-error").render())


@pytest.mark.app(size=(80, 24))
async def test_at_80x24_a_long_question_scrolls_and_its_answers_stay_on_screen(app_pilot):
    pilot = app_pilot
    message = "\n".join(f"cell.toml:{line}:1: error[syntax]: a problem of the file" for line in range(30))
    await pilot.app.push_screen(ConfirmScreen("The file could not be opened", message, [Choice("OK", None)]))
    await pilot.pause()
    screen = pilot.app.screen
    button = screen.query_one("Button")
    assert screen.region.contains_region(button.region)
    assert screen.query_one(".dialog-box").region.contains_region(button.region)
    assert screen.query_one(".dialog-message").max_scroll_y > 0  # the rest is read by scrolling
    await pilot.press("enter")
    assert pilot.app.screen is not screen
    await pilot.app.push_screen(ConfirmScreen("Quit", "cell.toml has unsaved changes.", [Choice("OK", None)]))
    await pilot.pause()
    short = pilot.app.screen
    assert short.query_one("Button").region.y - short.query_one(".dialog-message").region.bottom == 1  # one line

"""Files: save (atomic, comments kept), save as, open, the unsaved marker, quitting, the bundled demo."""

from __future__ import annotations

import shutil

import pytest
from conftest import TUI_WORKSPACE
from textual import events
from tui_helpers import messages, progress, running, settle, status

from virbot_tui.core.workspace import load_workspace
from virbot_tui.tui.app import VirbotApp
from virbot_tui.tui.dialogs.screens import ConfirmScreen, FormScreen

pytestmark = pytest.mark.tui

BROKEN = 'version = 1\nprogram = """\nGS FRONT P1 P2 P3 P4;\n"""\n[points\n'


async def test_save_then_reload_gives_the_same_file(app_pilot, workspace_file):
    app, pilot = app_pilot.app, app_pilot
    original = workspace_file.read_text()
    await pilot.press("ctrl+s")
    await pilot.pause()
    assert workspace_file.read_text() == original  # nothing changed, nothing lost: comments too
    await pilot.press("2", "plus", "r", "f3", "x")
    await settle(pilot)
    assert app.sub_title == "cell.toml ●"
    await pilot.press("ctrl+s")
    await pilot.pause()
    assert app.sub_title == "cell.toml"
    saved = workspace_file.read_text()
    assert "# A fixed workspace for the app's tests" in saved and "# out of reach on purpose" in saved
    reloaded, diagnostics = load_workspace(workspace_file)
    assert not diagnostics
    assert reloaded.dumps() == saved == app.session.workspace.dumps()
    assert reloaded.points == app.session.workspace.points
    assert reloaded.control_points == ["P2", "P3", "P4"]


async def test_the_program_typed_in_the_editor_is_saved(app_pilot, workspace_file):
    pilot = app_pilot
    await pilot.press("f4", *"# edited", "enter", "ctrl+s")
    await pilot.pause()
    reloaded, _ = load_workspace(workspace_file)
    assert reloaded.program.startswith("# edited\n# in from the front")


async def test_the_bundled_demo_is_never_modified(workspace_file, tmp_path, monkeypatch):
    demo = tmp_path / "demo.toml"
    shutil.copyfile(workspace_file, demo)
    original = demo.read_text()
    monkeypatch.chdir(tmp_path)
    app = VirbotApp(demo, bundled_demo=True)
    async with running(app) as pilot:
        assert "bundled demo" in app.sub_title
        await pilot.press("r", "ctrl+s")
        await pilot.pause()
        form = app.screen
        assert isinstance(form, FormScreen)
        assert form.query_one("#field-0").value == str(demo)
        await pilot.press("enter")
        await pilot.pause()
        assert "the bundled demo is read-only" in str(form.query_one("#form-error").render())
        form.query_one("#field-0").value = "mine"
        await pilot.press("enter")
        await pilot.pause()
        assert demo.read_text() == original
        mine = tmp_path / "mine.toml"
        assert "P7 = { joints" in mine.read_text()
        assert app.sub_title == "mine.toml"
        await pilot.press("r", "ctrl+s")  # no longer the demo: saves in place
        await pilot.pause()
        assert "P8 = { joints" in mine.read_text()


async def test_save_as_asks_before_replacing_a_workspace_and_refuses_a_file_that_is_not_one(
    app_pilot, workspace_file, tmp_path
):
    app, pilot = app_pilot.app, app_pilot
    other = tmp_path / "other.toml"
    other.write_text(workspace_file.read_text().replace("granularity = 50", "granularity = 7"))
    notes = tmp_path / "notes.toml"
    notes.write_text("keep me")
    await pilot.press("f12")
    await pilot.pause()
    app.screen.query_one("#field-0").value = str(notes)
    await pilot.press("enter", "enter")
    await pilot.pause()
    error = str(app.screen.query_one("#form-error").render())
    assert "refusing to save over" in error and "it is not a workspace" in error
    assert notes.read_text() == "keep me"
    app.screen.query_one("#field-0").value = str(other)
    await pilot.press("enter")
    await pilot.pause()
    assert "other.toml exists: press enter again to replace it" in str(app.screen.query_one("#form-error").render())
    assert "granularity = 7" in other.read_text()
    await pilot.press("enter")
    await pilot.pause()
    assert other.read_text() == workspace_file.read_text()


async def test_a_broken_file_is_never_saved_over_even_when_its_name_is_typed_in(tmp_path):
    broken = tmp_path / "broken.toml"
    broken.write_text(BROKEN)
    app = VirbotApp(broken)
    async with running(app) as pilot:
        await pilot.press("enter", "ctrl+s")  # the steps: OK, save, its own name, enter, enter
        await pilot.pause()
        assert app.screen.query_one("#field-0").value == str(tmp_path / "untitled.toml")  # beside it, not in cwd
        app.screen.query_one("#field-0").value = str(broken)
        await pilot.press("enter", "enter")
        await pilot.pause()
        assert isinstance(app.screen, FormScreen)
        assert "it is not a workspace (5:8: not valid TOML" in str(app.screen.query_one("#form-error").render())
    assert broken.read_text() == BROKEN


async def test_a_file_changed_on_disk_is_saved_over_only_when_the_user_says_so(app_pilot, workspace_file):
    app, pilot = app_pilot.app, app_pilot
    theirs = workspace_file.read_text().replace("granularity = 50", "granularity = 7")
    workspace_file.write_text(theirs)
    await pilot.press("r", "ctrl+s")
    await pilot.pause()
    assert isinstance(app.screen, ConfirmScreen) and "changed on disk" in app.screen.message
    await pilot.press("enter")  # the safe answer is the one focused: Cancel
    await pilot.pause()
    assert workspace_file.read_text() == theirs and app.sub_title == "cell.toml ●"
    await pilot.press("ctrl+q")  # quit, save: asked again, and quits once saved over
    await pilot.pause()
    await pilot.click("#choice-0")  # Save
    await pilot.pause()
    assert isinstance(app.screen, ConfirmScreen) and "changed on disk" in app.screen.message
    await pilot.click("#choice-0")  # Overwrite
    await pilot.pause()
    assert app.return_code == 0
    assert "P7 = { joints" in workspace_file.read_text() and "granularity = 50" in workspace_file.read_text()


async def test_quitting_with_unsaved_changes_asks(app_pilot, workspace_file):
    app, pilot = app_pilot.app, app_pilot
    await pilot.press("r", "ctrl+q")
    await pilot.pause()
    assert isinstance(app.screen, ConfirmScreen)
    await pilot.press("escape")
    await pilot.pause()
    assert app.is_running and not isinstance(app.screen, ConfirmScreen)
    await pilot.press("ctrl+q")
    for key in ("right", "enter"):  # → from Save is Discard, even when enter comes right behind it
        app._driver.send_message(events.Key(key, "\r" if key == "enter" else None))
    await pilot.pause()
    assert app.return_code == 0
    assert "P7" not in workspace_file.read_text()


async def test_quit_and_save(app_pilot, workspace_file):
    pilot = app_pilot
    await pilot.press("r", "ctrl+q")
    await pilot.pause()
    await pilot.click("#choice-0")  # Save
    await pilot.pause()
    assert "P7 = { joints" in workspace_file.read_text()


async def test_open_another_workspace_and_refuse_a_broken_one(app_pilot, workspace_file, tmp_path):
    app, pilot = app_pilot.app, app_pilot
    broken = tmp_path / "broken.toml"
    broken.write_text(BROKEN)
    second = tmp_path / "second.toml"
    shutil.copyfile(workspace_file, second)
    second.write_text(second.read_text().replace("granularity = 50", "granularity = 7"))
    await pilot.press("ctrl+o")
    await pilot.pause()
    form = app.screen
    form.query_one("#field-0").value = str(broken)
    await pilot.press("enter")
    await pilot.pause()
    error = str(form.query_one("#form-error").render())
    assert "broken.toml cannot be used as a workspace" in error and "nothing was changed" in error
    assert app.session.workspace.path == workspace_file
    form.query_one("#field-0").value = str(second)
    await pilot.press("enter")
    await settle(pilot)
    assert app.session.workspace.path == second
    assert app.sub_title == "second.toml"
    assert app.plan.workspace.parameters.granularity == 7
    assert app.query_one("#parameter-granularity").value == "7"
    assert broken.read_text() == BROKEN


# tomllib reads 200 nested arrays and tomlkit does not: the app finds that out after its first frame.
DEEP = TUI_WORKSPACE.read_text().replace("version = 1\n", "version = 1\nextra = " + "[" * 200 + "]" * 200 + "\n")


@pytest.mark.parametrize(
    ("name", "text", "where", "why"),
    [("broken.toml", BROKEN, "broken.toml:5:", "error"), ("deep.toml", DEEP, "deep.toml:", "cannot be edited safely")],
    ids=["not TOML", "not editable"],
)
async def test_a_file_that_does_not_load_opens_nothing_destructive(tmp_path, name, text, where, why):
    path = tmp_path / name
    path.write_text(text)
    app = VirbotApp(path)
    async with running(app) as pilot:
        assert isinstance(app.screen, ConfirmScreen)
        assert f"{name} cannot be used as a workspace" in app.screen.message and why in app.screen.message
        await pilot.press("enter")
        await pilot.pause()
        assert app.sub_title == "untitled.toml"
        # the file's problems, named for it; nothing about the empty untitled program
        assert [d.code for d in app.plan.diagnostics] == ["invalid-file"]
        listed = str(app.query_one("#diagnostics").get_option_at_index(0).prompt)
        assert listed.startswith(where)
        await pilot.press("r", "ctrl+s")
        await pilot.pause()
        assert isinstance(app.screen, FormScreen)  # asks for a name: never the file that did not load
        assert name.removesuffix(".toml") not in app.screen.query_one("#field-0").value
    assert path.read_text() == text


async def test_a_new_file_name_starts_an_empty_workspace_saved_there(tmp_path):
    path = tmp_path / "new.toml"
    app = VirbotApp(path)
    async with running(app) as pilot:
        assert app.sub_title == "new.toml"
        assert messages(app) == ["new.toml does not exist yet: this is a new workspace, ctrl+s saves it there"]
        await pilot.press("r", "ctrl+s")
        await pilot.pause()
    workspace, diagnostics = load_workspace(path)
    assert list(workspace.points) == ["P1"] and not diagnostics


async def test_a_new_workspace_from_the_app_asks_for_unsaved_work_and_keeps_the_old_file(app_pilot, workspace_file):
    app, pilot = app_pilot.app, app_pilot
    before = workspace_file.read_text()
    await pilot.press("r", "f10")
    await pilot.pause()
    assert isinstance(app.screen, ConfirmScreen)  # P7 is not saved
    await pilot.click("#choice-1")  # Discard
    await settle(pilot)
    assert app.sub_title == "untitled.toml" and not app.session.workspace.points and not app.session.dirty
    assert app.query_one("#editor").text == "" and messages(app)[-1].startswith("a new workspace")
    assert workspace_file.read_text() == before
    await pilot.press("r", "ctrl+s")  # a new workspace has no file yet: save as
    await pilot.pause()
    assert isinstance(app.screen, FormScreen) and app.screen.values[0].endswith("untitled.toml")


async def test_opening_a_file_clears_what_was_said_about_the_old_one(app_pilot, workspace_file, tmp_path):
    app, pilot = app_pilot.app, app_pilot
    second = tmp_path / "second.toml"
    second.write_text(workspace_file.read_text().replace("granularity = 50", "granularity = 7"))
    field = app.query_one("#parameter-granularity")
    field.focus()
    field.value = ""
    await pilot.press("4", "0", "enter")
    await settle(pilot)
    assert "granularity = 40" in str(app.query_one("#parameter-message").render())
    await pilot.press("f7", "f7", "f8")  # a run stopped part of the way: the bar shows how far
    assert progress(app) > 0
    await pilot.press("ctrl+s", "ctrl+o")
    await pilot.pause()
    app.screen.query_one("#field-0").value = str(second)
    await pilot.press("enter")
    await settle(pilot)
    assert app.query_one("#parameter-granularity").value == "7"
    assert str(app.query_one("#parameter-message").render()) == ""  # not "granularity = 40"
    assert progress(app) == 0
    assert "stopped" not in status(app)


async def test_the_file_name_is_completed_from_its_folder(app_pilot, workspace_file, tmp_path):
    app, pilot = app_pilot.app, app_pilot
    (tmp_path / "second.toml").write_text(workspace_file.read_text())
    (tmp_path / "notes.txt").write_text("not a workspace")
    (tmp_path / "sub").mkdir()
    await pilot.press("ctrl+o")
    await pilot.pause()
    field = app.screen.query_one("#field-0")
    assert field.value == f"{tmp_path}/"
    await pilot.press("s")
    await pilot.pause(0.1)
    await pilot.press("right")  # → takes the suggestion
    assert field.value == f"{tmp_path}/second.toml"
    for _ in "second.toml":
        await pilot.press("backspace")
    await pilot.press("s", "u")
    await pilot.pause(0.1)
    await pilot.press("right")
    assert field.value == f"{tmp_path}/sub/"
    for _ in "sub/":
        await pilot.press("backspace")
    await pilot.press("n")
    await pilot.pause(0.1)
    await pilot.press("right")
    assert field.value == f"{tmp_path}/n"  # only folders and workspaces are offered
    field.value = f"{tmp_path}/second.toml"
    await pilot.press("enter")
    await settle(pilot)
    assert app.session.workspace.path == tmp_path / "second.toml"

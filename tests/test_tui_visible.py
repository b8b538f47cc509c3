"""Escape sequences in a workspace or its file name never reach the terminal raw: the app draws them visibly
(``\\x1b`` in messages and names, ``␛`` in the text being edited) on every screen it shows."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
from tui_helpers import messages, running, screen_lines, with_points, with_program

from virbot_tui.core.visible import visible_in_place
from virbot_tui.tui.app import VirbotApp
from virbot_tui.tui.panes.editor_pane import EditorPane

pytestmark = pytest.mark.tui
REPOSITORY = Path(__file__).resolve().parents[1]
EVIL_NAME = "cell\x1b]0;pwned\x07.toml"
# In the TOML file, as its escapes: a window title, a clipboard write, a colour.
EVIL_COMMENT = (
    r"# \u001b]2;owned\u001b\\ titled"
    "\n"
    r"# title \u001b]0;pwned\u0007 clip \u001b]52;c;aGk=\u0007 red \u001b[31mRED"
)
EVIL_POINT = r'"Q\u001b[31m" = { joints = [0.0, 60.0, -30.0, -30.0, 0.0] }'
RAW = ("\x1b", "\x07", "\x9b")


def evil_workspace(folder: Path, workspace_file: Path) -> Path:
    path = folder / EVIL_NAME
    shutil.copyfile(workspace_file, path)
    with_program(path, f"{EVIL_COMMENT}\nGP P6;\n")
    with_points(path, EVIL_POINT)
    return path


def assert_nothing_raw(svg: str) -> None:
    assert not [character for character in RAW if character in svg]


def test_visible_in_place_keeps_every_position():
    text = "a\x1b[31mb\x07c\u202ed"
    shown = visible_in_place(text)
    assert shown == "a␛[31mb␇c�d" and len(shown) == len(text)


async def test_no_screen_of_the_app_sends_an_escape_sequence_to_the_terminal(tmp_path, workspace_file):
    app = VirbotApp(evil_workspace(tmp_path, workspace_file))
    async with running(app) as pilot:
        main = app.export_screenshot()
        assert_nothing_raw(main)
        assert "cell\\x1b]0;pwned\\x07.toml" in str(app.query_one("#title").render())
        editor = app.query_one(EditorPane).editor
        assert editor.text.startswith(
            "# \x1b]2;owned\x1b\\ titled\n# title \x1b]0;pwned"
        )  # the program itself is kept as it is
        assert any("# title ␛]0;pwned␇ clip ␛]52;c;aGk=␇ red ␛[31mRED" in line for line in screen_lines(editor))
        assert any("Q\\x1b[31m" in str(option.prompt) for option in app.query_one("#diagnostics").options)
        for key in ("f12", "f9", "ctrl+o"):  # save as, export, open: the file name in a field
            await pilot.press(key)
            await pilot.pause()
            assert_nothing_raw(app.export_screenshot())
            await pilot.press("escape")
        await pilot.press("ctrl+s")
        await pilot.pause()
        assert messages(app)[-1] == "saved cell\\x1b]0;pwned\\x07.toml"
        assert_nothing_raw(app.export_screenshot())


@pytest.mark.skipif(shutil.which("tmux") is None, reason="needs tmux")
def test_in_a_terminal_the_window_title_stays_as_it_was(tmp_path, workspace_file):
    evil_workspace(tmp_path, workspace_file)
    server = f"virbot-test-{os.getpid()}"
    tmux = ["tmux", "-L", server, "-f", "/dev/null"]
    python = sys.executable
    env = {**os.environ, "TERM": "xterm-256color"}
    subprocess.run(
        [*tmux, "new-session", "-d", "-s", "t", "-x", "120", "-y", "40", "-c", str(tmp_path), "sh"], check=True, env=env
    )
    try:
        subprocess.run([*tmux, "set-option", "-g", "allow-rename", "on"], check=True)
        subprocess.run([*tmux, "select-pane", "-t", "t", "-T", "untouched"], check=True)
        # The shell's pattern names the file: its name holds an ESC and a BEL.
        subprocess.run(
            [*tmux, "send-keys", "-t", "t", f"cd {tmp_path} && {python} -m virbot_tui cell?*.toml", "Enter"], check=True
        )
        screen = ""
        for _ in range(100):
            time.sleep(0.2)
            screen = subprocess.run([*tmux, "capture-pane", "-p", "-t", "t"], capture_output=True, text=True).stdout
            if "Program" in screen and "pwned" in screen:
                break
        assert "cell\\x1b]0;pwned\\x07.toml" in screen
        title = subprocess.run(
            [*tmux, "display-message", "-p", "-t", "t", "#{pane_title}"], capture_output=True, text=True
        )
        assert title.stdout.strip() == "untouched"  # not "owned": the comment's title ended with ESC \\
        subprocess.run([*tmux, "send-keys", "-t", "t", "C-q"], check=True)
    finally:
        subprocess.run([*tmux, "kill-server"], check=False)

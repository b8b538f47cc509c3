"""The program editor owns its text: keys in bursts at any rate, and changes made elsewhere while typing.

Each burst is given to a plain Textual TextArea too, on its own: the program editor must end with its text.
The keys are sent as a terminal sends them, a few at a time between the app's turns (``ticks``: the turns of
the event loop between two keys), which is how a paste or tmux's send-keys arrives over a slow link.
"""

from __future__ import annotations

import asyncio
import os
import shlex
import shutil
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import pytest
from textual import events
from textual.app import App, ComposeResult
from textual.widgets import TextArea
from tui_helpers import burst, settle, with_program

from virbot_tui.tui.panes.editor_pane import ProgramEditor

pytestmark = pytest.mark.tui

PROGRAM = "GS UP P1 P2 P3 P4;"
TYPED = "\rCLOSE;\rSPEED 50;\rGC UP P1 P5;\rWAIT 1.5;\rGP FRONT P5;\rHOME;"
TICKS = [0, 1, 2, 3, 5, 8]


def key_events(keys: str | list[str]) -> list[events.Key]:
    """Characters (``\\r``: enter, ``\\n``: a line feed) or key names, as the terminal driver makes them."""
    made = []
    for key in keys:
        if len(key) == 1:
            name = {";": "semicolon", " ": "space", ".": "full_stop", "\r": "enter", "\n": "ctrl+j"}.get(key, key)
            made.append(events.Key(name, key))
        else:
            made.append(events.Key(key, None))
    return made


async def send(app: App, keys: str | list[str], ticks: int) -> None:
    for event in key_events(keys):
        app._driver.send_message(event)
        for _ in range(ticks):
            await asyncio.sleep(0)


class PlainEditor(App):
    def __init__(self, text: str, cursor: tuple[int, int]) -> None:
        super().__init__()
        self.text, self.cursor = text, cursor

    def compose(self) -> ComposeResult:
        yield TextArea(self.text, soft_wrap=False)

    def on_mount(self) -> None:
        self.query_one(TextArea).move_cursor(self.cursor)


async def plain_text_area(text: str, cursor: tuple[int, int], keys: str | list[str], ticks: int | None) -> str:
    """What a plain TextArea holds after these keys; ``ticks`` None: each key handled before the next is sent
    (a plain TextArea, whose editing keys run behind the characters typed after them, needs that)."""
    app = PlainEditor(text, cursor)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.pause()
        for event in key_events(keys) if ticks is None else ():
            app._driver.send_message(event)
            await pilot.pause()
        if ticks is not None:
            await send(app, keys, ticks)
        for _ in range(20):
            await pilot.pause()
        return app.query_one(TextArea).text


async def typed_in_the_app(pilot, cursor: tuple[int, int], keys: str | list[str], ticks: int) -> ProgramEditor:
    app = pilot.app
    await pilot.press("f4")
    editor = app.query_one(ProgramEditor)
    editor.move_cursor(cursor)
    await send(app, keys, ticks)
    await pilot.pause()
    await settle(pilot)
    return editor


@pytest.mark.parametrize("ticks", TICKS)
@pytest.mark.app(program=PROGRAM)
async def test_lines_typed_in_a_burst_stay_as_typed_in_their_order(app_pilot, ticks):
    editor = await typed_in_the_app(app_pilot, (0, len(PROGRAM)), TYPED, ticks)
    expected = PROGRAM + TYPED.replace("\r", "\n")
    assert editor.text == expected == await plain_text_area(PROGRAM, (0, len(PROGRAM)), TYPED, ticks)
    assert expected == await plain_text_area(PROGRAM, (0, len(PROGRAM)), TYPED, None)
    assert app_pilot.app.session.program_text == expected
    assert editor.cursor_location == (6, len("HOME;"))


@pytest.mark.parametrize("ticks", [0, 3])
@pytest.mark.app(program=PROGRAM)
async def test_lines_pasted_with_line_feeds_stay_lines(app_pilot, ticks):
    """A paste the terminal does not bracket, or tmux's ``send-keys -l``, sends each new line as a line feed
    (ctrl+j), not a carriage return: each is a new line, as enter is, not dropped (which joined the lines)."""
    pasted = TYPED.replace("\r", "\n")
    editor = await typed_in_the_app(app_pilot, (0, len(PROGRAM)), pasted, ticks)
    assert editor.text == PROGRAM + pasted == app_pilot.app.session.program_text
    assert editor.cursor_location == (6, len("HOME;"))


@pytest.mark.parametrize("ticks", TICKS)
@pytest.mark.app(program=PROGRAM)
async def test_quick_deletes_and_backspaces_take_out_what_a_plain_text_area_does(app_pilot, ticks):
    keys = ["delete"] * 5 + ["X", "backspace", "backspace", "end", "Y", "left", "left", "backspace", "Z"]
    editor = await typed_in_the_app(app_pilot, (0, 3), keys, ticks)
    assert editor.text == await plain_text_area(PROGRAM, (0, 3), keys, None) == "GS P2 P3 PZ;Y"


async def test_a_rename_while_typing_is_made_where_the_name_is_and_keeps_the_cursor_and_the_undo(app_pilot):
    app = app_pilot.app
    editor = await typed_in_the_app(app_pilot, (8, 0), "GP P1;\rGP P2;", 1)
    original = app.session.workspace.program
    assert editor.text == original + "GP P1;\nGP P2;"
    await app_pilot.press("f2", "n")  # P1 is the highlighted point
    await app_pilot.pause()
    app.screen.query_one("#field-0").value = "start"
    await app_pilot.press("enter")
    await settle(app_pilot)
    renamed = (original + "GP P1;\nGP P2;").replace("P1", "start")
    assert editor.text == renamed == app.session.workspace.program
    assert editor.cursor_location == (9, len("GP P2;"))  # where the typing left it, on a line the rename kept
    await app_pilot.press("f4", "ctrl+z")  # the editor's undo: first the rename's change of its text …
    assert editor.text == original + "GP P1;\nGP P2;"
    await app_pilot.press("ctrl+z", "ctrl+z", "ctrl+z")  # … then the typing, which a reload would have forgotten
    await settle(app_pilot)
    assert editor.text == original == app.session.program_text


@pytest.mark.parametrize("size", [(120, 40), (80, 24)])
async def test_undo_right_after_g_takes_back_the_gs_line_it_wrote(app_pilot, size):
    app = app_pilot.app
    await app_pilot.resize_terminal(*size)
    await settle(app_pilot)
    await burst(app_pilot, "f2", "r")  # a workspace edit before: ctrl+z must not undo it instead
    points = dict(app.session.workspace.points)
    editor = app.query_one(ProgramEditor)
    await app_pilot.press("f4", "ctrl+end", *"GP P5;")
    original = editor.text
    await app_pilot.press("f3", "g")
    await app_pilot.pause()
    assert editor.text == original + "\nGS FRONT P1 P2 P3 P4;"
    await app_pilot.press("ctrl+z")
    await app_pilot.pause()
    assert editor.text == original  # the GS line, not the typing before it
    await burst(app_pilot, "f3", "g", "ctrl+z")
    assert editor.text == original
    assert app.session.workspace.points == points


async def test_r_then_c_in_one_burst_sends_the_point_just_recorded(app_pilot):
    app = app_pilot.app
    await burst(app_pilot, "r", "c")
    assert app.session.workspace.control_points == ["P1", "P2", "P3", "P4", "P7"]


def tmux(socket: str, *arguments: str) -> str:
    return subprocess.run(["tmux", "-L", socket, *arguments], capture_output=True, text=True, check=True).stdout


def wait_for(condition, what: str, seconds: float = 60.0) -> None:
    deadline = time.monotonic() + seconds
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"waited {seconds:.0f} s for {what}")
        time.sleep(0.2)


PLAIN_TEXT_AREA = """
import sys
from pathlib import Path
from textual.app import App
from textual.widgets import Static, TextArea

class Plain(App):
    BINDINGS = [("ctrl+s", "keep")]

    def compose(self):
        yield TextArea(sys.argv[2], soft_wrap=False)
        yield Static()

    def on_mount(self):
        self.query_one(TextArea).focus()
        self.call_after_refresh(self.query_one(Static).update, "ready for keys")

    def action_keep(self):
        Path(sys.argv[1]).write_text(self.query_one(TextArea).text)

Plain().run()
"""


def send_keys(socket: str, pause: float) -> None:
    """The issue's keys; ``pause`` 0: all in one tmux command, which writes them to the terminal with no pause,
    else each group by a tmux client of its own, ``pause`` seconds after the one before."""
    sent = [["F4"], ["End"]]
    for line in TYPED.split("\r")[1:]:
        sent += [["Enter"], ["-l", line.replace(";", "\\;")]]
    sent += [["Up"] * 6 + ["Home", "Right", "Right", "Right"], ["DC"] * 5, ["C-s"]]  # five quick Deletes: "UP P1"
    if not pause:
        tmux(socket, *[word for keys in sent for word in (";", "send-keys", "-t", "typing", *keys)][1:])
    for keys in sent if pause else ():
        tmux(socket, "send-keys", "-t", "typing", *keys)
        time.sleep(pause)


def typed_in_tmux(command: str, size: tuple[int, int], ready: str, saved: Path, pause: float = 0.0) -> str:
    """What ``command``, run in a tmux of this size, saves to ``saved`` after the keys, sent once the terminal
    shows ``ready``."""
    socket = f"virbot-typing-{os.getpid()}-{size[0]}-{saved.stem}"
    before = saved.read_text() if saved.exists() else ""
    tmux(socket, "new-session", "-d", "-s", "typing", "-x", str(size[0]), "-y", str(size[1]), command)
    try:
        wait_for(lambda: ready in tmux(socket, "capture-pane", "-p", "-t", "typing"), "the app")
        send_keys(socket, pause)
        wait_for(lambda: saved.exists() and saved.read_text() != before, "the save")
    finally:
        subprocess.run(["tmux", "-L", socket, "kill-server"], capture_output=True)
    return saved.read_text()


@pytest.mark.skipif(shutil.which("tmux") is None, reason="needs tmux")
@pytest.mark.parametrize("size", [(120, 40), (80, 24)])
def test_keys_sent_in_bursts_to_the_app_in_a_real_terminal_are_saved_as_a_plain_text_area_has_them(
    workspace_file, tmp_path, size
):
    """The real app (``python -m virbot_tui``) in tmux, given the issue's keys with no pause, as they come over a
    slow link, and a plain TextArea given the same keys: the file saved has every line, in its order, and the
    five Deletes took what they took in the TextArea."""
    with_program(workspace_file, PROGRAM)
    python = shlex.quote(sys.executable)
    app = typed_in_tmux(f"{python} -m virbot_tui {shlex.quote(str(workspace_file))}", size, "P6", workspace_file)
    script, kept = tmp_path / "plain.py", tmp_path / "plain.txt"
    script.write_text(PLAIN_TEXT_AREA)
    # A plain TextArea runs its editing keys (End, Up, Delete) behind the characters sent after them
    # (textual#6605): it gets each group of keys once it has handled the one before.
    plain = typed_in_tmux(f"{python} {script} {kept} {shlex.quote(PROGRAM)}", size, "ready for keys", kept, 0.3)
    expected = PROGRAM.replace("UP P1", "") + TYPED.replace("\r", "\n")
    assert plain == expected
    assert f'program = """\n{expected}"""' in app


@pytest.mark.skipif(shutil.which("tmux") is None, reason="needs tmux")
@pytest.mark.parametrize("size", [(120, 40), (80, 24)])
def test_a_program_with_tabs_pasted_unbracketed_into_the_app_in_a_real_terminal_is_saved_whole(
    workspace_file, tmp_path, size
):
    """The real app in tmux, a program with tabs pasted as a terminal that does not bracket pastes sends it
    (tmux's paste-buffer without -p: a tab is the tab key, a new line a line feed): saved as pasted, tabs and
    all, and nothing of it was taken by another pane (the Control points pane's keys a, i, x)."""
    with_program(workspace_file, PROGRAM)
    before = workspace_file.read_text()
    pasted = "\tGP\tP6;\nGC\tFRONT P1 P5;\t# an arc\nWAIT 1;\n\taix\n"
    (tmp_path / "paste.txt").write_text(pasted)
    python = shlex.quote(sys.executable)
    socket = f"virbot-paste-{os.getpid()}-{size[0]}"
    command = f"{python} -m virbot_tui {shlex.quote(str(workspace_file))}"
    tmux(socket, "new-session", "-d", "-s", "paste", "-x", str(size[0]), "-y", str(size[1]), command)
    try:
        wait_for(lambda: "P6" in tmux(socket, "capture-pane", "-p", "-t", "paste"), "the app")
        tmux(socket, "send-keys", "-t", "paste", "F4", "C-End")
        tmux(socket, "load-buffer", str(tmp_path / "paste.txt"), ";", "paste-buffer", "-t", "paste")
        tmux(socket, "send-keys", "-t", "paste", "C-s")
        wait_for(lambda: workspace_file.read_text() != before, "the save")
    finally:
        subprocess.run(["tmux", "-L", socket, "kill-server"], capture_output=True)
    saved, kept = tomllib.loads(workspace_file.read_text()), tomllib.loads(before)
    assert saved.pop("program") == PROGRAM + pasted  # "P4;\tGP\tP6;": the paste's first tab too, after End
    del kept["program"]
    assert saved == kept

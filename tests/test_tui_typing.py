"""The program editor owns its text: keys in bursts at any rate, and changes made elsewhere while typing.

Each burst is given to a plain Textual TextArea too, on its own: the program editor must end with its text.
The keys are sent as a terminal sends them, a few at a time between the app's turns (``ticks``: the turns of
the event loop between two keys), which is how a paste or tmux's send-keys arrives over a slow link.
"""

from __future__ import annotations

import asyncio

import pytest
from textual import events
from textual.app import App, ComposeResult
from textual.widgets import TextArea
from tui_helpers import burst, settle

from virbot_tui.tui.editor_pane import ProgramEditor

pytestmark = pytest.mark.tui

PROGRAM = "GS UP P1 P2 P3 P4;"
TYPED = "\rCLOSE;\rSPEED 50;\rGC UP P1 P5;\rWAIT 1.5;\rGP FRONT P5;\rHOME;"
TICKS = [0, 1, 2, 3, 5, 8]


def key_events(keys: str | list[str]) -> list[events.Key]:
    """Characters (``\\r``: enter) or key names, as the terminal driver makes them."""
    made = []
    for key in keys:
        if len(key) == 1:
            name = {";": "semicolon", " ": "space", ".": "full_stop", "\r": "enter"}.get(key, key)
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


async def test_undo_right_after_g_takes_back_the_gs_line_it_wrote(app_pilot):
    app = app_pilot.app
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


async def test_r_then_c_in_one_burst_sends_the_point_just_recorded(app_pilot):
    app = app_pilot.app
    await burst(app_pilot, "r", "c")
    assert app.session.workspace.control_points == ["P1", "P2", "P3", "P4", "P7"]

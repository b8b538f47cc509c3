"""What the app's tests share: starting the app, waiting for it to settle, reading what it shows and says."""

from __future__ import annotations

import time
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from pathlib import Path
from weakref import WeakKeyDictionary

from textual import events
from textual.message import Message
from textual.notifications import Notify
from textual.pilot import Pilot

from virbot_tui.tui.app import VirbotApp

# what each app started by running() has notified, kept past its toasts' timeouts
_told: WeakKeyDictionary[VirbotApp, list[str]] = WeakKeyDictionary()

SIZE = (120, 40)


class FakeClock:
    """A wall clock that only the test moves (``clock.now += 2.0``: two seconds later), for the app's runs."""

    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


async def settle(pilot: Pilot) -> None:
    """Wait until the app has no planning left to do and has shown the results."""
    for _ in range(500):
        await pilot.pause(0.01)
        if not pilot.app.planning:
            await pilot.pause()
            return
    raise AssertionError("the app kept planning")


@asynccontextmanager
async def running(app: VirbotApp, size: tuple[int, int] = SIZE) -> AsyncIterator[Pilot]:
    """The app running headless at ``size``, planned and drawn."""
    told = _told.setdefault(app, [])
    post_message = app.post_message

    def recording(message: Message) -> bool:
        if isinstance(message, Notify):  # what every notify of the app and its panes shows, as it shows it
            told.append(str(message.notification.message))
        return post_message(message)

    app.post_message = recording
    async with app.run_test(size=size) as pilot:
        await settle(pilot)
        yield pilot


def with_program(path: Path, program: str) -> Path:
    """Replace the program of the workspace file at ``path``."""
    text = path.read_text()
    start = text.index('program = """') + len('program = """\n')
    path.write_text(text[:start] + program + text[text.index('"""', start) :])
    return path


def with_points(path: Path, *lines: str) -> Path:
    """Add points (``NAME = { … }`` lines) at the top of the workspace file's [points] table."""
    path.write_text(path.read_text().replace("[points]\n", "[points]\n" + "".join(f"{line}\n" for line in lines)))
    return path


def messages(app: VirbotApp) -> list[str]:
    """What the app has told the user in notifications since it started, oldest first, whether or not their
    toasts are still shown (on a busy machine a toast may time out before the test reads it)."""
    return list(_told[app])


def shown(app: VirbotApp, selector: str) -> str:
    """The text a widget shows."""
    return str(app.query_one(selector).render())


def status(app: VirbotApp) -> str:
    """What the status line says (its words, without the run's progress bar)."""
    return app.query_one("#status").message[0]


def progress(app: VirbotApp) -> float:
    """How far the status line's bar says the last run got, 0 … 1."""
    return app.query_one("#status").progress


def screen_lines(widget) -> list[str]:
    """The widget as it is on screen, line by line."""
    return [strip.text for strip in widget.render_lines(widget.region.reset_offset)]


NAMED_CHARACTERS = {"tab": "\t", "less_than_sign": "<", "greater_than_sign": ">"}  # as the terminal driver has them


async def burst(pilot: Pilot, *keys: str, apart: float = 0.0) -> None:
    """Send keys in one go, as a terminal does with a paste or tmux's send-keys, then let the app settle.

    ``apart``: the seconds between the keys' times (``Key.time``), as a person types them (sent at once still,
    as they come to an app too busy to read them one by one); 0: a paste's, read together."""
    start = time.monotonic()
    for index, key in enumerate(keys):
        character = NAMED_CHARACTERS.get(key, key if len(key) == 1 else None)
        event = events.Key(key, character)
        if apart:
            event.time = start + index * apart
        pilot.app._driver.send_message(event)
    await pilot.pause()
    await settle(pilot)


def pasted(text: str) -> list[str]:
    """The keys a paste the terminal does not bracket sends: a tab key for a tab, a line feed (ctrl+j) a line."""
    return [{"\t": "tab", "\n": "ctrl+j"}.get(character, character) for character in text]

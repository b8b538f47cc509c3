"""The app never freezes on a file and never loses work to a save: a FIFO target is refused (opening one waits
for a reader), a workspace is saved only into a regular file (or the one a symlink names), and a workspace
file whose name now leads elsewhere asks first. Temporary files left by a killed write are recognised as ours
and removed by the next write to that folder.

Real files in a temporary folder (a FIFO, a character device of the memory driver, symlinks), the real app
under Pilot, and a real process killed with SIGKILL.
"""

from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest
from conftest import REPOSITORY, TUI_WORKSPACE
from test_cli_output_paths import device_node
from test_tui_export import choose
from tui_helpers import messages

from virbot_tui.core.file_targets import write_atomically
from virbot_tui.tui.dialogs.export_dialog import ExportScreen
from virbot_tui.tui.dialogs.screens import ConfirmScreen


@contextmanager
def unblocked(fifo: Path, after: float = 10.0) -> Iterator[list[bool]]:
    """Should anything wait on opening ``fifo`` to write, a reader comes after ``after`` seconds and drains
    it, so that a test of a freeze fails rather than hangs; the list yielded holds True once it had to."""
    came: list[bool] = []
    done = threading.Event()

    def read() -> None:
        if done.wait(after):
            return
        came.append(True)
        descriptor = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)
        os.set_blocking(descriptor, True)
        try:
            while os.read(descriptor, 2**16):
                pass
        finally:
            os.close(descriptor)

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    try:
        yield came
    finally:
        done.set()
        reader.join()


def form_error(app) -> str:
    return str(app.screen.query_one("#form-error").render())


async def save_as(pilot, path: Path) -> None:
    """Save as ``path``, confirming that an existing file is replaced."""
    await pilot.press("f12")
    await pilot.pause()
    pilot.app.screen.query_one("#field-0").value = str(path)
    await pilot.press("enter")
    await pilot.pause()
    assert f"{path.name} exists: press enter again to replace it" in form_error(pilot.app)
    await pilot.press("enter")
    await pilot.pause()


@pytest.mark.tui
async def test_save_as_onto_a_fifo_is_refused_without_a_freeze_and_the_work_stays_unsaved(app_pilot, tmp_path):
    app, pilot = app_pilot.app, app_pilot
    fifo = tmp_path / "pipe.toml"
    os.mkfifo(fifo)
    await pilot.press("r")  # unsaved work
    with unblocked(fifo) as came:
        await save_as(pilot, fifo)
    assert not came, "the app waited for a reader of the FIFO"
    assert "cannot save" in form_error(app) and "it is a FIFO, not a regular file" in form_error(app)
    assert app.sub_title == "cell.toml ●" and stat.S_ISFIFO(fifo.stat().st_mode)


@pytest.mark.tui
async def test_overwriting_a_workspace_file_replaced_by_a_fifo_is_refused_and_the_work_stays_unsaved(
    app_pilot, workspace_file
):
    app, pilot = app_pilot.app, app_pilot
    workspace_file.unlink()
    os.mkfifo(workspace_file)
    await pilot.press("r", "ctrl+s")
    await pilot.pause()
    assert isinstance(app.screen, ConfirmScreen) and "changed on disk" in app.screen.message
    with unblocked(workspace_file) as came:
        await pilot.click("#choice-0")  # Overwrite
        await pilot.pause()
    assert not came, "the app waited for a reader of the FIFO"
    assert "it is a FIFO, not a regular file" in messages(app)[-1]
    assert app.sub_title == "cell.toml ●" and stat.S_ISFIFO(workspace_file.stat().st_mode)


@pytest.mark.tui
@pytest.mark.parametrize("reading", [False, True], ids=["no-reader", "a-reader"])
async def test_f9_onto_a_fifo_is_refused_without_a_freeze(app_pilot, tmp_path, reading):
    app, pilot = app_pilot.app, app_pilot
    fifo = tmp_path / "goals.yaml"
    os.mkfifo(fifo)
    reader = subprocess.Popen(["cat", str(fifo)], stdout=subprocess.DEVNULL) if reading else None
    try:
        await pilot.press("f9")
        with unblocked(fifo) as came:
            await choose(pilot, 0, fifo)
        assert not came, "the app waited for a reader of the FIFO"
        assert isinstance(app.screen, ExportScreen)
        assert f"cannot write {fifo}: it is a FIFO, whose reader this would wait for" in form_error(app)
    finally:
        if reader is not None:
            os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))  # its end of file
            reader.wait(timeout=10)


@pytest.mark.tui
async def test_save_as_onto_a_character_device_is_refused_and_quitting_still_asks(app_pilot, tmp_path):
    app, pilot = app_pilot.app, app_pilot
    device = device_node(tmp_path, "dev.toml", 3)  # a null device: what is written there is gone
    await pilot.press("r")
    await save_as(pilot, device)
    assert "it is a character device, not a regular file" in form_error(app)
    assert app.sub_title == "cell.toml ●"
    await pilot.press("escape", "ctrl+q")
    await pilot.pause()
    assert isinstance(app.screen, ConfirmScreen) and "unsaved changes" in app.screen.message


@pytest.mark.tui
async def test_a_workspace_file_replaced_by_a_symlink_to_another_asks_before_saving(app_pilot, workspace_file):
    app, pilot = app_pilot.app, app_pilot
    other = workspace_file.with_name("other.toml")
    theirs = workspace_file.read_text().replace("granularity = 50", "granularity = 7")
    other.write_text(theirs)
    workspace_file.unlink()
    workspace_file.symlink_to(other.name)
    await pilot.press("r", "ctrl+s")
    await pilot.pause()
    assert isinstance(app.screen, ConfirmScreen) and "changed on disk" in app.screen.message
    await pilot.press("enter")  # Cancel
    await pilot.pause()
    assert other.read_text() == theirs and app.sub_title == "cell.toml ●"


@pytest.mark.tui
async def test_a_workspace_opened_through_a_symlink_saves_through_it_without_asking(tmp_path):
    from tui_helpers import running

    from virbot_tui.tui.app import VirbotApp

    real = tmp_path / "cell.toml"
    real.write_text(TUI_WORKSPACE.read_text())
    link = tmp_path / "link.toml"
    link.symlink_to(real.name)
    app = VirbotApp(link)
    async with running(app) as pilot:
        await pilot.press("r", "ctrl+s")
        await pilot.pause()
        assert not isinstance(app.screen, ConfirmScreen)
        assert app.sub_title == "link.toml"
    assert link.is_symlink() and "P7 = { joints" in real.read_text()


KILLED_WRITE = """
import os, signal, sys
from virbot_tui.core.file_targets import open_target
target = open_target(sys.argv[1])
target.handle.write(b"x" * 2**20)
target.handle.flush()
os.kill(os.getpid(), signal.SIGKILL)
"""


def test_a_write_killed_with_sigkill_leaves_a_temporary_file_the_next_write_there_removes(tmp_path: Path) -> None:
    killed = subprocess.Popen(
        [sys.executable, "-c", KILLED_WRITE, str(tmp_path / "out.csv")],
        env=dict(os.environ, PYTHONPATH=str(REPOSITORY)),
    )
    assert killed.wait(timeout=60) == -signal.SIGKILL
    [leftover] = tmp_path.glob(".out.csv.*.tmp")
    assert leftover.name.startswith(f".out.csv.virbot-{killed.pid}.") and leftover.stat().st_size == 2**20
    strangers = [tmp_path / ".out.csv.a1b2.tmp", tmp_path / f".out.csv.virbot-{os.getpid()}.live.tmp"]
    for stranger in strangers:  # not ours, and ours of a process still running
        stranger.write_bytes(b"keep")
    write_atomically(tmp_path / "other.csv", b"new\n")
    assert not leftover.exists() and not (tmp_path / "out.csv").exists()
    assert all(stranger.read_bytes() == b"keep" for stranger in strangers)
    assert (tmp_path / "other.csv").read_bytes() == b"new\n"

"""Shared fixtures. The app's: a fixed workspace file, waiting for the app to settle, and the top-level
``snapshots/`` folder for the SVG baselines of pytest-textual-snapshot."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from pytest_textual_snapshot import SVGImageExtension
from syrupy.assertion import SnapshotAssertion

REPOSITORY = Path(__file__).resolve().parents[1]
TUI_WORKSPACE = REPOSITORY / "tests" / "data" / "tui_workspace.toml"


class TopLevelSVGExtension(SVGImageExtension):
    """SVG baselines in the repository's ``snapshots/<test module>/`` rather than next to the tests."""

    @classmethod
    def dirname(cls, *, test_location) -> str:
        return str(REPOSITORY / "snapshots" / test_location.basename)


class _TopLevelSnapshots(SnapshotAssertion):
    def use_extension(self, extension_class=None) -> SnapshotAssertion:
        if extension_class is SVGImageExtension:
            extension_class = TopLevelSVGExtension
        return super().use_extension(extension_class)


@pytest.fixture
def snapshot(snapshot: SnapshotAssertion) -> SnapshotAssertion:
    """snap_compare asks for the SVG extension: hand it the one that stores at the top level."""
    return _TopLevelSnapshots(
        update_snapshots=snapshot.update_snapshots,
        extension_class=snapshot.extension_class,
        test_location=snapshot.test_location,
        session=snapshot.session,
    )


@pytest.fixture
def workspace_file(tmp_path: Path) -> Path:
    """A copy of the app's fixed test workspace, free to be saved over."""
    path = tmp_path / "cell.toml"
    shutil.copyfile(TUI_WORKSPACE, path)
    return path


async def _settle(pilot) -> None:
    for _ in range(500):
        await pilot.pause(0.01)
        if not pilot.app.planning:
            await pilot.pause()
            return
    raise AssertionError("the app kept planning")


@pytest.fixture
def settle():
    """``await settle(pilot)``: wait until the app has no planning left to do and has shown the results."""
    return _settle


@pytest.fixture
def small_filesystem(tmp_path: Path):
    """A 16 KiB tmpfs mounted on a temporary folder, to fill up; skipped where mounting is not permitted."""
    import subprocess

    folder = tmp_path / "small"
    folder.mkdir()
    try:
        mounted = subprocess.run(
            ["mount", "-t", "tmpfs", "-o", "size=16k", "tmpfs", str(folder)], capture_output=True, timeout=30
        )
    except FileNotFoundError:
        pytest.skip("no mount command here to make a small file system")
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a small tmpfs here: {mounted.stderr.decode().strip()}")
    try:
        yield folder
    finally:
        subprocess.run(["umount", "-l", str(folder)], capture_output=True, timeout=30)

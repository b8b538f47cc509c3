"""Shared fixtures. The app's: a fixed workspace file, the app running on it (``app_pilot``), and the top-level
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


@pytest.fixture
async def app_pilot(request: pytest.FixtureRequest, workspace_file: Path):
    """The app on ``workspace_file``, planned and drawn, at 120×40.

    ``@pytest.mark.app(size=(80, 24), clock=FakeClock(), program="GP P6;\n", points=["X = {…}"])``
    changes the size, the wall clock a run plays by, the program, or adds points, before the app starts.
    """
    from tui_helpers import SIZE, running, with_points, with_program

    from virbot_tui.tui.app import VirbotApp

    marker = request.node.get_closest_marker("app")
    options = dict(marker.kwargs) if marker else {}
    if "program" in options:
        with_program(workspace_file, options.pop("program"))
    if "points" in options:
        with_points(workspace_file, *options.pop("points"))
    size = options.pop("size", SIZE)
    async with running(VirbotApp(workspace_file, **options), size) as pilot:
        yield pilot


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

"""What the tests share: the repository's places, the arm, ``virbot`` run as a user runs it, a program planned
from its text; the app's fixed workspace file and the app running on it (``app_pilot``); the top-level
``snapshots/`` folder for the SVG baselines of pytest-textual-snapshot.

Test modules import the plain names (``from conftest import REPOSITORY, ROBOT, plan_program, virbot``) and ask for the
fixtures by name."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from collections.abc import Mapping
from pathlib import Path

import pytest
from pytest_textual_snapshot import SVGImageExtension
from syrupy.assertion import SnapshotAssertion

from virbot_tui.core import ER4PC, Plan, PlanParameters, RobotModel, TaughtPoint, plan
from virbot_tui.core.collision import World
from virbot_tui.core.language import parse_program

REPOSITORY = Path(__file__).resolve().parents[1]
PROGRAMS = REPOSITORY / "programs"
DATA = REPOSITORY / "tests" / "data"
TUI_WORKSPACE = DATA / "tui_workspace.toml"
ROBOT = ER4PC()


def virbot(
    *args: object,
    cwd: Path | None = None,
    env: Mapping[str, str] | None = None,
    stdout: int | object = subprocess.PIPE,
    closing: int | None = None,
    timeout: float = 120,
) -> subprocess.CompletedProcess:
    """``python -m virbot_tui ARGS`` in a process of its own, as a user runs ``virbot``, with this checkout's
    package: stdout to ``stdout`` (captured by default), stderr captured, the descriptor ``closing`` (1 or 2)
    closed, colour only when ``env`` asks for it."""
    environment = {key: value for key, value in os.environ.items() if key not in ("FORCE_COLOR", "NO_COLOR")}
    environment.update(PYTHONPATH=str(REPOSITORY), **(env or {}))
    return subprocess.run(
        [sys.executable, "-m", "virbot_tui", *map(str, args)],
        stdout=stdout,
        stderr=subprocess.DEVNULL if closing == 2 else subprocess.PIPE,
        cwd=cwd,
        env=environment,
        preexec_fn=None if closing is None else (lambda: os.close(closing)),
        timeout=timeout,
    )


def plan_program(
    program: str,
    points: Mapping[str, TaughtPoint],
    *,
    robot: RobotModel = ROBOT,
    world: World | None = None,
    **params: object,
) -> Plan:
    """The plan of ``program`` (its text) over ``points`` with these parameters; the program parses without an
    error (warnings are the planner's business)."""
    statements, diagnostics = parse_program(program, known_points=points.keys())
    assert not [d for d in diagnostics if d.is_error], diagnostics
    return plan(statements, points, PlanParameters(**params), robot, world=world)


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

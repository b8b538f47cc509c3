"""``virbot plot FILE``: the path, its control points, the arm and the cell in braille (three views or
one), or the five joints against time; rich is loaded here, and only here among the headless commands."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from .common import EXIT_ERRORS, EXIT_OK, EXIT_USAGE, CommandFailed, print_diagnostics, printing, say, stdout_closed

if TYPE_CHECKING:
    from ..core.check import CheckResult
    from ..core.scene import Scene

PLOT_FALLBACK_WIDTH = 100
JOINTS_PLOT_HEIGHT = 32  # five strips of a title, four rows of angle and one of speed, and the time axis


def add_parser(commands: argparse._SubParsersAction) -> None:
    plot = commands.add_parser(
        "plot",
        help="draw the path in braille",
        description="Draw the path of FILE's program, its control points (green reachable, red not), the "
        "arm where the program leaves it, the file's obstacles and the table top (z = 0) and, as the file's "
        "parameters ask, the ghost grippers at the control points and the TCP. Colours only on a terminal "
        "or with FORCE_COLOR.",
    )
    plot.add_argument("file", metavar="FILE", help="workspace file (.toml)")
    plot.add_argument(
        "--view",
        choices=("top", "front", "side", "all", "joints"),
        default="all",
        help="top (x-y), front (x-z), side (y-z), all three side by side (default), or joints: the five "
        "joint angles against time with their limits, and each joint's speed in percent of its maximum",
    )
    plot.add_argument(
        "--width",
        type=_positive_integer,
        metavar="W",
        help=f"width in characters, at most 1000 (default: the terminal's, else {PLOT_FALLBACK_WIDTH})",
    )
    plot.add_argument(
        "--height", type=_positive_integer, metavar="H", help="height in lines, 4 … 1000 (default: from the width)"
    )
    plot.set_defaults(handler=plot_program)


def _positive_integer(text: str) -> int:
    digits = text.strip()
    if not (digits.isascii() and digits.isdigit()) or int(digits[:30]) < 1:
        raise argparse.ArgumentTypeError(f"expected a positive whole number, got {text[:30]!r}")
    if len(digits) > 30:  # far beyond any limit, and never printed whole
        raise argparse.ArgumentTypeError(f"expected a positive whole number, got one of {len(digits)} digits")
    return int(digits)


def plot_program(options: argparse.Namespace) -> int:
    import shutil

    from rich.console import Console
    from rich.segment import Segments

    from ..core.check import check_file
    from ..core.joints_plot import MIN_JOINTS_HEIGHT, MIN_JOINTS_WIDTH, render_joints
    from ..core.plot import MAX_HEIGHT, MAX_WIDTH, MIN_HEIGHT, MIN_WIDTH, VIEW_GAP, legend, render_segments
    from ..core.workspace import WorkspaceError

    joints = options.view == "joints"
    views = 3 if options.view == "all" else 1
    narrowest = MIN_JOINTS_WIDTH if joints else views * MIN_WIDTH + VIEW_GAP * (views - 1)
    lowest, drawing = (MIN_JOINTS_HEIGHT, "the five joints") if joints else (MIN_HEIGHT, "a view")
    # Sizes are checked before the file is read: a refused size costs nothing.
    if stdout_closed():
        return EXIT_USAGE
    if options.width is not None and options.width > MAX_WIDTH:
        say(f"plot: --width {options.width} is too wide: give --width {MAX_WIDTH} or less")
        return EXIT_USAGE
    if options.height is not None and options.height > MAX_HEIGHT:
        say(f"plot: --height {options.height} is too high: give --height {MAX_HEIGHT} or less")
        return EXIT_USAGE
    if options.height is not None and options.height < lowest:
        say(f"plot: --height {options.height} is too low for {drawing}: give --height {lowest} or more")
        return EXIT_USAGE
    # A terminal wider than the largest plot gets the largest plot.
    width = options.width or min(shutil.get_terminal_size((PLOT_FALLBACK_WIDTH, 24)).columns, MAX_WIDTH)
    if width < narrowest:
        given = f"--width {width}" if options.width else f"the terminal ({width} columns)"
        what = "the joints" if joints else "three views side by side" if views == 3 else "a view"
        instead = ", or one view with --view top, front or side" if views == 3 else ""
        say(f"plot: {given} is too narrow for {what}: give --width {narrowest} or more{instead}")
        return EXIT_USAGE
    try:
        result = check_file(options.file)
    except WorkspaceError as error:
        raise CommandFailed(str(error), EXIT_USAGE) from None
    print_diagnostics(result.diagnostics, options.file)
    if result.plan is None:  # not a workspace, or a path too long to hold: nothing to draw
        return EXIT_ERRORS
    console = Console(width=width, highlight=False)
    if joints:
        drawing = render_joints(
            result.plan.samples, result.workspace.robot(), width, options.height or JOINTS_PLOT_HEIGHT
        )
        with printing():
            console.print(drawing)
        return EXIT_ERRORS if result.errors else EXIT_OK
    height = options.height or _plot_height(width, views)
    scene = _scene(result)
    lines = render_segments(scene, options.view, width, height)
    with printing():
        # Segments are printed as they are: a Text would cost rich about 100 µs a line to sanitise and wrap.
        console.print(Segments(lines), end="")
        console.print(legend(scene, width))
    return EXIT_ERRORS if result.errors else EXIT_OK


def _plot_height(width: int, views: int) -> int:
    """Lines for views side by side in ``width``: a braille dot is about as tall as wide, so about half as
    many lines as a view has columns, plus the title and axis lines; never taller than a screen."""
    from ..core.plot import VIEW_GAP

    view_width = (width - VIEW_GAP * (views - 1)) // views
    return max(8, min(view_width // 2 + 3, 40))


def _scene(result: CheckResult) -> Scene:
    """The plot of a checked workspace: the path, its control points, the arm at the path's end with its
    gripper open or closed as the program leaves it, the obstacles and the table."""
    import numpy as np

    from ..core.robot import ER4PC, OK
    from ..core.scene import Scene, ghost_strokes

    plan, parameters = result.plan, result.workspace.parameters
    samples = plan.samples
    # a point visited by several statements is drawn once, red if any of them cannot reach it
    points: dict[str, tuple[np.ndarray, bool]] = {}
    for check in plan.control_points:
        pose, ok = points.get(check.ref.name, (check.pose, True))
        points[check.ref.name] = (pose, ok and check.ok)
    poses = np.array([pose for pose, _ in points.values()]).reshape(-1, 5)
    robot = ER4PC()
    at_end = samples.status[-1] == OK
    arm = robot.fk_frames(samples.joints[-1] if at_end else robot.home_joints)
    return Scene(
        path=samples.pose[:, :3],
        control_points=poses[:, :3],
        control_ok=[ok for _, ok in points.values()],
        labels=list(points),
        arm=arm,
        ghosts=ghost_strokes(poses) if parameters.ghost_gripper and len(poses) else None,
        tcp=arm[-1] if parameters.show_tcp else None,
        obstacles=[(box.low, box.high) for box in result.workspace.obstacles],
        table=True,
        gripper=bool(samples.gripper[-1]) if at_end else None,  # as the program leaves it
    )

"""``virbot [FILE]``: the app on a workspace file, or on the bundled demo. Textual is loaded here, and only
when the app opens."""

from __future__ import annotations

from pathlib import Path

from .common import EXIT_USAGE, say


def open_app(path: Path | None) -> int:
    from ..demo import demo_path
    from ..tui.app import run_app

    if path is not None:
        return run_app(path, bundled_demo=False)
    try:
        demo = demo_path()
    except FileNotFoundError as error:
        say(str(error))
        return EXIT_USAGE
    return run_app(demo, bundled_demo=True)

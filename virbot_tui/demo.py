"""Where the bundled demo workspace is, in a source checkout and in an installed package alike."""

from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).parent

# ``virbot_tui/programs`` is package data in an installed package and a symlink to ``programs/`` in a
# checkout; ``programs/`` itself is the fallback for a checkout whose symlink did not survive (Windows).
_PLACES = (_PACKAGE / "programs", _PACKAGE.parent / "programs")


def demo_path() -> Path:
    """The bundled ``demo.toml``. FileNotFoundError when the installation lacks it."""
    for folder in _PLACES:
        candidate = folder / "demo.toml"
        if candidate.is_file():
            return candidate
    raise FileNotFoundError(f"the bundled demo.toml is missing from {' and '.join(map(str, _PLACES))}")

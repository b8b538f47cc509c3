"""The core, the output formats, the headless commands and the app's state never import Textual."""

from __future__ import annotations

import subprocess
import sys


def test_importing_the_core_loads_no_textual_module():
    code = (
        "import sys, virbot_tui.core, virbot_tui.core.check, virbot_tui.core.plot, virbot_tui.core.workspace\n"
        "import virbot_tui.core.file_targets, virbot_tui.output, virbot_tui.core.exports\n"
        "import virbot_tui.output.exports, virbot_tui.output.ros2_yaml, virbot_tui.output.kutzer_script\n"
        "import virbot_tui.output.fixed_rate\n"
        "import pkgutil, importlib, virbot_tui.tui.state\n"
        "for module in pkgutil.iter_modules(virbot_tui.tui.state.__path__):\n"
        "    importlib.import_module('virbot_tui.tui.state.' + module.name)\n"
        "loaded = sorted(m for m in sys.modules if m == 'textual' or m.startswith('textual.'))\n"
        "print(loaded)\n"
        "sys.exit(1 if loaded else 0)\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stdout + result.stderr


def test_the_core_sources_do_not_mention_textual_imports():
    from pathlib import Path

    import virbot_tui.core

    core = Path(virbot_tui.core.__file__).parent
    state = core.parent / "tui" / "state"
    assert any(state.glob("*.py"))
    for source in [*core.rglob("*.py"), *(core.parent / "output").rglob("*.py"), *state.rglob("*.py")]:
        for line in source.read_text().splitlines():
            stripped = line.strip()
            assert not stripped.startswith(("import textual", "from textual")), f"{source.name}: {line}"

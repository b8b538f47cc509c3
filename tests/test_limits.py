"""The documented limits (issue 10 #8): a file too large, a file without end, a program with too many
statements — each refused at once with a message, instead of minutes of silence or an internal error."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest
from test_cli import text, virbot

from virbot_tui.cli import main
from virbot_tui.core import language
from virbot_tui.core.workspace import loads_workspace
from virbot_tui.core.workspace.storage import LARGEST_FILE


def test_a_file_over_the_size_limit_is_refused_without_being_read_whole(tmp_path: Path):
    large = tmp_path / "large.toml"
    with large.open("wb") as file:
        file.truncate(LARGEST_FILE + 1)  # sparse: nothing to write, and nothing worth reading
    result = virbot("check", "large.toml", cwd=tmp_path)
    assert result.returncode == 2
    assert text(result, "stderr").startswith(
        "virbot: large.toml: larger than 8 MiB, the most a workspace file may have"
    )
    workspace, diagnostics = loads_workspace("#" * (LARGEST_FILE + 1))
    assert workspace is None and "the text is larger than 8 MiB" in diagnostics[0].message


def test_check_of_a_file_without_end_is_refused_at_the_size_limit(tmp_path: Path):
    """``virbot check /dev/zero`` used to end in an internal error; a node made here, never the real one."""
    zero = tmp_path / "zero"
    try:
        os.mknod(zero, stat.S_IFCHR | 0o444, os.makedev(1, 5))
        os.close(os.open(zero, os.O_RDONLY))
    except PermissionError as error:
        pytest.skip(f"cannot make or open a device node here ({error.strerror}): it needs root and a dev mount")
    result = virbot("check", str(zero), cwd=tmp_path)
    assert result.returncode == 2
    assert f"virbot: {zero}: larger than 8 MiB" in text(result, "stderr")
    assert "internal error" not in text(result, "stderr")


def test_a_program_past_the_statement_limit_is_refused_at_the_first_statement_past_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
):
    monkeypatch.setattr(language, "MAX_STATEMENTS", 3)  # 200,000 statements take seconds to parse
    (tmp_path / "long.toml").write_text('version = 1\nprogram = """\nHOME;\nOPEN;\nCLOSE; HOME;\nOPEN;\n"""\n')
    monkeypatch.chdir(tmp_path)
    assert main(["check", "long.toml"]) == 1
    assert capsys.readouterr().out.splitlines()[0] == (
        "long.toml:5:8: error[syntax]: the program has more than 3 statements, the most virbot plans; this is the "
        "first one past that"
    )
    assert main(["run", "long.toml", "--out", "out.csv"]) == 1 and not (tmp_path / "out.csv").exists()

"""The example programs in programs/: the clean ones check clean, the teaching ones show every code."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
from conftest import PROGRAMS, REPOSITORY

from virbot_tui.core.diagnostics import CODES
from virbot_tui.demo import demo_path


def check(name: str) -> tuple[int, list[dict]]:
    command = [sys.executable, "-m", "virbot_tui", "check", "--format", "json", f"programs/{name}"]
    result = subprocess.run(
        command, capture_output=True, cwd=REPOSITORY, timeout=60, env={**os.environ, "PYTHONPATH": str(REPOSITORY)}
    )
    assert "Traceback" not in result.stderr.decode()
    (report,) = json.loads(result.stdout)
    return result.returncode, report["diagnostics"]


@pytest.mark.parametrize("name", ["demo.toml", "mixed.toml", "pick_place.toml", "deburr.toml"])
def test_the_examples_check_clean(name: str) -> None:
    assert check(name) == (0, [])


def test_errors_toml_shows_every_code_on_the_line_that_names_it() -> None:
    status, diagnostics = check("errors.toml")
    assert status == 1
    assert {d["code"] for d in diagnostics} == set(CODES) - {"invalid-file"}
    lines = (PROGRAMS / "errors.toml").read_text().splitlines()
    for diagnostic in diagnostics:
        assert f"# {diagnostic['code']}" in lines[diagnostic["line"] - 1], diagnostic


def test_errors_toml_shows_a_failure_with_what_it_causes_folded_under_it() -> None:
    _, diagnostics = check("errors.toml")
    lines = (PROGRAMS / "errors.toml").read_text().splitlines()
    folding = [d for d in diagnostics if d["caused"]]
    assert [d["code"] for d in folding] == ["unreachable-point"]
    for diagnostic in folding:  # on the line that says so, each folded one of that line
        assert '"caused:" under it' in lines[diagnostic["line"] - 1]
        assert {(c["line"], c["severity"]) for c in diagnostic["caused"]} == {(diagnostic["line"], "error")}
        assert {c["code"] for c in diagnostic["caused"]} == {"joint-limit", "joint-jump"}


def test_broken_toml_is_an_invalid_file_reported_at_its_unclosed_list() -> None:
    status, diagnostics = check("broken.toml")
    assert status == 1
    (diagnostic,) = diagnostics
    assert diagnostic["code"] == "invalid-file"
    line = (PROGRAMS / "broken.toml").read_text().splitlines()[diagnostic["line"] - 1]
    assert line[diagnostic["column"] - 1 :].startswith("[350.0, 0.0, 150.0, pitch")  # not at "pitch" (issue 11 #6)
    assert diagnostic["message"] == "the list opened here with '[' is never closed"
    assert diagnostic["hint"] == "close it with ']' after its last value: [350.0, 0.0, 150.0]"


def test_the_bundled_demo_is_programs_demo_toml() -> None:
    assert demo_path().resolve() == (PROGRAMS / "demo.toml").resolve()

"""The headless commands as a script calls them: the standard streams as it may leave them (stdout a full
device or closed, stderr closed), '-' given for the workspace. One line and exit code each, never a
traceback, and the data stream never gets a message."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import REPOSITORY, virbot
from test_cli import CLEAN, WITH_ERRORS
from test_cli_output_paths import device_node

COMMANDS = {
    "check": ["check", "errors.toml"],
    "check json": ["check", "--format", "json", "clean.toml"],
    "run": ["run", "clean.toml"],
    "export": ["export", "clean.toml", "--to", "ros2"],
    "plot": ["plot", "clean.toml", "--width", "60"],
    "bench": ["bench", "--sizes", "4"],
    "bench json": ["bench", "--sizes", "4", "--json"],
}


@pytest.fixture(scope="module")
def files(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("streams")
    (folder / "clean.toml").write_text(CLEAN)
    (folder / "errors.toml").write_text(WITH_ERRORS)
    return folder


@pytest.mark.parametrize("command", list(COMMANDS))
def test_a_full_stdout_is_one_line_and_exit_1(files: Path, command: str) -> None:
    full = device_node(files, f"full-{command.replace(' ', '-')}", 7)  # every write fails with ENOSPC
    with full.open("wb") as stdout:
        result = virbot(*COMMANDS[command], cwd=files, stdout=stdout)
    assert result.returncode == 1
    assert result.stderr.decode().splitlines()[-1] == "virbot: cannot write stdout: no space left on device"


@pytest.mark.parametrize("arguments", [["--help"], ["--version"], ["check", "--help"], ["bench", "--help"]])
def test_help_and_version_on_a_full_stdout_are_one_line_and_exit_1(files: Path, arguments: list[str]) -> None:
    full = device_node(files, f"full-{'-'.join(arguments)}", 7)
    with full.open("wb") as stdout:
        result = virbot(*arguments, cwd=files, stdout=stdout)
    assert (result.returncode, result.stderr.decode()) == (1, "virbot: cannot write stdout: no space left on device\n")


@pytest.mark.parametrize("command", list(COMMANDS))
def test_a_closed_stdout_is_refused_before_the_work(files: Path, command: str) -> None:
    result = virbot(*COMMANDS[command], cwd=files, closing=1)
    said = result.stderr.decode()
    assert (result.returncode, said.count("\n")) == (2, 1), said
    assert said.startswith("virbot: cannot write stdout: it is closed: ")


def test_a_closed_stderr_keeps_the_messages_out_of_the_samples(files: Path) -> None:
    result = virbot("run", "clean.toml", cwd=files, closing=2)
    assert result.returncode == 0
    expected = virbot("run", "clean.toml", cwd=files).stdout
    assert result.stdout == expected and expected.startswith(b"sample,line,")


@pytest.mark.parametrize("stderr", ["a full device", "a pipe whose reader left"])
def test_a_stderr_that_refuses_the_messages_keeps_the_exit_codes(files: Path, stderr: str) -> None:
    # the messages are dropped, as with stderr closed; the exit code is still the one the command says
    full = device_node(files, "full-stderr", 7) if stderr == "a full device" else None
    for arguments, code in (
        (["check", "clean.toml"], 0),
        (["check", "errors.toml"], 1),
        (["check", "missing.toml"], 2),
        (["run", "clean.toml", "--out", "refused-stderr.csv"], 0),
    ):
        if full is not None:
            descriptor = os.open(full, os.O_WRONLY)
        else:
            reader, descriptor = os.pipe()
            os.close(reader)
        try:
            result = subprocess.run(
                [sys.executable, "-m", "virbot_tui", *arguments],
                cwd=files,
                stdout=subprocess.DEVNULL,
                stderr=descriptor,
                env={**os.environ, "PYTHONPATH": str(REPOSITORY)},
                timeout=120,
            )
        finally:
            os.close(descriptor)
        assert result.returncode == code, arguments
    assert (files / "refused-stderr.csv").read_bytes().startswith(b"sample,line,")


def test_a_dash_for_the_workspace_says_how_to_read_stdin(files: Path) -> None:
    for command in ("check", "run", "plot"):
        result = virbot(command, "-", cwd=files)
        said = "virbot: -: no such file: to read a workspace from stdin, give /dev/stdin"
        assert (result.returncode, result.stderr.decode().splitlines()[0]) == (2, said)


def test_the_run_summary_counts_one_sample_in_the_singular(files: Path) -> None:
    (files / "empty.toml").write_text('version = 1\nprogram = ""\n')
    result = virbot("run", "empty.toml", "--out", "empty.csv", cwd=files)
    assert result.returncode == 0 and "empty.toml: 1 sample, 0.0 mm path, 0 statements" in result.stderr.decode()


def test_a_file_name_that_is_not_utf8_is_written_into_exports_and_json_as_utf8(files: Path) -> None:
    name = os.fsdecode(b"caf\xe9.toml")  # Latin-1 bytes: not UTF-8
    (files / name).write_text(CLEAN)
    for to in ("ros2", "kutzer"):
        result = virbot("export", name, "--to", to, "--out", f"out.{to}", cwd=files)
        assert result.returncode == 0, result.stderr.decode()
        assert (files / f"out.{to}").read_text(encoding="utf-8").split("\n")[0][2:].startswith("caf\ufffd.toml")
    result = virbot("check", "--format", "json", name, cwd=files)
    assert result.returncode == 0 and json.loads(result.stdout.decode("utf-8"))[0]["file"] == "caf\ufffd.toml"
    result = virbot("run", name, "--format", "json", cwd=files)
    assert result.returncode == 0 and json.loads(result.stdout.decode("utf-8"))["summary"]["file"] == "caf\ufffd.toml"

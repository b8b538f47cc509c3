"""The README's console examples on the bundled programs say what ``virbot`` says when a user types them.

Each ``$ virbot …`` line of a ``console`` block whose files are in programs/ is run for real in a folder of
its own (where ``--out`` writes); every line shown under it is a line of what it prints (``…`` stands for the
lines left out). The seconds a command took (``0.03 s ->``) are the machine's and are not compared.
"""

from __future__ import annotations

import re
import shlex
import shutil
from pathlib import Path

import pytest
from conftest import PROGRAMS, REPOSITORY, virbot

ELAPSED = re.compile(r"\b\d+\.\d+ s -> ")


def console_examples() -> list[tuple[str, list[str]]]:
    """Each command of the README's console blocks that runs on the bundled programs, with the lines shown under it."""
    readme = (REPOSITORY / "README.md").read_text()
    examples: list[tuple[str, list[str]]] = []
    for block in re.findall(r"```console\n(.*?)```", readme, flags=re.DOTALL):
        for command, shown in re.findall(r"^\$ (.*)\n((?:(?!\$ ).*\n)*)", block, flags=re.MULTILINE):
            words = shlex.split(command, comments=True)
            if words[:1] == ["virbot"] and any(word.startswith("programs/") for word in words):
                examples.append((command, [line for line in shown.splitlines() if line != "…"]))
    return examples


EXAMPLES = console_examples()


def test_the_readme_shows_examples_on_the_bundled_programs():
    assert {shlex.split(command)[1] for command, _ in EXAMPLES} >= {"check", "run", "export", "plot"}


@pytest.mark.parametrize("command, shown", EXAMPLES, ids=[command for command, _ in EXAMPLES])
def test_a_readme_example_prints_what_the_readme_shows(tmp_path: Path, command: str, shown: list[str]):
    shutil.copytree(PROGRAMS, tmp_path / "programs")
    done = virbot(*shlex.split(command, comments=True)[1:], cwd=tmp_path)
    printed = (done.stdout + done.stderr).decode().splitlines()
    said = {ELAPSED.sub("… s -> ", line).rstrip() for line in printed}
    missing = [line for line in shown if ELAPSED.sub("… s -> ", line).rstrip() not in said]
    assert not missing, "\n".join(printed)

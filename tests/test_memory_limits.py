"""Running out of memory (issue 10 #7): real processes under an address-space limit (``ulimit -v``, set with
``resource.setrlimit`` before they start), each a few MiB to a few hundred MiB above what Python with
virbot's modules maps anyway."""

from __future__ import annotations

import os
import resource
import subprocess
import sys
from pathlib import Path

import pytest
from test_cli import POINTS, REPOSITORY

pytestmark = pytest.mark.skipif(not Path("/proc/self/statm").exists(), reason="needs /proc to size the limit")
MIB = 2**20
# 1,000,001 samples: about 0.2 GiB for two-pass, a chunk at a time for fused.
LONG_PATH = (
    f'version = 1\nprogram = """\nGP FRONT P1;\nGS FRONT {" ".join(["P1 P2 P3 P4"] * 5)};\n"""\n'
    f"[parameters]\ngranularity = 50000\n{POINTS}"
)
MANY_STATEMENTS = 'version = 1\nprogram = """\n' + "HOME;\n" * 200_000 + '"""\n'
MANY_POINTS = 'version = 1\nprogram = """\nHOME;\n"""\n[points]\n' + "".join(
    f"P{index} = {{ joints = [0.0, 120.2, -95.0, -88.8, 0.0] }}\n" for index in range(20_000)
)


@pytest.fixture(scope="module")
def mapped() -> int:
    """The address space a Python process maps once virbot's command line and core are imported (bytes)."""
    probe = "import virbot_tui.cli, virbot_tui.core.check, virbot_tui.output; print(open('/proc/self/statm').read())"
    result = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, env=_environment())
    return int(result.stdout.split()[0]) * os.sysconf("SC_PAGE_SIZE")


def _environment() -> dict[str, str]:
    # glibc reserves 64 MiB of address space for each thread's malloc arena, and OpenBLAS buffers for each of
    # its threads: under ulimit -v, how many threads happened to allocate, not the path, would decide.
    return {**os.environ, "PYTHONPATH": str(REPOSITORY), "MALLOC_ARENA_MAX": "1", "OPENBLAS_NUM_THREADS": "1"}


def limited(arguments: list[str], limit: int, cwd: Path) -> subprocess.CompletedProcess:
    """``arguments`` run by Python in ``cwd`` under an address-space limit of ``limit`` bytes."""

    def apply_limit() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))

    return subprocess.run(
        [sys.executable, *arguments],
        capture_output=True,
        text=True,
        cwd=cwd,
        env=_environment(),
        preexec_fn=apply_limit,
        timeout=120,
    )


def test_two_pass_over_the_address_space_limit_is_refused_with_a_hint_and_fused_runs(tmp_path: Path, mapped: int):
    (tmp_path / "long.toml").write_text(LONG_PATH)
    limit = mapped + 150 * MIB
    refused = limited(["-m", "virbot_tui", "run", "long.toml", "--out", "out.npz"], limit, tmp_path)
    assert refused.returncode == 1, refused.stderr
    assert "the path has 1,000,001 samples, about 0.2 GiB for two-pass planning" in refused.stderr
    assert "address-space limit (ulimit -v)" in refused.stderr and "--strategy fused" in refused.stderr
    assert "internal error" not in refused.stderr and not (tmp_path / "out.npz").exists()
    streamed = limited(
        ["-m", "virbot_tui", "run", "long.toml", "--out", "out.npz", "--strategy", "fused"], limit, tmp_path
    )
    assert streamed.returncode == 0, streamed.stderr
    assert "1,000,001 samples" in streamed.stderr and (tmp_path / "out.npz").stat().st_size > 0


@pytest.mark.parametrize("margin", [20 * MIB, 60 * MIB])
def test_running_out_of_memory_anywhere_in_a_command_is_one_clear_line(tmp_path: Path, mapped: int, margin: int):
    (tmp_path / "many.toml").write_text(MANY_STATEMENTS)
    result = limited(["-m", "virbot_tui", "check", "many.toml"], mapped + margin, tmp_path)
    assert result.returncode == 1, result.stderr
    assert "internal error" not in result.stderr and "Traceback" not in result.stderr, result.stderr
    clear = ("virbot: out of memory: check needed more than it may have", "the memory available", "ulimit -v")
    assert any(words in result.stderr for words in clear), result.stderr
    assert len(result.stderr) < 1000


def test_a_file_too_large_to_parse_for_editing_in_the_memory_left_says_so_before_trying(tmp_path: Path, mapped: int):
    """tomlkit out of memory used to say "the file cannot be edited safely: error return without exception set",
    after minutes of a process crawling at the edge of its limit."""
    (tmp_path / "points.toml").write_text(MANY_POINTS)
    load = (
        "from virbot_tui.core.workspace import load_workspace\n"
        "workspace, diagnostics = load_workspace('points.toml')\n"
        "print(workspace, *(d.message for d in diagnostics))\n"
    )
    result = limited(["-c", load], mapped + 100 * MIB, tmp_path)  # it takes about 190 MiB
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith(
        "None the file (1.0 MiB) is too large to read in the memory available (editing it takes about 0.2 GiB, "
        "more than the 0.1 GiB left under this process's address-space limit (ulimit -v))"
    ), result.stdout
    checked = limited(["-m", "virbot_tui", "check", "points.toml"], mapped + 100 * MIB, tmp_path)
    assert checked.returncode == 0, checked.stderr  # reading it needs no editing

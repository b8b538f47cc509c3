"""python -m virbot_tui.export_bench measures programs that virbot plans."""

from __future__ import annotations

import subprocess
import sys

import pytest
from test_cli_output_paths import device_node


def test_the_export_bench_s_programs_at_its_default_size_are_ones_virbot_plans():
    from virbot_tui.core.language import MAX_STATEMENTS
    from virbot_tui.export_bench import programs

    sizes = [text.count(";") for text in programs(100_000).values()]
    assert sizes == [100_000, MAX_STATEMENTS]


def _export_bench(*args: str, stdout: object = subprocess.PIPE) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "virbot_tui.export_bench", *args], stdout=stdout, stderr=subprocess.PIPE, timeout=300
    )


@pytest.mark.parametrize(
    ("option", "says"),
    [
        (["--statements", "0"], "--statements: a whole number from 1 to 100,000, got '0'"),
        (["--statements", "100001"], "--statements: a whole number from 1 to 100,000, got '100001'"),
        (["--rounds", "0"], "--rounds: a whole number from 1 to 1,000, got '0'"),
    ],
)
def test_a_count_the_bench_cannot_measure_is_a_usage_error(option, says):
    # 0 statements measured "-1 WAIT"; 100,001 made a program past the most virbot plans; 0 rounds had no median
    result = _export_bench(*option)
    assert result.returncode == 2 and says in result.stderr.decode(), result.stderr.decode()


def test_the_help_says_what_is_measured_in_whole_sentences():
    said = " ".join(_export_bench("--help").stdout.decode().split())
    assert "and of virbot run on the same long programs" in said


def test_a_stdout_that_refuses_the_figures_is_one_line(tmp_path):
    full = device_node(tmp_path, "full", 7)
    with full.open("wb") as stdout:
        result = _export_bench("--statements", "1", "--rounds", "1", stdout=stdout)
    assert (result.returncode, result.stderr.decode()) == (1, "virbot: cannot write stdout: no space left on device\n")

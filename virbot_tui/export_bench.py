"""Exports against runs: the time and peak memory of ``virbot export --to ros2|kutzer`` and of ``virbot run`` on
the same long programs (many GP statements; many WAITs), each command in its own process, the commands
alternating round after round so that a busy machine slows them alike; medians and the ratios to ``run``.

    python -m virbot_tui.export_bench [--statements N] [--rounds R]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .cli.common import EXIT_USAGE, guarded, printing, stdout_closed, whole_number
from .core.language import MAX_STATEMENTS

# Two points the arm reaches from HOME and from each other in straight lines, the gripper pointing down.
POINTS = """[points]
A = { xyz = [350.0, -200.0, 180.0], pitch = -90.0, roll = 0.0 }
B = { xyz = [300.0, 250.0, 180.0], pitch = -90.0, roll = 90.0 }
"""


def programs(statements: int) -> dict[str, str]:
    """The workspaces measured: ``statements`` GP moves back and forth, and twice as many statements of which
    all but the first GP are WAITs (200,000 at the default, the most a program may have)."""
    moves = "".join("GP UP A;\n" if k % 2 == 0 else "GP UP B;\n" for k in range(statements))
    waits = "GP UP A;\n" + "WAIT 0.5;\n" * (2 * statements - 1)
    return {
        f"{statements} GP": f'version = 1\nprogram = """\n{moves}"""\n{POINTS}',
        f"{2 * statements - 1} WAIT": f'version = 1\nprogram = """\n{waits}"""\n{POINTS}',
    }


def measured(command: list[str]) -> tuple[float, float]:
    """Wall time (s) and peak resident memory (MB) of one process running ``command``."""
    start = time.perf_counter()
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(process.pid, 0)
    process.returncode = os.waitstatus_to_exitcode(status)
    if process.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} exited with {process.returncode}")
    return time.perf_counter() - start, usage.ru_maxrss / 1024


def main(argv: list[str] | None = None) -> int:
    description = " ".join(__doc__.split("\n\n")[0].replace("``", "").split())  # the first paragraph, whole
    parser = argparse.ArgumentParser(prog="python -m virbot_tui.export_bench", description=description)
    # At most half the statements a program may have: the WAIT program has twice as many, less one.
    parser.add_argument(
        "--statements",
        type=whole_number(MAX_STATEMENTS // 2),
        default=100_000,
        help="GP statements (WAITs: twice as many)",
    )
    parser.add_argument("--rounds", type=whole_number(1000), default=3, help="runs of each command, alternating")
    args = parser.parse_args(argv)
    if stdout_closed():
        return EXIT_USAGE
    virbot = [sys.executable, "-m", "virbot_tui"]
    with tempfile.TemporaryDirectory(prefix="virbot-export-bench-") as folder:
        for name, text in programs(args.statements).items():
            path = Path(folder) / "program.toml"
            path.write_text(text)
            commands = {
                "run": [*virbot, "run", str(path), "--out", f"{folder}/samples.csv"],
                "ros2": [*virbot, "export", str(path), "--to", "ros2", "--out", f"{folder}/goals.yaml"],
                "kutzer": [*virbot, "export", str(path), "--to", "kutzer", "--out", f"{folder}/script.m"],
            }
            figures: dict[str, list[tuple[float, float]]] = {key: [] for key in commands}
            for _ in range(args.rounds):
                for key, command in commands.items():
                    figures[key].append(measured(command))
            seconds = {key: statistics.median(t for t, _ in runs) for key, runs in figures.items()}
            megabytes = {key: statistics.median(m for _, m in runs) for key, runs in figures.items()}
            with printing():  # a stdout that refuses the figures (a full disk) is one line, as in virbot
                for key in commands:
                    print(
                        f"{name:>12}  {key:<6}  {seconds[key]:7.2f} s  {megabytes[key]:7.0f} MB  "
                        f"×{seconds[key] / seconds['run']:.2f} time  ×{megabytes[key] / megabytes['run']:.2f} memory"
                    )
    return 0


if __name__ == "__main__":
    sys.exit(guarded(lambda: main(sys.argv[1:]), sys.argv[1:]))

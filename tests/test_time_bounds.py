"""Times stay finite and bounded: tiny [limits] are refused at their key, a program that would take longer
than MAX_DURATION is refused at the statement that goes past it, and no output holds NaN or a wrapped time.

Run as a user would: real files, ``python -m virbot_tui`` in a subprocess, and the app under Pilot.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from conftest import virbot
from tui_helpers import running, status

from virbot_tui.core.planning import format_duration
from virbot_tui.core.planning.timekeeping import MAX_DURATION
from virbot_tui.tui.app import VirbotApp


def workspace(program: str, limits: str = "", parameters: str = "") -> str:
    return (
        f'version = 1\nrobot = "er4pc"\nprogram = """\n{program}\n"""\n[parameters]\n{parameters}\n'
        "[points]\nP1 = { joints = [150.0, 30.0, -30.0, -30.0, 0.0] }\n"
        f"[limits]\n{limits}\n"
    )


TINY_SPEED = workspace("HOME;", "joint_speed = [5e-309, 50, 50, 50, 50]")
TINY_ACCELERATION = workspace("GP P1;\nHOME;", "joint_acceleration = [5e-324, 50, 50, 50, 50]")
SLOW = workspace("GP P1;\nHOME;", "joint_speed = [1e-8, 50, 50, 50, 50]")


@pytest.mark.parametrize(
    ("text", "line", "message"),
    [
        (TINY_SPEED, 11, "limits.joint_speed must be from 0.01 to 1e+06 deg/s, got 5e-309"),
        (TINY_ACCELERATION, 12, "limits.joint_acceleration must be from 0.01 to 1e+06 deg/s², got 5e-324"),
        (SLOW, 12, "limits.joint_speed must be from 0.01 to 1e+06 deg/s, got 1e-08"),
    ],
    ids=["tiny-speed", "tiny-acceleration", "slow"],
)
def test_limits_below_any_arm_s_are_refused_at_their_key(tmp_path: Path, text: str, line: int, message: str) -> None:
    (tmp_path / "w.toml").write_text(text)
    checked = virbot("check", "w.toml", cwd=tmp_path)
    assert checked.returncode == 1, checked.stderr.decode()
    assert f"w.toml:{line}:1: error[invalid-parameter]: {message}" in checked.stdout.decode()
    as_json = virbot("check", "--format", "json", "w.toml", cwd=tmp_path)
    assert as_json.returncode == 1
    report = json.loads(as_json.stdout)  # strict: no NaN
    assert report[0]["duration_s"] is None
    exported = virbot("export", "--to", "ros2", "--out", "w.yaml", "w.toml", cwd=tmp_path)
    assert exported.returncode == 1 and "internal error" not in exported.stderr.decode()
    assert not (tmp_path / "w.yaml").exists()


# Each within its bounds, together over eleven days: a 150° base turn at 0.1 % of 0.01 deg/s.
OVERLONG = workspace("HOME;\nGP P1;\nWAIT 1;", "joint_speed = [0.01, 50, 50, 50, 50]", "joint_speed = 0.1")


@pytest.mark.parametrize("strategy", ["two-pass", "fused"])
def test_a_program_longer_than_the_bound_is_refused_at_the_statement_that_passes_it(
    tmp_path: Path, strategy: str
) -> None:
    (tmp_path / "w.toml").write_text(OVERLONG.replace("GP P1;", "GP P1;\nHOME;"))
    ran = virbot("run", "--strategy", strategy, "--out", "w.csv", "w.toml", cwd=tmp_path)
    said = ran.stderr.decode()
    assert ran.returncode == 1, said
    assert "w.toml:6:1: error[invalid-parameter]: the program would take more than 11 d 13 h 46 min" in said
    assert not (tmp_path / "w.csv").exists()


def test_a_long_program_is_exported_by_none_of_the_formats(tmp_path: Path) -> None:
    (tmp_path / "w.toml").write_text(OVERLONG.replace("GP P1;", "GP P1;\nHOME;"))
    for target in ("ros2", "kutzer", "csv"):
        exported = virbot("export", "--to", target, "--out", f"w.{target}", "w.toml", cwd=tmp_path)
        assert exported.returncode == 1, exported.stderr.decode()
        assert "the program would take more than" in exported.stderr.decode()
        assert not (tmp_path / f"w.{target}").exists()


def test_waits_add_up_to_the_bound_too(tmp_path: Path) -> None:
    waits = "\n".join(["WAIT 3600;"] * 300)  # each allowed, 300 hours together
    (tmp_path / "w.toml").write_text(workspace(waits))
    checked = virbot("check", "--format", "json", "w.toml", cwd=tmp_path)
    diagnostics = json.loads(checked.stdout)[0]["diagnostics"]
    assert [(d["line"], d["code"]) for d in diagnostics if d["severity"] == "error"] == [
        (281, "invalid-parameter")
    ]  # the 278th


def test_durations_read_as_a_person_reads_them_however_long() -> None:
    assert format_duration(3725) == "1 h 02 min 05 s"
    assert format_duration(MAX_DURATION) == "11 d 13 h 46 min"
    assert format_duration(3e9) == "3e+09 s"
    assert format_duration(1e300) == "1e+300 s"
    assert format_duration(float("nan")) == format_duration(float("inf")) == "no finite time"


@pytest.mark.tui
async def test_the_app_opens_a_file_with_tiny_limits_and_says_why_it_does_not_run(tmp_path: Path) -> None:
    (tmp_path / "w.toml").write_text(TINY_SPEED)  # crashed the app in run_controller.run_time (NaN seconds)
    app = VirbotApp(tmp_path / "w.toml")
    async with running(app):
        assert re.match(r"\d+ errors?, 0 warnings", status(app)), status(app)

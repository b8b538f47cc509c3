"""The benchmark runs end to end on a small grid and reports every figure."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys

import numpy as np
import pytest

from virbot_tui.bench import main, reachable_control_points
from virbot_tui.core import ER4PC


def test_benchmark_control_points_are_reproducible_and_reachable():
    a, b = reachable_control_points(300), reachable_control_points(300)
    np.testing.assert_array_equal(a, b)
    assert ER4PC().ik(a).ok.all()


def test_bench_json_on_a_small_grid_has_every_case_and_column():
    out = subprocess.run(
        [sys.executable, "-m", "virbot_tui.bench", "--sizes", "8,16", "--json"],
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    )
    report = json.loads(out.stdout)
    cases = report["cases"]
    assert [(c["control_points"], c["granularity"]) for c in cases] == [(8, 8), (8, 16), (16, 8), (16, 16)]
    for c in cases:
        assert c["samples"] == (c["control_points"] - 1) * c["granularity"] + 1
        assert all(c[k] > 0 for k in ("t1_ms", "t2_ms", "timing_ms", "t1_t2_ms", "t3_ms"))
    assert report["paper_ms"]["T1 1000x1000"] == 7773.0
    collision = report["collision"]
    assert collision["samples"] == cases[-1]["samples"] and collision["boxes"] == 5
    assert collision["collision_ms"] > 0 and collision["ik_ms"] > 0
    assert collision["collision_vs_ik"] == collision["collision_ms"] / collision["ik_ms"]
    # a reference library is measured exactly when it is installed here, and named with the fix when not
    for reference, module in (("scipy", "scipy"), ("rtb", "roboticstoolbox")):
        installed = importlib.util.find_spec(module) is not None
        assert report[reference]["available"] is installed
        if not installed:
            assert "not installed" in report[reference]["reason"] and "[bench]" in report[reference]["reason"]
    if report["scipy"]["available"]:
        assert report["scipy"]["max_difference_mm"] < 1e-9
    api = report["public_api"]
    assert api["samples"] == 15 * 16 + 1 and api["runs"] >= 5
    assert {"copy_results", "catmull_rom", "ik", "interpolate_ik", "catmull_rom_xyz", "ik_transcendentals"} <= set(
        api["median_ms"]
    )
    assert all(ms > 0 for ms in api["median_ms"].values())
    ratios = {"interpolate_ik_vs_copy", "ik_vs_copy", "catmull_rom_vs_copy_of_its_result", "ik_transcendentals_vs_copy"}
    assert ratios | ({"catmull_rom_vs_scipy"} if report["scipy"]["available"] else set()) == set(api["ratios"])


def test_bench_rejects_a_bad_grid_with_a_usage_error():
    out = subprocess.run(
        [sys.executable, "-m", "virbot_tui.bench", "--sizes", "ten"], capture_output=True, text=True, timeout=60
    )
    assert out.returncode == 2 and "sizes must be whole numbers" in out.stderr


def test_the_help_says_that_sizes_as_quick_leave_out_the_memory_probe(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    said = " ".join(capsys.readouterr().out.split())
    assert said.count("without the memory probe") == 2, said  # --quick's and --sizes'

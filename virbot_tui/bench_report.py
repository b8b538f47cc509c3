"""``virbot bench``'s report as tables (rich): the grid, the reference libraries and TOPP-RA beside ours, from the
figures ``bench.run`` measured."""

from __future__ import annotations


def render(report: dict) -> None:
    from rich.console import Console
    from rich.table import Table

    console = Console()
    m = report["machine"]
    table = Table(
        title=f"virbot bench — {m['cpu']}, {m['cores']} cores, numpy {m['numpy']} "
        f"(median of {report['runs_per_case']} interleaved runs, ms)"
    )
    for name in ("points", "g", "samples", "T1", "T2", "timing", "T1+T2", "T3", "paper"):
        table.add_column(name, justify="right")
    table.caption = (
        "T1 interpolate · T2 IK + validation · timing: every sample's time · T1+T2 the two-pass planner "
        "(all three) · T3 the fused planner · "
        "paper: the VirBot4u figures (Java, Core 2 Duo 2.3 GHz)"
    )
    for c in report["cases"]:
        key = (c["control_points"], c["granularity"])
        paper = {(1000, 1000): "T1 7773", (800, 1000): "T1+T2 6555, T3 4925"}.get(key, "")
        table.add_row(
            str(c["control_points"]),
            str(c["granularity"]),
            f"{c['samples']:,}",
            f"{c['t1_ms']:.1f}",
            f"{c['t2_ms']:.1f}",
            f"{c['timing_ms']:.1f}",
            f"{c['t1_t2_ms']:.1f}",
            f"{c['t3_ms']:.1f}",
            paper,
        )
    console.print(table)
    _render_public_api(console, report["public_api"], report["scipy"])
    collision = report["collision"]
    console.print(
        f"Collisions beside T2's IK, {collision['samples']:,} samples (3 link capsules and the base column against "
        f"the table and {collision['boxes']} boxes, {collision['samples_in_collision']:,} samples in collision): "
        f"{collision['collision_ms']:.1f} ms vs IK {collision['ik_ms']:.1f} ms — "
        f"{100 * collision['collision_vs_ik']:.0f} % (median of {collision['runs']} interleaved runs)"
    )
    scipy, rtb = report["scipy"], report["rtb"]
    if not scipy["available"]:
        console.print(f"SciPy: not measured — {scipy['reason']}")
    if rtb["available"]:
        console.print(
            f"Robotics Toolbox ik_LM, {rtb['poses']:,} poses of the same path ({rtb['solved']} solved): "
            f"{rtb['ik_lm_per_pose_us']:.1f} µs a pose vs ours {rtb['ours_per_pose_ns']:.1f} ns — "
            f"{rtb['speedup']:,.0f}× faster"
        )
    else:
        console.print(f"Robotics Toolbox: not measured — {rtb['reason']}")
    _render_toppra(console, report["toppra"])
    if "fused_memory" in report:
        fm = report["fused_memory"]
        console.print(
            f"Fused strategy on a {fm['samples']:,}-sample path: peak resident memory "
            f"{fm['peak_rss_mb']:.0f} MB ({fm['rss_before_planning_mb']:.0f} MB before planning), "
            f"{fm['seconds']:.1f} s"
        )


def _render_toppra(console, toppra: dict) -> None:
    from rich.table import Table

    if not toppra["available"]:
        console.print(f"TOPP-RA: not measured — {toppra['reason']}")
        return
    table = Table(
        title="The time law beside TOPP-RA (the same path moves and limits; goal ≤ 1.01, never above 1.03)",
        caption=f"our timing pass {toppra['ours_us_per_sample']:.2f} µs a sample, TOPP-RA "
        f"{toppra['programs'][-1]['toppra_us_per_grid_point']:.0f} µs a grid point: {toppra['speedup']:,.0f}× faster",
    )
    for name in ("program", "moves", "samples", "ours s", "TOPP-RA s", "ratio", "moves' ratios"):
        table.add_column(name, justify="left" if name == "program" else "right")
    for row in toppra["programs"]:
        table.add_row(
            row["program"],
            str(row["moves"]),
            f"{row['samples']:,}",
            f"{row['ours_s']:.2f}",
            f"{row['toppra_s']:.2f}",
            f"{row['ratio']:.3f}",
            f"{row['best_move_ratio']:.3f} … {row['worst_move_ratio']:.3f}",
        )
    console.print(table)


def _render_public_api(console, api: dict, scipy: dict) -> None:
    from rich.table import Table

    ms, ratios = api["median_ms"], api["ratios"]
    table = Table(
        title=f"The public API on {api['samples']:,} samples (median of {api['runs']} interleaved runs)",
        caption="interpolate + IK is robot.ik(catmull_rom(curve, g)); copying its results copies the poses and "
        "every array of the IK solution",
    )
    for name, justify in (("", "left"), ("ms", "right"), ("ratio", "right"), ("to", "left")):
        table.add_column(name, justify=justify)
    table.add_row("copy the results of interpolate + IK", f"{ms['copy_results']:.1f}", "", "")
    for label, key, ratio in (
        ("catmull_rom, 5 columns", "catmull_rom", "catmull_rom_vs_copy_of_its_result"),
        ("robot.ik", "ik", "ik_vs_copy"),
        ("interpolate + IK", "interpolate_ik", "interpolate_ik_vs_copy"),
        ("the IK's tan and 3 arctan alone (numpy's least)", "ik_transcendentals", "ik_transcendentals_vs_copy"),
    ):
        table.add_row(label, f"{ms[key]:.1f}", f"{ratios[ratio]:.2f}", "the copy")
    if scipy["available"]:
        table.add_row(
            f"SciPy CubicHermiteSpline, x y z (max difference {scipy['max_difference_mm']:.1e} mm)",
            f"{ms['scipy_xyz']:.1f}",
            "",
            "",
        )
        table.add_row(
            "catmull_rom, the same x y z",
            f"{ms['catmull_rom_xyz']:.1f}",
            f"{ratios['catmull_rom_vs_scipy']:.2f}",
            "SciPy",
        )
    console.print(table)

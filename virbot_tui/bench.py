"""The paper's performance grid (control points × granularity), side by side with reference libraries.

Run ``virbot bench`` (or ``python -m virbot_tui.bench``); ``--quick`` for a smaller grid, ``--json`` for figures
a script can read. Per case: T1 interpolates the whole path, T2 solves IK over it and validates it (statuses
and joint jumps), timing gives every sample its time (REFERENCE §7), T1+T2 is the two-pass planner end to end
(all three) and T3 the fused planner end to end. Beside T2 on the largest path: checking it for collisions
(REFERENCE §9) against the table and five boxes. Beside the time law: TOPP-RA's durations of the same path moves
under the same limits (see ``topp_reference``), and its time a grid point beside ours a sample.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass

import numpy as np

from .bench_report import render
from .cli.common import EXIT_USAGE, Parser, guarded, printing, stdout_closed
from .core import ER4PC, PlanParameters, TaughtPoint, catmull_rom, plan, plan_stream
from .core.collision import Obstacle, World
from .core.diagnostics import Span
from .core.ik import BLOCK_POSES
from .core.parallel import for_row_ranges
from .core.planning import joint_jumps
from .core.planning.timekeeping import Timekeeper
from .core.statements import Approach, GoSmooth, PointRef
from .demo import demo_path

GRID = (200, 400, 600, 800, 1000)
QUICK_GRID = (200, 1000)
# The paper's figures (Core 2 Duo 2.3 GHz, Java), in ms.
PAPER = {"T1 1000x1000": 7773.0, "T1+T2 800x1000": 6555.0, "T3 800x1000": 4925.0}
RTB_POSES = 2000
# A work cell around the arm, for the collision figure: five boxes on the table, near the benchmark's paths
# but not in their way, at several base angles and one behind the arm (mm).
BENCH_OBSTACLES = (
    Obstacle("feeder", (300.0, -400.0, 0.0), (400.0, -300.0, 100.0)),
    Obstacle("fixture", (450.0, -50.0, 0.0), (550.0, 50.0, 40.0)),
    Obstacle("bin", (200.0, 300.0, 0.0), (260.0, 400.0, 60.0)),
    Obstacle("post", (-400.0, 200.0, 0.0), (-300.0, 300.0, 150.0)),
    Obstacle("wall", (-100.0, -500.0, 0.0), (100.0, -450.0, 300.0)),
)


@dataclass
class Case:
    control_points: int
    granularity: int
    samples: int
    t1_ms: float
    t2_ms: float
    timing_ms: float
    t1_t2_ms: float
    t3_ms: float
    valid: bool


def reachable_control_points(n: int, seed: int = 2024) -> np.ndarray:
    """``(n, 5)`` reproducible random reachable poses: a random walk in joint space inside a safe box, as FK."""
    robot = ER4PC()
    rng = np.random.default_rng(seed)
    low, high = np.array([-120, 20, -110, -90, -180.0]), np.array([120, 100, -30, 0, 180.0])
    steps = rng.normal(0.0, [4.0, 2.0, 2.0, 3.0, 10.0], (n, 5))
    joints = np.empty((n, 5))
    joints[0] = (low + high) / 2
    for i in range(1, n):  # a walk reflected at the box's walls (n <= a few thousand)
        step = joints[i - 1] + steps[i]
        joints[i] = np.where(step < low, 2 * low - step, np.where(step > high, 2 * high - step, step))
    poses = robot.fk(joints)
    assert robot.ik(poses).ok.all()
    return poses


def program_for(poses: np.ndarray) -> tuple[list[GoSmooth], dict[str, TaughtPoint]]:
    """One ``GS FREE`` through all the poses, starting where the arm is told to be (no implicit move)."""
    names = [f"P{i + 1}" for i in range(len(poses))]
    points = {
        n: TaughtPoint(n, xyz=tuple(p[:3]), pitch=float(p[3]), roll=float(p[4]))
        for n, p in zip(names, poses, strict=True)
    }
    refs = tuple(PointRef(n, Span(1, 1, 2)) for n in names)
    return [GoSmooth(Approach.FREE, refs, Span(1, 1, 2))], points


def unwrapped_curve(poses: np.ndarray) -> np.ndarray:
    """``(n, 5)`` poses (mm, degrees) as catmull_rom's input: a copy with pitch and roll unwrapped."""
    curve = poses.copy()
    curve[:, 3:] = np.degrees(np.unwrap(np.radians(curve[:, 3:]), axis=0))
    return curve


def median_ms(work: Callable[[], object], runs: int) -> float:
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        work()
        times.append((time.perf_counter() - start) * 1e3)
    return statistics.median(times)


def timing_pass(samples, statements, points, params: PlanParameters, robot) -> Callable[[], None]:
    """The timing pass alone (the Timekeeper over a plan's ``samples``, planned from these), to be timed."""
    layout = plan_stream(statements, points, params).layout
    body = samples.view(1, len(samples))

    def timing() -> None:
        timekeeper = Timekeeper(layout, statements, robot)
        timekeeper.feed(body)
        timekeeper.take(body)

    return timing


def measure_case(poses: np.ndarray, g: int, runs: int) -> Case:
    robot = ER4PC()
    statements, points = program_for(poses)
    params = PlanParameters(granularity=g, max_joint_step=180.0)
    curve_input = unwrapped_curve(poses)
    path = catmull_rom(curve_input, g)

    def t2() -> None:
        sol = robot.ik(path)
        joint_jumps(sol.joints, robot.home_joints, params.max_joint_step)
        sol.ok.all()

    def t3() -> None:
        for _ in plan_stream(statements, points, PlanParameters(granularity=g, max_joint_step=180.0, strategy="fused")):
            pass

    result = plan(statements, points, params)
    timing = timing_pass(result.samples, statements, points, params, robot)

    # interleaved, so that the ratios between the columns hold on a shared machine
    ms = interleaved_medians(
        {
            "t1_ms": lambda: catmull_rom(curve_input, g),
            "t2_ms": t2,
            "timing_ms": timing,
            "t1_t2_ms": lambda: plan(statements, points, params),
            "t3_ms": t3,
        },
        runs,
    )
    return Case(
        control_points=len(poses),
        granularity=g,
        samples=len(path),
        **ms,
        valid=bool(result.samples.status[1:].max() == 0),
    )


def interleaved_medians(cases: dict[str, Callable[[], object]], runs: int) -> dict[str, float]:
    """Median ms of each case over ``runs`` rounds that run every case once in turn, so that the machine's
    load changes every case alike and their ratios hold (the machine is shared and noisy)."""
    times: dict[str, list[float]] = {name: [] for name in cases}
    for _ in range(runs):
        for name, work in cases.items():
            start = time.perf_counter()
            work()
            times[name].append((time.perf_counter() - start) * 1e3)
    return {name: statistics.median(values) for name, values in times.items()}


def public_api(poses: np.ndarray, g: int, runs: int) -> dict:
    """The public API on a long path, beside copying its results and beside SciPy's spline on the same curve.

    Interpolate + IK is ``robot.ik(catmull_rom(curve, g))``; copying its results copies the poses and every
    array of the solution, the least any code that makes them must write. Beside them, the least the IK
    must compute with numpy: its transcendental functions alone. SciPy's ``CubicHermiteSpline``
    with the tangents T·(p(i+1) − p(i−1)), T = 0.5 and the ends repeated, is the same curve as ours.
    """
    robot = ER4PC()
    curve = unwrapped_curve(poses)
    positions = np.ascontiguousarray(curve[:, :3])
    path = catmull_rom(curve, g)
    solution = robot.ik(path)
    results = (path, solution.joints, solution.code, solution.reach_distance, solution.limit_joint, solution.too_close)
    cases: dict[str, Callable[[], object]] = {
        "copy_results": lambda: [a.copy() for a in results],
        "catmull_rom": lambda: catmull_rom(curve, g),
        "ik": lambda: robot.ik(path),
        "interpolate_ik": lambda: robot.ik(catmull_rom(curve, g)),
        "catmull_rom_xyz": lambda: catmull_rom(positions, g),
        "ik_transcendentals": _transcendentals_of(path),
    }
    report: dict = {"samples": len(path), "runs": runs}
    scipy: dict = {"available": False, "reason": "scipy is not installed (pip install -e '.[bench]')"}
    try:
        from scipy.interpolate import CubicHermiteSpline
    except ImportError:
        CubicHermiteSpline = None  # noqa: N806 - the class, when SciPy is there
    if CubicHermiteSpline is not None:
        padded = np.concatenate([positions[:1], positions, positions[-1:]])
        tangents = 0.5 * (padded[2:] - padded[:-2])
        knots = np.arange(len(positions), dtype=float)
        u = np.arange((len(positions) - 1) * g + 1) / g
        cases["scipy_xyz"] = lambda: CubicHermiteSpline(knots, positions, tangents)(u)
        difference = float(np.abs(cases["scipy_xyz"]() - catmull_rom(positions, g)).max())
        assert difference < 1e-9, f"SciPy's curve differs from ours by {difference} mm"
        scipy = {"available": True, "max_difference_mm": difference}
    ms = interleaved_medians(cases, runs)
    report["median_ms"] = ms
    report["ratios"] = {
        "interpolate_ik_vs_copy": ms["interpolate_ik"] / ms["copy_results"],
        "ik_vs_copy": ms["ik"] / ms["copy_results"],
        "catmull_rom_vs_copy_of_its_result": ms["catmull_rom"] / ms["copy_results"],
        "ik_transcendentals_vs_copy": ms["ik_transcendentals"] / ms["copy_results"],
    }
    if scipy["available"]:
        report["ratios"]["catmull_rom_vs_scipy"] = ms["catmull_rom_xyz"] / ms["scipy_xyz"]
        scipy.update(samples=len(path), ours_ms=ms["catmull_rom_xyz"], scipy_ms=ms["scipy_xyz"])
        scipy["speedup"] = scipy["scipy_ms"] / scipy["ours_ms"]
    report["scipy"] = scipy
    return report


def _transcendentals_of(path: np.ndarray) -> Callable[[], None]:
    """The least of the IK's work on ``(N, 5)`` poses: its transcendental functions alone, numpy's float64 tan
    of each half pitch and three arctangents (the base, upper arm and forearm directions), a block at a time
    on every core as the IK runs them, on arguments made beforehand."""
    x, y, z, pitch = (np.ascontiguousarray(path[:, k]) for k in range(4))
    with np.errstate(divide="ignore", invalid="ignore"):
        arguments = (np.radians(pitch) / 2, y / x, z / x, (z - y) / x)
    out = np.empty(len(path))

    def block(a: int, b: int) -> None:
        for function, values in zip((np.tan, np.arctan, np.arctan, np.arctan), arguments, strict=True):
            function(values[a:b], out=out[a:b])

    return lambda: for_row_ranges(len(path), block, block_rows=BLOCK_POSES)


BUNDLED = ("demo.toml", "mixed.toml", "pick_place.toml", "deburr.toml")


def toppra_comparison(generated: tuple[int, int], runs: int) -> dict:
    """Our durations over TOPP-RA's, move by move, for the bundled programs and a generated GS FREE of
    ``generated`` (control points, granularity); our timing pass a sample (the Timekeeper over the generated
    plan, median of ``runs``) beside TOPP-RA's seconds a grid point."""
    try:
        import toppra  # noqa: F401 - only whether it is there
    except ImportError:
        from .topp_reference import MISSING

        return {"available": False, "reason": MISSING}
    from .core.check import check_file, plan_parameters
    from .topp_reference import compare, logs_quiet

    logs_quiet()
    rows = []
    for name in BUNDLED:
        checked = check_file(demo_path().parent / name)
        workspace = checked.workspace
        moves = compare(
            checked.plan, checked.statements, workspace.points, plan_parameters(workspace), workspace.robot()
        )
        rows.append((name, moves))
    robot = ER4PC()
    statements, points = program_for(reachable_control_points(generated[0]))
    params = PlanParameters(granularity=generated[1], max_joint_step=180.0)
    result = plan(statements, points, params, robot)
    rows.append((f"GS FREE {generated[0]} × {generated[1]}", compare(result, statements, points, params, robot)))
    timing = timing_pass(result.samples, statements, points, params, robot)
    ours_us = median_ms(timing, runs) * 1e3 / len(result.samples)
    programs = []
    for name, moves in rows:
        ratios = [m.ratio for m in moves]
        programs.append(
            {
                "program": name,
                "moves": len(moves),
                "samples": sum(m.samples for m in moves),
                "ours_s": sum(m.ours for m in moves),
                "toppra_s": sum(m.theirs for m in moves),
                "ratio": sum(m.ours for m in moves) / sum(m.theirs for m in moves),
                "worst_move_ratio": max(ratios),
                "best_move_ratio": min(ratios),
                "toppra_us_per_grid_point": 1e6 * sum(m.seconds for m in moves) / sum(m.grid_points for m in moves),
            }
        )
    theirs_us = programs[-1]["toppra_us_per_grid_point"]
    return {
        "available": True,
        "programs": programs,
        "ours_us_per_sample": ours_us,
        "speedup": theirs_us / ours_us,
    }


def collision_comparison(poses: np.ndarray, g: int, runs: int) -> dict:
    """Checking a long path for collisions (the three link capsules and the base column against the table and
    BENCH_OBSTACLES) beside solving the same path's IK, each as the planner runs it (``contacts_trusted`` and
    ``solve_trusted``, on the samples' columns, each contiguous), in interleaved runs."""
    robot = ER4PC()
    curve = unwrapped_curve(poses)
    path = np.asfortranarray(catmull_rom(curve, g))
    joints = np.empty((5, len(path))).T
    seed = float(robot.home_joints[0])
    robot.solve_trusted(path, True, seed, joints)
    world = World(BENCH_OBSTACLES)
    ms = interleaved_medians(
        {
            "ik": lambda: robot.solve_trusted(path, True, seed, joints),
            "collision": lambda: world.contacts_trusted(robot, joints, path),
        },
        runs,
    )
    return {
        "samples": len(path),
        "boxes": len(BENCH_OBSTACLES),
        "samples_in_collision": len(world.contacts_trusted(robot, joints, path)),
        "runs": runs,
        "ik_ms": ms["ik"],
        "collision_ms": ms["collision"],
        "collision_vs_ik": ms["collision"] / ms["ik"],
    }


def rtb_comparison(poses: np.ndarray, g: int) -> dict:
    """Robotics Toolbox's numerical ik_LM (seeded with the previous solution) against our analytic IK."""
    try:
        import roboticstoolbox as rtb
    except ImportError:
        return {
            "available": False,
            "reason": "roboticstoolbox-python is not installed (pip install -e '.[bench]')",
        }
    robot = ER4PC()
    path = catmull_rom(poses[: max(4, RTB_POSES // g + 2)], g)[:RTB_POSES]
    reference = rtb.DHRobot(
        [
            rtb.RevoluteDH(
                d=row.d / 1000,
                a=row.a / 1000,
                alpha=np.radians(row.alpha),
                offset=np.radians(row.theta_offset),
                qlim=np.radians(limit),
            )
            for row, limit in zip(robot.dh, robot.limits, strict=True)
        ],
        name="ER-4PC",
    )
    ours = robot.ik(path)
    targets = [reference.fkine(np.radians(q)).A for q in ours.joints]
    q = np.radians(robot.ik(path[0]).joints[0])
    solved = 0
    start = time.perf_counter()
    for target in targets:  # the reference solves one pose at a time, each seeded with the last answer
        answer = reference.ik_LM(target, q0=q)
        if answer.success:
            solved += 1
            q = answer.q
    theirs_s = time.perf_counter() - start
    ours_ms = median_ms(lambda: robot.ik(path), 5)
    many = np.tile(path, (max(1, 1_000_000 // len(path)), 1))
    ours_per_pose_ns = median_ms(lambda: robot.ik(many), 5) * 1e6 / len(many)
    theirs_per_pose_ns = theirs_s * 1e9 / len(targets)
    return {
        "available": True,
        "poses": len(targets),
        "solved": solved,
        "ik_lm_per_pose_us": theirs_per_pose_ns / 1e3,
        "ours_per_pose_ns": ours_per_pose_ns,
        "ours_ms_for_the_same_poses": ours_ms,
        "speedup": theirs_per_pose_ns / ours_per_pose_ns,
    }


_MEMORY_PROBE = """
from virbot_tui.bench import reachable_control_points, program_for
from virbot_tui.core import PlanParameters, plan_stream

def high_water_kb():  # this process's own peak (ru_maxrss would count the parent's, from before exec)
    with open("/proc/self/status") as status:
        return next(int(line.split()[1]) for line in status if line.startswith("VmHWM:"))

statements, points = program_for(reachable_control_points(201))
before = high_water_kb()
samples = 0
params = PlanParameters(granularity=100_000, max_joint_step=180.0, strategy="fused")
for chunk in plan_stream(statements, points, params):
    samples += len(chunk)
print(samples, before, high_water_kb())
"""


def fused_memory() -> dict:
    """Peak resident memory of a process that streams a 20 M-sample path with the fused strategy."""
    start = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", _MEMORY_PROBE], capture_output=True, text=True, check=True)
    samples, before_kb, peak_kb = (int(v) for v in out.stdout.split())
    return {
        "samples": samples,
        "peak_rss_mb": peak_kb / 1024,
        "rss_before_planning_mb": before_kb / 1024,
        "seconds": time.perf_counter() - start,
    }


def machine() -> dict:
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(), "numpy": np.__version__}


def run(
    grid: tuple[int, ...], progress: Callable[[int, int], None] | None, *, memory: bool = True, runs: int = 5
) -> dict:
    all_poses = reachable_control_points(max(grid))
    cases = []
    total = len(grid) ** 2
    for n in grid:
        for g in grid:
            cases.append(measure_case(all_poses[:n], g, runs))
            if progress:
                progress(len(cases), total)
    largest = all_poses[: max(grid)]
    report = {
        "machine": machine(),
        "runs_per_case": runs,
        "cases": [asdict(c) for c in cases],
        "paper_ms": PAPER,
        "public_api": public_api(largest, max(grid), max(runs, 9)),
        "collision": collision_comparison(largest, max(grid), max(runs, 9)),
        "rtb": rtb_comparison(largest, max(grid)),
        "toppra": toppra_comparison((40, 50) if max(grid) < 1000 else (200, 100), max(runs, 9)),
    }
    report["scipy"] = report["public_api"].pop("scipy")
    if memory:
        report["fused_memory"] = fused_memory()
    return report


def _sizes(text: str) -> tuple[int, ...]:
    try:
        sizes = tuple(int(part) for part in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"sizes must be whole numbers separated by commas, got {text!r}") from None
    if not sizes or min(sizes) < 4 or max(sizes) > 100_000:
        raise argparse.ArgumentTypeError(f"each size must be from 4 to 100000, got {text!r}")
    return sizes


def main(argv: list[str] | None = None) -> int:
    parser = Parser(prog="virbot bench", description=__doc__.splitlines()[0])
    parser.add_argument(
        "--quick",
        action="store_true",
        help="a 2×2 grid (200 and 1000) instead of the paper's 5×5, without the memory probe",
    )
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    parser.add_argument(
        "--sizes",
        type=_sizes,
        metavar="N,N,…",
        help="control point counts and granularities of the grid, without the memory probe (default: the "
        "paper's 200 … 1000)",
    )
    args = parser.parse_args(argv)
    if stdout_closed():  # the figures would go nowhere: refused before minutes of measuring
        return EXIT_USAGE
    grid = args.sizes or (QUICK_GRID if args.quick else GRID)
    memory = not (args.quick or args.sizes)
    if args.json:
        report = run(grid, None, memory=memory)
        with printing():  # a stdout that refuses the figures (a full disk) is one line, as in every command
            print(json.dumps(report, indent=2))
        return 0
    from rich.progress import Progress

    with printing():
        with Progress(transient=True) as bar:
            task = bar.add_task("measuring", total=len(grid) ** 2)
            report = run(grid, lambda done, total: bar.update(task, completed=done), memory=memory)
        render(report)
    return 0


if __name__ == "__main__":
    sys.exit(guarded(lambda: main(sys.argv[1:]), sys.argv[1:]))

"""The braille projection plot: packing, rasterising, scale, layers and layout."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
from conftest import REPOSITORY
from rich.text import Text

from virbot_tui.core.plot import (
    BRAILLE_BASE,
    CONTROL_POINT_GLYPH,
    MAX_HEIGHT,
    MAX_WIDTH,
    MIN_HEIGHT,
    NOT_OK_STYLE,
    OK_STYLE,
    TCP_GLYPH,
    TCP_STYLE,
    VIEWS,
    Scene,
    StillViews,
    braille_cells,
    ghost_strokes,
    gripper_jaws,
    legend,
    rasterise_polyline,
    render_segments,
    render_view,
    render_views,
    scene_bounds,
)

# (column, row) within a cell -> the bit Unicode gives that dot
DOT_BITS = {
    (0, 0): 0x01,
    (0, 1): 0x02,
    (0, 2): 0x04,
    (1, 0): 0x08,
    (1, 1): 0x10,
    (1, 2): 0x20,
    (0, 3): 0x40,
    (1, 3): 0x80,
}


def lines_of(text: Text) -> list[str]:
    return text.plain.split("\n")


def dots_of(text: Text) -> np.ndarray:
    """(4 * lines, 2 * width) bool: the braille dots of a rendered text, wherever they are."""
    lines = lines_of(text)
    dots = np.zeros((4 * len(lines), 2 * max(len(line) for line in lines)), dtype=bool)
    for row, line in enumerate(lines):
        for col, char in enumerate(line):
            bits = ord(char) - BRAILLE_BASE
            if 0 < bits <= 0xFF:
                for (dx, dy), bit in DOT_BITS.items():
                    dots[4 * row + dy, 2 * col + dx] = bool(bits & bit)
    return dots


def style_at(text: Text, index: int) -> str | None:
    styles = [span.style for span in text.spans if span.start <= index < span.end]
    return str(styles[-1]) if styles else None


def assert_no_gaps(pixels: np.ndarray) -> None:
    """Set pixels form one 8-connected run: every row between the ends is hit, neighbours touch."""
    rows = np.flatnonzero(pixels.any(axis=1))
    assert np.array_equal(rows, np.arange(rows[0], rows[-1] + 1))
    spans = [np.flatnonzero(pixels[row]) for row in rows]
    for upper, lower in zip(spans, spans[1:], strict=False):
        assert lower.min() <= upper.max() + 1 and upper.min() <= lower.max() + 1


def square_scene(side_mm: float = 100.0) -> Scene:
    corners = np.array([[0, 0, 0], [side_mm, 0, 0], [side_mm, side_mm, 0], [0, side_mm, 0], [0, 0, 0]], float)
    return Scene(path=corners)


@pytest.mark.parametrize(("dot", "bit"), DOT_BITS.items())
def test_a_single_dot_packs_to_its_braille_code_point(dot: tuple[int, int], bit: int) -> None:
    pixels = np.zeros((4, 2), dtype=bool)
    col, row = dot
    pixels[row, col] = True
    assert chr(BRAILLE_BASE + braille_cells(pixels)[0, 0]) == chr(0x2800 + bit)


def test_a_full_cell_packs_to_the_full_braille_block_and_an_empty_one_to_zero() -> None:
    assert braille_cells(np.ones((4, 2), dtype=bool))[0, 0] == 0xFF
    assert braille_cells(np.zeros((4, 2), dtype=bool))[0, 0] == 0


def test_each_2x4_block_packs_into_its_own_cell() -> None:
    pixels = np.zeros((8, 6), dtype=bool)
    pixels[5, 3] = True  # cell row 1, cell column 1, dot (1, 1)
    cells = braille_cells(pixels)
    assert cells.shape == (2, 3)
    assert cells[1, 1] == 0x10
    assert np.count_nonzero(cells) == 1


def test_a_horizontal_line_from_left_to_right_fills_its_pixel_row() -> None:
    pixels = rasterise_polyline(np.array([[0.0, 5.5], [40.0, 5.5]]), 40, 12)
    assert pixels[5].all()
    assert np.count_nonzero(pixels) == 40


def test_a_long_diagonal_segment_is_drawn_without_gaps() -> None:
    pixels = rasterise_polyline(np.array([[0.5, 0.5], [199.5, 63.5]]), 200, 64)
    assert pixels.any(axis=0).all()  # every column crossed
    assert pixels[0, 0] and pixels[63, 199]
    assert_no_gaps(pixels)


def test_a_segment_reaching_outside_the_grid_is_clipped_at_the_edge() -> None:
    pixels = rasterise_polyline(np.array([[-50.0, 5.5], [50.0, 5.5], [50.0, 500.0]]), 20, 12)
    assert pixels[5].all()
    assert np.count_nonzero(pixels) == 20


def test_a_segment_crossing_the_grid_with_both_ends_outside_is_drawn_inside() -> None:
    pixels = rasterise_polyline(np.array([[-10.0, -10.0], [30.0, 30.0]]), 20, 20)
    assert np.array_equal(pixels, np.eye(20, dtype=bool))


def test_a_polyline_of_many_long_segments_has_no_gaps_anywhere() -> None:
    count = 200_001  # long enough to be drawn in several pieces
    points = np.stack([2.0 * np.arange(count) + 0.5, np.full(count, 0.5)], axis=1)
    pixels = rasterise_polyline(points, 2 * count - 1, 1)
    assert pixels.all()


def test_nan_samples_break_the_line_and_are_skipped() -> None:
    points = np.array([[0.5, 0.5], [10.5, 0.5], [np.nan, np.nan], [10.5, 10.5]])
    pixels = rasterise_polyline(points, 12, 12)
    assert pixels[0, :11].all()
    assert pixels[10, 10]
    assert not pixels[1:10, 10].any()
    assert np.count_nonzero(pixels) == 12


def test_a_million_sample_diagonal_renders_every_pixel_it_crosses() -> None:
    along = np.linspace(0.0, 1.0, 1_000_000)
    path = np.stack([500 * along, 500 * along, np.zeros_like(along)], axis=1)
    text = render_view(Scene(path=path), "top", 60, 30)
    assert len(lines_of(text)) == 30
    dots = dots_of(text)
    assert np.count_nonzero(dots) > 50
    assert_no_gaps(dots)


@pytest.mark.parametrize("view", VIEWS)
@pytest.mark.parametrize(("width", "height"), [(10, 4), (37, 11), (120, 40)])
def test_every_line_has_the_requested_width_and_there_are_height_lines(view: str, width: int, height: int) -> None:
    scene = square_scene()
    text = render_view(scene, view, width, height)
    assert [len(line) for line in lines_of(text)] == [width] * height
    assert [line.cell_len for line in text.split("\n", allow_blank=True)] == [width] * height


@pytest.mark.parametrize("stacked", [False, True])
def test_several_views_fill_exactly_the_requested_size(stacked: bool) -> None:
    text = render_views(square_scene(), "all", 121, 40, stacked=stacked)
    assert [len(line) for line in lines_of(text)] == [121] * 40


def test_one_mm_is_the_same_number_of_dots_across_and_up() -> None:
    dots = dots_of(render_view(square_scene(100.0), "top", 90, 20))
    rows, cols = np.flatnonzero(dots.any(axis=1)), np.flatnonzero(dots.any(axis=0))
    assert abs((cols[-1] - cols[0]) - (rows[-1] - rows[0])) <= 1


def test_a_rectangle_keeps_its_proportions_in_a_tall_view() -> None:
    corners = np.array([[0, 0, 0], [200, 0, 0], [200, 0, 100], [0, 0, 100], [0, 0, 0]], float)
    dots = dots_of(render_view(Scene(path=corners), "front", 30, 40))
    rows, cols = np.flatnonzero(dots.any(axis=1)), np.flatnonzero(dots.any(axis=0))
    assert abs((cols[-1] - cols[0]) - 2 * (rows[-1] - rows[0])) <= 2


def test_an_unreachable_control_point_is_red_and_a_reachable_one_green() -> None:
    scene = Scene(
        path=np.array([[0, 0, 0], [300, 0, 0]], float),
        control_points=np.array([[0, 0, 0], [300, 0, 0]], float),
        control_ok=np.array([True, False]),
    )
    text = render_view(scene, "top", 40, 8)
    markers = [i for i, char in enumerate(text.plain) if char == CONTROL_POINT_GLYPH]
    left, right = markers  # both on the row of y = 0, so text order is left to right
    assert style_at(text, left) == OK_STYLE
    assert style_at(text, right) == NOT_OK_STYLE


def test_a_control_point_name_is_written_next_to_its_marker() -> None:
    scene = Scene(control_points=np.array([[0, 0, 0], [100, 50, 0]], float), labels=["P1", "Pick"])
    text = render_view(scene, "top", 50, 12)
    assert f"{CONTROL_POINT_GLYPH}P1" in text.plain
    assert f"{CONTROL_POINT_GLYPH}Pick" in text.plain


def test_a_name_with_no_room_right_of_its_marker_is_written_left_of_it() -> None:
    # P4 lands in the side view's last columns, as it does in the app at 120×40
    scene = Scene(control_points=np.array([[380, -120, 300], [420, 120, 300]], float), labels=["P1", "P4"])
    for width in range(30, 60):
        side = "\n".join(lines_of(render_view(scene, "side", width, 12)))
        assert f"{CONTROL_POINT_GLYPH}P1" in side
        assert f"{CONTROL_POINT_GLYPH}P4" in side or f"P4{CONTROL_POINT_GLYPH}" in side


def test_a_point_drawn_twice_in_one_place_is_named_once() -> None:
    # the Control Points list and the program both have P1 and P5 (the bundled demo): one marker each, so one name
    poses = np.array([[300, -220, 120], [300, 220, 120]], float)
    scene = Scene(control_points=np.concatenate([poses, poses]), labels=["P1", "P5", "P1", "P5"])
    for width in range(30, 60):
        top = "\n".join(lines_of(render_view(scene, "top", width, 14)))
        assert top.count("P1") == 1 and top.count("P5") == 1, top


def test_an_axis_keeps_two_labelled_ticks_when_a_box_widens_the_view() -> None:
    # the bundled demo's bead with a box added over P3 (o in the Preview pane): the top view grows to ~500 mm
    scene = Scene(
        control_points=np.array([[300, -220, 120], [400, 0, 160], [300, 220, 120]], float),
        obstacles=[((350, -50, 100), (450, 50, 200))],
    )
    for width in range(30, 60):
        for height in (12, 14, 18):
            axis, labels = lines_of(render_view(scene, "top", width, height))[-2:]
            assert axis.count("┬") >= 2, (width, height, axis)
            assert len([word for word in labels.split() if word.lstrip("-").isdigit()]) >= 2, (width, labels)


def test_the_axis_name_never_takes_the_place_of_the_last_tick_label() -> None:
    scene = Scene(control_points=np.array([[380, -120, 300], [420, 120, 300]], float))
    for width in range(30, 60):  # every scale the views take as the pane or the arm changes them
        axis, labels = lines_of(render_view(scene, "side", width, 12))[-2:]
        ticks = [index for index, char in enumerate(axis) if char == "┬"]
        # every tick has its label, unless the labels are too close to tell apart (then every other one)
        shown = [index for index in ticks if labels[index].strip()]
        assert shown[-1] == ticks[-1] or len(shown) * 2 >= len(ticks)
        assert labels[ticks[-1] - 1 : ticks[-1] + 2].strip(" -").isdigit()
        assert "y mm" in labels or len(labels.strip()) + 5 > width


def test_the_tcp_marker_is_drawn_over_the_path() -> None:
    path = np.array([[0, 0, 0], [100, 100, 0]], float)
    text = render_view(Scene(path=path, tcp=np.array([50.0, 50.0, 0.0])), "top", 40, 12)
    assert text.plain.count(TCP_GLYPH) == 1
    assert style_at(text, text.plain.index(TCP_GLYPH)) == TCP_STYLE


def test_the_arm_and_ghost_grippers_take_their_own_colours() -> None:
    arm = np.array([[0, 0, 0], [0, 0, 349], [200, 0, 349]], float)
    ghosts = ghost_strokes(np.array([[200.0, 0.0, 100.0, -90.0, 0.0]]), length_mm=100.0)
    text = render_view(Scene(arm=arm, ghosts=ghosts), "front", 40, 16)
    styles = {str(span.style) for span in text.spans if text.plain[span.start : span.end].strip()}
    assert {"yellow", "magenta"} <= styles


def test_title_and_axis_names_are_in_mm() -> None:
    lines = lines_of(render_view(square_scene(), "top", 50, 12))
    assert "top (x–y)" in lines[0] and "y mm" in lines[0]
    assert lines[-1].rstrip().endswith("x mm")
    assert "100" in lines[-1]  # a tick label
    assert lines[-2].lstrip().startswith("└")


def test_explicit_bounds_keep_the_axes_still_while_the_arm_moves() -> None:
    path = np.array([[0, 0, 0], [400, 200, 300]], float)
    reaching = Scene(path=path, arm=np.array([[0, 0, 0], [0, 0, 349], [700, 0, 349]], float))
    folded = Scene(path=path, arm=np.array([[0, 0, 0], [0, 0, 349], [100, 0, 400]], float))
    bounds = scene_bounds(reaching)

    def frame(scene: Scene, given: np.ndarray | None) -> list[str]:
        lines = lines_of(render_view(scene, "front", 60, 16, bounds=given))
        return [line[:5] for line in lines] + lines[-2:]  # the gutter and the bottom axis

    assert frame(reaching, bounds) == frame(folded, bounds)
    assert frame(reaching, None) != frame(folded, None)


def test_still_views_draw_each_arm_over_the_same_still_scene_as_a_whole_render_does() -> None:
    still_scene = Scene(
        path=np.array([[0, 0, 0], [400, 200, 300], [300, -100, 100]], float),
        control_points=np.array([[0, 0, 0], [400, 200, 300]], float),
        labels=["A", "B"],
        obstacles=np.array([[[100, -50, 0], [200, 50, 80]]], float),
        table=True,
    )
    arms = [np.array([[0, 0, 0], [0, 0, 349], [x, 0, 349]], float) for x in (700.0, 100.0, -300.0)]
    bounds = scene_bounds(Scene(path=np.concatenate([still_scene.path, *arms])))
    still = StillViews(still_scene, "all", 120, 20, bounds=bounds)
    for arm in arms * 2:  # each frame draws over the still layers, not over the frame before
        whole = render_views(Scene(**{**vars(still_scene), "arm": arm, "tcp": arm[-1]}), "all", 120, 20, bounds)
        assert still.render(arm, arm[-1]) == whole


def test_a_label_stays_put_while_the_arm_passes_over_it() -> None:
    scene = Scene(control_points=np.array([[0, 0, 0], [100, 50, 0]], float), labels=["P1", "Pick"])
    bounds = scene_bounds(scene)
    still = StillViews(scene, "top", 50, 12, bounds=bounds)
    through_the_label = np.array([[-50, 50, 0], [300, 50, 0]], float)
    for arm in (None, through_the_label):
        plain = still.render(arm).plain
        assert f"{CONTROL_POINT_GLYPH}Pick" in plain and f"{CONTROL_POINT_GLYPH}P1" in plain


def test_nan_in_every_layer_renders_without_crashing() -> None:
    nan3 = np.full(3, np.nan)
    scene = Scene(
        path=np.array([[0, 0, 0], nan3, [100, 100, 100]]),
        control_points=np.array([nan3, [100, 100, 100]]),
        control_ok=np.array([False, True]),
        arm=np.array([[0, 0, 0], nan3]),
        ghosts=np.full((1, 2, 3), np.nan),
        tcp=nan3,
        labels=["A", "B"],
    )
    text = render_views(scene, "all", 100, 12)
    assert len(lines_of(text)) == 12
    assert text.plain.count(CONTROL_POINT_GLYPH) == 3  # the finite one, in each view


@pytest.mark.parametrize(
    "scene", [Scene(), Scene(path=np.full((5, 3), np.nan)), Scene(path=np.array([[1.0, 2.0, 3.0]]))]
)
def test_empty_and_degenerate_scenes_render_at_the_requested_size(scene: Scene) -> None:
    assert [len(line) for line in lines_of(render_view(scene, "side", 30, 8))] == [30] * 8


def test_scene_bounds_hold_every_layer_with_padding() -> None:
    scene = Scene(
        path=np.array([[0, 0, 0], [100, 0, 0]], float),
        arm=np.array([[0, 0, 0], [0, 0, 400]], float),
        tcp=np.array([0.0, -50.0, 0.0]),
    )
    low, high = scene_bounds(scene)
    assert (low < [0, -50, 0]).all() and (high > [100, 0, 400]).all()


def test_a_gripper_pointing_down_is_a_vertical_stroke_above_the_tcp() -> None:
    strokes = ghost_strokes(np.array([[300.0, 0.0, 100.0, -90.0, 0.0]]), length_mm=40.0)
    np.testing.assert_allclose(strokes[0], [[300, 0, 140], [300, 0, 100]], atol=1e-9)


def test_a_horizontal_gripper_points_away_from_the_base() -> None:
    strokes = ghost_strokes(np.array([[0.0, 200.0, 50.0, 0.0, 0.0]]), length_mm=40.0)
    np.testing.assert_allclose(strokes[0], [[0, 160, 50], [0, 200, 50]], atol=1e-9)


def test_an_unknown_view_raises_value_error_naming_it() -> None:
    with pytest.raises(ValueError, match="'diagonal'"):
        render_view(square_scene(), "diagonal", 40, 10)
    with pytest.raises(ValueError, match="'diagonal'"):
        render_views(square_scene(), ["top", "diagonal"], 80, 10)


@pytest.mark.parametrize(("width", "height", "argument"), [(9, 10, "width"), (40, 3, "height")])
def test_a_too_small_view_raises_value_error_naming_the_argument(width: int, height: int, argument: str) -> None:
    with pytest.raises(ValueError, match=f"{argument} .* got {min(width, height)}"):
        render_view(square_scene(), "top", width, height)


def test_bad_bounds_and_shapes_raise_value_error() -> None:
    with pytest.raises(ValueError, match="bounds"):
        render_view(square_scene(), "top", 40, 10, bounds=np.zeros((2, 2)))
    with pytest.raises(ValueError, match="path"):
        Scene(path=np.zeros((4, 2)))
    with pytest.raises(ValueError, match="ghosts"):
        Scene(ghosts=np.zeros((2, 6)))
    with pytest.raises(ValueError, match="control_ok"):
        Scene(control_points=np.zeros((2, 3)), control_ok=[True])


def test_the_plot_module_does_not_import_textual() -> None:
    code = "import virbot_tui.core.plot, sys; assert not any(m.startswith('textual') for m in sys.modules)"
    result = subprocess.run([sys.executable, "-c", code], cwd=REPOSITORY, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


# -- size limits and the cost of a line (issue 10 #8) ---------------------------------------------------------


def plot_command(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    environment = {k: v for k, v in os.environ.items() if k not in ("FORCE_COLOR", "NO_COLOR", "COLUMNS")}
    environment.update(PYTHONPATH=str(REPOSITORY), **(env or {}))
    return subprocess.run(
        [sys.executable, "-m", "virbot_tui", "plot", str(REPOSITORY / "programs" / "demo.toml"), *args],
        capture_output=True,
        text=True,
        env=environment,
        timeout=120,
    )


@pytest.mark.parametrize(
    ("args", "complaint"),
    [
        (
            ["--width", "9223372036854775808"],
            f"--width 9223372036854775808 is too wide: give --width {MAX_WIDTH} or less",
        ),
        (["--width", str(MAX_WIDTH + 1)], "too wide"),
        (
            ["--height", str(MAX_HEIGHT + 1)],
            f"--height {MAX_HEIGHT + 1} is too high: give --height {MAX_HEIGHT} or less",
        ),
        (["--height", "3"], f"--height 3 is too low for a view: give --height {MIN_HEIGHT} or more"),
        (["--width", "9" * 5000], "a positive whole number, got one of 5000 digits"),
    ],
)
def test_a_plot_size_beyond_the_limits_is_refused_with_exit_2(args: list[str], complaint: str) -> None:
    result = plot_command(*args)
    assert result.returncode == 2, result.stderr
    assert complaint in result.stderr and "internal error" not in result.stderr
    assert len(result.stderr) < 500 and result.stdout == ""


def test_the_largest_plot_is_drawn_at_exactly_its_size_and_a_wider_terminal_gets_it() -> None:
    result = plot_command("--width", str(MAX_WIDTH), "--height", str(MAX_HEIGHT))
    assert result.returncode == 0, result.stderr
    *drawing, key = result.stdout.splitlines()  # the views, then the key to their marks under them
    assert [len(line) for line in drawing] == [MAX_WIDTH] * MAX_HEIGHT
    assert key.startswith("● reachable") and len(key) <= MAX_WIDTH
    wide = plot_command("--height", "20", env={"COLUMNS": "100000"})
    assert wide.returncode == 0 and {len(line) for line in wide.stdout.splitlines()[:-1]} == {MAX_WIDTH}


def test_the_plot_help_states_the_limits() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "virbot_tui", "plot", "--help"],
        capture_output=True,
        text=True,
        env={**os.environ, "PYTHONPATH": str(REPOSITORY)},
    )
    assert f"at most {MAX_WIDTH}" in result.stdout and f"{MIN_HEIGHT} … {MAX_HEIGHT}" in result.stdout


@pytest.mark.parametrize(
    ("width", "height", "words"),
    [
        (MAX_WIDTH + 1, 10, ["width", "at most"]),
        (40, MAX_HEIGHT + 1, ["height", "at most"]),
        (40.0, 10, ["width", "whole number"]),
        (True, 10, ["width", "whole number"]),
    ],
)
def test_render_refuses_sizes_beyond_the_limits(width: object, height: object, words: list[str]) -> None:
    for render in (render_view, render_views):
        with pytest.raises(ValueError) as info:
            render(square_scene(), "top", width, height)
        assert all(word in str(info.value) for word in words)


@pytest.mark.parametrize("views", ["all", "front"])
def test_segments_print_exactly_the_text_of_the_views(views: str) -> None:
    scene = Scene(
        path=np.array([[0, 0, 0], [100, 50, 80], [200, 0, 40]], float),
        control_points=np.array([[0, 0, 0], [200, 0, 40]], float),
        control_ok=np.array([True, False]),
        labels=["A", "B"],
        tcp=np.array([100.0, 50.0, 80.0]),
    )
    text = render_views(scene, views, 120, 30)
    segments = render_segments(scene, views, 120, 30)
    assert "".join(segment.text for segment in segments) == text.plain + "\n"
    position = 0
    for segment in segments:
        for offset, character in enumerate(segment.text):
            if character.strip():
                assert style_at(text, position + offset) == (str(segment.style) if segment.style else None)
        position += len(segment.text)


def test_the_key_names_only_the_marks_a_scene_has_and_fits_its_width() -> None:
    path = np.array([[0.0, 0.0, 0.0], [100.0, 0.0, 0.0]])
    some_bad = Scene(path=path, control_points=path, control_ok=[True, False], tcp=path[1])
    assert legend(some_bad).plain == "● reachable  ● not reachable  ◆ TCP  ⠤ path"
    assert legend(Scene(path=path[:1])).plain == ""  # one sample draws no path, and there is nothing else
    assert legend(some_bad, width=20).plain == "● reachable  ◆ TCP"  # what does not fit is left out


def test_the_key_takes_more_lines_when_it_is_given_them_and_says_if_the_gripper_is_open() -> None:
    path = np.array([[0.0, 0.0, 0.0], [100.0, 0.0, 0.0]])
    arm = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 300.0], [200.0, 0.0, 300.0]])
    everything = Scene(
        path=path,
        control_points=path,
        control_ok=[True, False],
        tcp=path[1],
        arm=arm,
        gripper=False,
        table=True,
        ghosts=ghost_strokes(np.zeros((1, 5))),
        obstacles=[[[0, 0, 0], [1, 1, 1]]],
    )
    key = legend(everything, width=36, lines=3).plain.splitlines()
    assert len(key) == 3 and all(len(line) <= 36 for line in key)
    names = ("reachable", "not reachable", "TCP", "path", "ghosts", "arm", "gripper closed", "box", "table")
    assert all(name in " ".join(key) for name in names)
    assert "gripper" not in legend(Scene(arm=arm)).plain  # no run, no gripper state


def test_the_gripper_jaws_are_a_u_at_the_tcp_wider_open_than_closed() -> None:
    arm = np.array([[0.0, 0.0, 0.0], [300.0, 0.0, 300.0], [300.0, 0.0, 200.0]])  # pointing down
    for is_open, opening in ((True, 40.0), (False, 8.0)):
        jaws = gripper_jaws(arm, is_open)
        assert jaws.shape == (4, 3)
        assert np.allclose(jaws[[0, 3], 2], 200.0) and np.allclose(jaws[[1, 2], 2], 230.0)  # back from the TCP
        assert np.linalg.norm(jaws[0] - jaws[3]) == pytest.approx(opening)
        assert np.allclose(jaws[:, 0], 300.0)  # across the plane through the base axis


@pytest.mark.parametrize(("field", "count"), [("ghosts", "G"), ("obstacles", "B")])
def test_ghosts_and_obstacles_are_pairs_of_points_or_a_named_shape_error(field: str, count: str) -> None:
    empty = Scene(path=np.zeros((2, 3)), **{field: []})
    assert getattr(empty, field).shape == (0, 2, 3)
    with pytest.raises(ValueError, match=rf"{field} must have shape \({count}, 2, 3\) in mm, got \(4, 3\)"):
        Scene(path=np.zeros((2, 3)), **{field: np.zeros((4, 3))})

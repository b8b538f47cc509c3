"""The Joints view: five joint strips against time, exactly the size asked, a cursor where asked."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROBOT
from rich.console import Console

from virbot_tui.core import PlanParameters, TaughtPoint, plan
from virbot_tui.core.joints_plot import FAST_STYLE, MIN_JOINTS_HEIGHT, SPEED_STYLE, JointsPlot, render_joints
from virbot_tui.core.language import parse_program

POINTS = {
    "A": TaughtPoint("A", xyz=(100.0, -250.0, 400.0), pitch=-90.0),
    "B": TaughtPoint("B", xyz=(100.0, 250.0, 400.0), pitch=-90.0),
}


def samples():
    statements, _ = parse_program("SPEED 20;\nGP UP A;\nSPEED 100;\nGP UP B;\nWAIT 1;\nHOME;", known_points=POINTS)
    return plan(statements, POINTS, PlanParameters(granularity=200)).samples


def test_in_a_narrow_view_a_strip_title_leaves_out_whole_facts_never_half_a_number():
    kept = JointsPlot(samples(), ROBOT, 36, 32)
    for cursor in (None, 1.0):
        titles = [line.rstrip() for line in kept.render(cursor).plain.split("\n") if line.startswith("j")]
        assert titles[0] == ("j1 base  limits -155…+155°" if cursor is None else titles[0])
        assert all(title.endswith(("°", "%", "°/s")) for title in titles), titles
        assert cursor is None or all("  now " in title for title in titles)


@pytest.mark.parametrize(("width", "height"), [(30, MIN_JOINTS_HEIGHT), (120, 40)])
def test_the_joints_view_is_exactly_the_size_asked(width, height):
    text = render_joints(samples(), ROBOT, width, height)
    lines = text.plain.split("\n")
    assert len(lines) == height and {len(line) for line in lines} == {width}


def test_each_joint_strip_names_its_limits_and_peak_speed_and_the_base_peaks_at_its_maximum():
    lines = render_joints(samples(), ROBOT, 100, 32).plain.split("\n")
    titles = [line for line in lines if line.startswith("j")]
    assert len(titles) == 5
    assert "j1 base" in titles[0] and "limits -155…+155°" in titles[0] and "speed ≤ 100 % of 20.05°/s" in titles[0]
    assert "█" in lines[lines.index(titles[1]) - 1]  # the base's speed row reaches the top
    assert any(0x2801 <= ord(c) <= 0x28FF for c in "".join(lines))


def test_the_cursor_marks_one_column_and_the_values_at_that_time():
    s = samples()
    text = render_joints(s, ROBOT, 100, 32, cursor_t=float(s.t[-1]) / 2)
    assert "now " in text.plain
    marked = {span.start for span in text.spans if "reverse" in str(span.style).split()}
    line_starts = np.cumsum([0] + [len(line) + 1 for line in text.plain.split("\n")])
    columns = {start - line_starts[np.searchsorted(line_starts, start, side="right") - 1] for start in marked}
    assert len(marked) == 5 * (32 - 2) // 5 - 5 and len(columns) == 1  # every strip row but the titles


def test_a_size_too_small_is_refused_naming_the_argument():
    with pytest.raises(ValueError, match="height must be at least"):
        render_joints(samples(), ROBOT, 80, MIN_JOINTS_HEIGHT - 1)
    with pytest.raises(ValueError, match="width must be at least"):
        render_joints(samples(), ROBOT, 20, 30)


def test_a_kept_plot_draws_each_cursor_as_a_fresh_one_does_with_the_speeds_of_the_whole_path():
    s = samples()
    kept = JointsPlot(s, ROBOT, 100, 32)
    percent = 100.0 * np.abs(s.joint_velocities()) / np.array(ROBOT.max_joint_speed)
    for cursor_t in (None, 0.0, float(s.t[len(s) // 3]), float(s.t[-1]), 1e9):
        assert kept.render(cursor_t) == render_joints(s, ROBOT, 100, 32, cursor_t)
    move_end = int(np.flatnonzero(np.diff(s.statement))[1])
    for wanted in (1, len(s) // 3, move_end, move_end + 1, len(s) - 2):
        row = int(np.searchsorted(s.t, s.t[wanted], side="right")) - 1
        titles = [line for line in kept.render(float(s.t[wanted])).plain.split("\n") if line.startswith("j")]
        for j, title in enumerate(titles):
            assert title.split("  ")[1] == f"now {s.joints[row, j]:+.1f}° {percent[row, j]:.0f} %"


def test_the_speed_rows_are_coloured_in_whole_runs():
    text = render_joints(samples(), ROBOT, 100, 32)
    speed_rows = [span for span in text.spans if str(span.style) in (SPEED_STYLE, FAST_STYLE)]
    assert sum(span.end - span.start for span in speed_rows) == 5 * 99  # every cell of the five speed rows


def test_the_segments_of_a_kept_plot_are_its_text_line_by_line_with_the_same_styles():
    s = samples()
    kept = JointsPlot(s, ROBOT, 60, 20)
    cursor_t = float(s.t[-1]) / 3
    text, lines = kept.render(cursor_t), kept.segment_lines(cursor_t)
    assert ["".join(segment.text for segment in line) for line in lines] == text.plain.split("\n")
    stride = 61
    for number, line in enumerate(lines):
        position = number * stride
        for segment in line:
            styles = {str(text.get_style_at_offset(Console(), position + i)) for i in range(len(segment.text))}
            assert styles == {str(segment.style or "none")}
            position += len(segment.text)

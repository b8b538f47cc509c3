"""The Joints view: five joint strips against time, exactly the size asked, a cursor where asked."""

from __future__ import annotations

import numpy as np
import pytest

from virbot_tui.core import ER4PC, PlanParameters, TaughtPoint, plan
from virbot_tui.core.joints_plot import MIN_JOINTS_HEIGHT, render_joints
from virbot_tui.core.language import parse_program

ROBOT = ER4PC()
POINTS = {
    "A": TaughtPoint("A", xyz=(100.0, -250.0, 400.0), pitch=-90.0),
    "B": TaughtPoint("B", xyz=(100.0, 250.0, 400.0), pitch=-90.0),
}


def samples():
    statements, _ = parse_program("SPEED 20;\nGP UP A;\nSPEED 100;\nGP UP B;\nWAIT 1;\nHOME;", known_points=POINTS)
    return plan(statements, POINTS, PlanParameters(granularity=200)).samples


@pytest.mark.parametrize(("width", "height"), [(30, MIN_JOINTS_HEIGHT), (120, 40)])
def test_the_joints_view_is_exactly_the_size_asked(width, height):
    text = render_joints(samples(), ROBOT, width, height)
    lines = text.plain.split("\n")
    assert len(lines) == height and {len(line) for line in lines} == {width}


def test_each_joint_strip_names_its_limits_and_peak_speed_and_the_base_peaks_at_its_maximum():
    lines = render_joints(samples(), ROBOT, 100, 32).plain.split("\n")
    titles = [line for line in lines if line.startswith("j")]
    assert len(titles) == 5
    assert "j1 base" in titles[0] and "limits -155…+155°" in titles[0] and "speed ≤ 100 % of 20°/s" in titles[0]
    assert "█" in lines[lines.index(titles[1]) - 1]  # the base's speed row reaches the top
    assert any(0x2801 <= ord(c) <= 0x28FF for c in "".join(lines))


def test_the_cursor_marks_one_column_and_the_values_at_that_time():
    s = samples()
    text = render_joints(s, ROBOT, 100, 32, cursor_t=float(s.t[-1]) / 2)
    assert "now " in text.plain
    marked = {span.start for span in text.spans if span.style == "reverse"}
    line_starts = np.cumsum([0] + [len(line) + 1 for line in text.plain.split("\n")])
    columns = {start - line_starts[np.searchsorted(line_starts, start, side="right") - 1] for start in marked}
    assert len(marked) == 5 * (32 - 2) // 5 - 5 and len(columns) == 1  # every strip row but the titles


def test_a_size_too_small_is_refused_naming_the_argument():
    with pytest.raises(ValueError, match="height must be at least"):
        render_joints(samples(), ROBOT, 80, MIN_JOINTS_HEIGHT - 1)
    with pytest.raises(ValueError, match="width must be at least"):
        render_joints(samples(), ROBOT, 20, 30)

"""The examples in the public API's docstrings run as written (doctest), so they cannot drift from the code."""

from __future__ import annotations

import doctest

import pytest

import virbot_tui.core
import virbot_tui.core.curves
import virbot_tui.core.robot


@pytest.mark.parametrize("module", [virbot_tui.core, virbot_tui.core.robot, virbot_tui.core.curves])
def test_the_docstring_examples_run_as_written(module):
    result = doctest.testmod(module, extraglobs={"ER4PC": virbot_tui.core.ER4PC}, optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0

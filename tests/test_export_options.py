"""The export layer's own entry points (ExportOptions, export_checked) refuse what no format can take, with a
ValueError naming the argument, whoever calls them: the command line, the app or a script."""

from __future__ import annotations

import math

import pytest
from export_helpers import PICK_PLACE, planned

from virbot_tui.output.exports import ExportOptions, export_checked


@pytest.mark.parametrize(
    ("arguments", "says"),
    [
        ({"joint_names": ("base",)}, "joint_names: give the five joints' names, base first, got 1"),
        ({"joint_names": ("a", "b", "c", "d", "a")}, "joint_names: the five joints need five different names"),
        ({"joint_names": (1, 2, 3, 4, 5)}, "joint_names: 1 is not a joint name"),
        ({"joint_names": "abcde"}, "joint_names: give the five joints' names, base first, as a list"),
        ({"joint_names": ("a", "b", "c", "d", "e\nf")}, 'joint_names: "e\\nf" is not a joint name'),
        ({"tolerance": math.nan}, "tolerance must be a finite number, got nan"),
        ({"tolerance": -1.0}, "tolerance must be a number from 0.01 to 50, got -1.0"),
        ({"tolerance": 0}, "tolerance must be a number from 0.01 to 50, got 0"),
        ({"tolerance": "1"}, "tolerance must be a number from 0.01 to 50"),
        ({"rate": -5}, "rate must be a number from 0.1 to 1000, got -5"),
        ({"rate": math.inf}, "rate must be a finite number, got inf"),
        ({"sim": "yes"}, 'sim must be true or false, got "yes"'),
        ({"max_rows": 0}, "max_rows must be an integer from 1 to 1000000000000, got 0"),
        ({"max_rows": 1.5}, "max_rows must be an integer from 1 to 1000000000000, got 1.5"),
    ],
)
def test_export_options_refuse_what_no_format_takes_naming_the_argument(arguments, says):
    with pytest.raises(ValueError, match="^ExportOptions: ") as raised:
        ExportOptions("ros2", **arguments)
    assert says in str(raised.value)


def test_export_options_refuse_an_unknown_format_and_keep_good_values():
    with pytest.raises(ValueError, match='ExportOptions: format must be one of ros2, kutzer, csv, got "yaml"'):
        ExportOptions("yaml")
    options = ExportOptions("kutzer", tolerance=2, rate=50, joint_names=["a", "b", "c", "d", "e"])
    assert options.tolerance == 2.0 and isinstance(options.tolerance, float)
    assert options.joint_names == ("a", "b", "c", "d", "e")


def test_export_checked_refuses_what_is_not_export_options_and_writes_nothing(tmp_path):
    result = planned(PICK_PLACE)
    out = tmp_path / "program.m"
    with pytest.raises(ValueError, match="export_checked: options must be an ExportOptions, got dict"):
        export_checked(result, {"format": "kutzer"}, out, "pick_place.toml")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="export_checked: name must be the workspace's file name, got int"):
        export_checked(result, ExportOptions("kutzer"), out, 3)  # type: ignore[arg-type]
    assert not out.exists()

"""The one table of workspace parameters: what every layer accepts, refuses and says about a value."""

from __future__ import annotations

import argparse
import math
import tomllib
from dataclasses import fields

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from virbot_tui.cli import _parser
from virbot_tui.core import PlanParameters
from virbot_tui.core.parameters import (
    PARAMETERS,
    ParameterRule,
    check_parameter,
    parameter_rules,
    parameter_warning,
    validate_parameter,
)
from virbot_tui.core.workspace import Parameters, loads_workspace, new_workspace


def test_parameter_rules_describe_every_parameter_in_file_order():
    rules = parameter_rules()
    assert [rule.name for rule in rules] == [
        "elbow",
        "granularity",
        "tension",
        "parameterization",
        "max_joint_step",
        "ghost_gripper",
        "show_tcp",
        "strategy",
        "speed",
        "acceleration",
        "joint_speed",
    ]
    assert {rule.name for rule in rules} == set(Parameters.__dataclass_fields__)
    assert all(rule.description for rule in rules)
    assert {rule.name: rule.default for rule in rules} == {
        "elbow": "up",
        "granularity": 50,
        "tension": 0.5,
        "parameterization": "uniform",
        "max_joint_step": 10.0,
        "ghost_gripper": True,
        "show_tcp": True,
        "strategy": "two-pass",
        "speed": 100.0,
        "acceleration": 500.0,
        "joint_speed": 50.0,
    }
    granularity = next(rule for rule in rules if rule.name == "granularity")
    assert (granularity.kind, granularity.minimum, granularity.maximum) == (int, 1, 100_000)


@pytest.mark.parametrize(
    ("name", "typed", "value"),
    [
        ("granularity", "70", 70),
        ("granularity", 100_000, 100_000),
        ("tension", "0.25", 0.25),
        ("tension", 2, 2.0),
        ("tension", "-1", -1.0),
        ("max_joint_step", "5", 5.0),
        ("elbow", " DOWN ", "down"),
        ("strategy", "fused", "fused"),
        ("ghost_gripper", "off", False),
        ("show_tcp", True, True),
    ],
)
def test_validate_parameter_reads_typed_values(name: str, typed: object, value: object):
    result = validate_parameter(name, typed)
    assert result == value and type(result) is type(value)


@pytest.mark.parametrize(
    ("name", "typed", "message"),
    [
        ("granularity", 0, "granularity must be an integer from 1 to 100000, got 0"),
        ("granularity", "0", "granularity must be an integer from 1 to 100000, got 0"),
        ("granularity", "12.5", 'granularity must be an integer from 1 to 100000, got "12.5"'),
        ("granularity", True, "granularity must be an integer from 1 to 100000, got true"),
        ("granularity", "9" * 5000, 'granularity must be an integer from 1 to 100000, got "999'),
        ("tension", "nan", "tension must be a finite number, got nan"),
        ("tension", "loose", 'tension must be a number from -10 to 10, got "loose"'),
        ("max_joint_step", -1, "max_joint_step must be a number greater than 0 and at most 360, got -1"),
        ("elbow", "left", 'elbow must be "up" or "down", got "left"'),
        ("ghost_gripper", "maybe", 'ghost_gripper must be true or false, got "maybe"'),
        ("granularty", 5, "unknown parameter 'granularty' (did you mean granularity?)"),
    ],
)
def test_validate_parameter_rejects_bad_values_with_a_clear_message(name: str, typed: object, message: str):
    with pytest.raises(ValueError) as raised:
        validate_parameter(name, typed)
    assert str(raised.value).startswith(message)


def test_parameter_warning_flags_tension_outside_zero_to_one():
    assert parameter_warning("tension", 0.5) is None
    assert "outside the usual 0…1" in (parameter_warning("tension", 1.2) or "")
    assert parameter_warning("granularity", 10) is None


def test_the_planner_the_workspace_and_the_command_line_read_the_one_table():
    planner = (
        "elbow",
        "granularity",
        "tension",
        "parameterization",
        "max_joint_step",
        "strategy",
        "speed",
        "acceleration",
        "joint_speed",
    )
    assert {f.name: f.default for f in fields(PlanParameters)} == {name: PARAMETERS[name].default for name in planner}
    assert [f.name for f in fields(Parameters)] == [*planner, "ghost_gripper", "show_tcp"]
    (commands,) = (action for action in _parser()._actions if isinstance(action, argparse._SubParsersAction))
    run_options = {action.dest: action for action in commands.choices["run"]._actions}
    for name in ("elbow", "strategy", "parameterization"):
        assert tuple(run_options[name].choices) == PARAMETERS[name].choices
    new = new_workspace()
    assert tomllib.loads(new.dumps())["parameters"] == {rule.name: rule.default for rule in parameter_rules()}
    for rule in parameter_rules():
        assert rule.description in new.dumps()


@pytest.mark.parametrize(
    ("name", "value"),
    [
        ("tension", 9e307),
        ("tension", -1e308),
        ("tension", float("nan")),
        ("granularity", 0),
        ("granularity", 10**400),
        ("max_joint_step", 0.0),
        ("max_joint_step", 400.0),
        ("elbow", "sideways"),
        ("strategy", "three-pass"),
    ],
)
def test_the_planner_and_the_workspace_file_refuse_a_value_in_the_same_words(name: str, value: object):
    with pytest.raises(ValueError) as raised:
        PlanParameters(**{name: value})
    written = f'"{value}"' if isinstance(value, str) else str(value)
    _, diagnostics = loads_workspace(f'version = 1\nprogram = ""\n[parameters]\n{name} = {written}\n')
    (diagnostic,) = diagnostics
    assert (diagnostic.code, diagnostic.line, diagnostic.column) == ("invalid-parameter", 4, 1)
    assert diagnostic.message == str(raised.value)


def test_the_plan_parameters_store_values_as_the_table_does():
    params = PlanParameters(elbow=" Down", granularity=np.int64(20), tension=1)
    assert (params.elbow, params.granularity, params.tension) == ("down", 20, 1.0)
    assert type(params.granularity) is int and type(params.tension) is float


NUMBERS = st.one_of(
    st.integers(),
    st.integers(min_value=10**300, max_value=10**1000),
    st.integers(min_value=-(10**1000), max_value=-(10**300)),
    st.floats(allow_nan=True, allow_infinity=True),
)


@settings(max_examples=200, deadline=None)
@given(name=st.sampled_from(["granularity", "tension", "max_joint_step"]), value=NUMBERS)
def test_a_number_is_either_a_finite_value_within_its_bounds_or_a_value_error(name: str, value: float):
    rule = PARAMETERS[name]
    try:
        stored = check_parameter(name, value)
    except ValueError as error:
        assert str(error).startswith(f"{name} must be ")
        return
    assert math.isfinite(stored) and rule.minimum <= stored <= rule.maximum
    assert stored > rule.minimum or not rule.minimum_exclusive


def test_every_number_is_bounded_and_every_bound_is_worded():
    with pytest.raises(ValueError, match="needs both bounds"):
        ParameterRule("speed", float, 100.0, "TCP speed in mm/s", minimum=0, minimum_exclusive=True)
    speed = ParameterRule("speed", float, 100.0, "mm/s", minimum=0, maximum=1000, maximum_exclusive=True)
    assert speed.expectation == "a number at least 0 and below 1000"
    assert check_parameter("max_joint_step", 360) == 360.0
    with pytest.raises(ValueError, match="must be a number from -10 to 10, got 10.5"):
        check_parameter("tension", 10.5)
    assert parameter_warning("tension", -10.0) == (
        "tension -10.0 is outside the usual 0…1; the curve may overshoot or loop between control points"
    )


def test_the_speed_option_names_every_motion_it_times():
    # SPEED and --speed time the TCP of GC's arc too, as they do GS's curve and GP's line (REFERENCE §3).
    run = _parser()._subparsers._group_actions[0].choices["run"]
    (option,) = [action for action in run._actions if "--speed" in action.option_strings]
    assert "GS, GP and GC" in option.help

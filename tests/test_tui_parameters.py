"""The Parameters pane: a bad value stays where it was typed, marked, until it is fixed; good ones apply."""

from __future__ import annotations

import pytest
from textual.widgets import Checkbox, Input
from tui_helpers import settle, shown

pytestmark = pytest.mark.tui


def message(app) -> str:
    return shown(app, "#parameter-message")


async def type_into(pilot, field: Input, text: str) -> None:
    field.focus()
    field.value = ""
    await pilot.press(*text, "enter")
    await settle(pilot)


async def test_a_bad_value_stays_as_typed_marked_with_the_reason_until_it_is_fixed(app_pilot):
    app = app_pilot.app
    field = app.query_one("#parameter-granularity", Input)
    await type_into(app_pilot, field, "-5")
    assert field.value == "-5" and field.has_class("-invalid")
    assert "granularity must be an integer from 1 to 100000" in message(app)
    assert "granularity stays 50 until it is fixed" in message(app)
    assert app.session.workspace.parameters.granularity == 50
    assert not app.session.dirty
    await app_pilot.press("home", "delete")  # the typo corrected: "5"
    await app_pilot.press("enter")
    await settle(app_pilot)
    assert app.session.workspace.parameters.granularity == 5
    assert not field.has_class("-invalid")
    assert message(app) == "granularity = 5"


async def test_leaving_a_field_takes_its_value(app_pilot):
    app = app_pilot.app
    samples = len(app.plan.plan.samples)
    field = app.query_one("#parameter-granularity", Input)
    field.focus()
    field.value = "20"
    await app_pilot.press("tab")
    await settle(app_pilot)
    assert app.session.workspace.parameters.granularity == 20
    assert len(app.plan.plan.samples) < samples
    assert "granularity = 20" in app.session.workspace.dumps()
    assert app.session.dirty


async def test_an_unusual_tension_is_taken_with_a_warning(app_pilot):
    app = app_pilot.app
    await type_into(app_pilot, app.query_one("#parameter-tension", Input), "1.5")
    assert app.session.workspace.parameters.tension == 1.5
    assert "outside the usual 0…1" in message(app)


async def test_not_a_number_is_kept_and_refused(app_pilot):
    app = app_pilot.app
    await type_into(app_pilot, app.query_one("#parameter-max_joint_step", Input), "lots")
    assert app.query_one("#parameter-max_joint_step", Input).value == "lots"
    assert message(app) == (
        'max_joint_step must be a number greater than 0 and at most 360, got "lots"; '
        "max_joint_step stays 10.0 until it is fixed"
    )


async def test_choices_and_switches_apply_at_once_and_speak_as_the_file_does(app_pilot):
    app = app_pilot.app
    app.query_one("#parameter-elbow").focus()
    await app_pilot.press("right")  # the next choice
    await settle(app_pilot)
    assert app.session.workspace.parameters.elbow == "down"
    assert app.plan.workspace.parameters.elbow == "down"
    assert app.query_one("#control_points").draft.elbow == "down"
    assert message(app) == 'elbow = "down"'
    ghost = app.query_one("#parameter-ghost_gripper", Checkbox)
    ghost.focus()
    await app_pilot.press("space")
    await settle(app_pilot)
    assert app.session.workspace.parameters.ghost_gripper is False
    assert str(ghost.label) == "false"
    assert message(app) == "ghost_gripper = false"
    assert app.query_one("#preview").view.scene.ghosts is None


async def test_down_and_up_move_between_the_fields_and_the_one_reached_takes_the_typing(app_pilot):
    app = app_pilot.app
    await app_pilot.press("f6", "down", "down", "up", "down")  # elbow -> granularity -> tension -> … -> tension
    field = app.query_one("#parameter-tension", Input)
    assert app.focused is field and field.region.height == 1  # on screen, not scrolled away
    assert message(app) == "Catmull-Rom tension T; 0.5 is the standard curve"
    await app_pilot.press(*"0.3", "enter")  # the value is selected as the field is reached: typing replaces it
    await settle(app_pilot)
    assert app.session.workspace.parameters.tension == 0.3
    await app_pilot.press("up", "up", "up")  # past the first field: stays there
    assert app.focused is app.query_one("#parameter-elbow")

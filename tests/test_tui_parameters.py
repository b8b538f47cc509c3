"""The Parameters pane: a bad value is refused where it is typed and the previous one kept."""

from __future__ import annotations

from textual.widgets import Checkbox, Input, Select

from virbot_tui.tui.app import VirbotApp


def message(app) -> str:
    return str(app.query_one("#parameter-message").render())


async def type_into(pilot, field: Input, text: str) -> None:
    field.focus()
    field.value = ""
    await pilot.press(*text, "enter")


async def test_a_bad_value_is_refused_and_the_previous_one_kept(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        field = app.query_one("#parameter-granularity", Input)
        field.focus()
        field.value = ""
        await pilot.press("0")
        await pilot.pause()
        assert field.has_class("-invalid")
        assert "granularity must be an integer from 1 to 100000" in message(app)
        await pilot.press("enter")
        await settle(pilot)
        assert field.value == "50"
        assert app.session.workspace.parameters.granularity == 50
        assert "kept 50" in message(app)
        assert not app.session.dirty


async def test_leaving_a_field_takes_its_value(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        samples = len(app.result.plan.samples)
        field = app.query_one("#parameter-granularity", Input)
        field.focus()
        field.value = "20"
        await pilot.press("tab")
        await settle(pilot)
        assert app.session.workspace.parameters.granularity == 20
        assert len(app.result.plan.samples) < samples
        assert "granularity = 20" in app.session.workspace.dumps()
        assert app.session.dirty


async def test_an_unusual_tension_is_taken_with_a_warning(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        await type_into(pilot, app.query_one("#parameter-tension", Input), "1.5")
        await settle(pilot)
        assert app.session.workspace.parameters.tension == 1.5
        assert "outside the usual 0…1" in message(app)


async def test_not_a_number_is_refused(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        await type_into(pilot, app.query_one("#parameter-max_joint_step", Input), "lots")
        await settle(pilot)
        assert app.query_one("#parameter-max_joint_step", Input).value == "10.0"
        assert 'max_joint_step must be a number greater than 0 and at most 360, got "lots"; kept 10.0' in message(app)


async def test_choices_and_switches_apply_at_once(workspace_file, settle):
    app = VirbotApp(workspace_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await settle(pilot)
        app.query_one("#parameter-elbow", Select).value = "down"
        await settle(pilot)
        assert app.session.workspace.parameters.elbow == "down"
        assert app.result.workspace.parameters.elbow == "down"
        assert app.query_one("#control_points").draft.elbow == "down"
        ghost = app.query_one("#parameter-ghost_gripper", Checkbox)
        ghost.focus()
        await pilot.press("space")
        await settle(pilot)
        assert app.session.workspace.parameters.ghost_gripper is False
        assert str(ghost.label) == "false"
        assert app.query_one("#preview")._static.ghosts is None

"""The Parameters pane: how programs are planned and shown, validated where they are typed.

A number is taken when the user presses enter or leaves the field; a value the workspace refuses is
undone on the spot, with the reason, and the previous value stays in force.
"""

from __future__ import annotations

from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.containers import Horizontal
from textual.events import DescendantFocus
from textual.validation import ValidationResult, Validator
from textual.widget import Widget
from textual.widgets import Checkbox, Input, Label, Select, Static

from ..core.parameters import ParameterSpec, parameter_specs, parameter_warning, validate_parameter
from .messages import WorkspaceUpdated
from .pane import Pane


class ParameterValidator(Validator):
    """Marks a number field invalid while it holds what the workspace would refuse."""

    def __init__(self, name: str) -> None:
        super().__init__()
        self.parameter = name

    def validate(self, value: str) -> ValidationResult:
        try:
            validate_parameter(self.parameter, value)
        except ValueError as error:
            return self.failure(str(error), value)
        return self.success()


def field_id(name: str) -> str:
    return f"parameter-{name}"


def parameter_of(widget: Widget) -> str:
    return str(widget.id).removeprefix("parameter-")


class ParametersPane(Pane):
    PANE_ID = "parameters"
    PANE_TITLE = "Parameters"
    PANE_KEY = "f6"
    COMPONENT_CLASSES = {"parameters--error", "parameters--warning"}

    def compose(self) -> ComposeResult:
        for spec in parameter_specs():
            with Horizontal(classes="parameter-row"):
                yield Label(spec.name, classes="parameter-label").with_tooltip(spec.description)
                yield self.field_for(spec)
        yield Static(id="parameter-message")

    def field_for(self, spec: ParameterSpec) -> Widget:
        value = getattr(self.session.workspace.parameters, spec.name)
        widget: Widget
        if spec.choices:
            widget = Select(
                [(choice, choice) for choice in spec.choices],
                value=value,
                allow_blank=False,
                compact=True,
                id=field_id(spec.name),
            )
        elif spec.kind is bool:
            widget = Checkbox(_truth(value), value=value, compact=True, id=field_id(spec.name))
        else:
            widget = Input(
                str(value),
                compact=True,
                validators=[ParameterValidator(spec.name)],
                validate_on=["changed"],
                id=field_id(spec.name),
                select_on_focus=True,
            )
        widget.tooltip = f"{spec.description} ({spec.expectation})"
        return widget

    @property
    def main_widget(self) -> Widget:
        return self.query_one(f"#{field_id(parameter_specs()[0].name)}")

    def stored(self, name: str):
        return getattr(self.session.workspace.parameters, name)

    @on(WorkspaceUpdated)
    def workspace_updated(self, event: WorkspaceUpdated) -> None:
        if event.parts & {"parameters", "file"}:
            for spec in parameter_specs():
                self.show_stored(spec.name)
        if "file" in event.parts:
            self.say("")  # what it said was about the other file's values

    def show_stored(self, name: str) -> None:
        widget = self.query_one(f"#{field_id(name)}")
        value = self.stored(name)
        # Showing a value is not choosing one: no Changed messages.
        with widget.prevent(Input.Changed, Select.Changed, Checkbox.Changed):
            if isinstance(widget, Input):
                widget.value = str(value)
            elif isinstance(widget, Select | Checkbox):
                widget.value = value
        if isinstance(widget, Checkbox):
            widget.label = _truth(value)

    def on_descendant_focus(self, event: DescendantFocus) -> None:
        """Say what the field is for (a tooltip needs a mouse)."""
        spec = {spec.name: spec for spec in parameter_specs()}.get(parameter_of(event.widget))
        if spec is not None:
            self.say(f"{spec.name}: {spec.description} ({spec.expectation})")

    # -- taking values -------------------------------------------------------------------------------------

    @on(Select.Changed)
    @on(Checkbox.Changed)
    def choice_made(self, event: Select.Changed | Checkbox.Changed) -> None:
        self.take(parameter_of(event.control), event.value)

    @on(Input.Submitted)
    @on(Input.Blurred)
    def number_entered(self, event: Input.Submitted | Input.Blurred) -> None:
        self.take(parameter_of(event.input), event.value)

    @on(Input.Changed)
    def number_typed(self, event: Input.Changed) -> None:
        result = event.validation_result
        if result is not None and not result.is_valid:
            kept = self.stored(parameter_of(event.input))
            self.say(f"{result.failure_descriptions[0]} (enter keeps {kept})", "parameters--error")
        else:
            self.say("")

    def take(self, name: str, typed: object) -> None:
        old = self.stored(name)
        try:
            value = validate_parameter(name, typed)
        except ValueError as error:
            self.show_stored(name)
            self.say(f"{error}; kept {old}", "parameters--error")
            return
        if value == old and type(value) is type(old):
            self.show_stored(name)
            return
        problem = self.edit_workspace(lambda workspace: workspace.set_parameter(name, value), "parameters")
        if problem is not None:
            self.show_stored(name)
            self.say(f"{problem}; kept {old}", "parameters--error")
            return
        self.show_stored(name)
        warning = parameter_warning(name, value)
        self.say(warning or f"{name} = {self.stored(name)}", "parameters--warning" if warning else "")

    def say(self, message: str, style: str = "") -> None:
        self.query_one("#parameter-message", Static).update(
            Text(message, style=self.component_style(style) if style else "")
        )


def _truth(value: bool) -> str:
    """As the file spells it."""
    return "true" if value else "false"

"""The Parameters pane: how programs are planned and shown, validated where they are typed.

A number is taken when the user presses enter or leaves the field. A value the workspace would refuse stays
in the field as typed, marked invalid with the reason, so it can be corrected; the previous value stays in
force until then. Values are shown as the file spells them (``false``, ``"up"``).
"""

from __future__ import annotations

from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Grid, VerticalScroll
from textual.events import DescendantFocus
from textual.reactive import var
from textual.validation import ValidationResult, Validator
from textual.widget import Widget
from textual.widgets import Checkbox, Input, Label, Static

from ...core.diagnostics import show_value
from ...core.errors import EditRefused
from ...core.parameters import ParameterRule, parameter_rules, parameter_warning, validate_parameter
from ...core.workspace import Parameters
from ..state import edits
from ..widgets.choice import Choice
from .pane import Pane


class ParameterValidator(Validator):
    """Marks a number field invalid while it holds what the workspace would refuse."""

    def __init__(self, name: str) -> None:
        super().__init__()
        self.parameter = name

    def validate(self, value: str) -> ValidationResult:
        try:
            validate_parameter(self.parameter, value)
        except EditRefused as error:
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
    DEFAULT_CSS = """
    #parameter-fields {
        grid-size: 2;
        grid-columns: 18 1fr;  /* "parameterization", the longest name, and a space */
        grid-rows: 1;
        height: auto;
    }
    .parameter-label {
        padding: 0 0 0 1;
    }
    #parameter-fields Input.-invalid {
        color: $error;
        text-style: bold;
    }
    #parameter-scroll {
        height: 1fr;
        scrollbar-size-vertical: 1;
    }
    #parameter-message {
        height: auto;
        max-height: 2;
        padding: 0 1;
        color: $text-muted;
    }
    ParametersPane .parameters--error {
        color: $error;
    }
    ParametersPane .parameters--warning {
        color: $warning;
    }
    """
    # Priority: the scroll around the fields would take ↑ ↓ to scroll, leaving the focus on a field scrolled away.
    BINDINGS = [
        Binding("up", "field(-1)", "The field above", show=False, priority=True, id="parameters.up"),
        Binding("down", "field(1)", "The field below", show=False, priority=True, id="parameters.down"),
    ]

    parameters: var[Parameters] = var(Parameters, init=False)  # from the app

    def __init__(self, parameters: Parameters, **kwargs) -> None:
        super().__init__(**kwargs)
        self._composed = parameters  # the fields start with these, before the app's are bound
        self._asked: tuple[str, object] | None = None  # the change this pane asked for last

    def compose(self) -> ComposeResult:
        with VerticalScroll(id="parameter-scroll", can_focus=False), Grid(id="parameter-fields"):
            for rule in parameter_rules():
                yield Label(rule.name, classes="parameter-label").with_tooltip(rule.description)
                yield self.field_for(rule)
        yield Static(id="parameter-message")

    def field_for(self, rule: ParameterRule) -> Widget:
        value = getattr(self._composed, rule.name)
        widget: Widget
        if rule.choices:
            widget = Choice([(choice, choice) for choice in rule.choices], value, id=field_id(rule.name))
        elif rule.kind is bool:
            widget = Checkbox(show_value(value), value=value, compact=True, id=field_id(rule.name))
        else:
            widget = Input(
                show_value(value),
                compact=True,
                validators=[ParameterValidator(rule.name)],
                validate_on=["changed", "submitted", "blur"],
                id=field_id(rule.name),
                select_on_focus=True,
            )
        widget.tooltip = f"{rule.description} ({rule.expectation})"
        return widget

    def action_field(self, step: int) -> None:
        fields = [self.query_one(f"#{field_id(rule.name)}") for rule in parameter_rules()]
        index = fields.index(self.app.focused) if self.app.focused in fields else 0
        # At once, not after this event (as Widget.focus does): the keys typed next go to that field.
        self.screen.set_focus(fields[min(max(index + step, 0), len(fields) - 1)])

    @property
    def main_widget(self) -> Widget:
        return self.query_one(f"#{field_id(parameter_rules()[0].name)}")

    def watch_parameters(self, old: Parameters, new: Parameters) -> None:
        """Show the values in force; a field whose value did not change keeps what was typed in it."""
        changed = [rule.name for rule in parameter_rules() if getattr(old, rule.name) != getattr(new, rule.name)]
        for name in changed:
            self.show_value(name)
        asked, self._asked = self._asked, None
        if changed and [(name, getattr(new, name)) for name in changed] != [asked]:
            self.say("")  # changed elsewhere (another file): what it said was about the old values

    def show_value(self, name: str) -> None:
        widget = self.query_one(f"#{field_id(name)}")
        value = getattr(self.parameters, name)
        # Showing a value is not choosing one: no Changed messages.
        with widget.prevent(Input.Changed, Checkbox.Changed):
            if isinstance(widget, Input):
                widget.value = show_value(value)
                widget.remove_class("-invalid")
            elif isinstance(widget, Choice | Checkbox):
                widget.value = value
        if isinstance(widget, Checkbox):
            widget.label = show_value(value)

    def on_descendant_focus(self, event: DescendantFocus) -> None:
        """Say what a field is for when the focus comes to it (a tooltip needs a mouse)."""
        rule = {rule.name: rule for rule in parameter_rules()}.get(parameter_of(event.widget))
        if rule is not None and not event.widget.has_class("-invalid"):
            # The field is highlighted: its name need not be said. Two lines at most, under the fields.
            message = f"{rule.description} ({rule.expectation})"
            room = 2 * max(self.query_one("#parameter-message").content_size.width, 1)
            self.say(message if len(message) <= room else rule.description)

    # -- taking values -------------------------------------------------------------------------------------

    @on(Choice.Changed)
    @on(Checkbox.Changed)
    def choice_made(self, event: Choice.Changed | Checkbox.Changed) -> None:
        self.take(parameter_of(event.control), event.value)

    @on(Input.Submitted)
    @on(Input.Blurred)
    def number_entered(self, event: Input.Submitted | Input.Blurred) -> None:
        self.take(parameter_of(event.input), event.value)

    @on(Input.Changed)
    def number_typed(self, event: Input.Changed) -> None:
        result = event.validation_result
        if result is not None and not result.is_valid:
            self.refuse(parameter_of(event.input), result.failure_descriptions[0])
        else:
            self.say("")

    def take(self, name: str, typed: object) -> None:
        try:
            value = validate_parameter(name, typed)
        except EditRefused as error:
            self.refuse(name, str(error))
            return
        if value == getattr(self.parameters, name) and type(value) is type(getattr(self.parameters, name)):
            self.show_value(name)  # "50 " or "5e1" back as the file has it
            return
        self._asked = (name, value)
        self.request_edit(edits.set_parameter(name, value))
        warning = parameter_warning(name, value)
        self.say(warning or f"{name} = {show_value(value)}", "parameters--warning" if warning else "")

    def refuse(self, name: str, reason: str) -> None:
        """Keep the typed text, marked invalid, and say why and what stays in force meanwhile."""
        in_force = show_value(getattr(self.parameters, name))
        self.say(f"{reason}; {name} stays {in_force} until it is fixed", "parameters--error")

    def say(self, message: str, style: str = "") -> None:
        self.query_one("#parameter-message", Static).update(
            Text(message, style=self.component_style(style) if style else "")
        )

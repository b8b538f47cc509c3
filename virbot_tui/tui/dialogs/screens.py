"""Modal dialogs: a question with a few answers, a small form that explains what it refuses, the help."""

from __future__ import annotations

import inspect
from collections.abc import Awaitable, Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from rich.table import Table
from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.screen import ModalScreen
from textual.suggester import Suggester
from textual.widgets import Button, Input, Label, Static

from ...core.visible import visible, visible_lines
from ..keys import InlineBindings
from ..widgets.choice import Choice as ChoiceField
from ..widgets.visible_input import VisibleInput

ButtonVariant = str  # "default" | "primary" | "success" | "warning" | "error"


@dataclass(frozen=True)
class Choice:
    label: str
    value: Any
    variant: ButtonVariant = "default"


class DialogScroll(VerticalScroll):
    """The part of a dialog that may be longer than the screen has room for (a message listing problems, what
    a form refuses): it scrolls within what the dialog's other parts leave, so that the answers stay on screen,
    and takes the focus (to scroll it: page up, page down) only when it has more than it shows."""

    DEFAULT_CSS = """
    DialogScroll {
        height: auto;
    }
    """

    def allow_focus(self) -> bool:
        return self.max_scroll_y > 0


class Dialog(ModalScreen[Any]):
    """A modal screen of the app's. Its styles are read when the first dialog opens, not before the first frame."""

    CSS_PATH = "screens.tcss"
    BOX_HEIGHT = 0.9  # of the screen: .dialog-box's max-height

    def on_mount(self) -> None:
        self.call_after_refresh(self.fit_scroll)

    def on_resize(self) -> None:
        self.call_after_refresh(self.fit_scroll)

    def fit_scroll(self) -> None:
        """Give the dialog's scrolling part what the box has left below its most: the box's other parts and
        its border and padding are never pushed off the screen (an 80×24 terminal hid the answers)."""
        for box in self.query(".dialog-box"):
            part = next((child for child in box.children if isinstance(child, DialogScroll)), None)
            if part is None:
                continue
            others = sum(
                child.outer_size.height + child.styles.margin.height
                for child in box.children
                if child is not part and child.display
            )
            room = (
                int(self.size.height * self.BOX_HEIGHT) - box.styles.gutter.height - others - part.styles.margin.height
            )
            part.styles.max_height = max(room, 2)


class ConfirmScreen(Dialog):
    """A question and its answers as buttons; ``focus`` is the answer enter gives at first (make it the safe
    one), ← and → move between the answers, escape gives ``cancel``."""

    BINDINGS = [
        Binding("escape", "cancel", "Cancel", id="dialog.cancel"),
        # Priority: run as the app reads the key, so that an enter right behind presses the answer moved to.
        Binding("left", "next_answer(-1)", "Previous answer", show=False, priority=True, id="dialog.previous"),
        Binding("right", "next_answer(1)", "Next answer", show=False, priority=True, id="dialog.next"),
    ]

    def __init__(self, title: str, message: str, choices: Sequence[Choice], cancel: Any = None, focus: int = 0) -> None:
        super().__init__(classes="dialog")
        self.dialog_title = title
        self.message = message
        self.choices = choices
        self.cancel_value = cancel
        self.first_focus = focus
        self.AUTO_FOCUS = f"#choice-{focus}"  # focused as the screen opens, before it takes any key

    def compose(self) -> ComposeResult:
        with Vertical(classes="dialog-box") as box:
            box.border_title = self.dialog_title
            with DialogScroll(classes="dialog-message"):  # its margin outside, where it meets the buttons'
                yield Static(Text(visible_lines(self.message)))  # a name is not markup
            with Horizontal(classes="dialog-buttons"):
                for index, choice in enumerate(self.choices):
                    yield Button(choice.label, variant=choice.variant, id=f"choice-{index}")  # type: ignore[arg-type]

    def action_next_answer(self, step: int) -> None:
        """The answer beside the focused one, as the buttons are laid out (no wrapping round)."""
        buttons = list(self.query(Button))
        focused = buttons.index(self.focused) if self.focused in buttons else self.first_focus
        # At once, not after this event (as Widget.focus does): an enter right behind the arrow presses it.
        self.set_focus(buttons[min(max(focused + step, 0), len(buttons) - 1)])

    @on(Button.Pressed)
    def choose(self, event: Button.Pressed) -> None:
        index = int(str(event.button.id).removeprefix("choice-"))
        self.dismiss(self.choices[index].value)

    def action_cancel(self) -> None:
        self.dismiss(self.cancel_value)


@dataclass(frozen=True)
class Field:
    label: str
    value: str = ""
    suggester: Suggester | None = None
    placeholder: str = ""
    select_on_focus: bool = True  # False: the cursor waits at the end (a folder to go on typing in)


# Applies the values, or says what is wrong with them; it may wait for the app's answer.
Submit = Callable[[list[str]], str | None | Awaitable[str | None]]


@dataclass(frozen=True)
class Switch:
    """A choice at the top of a form that changes what its fields mean (joints or a Cartesian pose).

    ``convert(value, typed)`` gives the fields for the chosen ``value`` from what is typed in the fields now,
    or says why it cannot (the form then stays as it was).
    """

    label: str
    options: Sequence[tuple[str, Any]]
    value: Any
    convert: Callable[[Any, list[str]], Sequence[Field] | str]


class FieldInput(InlineBindings, VisibleInput):
    """An Input whose editing keys (backspace, ←, →, enter) take effect in the order they were typed."""


class FormScreen(Dialog):
    """Inputs and an OK button. ``submit`` applies the values or says what is wrong (the form stays open).

    Enter in any input (or on the switch) submits; escape cancels; ↑ ↓ (and tab) go from field to field. A
    ``switch`` (← → on its row, at the top) puts other fields in place.
    """

    BINDINGS = [
        Binding("escape", "cancel", "Cancel", id="dialog.cancel"),
        Binding("enter", "submit", "OK", show=False, id="dialog.submit"),  # where no widget takes enter itself
        # Priority: the focus moves as the app reads the key, so what is typed next goes to the next field.
        Binding("tab,down", "app.focus_next", "Next field", show=False, priority=True, id="dialog.next_field"),
        Binding(
            "shift+tab,up",
            "app.focus_previous",
            "Previous field",
            show=False,
            priority=True,
            id="dialog.previous_field",
        ),
        # Priority, as the field keys: a conversion is done before the next key moves on and types in a field
        # (a message would come after them, and overwrite the field being typed in).
        Binding("left", "switch(-1)", show=False, priority=True),
        Binding("right,space", "switch(1)", show=False, priority=True),
    ]

    def __init__(
        self, title: str, fields: Sequence[Field], submit: Submit, note: str = "", switch: Switch | None = None
    ) -> None:
        super().__init__(classes="dialog")
        self.dialog_title = title
        self.fields = fields
        self.submit = submit
        self.note = note
        self.switch = switch
        self.AUTO_FOCUS = "#field-0"  # the first value, even below a switch

    def compose(self) -> ComposeResult:
        with Vertical(classes="dialog-box") as box:
            box.border_title = self.dialog_title
            if self.note:
                yield Static(self.note, classes="dialog-message")
            if self.switch is not None:
                with Horizontal(classes="form-row"):
                    yield Label(self.switch.label, classes="form-label")
                    yield ChoiceField(self.switch.options, self.switch.value, id="form-switch")
            for index, field in enumerate(self.fields):
                with Horizontal(classes="form-row"):
                    yield Label(field.label, classes="form-label", id=f"label-{index}")
                    yield FieldInput(
                        field.value,
                        placeholder=field.placeholder,
                        suggester=field.suggester,
                        select_on_focus=field.select_on_focus,
                        compact=True,
                        id=f"field-{index}",
                    )
            with DialogScroll():
                yield Static("", id="form-error", classes="dialog-error")
            with Horizontal(classes="dialog-buttons"):
                yield Button("OK", variant="primary", id="ok")
                yield Button("Cancel", id="cancel")

    @property
    def values(self) -> list[str]:
        return [self.query_one(f"#field-{index}", Input).value for index in range(len(self.fields))]

    def check_action(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        if action == "switch":  # ← → on the switch's row; in a field they move the cursor
            return self.switch is not None and self.focused is self.query_one("#form-switch")
        return True

    def action_switch(self, step: int) -> None:
        choice = self.query_one("#form-switch", ChoiceField)
        values = [value for _, value in choice.choices]
        self.switch_to(choice, values[(values.index(choice.value) + step) % len(values)])

    @on(ChoiceField.Changed, "#form-switch")
    def switched(self, event: ChoiceField.Changed) -> None:  # a click on the switch
        self.switch_to(event.choice, event.value)

    def switch_to(self, choice: ChoiceField, value: Any) -> None:
        assert self.switch is not None
        fields = self.switch.convert(value, self.values)
        if isinstance(fields, str):
            self.query_one("#form-error", Static).update(Text(visible_lines(fields)))
            choice.value = self.switch.value  # as it was
            return
        choice.value = value
        self.switch = replace(self.switch, value=value)
        for index, field in enumerate(fields):
            self.query_one(f"#label-{index}", Label).update(field.label)
            self.query_one(f"#field-{index}", Input).value = field.value
        self.fields = fields
        self.query_one("#form-error", Static).update("")

    def action_submit(self) -> None:
        # In the dialog's own turn: a binding's action runs in the app's, which must be free to answer the edit.
        self.call_later(self.apply)

    @on(Input.Submitted)
    @on(Button.Pressed, "#ok")
    async def apply(self, event: Input.Submitted | Button.Pressed | None = None) -> None:
        values = self.values
        if isinstance(event, Input.Submitted):  # as it was at the enter, not with keys typed after it
            values[int(str(event.input.id).removeprefix("field-"))] = event.value
        problem = self.submit(values)
        if inspect.isawaitable(problem):
            problem = await problem
        if problem is None:
            self.dismiss(values)
        else:
            self.query_one("#form-error", Static).update(Text(visible_lines(problem)))

    @on(Button.Pressed, "#cancel")
    def action_cancel(self) -> None:
        self.dismiss(None)


class PathSuggester(Suggester):
    """Completes a typed path from its folder: the first folder, or file whose name ends in one of
    ``suffixes`` (workspaces by default), that it starts."""

    def __init__(self, suffixes: tuple[str, ...] = (".toml",)) -> None:
        super().__init__(use_cache=False, case_sensitive=True)  # the folder changes: no cache
        self.suffixes = suffixes

    async def get_suggestion(self, value: str) -> str | None:
        folder, _, start = value.rpartition("/")
        base = Path(folder).expanduser() if folder else Path("/" if value.startswith("/") else ".")
        try:
            entries = sorted(base.iterdir())
        except OSError:
            return None
        for entry in entries:
            if visible(entry.name) != entry.name:  # a name holding an escape sequence is not offered
                continue
            if entry.name.startswith(start) and not entry.name.startswith(".") and entry.name != start:
                try:
                    if entry.is_dir():
                        return f"{value}{entry.name[len(start) :]}/"
                except OSError:
                    continue
                if entry.suffix in self.suffixes:
                    return f"{value}{entry.name[len(start) :]}"
        return None


def prompt(
    title: str,
    label: str,
    value: str,
    submit: Callable[[str], str | None | Awaitable[str | None]],
    *,
    suggester: Suggester | None = None,
    note: str = "",
    select_on_focus: bool = True,
) -> FormScreen:
    """A one-field form."""
    field = Field(label, value, suggester, select_on_focus=select_on_focus)
    return FormScreen(title, [field], lambda values: submit(values[0]), note)


def path_prompt(title: str, value: str, submit: Callable[[str], str | None], note: str = "") -> FormScreen:
    """A file name, completed from its folder, with the cursor at its end."""
    return prompt(
        title,
        "file",
        value,
        submit,
        suggester=PathSuggester(),
        select_on_focus=False,
        note=f"{note}\n→ completes a folder or file name.".lstrip(),
    )


@dataclass(frozen=True)
class HelpGroup:
    title: str
    rows: Sequence[tuple[str, str, str]]  # keys, what, more


class HelpScreen(Dialog):
    BINDINGS = [
        Binding("escape,f1,q", "close", "Close", id="help.close"),
    ]

    def __init__(self, introduction: str, groups: Sequence[HelpGroup]) -> None:
        super().__init__(classes="dialog")
        self.introduction = introduction
        self.groups = groups

    def compose(self) -> ComposeResult:
        with VerticalScroll(classes="dialog-box help-box") as box:
            box.border_title = "Help — escape closes"
            yield Static(self.introduction, classes="help-introduction")
            for group in self.groups:
                table = Table(
                    title=group.title,
                    title_justify="left",
                    title_style="bold",
                    show_header=False,
                    box=None,
                    expand=True,
                    padding=(0, 1),
                )
                table.add_column("keys", style="bold", no_wrap=True, min_width=12)
                table.add_column("what", ratio=1)
                for keys, what, more in group.rows:
                    table.add_row(keys, f"{what} — {more}" if more else what)
                yield Static(table, classes="help-group")

    def action_close(self) -> None:
        self.dismiss(None)

"""Each widget's styles beside it: every component class a widget of the app declares is styled in that
widget's own DEFAULT_CSS and, in the running app, resolves to a style; the app's sheet holds only the layout."""

from __future__ import annotations

import importlib
import pkgutil
from pathlib import Path

import pytest
from textual.widget import Widget
from tui_helpers import running

import virbot_tui.tui
from virbot_tui.tui.app import VirbotApp

pytestmark = pytest.mark.tui
APP_SHEET = Path(virbot_tui.tui.__file__).parent / "app.tcss"


def app_widget_classes() -> dict[type[Widget], frozenset[str]]:
    """The app's widget classes that declare component classes, each with those it declares itself."""
    for module in pkgutil.walk_packages(virbot_tui.tui.__path__, "virbot_tui.tui."):
        importlib.import_module(module.name)
    declared = {}
    pending = [Widget]
    while pending:
        cls = pending.pop()
        pending += cls.__subclasses__()
        own = cls.__dict__.get("COMPONENT_CLASSES", set())
        inherited = set().union(*(base.__dict__.get("COMPONENT_CLASSES", set()) for base in cls.__mro__[1:]))
        if cls.__module__.startswith("virbot_tui.") and own - inherited:
            declared[cls] = frozenset(own - inherited)
    return declared


def test_every_component_class_is_styled_in_its_own_widget():
    declared = app_widget_classes()
    assert declared  # the panes, the readout, the editor, the status line, the tables
    for cls, names in declared.items():
        css = cls.__dict__.get("DEFAULT_CSS", "")
        assert {name for name in names if f".{name}" not in css} == set(), cls.__name__


def test_the_apps_sheet_styles_no_widgets_component_class():
    sheet = APP_SHEET.read_text()
    names = set().union(*app_widget_classes().values())
    assert {name for name in names if name in sheet} == set()


async def test_every_component_class_resolves_to_a_style_of_its_own():
    declared = app_widget_classes()
    found = set()
    async with running(VirbotApp()) as pilot:
        for widget in pilot.app.screen.query("*"):
            for cls in type(widget).__mro__:
                for name in declared.get(cls, ()):
                    found.add(cls)
                    assert widget.get_component_styles(name).get_rules(), f"{cls.__name__} .{name}"
    assert set(declared) == found  # each of them is on screen at 120×40

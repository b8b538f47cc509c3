"""Where the panes go: all on screen at 120×40 or more, one at a time below that, chosen with F2–F6 or tabs (with
the preview beside it, ctrl+t)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from textual.events import Resize
from textual.widgets import Tab, Tabs

from .commands import PANES
from .panes.pane import Pane

if TYPE_CHECKING:
    from .app import VirbotApp

# Below this size the panes take turns on the screen.
WIDE_LAYOUT = (118, 34)


class PaneLayout:
    """Mixed into the app."""

    def on_resize(self: VirbotApp, event: Resize) -> None:
        self.fit_layout(event.size.width, event.size.height)

    def fit_layout(self: VirbotApp, width: int, height: int) -> None:
        narrow = width < WIDE_LAYOUT[0] or height < WIDE_LAYOUT[1]
        if narrow != self.narrow:
            self.set_class(narrow, "-narrow")
            if narrow:
                self._add_tabs()
                self._mark_shown()

    def _add_tabs(self: VirbotApp) -> None:
        """The tabs that choose the pane at small sizes, made the first time they are needed."""
        if not self.query("#pane-tabs"):
            tabs = Tabs(
                *(Tab(f"{pane.PANE_KEY.upper()} {pane.PANE_TITLE}", id=f"tab-{pane.PANE_ID}") for pane in PANES),
                id="pane-tabs",
            )
            tabs.can_focus = False  # for the mouse: the keys are F2–F6
            self.screen.mount(tabs, before="#panes")
            self.call_after_refresh(lambda: self.show_pane(self.shown_pane, focus=False))

    @property
    def narrow(self: VirbotApp) -> bool:
        return self.has_class("-narrow")

    def pane(self: VirbotApp, pane_id: str) -> Pane:
        return self.query_one(f"#{pane_id}", Pane)

    def show_pane(self: VirbotApp, pane_id: str, focus: bool = True) -> None:
        """Bring a pane forward (the only one shown at small sizes) and focus it."""
        self.shown_pane = pane_id
        if self.narrow:
            self._mark_shown()
        for tabs in self.query("#pane-tabs").results(Tabs):
            if tabs.query(f"#tab-{pane_id}"):  # the tabs are made at the first small size, and mount after
                with tabs.prevent(Tabs.TabActivated):
                    tabs.active = f"tab-{pane_id}"
        if focus:
            # At once, not after this event (as Widget.focus does): the keys typed next go to the pane.
            self.screen.set_focus(self.pane(pane_id).main_widget)

    def _mark_shown(self: VirbotApp) -> None:
        """Mark the shown pane and its containers for the one-pane layout (restyling is not free: only then)."""
        panes = self.query_one("#panes")
        for shown in panes.query(".-shown"):
            shown.remove_class("-shown")
        node = self.pane(self.shown_pane)
        while node is not panes:
            node.add_class("-shown")
            node = node.parent  # type: ignore[assignment]

    def action_show_pane(self: VirbotApp, pane_id: str) -> None:
        self.show_pane(pane_id)

    def action_toggle_split(self: VirbotApp) -> None:
        """At small sizes, the preview beside the pane shown (to see the arm while jogging or editing), or not."""
        self.toggle_class("-split")
        if not self.narrow:
            self.notify("the preview is beside the panes at this size; below 118×34 ctrl+t puts it there")
        else:
            self.notify("the preview beside the pane" if self.has_class("-split") else "one pane at a time")

    def on_tabs_tab_activated(self: VirbotApp, event: Tabs.TabActivated) -> None:
        # By its name: a mixin's @on handlers are not collected.
        if event.tabs.id == "pane-tabs":
            self.show_pane(str(event.tab.id).removeprefix("tab-"), focus=False)

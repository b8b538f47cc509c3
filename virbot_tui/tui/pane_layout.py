"""Where the panes go: all on screen at 120×40 or more, one at a time below that, chosen with F2–F6 or tabs (with
the preview beside it, ctrl+t)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from textual.widgets import Tab, Tabs

from .commands import PANES
from .panes.pane import Pane
from .panes.points_pane import PointsPane

if TYPE_CHECKING:
    from textual.app import App

# Below this size the panes take turns on the screen.
WIDE_LAYOUT = (118, 34)


class PaneLayout:
    """Where the panes go, owned by the app (``app.pane_layout``), whose resize, tab and pane actions call these.

    It needs of the app only what any Textual app has: its classes (``-narrow`` below WIDE_LAYOUT, ``-split``
    with the preview beside the pane shown; app.tcss lays the panes out by them), its screen and its queries.
    It keeps which pane is shown (``shown``), the one on screen at small sizes."""

    def __init__(self, app: App) -> None:
        self.app = app
        self.shown = PointsPane.PANE_ID

    def fit(self, width: int, height: int) -> None:
        """Lay the panes out for a screen of this size."""
        narrow = width < WIDE_LAYOUT[0] or height < WIDE_LAYOUT[1]
        if narrow != self.narrow:
            self.app.set_class(narrow, "-narrow")
            if narrow:
                self._add_tabs()
                self._mark_shown()

    def _add_tabs(self) -> None:
        """The tabs that choose the pane at small sizes, made the first time they are needed."""
        app = self.app
        if not app.query("#pane-tabs"):
            tabs = Tabs(
                *(Tab(f"{pane.PANE_KEY.upper()} {pane.PANE_TITLE}", id=f"tab-{pane.PANE_ID}") for pane in PANES),
                # the pane shown (the focused one, when the terminal shrinks), not the first tab: the tabs tell
                # which one they activate as they mount, and it is brought forward
                active=f"tab-{self.shown}",
                id="pane-tabs",
            )
            tabs.can_focus = False  # for the mouse: the keys are F2–F6
            app.screen.mount(tabs, before="#panes")
            app.call_after_refresh(lambda: self.show(self.shown, focus=False))

    @property
    def narrow(self) -> bool:
        """Whether one pane shows at a time (the screen is smaller than WIDE_LAYOUT)."""
        return self.app.has_class("-narrow")

    def pane(self, pane_id: str) -> Pane:
        return self.app.query_one(f"#{pane_id}", Pane)

    def show(self, pane_id: str, focus: bool = True) -> None:
        """Bring a pane forward (the only one shown at small sizes) and focus it."""
        self.shown = pane_id
        if self.narrow:
            self._mark_shown()
        for tabs in self.app.query("#pane-tabs").results(Tabs):
            if tabs.query(f"#tab-{pane_id}"):  # the tabs are made at the first small size, and mount after
                with tabs.prevent(Tabs.TabActivated):
                    tabs.active = f"tab-{pane_id}"
        if focus:
            # At once, not after this event (as Widget.focus does): the keys typed next go to the pane.
            self.app.screen.set_focus(self.pane(pane_id).main_widget)

    def _mark_shown(self) -> None:
        """Mark the shown pane and its containers for the one-pane layout (restyling is not free: only then)."""
        panes = self.app.query_one("#panes")
        for shown in panes.query(".-shown"):
            shown.remove_class("-shown")
        node = self.pane(self.shown)
        while node is not panes:
            node.add_class("-shown")
            node = node.parent  # type: ignore[assignment]

    def toggle_split(self) -> None:
        """At small sizes, the preview beside the pane shown (to see the arm while jogging or editing), or not."""
        app = self.app
        app.toggle_class("-split")
        if not self.narrow:
            app.notify("the preview is beside the panes at this size; below 118×34 ctrl+t puts it there")
        else:
            app.notify("the preview beside the pane" if app.has_class("-split") else "one pane at a time")

    def tab_activated(self, event: Tabs.TabActivated) -> None:
        if event.tabs.id == "pane-tabs":
            self.show(str(event.tab.id).removeprefix("tab-"), focus=False)

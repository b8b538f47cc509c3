"""Keys in the order they were typed, however fast they come (a held key, a paste of keys, tmux's send-keys).

Textual runs a widget's own key bindings (an editor's arrows and backspace, an input's enter) only once the
key has bubbled up to the app, behind the keys that came after it (textual#6605): a backspace in a burst lands
after the characters that followed it, and an arrow pressed just before a key that moves the focus runs in
the widget focused next. A widget with :class:`InlineBindings` runs them as the key reaches it, in turn with
its typing. The app's other defences against bursts: keys that act on the panes are priority bindings, run
as the app reads them; focus moves at once; dialogs are on screen, focused, before the next key is read.

A paste the terminal does not bracket sends a tab as the tab key, which moves the focus out of the program
editor (losing the tab, and sending the rest of the paste to the next pane as its keys): :class:`BurstTabs`
tells a tab in a burst of text from one a person presses.
"""

from __future__ import annotations

import math

from textual import events

# A tab within this long of a key typed as text is text: the keys of one burst (a paste the terminal does not
# bracket, tmux's send-keys) come well under a millisecond apart, ~10 ms at most on a busy machine (by their
# Key.time, when the terminal driver read them); a person's key and the tab after it, 50 ms or more.
TAB_IN_BURST_S = 0.025


class InlineBindings:
    """Mixed into a widget (before its Textual class): its own bindings run where the key arrives."""

    async def on_key(self, event: events.Key) -> None:
        for binding in self._bindings.key_to_bindings.get(event.key, ()):  # type: ignore[attr-defined]
            if not binding.priority and await self.app.run_action(binding.action, self):  # type: ignore[attr-defined]
                event.prevent_default()  # the Textual class's own handler does not see it
                event.stop()  # nor does the app, which would run the binding a second time
                return


class BurstTabs:
    """Mixed into a TextArea whose tab moves the focus (the program editor), which calls :meth:`burst_tab`
    first in its key handler: a tab within TAB_IN_BURST_S of the text typed before it, or of the text after it
    (a paste that starts with a tab), is a tab character, as a bracketed paste keeps it. A tab on its own moves
    the focus, and keys typed after it that reached here before it moved go where it went."""

    _typed_at = -math.inf  # the Key.time of the last key typed as text
    _held_tab: float | None = None  # a tab that came alone: the focus moves, unless text follows at once
    _tab_left_at: float | None = None  # a held tab moved the focus: the keys typed after it are passed on

    async def burst_tab(self, event: events.Key, text: bool) -> bool:
        """Whether this took the key: a tab, a key typed after a tab that moved the focus, or one that makes a
        held tab a person's (``text``: whether the key types text here)."""
        if self._tab_left_at is not None and event.time > self._tab_left_at and await self._pass_on(event):
            return True  # typed after a tab that moved the focus, but sent here before it moved
        if self._held_tab is not None:
            held, self._held_tab = self._held_tab, None
            if text and event.time - held <= TAB_IN_BURST_S:  # text at once: the tab began a paste
                self.type_text("\t")
                self._typed_at = held
            else:  # a person's tab: the focus moves, and this key goes where it went
                self._tab_moves_focus(held)
                if await self._pass_on(event):
                    return True
        typed_at = self._typed_at
        if text:
            self._typed_at = event.time
        if event.key != "tab" or not text:
            return False
        event.prevent_default()
        event.stop()
        if event.time - typed_at <= TAB_IN_BURST_S:
            self.type_text("\t")
        else:  # held until the keys the app has sent here by then are handled: text among them makes it text
            self._typed_at = typed_at
            self._held_tab = event.time
            self.app.call_later(self.call_later, self.release_tab, event.time)  # type: ignore[attr-defined]
        return True

    def type_text(self, text: str) -> None:
        """Type ``text`` at the cursor, as the TextArea types a key."""
        self.replace(text, *self.selection, maintain_selection_offset=False)  # type: ignore[attr-defined]

    def release_tab(self, held: float) -> None:
        """The tab held since ``held`` came alone (if it is still held): move the focus, as a tab does."""
        if self._held_tab == held:
            self._held_tab = None
            self._tab_moves_focus(held)

    def _tab_moves_focus(self, held: float) -> None:
        if self.has_focus:  # type: ignore[attr-defined]
            self._tab_left_at = held
            self.screen.focus_next()  # type: ignore[attr-defined]

    async def _pass_on(self, event: events.Key) -> bool:
        """Hand a key typed after a tab that moved the focus to the widget focused now, as the app would have
        (whether it did: not when the focus came back here)."""
        focused = self.screen.focused  # type: ignore[attr-defined]
        if focused is None or focused is self:
            return False
        event.prevent_default()
        event.stop()
        # What the app does with a key it reads: its priority bindings (a pane's keys), or on to the focus.
        if not await self.app._check_bindings(event.key, priority=True):  # type: ignore[attr-defined]
            key = events.Key(event.key, event.character)
            key.time = event.time
            focused._forward_event(key)  # marked as forwarded: the app does not forward it again
        return True

    def on_focus(self) -> None:
        self._tab_left_at = None

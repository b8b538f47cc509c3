"""Keys in the order they were typed, however fast they come (a held key, a paste of keys, tmux's send-keys).

Textual runs a widget's own key bindings (an editor's arrows and backspace, an input's enter) only once the
key has bubbled up to the app, behind the keys that came after it (textual#6605): a backspace in a burst lands
after the characters that followed it, and an arrow pressed just before a key that moves the focus runs in
the widget focused next. A widget with :class:`InlineBindings` runs them as the key reaches it, in turn with
its typing. The app's other defences against bursts: keys that act on the panes are priority bindings, run
as the app reads them; focus moves at once; dialogs are on screen, focused, before the next key is read.
"""

from __future__ import annotations

from textual import events


class InlineBindings:
    """Mixed into a widget (before its Textual class): its own bindings run where the key arrives."""

    async def on_key(self, event: events.Key) -> None:
        for binding in self._bindings.key_to_bindings.get(event.key, ()):  # type: ignore[attr-defined]
            if not binding.priority and await self.app.run_action(binding.action, self):  # type: ignore[attr-defined]
                event.prevent_default()  # the Textual class's own handler does not see it
                event.stop()  # nor does the app, which would run the binding a second time
                return

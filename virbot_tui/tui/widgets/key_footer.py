"""The footer: the keys that matter most where the focus is, as many as fit, none cut in half.

Textual's footer lists every shown key of the focused pane and then the app's, and what does not fit runs
off the screen's edge: at 80 columns the run and the help would be the first to go. This one gives the room
first to the app's first keys (help, run, the playback rate), then to the focused pane's shown keys in the
order the pane declares them, then to the app's others; it stops at the first that does not fit, so a key
never takes the place of one that matters more. Every key is still in the help (F1) and the palette (ctrl+p).
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import groupby

from rich.cells import cell_len
from textual.app import ComposeResult
from textual.binding import Binding
from textual.events import Resize
from textual.widgets import Footer
from textual.widgets._footer import FooterKey, FooterLabel, KeyGroup

# The app's keys in the footer, by action, in the order they get the room and are shown.
APP_KEYS = ("help", "run", "slower", "faster", "stop", "save", "quit", "undo", "redo")
FIRST_APP_KEYS = 4  # help, run and the rate's pair come before the pane's keys


@dataclass(frozen=True)
class Entry:
    """One item of the footer: a key, or a group of keys under one label (the playback rate's < >)."""

    keys: tuple[tuple[Binding, bool, str], ...]  # a binding, whether it is enabled, its tooltip
    group: Binding.Group | None
    rank: int | None  # the app's key's place in APP_KEYS; None for the pane's


class KeyFooter(Footer):
    def compose(self) -> ComposeResult:
        if not self._bindings_ready:
            return
        entries = self.entries()
        palette = self.palette_key()
        room = self.size.width - (self.width_of_key(palette[0]) if palette else 0)
        shown = set()
        for entry in self.by_importance(entries):
            width = self.width_of(entry)
            if width > room:
                break
            room -= width
            shown.add(id(entry))
        # the pane's keys first, where the focus is, then the app's in the order of APP_KEYS
        for entry in sorted(entries, key=lambda entry: -1 if entry.rank is None else entry.rank):
            if id(entry) in shown:
                yield from self.draw(entry)
        if palette is not None:
            binding, enabled = palette
            yield FooterKey(
                binding.key,
                self.app.get_key_display(binding),
                binding.description,
                binding.action,
                classes="-command-palette",
                disabled=not enabled,
                tooltip=binding.tooltip or binding.description,
            )

    def entries(self) -> list[Entry]:
        """The shown keys, one entry per action (a key bound twice shows once) or per group."""
        actions: dict[str, list[tuple[Binding, bool, str]]] = {}
        ranks: dict[str, int | None] = {}
        for node, binding, enabled, tooltip in self.screen.active_bindings.values():
            if not binding.show:
                continue
            actions.setdefault(binding.action, []).append((binding, enabled, tooltip))
            name = binding.action.split("(")[0]
            ranks[binding.action] = APP_KEYS.index(name) if node is self.app and name in APP_KEYS else None
        entries = []
        for group, grouped in groupby(actions, key=lambda action: actions[action][0][0].group):
            names = list(grouped)
            if group is not None and len(names) > 1:
                entries.append(Entry(tuple(actions[name][0] for name in names), group, ranks[names[0]]))
            else:
                entries += [Entry((actions[name][0],), None, ranks[name]) for name in names]
        return entries

    @staticmethod
    def by_importance(entries: list[Entry]) -> list[Entry]:
        """The app's first keys, the pane's in their order (the sort is stable), the app's others."""

        def importance(entry: Entry) -> tuple[int, int]:
            if entry.rank is None:
                return (1, 0)
            return (0 if entry.rank < FIRST_APP_KEYS else 2, entry.rank)

        return sorted(entries, key=importance)

    def palette_key(self) -> tuple[Binding, bool] | None:
        if not (self.show_command_palette and self.app.ENABLE_COMMAND_PALETTE):
            return None
        active = self.screen.active_bindings.get(self.app.COMMAND_PALETTE_BINDING)
        return None if active is None else (active.binding, active.enabled)

    def width_of_key(self, binding: Binding) -> int:
        """A key with its description: a cell of padding either side of the key, one after the words."""
        return cell_len(self.app.get_key_display(binding)) + cell_len(binding.description) + 3

    def width_of(self, entry: Entry) -> int:
        if entry.group is None:
            return self.width_of_key(entry.keys[0][0])
        # each key with a cell of margin between them and around them, then the label and its margin
        keys = sum(cell_len(self.app.get_key_display(binding)) + 1 for binding, _, _ in entry.keys)
        return keys + cell_len(entry.group.description) + 2

    def draw(self, entry: Entry) -> ComposeResult:
        if entry.group is None:
            binding, enabled, tooltip = entry.keys[0]
            yield FooterKey(
                binding.key,
                self.app.get_key_display(binding),
                binding.description,
                binding.action,
                disabled=not enabled,
                tooltip=tooltip,
            ).data_bind(compact=Footer.compact)
            return
        with KeyGroup(classes="-compact" if entry.group.compact else ""):
            for binding, enabled, tooltip in entry.keys:
                yield FooterKey(
                    binding.key,
                    self.app.get_key_display(binding),
                    "",
                    binding.action,
                    disabled=not enabled,
                    tooltip=tooltip or binding.description,
                    classes="-grouped",
                ).data_bind(compact=Footer.compact)
        yield FooterLabel(entry.group.description)

    def on_resize(self, event: Resize) -> None:
        if self._bindings_ready:
            self.call_after_refresh(self.recompose)

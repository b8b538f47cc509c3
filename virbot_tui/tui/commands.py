"""Every action of the app in one list, read from the bindings: the command palette and the help show it.

The bindings are the only place an action is declared, so a key, its footer label, its palette entry and
its help line cannot drift apart.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from textual.binding import Binding
from textual.command import DiscoveryHit, Hit, Hits, Provider
from textual.markup import escape

from .dialogs.screens import HelpGroup
from .panes.control_points_pane import ControlPointsPane
from .panes.editor_pane import EditorPane
from .panes.pane import Pane
from .panes.parameters_pane import ParametersPane
from .panes.points_pane import PointsPane
from .panes.preview_pane import PreviewPane

if TYPE_CHECKING:
    from .app import VirbotApp

INTRODUCTION = """\
[b]virbot[/b] programs the Scorbot ER-4PC offline. Teach postures in [b]Points[/b] (jog the joints, or the \
gripper along x, y, z, pitch and roll — j switches —, or go to a Cartesian pose, then record), send them to \
[b]Control points[/b], check they are reachable with an approach, and press g there to write a GS line into the \
[b]Program[/b]. ctrl+z undoes any change to the workspace, ctrl+y redoes it. The [b]Preview[/b] shows the whole \
path, the draft curve through the control points and the arm, or (v) the joints against time. F7 runs the \
program in real time, < and > slower and faster: a path the arm cannot follow runs to the first sample it \
cannot take and stops there, saying why; a program with other errors does not start.

Program statements end with ';' and # starts a comment:
  GS <approach> P1 P2 P3 P4 …;   smooth curve, 4 points or more
  GP [<approach>] P5;            straight line to a point
  GC [<approach>] END VIA;       arc from the arm through VIA to END
  HOME;  OPEN;  CLOSE;  SPEED <TCP mm/s>;  WAIT <seconds>;
Approaches: FRONT (pitch 0°), UP (from above), BACK (pitch 180°), FIXED (keep the arm's), FREE (the points' own).
Every action is also in the command palette (ctrl+p)."""


PANES: tuple[type[Pane], ...] = (PointsPane, ControlPointsPane, EditorPane, PreviewPane, ParametersPane)


@dataclass(frozen=True)
class Action:
    scope: str  # "Global" or a pane's title
    pane: type[Pane] | None
    binding: Binding

    @property
    def title(self) -> str:
        return f"{self.scope}: {self.binding.description}"


def all_actions(app_class: type[VirbotApp]) -> list[Action]:
    """The app's own actions, then each pane's, one entry per action."""
    actions = [Action("Global", None, binding) for binding in _bindings(app_class.BINDINGS)]
    for pane in PANES:
        actions += [Action(pane.PANE_TITLE, pane, binding) for binding in _bindings(pane.BINDINGS)]
    return actions


def _bindings(declared) -> list[Binding]:
    """One binding per action, of those with a description. A binding in a footer group without an id is left
    out: it is one of the faces a key shows in turns (the playback rate's), and the key's own binding is listed."""
    seen: set[str] = set()
    unique = []
    for binding in declared:
        if (
            isinstance(binding, Binding)
            and binding.description
            and (binding.group is None or binding.id is not None)
            and binding.action not in seen
        ):
            seen.add(binding.action)
            unique.append(binding)
    return unique


def key_names(app: VirbotApp, binding: Binding) -> str:
    """The binding's keys as the footer names them: ``^s``, ``F7``, ``d, delete``."""
    return binding.key_display or ", ".join(
        app.get_key_display(Binding(key, binding.action)) for key in binding.key.split(",")
    )


def help_groups(app: VirbotApp) -> list[HelpGroup]:
    """The keys of the app and of each pane, with those of the widgets inside the pane (enter in a list)."""
    groups: dict[str, list[tuple[str, str, str]]] = {}
    shown = [(action.scope, action.binding) for action in all_actions(type(app))]
    shown += [(pane.PANE_TITLE, binding) for pane in PANES for binding in _bindings(pane.HELP_ALSO)]
    for scope, binding in shown:
        groups.setdefault(scope, []).append((key_names(app, binding), binding.description, binding.tooltip))
    order = ["Global", *(pane.PANE_TITLE for pane in PANES)]
    return [HelpGroup(scope, groups[scope]) for scope in order if scope in groups]


class ActionsProvider(Provider):
    """Offers every action of the app and its panes in the command palette."""

    def _actions(self) -> list[Action]:
        return all_actions(type(self.app))  # type: ignore[arg-type]

    async def discover(self) -> Hits:
        for action in self._actions():
            yield DiscoveryHit(action.title, self._runner(action), help=self._help(action))

    async def search(self, query: str) -> Hits:
        matcher = self.matcher(query)
        for action in self._actions():
            score = matcher.match(action.title)
            if score > 0:
                yield Hit(score, matcher.highlight(action.title), self._runner(action), help=self._help(action))

    def _help(self, action: Action) -> str:
        """Under the title: the key, so that the palette teaches it, and what the action does."""
        keys = key_names(self.app, action.binding)  # type: ignore[arg-type]
        return escape(f"{keys} · {action.binding.tooltip}" if action.binding.tooltip else keys)  # it is markup

    def _runner(self, action: Action):
        async def run() -> None:
            await self.app.run_palette_action(action)  # type: ignore[attr-defined]

        return run

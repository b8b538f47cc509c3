"""The virbot app: Points, Control Points, Parameters, the program editor and the preview, in a terminal.

The app owns the state: the session (the workspace, the typed program, the arm) and what planning made of it.
It sends that state down as reactive attributes bound to the panes (``data_bind``), which draw only from
what they are given; panes send messages up to ask for changes. Every workspace edit is applied in one
place, :meth:`VirbotApp.apply_edit`; planning runs in worker threads, after the first frame is on screen.

At 120×40 or more every pane is on screen; below that one pane shows at a time, chosen with F2–F6 or the
tabs. Run with ``python -m virbot_tui.tui.app FILE``, or through ``virbot FILE``.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.events import Resize
from textual.message import Message
from textual.reactive import var
from textual.widgets import Tabs

from .. import __version__
from ..core import Approach, TaughtPoint
from ..core.collision import Obstacle, World
from ..core.errors import EditRefused, describe_bug
from ..core.visible import ShownLines, visible
from ..core.workspace import Parameters
from .app_bindings import APP_BINDINGS
from .commands import INTRODUCTION, ActionsProvider, help_groups
from .dialogs.screens import HelpScreen
from .latest_only import LatestOnly
from .pane_layout import PaneLayout
from .panes.control_points_pane import ControlPointsPane
from .panes.editor_pane import EditorPane
from .panes.pane import Pane
from .panes.parameters_pane import ParametersPane
from .panes.points_pane import PointsPane
from .panes.preview_pane import PreviewPane
from .playback import Playback
from .state import edits
from .state.draft import Draft, draft_is_small, draft_job, program_job
from .state.edits import Edit, Part, Step
from .state.jog import cartesian_step, joint_step
from .state.run_controller import IDLE, ArmFrame, RunState
from .state.session import FailedFile, OpenFailed, ProgramText, Session, empty_session, open_session
from .widgets.key_footer import KeyFooter
from .widgets.status_bar import StatusBar, TitleBar
from .workspace_files import WorkspaceFiles

if TYPE_CHECKING:
    from textual.notifications import SeverityLevel

    from ..core.check import CheckResult

TYPING_PAUSE_S = 0.15
PROGRAM_PARTS: frozenset[Part] = frozenset({"points", "parameters", "obstacles", "program", "file"})
DRAFT_PARTS: frozenset[Part] = frozenset({"points", "control_points", "parameters", "approach", "obstacles", "file"})
EVERYTHING: frozenset[Part] = PROGRAM_PARTS | DRAFT_PARTS


class VirbotApp(App[int]):
    CSS_PATH = "app.tcss"
    TITLE = "virbot"
    COMMANDS = App.COMMANDS | {ActionsProvider}
    BINDINGS = APP_BINDINGS

    # The state the panes draw from, bound to theirs in compose. ``var``: the app itself has nothing to repaint.
    points: var[dict[str, TaughtPoint]] = var(dict)
    control_points: var[tuple[str, ...]] = var(tuple)
    parameters: var[Parameters] = var(Parameters)
    approach = var(Approach.FRONT)
    program = var(ProgramText("", 1, 1))
    posture: var[tuple[float, ...]] = var(tuple)  # the arm's joints, degrees
    obstacles: var[tuple[Obstacle, ...]] = var(tuple)  # the workspace's boxes (the table is always there)
    failed: var[FailedFile | None] = var(None)  # the file that could not be opened, and why
    plan: var[CheckResult | None] = var(None, always_update=True)  # the newest check of the program
    draft: var[Draft | None] = var(None)  # the newest check of the Control Points list
    planning = var(False)
    run_state: var[RunState] = var(IDLE)
    run_pending = var(False)  # F7 was pressed and waits for the plan of what was just typed
    arm: var[ArmFrame] = var(ArmFrame)  # the posture and the run state together, for the preview
    playback_rate = var(1.0)  # one of PLAYBACK_RATES: the run's seconds per second of the wall clock
    # The app's own choice, kept while it runs (not in the workspace): r records Cartesian poses, not joints.
    record_cartesian = var(False)
    editor_pane: EditorPane  # made in compose: the program is read from its editor

    def __init__(
        self, path: Path | None = None, *, bundled_demo: bool = False, clock: Callable[[], float] = time.monotonic
    ) -> None:
        """``clock``: the wall clock's seconds, which a run plays by (the tests give a fake one)."""
        super().__init__()
        self.open_problem: OpenFailed | None = None
        try:
            # Read only: parsing it for editing (tomlkit, ten times the reading) waits for the first frame.
            self.session = open_session(path, bundled_demo=bundled_demo, editable=False) if path else empty_session()
        except OpenFailed as problem:
            self.open_problem = problem
            self.session = empty_session(path, problem)
        self.clock = clock
        # The app's concerns with state of their own, each told what it needs of the app (see their Host
        # protocols); the app's actions and handlers below hand their keys and events to them.
        self.playback = Playback(self)  # the run: F7, F8, < and >
        self.files = WorkspaceFiles(self)  # save, save as, open, new, quit
        self.pane_layout = PaneLayout(self)  # where the panes go, and which one shows at small sizes
        self._jog_refused = ""  # why the last jog was refused, while the next ones are refused alike
        self.program_planner: LatestOnly[CheckResult] = LatestOnly(
            self,
            "program",
            lambda: program_job(self.session),
            self._program_planned,
            self._planning_failed,
            self._busy_changed,
        )
        self.draft_planner: LatestOnly[Draft] = LatestOnly(
            self,
            "draft",
            lambda: draft_job(self.session),
            self._draft_planned,
            self._planning_failed,
            self._busy_changed,
            lambda: draft_is_small(self.session),
        )
        self.publish(EVERYTHING)
        self.move_arm(self.session.posture)

    def compose(self) -> ComposeResult:
        robot = self.session.robot
        app = VirbotApp
        yield TitleBar(id="title").data_bind(App.sub_title)
        with Horizontal(id="panes"):
            with Vertical(id="work"):
                yield PointsPane(robot).data_bind(
                    app.points,
                    app.parameters,
                    app.posture,
                    app.control_points,
                    app.program,
                    app.obstacles,
                    app.record_cartesian,
                )
                self.editor_pane = EditorPane().data_bind(
                    app.program, app.plan, app.run_state, app.run_pending, app.failed
                )
                yield self.editor_pane
                with Horizontal(id="lower"):
                    yield ControlPointsPane(self.approach).data_bind(
                        app.control_points, app.approach, app.draft, app.parameters, app.points
                    )
                    yield ParametersPane(self.parameters).data_bind(app.parameters)
            yield PreviewPane(robot).data_bind(app.plan, app.draft, app.arm, app.parameters, app.obstacles, app.points)
        yield StatusBar(id="status").data_bind(app.plan, app.planning, app.run_state, app.playback_rate)
        yield KeyFooter()

    def check_action(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        if action in ("slower", "faster"):
            return self.playback.rate_action_state(action, parameters)
        if action == "show_pane":
            # Not behind a dialog: the focus would move to a pane under it, which would then take its keys.
            return not self.screen.is_modal
        return True

    def get_key_display(self, binding: Binding) -> str:
        display = super().get_key_display(binding)
        return display.upper() if display[:1] == "f" and display[1:].isdigit() else display

    def on_mount(self) -> None:
        self.session.follow_editor(self._editor_text)
        self.update_title()
        self.pane_layout.fit(self.size.width, self.size.height)
        self.pane_layout.show(PointsPane.PANE_ID)
        self.call_after_refresh(self.after_first_frame)
        if self.open_problem is not None:
            self.files.tell_open_problem(self.open_problem)
        elif self.session.new_file:
            name = self.session.display_name
            self.notify(f"{name} does not exist yet: this is a new workspace, ctrl+s saves it there")

    def after_first_frame(self) -> None:
        """What the first frame does not wait for: the document to edit, then planning."""
        try:
            self.session.make_editable()
        except OpenFailed as problem:  # as opening it would have said: it is shown, not edited
            path = self.session.workspace.path
            self.open_problem = problem
            self.session = empty_session(path, problem)
            self.session.follow_editor(self._editor_text)
            self.publish(EVERYTHING)
            self.files.tell_open_problem(problem)
        self.plan_everything()

    def notify(
        self,
        message: str,
        *,
        title: str = "",
        severity: SeverityLevel = "information",
        timeout: float | None = None,
        markup: bool = False,
    ) -> None:
        """Tell the user something in a toast: one at a time, the newest (eight quick undos would cover half
        the panes otherwise), with file and point names' escape sequences spelt out and no markup read in them
        unless asked for (a :class:`ShownLines` message keeps its line breaks: each line is already visible)."""
        self.clear_notifications()
        shown = message if isinstance(message, ShownLines) else visible(message)
        super().notify(shown, title=visible(title), severity=severity, timeout=timeout, markup=markup)

    # -- the state sent down -----------------------------------------------------------------------------------

    def publish(self, parts: frozenset[Part]) -> None:
        """Send the session's state down: a reactive attribute that did not change tells no pane."""
        session, workspace = self.session, self.session.workspace
        if parts & {"points", "file"}:
            self.points = dict(workspace.points)
        if parts & {"control_points", "file"}:
            self.control_points = tuple(workspace.control_points)
        if parts & {"parameters", "file"}:
            self.parameters = workspace.parameters
        if parts & {"approach", "file"}:
            self.approach = session.approach
        if parts & {"obstacles", "file"}:
            self.obstacles = tuple(workspace.obstacles)
        if "file" in parts:
            self.failed = session.failed
        self.program = session.program  # an edit anywhere above the program moves its first line
        self.update_title()

    def move_arm(self, joints: np.ndarray, run: RunState | None = None) -> None:
        """Put the arm at ``joints``; a run's frame gives its state with them, and the preview gets both at once."""
        self.session.posture = np.array(joints, dtype=float)
        moved = tuple(self.session.posture.tolist()) != self.posture
        self.posture = tuple(self.session.posture.tolist())
        if run is not None:
            self.run_state = run
        elif moved:
            self.arm = ArmFrame(self.posture, self.run_state)

    def watch_run_state(self, state: RunState) -> None:
        self.arm = ArmFrame(self.posture, state)

    def update_title(self) -> None:
        session = self.session
        marker = " ●" if session.dirty else ""
        demo = " (bundled demo: save as to keep changes)" if session.bundled_demo else ""
        self.sub_title = f"{session.display_name}{marker}{demo}"

    # -- what panes ask for ----------------------------------------------------------------------------------

    def answer(self, request: Message) -> None:
        """A pane's request, answered at once (:meth:`Pane.ask`): the keys typed behind it see what it did."""
        answers: dict[type[Message], Callable] = {
            Pane.EditRequested: self.edit_requested,
            EditorPane.ProgramTyped: self.program_typed,
            ControlPointsPane.StatementWritten: self.statement_written,
            PointsPane.Jogged: self.jogged,
            PointsPane.RecordRequested: self.record_requested,
            PointsPane.RecordFormToggled: self.record_form_toggled,
            PointsPane.MoveRequested: self.move_requested,
        }
        answers[type(request)](request)

    def edit_requested(self, message: Pane.EditRequested) -> None:
        problem = self.apply_edit(message.edit)
        if message.outcome is not None:
            message.outcome.set_result(problem)
        elif problem is not None:
            self.notify(problem, severity="error")

    def apply_edit(self, edit: Edit) -> str | None:
        """Change the workspace: every edit comes here, in the order asked. The reason it is refused, or None."""
        try:
            done = self.session.apply(edit)
        except EditRefused as refusal:
            return str(refusal)
        except Exception as error:  # a bug, not a refusal: said as one, and the app keeps the user's work
            return bug_report(error)
        if done is not None:
            self.show_changes(edit.parts)
            if done.announce:
                self.notify(done.announce)
        return None

    def show_changes(self, parts: frozenset[Part]) -> None:
        self.publish(parts)
        self.replan(parts)

    def action_undo(self) -> None:
        # Behind the edits the keys before it asked for (they wait in the app's queue), not ahead of them.
        self.call_later(self._cross_history, lambda: self.session.undo(), "undid", "nothing to undo")

    def action_redo(self) -> None:
        self.call_later(self._cross_history, lambda: self.session.redo(), "redid", "nothing to redo")

    def _cross_history(self, cross: Callable[[], Step | None], verb: str, nothing: str) -> None:
        try:
            step = cross()
        except EditRefused as refusal:
            self.notify(f"cannot undo or redo that: {refusal}", severity="error")
            return
        except Exception as error:  # a bug: said as one, the history as it was
            self.notify(bug_report(error), severity="error", title="internal error")
            return
        if step is None:
            self.notify(nothing)
            return
        self.show_changes(step.edit.parts)
        self.notify(f"{verb}: {step.label}")

    def _editor_text(self) -> str | None:
        return self.editor_pane.typed_text

    def program_typed(self, request: Message) -> None:
        if self.session.catch_up():
            self.program = self.session.program
            self.replan(frozenset(), typing=True)
            self.update_title()

    def statement_written(self, message: ControlPointsPane.StatementWritten) -> None:
        self.pane_layout.show(EditorPane.PANE_ID)
        self.editor_pane.insert_statement(message.statement)

    def jogged(self, message: PointsPane.Jogged) -> None:
        if self.refuse_while_running():
            return
        session = self.session
        world = World(session.workspace.obstacles)
        if message.cartesian:
            step = cartesian_step(session.robot, session.posture, message.axis, message.amount, world)
        else:
            step = joint_step(session.robot, session.posture, message.axis, message.amount, world)
        if step.joints is None:
            if step.refusal != self._jog_refused:  # a held key: once, not a pile of the same words
                self.notify(step.refusal, severity="warning")
            self._jog_refused = step.refusal
        else:
            self._jog_refused = ""
            self.move_arm(step.joints)

    def record_requested(self, request: Message) -> None:
        problem = self.apply_edit(edits.record_point(self.session.robot if self.record_cartesian else None))
        if problem is not None:
            self.notify(problem, severity="error")

    def record_form_toggled(self, request: Message) -> None:
        self.record_cartesian = not self.record_cartesian
        self.notify(f"r records {'Cartesian poses' if self.record_cartesian else 'joints'} from now on")

    def move_requested(self, message: PointsPane.MoveRequested) -> None:
        if not self.refuse_while_running():
            self.move_arm(np.array(message.joints))

    def refuse_while_running(self) -> bool:
        running = self.playback.active
        if running:
            self.notify("the arm is running the program: stop it first (F8)", severity="warning")
        return running

    # -- planning --------------------------------------------------------------------------------------------

    def plan_everything(self) -> None:
        self.program_planner.request()
        self.draft_planner.request()

    def replan(self, parts: frozenset[Part], *, typing: bool = False) -> None:
        """Plan what these changes touch again (the program after a pause, while typing)."""
        if typing:
            self.program_planner.request(delay=TYPING_PAUSE_S)
        elif parts & PROGRAM_PARTS:
            self.program_planner.request()
        if parts & DRAFT_PARTS:
            self.draft_planner.request()
        if (typing or parts & PROGRAM_PARTS) and not self.playback.active:
            self.run_state = IDLE  # the last run was of another program

    def _busy_changed(self) -> None:
        self.planning = self.program_planner.busy or self.draft_planner.busy

    def _program_planned(self, result: CheckResult) -> None:
        if self.playback.outdated_by(result):
            self.playback.stop("the program changed, so the run stopped")
            self.run_state = IDLE  # that run was of another program: the status line tells of this one
        self.plan = result
        self.playback.start_if_waiting()

    def _draft_planned(self, draft: Draft) -> None:
        self.draft = draft

    def _planning_failed(self, reason: str) -> None:
        self.notify(f"planning failed: {reason}", severity="error", title="internal error")

    # -- files -----------------------------------------------------------------------------------------------

    def replace_session(self, session: Session, said: str = "") -> None:
        """Show another workspace (opened, or a new one) in place of this one."""
        self.playback.stop()
        self.session = session
        session.follow_editor(self._editor_text)
        self.plan = None
        self.draft = None
        self.run_state = IDLE
        self.publish(EVERYTHING)
        self.move_arm(session.posture)
        self.plan_everything()
        self.notify(said or f"opened {session.display_name}")

    async def action_export(self) -> None:
        from .dialogs.export_dialog import open_export  # the writers load when first used, not at start-up

        await open_export(self)

    def check_now(self) -> CheckResult:
        """The program as it is now, checked on the spot (what an export must write, typed a moment ago too)."""
        return program_job(self.session)()

    # -- help and the palette ----------------------------------------------------------------------------------

    async def action_help(self) -> None:
        if not isinstance(self.screen, HelpScreen):
            await self.push_screen(HelpScreen(INTRODUCTION, help_groups(self)))

    async def run_palette_action(self, action) -> None:
        if action.pane is None:
            await self.run_action(action.binding.action)
            return
        self.pane_layout.show(action.pane.PANE_ID)
        await self.pane_layout.pane(action.pane.PANE_ID).run_action(action.binding.action)

    # -- the keys and events of the app's concerns: Textual looks for them on the app --------------------------

    def action_run(self) -> None:
        editor = self.editor_pane.editor
        if self.focused is editor:  # after the keys typed just before F7, which F7 is read ahead of
            self.playback.run_or_pause_after(editor.call_later)
        else:
            self.playback.run_or_pause()

    def action_stop(self) -> None:
        self.playback.stop()

    def action_slower(self, shown_at: int | None = None) -> None:
        self.playback.step_rate(-1)

    def action_faster(self, shown_at: int | None = None) -> None:
        self.playback.step_rate(1)

    def watch_playback_rate(self, rate: float) -> None:
        self.playback.rate_changed(rate)

    async def action_save(self) -> None:
        await self.files.save_or_ask()

    async def action_save_as(self) -> None:
        await self.files.save_as()

    async def action_open(self) -> None:
        await self.files.open()

    async def action_new(self) -> None:
        await self.files.new()

    async def action_quit(self) -> None:
        await self.files.quit()

    def on_resize(self, event: Resize) -> None:
        self.pane_layout.fit(event.size.width, event.size.height)

    def on_tabs_tab_activated(self, event: Tabs.TabActivated) -> None:
        self.pane_layout.tab_activated(event)

    def action_show_pane(self, pane_id: str) -> None:
        self.pane_layout.show(pane_id)

    def action_toggle_split(self) -> None:
        self.pane_layout.toggle_split()


def bug_report(error: Exception) -> str:
    """How the app says a bug, unlike a refusal: what failed, and that the work is still open to be saved."""
    return (
        f"internal error: {describe_bug(error)} (a bug in virbot {__version__}: please report it; "
        "nothing is lost: save your work)"
    )


def run_app(path: Path, *, bundled_demo: bool) -> int:
    """Run the app on the workspace at ``path``; the exit code (2 without a terminal to run in)."""
    # Textual reads keys from stdin and draws on stderr; without a terminal there it would spin forever.
    if not (sys.stdin.isatty() and sys.stderr.isatty()):
        print("virbot: the app needs a terminal; for scripts use virbot check, run or plot", file=sys.stderr)
        return 2
    app = VirbotApp(Path(path), bundled_demo=bundled_demo)
    app.run()
    return app.return_code or 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python -m virbot_tui.tui.app WORKSPACE.toml")
    sys.exit(run_app(Path(sys.argv[1]), bundled_demo=False))

"""The virbot app: Points, Control Points, Parameters, the program editor and the preview, in a terminal.

The app owns the session (the central state) and the panes. Panes change the session, which tells the app
at once; the app re-plans off the UI thread (a small draft inline) and tells every pane with a message what
changed and which plan or draft is new. Panes ask the app for the rest (move the arm, insert a statement)
with messages too, so they never reach into one another.

At 120×40 or more every pane is on screen; below that one pane shows at a time, chosen with F2–F6 or the
tabs. Run with ``python -m virbot_tui.tui.app FILE``, or through ``virbot FILE``.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
from textual import on
from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.events import Resize
from textual.message import Message
from textual.timer import Timer
from textual.widgets import Footer, Header, Tab, Tabs

from ..core.check import CheckResult
from ..core.collision import World
from ..core.workspace import WorkspaceError
from .commands import PANES, ActionsProvider, help_groups
from .control_points_pane import ControlPointsPane
from .editor_pane import EditorPane
from .messages import ArmMoved, DraftUpdated, InsertStatement, PlanUpdated, PostureChanged, RunUpdated, WorkspaceUpdated
from .pane import Pane
from .parameters_pane import ParametersPane
from .planning import Draft, LatestOnly, check_program, compute_draft
from .points_pane import PointsPane
from .preview_pane import PreviewPane
from .run_controller import FRAMES_PER_SECOND, RUN_SECONDS, RunController, RunState, refusal
from .screens import Choice, ConfirmScreen, HelpScreen, path_prompt
from .session import OpenFailed, Part, Session, empty_session, open_session
from .status_bar import StatusBar

# Below this size the panes take turns on the screen.
WIDE_LAYOUT = (118, 34)
TYPING_PAUSE_S = 0.15
INLINE_DRAFT_SAMPLES = 100_000  # a draft this small takes a few milliseconds: no thread for it
PROGRAM_PARTS: frozenset[Part] = frozenset({"points", "parameters", "program", "file"})
DRAFT_PARTS: frozenset[Part] = frozenset({"points", "control_points", "parameters", "approach", "file"})
EVERYTHING: frozenset[Part] = PROGRAM_PARTS | DRAFT_PARTS

INTRODUCTION = """\
[b]virbot[/b] programs the Scorbot ER-4PC offline. Teach postures in [b]Points[/b] (jog the joints or go to a \
Cartesian pose, then record), send them to [b]Control points[/b], check they are reachable with an approach, \
and press g there to write a GS line into the [b]Program[/b]. The [b]Preview[/b] shows the whole path, the \
draft curve through the control points and the arm. F7 runs the program: a path the arm cannot follow runs to \
the first sample it cannot take and stops there, saying why; a program with other errors does not start.

Program statements end with ';' and # starts a comment:
  GS <approach> P1 P2 P3 P4 …;   smooth Catmull-Rom curve through 4 or more points
  GP [<approach>] P5;            straight line to a point
  HOME;  OPEN;  CLOSE;
Approaches: FRONT (pitch 0°), UP (from above), BACK (pitch 180°), FIXED (keep the arm's), FREE (the points' own).
Every action is also in the command palette (ctrl+p)."""


class VirbotApp(App[int]):
    CSS_PATH = ["app.tcss", "screens.tcss"]
    TITLE = "virbot"
    COMMANDS = App.COMMANDS | {ActionsProvider}
    BINDINGS = [
        # Function keys are the app's own: priority keeps the editor (which binds F6 and F7) from taking them.
        Binding(
            "f1",
            "help",
            "Help",
            id="app.help",
            priority=True,
            tooltip="the keys of every pane and a word on the language",
        ),
        Binding("question_mark", "help", "Help", show=False),
        *(
            Binding(
                pane.PANE_KEY,
                f"show_pane('{pane.PANE_ID}')",
                f"Show {pane.PANE_TITLE}",
                show=False,
                priority=True,
                id=f"app.show_{pane.PANE_ID}",
            )
            for pane in PANES
        ),
        Binding(
            "f7",
            "run",
            "Run/pause",
            id="app.run",
            priority=True,
            tooltip="run the program in the preview; pause and resume it",
        ),
        Binding("f8", "stop", "Stop", id="app.stop", priority=True, tooltip="stop the run where the arm is"),
        Binding("ctrl+s", "save", "Save", id="app.save", tooltip="save the workspace (comments are kept)"),
        Binding(
            "f12",
            "save_as",
            "Save as",
            show=False,
            id="app.save_as",
            priority=True,
            tooltip="save the workspace under another file name",
        ),
        Binding("ctrl+o", "open", "Open", show=False, id="app.open", tooltip="open another workspace file"),
        Binding(
            "ctrl+q",
            "quit",
            "Quit",
            id="app.quit",
            priority=True,
            tooltip="quit (asks first when there are unsaved changes)",
        ),
    ]

    def __init__(
        self, path: Path | None = None, *, bundled_demo: bool = False, run_seconds: tuple[float, float] = RUN_SECONDS
    ) -> None:
        super().__init__()
        self.open_problem: OpenFailed | None = None
        self.failed_path = path
        try:
            self.session = open_session(path, bundled_demo=bundled_demo) if path else empty_session()
        except OpenFailed as problem:
            self.open_problem = problem
            self.session = empty_session()
            self.session.file_diagnostics = problem.diagnostics
        self.run_seconds = run_seconds
        self.result: CheckResult | None = None
        self.runner: RunController | None = None
        self._run_timer: Timer | None = None
        self._run_when_planned = False
        self.shown_pane = PointsPane.PANE_ID
        self.program_planner: LatestOnly[CheckResult] = LatestOnly(
            self, "program", self._prepare_program, self._program_planned, self._planning_failed
        )
        self.draft_planner: LatestOnly[Draft] = LatestOnly(
            self, "draft", self._prepare_draft, self._draft_planned, self._planning_failed, self._draft_is_small
        )

    @property
    def session(self) -> Session:
        return self._session

    @session.setter
    def session(self, session: Session) -> None:
        session.listener = self.session_changed
        self._session = session

    def compose(self) -> ComposeResult:
        yield Header(show_clock=False)
        yield Tabs(
            *(Tab(f"{pane.PANE_KEY.upper()} {pane.PANE_TITLE}", id=f"tab-{pane.PANE_ID}") for pane in PANES),
            id="pane-tabs",
        )
        with Horizontal(id="panes"):
            with Vertical(id="work"):
                yield PointsPane()
                with Horizontal(id="lower"):
                    with Vertical(id="side"):
                        yield ControlPointsPane()
                        yield ParametersPane()
                    yield EditorPane()
            yield PreviewPane()
        yield StatusBar(id="status")
        yield Footer()

    def get_key_display(self, binding: Binding) -> str:
        display = super().get_key_display(binding)
        return display.upper() if display[:1] == "f" and display[1:].isdigit() else display

    def on_mount(self) -> None:
        self.update_title()
        self.fit_layout(self.size.width, self.size.height)
        self.show_pane(PointsPane.PANE_ID)
        self.plan_everything()
        if self.open_problem is not None:
            self.tell_open_problem()

    def tell_open_problem(self) -> None:
        problem = self.open_problem
        assert problem is not None
        listed = "\n".join(d.format(self.failed_path.name) for d in problem.diagnostics[:5])
        self.push_screen(
            ConfirmScreen(
                "The file could not be opened",
                f"{problem}\n{listed}\n\nThe file was left as it is. This is a new, empty workspace; its problems "
                "are listed under the program.",
                [Choice("OK", None, "primary")],
            )
        )

    # -- layout ----------------------------------------------------------------------------------------------

    def on_resize(self, event: Resize) -> None:
        self.fit_layout(event.size.width, event.size.height)

    def fit_layout(self, width: int, height: int) -> None:
        narrow = width < WIDE_LAYOUT[0] or height < WIDE_LAYOUT[1]
        if narrow != self.narrow:
            self.set_class(narrow, "-narrow")
            if narrow:
                self._mark_shown()

    @property
    def narrow(self) -> bool:
        return self.has_class("-narrow")

    def pane(self, pane_id: str) -> Pane:
        return self.query_one(f"#{pane_id}", Pane)

    def show_pane(self, pane_id: str, focus: bool = True) -> None:
        """Bring a pane forward (the only one shown at small sizes) and focus it."""
        self.shown_pane = pane_id
        if self.narrow:
            self._mark_shown()
        tabs = self.query_one("#pane-tabs", Tabs)
        with tabs.prevent(Tabs.TabActivated):
            tabs.active = f"tab-{pane_id}"
        if focus:
            self.pane(pane_id).main_widget.focus()

    def _mark_shown(self) -> None:
        """Mark the shown pane and its containers for the one-pane layout (restyling is not free: only then)."""
        panes = self.query_one("#panes")
        for shown in panes.query(".-shown"):
            shown.remove_class("-shown")
        node = self.pane(self.shown_pane)
        while node is not panes:
            node.add_class("-shown")
            node = node.parent  # type: ignore[assignment]

    def action_show_pane(self, pane_id: str) -> None:
        self.show_pane(pane_id)

    @on(Tabs.TabActivated, "#pane-tabs")
    def tab_chosen(self, event: Tabs.TabActivated) -> None:
        self.show_pane(str(event.tab.id).removeprefix("tab-"), focus=False)

    def update_title(self) -> None:
        session = self.session
        marker = " ●" if session.dirty else ""
        demo = " (bundled demo: save as to keep changes)" if session.bundled_demo else ""
        self.sub_title = f"{session.display_name}{marker}{demo}"

    # -- planning --------------------------------------------------------------------------------------------

    def plan_everything(self) -> None:
        self.program_planner.request()
        self.draft_planner.request()

    @property
    def planning(self) -> bool:
        return self.program_planner.busy or self.draft_planner.busy

    def _prepare_program(self) -> Callable[[], CheckResult]:
        snapshot = self.session.planning_snapshot()
        diagnostics = list(self.session.file_diagnostics)
        self.query_one(StatusBar).show_planning()
        return lambda: check_program(snapshot, diagnostics)

    def _program_planned(self, result: CheckResult) -> None:
        if self.runner is not None and self.runner.active and not _same_inputs(self.runner.result, result):
            self._finish_run(self.runner.stop(), "the program changed, so the run stopped")
        self.result = result
        self.broadcast(lambda: PlanUpdated(result))
        if self.runner is not None and self.runner.active:
            self.query_one(StatusBar).show_run(self.runner.state)  # a paused run has no frame to repaint it
        else:
            self.query_one(StatusBar).show_plan(result)
        if self._run_when_planned:
            self._run_when_planned = False
            self.start_run()

    def _prepare_draft(self) -> Callable[[], Draft]:
        session = self.session
        names = list(session.workspace.control_points)
        points = dict(session.workspace.points)
        parameters = session.workspace.parameters
        approach, robot = session.approach, session.robot
        world = World(session.workspace.obstacles)
        return lambda: compute_draft(
            names,
            points,
            approach,
            parameters.elbow,
            parameters.granularity,
            parameters.tension,
            robot,
            parameters.parameterization,
            world,
        )

    def _draft_is_small(self) -> bool:
        workspace = self.session.workspace
        return len(workspace.control_points) * workspace.parameters.granularity <= INLINE_DRAFT_SAMPLES

    def _draft_planned(self, draft: Draft) -> None:
        self.broadcast(lambda: DraftUpdated(draft))

    def _planning_failed(self, reason: str) -> None:
        self.notify(f"planning failed: {reason}", severity="error", title="internal error")

    def broadcast(self, make: Callable[[], Message]) -> None:
        """Tell every pane, each with a message of its own (a message is handled once)."""
        for pane in self.query(Pane):
            pane.post_message(make())

    # -- what panes tell the app -----------------------------------------------------------------------------

    def session_changed(self, parts: frozenset[Part]) -> None:
        """The session's listener: plan again at once (after a pause in typing) and tell the panes."""
        if "typing" in parts:
            self.program_planner.request(delay=TYPING_PAUSE_S)
        elif parts & PROGRAM_PARTS:
            self.program_planner.request()
        if parts & DRAFT_PARTS:
            self.draft_planner.request()
        if parts - {"typing"}:
            self.broadcast(lambda: WorkspaceUpdated(parts))
        self.update_title()

    @on(ArmMoved)
    def arm_moved(self, event: ArmMoved) -> None:
        if self.runner is not None and self.runner.active:
            self.notify("the arm is running the program: stop it first (F8)", severity="warning")
            return
        self.move_arm(event.joints)

    def move_arm(self, joints: np.ndarray) -> None:
        self.session.posture = np.array(joints, dtype=float)
        self.broadcast(lambda: PostureChanged(self.session.posture))

    @on(InsertStatement)
    def insert_statement(self, event: InsertStatement) -> None:
        self.show_pane(EditorPane.PANE_ID)
        self.query_one(EditorPane).insert_statement(event.statement)

    # -- running -----------------------------------------------------------------------------------------------

    def action_run(self) -> None:
        if self.runner is not None and self.runner.active:
            state = self.runner.toggle_pause()
            if self._run_timer is not None:
                (self._run_timer.pause if state.phase == "paused" else self._run_timer.resume)()
            self.show_run(state)
        elif self.program_planner.busy or self._typed_since_planned():
            self._run_when_planned = True
            self.program_planner.request()
            self.notify("planning the program: the run starts when it is done")
        else:
            self.start_run()

    def _typed_since_planned(self) -> bool:
        planned = self.result.workspace if self.result is not None else None
        return planned is not None and planned.program != self.session.program_text

    def start_run(self) -> None:
        problem = refusal(self.result)
        if problem is not None:
            self.notify(problem, severity="error", title="cannot run")
            return
        assert self.result is not None and self.result.workspace is not None
        self.runner = RunController(
            self.result, self.result.workspace.parameters.max_joint_step, seconds=self.run_seconds
        )
        self.show_run(self.runner.state)
        self._run_timer = self.set_interval(1 / FRAMES_PER_SECOND, self._run_frame, name="run")

    def _run_frame(self) -> None:
        assert self.runner is not None
        state = self.runner.advance()
        if self.runner.active:
            self.show_run(state)
        else:
            self._finish_run(state)

    def action_stop(self) -> None:
        if self.runner is not None and self.runner.active:
            self._finish_run(self.runner.stop())

    def _finish_run(self, state: RunState, why: str = "") -> None:
        if self._run_timer is not None:
            self._run_timer.stop()
            self._run_timer = None
        self.show_run(state)
        if state.phase == "failed":
            self.notify(f"line {state.line}: {state.message}", severity="error", title="the run stopped")
        elif why:
            self.notify(why, severity="warning")

    def show_run(self, state: RunState) -> None:
        assert state.joints is not None
        self.move_arm(state.joints)
        self.broadcast(lambda: RunUpdated(state))
        self.query_one(StatusBar).show_run(state)

    # -- files -----------------------------------------------------------------------------------------------

    def action_save(self) -> None:
        if self.session.must_save_as:
            self.action_save_as()
            return
        problem = self.save(None)
        if problem is not None:
            self.notify(problem, severity="error", title="not saved")

    def save(self, path: Path | None) -> str | None:
        try:
            written = self.session.save(path)
        except (ValueError, WorkspaceError) as error:
            return str(error)
        self.notify(f"saved {written.name}")
        self.update_title()
        return None

    def action_save_as(self, then: Callable[[], None] | None = None) -> None:
        session = self.session
        current = session.workspace.path
        suggestion = Path.cwd() / session.display_name if session.bundled_demo or current is None else current
        replacing: list[Path] = []

        def save_as(typed: str) -> str | None:
            if not typed.strip():
                return "type a file name"
            path = Path(typed.strip()).expanduser()
            if not path.suffix:
                path = path.with_suffix(".toml")
            if path.is_dir():
                return f"{path} is a folder: add a file name"
            if path.exists() and path != current and path not in replacing:
                replacing.append(path)
                return f"{path.name} exists: press enter again to replace it"
            problem = self.save(path)
            if problem is None and then is not None:
                self.call_later(then)
            return problem

        note = "The bundled demo is never changed: save your work under a new name." if session.bundled_demo else ""
        self.push_screen(path_prompt("Save as", str(suggestion), save_as, note))

    def action_open(self) -> None:
        self.unless_unsaved("Open another workspace", self._ask_for_file)

    def _ask_for_file(self) -> None:
        folder = self.session.workspace.path.parent if self.session.workspace.path else Path.cwd()

        def open_file(typed: str) -> str | None:
            path = Path(typed.strip()).expanduser()
            if not path.is_file():
                return f"no such file: {path}"
            try:
                session = open_session(path)
            except OpenFailed as problem:
                listed = "\n".join(d.format(path.name) for d in problem.diagnostics[:4])
                return f"{problem}; nothing was changed\n{listed}".rstrip()
            self.replace_session(session)
            return None

        self.push_screen(path_prompt("Open a workspace", f"{folder}/", open_file))

    def replace_session(self, session: Session) -> None:
        self.action_stop()
        self.session = session
        self.result = None
        self.broadcast(lambda: WorkspaceUpdated(EVERYTHING))
        self.move_arm(session.posture)
        self.plan_everything()
        self.update_title()
        self.notify(f"opened {session.display_name}")

    def unless_unsaved(self, title: str, proceed: Callable[[], None]) -> None:
        """Run ``proceed`` now, or after the user saved or chose to discard the unsaved changes."""
        if not self.session.dirty:
            proceed()
            return

        def answered(choice: str | None) -> None:
            if choice == "discard":
                proceed()
            elif choice == "save" and self.session.must_save_as:
                self.action_save_as(then=proceed)
            elif choice == "save":
                problem = self.save(None)
                if problem is None:
                    proceed()
                else:
                    self.notify(problem, severity="error", title="not saved")

        self.push_screen(
            ConfirmScreen(
                title,
                f"{self.session.display_name} has unsaved changes.",
                [Choice("Save", "save", "primary"), Choice("Discard", "discard", "error"), Choice("Cancel", None)],
            ),
            answered,
        )

    async def action_quit(self) -> None:
        self.unless_unsaved("Quit", lambda: self.exit(0))

    # -- help and the palette ----------------------------------------------------------------------------------

    def action_help(self) -> None:
        if not isinstance(self.screen, HelpScreen):
            self.push_screen(HelpScreen(INTRODUCTION, help_groups(self)))

    async def run_palette_action(self, action) -> None:
        if action.pane is None:
            await self.run_action(action.binding.action)
            return
        self.show_pane(action.pane.PANE_ID)
        await self.pane(action.pane.PANE_ID).run_action(action.binding.action)


def _same_inputs(planned: CheckResult, replanned: CheckResult) -> bool:
    """Whether two plans are of the same program, points and parameters (so the same samples)."""
    a, b = planned.workspace, replanned.workspace
    assert a is not None and b is not None
    return (a.program, a.program_line, a.parameters, a.points) == (b.program, b.program_line, b.parameters, b.points)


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

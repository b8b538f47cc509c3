"""The app's file commands: save, save as, open and quit, each asking first what it must (a name, unsaved work)."""

from __future__ import annotations

import inspect
from collections.abc import Awaitable, Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

from ..core.errors import EditRefused
from ..core.workspace import SaveRefused, WorkspaceError, check_save_target
from .dialogs.screens import Choice, ConfirmScreen, path_prompt
from .state.session import OpenFailed, empty_session, open_session

if TYPE_CHECKING:
    from textual.screen import Screen

    from .state.session import Session

Then = Callable[[], Awaitable[None] | None]  # what to do once a file action is done (it may be a coroutine)


class FilesHost(Protocol):
    """What the file commands need of the app that owns them (VirbotApp is one)."""

    session: Session  # the workspace open, saved and replaced

    def replace_session(self, session: Session, said: str = "") -> None: ...  # open, new: show another workspace

    def update_title(self) -> None: ...  # a save: the title loses its unsaved-changes mark

    def notify(self, message: str, *, title: str = "", severity: str = "information") -> None: ...

    def push_screen(self, screen: Screen, callback: Callable[[Any], Any] | None = None) -> Any: ...

    def call_later(self, callback: Callable[..., Any], *args: Any) -> bool: ...

    def exit(self, result: int | None = None) -> None: ...


class WorkspaceFiles:
    """Save, save as, open, new and quit, owned by the app (``app.files``), whose actions call these; each asks
    first what it must (a file name, what to do with unsaved work, whether to overwrite a file changed on disk)."""

    def __init__(self, app: FilesHost) -> None:
        self.app = app

    @property
    def session(self) -> Session:
        return self.app.session

    def tell_open_problem(self, problem: OpenFailed) -> None:
        """Say why the file could not be opened (the app shows a new, empty workspace in its place)."""
        failed = self.session.failed_file
        assert failed is not None
        listed = "\n".join(d.format(failed.name) for d in problem.diagnostics[:5])
        self.app.push_screen(
            ConfirmScreen(
                "The file could not be opened",
                f"{problem}\n{listed}\n\nThe file was left as it is. This is a new, empty workspace; the file's "
                "problems are listed under the program.",
                [Choice("OK", None, "primary")],
            )
        )

    async def save_or_ask(self) -> None:
        """ctrl+s: save where the workspace came from, or ask for a name (a new workspace, the bundled demo)."""
        if self.session.must_save_as:
            await self.save_as()
            return
        problem = self.save(None)
        if problem is not None:
            self.app.notify(problem, severity="error", title="not saved")

    def save(self, path: Path | None, then: Then | None = None, *, overwrite: bool = False) -> str | None:
        """Save (to ``path``: save as), then run ``then``; the reason it could not, or None. A file changed on
        disk since it was opened is saved over (and ``then`` run) only once the user says so."""
        try:
            written = self.session.save(path, overwrite=overwrite)
        except SaveRefused as refused:
            if refused.kind != "changed-on-disk":
                return str(refused)
            self.app.call_later(self._ask_to_overwrite, path, then)
            return None
        except (EditRefused, WorkspaceError) as error:
            return str(error)
        self.app.notify(f"saved {written.name}")
        self.app.update_title()
        if then is not None:
            self.app.call_later(then)
        return None

    def _ask_to_overwrite(self, path: Path | None, then: Then | None) -> None:
        def answered(choice: str | None) -> None:
            if choice == "overwrite":
                problem = self.save(path, then, overwrite=True)
                if problem is not None:
                    self.app.notify(problem, severity="error", title="not saved")

        name = (path or self.session.workspace.path or Path(self.session.display_name)).name
        self.app.push_screen(
            ConfirmScreen(
                "Changed on disk",
                f"{name} has changed on disk since it was opened or saved here. Overwrite it with this workspace?",
                [Choice("Overwrite", "overwrite", "error"), Choice("Cancel", None, "primary")],
                focus=1,
            ),
            answered,
        )

    async def save_as(self, then: Then | None = None) -> None:
        session = self.session
        current = session.workspace.path
        # A new workspace shown in place of a file that failed to load: beside that file, not where virbot started.
        folder = session.failed_file.parent if session.failed_file is not None else Path.cwd()
        suggestion = folder / session.display_name if session.bundled_demo or current is None else current
        replacing: list[Path] = []

        def save_as(typed: str) -> str | None:
            if not typed.strip():
                return "type a file name"
            path = Path(typed.strip()).expanduser()
            if not path.suffix:
                path = path.with_suffix(".toml")
            if path.is_dir():
                return f"{path} is a folder: add a file name"
            try:
                check_save_target(session.workspace, path)
            except SaveRefused as refused:
                if refused.kind == "not-a-workspace":  # a file that failed to load, say: never saved over
                    return str(refused)
            if path.exists() and path != current and path not in replacing:
                replacing.append(path)
                return f"{path.name} exists: press enter again to replace it"
            return self.save(path, then)

        note = "The bundled demo is never changed: save your work under a new name." if session.bundled_demo else ""
        # on screen before the next key
        await self.app.push_screen(path_prompt("Save as", str(suggestion), save_as, note))

    async def open(self) -> None:
        await self.unless_unsaved("Open another workspace", self._ask_for_file)

    async def _ask_for_file(self) -> None:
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
            self.app.replace_session(session)
            return None

        await self.app.push_screen(path_prompt("Open a workspace", f"{folder}/", open_file))

    async def new(self) -> None:
        def start() -> None:
            self.app.replace_session(empty_session(), "a new workspace: teach points, then ctrl+s to name and save it")

        await self.unless_unsaved("Start a new workspace", start)

    async def unless_unsaved(self, title: str, proceed: Then) -> None:
        """Run ``proceed`` now, or after the user saved or chose to discard the unsaved changes."""
        if not self.session.dirty:
            await _run(proceed)
            return

        async def answered(choice: str | None) -> None:
            if choice == "discard":
                await _run(proceed)
            elif choice == "save" and self.session.must_save_as:
                await self.save_as(then=proceed)
            elif choice == "save":
                problem = self.save(None, proceed)
                if problem is not None:
                    self.app.notify(problem, severity="error", title="not saved")

        await self.app.push_screen(
            ConfirmScreen(
                title,
                f"{self.session.display_name} has unsaved changes.",
                [Choice("Save", "save", "primary"), Choice("Discard", "discard", "error"), Choice("Cancel", None)],
            ),
            answered,
        )

    async def quit(self) -> None:
        await self.unless_unsaved("Quit", lambda: self.app.exit(0))


async def _run(action: Then) -> None:
    outcome = action()
    if inspect.isawaitable(outcome):
        await outcome

"""The app's file commands: save, save as, open and quit, each asking first what it must (a name, unsaved work)."""

from __future__ import annotations

import inspect
from collections.abc import Awaitable, Callable
from pathlib import Path
from typing import TYPE_CHECKING

from ..core.errors import EditRefused
from ..core.workspace import SaveRefused, WorkspaceError, check_save_target
from .dialogs.screens import Choice, ConfirmScreen, path_prompt
from .state.session import OpenFailed, open_session

if TYPE_CHECKING:
    from .app import VirbotApp

Then = Callable[[], Awaitable[None] | None]  # what to do once a file action is done (it may be a coroutine)


class FileActions:
    """Mixed into the app: its bindings call these actions."""

    async def action_save(self: VirbotApp) -> None:
        if self.session.must_save_as:
            await self.action_save_as()
            return
        problem = self.save(None)
        if problem is not None:
            self.notify(problem, severity="error", title="not saved")

    def save(self: VirbotApp, path: Path | None, then: Then | None = None, *, overwrite: bool = False) -> str | None:
        """Save (to ``path``: save as), then run ``then``; the reason it could not, or None. A file changed on
        disk since it was opened is saved over (and ``then`` run) only once the user says so."""
        try:
            written = self.session.save(path, overwrite=overwrite)
        except SaveRefused as refused:
            if refused.kind != "changed-on-disk":
                return str(refused)
            self.call_later(self._ask_to_overwrite, path, then)
            return None
        except (EditRefused, WorkspaceError) as error:
            return str(error)
        self.notify(f"saved {written.name}")
        self.update_title()
        if then is not None:
            self.call_later(then)
        return None

    def _ask_to_overwrite(self: VirbotApp, path: Path | None, then: Then | None) -> None:
        def answered(choice: str | None) -> None:
            if choice == "overwrite":
                problem = self.save(path, then, overwrite=True)
                if problem is not None:
                    self.notify(problem, severity="error", title="not saved")

        name = (path or self.session.workspace.path or Path(self.session.display_name)).name
        self.push_screen(
            ConfirmScreen(
                "Changed on disk",
                f"{name} has changed on disk since it was opened or saved here. Overwrite it with this workspace?",
                [Choice("Overwrite", "overwrite", "error"), Choice("Cancel", None, "primary")],
                focus=1,
            ),
            answered,
        )

    async def action_save_as(self: VirbotApp, then: Then | None = None) -> None:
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
        await self.push_screen(path_prompt("Save as", str(suggestion), save_as, note))  # on screen before the next key

    async def action_open(self: VirbotApp) -> None:
        await self.unless_unsaved("Open another workspace", self._ask_for_file)

    async def _ask_for_file(self: VirbotApp) -> None:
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

        await self.push_screen(path_prompt("Open a workspace", f"{folder}/", open_file))

    async def unless_unsaved(self: VirbotApp, title: str, proceed: Then) -> None:
        """Run ``proceed`` now, or after the user saved or chose to discard the unsaved changes."""
        if not self.session.dirty:
            await _run(proceed)
            return

        async def answered(choice: str | None) -> None:
            if choice == "discard":
                await _run(proceed)
            elif choice == "save" and self.session.must_save_as:
                await self.action_save_as(then=proceed)
            elif choice == "save":
                problem = self.save(None, proceed)
                if problem is not None:
                    self.notify(problem, severity="error", title="not saved")

        await self.push_screen(
            ConfirmScreen(
                title,
                f"{self.session.display_name} has unsaved changes.",
                [Choice("Save", "save", "primary"), Choice("Discard", "discard", "error"), Choice("Cancel", None)],
            ),
            answered,
        )

    async def action_quit(self: VirbotApp) -> None:
        await self.unless_unsaved("Quit", lambda: self.exit(0))


async def _run(action: Then) -> None:
    outcome = action()
    if inspect.isawaitable(outcome):
        await outcome

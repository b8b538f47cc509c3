"""The app's file commands: save, save as, open and quit, each asking first what it must (a name, unsaved work)."""

from __future__ import annotations

import inspect
from collections.abc import Awaitable, Callable
from pathlib import Path
from typing import TYPE_CHECKING

from ..core.workspace import WorkspaceError
from .screens import Choice, ConfirmScreen, path_prompt
from .session import OpenFailed, open_session

if TYPE_CHECKING:
    from .app import VirbotApp


class FileActions:
    """Mixed into the app: its bindings call these actions."""

    async def action_save(self: VirbotApp) -> None:
        if self.session.must_save_as:
            await self.action_save_as()
            return
        problem = self.save(None)
        if problem is not None:
            self.notify(problem, severity="error", title="not saved")

    def save(self: VirbotApp, path: Path | None) -> str | None:
        """Save (to ``path``: save as); the reason it could not, or None."""
        try:
            written = self.session.save(path)
        except (ValueError, WorkspaceError) as error:
            return str(error)
        self.notify(f"saved {written.name}")
        self.update_title()
        return None

    async def action_save_as(self: VirbotApp, then: Callable[[], Awaitable[None] | None] | None = None) -> None:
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

    async def unless_unsaved(self: VirbotApp, title: str, proceed: Callable[[], Awaitable[None] | None]) -> None:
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
                problem = self.save(None)
                if problem is None:
                    await _run(proceed)
                else:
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


async def _run(action: Callable[[], Awaitable[None] | None]) -> None:
    outcome = action()
    if inspect.isawaitable(outcome):
        await outcome

"""Planning outside the key handlers, the newest request only.

Each kind of job runs one at a time, in a worker thread (a small one right after the handler that asks):
requests made while one runs collapse into a single rerun with the newest inputs, and the result of a job
overtaken by a newer request is dropped, so the screen only ever shows the latest state and a slow plan
never queues up behind itself.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Generic, TypeVar

from textual.app import App
from textual.timer import Timer

from ..core.errors import describe_bug

Output = TypeVar("Output")


class LatestOnly(Generic[Output]):
    """Runs jobs in a worker thread one at a time, delivering only the newest request's result.

    ``prepare`` runs on the UI thread and captures the inputs, returning the work for the thread;
    ``deliver`` gets the output back on the UI thread; ``failed`` gets an unexpected exception's text;
    ``busy_changed`` is told when :attr:`busy` may have changed. Nothing is planned inside the handler that
    asks: a job that ``small`` says is quick runs on the UI thread right after it (a thread's start and its
    wait for the interpreter would cost more than the job), any other in a worker thread.
    """

    def __init__(
        self,
        app: App,
        name: str,
        prepare: Callable[[], Callable[[], Output]],
        deliver: Callable[[Output], None],
        failed: Callable[[str], None],
        busy_changed: Callable[[], None],
        small: Callable[[], bool] = lambda: False,
    ) -> None:
        self._app = app
        self._name = name
        self._prepare = prepare
        self._deliver = deliver
        self._failed = failed
        self._busy_changed = busy_changed
        self._small = small
        self._running = False
        self._rerun = False
        self._timer: Timer | None = None

    @property
    def busy(self) -> bool:
        """A request is waiting for its delay, running, or queued behind the running one."""
        return self._running or self._rerun or self._timer is not None

    def request(self, delay: float = 0.0) -> None:
        """Plan again with the inputs as they are then, after ``delay`` seconds without another request."""
        if self._timer is not None:
            self._timer.stop()
            self._timer = None
        if delay > 0:
            self._timer = self._app.set_timer(delay, self._start, name=f"{self._name}-debounce")
            self._busy_changed()
        else:
            self._start()

    def _start(self) -> None:
        self._timer = None
        if self._running:
            self._rerun = True
            return
        self._running = True
        self._busy_changed()
        work = self._prepare()
        if self._small():
            self._app.call_later(lambda: self._finish(*self._outcome(work)))
            return
        self._app.run_worker(
            lambda: self._app.call_from_thread(self._finish, *self._outcome(work)),
            name=self._name,
            group=self._name,
            thread=True,
            exit_on_error=False,
        )

    @staticmethod
    def _outcome(work: Callable[[], Output]) -> tuple[Output | None, str | None]:
        try:
            return work(), None
        except Exception as error:  # a planning bug must not take the editor and the user's work with it
            return None, describe_bug(error)

    def _finish(self, output: Output | None, error: str | None) -> None:
        self._running = False
        if self._rerun:
            self._rerun = False
            self._start()
            return
        if error is not None:
            self._failed(error)
        else:
            self._deliver(output)  # type: ignore[arg-type]
        self._busy_changed()

"""Where an output goes: stdout, or a file opened by ``core.files`` (atomic, or written through), and the
pairing of a destination with a format's writer that every command and the app write through."""

from __future__ import annotations

import errno
import os
import sys
from collections.abc import Callable
from typing import BinaryIO

from ..core.file_targets import Target, open_target
from .writer import Writer

STDOUT = "-"


class Destination:
    """Stdout (``out`` None or '-') or the file ``out``; ``commit()`` keeps what was written, ``discard()``
    leaves a file target as it was (what was streamed to stdout or written through is out, though)."""

    def __init__(self, out: str | os.PathLike[str] | None) -> None:
        self.to_stdout = out is None or os.fspath(out) == STDOUT
        self._file: Target | None = None if self.to_stdout else open_target(out)
        self.handle: BinaryIO = _buffered_stdout() if self._file is None else self._file.handle

    @property
    def name(self) -> str:
        """'stdout', or the path as given."""
        return "stdout" if self._file is None else self._file.path

    def commit(self) -> None:
        if self._file is None:
            self.handle.flush()
        else:
            self._file.commit()

    def discard(self) -> None:
        if self._file is None:
            self.handle.flush()
        else:
            self._file.discard()


class Output:
    """A format's writer on a destination, used as a context manager: the destination is committed when the
    block ends normally after ``writer.finish``, and discarded otherwise (an error, or no ``finish``: a file
    target is then left as it was).

    >>> from virbot_tui.output import CsvSamples
    >>> with Output("samples.csv", CsvSamples) as output:  # doctest: +SKIP
    ...     output.writer.write(plan.samples)
    ...     output.writer.finish(diagnostics=[], summary={})
    """

    def __init__(self, out: str | os.PathLike[str] | None, make_writer: Callable[[BinaryIO], Writer]) -> None:
        self.destination = Destination(out)
        try:
            self.writer = make_writer(self.destination.handle)
        except BaseException:
            self.destination.discard()
            raise

    def __enter__(self) -> Output:
        return self

    def __exit__(self, kind: type[BaseException] | None, *exc_info: object) -> None:
        try:
            self.writer.close()
            if kind is None and self.writer.finished:
                self.destination.commit()
        finally:
            self.destination.discard()


def _buffered_stdout() -> BinaryIO:
    """Stdout as a buffered binary file. Under ``python -u`` sys.stdout.buffer is a raw file, whose partial
    write to a pipe whose reader has left would silently drop the rest instead of failing. OSError when stdout
    is closed (``>&-``)."""
    if sys.stdout is None:
        raise OSError(errno.EBADF, "it is closed: give --out PATH, or redirect stdout to a file")
    sys.stdout.flush()
    try:
        descriptor = sys.stdout.fileno()
    except (AttributeError, OSError):  # replaced in-process (a capture): not a pipe, no partial writes
        return sys.stdout.buffer
    return open(descriptor, "wb", closefd=False)  # noqa: SIM115 - lives as long as the command

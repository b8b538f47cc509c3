"""Where an output goes: stdout, or a file opened by ``core.file_targets`` (atomic, or written through), and the
pairing of a destination with a format's writer that every command and the app write through."""

from __future__ import annotations

import errno
import os
import sys
from collections.abc import Callable
from typing import BinaryIO

from ..core.file_targets import Target, Through, open_target, reason
from ..core.visible import visible
from .writer import Writer

STDOUT = "-"


class Destination:
    """Stdout (``out`` None or '-') or the file ``out``; ``commit()`` keeps what was written, ``discard()``
    leaves a file target as it was (what was streamed to stdout or written through is out, though).
    ``through``: what a file target may be written through as (``core.file_targets.open_target``).

    A format that writes several files (one per ROS 2 goal) opens them with ``beside``: they are committed
    and discarded with the destination, and ``instead()`` then leaves the destination's own file as it was.
    A file made beside takes the permissions of the destination's file where that is a file already (a 0600
    ``goal.yaml`` keeps its goals as private), the umask's default otherwise.
    ``keep``: a file that none of them may replace (the workspace exported: ``goal.1.yaml`` may be it)."""

    def __init__(
        self,
        out: str | os.PathLike[str] | None,
        *,
        through: Through = "any",
        keep: str | os.PathLike[str] | None = None,
    ) -> None:
        self.to_stdout = out is None or os.fspath(out) == STDOUT
        self._through = through
        self._keep = keep
        self._file: Target | None = None if self.to_stdout else open_target(out, through=through)
        self.handle: BinaryIO = _buffered_stdout() if self._file is None else self._file.handle
        self._beside: list[Target] = []
        self._replaced = True

    @property
    def name(self) -> str:
        """'stdout', or the path as given."""
        return "stdout" if self._file is None else self._file.path

    @property
    def atomic(self) -> bool:
        """True when the destination is a regular file, replaced on commit (see ``core.file_targets``)."""
        return self._file is not None and self._file.atomic

    def beside(self, path: str) -> Target:
        """Open ``path`` too (``core.file_targets.open_target``: atomic, or written through), to be committed and
        discarded with the destination. OSError naming ``path`` when it cannot be (a message names the
        destination: 'cannot write goal.yaml: goal.3.yaml, written beside it: it is a folder, not a file')."""
        if self._keep is not None and _same_file(path, self._keep):
            said = f"{visible(path)}, written beside it: it is the workspace itself: export under another name"
            raise FileExistsError(errno.EEXIST, said)
        try:
            kept = None if self._file is None or self._file.kept_mode is None else self._file.kept_mode & 0o777
            target = open_target(path, through=self._through, new_mode=kept)
        except OSError as error:
            said = f"{visible(path)}, written beside it: {reason(error)}"
            raise type(error)(error.errno, said) from error
        self._beside.append(target)
        return target

    def instead(self) -> None:
        """What was written went to the files opened ``beside``: leave the destination's file as it was."""
        self._replaced = False

    def commit(self) -> None:
        for target in self._beside:
            target.commit()
        if self._file is None:
            self.handle.flush()
        elif self._replaced:
            self._file.commit()
        else:
            self._file.discard()

    def discard(self) -> None:
        for target in self._beside:
            target.discard()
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

    def __init__(
        self,
        out: str | os.PathLike[str] | None,
        make_writer: Callable[[BinaryIO], Writer],
        *,
        through: Through = "any",
        keep: str | os.PathLike[str] | None = None,
    ) -> None:
        self.destination = Destination(out, through=through, keep=keep)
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


def _same_file(path: str | os.PathLike[str], other: str | os.PathLike[str]) -> bool:
    """True when ``path`` leads to the file ``other`` is (by name, a symlink or a hard link)."""
    try:
        return os.path.samefile(path, other)
    except OSError:  # either is missing, say: not the same file
        return False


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

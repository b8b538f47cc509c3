"""Writing users' files so that they come out as they went in, except for the bytes written.

A regular file is replaced atomically: the bytes go to a temporary file beside it, are flushed to disk, and
the temporary file is renamed over it, so the file is always either the old one or the complete new one; it
keeps its mode, and its owner and group where the system permits. A symlink is followed and its target is
replaced (the link stays a link). Anything that is not a regular file — a character or block device such as
``/dev/null``, a FIFO, ``/proc/self/fd/N`` — is written through directly: renaming over it would destroy it
(or refused, where the caller says: ``open_target``'s ``through``).

The temporary file is named ``.NAME.virbot-PID.XXXX.tmp``; one left by a process killed before it could
remove it (SIGKILL, a power cut) is removed by the next write into that folder.
"""

from __future__ import annotations

import errno
import os
import re
import stat
import tempfile
from contextlib import suppress
from pathlib import Path
from typing import BinaryIO, Literal

# What a target may be written through as: see open_target.
Through = Literal["any", "devices", "nothing"]
# The mark of this module's temporary files, followed by the writing process's id.
_OURS = "virbot-"
_LEFTOVER = re.compile(rf"\..+\.{_OURS}([0-9]+)\.[A-Za-z0-9_]+\.tmp")
# Every write bit: a regular file with none of them is read-only, even to root (which os.access lets write).
_ANY_WRITE = stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH


class Target:
    """An open output file: ``handle`` takes the bytes, ``commit()`` makes them the file's, ``discard()``
    leaves the file as it was (for a written-through file: what was written is out).

    Made by ``open_target``. As a context manager it discards on leaving unless committed.
    """

    def __init__(
        self,
        path: str,
        handle: BinaryIO,
        real: Path | None = None,
        temporary: Path | None = None,
        kept_mode: int | None = None,
    ):
        self.path = path  # as given, for messages
        self.handle = handle
        self.real = real  # the regular file replaced on commit; None when written through
        self.kept_mode = kept_mode  # the permissions of the file replaced and kept; None for a new file
        self._temporary = temporary

    @property
    def atomic(self) -> bool:
        """True when the file is replaced on commit; False when it is written through as the bytes come."""
        return self.real is not None

    def __enter__(self) -> Target:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.discard()

    def commit(self) -> None:
        """Make what was written the file's content (data and directory entry on disk). OSError if not."""
        if self._temporary is None:
            self.handle.close()  # written through: the bytes are out once flushed
            return
        self.handle.flush()
        os.fsync(self.handle.fileno())
        self.handle.close()
        os.replace(self._temporary, self.real)
        self._temporary = None
        _sync_directory(self.real.parent)

    def discard(self) -> None:
        """Remove the temporary file, whatever closing it raises; the target is left as it was."""
        if self._temporary is None:
            with suppress(OSError):  # a written-through reader that left, say: nothing more to tell it
                self.handle.close()
            return
        try:
            self._temporary.unlink(missing_ok=True)  # first: the buffered rest need not reach the disk
        finally:
            self._temporary = None
            with suppress(OSError):  # ENOSPC flushing bytes that are thrown away
                self.handle.close()


def open_target(path: str | os.PathLike[str], *, through: Through = "any", new_mode: int | None = None) -> Target:
    """Open ``path`` for writing as this module's docstring says, or raise OSError whose ``strerror`` says
    why in a few words (see ``reason``): an empty name, a name ending in '/', a folder, a missing folder, a
    read-only file, or what the system refused (permission denied, ...).

    ``through``: what may be written through. "any" (the command line's outputs); "devices", not a FIFO or
    a socket, whose opening and writes wait for a reader (the app's exports: its screen must not freeze);
    "nothing", a regular file only (a workspace: saved into a device, it would be gone).

    ``new_mode``: the permission bits of a file that does not exist yet (the umask's default otherwise); a file
    that exists keeps its own.
    """
    text = os.fspath(path)
    if text == "":
        raise FileNotFoundError(errno.ENOENT, "an empty file name: give a path")
    if text.endswith(("/", os.sep)):
        raise IsADirectoryError(errno.EISDIR, "the name ends with '/', so it names a folder: give a file name")
    try:
        info = os.stat(text)  # of what a symlink points to
    except FileNotFoundError:
        info = None
    if info is not None and stat.S_ISDIR(info.st_mode):
        raise IsADirectoryError(errno.EISDIR, "it is a folder, not a file")
    if info is not None and not stat.S_ISREG(info.st_mode):
        return _written_through(text, info, through)
    real = Path(os.path.realpath(text))
    folder = _folder_name(text, real)
    if info is None:
        if not real.parent.is_dir():
            raise FileNotFoundError(errno.ENOENT, f"the folder {folder} does not exist")
        mode, owner = (0o666 & ~_current_umask()) if new_mode is None else new_mode, None
    else:
        if not _same_file(real, info):  # /proc/self/fd/N of a deleted file, say: only the descriptor leads there
            return _written_through(text, info, through)
        if not info.st_mode & _ANY_WRITE or not os.access(real, os.W_OK):
            raise PermissionError(errno.EACCES, "it is read-only: make it writable or choose another file")
        mode, owner = stat.S_IMODE(info.st_mode), (info.st_uid, info.st_gid)
    # The file is replaced by a rename in its folder: a folder with no write bit is read-only, even to root.
    if not real.parent.stat().st_mode & _ANY_WRITE or not os.access(real.parent, os.W_OK | os.X_OK):
        raise PermissionError(errno.EACCES, f"the folder {folder} is read-only: make it writable or write elsewhere")
    _remove_leftovers(real.parent)
    prefix = f".{real.name}.{_OURS}{os.getpid()}."  # recognised by _remove_leftovers once this process is gone
    descriptor, temporary = tempfile.mkstemp(dir=real.parent, prefix=prefix, suffix=".tmp")
    try:
        if owner is not None:
            _keep_owner(descriptor, *owner)
        os.fchmod(descriptor, mode)  # after the owner: chown clears the set-id bits
        handle = os.fdopen(descriptor, "wb")
    except BaseException:
        os.close(descriptor)
        os.unlink(temporary)
        raise
    return Target(text, handle, real, Path(temporary), kept_mode=None if info is None else mode)


def write_atomically(path: str | os.PathLike[str], data: bytes, *, through: Through = "any") -> None:
    """Write ``data`` as the whole content of ``path`` (see ``open_target``, and its ``through``); OSError when
    it cannot be, and then the file is left as it was."""
    with open_target(path, through=through) as target:
        target.handle.write(data)
        target.commit()


def utf8_text(text: str) -> str:
    """``text`` as text that encodes as UTF-8, for what names a file in a file (JSON, a script's comments):
    the bytes of a file name that are not UTF-8, which Python keeps as surrogates, become U+FFFD."""
    return os.fsencode(text).decode("utf-8", "replace")


def reason(error: OSError) -> str:
    """Why an OSError happened, in the lower-case voice of a message: 'no space left on device'."""
    text = error.strerror or str(error) or type(error).__name__
    return text[:1].lower() + text[1:]


def _folder_name(text: str, real: Path) -> str:
    """The folder of the file ``text`` names, for messages: as given, or where a symlink leads."""
    given = os.path.dirname(text) or "."
    return given if Path(os.path.realpath(given)) == real.parent else str(real.parent)


def _written_through(path: str, info: os.stat_result, through: Through) -> Target:
    """``path``, not a regular file, opened to be written as the bytes come, if ``through`` lets it."""
    kind = _kind(info.st_mode)
    if through == "nothing" and kind != "file":
        raise OSError(errno.EINVAL, f"it is {kind}, not a regular file: save into a file")
    if through == "any":
        return Target(path, open(path, "wb"))  # noqa: SIM115 - closed by the Target
    refused = "it is {}, whose reader this would wait for: write to a file, or use the command line"
    if kind in ("a FIFO", "a socket"):
        raise OSError(errno.EAGAIN, refused.format(kind))
    # Opened without waiting, then looked at again: it may have become a FIFO since the stat.
    try:
        descriptor = os.open(path, os.O_WRONLY | os.O_NONBLOCK | os.O_CLOEXEC)
    except OSError as error:
        if error.errno == errno.ENXIO:  # a FIFO with no reader
            raise OSError(errno.EAGAIN, refused.format("a FIFO")) from None
        raise
    kind = _kind(os.fstat(descriptor).st_mode)
    if kind in ("a FIFO", "a socket"):
        os.close(descriptor)
        raise OSError(errno.EAGAIN, refused.format(kind))
    os.set_blocking(descriptor, True)
    return Target(path, os.fdopen(descriptor, "wb"))


def _kind(mode: int) -> str:
    """What a file of ``mode`` is, for messages."""
    for test, kind in (
        (stat.S_ISREG, "file"),
        (stat.S_ISFIFO, "a FIFO"),
        (stat.S_ISSOCK, "a socket"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
    ):
        if test(mode):
            return kind
    return "not a file"


def _remove_leftovers(folder: Path) -> None:
    """Remove the temporary files this module left in ``folder`` from processes that have ended (killed
    before they could clean up: SIGKILL, a power cut). Each is named ``.NAME.virbot-PID.XXXX.tmp``: a
    leftover of a live process, or of one this system cannot see, is left alone."""
    try:
        names = [entry.name for entry in os.scandir(folder) if _OURS in entry.name and entry.name.startswith(".")]
    except OSError:
        return
    for name in names:
        found = _LEFTOVER.fullmatch(name)
        if found is not None and not _alive(int(found.group(1))):
            with suppress(OSError):
                os.unlink(folder / name)


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True  # this process's own: a write in progress on another thread
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # someone else's process: alive
        return True
    return True


def _same_file(real: Path, info: os.stat_result) -> bool:
    try:
        found = os.stat(real)
    except OSError:
        return False
    return (found.st_dev, found.st_ino) == (info.st_dev, info.st_ino)


def _keep_owner(descriptor: int, uid: int, gid: int) -> None:
    """Give the new file the old one's owner and group, or at least its group, where permitted."""
    for wanted in ((uid, gid), (-1, gid)):
        with suppress(PermissionError):
            os.fchown(descriptor, *wanted)
            return


def _current_umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _sync_directory(directory: Path) -> None:
    """Make the rename itself durable; not every platform can open a directory."""
    with suppress(OSError):
        descriptor = os.open(directory, os.O_RDONLY)
        try:
            os.fsync(descriptor)
        finally:
            os.close(descriptor)

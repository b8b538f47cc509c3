"""What a workspace remembers of its file: the form of its text (a byte-order mark, the line endings), to
write them back as they were, and the file as it was read or last written, to notice that it changed on disk
since."""

from __future__ import annotations

import hashlib
import os
import re
import stat
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

BYTE_ORDER_MARK = b"\xef\xbb\xbf"
_LONE_LINE_FEED = re.compile(r"(?<!\r)\n")


@dataclass(frozen=True)
class TextForm:
    """How a workspace's text is written out: with or without a UTF-8 byte-order mark, and which line
    ending the lines an edit added get.

    tomlkit keeps the text of every line it was given, endings included, and writes the lines an edit adds
    with ``\\n``. Those take the file's dominant ending (CRLF when most lines have it); the lines with the
    other ending in a mixed file keep theirs (``kept_line_feeds``: their text, counted). TOML reads
    ``\\r\\n`` and ``\\n`` alike, inside multi-line strings too, so no value changes.
    """

    byte_order_mark: bool = False
    crlf: bool = False
    kept_line_feeds: Counter[str] = field(default_factory=Counter)

    @classmethod
    def of(cls, text: str, *, byte_order_mark: bool = False) -> TextForm:
        """The form of a text as read (after its byte-order mark, if it had one)."""
        crlf_count = text.count("\r\n")
        lone_count = text.count("\n") - crlf_count
        crlf = crlf_count > lone_count
        kept = Counter()
        if crlf and lone_count:
            kept = Counter(line for line in text.splitlines(keepends=True) if not line.endswith("\r\n"))
        return cls(byte_order_mark, crlf, kept)

    def encode(self, text: str) -> bytes:
        """``text`` (as tomlkit writes it) in this form, as UTF-8; UnicodeEncodeError if it cannot be."""
        if self.crlf:
            text = self._with_crlf(text)
        encoded = text.encode("utf-8")
        return BYTE_ORDER_MARK + encoded if self.byte_order_mark else encoded

    def _with_crlf(self, text: str) -> str:
        if not self.kept_line_feeds:
            return _LONE_LINE_FEED.sub("\r\n", text)
        left = self.kept_line_feeds.copy()
        lines = []
        for line in text.splitlines(keepends=True):
            if line.endswith("\n") and not line.endswith("\r\n"):
                if left[line] > 0:
                    left[line] -= 1
                else:
                    line = line[:-1] + "\r\n"
            lines.append(line)
        return "".join(lines)


@dataclass(frozen=True)
class DiskState:
    """A file as this program last read or wrote it: the name it goes by, where that really led, its bytes'
    digest, its stat."""

    named: Path  # absolute, symlinks kept: the file the workspace saves to
    real: Path
    digest: bytes
    signature: tuple[int, int, int, int]  # device, inode, size, modification time (ns)

    @classmethod
    def of(cls, path: Path | str, data: bytes) -> DiskState | None:
        """The state of ``path``, which holds ``data`` now; None when it is not a regular file."""
        real = Path(os.path.realpath(path))
        try:
            info = os.stat(real)
        except OSError:
            return None
        if not stat.S_ISREG(info.st_mode):
            return None
        return cls(Path(os.path.abspath(path)), real, hashlib.sha256(data).digest(), _signature(info))

    def is_at(self, path: Path | str) -> bool:
        """Whether ``path`` is this file: its name, or another name that leads where it led."""
        return Path(os.path.abspath(path)) == self.named or Path(os.path.realpath(path)) == self.real

    def changed(self) -> bool:
        """Whether the file's bytes differ from what they were, or its name now leads elsewhere (a symlink
        put in its place or pointed at another file) or to something else than a file (a FIFO). A file gone
        since has not changed: saving it again loses nothing. Equal stats are trusted; otherwise the bytes are
        compared."""
        try:
            if Path(os.path.realpath(self.named)) != self.real:
                return os.path.lexists(self.named)
            info = os.stat(self.real)
            if _signature(info) == self.signature:
                return False
            if not stat.S_ISREG(info.st_mode) or info.st_size != self.signature[2]:
                return True
            return hashlib.sha256(self.real.read_bytes()).digest() != self.digest
        except FileNotFoundError:
            return False
        except OSError:
            return True  # cannot tell: assume someone else has it


def _signature(info: os.stat_result) -> tuple[int, int, int, int]:
    return (info.st_dev, info.st_ino, info.st_size, info.st_mtime_ns)

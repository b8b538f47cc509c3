"""The one interface every output format implements, and the refusals every format shares."""

from __future__ import annotations

from typing import TYPE_CHECKING, BinaryIO, ClassVar

import numpy as np

from ..core.errors import VirbotError

if TYPE_CHECKING:
    from ..core.planning import Samples

# Rows handed to a format at once: bounds the memory the Python objects of a row take, whatever the path's
# length.
ROWS_PER_BATCH = 65_536
# The name of each column of the (N, k) float arrays of Samples, for messages (as in the CSV header).
_COLUMN_NAMES = {"pose": ("x", "y", "z", "pitch", "roll"), "joints": ("j1", "j2", "j3", "j4", "j5")}


class OutputRefused(VirbotError, ValueError):
    """A writer will not write what it was given (a non-finite value, ...): the message says why, in one line."""


class Writer:
    """One output format, writing to a binary ``handle``.

    ``write(samples)`` is called with the samples in order, in one or more chunks (the fused strategy streams
    them), ``finish(diagnostics, summary)`` once after the last chunk, only when the plan has no errors, and
    ``close()`` always, last (it frees what the writer holds and writes nothing). Nothing reaches the handle
    before the first sample, so a plan rejected before its first sample leaves stdout empty. Every value is
    checked before its chunk is written: a non-finite one raises OutputRefused.

    A format implements ``_write_batch`` (at most ROWS_PER_BATCH rows, numbered from ``first_number``) and, if
    it needs them, ``_begin`` (before the first sample), ``_end`` (after the last) and ``close``.
    """

    binary: ClassVar[bool] = False  # refused on a terminal
    suffix: ClassVar[str] = ""  # the file name suffix that selects the format, '.csv'

    def __init__(self, handle: BinaryIO) -> None:
        self.handle = handle
        self.count = 0  # samples written
        self.path_length = 0.0  # mm along the TCP path of the samples written
        self.finished = False
        self._last_position: np.ndarray | None = None

    def write(self, samples: Samples) -> None:
        if len(samples) == 0:
            return
        refuse_non_finite(samples, self.count)
        if self._last_position is not None:  # the step from the previous chunk's last sample
            self.path_length += float(np.linalg.norm(samples.pose[0, :3] - self._last_position))
        self.path_length += samples.path_length()
        self._last_position = samples.pose[-1, :3].copy()
        if self.count == 0:
            self._begin()
        for start in range(0, len(samples), ROWS_PER_BATCH):
            batch = rows(samples, start, start + ROWS_PER_BATCH)
            self._write_batch(batch, self.count)
            self.count += len(batch)

    def finish(self, diagnostics: list[dict], summary: dict) -> None:
        """After the last sample: ``diagnostics`` as dictionaries (Diagnostic.to_dict and 'file'), the run's
        ``summary`` (samples, path_length_mm, ...)."""
        self._end(diagnostics, summary)
        self.handle.flush()
        self.finished = True

    def close(self) -> None:
        """Free what the writer holds (temporary files); called once, whether or not it finished."""

    def _begin(self) -> None:
        """Write what comes before the first sample."""

    def _write_batch(self, samples: Samples, first_number: int) -> None:
        raise NotImplementedError

    def _end(self, diagnostics: list[dict], summary: dict) -> None:
        """Write what comes after the last sample."""


def rows(samples: Samples, start: int, stop: int) -> Samples:
    """Rows ``start:stop`` of every column (views, no copy)."""
    return type(samples)(*(getattr(samples, name)[start:stop] for name in type(samples).__slots__))


def refuse_non_finite(samples: Samples, first_number: int) -> None:
    """OutputRefused naming the first sample (numbered from ``first_number``) with a NaN or infinite value."""
    for name in type(samples).__slots__:
        values = getattr(samples, name)
        if values.dtype.kind != "f":
            continue
        finite = np.isfinite(values)
        if finite.all():
            continue
        row, column = divmod(int(np.argmin(finite.reshape(-1))), values[0].size)
        column_name = _COLUMN_NAMES[name][column] if name in _COLUMN_NAMES else name
        value = values.reshape(len(values), -1)[row, column]
        raise OutputRefused(
            f"sample {first_number + row} (line {samples.line[row]}) has {column_name} = {value}: refusing to "
            "write a value that is not a finite number"
        )

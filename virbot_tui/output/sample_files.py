"""``virbot run``'s formats: every sample of the plan as CSV, JSON or numpy's NPZ, streamed as it comes."""

from __future__ import annotations

import io
import json
import os
import stat
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, BinaryIO

import numpy as np

from ..core.planning import CSV_COLUMNS, Samples
from .writer import Writer

if TYPE_CHECKING:
    from collections.abc import Iterator

# In the order of CSV_COLUMNS: integers as integers, mm and degrees to the micrometre/microdegree, seconds
# to the microsecond.
_CSV_ROW = ",".join(["%d"] * 4 + ["%.10g"] + ["%.6f"] * 10 + ["%d", "%.6f"])  # u = k/g: 10 digits at g = 100000
_CSV_LINE = _CSV_ROW + "\n"
_JSON_ROW = "[" + _CSV_ROW + "]"


def _row_values(samples: Samples, first_number: int) -> Iterator[tuple]:
    """Each sample's values in CSV column order, as Python numbers (what %-formatting is fastest on)."""
    columns = [
        range(first_number, first_number + len(samples)),
        samples.line.tolist(),
        samples.statement.tolist(),
        samples.segment.tolist(),
        samples.u.tolist(),
        *samples.pose.T.tolist(),
        *samples.joints.T.tolist(),
        samples.gripper.tolist(),
        samples.t.tolist(),
    ]
    return zip(*columns, strict=True)


class CsvSamples(Writer):
    """A header line of CSV_COLUMNS, then one line per sample."""

    suffix = ".csv"

    def _begin(self) -> None:
        self.handle.write((",".join(CSV_COLUMNS) + "\n").encode())

    def _write_batch(self, samples: Samples, first_number: int) -> None:
        self.handle.write("".join(map(_CSV_LINE.__mod__, _row_values(samples, first_number))).encode())


class JsonSamples(Writer):
    """``{"columns": […], "samples": [[…], …], "diagnostics": […], "summary": {…}}``, streamed row by row."""

    suffix = ".json"

    def _begin(self) -> None:
        self.handle.write(f'{{"columns": {json.dumps(list(CSV_COLUMNS))},\n"samples": [\n'.encode())

    def _write_batch(self, samples: Samples, first_number: int) -> None:
        separator = ",\n" if first_number else ""
        rows = ",\n".join(map(_JSON_ROW.__mod__, _row_values(samples, first_number)))
        self.handle.write((separator + rows).encode())

    def _end(self, diagnostics: list[dict], summary: dict) -> None:
        listed = json.dumps(diagnostics, ensure_ascii=False, allow_nan=False)
        summarised = json.dumps(summary, allow_nan=False)
        self.handle.write(f'\n],\n"diagnostics": {listed},\n"summary": {summarised}}}\n'.encode())


class NpzSamples(Writer):
    """numpy's ``.npz``, arrays pose, joints, line, statement, segment, u, gripper, status, t: one ``.npy`` each.
    Each array is spooled to its own temporary file as the chunks come (a zip entry must be written in one
    go), then the archive is assembled from them."""

    binary = True
    suffix = ".npz"

    def __init__(self, handle: BinaryIO) -> None:
        super().__init__(handle)
        self._spool = tempfile.TemporaryDirectory(prefix="virbot-npz-")
        self._parts = {name: open(Path(self._spool.name, name), "wb") for name in Samples.__slots__}  # noqa: SIM115

    def close(self) -> None:
        for part in self._parts.values():
            part.close()
        self._spool.cleanup()

    def _write_batch(self, samples: Samples, first_number: int) -> None:
        for name, part in self._parts.items():
            part.write(np.ascontiguousarray(getattr(samples, name)).tobytes())

    def _end(self, diagnostics: list[dict], summary: dict) -> None:
        import shutil
        import zipfile

        layout = Samples.empty(0)  # the dtype and the per-sample shape of each array
        with zipfile.ZipFile(_zip_handle(self.handle), "w", zipfile.ZIP_STORED, allowZip64=True) as archive:
            for name, part in self._parts.items():
                part.close()
                template = getattr(layout, name)
                header = {
                    "descr": np.lib.format.dtype_to_descr(template.dtype),
                    "fortran_order": False,
                    "shape": (self.count, *template.shape[1:]),
                }
                with archive.open(f"{name}.npy", "w", force_zip64=True) as entry, open(part.name, "rb") as data:
                    np.lib.format.write_array_header_1_0(entry, header)
                    shutil.copyfileobj(data, entry, 1 << 20)


def _zip_handle(handle: BinaryIO) -> BinaryIO:
    """``handle`` for zipfile: as it is when it is a regular file (or has no descriptor, a buffer in memory),
    which zipfile seeks back in to fill in each entry's size; otherwise (a device, a FIFO, a pipe) a stream
    whose position zipfile does not ask for, so that it writes the sizes after each entry instead. /dev/null,
    say, is seekable but always at 0: seeking there would give the archive negative offsets."""
    try:
        regular = stat.S_ISREG(os.fstat(handle.fileno()).st_mode)
    except (AttributeError, OSError):  # io.UnsupportedOperation is an OSError
        regular = True
    return handle if regular else _Stream(handle)  # type: ignore[return-value]


class _Stream:
    """A written-through handle as zipfile sees a stream: it writes and flushes, and has no position."""

    def __init__(self, handle: BinaryIO) -> None:
        self._handle = handle

    def write(self, data: bytes) -> int:
        return self._handle.write(data)

    def flush(self) -> None:
        self._handle.flush()

    def tell(self) -> int:
        raise io.UnsupportedOperation("written through: no position")


# ``virbot run --format``: the formats by name, in the order the help lists them.
SAMPLE_FORMATS: dict[str, type[Writer]] = {"csv": CsvSamples, "json": JsonSamples, "npz": NpzSamples}


def sample_format_for(out: str | os.PathLike[str] | None, default: str = "csv") -> str:
    """The format that the suffix of ``out`` names, else ``default``."""
    suffix = Path(out).suffix.lower() if out else ""
    return next((name for name, writer in SAMPLE_FORMATS.items() if writer.suffix == suffix), default)

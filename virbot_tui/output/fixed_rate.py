"""``virbot export --to csv``: the trajectory at a fixed rate, columns t, j1…j5, gripper, x, y, z, pitch,
roll (seconds, degrees, mm), written block by block; refused before its first byte when it would have more
rows than ``--max-rows``."""

from __future__ import annotations

import numpy as np

from ..core.diagnostics import EXPORT_REFUSED, Diagnostic
from ..core.exports import FIXED_RATE_COLUMNS, fixed_rate_rows, row_count
from ..core.planning import Samples
from .exports import ExportRefused, ExportWriter
from .writer import ROWS_PER_BATCH

_EXACT = 2.0**52  # rows that a float of seconds times a rate still counts one by one
# bytes of a row, about: for the message that says how large the refused file would have been
_ROW_BYTES = 120

# t to the nanosecond (k / rate need not be a round number of microseconds), the rest as `virbot run` writes them.
_ROW = ",".join(["%.9f"] + ["%.6f"] * 5 + ["%d"] + ["%.6f"] * 5) + "\n"


class FixedRateCsv(ExportWriter):
    suffix = ".csv"
    noun = "row"

    def _export(self, samples: Samples, summary: dict) -> None:
        self._refuse_too_many_rows(samples)
        self.handle.write((",".join(FIXED_RATE_COLUMNS) + "\n").encode())
        for rows in fixed_rate_rows(samples, self.source.robot, self.options.rate, ROWS_PER_BATCH):
            columns = [rows.t.tolist(), *rows.joints.T.tolist(), rows.gripper.tolist(), *rows.pose.T.tolist()]
            self.handle.write("".join(map(_ROW.__mod__, zip(*columns, strict=True))).encode())
            self.points += len(rows.t)

    def _refuse_too_many_rows(self, samples: Samples) -> None:
        """ExportRefused, at the statement where the rows pass ``--max-rows``, when they would: counted in
        floating point first, since a rate times a long plan need not fit an integer."""
        rate, limit = self.options.rate, self.options.max_rows
        estimate = samples.duration * rate + 1
        if estimate > _EXACT:  # beyond what a float counts to the row
            rows = f"{estimate:.3g}"
        else:
            count = row_count(samples, rate)
            if count <= limit:
                return
            rows = f"{count:,}"
        passing = min(int(np.searchsorted(samples.t, samples.t[0] + limit / rate)), len(samples) - 1)
        statement = self.source.statements[max(int(samples.statement[passing]), 0)]
        message = (
            f"at {rate:g} Hz the program's {samples.duration:.4g} s would be {rows} rows of CSV "
            f"(about {_size(estimate * _ROW_BYTES)}), more than --max-rows {limit:,}; they pass it here"
        )
        hint = "lower --rate, or raise --max-rows if the disk and the reader can take it"
        raise ExportRefused([Diagnostic.at(statement.span, "error", EXPORT_REFUSED, message, hint)])


def _size(size: float) -> str:
    """``8.6 TB``: a size in bytes as a person reads it."""
    for unit in ("bytes", "kB", "MB", "GB", "TB", "PB"):
        if size < 1000:
            return f"{size:.3g} {unit}"
        size /= 1000
    return f"{size:.3g} EB"

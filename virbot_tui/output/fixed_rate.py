"""``virbot export --to csv``: the trajectory at a fixed rate, columns t, j1…j5, gripper, x, y, z, pitch,
roll (seconds, degrees, mm), written block by block."""

from __future__ import annotations

from ..core.exports import FIXED_RATE_COLUMNS, fixed_rate_rows
from ..core.planning import Samples
from .exports import ExportWriter
from .writer import ROWS_PER_BATCH

# t to the nanosecond (k / rate need not be a round number of microseconds), the rest as `virbot run` writes them.
_ROW = ",".join(["%.9f"] + ["%.6f"] * 5 + ["%d"] + ["%.6f"] * 5) + "\n"


class FixedRateCsv(ExportWriter):
    suffix = ".csv"
    noun = "row"

    def _export(self, samples: Samples, summary: dict) -> None:
        self.handle.write((",".join(FIXED_RATE_COLUMNS) + "\n").encode())
        for rows in fixed_rate_rows(samples, self.source.robot, self.options.rate, ROWS_PER_BATCH):
            columns = [rows.t.tolist(), *rows.joints.T.tolist(), rows.gripper.tolist(), *rows.pose.T.tolist()]
            self.handle.write("".join(map(_ROW.__mod__, zip(*columns, strict=True))).encode())
            self.points += len(rows.t)

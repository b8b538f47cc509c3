"""Every output format of the command line and the app, Textual-free: one small writer per format behind one
interface (``Writer``), written to stdout or a file through ``Output``, which never leaves a half-written or
destroyed file behind.

>>> from virbot_tui.output import Output, SAMPLE_FORMATS
>>> with Output("samples.json", SAMPLE_FORMATS["json"]) as output:  # doctest: +SKIP
...     output.writer.write(plan.samples)
...     output.writer.finish(diagnostics=[], summary={"samples": len(plan.samples)})
"""

from .destination import STDOUT, Destination, Output
from .sample_files import SAMPLE_FORMATS, CsvSamples, JsonSamples, NpzSamples, sample_format_for
from .writer import ROWS_PER_BATCH, OutputRefused, Writer

__all__ = [
    "ROWS_PER_BATCH",
    "SAMPLE_FORMATS",
    "STDOUT",
    "CsvSamples",
    "Destination",
    "JsonSamples",
    "NpzSamples",
    "Output",
    "OutputRefused",
    "Writer",
    "sample_format_for",
]

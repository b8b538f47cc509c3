"""Rendered lines with styled runs over them, turned into one rich ``Text`` or into rich Segments line by
line, and the one-line keys under a plot: what the braille plot (:mod:`plot`) and the joints plot
(:mod:`joints_plot`) share."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from rich.segment import Segment
from rich.style import Style
from rich.text import Span, Text


@dataclass
class StyledLines:
    """Rendered lines before they become one ``Text`` or rich Segments: each exactly ``width`` cells, with
    the styled runs (line, start, end, style) over them, which never overlap."""

    width: int
    lines: list[str]
    runs: list[tuple[int, int, int, str]]

    @classmethod
    def beside(cls, parts: Sequence[StyledLines], gap: int) -> StyledLines:
        offsets = np.cumsum([0] + [part.width + gap for part in parts])
        runs = [
            (line, start + o, end + o, style)
            for part, o in zip(parts, offsets, strict=False)
            for line, start, end, style in part.runs
        ]
        lines = [(" " * gap).join(row) for row in zip(*(part.lines for part in parts), strict=True)]
        return cls(int(offsets[-1]) - gap, lines, runs)

    @classmethod
    def below(cls, parts: Sequence[StyledLines]) -> StyledLines:
        offsets = np.cumsum([0] + [len(part.lines) for part in parts])
        runs = [
            (line + o, start, end, style)
            for part, o in zip(parts, offsets, strict=False)
            for line, start, end, style in part.runs
        ]
        return cls(parts[0].width, [line for part in parts for line in part.lines], runs)

    def segments(self) -> list[Segment]:
        """The lines as rich Segments, each ended by a newline."""
        return [segment for line in self.segment_lines() for segment in (*line, Segment("\n"))]

    def segment_lines(self) -> list[list[Segment]]:
        """Each line as rich Segments."""
        runs_of_line: list[list[tuple[int, int, str]]] = [[] for _ in self.lines]
        for line, start, end, style in self.runs:
            runs_of_line[line].append((start, end, style))
        out = []
        for line, runs in zip(self.lines, runs_of_line, strict=True):
            segments, done = [], 0
            for start, end, style in sorted(runs):  # runs never overlap
                if start > done:
                    segments.append(Segment(line[done:start]))
                segments.append(Segment(line[start:end], Style.parse(style)))
                done = end
            if done < len(line):
                segments.append(Segment(line[done:]))
            out.append(segments)
        return out

    def text(self) -> Text:
        stride = self.width + 1  # every line and its newline
        spans = [Span(line * stride + start, line * stride + end, style) for line, start, end, style in self.runs]
        return Text("\n".join(self.lines), spans=spans, no_wrap=True, overflow="crop")


def key_line(entries: Sequence[tuple[str, str, str]], width: int | None = None, lines: int = 1) -> Text:
    """(glyph, style, name) entries in order, on at most ``lines`` lines of at most ``width`` cells: an entry
    goes on the next line when the line it would end is full, and is left out when the last one is."""
    rows = [Text(no_wrap=True, overflow="crop")]
    for glyph, style, name in entries:
        entry = len(glyph) + 1 + len(name)
        if width is not None and rows[-1] and len(rows[-1]) + 2 + entry > width and len(rows) < lines:
            rows.append(Text(no_wrap=True, overflow="crop"))
        gap = "  " if rows[-1] else ""
        if width is not None and len(rows[-1]) + len(gap) + entry > width:
            continue
        rows[-1].append(gap)
        rows[-1].append(glyph, style=style)
        rows[-1].append(f" {name}")
    return Text("\n").join(row for row in rows if row)

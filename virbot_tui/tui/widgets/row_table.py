"""A table whose row i shows item i of a list, drawn line by line: only the rows on screen are drawn, each once
until its item changes.

A DataTable measures every cell it is given and draws every visible row again when any cell changes (its
caches are keyed on a count of all updates): a list of a thousand points cost the first frame the measuring,
and a reorder of two control points the redrawing of the whole screenful. Here a row's cells are asked for
(``render(i)``) when the row comes on screen, or, for a column as wide as its widest cell, when its item
changes; the header stays at the top while the rows scroll under it.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass

from rich.cells import cell_len
from rich.segment import Segment
from rich.text import Text
from textual import events
from textual.binding import Binding
from textual.geometry import Region, Size
from textual.message import Message
from textual.reactive import reactive
from textual.scroll_view import ScrollView
from textual.strip import Strip

Row = Sequence[Text]


@dataclass(frozen=True)
class Column:
    key: str
    label: Text
    width: int | None = None  # None: as wide as the widest cell drawn so far (it never narrows)


class RowTable(ScrollView, can_focus=True):
    """Rows of cells under a header, with a row cursor; ``show(keys, render)`` says what the rows are.

    The keys that move the cursor are priority bindings, run as the app reads them, in turn with the panes'
    keys that act on the highlighted row (a quick ↓ then d deletes the row below); home and end go to the
    first and the last row.
    """

    DEFAULT_CSS = """
    RowTable {
        background: $surface;
        color: $foreground;
        height: auto;
        max-height: 100%;
    }
    RowTable:focus {
        background-tint: $foreground 5%;
    }
    RowTable > .row-table--header {
        text-style: bold;
        background: $panel;
        color: $foreground;
    }
    RowTable > .row-table--cursor {
        background: $block-cursor-blurred-background;
        color: $block-cursor-blurred-foreground;
        text-style: $block-cursor-blurred-text-style;
    }
    RowTable:focus > .row-table--cursor {
        background: $block-cursor-background;
        color: $block-cursor-foreground;
        text-style: $block-cursor-text-style;
    }
    """
    COMPONENT_CLASSES = {"row-table--header", "row-table--cursor"}
    BINDINGS = [
        Binding("home", "first_row", "First row", show=False, priority=True, id="table.first_row"),
        Binding("end", "last_row", "Last row", show=False, priority=True, id="table.last_row"),
        Binding("up", "move(-1)", "Cursor up", show=False, priority=True),
        Binding("down", "move(1)", "Cursor down", show=False, priority=True),
        Binding("pageup", "page(-1)", "Page up", show=False, priority=True),
        Binding("pagedown", "page(1)", "Page down", show=False, priority=True),
    ]
    HELP = tuple(BINDINGS[:2])  # the two the help lists: the others are a table's usual keys

    @dataclass
    class RowHighlighted(Message):
        """The cursor moved to ``cursor_row``."""

        table: RowTable
        cursor_row: int

        @property
        def control(self) -> RowTable:
            return self.table

    cursor_row: reactive[int] = reactive(0, init=False, repaint=False)

    def __init__(self, columns: Sequence[Column] = (), cell_padding: int = 1, **kwargs) -> None:
        super().__init__(**kwargs)
        self.cell_padding = cell_padding
        self._columns: list[Column] = []
        self._widths: list[int] = []
        self._keys: list[Hashable] = []  # what each row shows: equal keys, nothing to draw again
        self._row: Callable[[int], Row] = lambda row: []  # not _render: Widget's own
        self._cells: dict[int, Row] = {}  # the cells of the rows drawn, by row
        self._strips: dict[int, Strip] = {}
        self._header: Strip | None = None
        self.set_columns(columns)

    # -- what the table shows --------------------------------------------------------------------------------

    @property
    def row_count(self) -> int:
        return len(self._keys)

    def set_columns(self, columns: Sequence[Column]) -> None:
        """Other columns: every row is drawn again."""
        self._columns = list(columns)
        self._widths = [
            column.width if column.width is not None else cell_len(column.label.plain) for column in columns
        ]
        self._cells.clear()
        self._forget_strips()
        self._measure(range(len(self._keys)))
        self._resize()

    def show(self, keys: Sequence[Hashable], render: Callable[[int], Row]) -> None:
        """``keys[i]`` identifies what row i shows (equal keys: nothing to draw again); ``render(i)`` gives its
        cells, as many as there are columns."""
        old, self._keys, self._row = self._keys, list(keys), render
        changed = [row for row, key in enumerate(self._keys) if row >= len(old) or old[row] != key]
        for row in [*changed, *range(len(self._keys), len(old))]:
            self._cells.pop(row, None)
            self._strips.pop(row, None)
        self._measure(changed)
        self._resize()  # repaints the rows on screen: those unchanged from their cached strips
        if self._keys and self.cursor_row >= len(self._keys):
            self.move_cursor(len(self._keys) - 1)

    def get_row_at(self, row: int) -> Row:
        return self._row_cells(row)

    def refresh_row(self, row: int) -> None:
        self.refresh(Region(0, row - int(self.scroll_y) + 1, self.size.width, 1))

    def _measure(self, rows: Sequence[int] | range) -> None:
        """Widen the columns sized to their cells for these rows (their cells are drawn now to know)."""
        auto = [index for index, column in enumerate(self._columns) if column.width is None]
        if not auto:
            return
        for row in rows:
            cells = self._row_cells(row)
            for index in auto:
                width = cell_len(cells[index].plain)
                if width > self._widths[index]:
                    self._widths[index] = width
                    self._forget_strips()

    def _resize(self) -> None:
        width = sum(self._widths) + 2 * self.cell_padding * len(self._widths)
        self.virtual_size = Size(width, len(self._keys) + 1)
        self.refresh()

    # -- drawing -------------------------------------------------------------------------------------------------

    def _row_cells(self, row: int) -> Row:
        cells = self._cells.get(row)
        if cells is None:
            cells = self._cells[row] = self._row(row)
        return cells

    def _line(self, cells: Row) -> Strip:
        """Cells padded or cut to their columns, as one strip."""
        line = Text(no_wrap=True, end="")
        pad = " " * self.cell_padding
        for cell, width in zip(cells, self._widths, strict=True):
            text = cell.copy()
            text.truncate(width)
            room = " " * (width - cell_len(text.plain))
            line.append(pad)
            line.append_text(Text(room) + text if cell.justify == "right" else text + Text(room))
            line.append(pad)
        return Strip(list(line.render(self.app.console)), self.virtual_size.width)

    def render_line(self, y: int) -> Strip:
        width = self.size.width
        scroll_x = int(self.scroll_x)
        if y == 0:
            if self._header is None:
                header = self._line([column.label for column in self._columns])
                self._header = header.apply_style(self.get_component_rich_style("row-table--header"))
            header = self._header.extend_cell_length(max(width + scroll_x, self._header.cell_length))
            return header.crop(scroll_x, scroll_x + width)
        row = int(self.scroll_y) + y - 1
        if row >= len(self._keys):
            return Strip.blank(width, self.rich_style)
        strip = self._strips.get(row)
        if strip is None:
            strip = self._strips[row] = self._line(self._row_cells(row))
        if row == self.cursor_row:
            strip = strip.extend_cell_length(max(width + scroll_x, strip.cell_length))
            cursor = self.get_component_rich_style("row-table--cursor")
            strip = Strip(Segment.apply_style(strip, post_style=cursor), strip.cell_length)
        return strip.crop(scroll_x, scroll_x + width)

    def notify_style_update(self) -> None:
        super().notify_style_update()
        self._forget_strips()  # a new theme: the cells' colours come from it

    def _forget_strips(self) -> None:
        self._strips.clear()
        self._header = None

    # -- the cursor ----------------------------------------------------------------------------------------------

    def move_cursor(self, row: int) -> None:
        if not self._keys:
            return
        self.cursor_row = min(max(row, 0), len(self._keys) - 1)

    def watch_cursor_row(self, old: int, new: int) -> None:
        self.refresh_row(old)
        self.refresh_row(new)
        visible = self.size.height - 1
        if new < self.scroll_y:
            self.scroll_to(y=new, animate=False, immediate=True)
        elif visible > 0 and new >= self.scroll_y + visible:
            self.scroll_to(y=new - visible + 1, animate=False, immediate=True)
        self.post_message(self.RowHighlighted(self, new))

    def action_move(self, step: int) -> None:
        self.move_cursor(self.cursor_row + step)

    def action_page(self, step: int) -> None:
        self.move_cursor(self.cursor_row + step * max(self.size.height - 2, 1))

    def action_first_row(self) -> None:
        self.move_cursor(0)

    def action_last_row(self) -> None:
        self.move_cursor(len(self._keys) - 1)

    def on_click(self, event: events.Click) -> None:
        if event.y > 0:
            self.move_cursor(int(self.scroll_y) + event.y - 1)

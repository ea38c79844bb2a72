"""Tables that never cut a number or a word (issue 21): a boxed rich table when it
fits the width, else a plain layout of whole cells (lines may run past the width; a
terminal wraps them, a log keeps them).

A :class:`Grid` holds the cells as text; :func:`emit` prints it on the console of
:func:`crankfe.cli._app.console` (which, off a terminal, wraps no prose line either).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from ._app import console

if TYPE_CHECKING:
    from rich.table import Table

__all__ = ["Grid", "emit"]


@dataclass(frozen=True)
class Grid:
    """A table as text: ``title``, column ``headers`` (``left``: the left-aligned ones,
    others right-aligned), ``rows`` of cells and an optional ``caption``."""

    title: str
    headers: tuple[str, ...]
    rows: list[tuple[str, ...]] = field(default_factory=list)
    left: frozenset[str] = frozenset()
    caption: str | None = None

    def add(self, *cells: str) -> None:
        """Append a row (its cells, in column order)."""
        self.rows.append(tuple(cells))

    def rich(self) -> Table:
        """The boxed table, without title and caption; no cell wraps or is cut (it is
        printed only when it fits)."""
        from rich.table import Table

        table = Table()  # title and caption: lines of their own (never wrapped in a log)
        for h in self.headers:
            table.add_column(h, justify="left" if h in self.left else "right", no_wrap=True)
        for row in self.rows:
            table.add_row(*row)
        return table

    def width(self) -> int:
        """The boxed table's natural width, as rich measures it (rendering it once more
        cost ~5 ms): each column's widest cell plus one space each side, and the n + 1
        rules of its edges and column separators."""
        from rich.cells import cell_len

        cols = zip(self.headers, *self.rows)
        return sum(max(cell_len(c) for c in col) + 2 for col in cols) + len(self.headers) + 1

    def plain(self) -> list[str]:
        """The plain layout: title, header, rows, caption; cells padded, two spaces apart."""
        cols = list(zip(self.headers, *self.rows))
        widths = [max(len(c) for c in col) for col in cols]

        def line(cells: tuple[str, ...]) -> str:
            out = [c.ljust(w) if h in self.left else c.rjust(w)
                   for c, w, h in zip(cells, widths, self.headers)]  # fmt: skip
            return "  ".join(out).rstrip()

        body = [line(self.headers), "  ".join("-" * w for w in widths)]
        body += [line(r) for r in self.rows]
        return [self.title, *body, *([self.caption] if self.caption else [])]


def emit(grid: Grid) -> None:
    """Print ``grid``: boxed when it fits the console's width, else plain."""
    con = console()
    if grid.width() > con.width:
        for text in grid.plain():
            con.print(text, soft_wrap=True)
        return
    con.print(grid.title)
    con.print(grid.rich(), soft_wrap=False)
    if grid.caption:
        con.print(grid.caption)

"""Split long array work over the machine's cores: numpy releases the GIL inside its ufuncs."""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from functools import cache

# Below this many rows the threads cost more than they save.
MIN_ROWS_PER_THREAD = 100_000
# Blocks this long keep temporaries in the core's 4 MiB cache yet make each numpy call long enough that
# the two threads rarely wait for the GIL between calls (measured: 65536 beat 16384 and 262144 here).
BLOCK_ROWS = 65_536


@cache
def _pool() -> ThreadPoolExecutor:
    return ThreadPoolExecutor(max_workers=os.cpu_count() or 1, thread_name_prefix="virbot-array")


def for_row_ranges(n: int, work: Callable[[int, int], None], block_rows: int = BLOCK_ROWS) -> None:
    """Call ``work(start, stop)`` over consecutive slices of ``range(n)`` of at most ``block_rows`` rows, in
    parallel when ``n`` is large."""
    threads = min(os.cpu_count() or 1, max(1, n // MIN_ROWS_PER_THREAD))
    if threads == 1:
        _in_blocks(0, n, work, block_rows)
        return
    bounds = [n * k // threads for k in range(threads + 1)]
    futures = [_pool().submit(_in_blocks, a, b, work, block_rows) for a, b in zip(bounds, bounds[1:], strict=False)]
    for future in futures:
        future.result()


def _in_blocks(start: int, stop: int, work: Callable[[int, int], None], block_rows: int) -> None:
    for a in range(start, stop, block_rows):
        work(a, min(a + block_rows, stop))

"""Split long array work over the machine's cores: numpy releases the GIL inside its ufuncs."""

from __future__ import annotations

import os
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from functools import cache

# Below this many rows the threads cost more than they save.
MIN_ROWS_PER_THREAD = 100_000
# Blocks this long keep temporaries in the core's 4 MiB cache yet make each numpy call long enough that
# the two threads rarely wait for the GIL between calls (measured: 65536 beat 16384 and 262144 here).
BLOCK_ROWS = 65_536
# Address space a worker thread reserves when it starts, touched or not: a glibc malloc arena (64 MiB) and
# its stack (8 MiB). It counts against an address-space limit (ulimit -v), not against free memory.
THREAD_ADDRESS_SPACE = 72 * 2**20
_THREAD_PREFIX = "virbot-array"
_CORES = os.cpu_count() or 1  # asked once: os.cpu_count() costs 15 µs, more than a small array's work


@cache
def _pool() -> ThreadPoolExecutor:
    return ThreadPoolExecutor(max_workers=_CORES, thread_name_prefix=_THREAD_PREFIX)


def _threads_for(n: int) -> int:
    return min(_CORES, max(1, n // MIN_ROWS_PER_THREAD))


def thread_address_space(n: int) -> int:
    """The address space ``for_row_ranges(n, ...)`` would reserve for threads not yet started (bytes)."""
    threads = _threads_for(n)
    if threads == 1:
        return 0
    started = sum(thread.name.startswith(_THREAD_PREFIX) for thread in threading.enumerate())
    return max(0, threads - started) * THREAD_ADDRESS_SPACE


def for_row_ranges(n: int, work: Callable[[int, int], None], block_rows: int = BLOCK_ROWS) -> None:
    """Call ``work(start, stop)`` over consecutive slices of ``range(n)`` of at most ``block_rows`` rows, in
    parallel when ``n`` is large."""
    threads = _threads_for(n)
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


def background_pool() -> ThreadPoolExecutor | None:
    """The pool's threads, for a stage of a pipeline that runs beside this thread; None on a machine of one
    core, where the stage is better run in line."""
    return _pool() if _CORES > 1 else None

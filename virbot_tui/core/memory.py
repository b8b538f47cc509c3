"""How much more memory this process may take, and how running out of it shows.

Two things bound it: the machine's free memory (``MemAvailable``) and the process's own address-space
limit (``ulimit -v``, RLIMIT_AS) less what it has mapped already. The second counts address space that is
reserved but never touched (a thread's stack, a malloc arena), which free memory does not.
"""

from __future__ import annotations

import os
import resource

GIB = 2**30


def memory_shortfall(resident: int, address_space: int | None = None) -> str | None:
    """What keeps this process from taking ``resident`` more bytes of memory, ``address_space`` (default:
    as many) more of address space; None when both fit. In a message's words: "the 1.2 GiB this machine has
    free" or "the 0.3 GiB left under this process's address-space limit (ulimit -v)"."""
    address_space = resident if address_space is None else address_space
    free = _free_memory()
    if free is not None and resident > free:
        return f"the {free / GIB:.1f} GiB this machine has free"
    room = _address_space_left()
    if room is not None and address_space > room:
        return f"the {max(room, 0) / GIB:.1f} GiB left under this process's address-space limit (ulimit -v)"
    return None


def memory_limits() -> str:
    """The memory this process may have, for a message: "the machine has 3.1 GiB free; this process's
    address-space limit (ulimit -v) is 0.4 GiB"."""
    free = _free_memory()
    said = [] if free is None else [f"the machine has {free / GIB:.1f} GiB free"]
    limit, _ = resource.getrlimit(resource.RLIMIT_AS)
    if limit != resource.RLIM_INFINITY:
        said.append(f"this process's address-space limit (ulimit -v) is {limit / GIB:.1f} GiB")
    return "; ".join(said) or "the memory this machine has"


def is_out_of_memory(error: BaseException) -> bool:
    """A MemoryError, or the SystemError CPython raises when memory ran out inside a C call that then
    could not even make the MemoryError ("error return without exception set")."""
    if isinstance(error, MemoryError):
        return True
    text = str(error)
    return isinstance(error, SystemError) and ("without exception set" in text or "without setting an" in text)


def _free_memory() -> int | None:
    try:
        with open("/proc/meminfo") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_AVPHYS_PAGES")
    except (OSError, ValueError):
        return None


def _address_space_left() -> int | None:
    """RLIMIT_AS less the address space mapped now; None without a limit."""
    limit, _ = resource.getrlimit(resource.RLIMIT_AS)
    if limit == resource.RLIM_INFINITY:
        return None
    try:
        with open("/proc/self/statm") as statm:
            mapped = int(statm.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        mapped = 0
    return limit - mapped

"""Process memory tuning for the hot path.

Planning a frame allocates and frees a few arrays of about a megabyte. With
glibc's default settings such arrays are returned to the operating system on
``free`` and page-faulted back on the next frame, which on some machines costs
more than the arithmetic. :func:`keep_freed_memory` asks glibc to keep freed
memory in the process instead. The ``fuzzypass`` command and server call it;
library users can call it once at start-up (or set ``MALLOC_TOP_PAD_``).

Example:
    >>> keep_freed_memory() in (True, False)
    True
"""

from __future__ import annotations

import ctypes
import ctypes.util
import sys

__all__ = ["keep_freed_memory"]

_M_TRIM_THRESHOLD = -1
_M_TOP_PAD = -2
_M_MMAP_THRESHOLD = -3
_done: bool | None = None


def keep_freed_memory(pad_bytes: int = 64 << 20) -> bool:
    """Keep up to ``pad_bytes`` of freed heap memory for reuse (glibc only).

    Args:
        pad_bytes: How much freed memory glibc may keep and how large an
            allocation may be before it gets its own mapping.

    Returns:
        True where the settings were applied (Linux with glibc), else False.
    """
    global _done
    if _done is not None:
        return _done
    _done = False
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        mallopt = libc.mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes = [ctypes.c_int, ctypes.c_int]
    ok = mallopt(_M_MMAP_THRESHOLD, pad_bytes) == 1
    ok &= mallopt(_M_TRIM_THRESHOLD, 2 * pad_bytes) == 1
    ok &= mallopt(_M_TOP_PAD, pad_bytes) == 1
    _done = bool(ok)
    return _done

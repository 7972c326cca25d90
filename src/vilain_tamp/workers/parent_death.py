"""A process that dies with its parent: the kernel's parent-death signal, asked for at once."""

from __future__ import annotations

import ctypes
import os
import signal

_PR_SET_PDEATHSIG = 1  # from <linux/prctl.h>


def die_with_parent(parent: int | None = None) -> None:
    """Have the kernel kill this process when its parent ends; end now if `parent` is already gone
    (it ended before the request: the kernel would never tell)."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)  # the running program's symbols: libc's prctl among them
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):  # pragma: no cover - not Linux: a child may outlive a killed parent
        return
    if parent is not None and os.getppid() != parent:
        os._exit(1)

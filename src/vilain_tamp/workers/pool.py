"""A pool that runs each task in a fresh process, and how to stop it on an interrupt.

Why fresh processes: OMPL's global random state, MuJoCo models and planner caches must not carry
over from one episode (or one labelled problem) to the next, so results do not depend on the
number of workers or on what a worker ran before. A fork server that has imported `preload`
starts each child warm (spawn where there is no fork server), and each child first freezes what
it inherited out of the garbage collector's sight (`gc.freeze`): a collection would otherwise walk
every inherited object and so copy the pages they share with the fork server. Each child also
asks the kernel to end it when its parent (the fork server) ends (`PR_SET_PDEATHSIG`): the fork
server ends when the process that started the pool does, so a sweep killed by SIGKILL, or a Ray
actor killed on Ctrl-C, leaves no episode running on unseen.
"""

from __future__ import annotations

import ctypes
import gc
import multiprocessing
import os
import signal
from concurrent.futures import ProcessPoolExecutor

_PR_SET_PDEATHSIG = 1  # from <linux/prctl.h>


def default_workers() -> int:
    """The CPUs this process may use (its affinity mask, not the machine's count)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def _context(preload: str) -> multiprocessing.context.BaseContext:
    if "forkserver" in multiprocessing.get_all_start_methods():
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload([preload])
        return context
    return multiprocessing.get_context("spawn")


def _start_child() -> None:
    """A new child's first step: die with the fork server, and hide what it inherited from the GC."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)  # the running program's symbols: libc's prctl among them
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):  # pragma: no cover - not Linux: the child outlives a killed parent
        pass
    gc.freeze()


def fresh_process_pool(workers: int, tasks: int, preload: str) -> ProcessPoolExecutor:
    """At most `workers` processes (no more than `tasks`), one task each; children preload `preload`."""
    return ProcessPoolExecutor(max_workers=max(1, min(workers, tasks)), mp_context=_context(preload),
                               max_tasks_per_child=1, initializer=_start_child)


def stop_pool(pool: ProcessPoolExecutor) -> None:
    """On interrupt: drop the queued tasks and end the children this pool started (by their pids)."""
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive():
            process.terminate()
    for process in processes:
        process.join(timeout=5)
    pool.shutdown(wait=True)

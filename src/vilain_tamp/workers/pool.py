"""A pool that runs each task in a fresh process, and how to stop it on an interrupt.

Why fresh processes: OMPL's global random state, MuJoCo models and planner caches must not carry
over from one episode (or one labelled problem) to the next, so results do not depend on the
number of workers or on what a worker ran before. A fork server that has imported `preload`
starts each child warm (spawn where there is no fork server), and each child first freezes what
it inherited out of the garbage collector's sight (`gc.freeze`): a collection would otherwise walk
every inherited object and so copy the pages they share with the fork server. Each child dies
with its fork server (workers/fork_guard.py), which ends when the process that started the pool
does: a sweep killed by SIGKILL, or a Ray actor killed on Ctrl-C, leaves no episode running on.

Why not reuse a process for several tasks: measured on 2 cores (issue 30), a task costs about
0.01-0.04 s to fork and 0.1 s of overhead in all, while a reused process saved a further 0.1 s
of overhead and some of the episode's own time, all of it warm caches (parsed scenes, settled
poses, compiled models): the very state that must not carry over, kept in modules others keep
adding to, so no list of resets would stay complete.
"""

from __future__ import annotations

import gc
import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor

from vilain_tamp.workers.parent_death import die_with_parent

FORK_GUARD = "vilain_tamp.workers.fork_guard"  # what the fork server imports besides the task's code


def default_workers() -> int:
    """The CPUs this process may use (its affinity mask, not the machine's count)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def _context(preload: tuple[str, ...]) -> multiprocessing.context.BaseContext:
    if "forkserver" in multiprocessing.get_all_start_methods():
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload([*preload, FORK_GUARD])
        return context
    return multiprocessing.get_context("spawn")


def _release_fork_server() -> None:
    """Close this child's copy of its owner's end of the fork server's liveness pipe.

    The fork server ends when that pipe reads end-of-file, i.e. when every copy of its write end
    is closed; multiprocessing hands each child a copy (for pools the child might start itself),
    so while a child lives, a dead owner's fork server would wait on it, and the child (which dies
    with the fork server) on the fork server. This pool's children start no pools."""
    from multiprocessing import forkserver

    server = getattr(forkserver, "_forkserver", None)
    alive = getattr(server, "_forkserver_alive_fd", None)
    if server is not None and alive is not None:
        os.close(alive)
        server._forkserver_alive_fd = None


def _start_child() -> None:
    """A new child's first step: let its fork server end with the owner, die with its parent, and
    hide what it inherited from the GC."""
    _release_fork_server()  # no fd to close in a spawned child
    die_with_parent()  # a spawned child (no fork server); a forked one did at its fork (fork_guard)
    gc.freeze()


def fresh_process_pool(workers: int, tasks: int, preload: str, also: tuple[str, ...] = ()) -> ProcessPoolExecutor:
    """At most `workers` processes (no more than `tasks`), one task each; children preload `preload`
    (and the modules `also`: what else each child would import first, such as the owner's main
    script's imports, which multiprocessing has every child run again)."""
    return ProcessPoolExecutor(max_workers=max(1, min(workers, tasks)), mp_context=_context((preload, *also)),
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

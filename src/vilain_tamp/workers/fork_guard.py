"""Children of a fork server die with it: imported by the fork server alone (its preload).

A child that outlives its fork server keeps running (an episode no one will record) or waits
forever on a queue whose both ends it holds. So each child asks the kernel to kill it when its
parent ends (`PR_SET_PDEATHSIG`), the moment it is forked, and ends at once if its parent has
already gone (the fork server ended between the fork and the request: the kernel would never
tell). The fork server ends when the process that started it does (a sweep, a Ray actor), so
nothing a pool started outlives its owner, even one killed with SIGKILL.

Imported only where forks are children to guard: registering this in a driver would tie every
process it forks to its life.
"""

from __future__ import annotations

import os

from vilain_tamp.workers.parent_death import die_with_parent

_forking_parent: list[int] = []  # the pid that forked, recorded just before the fork


def _before_fork() -> None:
    _forking_parent[:] = [os.getpid()]


def _in_child() -> None:
    die_with_parent(_forking_parent[0] if _forking_parent else None)


os.register_at_fork(before=_before_fork, after_in_child=_in_child)

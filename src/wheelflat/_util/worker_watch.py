"""Dask preload for a sweep's local workers: each ends by itself when the process that started it is gone.

A LocalCluster's workers are children of the sweep's own process (its nannies run there). When that process
is killed (SIGKILL, a crash), distributed's own safeguards do not always reach a forked worker: the keep-alive
pipes of nannies started together are inherited by their siblings across the fork, so none sees the pipe
close, and its last-resort exit is disabled because a forked worker inherits the in-process scheduler. So each
worker watches its parent itself: when it is re-parented (the parent died), it exits within
:data:`POLL_INTERVAL`. It also lets go of the parent's standard streams, so that a caller reading the
program's output is not kept waiting by workers that outlive it.
"""

from __future__ import annotations

import os
import threading
import time
from typing import Any

#: how often a worker checks that its parent is alive [s]
POLL_INTERVAL = 0.2
#: the environment variable by which the sweep's process tells its workers its process id
PARENT_ENV = "WHEELFLAT_SWEEP_PARENT"


def _watch(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(POLL_INTERVAL)
    os._exit(1)  # the parent is gone: nobody can use this worker's results any more


def dask_setup(worker: Any = None) -> None:
    """Called by distributed in each worker at its start (``distributed.worker.preload``)."""
    # the parent named by the sweep before it started its workers: a worker whose parent died while it started
    # (re-parented before it got here) ends at once
    parent = int(os.environ.get(PARENT_ENV, os.getppid()))
    with open(os.devnull, "r+b") as null:  # stdin, stdout and stderr no longer the parent's
        for fd in (0, 1, 2):
            os.dup2(null.fileno(), fd)
    threading.Thread(target=_watch, args=(parent,), name="wheelflat-parent-watch", daemon=True).start()

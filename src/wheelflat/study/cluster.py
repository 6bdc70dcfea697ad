"""The Dask side of a sweep, and this process's part in it: local clusters, the client, the heap.

A sweep's client and, for a LocalCluster, its scheduler and nannies run in the calling process; on
Linux the ``wheelflat`` program forks the workers from it (see :func:`local_cluster`). The helpers here
keep that process out of the workers' way: workers that start with what they need loaded, no full
garbage collections of inherited objects, and imports that the end of the study needs done while the
workers compute.
"""

from __future__ import annotations

import contextlib
import gc
import importlib
import logging
import os
import sys
import threading
from collections.abc import Iterator
from typing import Any

from ..params.parameters import EnvironmentFault, ParameterError

START_METHODS = ("fork", "spawn", "forkserver")


def prepare_workers() -> None:
    """Load here what a sweep's workers need (scipy.linalg and the BLAS libraries of the kernel fits, the
    compiled time loop), so that workers forked from this process start with it instead of each
    importing and loading it (about 1 s each)."""
    from ..solve.fast import warm_up
    from ..track.kernel import blas_libraries

    blas_libraries()
    warm_up()


def checked_start_method(method: str | None) -> str:
    """``method``, or ``spawn`` for None; anything else is refused in one line."""
    method = method or "spawn"
    if method not in START_METHODS:
        raise ParameterError(f"--start-method {method!r}: choose one of {', '.join(START_METHODS)}")
    return method


#: most local workers per CPU: more only share the same cores, and each costs a process and its memory
WORKERS_PER_CPU = 4


def checked_workers(workers: int | None) -> int:
    """The number of local workers: ``workers``, default the CPU count; refused in one line when it is not a
    whole number from 1 to :data:`WORKERS_PER_CPU` x the CPUs."""
    cpus = os.cpu_count() or 1
    if workers is None:
        return cpus
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= WORKERS_PER_CPU * cpus:
        raise ParameterError(
            f"--workers = {workers!r}: a whole number from 1 to {WORKERS_PER_CPU * cpus} "
            f"({WORKERS_PER_CPU} per CPU, {cpus} CPUs)"
        )
    return workers


def local_cluster(workers: int | None = None, start_method: str = "spawn") -> Any:
    """A LocalCluster of ``workers`` single-threaded processes (default: the CPU count), set up for sweeps.

    ``start_method`` is how the worker processes are made. ``spawn`` and ``forkserver`` start fresh
    interpreters (about 1 s, and 0.5 s to close). ``fork`` copies this process with wheelflat loaded
    (about 0.1 s, and 0.05 s to close), but is safe only in a process that runs no threads of its own
    beside the main one: a lock that such a thread holds at the fork (a stream being written, a logging
    handler) stays locked for ever in the copy. The ``wheelflat`` program owns its process and forks on
    Linux; a Python caller gets ``spawn`` unless it asks. A worker restarted later is spawned. Forked
    workers keep this process's BLAS: where it started multi-threaded, each restarts its threads
    (see :func:`wheelflat.__main__.program_environment`, which the program calls first).
    """
    import dask
    from distributed import LocalCluster

    method = checked_start_method(start_method)
    n = checked_workers(workers)
    if method == "fork":
        prepare_workers()
    config: dict[str, Any] = {
        # distributed sets MALLOC_TRIM_THRESHOLD_=65536 in its workers, which makes the kernel fits (large
        # temporary arrays) about twice as slow; leave glibc's default in our local workers
        "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
        "distributed.worker.multiprocessing-method": method,
        # background work of an idle 2-worker cluster: 16 % of a core with the defaults, 3 % with these
        # (the 20 ms event-loop tick of every server is most of it; the statistical profiler samples the
        # running task every 10 ms)
        "distributed.admin.tick.interval": "250ms",
        "distributed.admin.system-monitor.interval": "2s",
        "distributed.worker.memory.monitor-interval": "500ms",
        "distributed.worker.profile.enabled": False,
    }
    if method == "fork":
        # a forked worker ends when this process is gone (see _worker_watch): it inherits the keep-alive pipes
        # of its siblings and the in-process scheduler, which keep distributed's own safeguards from acting.
        # Spawned workers are left to distributed's (no orphan was seen there; a full-suite run with the watch
        # in spawned workers too once hung at exit, not reproduced in eight reruns)
        config["distributed.worker.preload"] = ["wheelflat._util.worker_watch"]
    # distributed's own log lines (a worker that lost its scheduler on Ctrl-C, a nanny stopped while it
    # started) are noise here: a failed task raises in the client, and a lost worker's cases go elsewhere.
    # The scheduler's HTTP server takes a free port (":0"): with None it takes 8787, and where that is taken (by
    # another cluster, or by a worker of one that inherited its socket) says so in a warning of three lines
    from .._util.worker_watch import PARENT_ENV

    os.environ[PARENT_ENV] = str(os.getpid())  # inherited by the workers, forked or spawned
    with dask.config.set(config), _quick_worker_start():
        return LocalCluster(
            n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0", silence_logs=logging.CRITICAL
        )


@contextlib.contextmanager
def _quick_worker_start(interval: float = 0.002) -> Iterator[None]:
    """While a LocalCluster starts, its nannies look for their new worker's "started" message every
    ``interval`` [s] instead of distributed's 0.05 s (``WorkerProcess._init_msg_interval``): a forked
    worker is up in a fraction of that, so the poll, not the worker, set the cluster's start time.
    Workers that a nanny restarts later keep distributed's default."""
    from distributed.nanny import WorkerProcess

    old = getattr(WorkerProcess, "_init_msg_interval", None)
    if not isinstance(old, float):  # another distributed: leave it as it is
        yield
        return
    WorkerProcess._init_msg_interval = interval
    try:
        yield
    finally:
        WorkerProcess._init_msg_interval = old


#: how long to try to reach a scheduler before saying it cannot be reached [s]
CONNECT_TIMEOUT = 10


def connect(workers: int | None, scheduler: str | None, start_method: str) -> tuple[Any, Any]:
    """(client, local cluster) for a sweep: the cluster at ``scheduler`` (or ``$DASK_SCHEDULER_ADDRESS``;
    no local cluster then), else a :func:`local_cluster` of ``workers`` processes."""
    from distributed import Client

    address = scheduler or os.environ.get("DASK_SCHEDULER_ADDRESS")
    if address:
        try:
            return Client(address, timeout=f"{CONNECT_TIMEOUT}s"), None
        except (OSError, TimeoutError, ValueError, TypeError) as e:
            reason = str(e).splitlines()[0] if str(e) else type(e).__name__
            raise EnvironmentFault(f"the Dask scheduler at {address} cannot be reached: {reason}") from None
    cluster = local_cluster(workers, start_method)
    # results come straight from the local workers, not relayed by the scheduler (which shares this
    # process and its cores with the client); a remote cluster's workers may not be reachable from here
    return Client(cluster, direct_to_workers=True), cluster


@contextlib.contextmanager
def quiet_distributed() -> Iterator[None]:
    """distributed's log lines in this process are held back while the block runs (its handlers filter them,
    and are handed back after): a client whose scheduler is gone logs a traceback of 40 lines at each try to
    reconnect, where the sweep says what happened in one line of its own."""
    # the records of its child loggers ("distributed.client") pass their own levels and reach the handlers
    # that distributed puts on "distributed" as it is imported: a filter there holds them all
    import distributed  # noqa: F401

    handlers = list(logging.getLogger("distributed").handlers)

    def hold(record: logging.LogRecord) -> bool:
        return False

    for h in handlers:
        h.addFilter(hold)
    try:
        yield
    finally:
        for h in handlers:
            h.removeFilter(hold)


@contextlib.contextmanager
def heap_frozen() -> Iterator[None]:
    """Python's garbage collector leaves the objects of this process alone while the sweep runs
    (``gc.freeze``, handed back by ``gc.unfreeze`` at the end), as Python's documentation advises for
    processes that fork without exec.

    The workers that a LocalCluster forks inherit the frozen objects, so their collections never walk
    (nor copy, page by page) the modules and data of this process: without it, the first large sweep of a
    process had a full collection of a sizeable fraction of a second here and in each worker at its start.
    Where something else has frozen objects already, the freeze is left to it.
    """
    if gc.get_freeze_count():
        yield
        return
    gc.freeze()
    try:
        yield
    finally:
        gc.unfreeze()


def import_in_background(modules: tuple[str, ...]) -> threading.Thread | None:
    """Import ``modules`` in a thread of their own, so that a fresh process loads them while the workers
    compute instead of after the last case; None where they are loaded already.

    To be called only once the local workers are forked: a process forked while a thread imports
    inherits that import's locks, held for ever. A module that fails here is imported again, and its
    error raised, where it is used.
    """
    missing = [m for m in modules if m not in sys.modules]
    if not missing:
        return None

    def load() -> None:
        for name in missing:
            with contextlib.suppress(Exception):
                importlib.import_module(name)

    thread = threading.Thread(target=load, name="wheelflat-import")
    thread.start()
    return thread

"""Ctrl-C (SIGINT) held off while a block runs, or checked for where Python may drop it; imports nothing
heavy."""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Callable, Iterator
from typing import Any

INTERRUPTED = 130  # what the command line returns after Ctrl-C (128 + SIGINT, the shell's number for it)


def from_ctrl_c(e: BaseException) -> bool:
    """Whether Ctrl-C is what raised ``e``: a KeyboardInterrupt that Python wrapped on its way out, as Python 3.11
    does when it lands while a module being imported makes a class ("Error calling __set_name__ ...", a
    RuntimeError from it; seen once in 200 interrupted sweeps), or one that another error was raised in
    handling."""
    seen: set[int] = set()
    cause: BaseException | None = e
    while cause is not None and id(cause) not in seen:
        if isinstance(cause, KeyboardInterrupt):
            return True
        seen.add(id(cause))
        cause = cause.__cause__ or cause.__context__
    return False


@contextlib.contextmanager
def _sigint_handler(handler: Callable[[int, Any], None]) -> Iterator[None]:
    """``handler`` answers Ctrl-C while the block runs. Only the main thread receives signals; elsewhere
    nothing is installed. A handler that the block installs in its place is kept after it (a command that
    ignores Ctrl-C from the moment its work is done goes on ignoring it)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, handler)
    try:
        yield
    finally:
        if signal.getsignal(signal.SIGINT) is handler:
            signal.signal(signal.SIGINT, previous if previous is not None else signal.default_int_handler)


@contextlib.contextmanager
def interrupts_deferred() -> Iterator[None]:
    """Hold Ctrl-C until the block has run, then raise KeyboardInterrupt.

    For work that must not stop half-way: a Dask cluster interrupted while it starts or closes leaves
    processes and tracebacks behind.
    """
    caught: list[int] = []
    with _sigint_handler(lambda signum, frame: caught.append(signum)):
        yield
    if caught:
        raise KeyboardInterrupt


@contextlib.contextmanager
def interrupts_checked() -> Iterator[Callable[[], None]]:
    """Ctrl-C raises KeyboardInterrupt as usual and is also remembered; the ``check`` yielded raises it
    again if Python dropped it, as it does when the signal lands in a garbage-collector callback, a
    weakref finaliser or ``__del__`` ("Exception ignored in ..."). Call ``check`` at safe points."""
    caught: list[int] = []

    def handler(signum: int, frame: Any) -> None:
        caught.append(signum)
        raise KeyboardInterrupt

    def check() -> None:
        if caught:
            raise KeyboardInterrupt

    with _sigint_handler(handler):
        yield check

"""Ctrl-C (SIGINT) held off while a block runs, or checked for where Python may drop it; imports nothing
heavy."""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Callable, Iterator
from typing import Any


@contextlib.contextmanager
def interrupts_deferred() -> Iterator[None]:
    """Hold Ctrl-C until the block has run, then raise KeyboardInterrupt.

    For work that must not stop half-way: a Dask cluster interrupted while it starts or closes leaves
    processes and tracebacks behind. Only the main thread receives signals; elsewhere this does nothing.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: caught.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous if previous is not None else signal.default_int_handler)
    if caught:
        raise KeyboardInterrupt


@contextlib.contextmanager
def interrupts_checked() -> Iterator[Callable[[], None]]:
    """Ctrl-C raises KeyboardInterrupt as usual and is also remembered; the ``check`` yielded raises it
    again if Python dropped it, as it does when the signal lands in a garbage-collector callback, a
    weakref finaliser or ``__del__`` ("Exception ignored in ..."). Call ``check`` at safe points.
    Only the main thread receives signals; elsewhere ``check`` does nothing."""
    caught: list[int] = []

    def check() -> None:
        if caught:
            raise KeyboardInterrupt

    if threading.current_thread() is not threading.main_thread():
        yield check
        return

    def handler(signum: int, frame: Any) -> None:
        caught.append(signum)
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, handler)
    try:
        yield check
    finally:
        signal.signal(signal.SIGINT, previous if previous is not None else signal.default_int_handler)

"""A line on stderr for work that turns out slow: said while it runs, once it has taken longer than a user
should wait in silence (the first compile of a time loop on a machine, for one)."""

from __future__ import annotations

import contextlib
import sys
import threading
from collections.abc import Iterator

#: how long work may run before it is announced [s]: below the 2 s a user should wait without a word
NOTICE_AFTER = 1.5


#: the messages said once in this process (:func:`notice_if_slow`'s ``once``)
_SAID: set[str] = set()


@contextlib.contextmanager
def notice_if_slow(message: str, after: float = NOTICE_AFTER, once: bool = False) -> Iterator[None]:
    """Within it, ``message`` is printed on stderr (one line, ``wheelflat: ...``) if the block is still running
    ``after`` [s] from its start; nothing is printed for a block that ends sooner. With ``once``, a message
    already printed in this process is not printed again (work of one kind done many times in a row, a bogie
    wagon's sixteen kernels, is said once, its message saying "each")."""
    if once and message in _SAID:
        yield
        return

    def say() -> None:
        _SAID.add(message)
        print(f"wheelflat: {message}", file=sys.stderr, flush=True)

    timer = threading.Timer(after, say)
    timer.daemon = True  # never keeps the process alive
    timer.start()
    try:
        yield
    finally:
        timer.cancel()

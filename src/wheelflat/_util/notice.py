"""A line on stderr for work that turns out slow: said while it runs, once it has taken longer than a user
should wait in silence (the first compile of a time loop on a machine, for one)."""

from __future__ import annotations

import contextlib
import sys
import threading
from collections.abc import Iterator

#: how long work may run before it is announced [s]: below the 2 s a user should wait without a word
NOTICE_AFTER = 1.5


@contextlib.contextmanager
def notice_if_slow(message: str, after: float = NOTICE_AFTER) -> Iterator[None]:
    """Within it, ``message`` is printed on stderr (one line, ``wheelflat: ...``) if the block is still running
    ``after`` [s] from its start; nothing is printed for a block that ends sooner."""
    timer = threading.Timer(after, lambda: print(f"wheelflat: {message}", file=sys.stderr, flush=True))
    timer.daemon = True  # never keeps the process alive
    timer.start()
    try:
        yield
    finally:
        timer.cancel()

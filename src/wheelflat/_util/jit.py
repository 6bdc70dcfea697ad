"""numba's ``njit`` for the package, with its on-disk cache kept in a folder named after the package's source.

numba checks a cached function against its own file only: a change to a function that it calls from
another file goes unseen, and the old compiled code keeps running (numba issue #1833, and the caveats of
``cache=True`` in numba's documentation). The compiled loops here call the track memory, the contact and
the vehicle's laws from other modules, so every compiled function of the package is cached in
``<base>/wheelflat-<hash>``, the hash taken over all the package's source files: any change compiles
afresh, and an unchanged package loads what it compiled before. ``<base>`` is $NUMBA_CACHE_DIR where it
is set, else ~/.cache/wheelflat/numba; where it cannot be written numba falls back to its own places.
"""

from __future__ import annotations

import functools
import hashlib
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numba
from numba.core import config as _config

config: Any = _config  # its settings are set at import, from the environment: no stubs know them

PACKAGE = Path(__file__).resolve().parent.parent  # the whole package, not this folder


def source_key(root: Path = PACKAGE) -> str:
    """A hash of every ``.py`` file under ``root``, names and contents [-] (16 hex digits)."""
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(b"\0")
        digest.update(path.read_bytes())
        digest.update(b"\0")
    return digest.hexdigest()[:16]


@functools.cache
def cache_folder() -> str:
    """Where the package's compiled functions are cached (see the module docstring)."""
    base = os.environ.get("NUMBA_CACHE_DIR") or str(Path.home() / ".cache" / "wheelflat" / "numba")
    return str(Path(base) / f"wheelflat-{source_key()}")


def njit(*args: Any, **kwargs: Any) -> Any:
    """``numba.njit`` with the same arguments; with ``cache=True`` the cache is kept in :func:`cache_folder`."""
    if args and callable(args[0]):  # used bare, @njit
        return njit(**kwargs)(args[0])

    def decorate(func: Callable[..., Any]) -> Any:
        if not kwargs.get("cache"):
            return numba.njit(*args, **kwargs)(func)
        before = config.CACHE_DIR
        config.CACHE_DIR = cache_folder()  # read once, when numba sets the function's cache up here
        try:
            return numba.njit(*args, **kwargs)(func)
        finally:
            config.CACHE_DIR = before

    return decorate

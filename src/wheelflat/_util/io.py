"""Files written whole or not at all, and write failures said as the environment's fault."""

from __future__ import annotations

import errno
import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from .signals import interrupts_deferred


def write_atomic(path: Path, write: Any) -> None:
    """Call ``write(tmp_path)`` then rename the temporary file onto ``path``."""
    write_atomic_many([(path, write)])


#: a folder with less free space than this after a failed write is taken as full [bytes]
FULL_DISK = 1 << 20


def write_error(e: Exception, path: Path) -> OSError:
    """An OSError naming ``path`` for a failed write, whatever the writer raised (netCDF says "HDF error" for a
    full disk): the command line reports it in one line as the environment's fault, not as a bug."""
    try:
        full = shutil.disk_usage(path.parent).free < FULL_DISK
    except OSError:
        full = False
    if full or (isinstance(e, OSError) and e.errno in (errno.ENOSPC, errno.EDQUOT)):
        return OSError(errno.ENOSPC, "No space left on device", str(path))
    if isinstance(e, OSError):
        return OSError(e.errno, e.strerror or str(e), str(path))
    return OSError(errno.EIO, f"{type(e).__name__}: {e}", str(path))


def write_atomic_many(
    items: list[tuple[Path, Any]], replace: bool = True, committing: Callable[[], None] | None = None
) -> None:
    """Write every file to a temporary name beside it, then rename them all into place.

    An interruption before the renames leaves every old file (or none) and no temporary file; Ctrl-C while
    the writers run is held until they end, then raised before the first rename. With
    ``replace=False`` no existing file is replaced, not even one that another process wrote while this one
    worked: each is linked into place, which fails where the name exists (then none of them is kept).
    ``committing`` is called once every file is written, just before the renames: the moment the work
    becomes done (the command line stops answering Ctrl-C there); what it raises leaves no file.
    """
    temps: list[tuple[str, Path]] = []
    try:
        # Ctrl-C is held while the writers run and raised before the renames: a KeyboardInterrupt inside
        # xarray's to_netcdf leaves its file lock taken, and closing the file on the way out then waits on it
        # for ever (a deadlock, seen about once in 100-200 interrupted sweeps).
        with interrupts_deferred():
            for path, write in items:
                path.parent.mkdir(parents=True, exist_ok=True)
                fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
                os.close(fd)
                temps.append((tmp, path))
                try:
                    write(Path(tmp))
                except Exception as e:
                    raise write_error(e, path) from None
                umask = os.umask(0)
                os.umask(umask)
                os.chmod(tmp, 0o666 & ~umask)
        if committing is not None:
            committing()
        if replace:
            for tmp, path in temps:
                os.replace(tmp, path)
        else:
            placed: list[Path] = []
            try:
                for tmp, path in temps:
                    os.link(tmp, path)  # atomic, and refused where the name exists
                    placed.append(path)
            except FileExistsError as e:
                for path in placed:
                    path.unlink(missing_ok=True)
                raise FileExistsError(
                    errno.EEXIST, "written meanwhile by another process; add --force", e.filename
                ) from None
            for tmp, _ in temps:
                Path(tmp).unlink(missing_ok=True)
    except BaseException:
        for tmp, _ in temps:
            Path(tmp).unlink(missing_ok=True)
        raise

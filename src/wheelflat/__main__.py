"""The ``wheelflat`` program: ``python -m wheelflat`` and the ``wheelflat`` console script.

Ctrl-C is answered from the first moment, while the modules load too: the program cleans up, says
``interrupted ...`` in one line, and then ends *by* SIGINT, as Unix programs should after Ctrl-C, so
that a calling shell sees exit status 130 and stops its own loop or script too (a plain ``exit(130)``
would let ``for ...; do wheelflat ...; done`` carry on). Seen from Python's ``subprocess``, the return
code is ``-signal.SIGINT``.
"""

import os
import signal
import sys

from ._util.signals import INTERRUPTED, from_ctrl_c


def _die_by_sigint() -> None:
    sys.stdout.flush()
    sys.stderr.flush()
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    os.kill(os.getpid(), signal.SIGINT)
    sys.exit(INTERRUPTED)  # not reached where SIGINT kills (POSIX)


def _unraisable(info: "sys.UnraisableHookArgs") -> None:
    # Ctrl-C that lands in a garbage-collector callback or finaliser is dropped by Python, which prints
    # a traceback; the sweep notices it at its next check instead (wheelflat._util.signals.interrupts_checked)
    if info.exc_type is not KeyboardInterrupt:
        sys.__unraisablehook__(info)


#: BLAS thread counts of the program, the values Dask gives the workers it spawns
#: (``distributed.nanny.pre-spawn-environ``); a value the user has set is kept.
SINGLE_THREADED_BLAS = {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}


def program_environment() -> None:
    """Run BLAS single-threaded in this process; to be called before numpy loads.

    wheelflat's matrices are small (the track kernel fits run single-threaded anyway, see
    :func:`wheelflat.track.kernel.fit_kernel`). The reason is the sweep's workers, which the program forks on
    Linux: they inherit numpy's BLAS as it is, not Dask's environment, and an OpenBLAS that started
    with more than one thread starts its threads again in each forked worker at the first thread
    setting, threads that busy-wait a while before they sleep: CPU taken from every worker, and a
    slow first kernel fit in each (the measurements are in the commit that made this change).
    """
    for name, value in SINGLE_THREADED_BLAS.items():
        os.environ.setdefault(name, value)


def program() -> None:
    """Run :func:`wheelflat.cli.main` on ``sys.argv`` as the program, and exit with its code."""
    program_environment()
    sys.unraisablehook = _unraisable
    # SIGTERM (a job scheduler, `kill`) ends the program as Ctrl-C does: the same clean-up and one-line message
    signal.signal(signal.SIGTERM, lambda signum, frame: os.kill(os.getpid(), signal.SIGINT))
    try:
        from .cli import main

        code = main(program=True)
        signal.signal(signal.SIGINT, signal.SIG_IGN)  # the work is done: a late Ctrl-C changes nothing now
    except BaseException as e:
        # Ctrl-C outside main's own answer to it: while the command line loads (bare, or wrapped,
        # _signals.from_ctrl_c) or in main's first lines, before its handler
        if not from_ctrl_c(e):
            raise
        print("interrupted", file=sys.stderr)
        _die_by_sigint()
    if code == INTERRUPTED:
        _die_by_sigint()
    sys.exit(code)


if __name__ == "__main__":
    program()

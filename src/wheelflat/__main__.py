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

from ._signals import INTERRUPTED


def _die_by_sigint() -> None:
    sys.stdout.flush()
    sys.stderr.flush()
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    os.kill(os.getpid(), signal.SIGINT)
    sys.exit(INTERRUPTED)  # not reached where SIGINT kills (POSIX)


def _unraisable(info: "sys.UnraisableHookArgs") -> None:
    # Ctrl-C that lands in a garbage-collector callback or finaliser is dropped by Python, which prints
    # a traceback; the sweep notices it at its next check instead (wheelflat._signals.interrupts_checked)
    if info.exc_type is not KeyboardInterrupt:
        sys.__unraisablehook__(info)


def program() -> None:
    """Run :func:`wheelflat.cli.main` on ``sys.argv`` as the program, and exit with its code."""
    sys.unraisablehook = _unraisable
    try:
        from .cli import main
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        _die_by_sigint()
    code = main(program=True)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the work is done: a late Ctrl-C changes nothing now
    if code == INTERRUPTED:
        _die_by_sigint()
    sys.exit(code)


if __name__ == "__main__":
    program()

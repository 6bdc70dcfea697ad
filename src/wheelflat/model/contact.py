"""Wheel/rail contact: Hertz's law, its linearisation, loss of contact (Eqs. 8-11, 18)."""

from __future__ import annotations

import math

from .._util.jit import njit
from ..params.parameters import Contact


def static_deflection(static_load: float, hertz_constant: float) -> float:
    """delta_o = (Qo / CH)^(2/3), Eq. (10) [m].

    Parameters
    ----------
    static_load : Qo [N]
    hertz_constant : CH [N/m^1.5]
    """
    return (static_load / hertz_constant) ** (2.0 / 3.0)  # Eq. (10)


def linear_stiffness(static_load: float, contact: Contact) -> float:
    """Contact stiffness of the linearised law, kH = Qo / delta_o, Eq. (9) [N/m].

    An explicit ``contact.stiffness`` overrides Eqs. (9)-(10).
    """
    if contact.stiffness is not None:
        return float(contact.stiffness)
    return static_load / static_deflection(static_load, contact.hertz_constant)  # Eq. (9)


def contact_force(
    compression: float, compliance: float, static_load: float, law: str, stiffness: float, hertz_constant: float
) -> float:
    """Contact force Q >= 0 consistent with the rail's instantaneous response [N].

    The rail under the wheel moves by ``compliance * (Q - Qo)`` in addition to its known history, so the
    contact compression is ``delta = compression - compliance (Q - Qo)`` and Q solves

    * linear (Eqs. 8, 18): ``Q = kH delta`` (``kH delta_o = Qo``),
    * Hertz: ``Q = CH delta^(3/2)``,

    each with ``Q = 0`` when ``delta <= 0`` (Eq. 11: the wheel leaves the rail).

    Parameters
    ----------
    compression : delta_o + dzw - (rail history) - r, the compression if the rail did not yield [m]
    compliance : instantaneous rail compliance, weight c_0 of the convolution [m/N]
    static_load : Qo [N]
    law : ``"linear"`` or ``"hertz"``
    stiffness : kH [N/m], used by the linear law
    hertz_constant : CH [N/m^1.5], used by the Hertz law
    """
    return float(
        solve_contact(
            float(compression), float(compliance), float(static_load), law == "hertz", float(stiffness),
            float(hertz_constant),
        )
    )  # fmt: skip


@njit(cache=True, nogil=True)
def solve_contact(
    compression: float, compliance: float, static_load: float, hertz: bool, stiffness: float, hertz_constant: float
) -> float:
    """:func:`contact_force` with the law as a flag; compiled, so that both solvers share it.

    Note: numba's cache of a caller in another module (``fast._march``) is not invalidated when this
    function changes; the agreement tests of the two solvers would show a stale cache.
    """
    d = compression + compliance * static_load  # compression at Q = 0
    if d <= 0.0:
        return 0.0  # Eq. (11)
    if not hertz:
        return stiffness * d / (1.0 + stiffness * compliance)  # Eq. (18) solved for Q
    # Hertz: F(Q) = Q - CH (d - c Q)^1.5 is increasing and concave on [0, d/c]; Newton from the
    # uncoupled value converges monotonically.
    q = hertz_constant * d * math.sqrt(d)
    for _ in range(50):
        s = max(d - compliance * q, 0.0)
        root = math.sqrt(s)
        f = q - hertz_constant * s * root
        fp = 1.0 + 1.5 * hertz_constant * compliance * root
        step = f / fp
        q -= step
        if abs(step) <= 1e-13 * q:
            break
    return q

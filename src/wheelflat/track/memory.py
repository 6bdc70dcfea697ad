"""The track's memory behind a narrow interface: the history at the contacts, the instantaneous compliance,
and committing the new forces.

The rail displacement under wheel a at step i is the history of the dynamic contact forces of every wheel b
convolved with the weights of the pair (a, b), plus the instantaneous part ``C0[a, b] dQ_b[i]`` that the
contact solves implicitly. :class:`TrackMemory` holds the weights as a block: exact near weights
``near[a, b, j]`` for lags ``0 <= j < n0`` and, beyond them, a sum of damped exponentials (``poles``,
``residues``) run as a recursion, so that a step costs the same whatever the history (the direct weights are
the case with no poles). Both solvers see the track only through this: the reference solver convolves the
near weights directly (:meth:`TrackMemory.history_direct`), the fast solver's loop calls :func:`history`
and :func:`commit`. A second track model (a periodically supported rail) is another way to fill the block
and these two functions, not a change of the march.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from .._util.jit import njit
from ..params.parameters import ParameterError

#: a response under one wheel to another's force within the same step, relative to the point's, below which
#: it is left out (the contact of each wheel is solved alone within the step)
INSTANT_CROSS_TOLERANCE = 1e-4


def tail_weights(poles: np.ndarray, residues: np.ndarray, n: int) -> np.ndarray:
    """The first n weights of an exponential tail, ``Re sum_k a_k zeta_k^j`` for j = 0 .. n-1 [m/N]."""
    j = np.arange(n)
    return np.asarray((residues[None, :] * poles[None, :] ** j[:, None]).sum(axis=1).real)


@dataclass(frozen=True, eq=False)
class TrackMemory:
    """The track's convolution weights between the wheels, as arrays.

    Attributes
    ----------
    near : ``near[a, b, j]``, response under wheel a to wheel b's force j steps ago (ramp weights) [m/N];
        ``near[:, :, 0]`` is the instantaneous compliance
    poles : ``poles[a, b, k]``, the factors per step of the exponential tail beyond the near weights [-]
    residues : ``residues[a, b, k]``, their weights [m/N]
    lengths : ``lengths[a, b]``, the pair's own number of near weights (the rest of ``near[a, b]`` is zero
        padding), where its tail begins: lag j >= lengths[a, b] weighs ``Re sum_k a_k zeta_k^(j - lengths)``;
        default every pair's the whole ``near`` [-]
    terms : ``terms[a, b]``, the pair's own number of tail terms (the rest zero padding); default all [-]
    """

    near: np.ndarray
    poles: np.ndarray
    residues: np.ndarray
    lengths: np.ndarray | None = None
    terms: np.ndarray | None = None

    def __post_init__(self) -> None:
        near = np.ascontiguousarray(self.near, dtype=float)
        poles = np.ascontiguousarray(self.poles, dtype=np.complex128)
        residues = np.ascontiguousarray(self.residues, dtype=np.complex128)
        if near.ndim != 3 or near.shape[0] != near.shape[1] or near.shape[2] < 2:
            raise ParameterError(f"track memory: near weights of shape {near.shape}, expected (wheels, wheels, >= 2)")
        if poles.shape != residues.shape or poles.shape[:2] != near.shape[:2]:
            raise ParameterError(f"track memory: poles {poles.shape} and residues {residues.shape} do not match")
        c0 = near[:, :, 0]
        if np.any(c0 - np.diag(np.diag(c0))):
            raise ParameterError("track memory: an instantaneous compliance between two wheels is not supported yet")
        nw, _, n0 = near.shape
        lengths = np.full((nw, nw), n0) if self.lengths is None else np.asarray(self.lengths)
        terms = np.full((nw, nw), poles.shape[2]) if self.terms is None else np.asarray(self.terms)
        if lengths.shape != (nw, nw) or terms.shape != (nw, nw):
            raise ParameterError(f"track memory: lengths {lengths.shape}, terms {terms.shape}, expected ({nw}, {nw})")
        if lengths.min() < 2 or lengths.max() > n0 or terms.min() < 0 or terms.max() > poles.shape[2]:
            raise ParameterError("track memory: a pair's near length or number of tail terms is outside its arrays")
        for name, a in (("near", near), ("poles", poles), ("residues", residues)):
            object.__setattr__(self, name, a)
        object.__setattr__(self, "lengths", np.ascontiguousarray(lengths, dtype=np.int64))
        object.__setattr__(self, "terms", np.ascontiguousarray(terms, dtype=np.int64))

    @classmethod
    def single(
        cls, near: np.ndarray, poles: np.ndarray | None = None, residues: np.ndarray | None = None
    ) -> TrackMemory:
        """The memory of one wheel from its 1-d weights (and tail)."""
        none = np.zeros(0, dtype=np.complex128)
        p = none if poles is None else np.asarray(poles)
        r = none if residues is None else np.asarray(residues)
        return cls(np.asarray(near, dtype=float)[None, None, :], p[None, None, :], r[None, None, :])

    @classmethod
    def assembled(cls, pairs: list[list[tuple[np.ndarray, np.ndarray, np.ndarray]]]) -> TrackMemory:
        """The memory of several wheels from each pair's kernel ``pairs[a][b] = (near, poles, residues)``.

        The pairs' near parts differ in length (a response at a distance needs a longer one, see
        :mod:`wheelflat.track.cross_kernel`), and their tails in terms: each keeps its own (:attr:`lengths`,
        :attr:`terms`; the arrays are padded with zeros to the longest), so that a pair costs a step what its
        own kernel does. A response at a distance within the first step (an Euler-Bernoulli rail's bending
        waves have no top speed: 5e-6 of the point's at 2 m) is left out where it is below
        :data:`INSTANT_CROSS_TOLERANCE` of the smaller point weight, refused above it.
        """
        nw = len(pairs)
        if nw == 0 or any(len(row) != nw for row in pairs):
            raise ParameterError(f"track memory: {nw} wheels need {nw} x {nw} kernels")
        n0 = max(int(np.asarray(k[0]).size) for row in pairs for k in row)
        nk = max(int(np.asarray(k[1]).size) for row in pairs for k in row)
        near = np.zeros((nw, nw, n0))
        poles = np.zeros((nw, nw, nk), dtype=np.complex128)
        residues = np.zeros((nw, nw, nk), dtype=np.complex128)
        lengths = np.zeros((nw, nw), dtype=np.int64)
        terms = np.zeros((nw, nw), dtype=np.int64)
        for a in range(nw):
            for b in range(nw):
                c, z, r = (np.asarray(x) for x in pairs[a][b])
                near[a, b, : c.size] = c
                poles[a, b, : z.size] = z
                residues[a, b, : z.size] = r
                lengths[a, b], terms[a, b] = c.size, z.size
        point = np.diag(near[:, :, 0])
        cross = near[:, :, 0] - np.diag(point)
        if np.any(np.abs(cross) > INSTANT_CROSS_TOLERANCE * point.min()):
            raise ParameterError("track memory: an instantaneous compliance between two wheels is not supported yet")
        near[:, :, 0] = np.diag(point)
        return cls(near, poles, residues, lengths, terms)

    def weights(self, a: int, b: int, n: int) -> np.ndarray:
        """The first n convolution weights of the pair (a, b), near and tail [m/N]."""
        assert self.lengths is not None and self.terms is not None
        m, k = int(self.lengths[a, b]), int(self.terms[a, b])
        out = np.zeros(n)
        out[: min(n, m)] = self.near[a, b, : min(n, m)]
        if n > m and k:
            out[m:] = tail_weights(self.poles[a, b, :k], self.residues[a, b, :k], n - m)
        return out

    @property
    def n_wheels(self) -> int:
        return int(self.near.shape[0])

    def check_wheels(self, n_wheels: int) -> None:
        """Refuse a memory made for another number of wheels than the vehicle has."""
        if self.n_wheels != n_wheels:
            raise ParameterError(f"track memory is for {self.n_wheels} wheels, the vehicle has {n_wheels}")

    @property
    def compliance(self) -> np.ndarray:
        """Instantaneous compliance of each wheel's contact, ``near[a, a, 0]`` [m/N]."""
        return np.diag(self.near[:, :, 0]).copy()

    def history_direct(self, dQ: np.ndarray, i: int) -> list[float]:
        """Rail displacement under each wheel at step i from the forces before it, by direct convolution
        of the near weights (the reference solver's; the tail is not used) [m].

        Parameters
        ----------
        dQ : dynamic contact forces ``dQ[b, j]`` of steps ``j < i`` [N]
        i : the step
        """
        if self.poles.shape[2]:
            raise ParameterError("track memory: the direct convolution is for weights without an exponential tail")
        rev = self._reversed
        M = rev.shape[2]
        m = min(i, M)
        nw = rev.shape[0]
        out = [0.0] * nw
        for a in range(nw):
            for b in range(nw):
                out[a] += float(np.dot(rev[a, b, M - m :], dQ[b, i - m : i]))
        return out

    @functools.cached_property
    def _reversed(self) -> np.ndarray:
        """The history weights c_M, ..., c_1 of each pair, oldest first (made once)."""
        return np.ascontiguousarray(self.near[:, :, :0:-1])


@dataclass(frozen=True, eq=False)
class MemoryTables:
    """A memory's weights as the flat arrays :func:`history` reads (made once per march by :func:`tables`).

    Attributes
    ----------
    near : ``near[p * n0 + j]``, pair p = a * wheels + b's near weight of lag j, lag 0 (the instantaneous
        compliance, solved with the contact) zeroed so that a pair's sum runs from 0 [m/N]
    tail : ``tail[(p * 4 + q) * nk + k]``, q = Re pole, Im pole, Re residue, Im residue of term k [-, m/N]
    lengths, terms : :attr:`TrackMemory.lengths`, :attr:`TrackMemory.terms` [-]
    n0, nk : the near weights and tail terms each pair has room for [-]
    """

    near: np.ndarray
    tail: np.ndarray
    lengths: np.ndarray
    terms: np.ndarray
    n0: int
    nk: int

    def buffers(self) -> tuple[np.ndarray, np.ndarray]:
        """Zero ring buffers (``buf[b * 2 n0 + i]``) and tail states (``state[(p * 2 + q) * nk + k]``, q = Re,
        Im), the memory at rest."""
        nw = self.lengths.shape[0]
        return np.zeros(nw * 2 * self.n0), np.zeros(nw * nw * 2 * self.nk)


def tables(memory: TrackMemory) -> MemoryTables:
    """The flat arrays of ``memory`` that :func:`history` reads (:class:`MemoryTables`): each quantity
    contiguous over its lags or terms, so that the sums and recursions run as vector operations."""
    assert memory.lengths is not None and memory.terms is not None
    nw, _, n0 = memory.near.shape
    near = memory.near.copy()
    near[:, :, 0] = 0.0
    p, r = memory.poles, memory.residues
    tail = np.stack([p.real, p.imag, r.real, r.imag], axis=2)  # [a, b, q, k]
    return MemoryTables(
        np.ascontiguousarray(near.reshape(-1)), np.ascontiguousarray(tail.reshape(-1)), memory.lengths,
        memory.terms, int(n0), int(p.shape[2]),
    )  # fmt: skip


@njit(cache=True, nogil=True, inline="always")
def ring_position(pos: int, n0: int) -> int:
    """The ring buffers' position of step i from that of step i - 1: ``(-i) mod n0``, counted down (a division
    a step would cost more than a pair's sums)."""
    return pos - 1 if pos > 0 else n0 - 1


# fastmath: the sums' order is the compiler's, so that they run as vector operations (the reference's direct
# convolution, a BLAS dot, does the same); fixed by the compiled code, so a run repeats bit for bit on one
# machine. reassoc and contract only: no assumption about infinities or NaN, which the loop checks after.
# The flat arrays' indices are unsigned: numba wraps a negative signed index around, a test in every access
# that keeps the sums from running as vector operations.
@njit(cache=True, nogil=True, fastmath={"reassoc", "contract"})
def history(
    near: np.ndarray, lengths: np.ndarray, terms: np.ndarray, tail: np.ndarray, buf: np.ndarray, state: np.ndarray,
    pos: int, out: np.ndarray,
) -> None:  # fmt: skip
    """Rail displacement under each wheel at step i from the forces before it, into ``out`` [m]: the tail's
    recursions advanced by the force that leaves the near window, then the near weights.

    Parameters
    ----------
    near, lengths, terms, tail : :attr:`MemoryTables.near` [m/N], each pair's near length and tail terms [-],
        :attr:`MemoryTables.tail`
    buf : wheel b's last n0 forces from ``buf[b * 2 n0]``, newest first, written twice by :func:`commit` so
        that the near sums read them forward without wrapping: ``buf[b * 2 n0 + pos + j]`` is dQ_b[i - j],
        1 <= j <= n0 (j = 0 is the slot step i will write, weighed by the zeroed lag 0) [N]
    state : the tail's states ``state[(p * 2 + q) * nk + k]``, q = Re, Im, zero at rest [m]
    pos : step i's position in the ring buffers, ``(-i) mod n0`` (:func:`ring_position`)
    out : the history of each wheel [m]
    """
    nw = lengths.shape[0]
    n0 = np.uint64(near.size // (nw * nw))
    nk = np.uint64(tail.size // (4 * nw * nw))
    upos = np.uint64(pos)
    for a in range(nw):
        h = 0.0
        for b in range(nw):
            pair = np.uint64(a * nw + b)
            m = np.uint64(lengths[a, b])
            x0 = np.uint64(b) * np.uint64(2) * n0 + upos  # buf[x0 + j] = dQ_b[i - j]
            c0 = pair * n0
            count = np.uint64(terms[a, b])
            if count:
                old = buf[x0 + m]  # dQ_b[i - m], leaving the pair's near window
                t0 = pair * np.uint64(4) * nk
                s0 = pair * np.uint64(2) * nk
                part = 0.0
                for k in range(count):
                    pr, pi = tail[t0 + k], tail[t0 + nk + k]
                    sr, si = state[s0 + k], state[s0 + nk + k]
                    re = pr * sr - pi * si + tail[t0 + np.uint64(2) * nk + k] * old
                    im = pr * si + pi * sr + tail[t0 + np.uint64(3) * nk + k] * old
                    state[s0 + k] = re
                    state[s0 + nk + k] = im
                    part += re
                h += part
            part = 0.0
            for j in range(m):
                part += near[c0 + j] * buf[x0 + j]
            h += part
        out[a] = h


@njit(cache=True, nogil=True)
def commit(buf: np.ndarray, pos: int, dQ: np.ndarray) -> None:
    """Record the forces dQ [N] of step i, whose ring position is ``pos``, in the ring buffers."""
    n0 = buf.size // (2 * dQ.size)
    for b in range(dQ.size):
        buf[b * 2 * n0 + pos] = dQ[b]
        buf[b * 2 * n0 + pos + n0] = dQ[b]

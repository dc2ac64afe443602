"""The harmonic balance's window: the superposed signals over the forcing period, summed by parts.

Over the forcing period of L0 mesh cycles, sampled ``S`` times a cycle (N = L0 S samples
j = c S + s, cycle c, phase s), each signal of ``webgear.physics.dynamics.harmonic`` (a mesh
force, a spline stop's wind-up) is its mesh-periodic part P[s] (mean and mesh harmonics, one
cycle) plus the parts at their own frequencies, harmonics q_k of the window's fundamental w_m / L0
with phasors A_k:

    x[c, s] = P[s] + sum_k Re(A_k e^(2 pi i q_k (c S + s) / N))
            = P[s] + sum_k (cos theta_k(c) Re V_k[s] - sin theta_k(c) Im V_k[s]),
    theta_k(c) = 2 pi (q_k c mod L0) / L0,   V_k[s] = A_k e^(2 pi i (q_k s mod N) / N).

So the window is a rank-(1 + 2K) product: a block of cycles' coefficients [1, cos theta_k,
-sin theta_k] (cycles x (1 + 2K)) times the rows' [P, Re V_k, Im V_k] ((1 + 2K) x rows S), one
matrix product per block of ``_BLOCK_CYCLES`` cycles. With K = 4 parts (two runouts, two torque
harmonics) that is 9 multiply-adds a sample against the ~log2 N of the N-point inverse FFT it
replaces, and the memory is one block's, whatever L0: the window of 10,000 mesh cycles costs ten
times that of 1,000 and never more than one block (``_BLOCK_CYCLES`` x rows x S doubles). The
angles are reduced modulo the period in integers, so the phase of cycle 9,999 is as exact as
that of cycle 1. The peaks, the load share's peak and the wind-ups' reach are taken block by
block. The mean square of a signal needs no samples (Parseval): ``window_mean_square`` sums the
phasors' squares, the parts at one bin (a pinion runout and the input torque's fluctuation both
at the pinion's speed) added first.

Equal to the inverse real FFT of the window's spectrum, the former method, to 1e-15 (measured
3e-16 on peaks, load shares, reach and mean squares; ``tests/unit/test_harmonic_batch.py``). The product of a block depends on that design's
numbers alone (one matrix product per design and block, the same shapes for every design), so a
design gives the same bits alone and in a batch.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["window_extremes", "window_mean_square"]

_BLOCK_CYCLES = 256
"""Mesh cycles summed per matrix product (the window's memory: this x rows x samples doubles)."""


def window_extremes(P: np.ndarray, A: np.ndarray, q: np.ndarray, L0: int, shared_above: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Peaks of one design's window (see the module docstring). ``P`` (R, S): the rows'
    mesh-periodic parts, mean included, the first two rows the mesh forces, the others
    wind-ups; ``A`` (R, K): the parts' phasors; ``q`` (K,): their bins (integers, 0 < q < N / 2);
    ``L0``: the window in mesh cycles. Returns (max_t F_i (2,), max_t 2 F_i / (F_1 + F_2) over the
    instants where F_1 + F_2 > ``shared_above`` (NaN if none; 2,), max_t |w| (R - 2,)); all NaN if
    a sample is."""
    R, S = P.shape
    K = A.shape[1]
    N = L0 * S
    q = np.asarray(q, np.int64)
    s = np.arange(S, dtype=np.int64)
    ph = 2.0 * np.pi * ((q[:, None] * s[None, :]) % N) / N  # (K, S)
    V = A[:, :, None] * np.exp(1j * ph)[None]  # (R, K, S)
    rows = np.empty((1 + 2 * K, R * S))
    rows[0] = P.reshape(-1)
    rows[1::2] = V.real.transpose(1, 0, 2).reshape(K, R * S)
    rows[2::2] = V.imag.transpose(1, 0, 2).reshape(K, R * S)
    out = np.full(2 + R, -np.inf)  # peaks of the forces, their load shares, then the wind-ups' |w|
    out[4:] = 0.0
    seen = np.zeros(2, np.bool_)  # [a shared instant, a NaN]
    for c0 in range(0, L0, _BLOCK_CYCLES):
        c = np.arange(c0, min(L0, c0 + _BLOCK_CYCLES), dtype=np.int64)
        th = 2.0 * np.pi * ((q[None, :] * c[:, None]) % L0) / L0  # (cycles, K)
        coef = np.empty((len(c), 1 + 2 * K))
        coef[:, 0] = 1.0
        coef[:, 1::2] = np.cos(th)
        coef[:, 2::2] = -np.sin(th)
        _extremes((coef @ rows).reshape(len(c), R, S), float(shared_above), out, seen)
    if seen[1]:
        return np.full(2, np.nan), np.full(2, np.nan), np.full(R - 2, np.nan)
    return out[:2], (out[2:4] if seen[0] else np.full(2, np.nan)), out[4:]


@njit(cache=True)
def _extremes(x, shared_above, out, seen):
    """One block's samples x (cycles, R, S), the first two rows the mesh forces: their peaks into
    out[0:2], the peaks of 2 F_i / (F_1 + F_2) where F_1 + F_2 > ``shared_above`` into out[2:4],
    the other rows' peak |x| into out[4:] (running maxima); seen[0]: a shared instant, seen[1]: a NaN."""
    C, R, S = x.shape
    for c in range(C):
        for s in range(S):
            f1 = x[c, 0, s]
            f2 = x[c, 1, s]
            if f1 != f1 or f2 != f2:
                seen[1] = True
            if f1 > out[0]:
                out[0] = f1
            if f2 > out[1]:
                out[1] = f2
            tot = f1 + f2
            if tot > shared_above:
                seen[0] = True
                r1 = 2.0 * f1 / tot
                r2 = 2.0 * f2 / tot
                if r1 > out[2]:
                    out[2] = r1
                if r2 > out[3]:
                    out[3] = r2
            for r in range(2, R):
                v = abs(x[c, r, s])
                if v != v:
                    seen[1] = True
                if v > out[r + 2]:
                    out[r + 2] = v


def window_mean_square(harm: np.ndarray, parts: np.ndarray, q: np.ndarray, L0: np.ndarray) -> np.ndarray:
    """Mean square over the window (Parseval) of a batch's rows whose mesh harmonics 1 .. n_h are
    ``harm`` (B, R, n_h) (complex amplitudes of e^(i n w_m t): the signal is 2 Re of their sum)
    and whose parts at bins ``q`` (B, K) are ``parts`` (B, R, K) (the signal Re of A e^(i w t)),
    windows ``L0`` (B,) mesh cycles: 2 sum |X_b|^2 over the bins b, X the mesh harmonics (bin
    n L0) and half the parts, those at one bin added first. Fixed-order sums: a row's value does
    not depend on the batch. Returns (B, R)."""
    B, R, n_h = harm.shape
    K = parts.shape[2]
    q = np.asarray(q, np.int64).reshape(B, K)
    L0 = np.asarray(L0, np.int64).reshape(B)
    Xm = np.array(harm, complex)
    Xp = 0.5 * np.asarray(parts, complex)
    alive = np.ones((B, K), bool)
    for k in range(K):
        n = q[:, k] // L0
        mesh = (q[:, k] % L0 == 0) & (n >= 1) & (n <= n_h)
        if mesh.any():
            b = np.flatnonzero(mesh)
            Xm[b, :, n[b] - 1] += Xp[b, :, k]
            alive[b, k] = False
        for k2 in range(k):
            same = alive[:, k2] & alive[:, k] & (q[:, k2] == q[:, k])
            if same.any():
                Xp[same, :, k2] += Xp[same, :, k]
                alive[same, k] = False
    ms = np.zeros((B, R))
    for n in range(n_h):
        x = Xm[:, :, n]
        ms = ms + (x.real * x.real + x.imag * x.imag)
    for k in range(K):
        x = Xp[:, :, k]
        ms = ms + np.where(alive[:, k, None], x.real * x.real + x.imag * x.imag, 0.0)
    return 2.0 * ms

"""The harmonic balance's window: the superposed signals over the forcing period, summed by parts.

Over the forcing period of L0 mesh cycles, sampled ``S`` times a cycle (N = L0 S samples
j = c S + s, cycle c, phase s), each signal of ``webgear.physics.dynamics.harmonic`` (a mesh
force, a spline stop's wind-up) is its mesh-periodic part P[s] (mean and mesh harmonics, one
cycle) plus the parts at their own frequencies, harmonics q_k of the window's fundamental w_m / L0
with phasors A_k:

    x[c, s] = P[s] + sum_k Re(A_k e^(2 pi i q_k (c S + s) / N))
            = P[s] + sum_k (cos theta_k(c) Re V_k[s] - sin theta_k(c) Im V_k[s]),
    theta_k(c) = 2 pi (q_k c mod L0) / L0,   V_k[s] = A_k e^(2 pi i (q_k s mod N) / N).

So a sample is a rank-(1 + 2K) sum: the cycle's coefficients [1, cos theta_k, -sin theta_k]
times the phase's [P, Re V_k, Im V_k], 9 multiply-adds with K = 4 parts (two runouts, two torque
harmonics), and only the samples that can hold an extreme are summed (``_candidates``): the
cycle is cut into groups of ``_GROUP`` phases, each group's first sample is summed for every
cycle (real samples: lower bounds of the peaks, the load shares and the reach), and within a
group a signal is at most its periodic part's maximum there plus its parts at the first phase
plus their drift over the group, sum_k |A_k| min(2, 2 pi q_k (_GROUP - 1) / N). A group whose
bound is below the best sample (less 1e-10 of the signal's size, for the rounding) cannot hold
the peak; for the load share, with lam the best sampled 2 F_i / (F_1 + F_2), a group can hold a
larger one only where the signal 2 F_i - lam (F_1 + F_2), of the same form, is positive, bounded
the same way. On the located design's space 1-36 % of the groups are left (median 3 %), and the
window of 850 cycles costs 0.3-0.5 ms against 1.2-1.3 ms for the N-point inverse FFT it
replaced (``benchmarks/results/harmonic_batch.json``).
The memory is O(L0) numbers, never the N samples, so the window of 10,000 mesh cycles costs about
ten times that of 1,000. The angles are reduced modulo the period in integers, so the phase of
cycle 9,999 is as exact as that of cycle 1. The mean square of a signal needs no samples
(Parseval): ``window_mean_square`` sums the phasors' squares, the parts at one bin (a pinion
runout and the input torque's fluctuation both at the pinion's speed) added first.

Exact: equal to the inverse real FFT of the window's spectrum, the former method, to rounding
(measured 3e-16 on peaks, reach and mean squares, 2e-14 on a load share where the total force
comes near zero, on random signals with parts up to 5 times the mesh ripple, 0.3-8 % of the
groups summed; ``tests/unit/test_harmonic_batch.py``). Everything is one design's
numbers in a fixed order, so a design gives the same bits alone and in a batch.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["window_extremes", "window_mean_square"]

_GROUP = 8
"""Phases of a mesh cycle bounded together (``_candidates``)."""


def window_extremes(P: np.ndarray, A: np.ndarray, q: np.ndarray, L0: int,
                    shared_above: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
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
    rows3 = rows.reshape(1 + 2 * K, R, S)
    c = np.arange(L0, dtype=np.int64)
    th = 2.0 * np.pi * ((q[None, :] * c[:, None]) % L0) / L0  # (L0, K)
    coef = np.empty((L0, 1 + 2 * K))
    coef[:, 0] = 1.0
    coef[:, 1::2] = np.cos(th)
    coef[:, 2::2] = -np.sin(th)
    starts = np.arange(0, S, _GROUP)
    drift = np.minimum(2.0, 2.0 * np.pi * q * (_GROUP - 1) / N)  # (K,): a part's drift over a group
    pp = np.ascontiguousarray((coef[:, 1:] @ rows3[1:, :, starts].reshape(2 * K, R * len(starts)))
                              .reshape(L0, R, len(starts)))  # the parts at the groups' first phases
    cand = np.zeros((L0, len(starts)), np.bool_)
    out = np.full(2 + R, -np.inf)  # peaks of the forces, their load shares, then the wind-ups' |w|
    out[4:] = 0.0
    seen = np.zeros(2, np.bool_)  # [a shared instant, a NaN]
    if not _candidates(P, A, drift, pp, starts, _GROUP, float(shared_above), cand):
        seen[1] = True
    else:
        _evaluate(coef, np.ascontiguousarray(rows3.transpose(1, 2, 0)), cand, starts, _GROUP, float(shared_above),
                  out, seen)
    if seen[1]:
        return np.full(2, np.nan), np.full(2, np.nan), np.full(R - 2, np.nan)
    return out[:2], (out[2:4] if seen[0] else np.full(2, np.nan)), out[4:]


@njit(cache=True)
def _candidates(P, A, drift, pp, starts, group, shared_above, cand):
    """Which (cycle, group of ``group`` phases) can hold an extreme of the window: ``cand`` (L0,
    groups), filled; False if a sample is NaN. ``pp`` (L0, R, groups): the parts at each group's
    first phase, so P + pp there are real samples, the lower bounds. Within a group a signal lies
    below its periodic part's maximum there plus its parts at the first phase plus their drift,
    sum_k |A_k| min(2, 2 pi q_k (group - 1) / N) (``drift``): a group whose bound is below the best
    sample of every extreme, less a margin of 1e-10 of the signal's size, is left out. The load
    share: with lam the best sampled 2 F_i / (F_1 + F_2), a group holds a larger one only where
    the signal 2 F_i - lam (F_1 + F_2), of the same form, is positive: bounded the same way."""
    L0, R, G = pp.shape
    S = P.shape[1]
    K = A.shape[1]
    hi = np.empty((R, G))
    lo = np.empty((R, G))
    for r in range(R):
        for g in range(G):
            h = P[r, starts[g]]
            m = h
            for s in range(starts[g] + 1, min(starts[g] + group, S)):
                h = max(h, P[r, s])
                m = min(m, P[r, s])
            hi[r, g] = h
            lo[r, g] = m
    dr = np.zeros(R)
    size = np.zeros(R)
    for r in range(R):
        for s in range(S):
            size[r] = max(size[r], abs(P[r, s]))
        for k in range(K):
            dr[r] += abs(A[r, k]) * drift[k]
            size[r] += abs(A[r, k])
    best = np.full(R, -np.inf)
    lam = np.full(2, -np.inf)
    for c in range(L0):
        for g in range(G):
            for r in range(R):
                x = P[r, starts[g]] + pp[c, r, g]
                if x != x:
                    return False
                best[r] = max(best[r], x if r < 2 else abs(x))
            f0 = P[0, starts[g]] + pp[c, 0, g]
            f1 = P[1, starts[g]] + pp[c, 1, g]
            tot = f0 + f1
            if tot > shared_above:
                lam[0] = max(lam[0], 2.0 * f0 / tot)
                lam[1] = max(lam[1], 2.0 * f1 / tot)
    for c in range(L0):
        for g in range(G):
            keep = False
            for r in range(R):
                u = hi[r, g] + pp[c, r, g] + dr[r]
                if r >= 2:
                    u = max(u, -lo[r, g] - pp[c, r, g] + dr[r])
                if u >= best[r] - 1e-10 * size[r]:
                    keep = True
            cand[c, g] = keep
    if lam[0] == -np.inf:  # no sampled load share to bound by: every group
        cand[:, :] = True
        return True
    for i in range(2):
        l = lam[i]
        hq = np.empty(G)
        sz = 0.0
        for g in range(G):
            hq[g] = -np.inf
            for s in range(starts[g], min(starts[g] + group, S)):
                v = 2.0 * P[i, s] - l * (P[0, s] + P[1, s])
                hq[g] = max(hq[g], v)
                sz = max(sz, abs(v))
        dq = 0.0
        for k in range(K):
            b = abs(2.0 * A[i, k] - l * (A[0, k] + A[1, k]))
            dq += b * drift[k]
            sz += b
        for c in range(L0):
            for g in range(G):
                if hq[g] + 2.0 * pp[c, i, g] - l * (pp[c, 0, g] + pp[c, 1, g]) + dq >= -1e-10 * sz:
                    cand[c, g] = True
    return True


@njit(cache=True)
def _evaluate(coef, rows, cand, starts, group, shared_above, out, seen):
    """The samples of the candidate groups, x[r, s] = sum_j coef[c, j] rows[r, s, j] (a fixed
    order; ``rows`` (R, S, 1 + 2K)), and their extremes: the forces' peaks into out[0:2], the peaks
    of 2 F_i / (F_1 + F_2) where F_1 + F_2 > ``shared_above`` into out[2:4], the other rows' peak
    |x| into out[4:] (running maxima); seen[0]: a shared instant, seen[1]: a NaN."""
    L0, G = cand.shape
    R, S, J = rows.shape
    x = np.empty(R)
    for c in range(L0):
        for g in range(G):
            if not cand[c, g]:
                continue
            for s in range(starts[g], min(starts[g] + group, S)):
                for r in range(R):
                    v = rows[r, s, 0]
                    for j in range(1, J):
                        v += coef[c, j] * rows[r, s, j]
                    x[r] = v
                f1 = x[0]
                f2 = x[1]
                if f1 != f1 or f2 != f2:
                    seen[1] = True
                out[0] = max(out[0], f1)
                out[1] = max(out[1], f2)
                tot = f1 + f2
                if tot > shared_above:
                    seen[0] = True
                    out[2] = max(out[2], 2.0 * f1 / tot)
                    out[3] = max(out[3], 2.0 * f2 / tot)
                for r in range(2, R):
                    v = abs(x[r])
                    if v != v:
                        seen[1] = True
                    out[r + 2] = max(out[r + 2], v)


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

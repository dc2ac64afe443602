"""Compiled (numba) core of the integrator: the nonlinear forces inside the ETDRK4 step.

The system is y' = L y + N(y, t), y = (u, v) in slot coordinates, L the fixed linear part and
N = (0, P_a G_nl) with G_nl the generalised forces not in L and P_a = M^-1 - phi phi^T / m_r
the acceleration operator that removes the free rotation (``plan``). G_nl holds:

* the constant forces f0 and the harmonic loads a sin(w t + p) (torque fluctuations);
* per mesh, -h (k(t) f(delta - e(t)) - k_m (delta - b)): L has the mesh at its mean
  stiffness in drive-side contact and the damping c_m; f is ``deadzone`` (or x - b when
  separation is switched off); e(t) is the mesh period's table plus the runout terms
  sum a sin(w t + p), common to both meshes (once per revolution: not periodic in the mesh cycle);
  with ip[I_MDAMP] = 1 (``ModelOptions.mesh_damping`` 'contact') also -h (-c_m d(delta)/dt) while
  the half is separated (|delta - e| <= b), which cancels L's mesh damping there, and the
  reported mesh force is then k f = 0 without the damping term;
* per spline stop, the stop torque k_s (|w| - w_c) sign(w) beyond the clearance;
* per thrust film, s D_s ((h_s/h)^3 - 1) dh/dt with h = h0 + s u_d, h_s the static film and
  D_s = D0 (h0/h_s)^3 (L has D_s dh/dt);
* per axial stop (the located pinion's end play), -k (|u_d| - c) sign(u_d) beyond its clearance c.

Stiffness and transmission-error tables hold 2N + 1 values per mesh period (the starts and
midpoints of the N steps and the period's end), so no interpolation is needed.

The step is Cox & Matthews' (2002) ETDRK4 (``etd``), evaluated in the forces' low-rank form
(``_lowrank``, built once per item from the dense matrices: G_nl is f0 plus a few scalar
coefficients times fixed load vectors and N reads a few linear functionals of the state, so
only E y is a dense product). Every parameter of a batch item lives in two flat arrays
(``ip`` integers, ``fp`` floats) at offsets kept in ``ip``'s header (``system.pack``): numba
passes array arguments field by field, so few arguments keep the per-call cost low, and all
vectors of a step are rows of a few work arrays addressed by row number: an array view made in
a hot loop costs an atomic reference-count update, which dominated the step before.

Every compiled function lives in this one module, and only they (with the constants they read):
numba's on-disk cache is keyed on the source file of each function, so a compiled driver in
another file would keep stale copies of the offsets and functions it inlined from here (a
correctness reason, and why this file is exempt from the 600-line rule, docs/architecture.md).
What is not compiled lives elsewhere: the packing (``system.pack``) and the Python call that
allocates a batch's outputs and runs it (``system.run_packed``).

The header names below are the only layout fixed here. The offsets they hold are computed per
batch by ``system._layout`` from the element table: one block per element kind
(``webgear.physics.dynamics.elements``), sized by how many elements of that kind an item holds
(``elements.KERNEL_LIMITS``: 2 meshes, 2 spline stops, 2 rings, 2 thrust films, 4 journals, 4
harmonic loads, 2 runouts), and the counts of an item's elements are its I_N* entries. The element
values in ``aux`` (meshes 0-7, spline stops 8-9, films 12-13) and the metrics' pairs are laid out
for those limits.

The driver (``run_item``, ``run_batch``):

Per batch item (in parallel over the batch):

1. Whole mesh periods of ETDRK4 steps, grouped in blocks of ``n_window`` periods; every step's
   state enters the current block's metrics (running max, min, sums, counts, power terms),
   optionally its time series, and the Poincare samples at the period boundaries. After each
   period the sample s = (delta_i / d_ref, ddelta_i/dt / v_ref, ring wind-ups) is kept in a
   ring buffer; from ``min_transient`` periods on it is compared with the one p L0 periods
   earlier (L0 the period of the combined forcing in mesh periods, p = 1 .. p_max for
   sub-harmonic motions). Steady state is declared when max |s_k - s_(k - p L0)| < tol for
   n_confirm consecutive periods (status 0): the motion is periodic from the first matched
   sample's partner on, and the first block starting there is the analysis window (often the
   block just finished: the linear periodic start is close to the orbit). Without steady state
   after ``max_transient`` periods, the ``n_window`` periods that follow are the window
   (status 1). A non-finite
   or runaway state stops the item (status 2); a thrust film thinner than the film the step was
   checked for stops it too (status 3).
2. Optionally, the largest Lyapunov exponent by Benettin's method: a tangent vector carried by
   ``tangent_step`` (the derivative of each ETDRK4 step, with the switches of the meshes, spline
   stops and axial stops located), its free-rotation component removed (``project_free``) and
   renormalised every mesh period in the norm sum m_k (w_ref^2 du_k^2 + dv_k^2) by
   ``benettin_renormalise``, the one implementation that the Lorenz and Ueda validations call
   too: ip[I_LYAPAL] periods that only align the vector, then ip[I_LYAP] that accumulate.

The Poincare section is once per mesh period (``docs/dynamics.md``): the samples of the
verified periodic stretch (or of the run's end when it never repeats), up to ip[I_NPOIN] of
them in their own ring buffer, so a period-p motion of a forcing of L0 mesh periods leaves all
p L0 of its section points.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

# integer header
(I_N, I_NDOF, I_NMESH, I_NSP, I_NTH, I_NHL, I_L0, I_MINTR, I_MAXTR, I_NWIN, I_NPOIN, I_LYAP, I_REC,
 I_DEADZONE, I_NJ, I_NEXT, I_PMAX, I_NRING, I_NC, I_NKS, I_NMAX,
 # offsets into fp
 O_MINV, O_PHI, O_F0, O_MVAL, O_MKM, O_MB, O_MC, O_SPK, O_SPW, O_RK, O_RC, O_THS, O_THH0, O_THHS, O_THD0, O_HL,
 O_EXTM, O_JOFF, O_JC, O_HROW, O_CV, O_KSV, O_KTAB, O_ETAB, O_TABW,
 # offsets into ip
 O_MIDX, O_MNNZ, O_SPIJ, O_RIJ, O_THDOF, O_HLD, O_EXTD, O_JXY, O_CIJ, O_KSIJ) = range(56)
I_NRO, O_RO = 56, 57  # runout terms: count, and their offset into fp (amplitude, w, phase each)
# axial stops (``elements.AxialStop``): count, offsets of their slots (ip), stiffness and clearance (fp)
I_NAX, O_AXD, O_AXK, O_AXW = 58, 59, 60, 61
I_LYAPAL = 62  # mesh periods of the Lyapunov stretch renormalised before the estimate accumulates
I_MDAMP = 63   # 1: the mesh damping acts only in contact (``ModelOptions.mesh_damping`` 'contact'), 0: always
NI_HEAD = 64
# float header
S_H, S_TM, S_INVMR, S_DREF, S_VREF, S_TOL, S_FILMMIN, S_FREF, S_WREF, S_T0, S_WSC = range(11)
NS_HEAD = 11
MAXNNZ = 8  # entries of a mesh direction vector
# metrics
M_FMAX, M_FMIN, M_FSUM, M_LSC, M_ASUM, M_ASQ, M_DMIN, M_DMAX, M_LOSS, M_BACK, M_SPL, M_RT = (
    0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22)
M_ECC = 24
M_FILM, M_DLIN, M_DSQ, M_PKIN, M_PCIRC, M_NS, M_LSCSKIP = range(28, 35)
M_PH = 35  # power of each harmonic load on the elastic motion (4)
NMET = 39
NCH = 8  # series channels: F1, F2, delta1, delta2, acc1, acc2, ring torque 1, 2


@njit(cache=True)
def deadzone(x: float, b: float) -> float:
    """Dead zone of half-width b: x - b above b, x + b below -b, 0 between (the backlash)."""
    if x > b:
        return x - b
    if x < -b:
        return x + b
    return 0.0


@njit(cache=True, inline="always")
def _stop(x: float, k: float, c: float) -> float:
    """The force k (|x| - c) sign(x) of an axial stop of clearance c beyond it, 0 within."""
    if x > c:
        return k * (x - c)
    if x < -c:
        return k * (x + c)
    return 0.0


@njit(cache=True, error_model="numpy")
def nonlinear(W, zr, t, it, ip, fp, outr, aux, G):
    """Velocity part of N at the state in row zr of W, time t (s), table index it, into row outr.

    aux receives: mesh force F_i (0-1), delta_i (2-3), ddelta_i/dt (4-5), delta_i - e_i (6-7),
    spline torque (8-9), film ratio h/h_s (12-13)."""
    n = ip[I_NDOF]
    nmax = ip[I_NMAX]
    for k in range(n):
        G[k] = fp[ip[O_F0] + k]
    o = ip[O_HL]
    for k in range(ip[I_NHL]):
        G[ip[ip[O_HLD] + k]] += fp[o + 3 * k] * math.sin(fp[o + 3 * k + 1] * t + fp[o + 3 * k + 2])
    dz = ip[I_DEADZONE]
    tw = ip[O_TABW]
    ro = ip[O_RO]
    er = 0.0
    for k in range(ip[I_NRO]):
        er += fp[ro + 3 * k] * math.sin(fp[ro + 3 * k + 1] * t + fp[ro + 3 * k + 2])
    for i in range(ip[I_NMESH]):
        oi = ip[O_MIDX] + MAXNNZ * i
        ov = ip[O_MVAL] + MAXNNZ * i
        nnz = ip[ip[O_MNNZ] + i]
        d = 0.0
        dd = 0.0
        for k in range(nnz):
            j = ip[oi + k]
            d += fp[ov + k] * W[zr, j]
            dd += fp[ov + k] * W[zr, n + j]
        x = d - fp[ip[O_ETAB] + i * tw + it] - er
        b = fp[ip[O_MB] + i]
        fx = deadzone(x, b) if dz == 1 else x - b
        kt = fp[ip[O_KTAB] + i * tw + it]
        fnl = kt * fx - fp[ip[O_MKM] + i] * (d - b)
        aux[i] = kt * fx + fp[ip[O_MC] + i] * dd
        if ip[I_MDAMP] == 1 and abs(x) <= b:   # separated: cancel L's mesh damping
            fnl -= fp[ip[O_MC] + i] * dd
            aux[i] = kt * fx
        for k in range(nnz):
            G[ip[oi + k]] -= fp[ov + k] * fnl
        aux[2 + i] = d
        aux[4 + i] = dd
        aux[6 + i] = x
    for i in range(ip[I_NSP]):
        a = ip[ip[O_SPIJ] + 2 * i]
        c = ip[ip[O_SPIJ] + 2 * i + 1]
        w = W[zr, a] - W[zr, c]
        wc = fp[ip[O_SPW] + i]
        ts = 0.0
        if w > wc:
            ts = fp[ip[O_SPK] + i] * (w - wc)
        elif w < -wc:
            ts = fp[ip[O_SPK] + i] * (w + wc)
        G[a] -= ts
        G[c] += ts
        aux[8 + i] = ts
    for i in range(ip[I_NTH]):
        dof = ip[ip[O_THDOF] + i]
        s = fp[ip[O_THS] + i]
        hs = fp[ip[O_THHS] + i]
        hf = fp[ip[O_THH0] + i] + s * W[zr, dof]
        r = hs / hf
        G[dof] += fp[ip[O_THD0] + i] * (r * r * r - 1.0) * W[zr, n + dof]  # s D_s (..) (s v)
        aux[12 + i] = hf / hs
    for i in range(ip[I_NAX]):
        dof = ip[ip[O_AXD] + i]
        G[dof] -= _stop(W[zr, dof], fp[ip[O_AXK] + i], fp[ip[O_AXW] + i])
    proj = 0.0
    om, op = ip[O_MINV], ip[O_PHI]
    for k in range(n):
        W[outr, k] = fp[om + k] * G[k]
        proj += fp[op + k] * G[k]
    proj *= fp[S_INVMR]
    for k in range(n):
        W[outr, k] -= fp[op + k] * proj
    return nmax


# --- the step in the forces' low-rank form -------------------------------------------------
#
# Why not the dense ETDRK4 products: N enters the step only through G_nl, which is the
# constant f0 plus a few scalar coefficients times fixed load vectors (per mesh its force times
# the direction -h, per spline stop its torque on (a, c), per thrust film its force, per
# harmonic load its value), and the stages' states enter N only through a few linear readouts
# (per mesh delta and d(delta)/dt, per spline the wind-up, per film u and v). So every product
# of the step that is not E y collapses to a matrix of (readouts x coefficients) or
# (states x coefficients), precomputed once per item (``_lowrank``): a step costs one pass over
# [E^T | (rho E2)^T | (rho E2 E2)^T] (the state y is its only dense input) and the 3 r columns
# F_i P_a g_k for the new state, about 4 600 multiply-adds instead of the dense scheme's 16 200
# (3 m x m + 6 n x m), and no stage state is ever formed. The same ETDRK4 stages in exact
# arithmetic (rho E2 A = (rho E2 E2) y + (rho E2 Q P_a g) c_u): only the order of the sums
# differs, so results move at round-off level (measured: DLC, LSC within 4e-11 relative on the
# located design and random designs of the web_design space; a 1e-15 relative change of the
# start state alone moves them by 1e-11).
# In the big pass the inner loop runs over the output (contiguous rows of the transposed
# matrix) into a separate 1-D accumulator, four inputs per pass so each accumulator element is
# loaded and stored once per four multiply-adds.


@njit(cache=True, error_model="numpy")
def _sizes(ip):
    """(q readouts, r coefficients incl. f0) of an item."""
    nmesh, nsp, nth, nax = ip[I_NMESH], ip[I_NSP], ip[I_NTH], ip[I_NAX]
    return 2 * nmesh + nsp + 2 * nth + nax, nmesh + nsp + nth + nax + ip[I_NHL] + 1


@njit(cache=True, error_model="numpy")
def _readouts(ip, fp, n):
    """rho (q x m): the linear readouts of a state that N depends on."""
    q = _sizes(ip)[0]
    nmesh, nsp = ip[I_NMESH], ip[I_NSP]
    rho = np.zeros((q, 2 * n))
    for i in range(nmesh):
        oi = ip[O_MIDX] + MAXNNZ * i
        ov = ip[O_MVAL] + MAXNNZ * i
        for k in range(ip[ip[O_MNNZ] + i]):
            rho[2 * i, ip[oi + k]] += fp[ov + k]
            rho[2 * i + 1, n + ip[oi + k]] += fp[ov + k]
    for i in range(nsp):
        rho[2 * nmesh + i, ip[ip[O_SPIJ] + 2 * i]] += 1.0
        rho[2 * nmesh + i, ip[ip[O_SPIJ] + 2 * i + 1]] -= 1.0
    for i in range(ip[I_NTH]):
        dof = ip[ip[O_THDOF] + i]
        rho[2 * nmesh + nsp + 2 * i, dof] = 1.0
        rho[2 * nmesh + nsp + 2 * i + 1, n + dof] = 1.0
    for i in range(ip[I_NAX]):
        rho[2 * nmesh + nsp + 2 * ip[I_NTH] + i, ip[ip[O_AXD] + i]] = 1.0
    return rho


@njit(cache=True, error_model="numpy")
def _times_transposed(A, mat, row0, m):
    """A B (q x m) with B^T stored in mat[row0:row0 + m, :m]: (A B)[l, j] = sum_i A[l, i] mat[row0 + j, i]."""
    out = np.zeros((A.shape[0], m))
    for l in range(A.shape[0]):
        for j in range(m):
            s = 0.0
            for i in range(m):
                s += A[l, i] * mat[row0 + j, i]
            out[l, j] = s
    return out


@njit(cache=True, error_model="numpy")
def _lowrank(ip, fp, mat):
    """The step's matrices in the low-rank form (see above), rows of one array (width
    m + 2 q + nmesh):

    [0, m): row j = (E[:, j], (rho E2)[:, j], (rho E2 E2)[:, j], the metrics' acceleration rows
    HROW_i[j] (mesh i's relative acceleration from L y));
    [m, m + 3 r): F1 P_a g_k, F2 P_a g_k, F3 P_a g_k (k < r), each a row of m;
    [m + 3 r, m + 4 r): row k = (rho Q P_a g_k (q), rho E2 Q P_a g_k (q), the mesh readouts
    h_i . (P_a g_k) of the accelerations (nmesh));
    [m + 4 r, m + 4 r + n): row b = D[:, b] (n), D the metrics' damping-power form (the ``O_CV``
    entries summed: v^T D v = sum_e c_e v_i v_j).
    Coefficient order: meshes, spline stops, films, axial stops, harmonic loads, f0 (coefficient 1)."""
    n = ip[I_NDOF]
    m = 2 * n
    nmax = ip[I_NMAX]
    mm = 2 * nmax
    nmesh, nsp, nth, nhl = ip[I_NMESH], ip[I_NSP], ip[I_NTH], ip[I_NHL]
    nax = ip[I_NAX]
    q, r = _sizes(ip)
    rE, rE2, rQ = 0, mm, 2 * mm
    # the load vectors g_k and N_k = P_a g_k
    Pn = np.zeros((r, n))
    g = np.zeros(n)
    for k in range(r):
        for j in range(n):
            g[j] = 0.0
        if k < nmesh:
            oi = ip[O_MIDX] + MAXNNZ * k
            ov = ip[O_MVAL] + MAXNNZ * k
            for e in range(ip[ip[O_MNNZ] + k]):
                g[ip[oi + e]] -= fp[ov + e]
        elif k < nmesh + nsp:
            i = k - nmesh
            g[ip[ip[O_SPIJ] + 2 * i]] -= 1.0
            g[ip[ip[O_SPIJ] + 2 * i + 1]] += 1.0
        elif k < nmesh + nsp + nth:
            g[ip[ip[O_THDOF] + k - nmesh - nsp]] += 1.0
        elif k < nmesh + nsp + nth + nax:
            g[ip[ip[O_AXD] + k - nmesh - nsp - nth]] -= 1.0
        elif k < nmesh + nsp + nth + nax + nhl:
            g[ip[ip[O_HLD] + k - nmesh - nsp - nth - nax]] += 1.0
        else:
            for j in range(n):
                g[j] = fp[ip[O_F0] + j]
        proj = 0.0
        for j in range(n):
            Pn[k, j] = fp[ip[O_MINV] + j] * g[j]
            proj += fp[ip[O_PHI] + j] * g[j]
        proj *= fp[S_INVMR]
        for j in range(n):
            Pn[k, j] -= fp[ip[O_PHI] + j] * proj
    rho = _readouts(ip, fp, n)
    # rho E2 and rho E2 E2 (E2[i, j] = mat[rE2 + j, i])
    RE2 = _times_transposed(rho, mat, rE2, m)
    RE22 = _times_transposed(RE2, mat, rE2, m)
    w = max(m + 2 * q + nmesh, n)
    lr = np.zeros((m + 4 * r + n, w))
    od = m + 4 * r
    for e in range(ip[I_NC]):
        a = ip[ip[O_CIJ] + 2 * e]
        b = ip[ip[O_CIJ] + 2 * e + 1]
        lr[od + b, a] += fp[ip[O_CV] + e]
    for j in range(m):
        for i in range(m):
            lr[j, i] = mat[rE + j, i]
        for l in range(q):
            lr[j, m + l] = RE2[l, j]
            lr[j, m + q + l] = RE22[l, j]
        for i in range(nmesh):
            lr[j, m + 2 * q + i] = fp[ip[O_HROW] + i * mm + j]
    # Q P_a g_k, then its readouts; F_i P_a g_k
    QP = np.zeros(m)
    for k in range(r):
        for i in range(m):
            s = 0.0
            for j in range(n):
                s += mat[rQ + j, i] * Pn[k, j]
            QP[i] = s
        for l in range(q):
            a = 0.0
            b = 0.0
            for i in range(m):
                a += rho[l, i] * QP[i]
                b += RE2[l, i] * QP[i]
            lr[m + 3 * r + k, l] = a
            lr[m + 3 * r + k, q + l] = b
        for f in range(3):
            r0 = rQ + (f + 1) * nmax
            for i in range(m):
                s = 0.0
                for j in range(n):
                    s += mat[r0 + j, i] * Pn[k, j]
                lr[m + f * r + k, i] = s
        for i in range(nmesh):
            oi = ip[O_MIDX] + MAXNNZ * i
            ov = ip[O_MVAL] + MAXNNZ * i
            a = 0.0
            for e in range(ip[ip[O_MNNZ] + i]):
                a += fp[ov + e] * Pn[k, ip[oi + e]]
            lr[m + 3 * r + k, 2 * q + i] = a
    return lr


@njit(cache=True, error_model="numpy")
def _loads(t, ip, fp, Z, zr):
    """Z[zr, :nhl] = the harmonic loads a sin(w t + p) at t, Z[zr, nhl] = the runout error."""
    o = ip[O_HL]
    nhl = ip[I_NHL]
    for k in range(nhl):
        Z[zr, k] = fp[o + 3 * k] * math.sin(fp[o + 3 * k + 1] * t + fp[o + 3 * k + 2])
    ro = ip[O_RO]
    er = 0.0
    for k in range(ip[I_NRO]):
        er += fp[ro + 3 * k] * math.sin(fp[ro + 3 * k + 1] * t + fp[ro + 3 * k + 2])
    Z[zr, nhl] = er


@njit(cache=True, error_model="numpy", inline="always")
def _coeffs(Z, zr, sr, it, ip, fp, cr, aux):
    """The coefficients of G_nl (row cr of Z) from the readouts in row zr of Z and the loads
    in row sr (``_loads``), table index it; the element values into aux as ``nonlinear``."""
    nmesh, nsp, nth, nhl = ip[I_NMESH], ip[I_NSP], ip[I_NTH], ip[I_NHL]
    dz = ip[I_DEADZONE]
    md = ip[I_MDAMP]
    tw = ip[O_TABW]
    er = Z[sr, nhl]
    for i in range(nmesh):
        d = Z[zr, 2 * i]
        dd = Z[zr, 2 * i + 1]
        x = d - fp[ip[O_ETAB] + i * tw + it] - er
        b = fp[ip[O_MB] + i]
        fx = deadzone(x, b) if dz == 1 else x - b
        kt = fp[ip[O_KTAB] + i * tw + it]
        Z[cr, i] = kt * fx - fp[ip[O_MKM] + i] * (d - b)
        aux[i] = kt * fx + fp[ip[O_MC] + i] * dd
        if md == 1 and abs(x) <= b:   # separated: cancel L's mesh damping c dd
            Z[cr, i] -= fp[ip[O_MC] + i] * dd
            aux[i] = kt * fx
        aux[2 + i] = d
        aux[4 + i] = dd
        aux[6 + i] = x
    for i in range(nsp):
        w = Z[zr, 2 * nmesh + i]
        wc = fp[ip[O_SPW] + i]
        ts = 0.0
        if w > wc:
            ts = fp[ip[O_SPK] + i] * (w - wc)
        elif w < -wc:
            ts = fp[ip[O_SPK] + i] * (w + wc)
        Z[cr, nmesh + i] = ts
        aux[8 + i] = ts
    for i in range(nth):
        s = fp[ip[O_THS] + i]
        hs = fp[ip[O_THHS] + i]
        hf = fp[ip[O_THH0] + i] + s * Z[zr, 2 * nmesh + nsp + 2 * i]
        rr = hs / hf
        Z[cr, nmesh + nsp + i] = fp[ip[O_THD0] + i] * (rr * rr * rr - 1.0) * Z[zr, 2 * nmesh + nsp + 2 * i + 1]
        aux[12 + i] = hf / hs
    nax = ip[I_NAX]
    for i in range(nax):
        Z[cr, nmesh + nsp + nth + i] = _stop(Z[zr, 2 * nmesh + nsp + 2 * nth + i], fp[ip[O_AXK] + i], fp[ip[O_AXW] + i])
    o = nmesh + nsp + nth + nax
    for k in range(nhl):
        Z[cr, o + k] = Z[sr, k]
    Z[cr, o + nhl] = 1.0


@njit(cache=True, error_model="numpy", inline="always")
def _state_readouts(W, row, ip, fp, out, orow):
    """out[orow] = the readouts (``_readouts``' rho) of the state W[row], as ``etd_step`` forms them."""
    n = ip[I_NDOF]
    nmesh, nsp, nth = ip[I_NMESH], ip[I_NSP], ip[I_NTH]
    for i in range(nmesh):
        oi = ip[O_MIDX] + MAXNNZ * i
        ov = ip[O_MVAL] + MAXNNZ * i
        d = 0.0
        dd = 0.0
        for k in range(ip[ip[O_MNNZ] + i]):
            j = ip[oi + k]
            d += fp[ov + k] * W[row, j]
            dd += fp[ov + k] * W[row, n + j]
        out[orow, 2 * i] = d
        out[orow, 2 * i + 1] = dd
    for i in range(nsp):
        out[orow, 2 * nmesh + i] = W[row, ip[ip[O_SPIJ] + 2 * i]] - W[row, ip[ip[O_SPIJ] + 2 * i + 1]]
    for i in range(nth):
        dof = ip[ip[O_THDOF] + i]
        out[orow, 2 * nmesh + nsp + 2 * i] = W[row, dof]
        out[orow, 2 * nmesh + nsp + 2 * i + 1] = W[row, n + dof]
    for i in range(ip[I_NAX]):
        out[orow, 2 * nmesh + nsp + 2 * nth + i] = W[row, ip[ip[O_AXD] + i]]


# rows of the step's scratch array Z (``etd_step``)
Z_CU, Z_CA, Z_CB, Z_CC, Z_Z, Z_LT, Z_LH, Z_LE, Z_P, Z_Y = range(10)
NZROWS = 10


@njit(cache=True, error_model="numpy", inline="always")
def etd_step(W, yr, ynr, t, it, h, ip, fp, lr, aux, aux_s, Z):
    """One ETDRK4 step of length h (s) from the state in row yr of W (at t, table index it)
    into row ynr, in the low-rank form (``_lowrank``'s lr; Z scratch, ``NZROWS`` x lr's width).

    Afterwards aux holds the element values at (y, t), aux[10 + i] the part of mesh i's
    relative acceleration from N(y, t), row Z_LT of Z the loads at t and Z[Z_P, m + 2 q + i]
    the part from L y; aux_s is scratch."""
    n = ip[I_NDOF]
    m = 2 * n
    nmesh = ip[I_NMESH]
    q, r = _sizes(ip)
    w = lr.shape[1]
    _loads(t, ip, fp, Z, Z_LT)
    _loads(t + 0.5 * h, ip, fp, Z, Z_LH)
    _loads(t + h, ip, fp, Z, Z_LE)
    # the readouts of y itself, as ``nonlinear`` forms them
    _state_readouts(W, yr, ip, fp, Z, Z_Z)
    _coeffs(Z, Z_Z, Z_LT, it, ip, fp, Z_CU, aux)
    # P = [E y, rho E2 y, rho E2 E2 y, HROW y]: y into a local row, four inputs per pass
    for j in range(m):
        Z[Z_Y, j] = W[yr, j]
    for i in range(w):
        Z[Z_P, i] = 0.0
    j = 0
    while j + 4 <= m:
        x0 = Z[Z_Y, j]
        x1 = Z[Z_Y, j + 1]
        x2 = Z[Z_Y, j + 2]
        x3 = Z[Z_Y, j + 3]
        for i in range(w):
            Z[Z_P, i] += (lr[j, i] * x0 + lr[j + 1, i] * x1) + (lr[j + 2, i] * x2 + lr[j + 3, i] * x3)
        j += 4
    while j < m:
        x0 = Z[Z_Y, j]
        for i in range(w):
            Z[Z_P, i] += lr[j, i] * x0
        j += 1
    rs = m + 3 * r
    # stage a: rho (E2 y + Q N_u)
    for l in range(q):
        s = Z[Z_P, m + l]
        for k in range(r):
            s += lr[rs + k, l] * Z[Z_CU, k]
        Z[Z_Z, l] = s
    _coeffs(Z, Z_Z, Z_LH, it + 1, ip, fp, Z_CA, aux_s)
    for l in range(q):
        s = Z[Z_P, m + l]
        for k in range(r):
            s += lr[rs + k, l] * Z[Z_CA, k]
        Z[Z_Z, l] = s
    _coeffs(Z, Z_Z, Z_LH, it + 1, ip, fp, Z_CB, aux_s)
    # stage c: rho (E2 a + Q (2 N_b - N_u)), a = E2 y + Q N_u
    for l in range(q):
        s = Z[Z_P, m + q + l]
        for k in range(r):
            s += lr[rs + k, q + l] * Z[Z_CU, k] + lr[rs + k, l] * (2.0 * Z[Z_CB, k] - Z[Z_CU, k])
        Z[Z_Z, l] = s
    _coeffs(Z, Z_Z, Z_LE, it + 2, ip, fp, Z_CC, aux_s)
    for i in range(nmesh):
        s = 0.0
        for k in range(r):
            s += lr[rs + k, 2 * q + i] * Z[Z_CU, k]
        aux[10 + i] = s
    # y_new = E y + F1 N_u + F2 2 (N_a + N_b) + F3 N_c
    for i in range(m):
        W[ynr, i] = Z[Z_P, i]
    for k in range(r):
        c1 = Z[Z_CU, k]
        c2 = 2.0 * (Z[Z_CA, k] + Z[Z_CB, k])
        c3 = Z[Z_CC, k]
        for i in range(m):
            W[ynr, i] += (lr[m + k, i] * c1 + lr[m + r + k, i] * c2) + lr[m + 2 * r + k, i] * c3


@njit(cache=True, error_model="numpy", inline="always")
def _zone(x: float, b: float) -> int:
    return 1 if x > b else (-1 if x < -b else 0)


@njit(cache=True, error_model="numpy", inline="always")
def _hermite_root(x0: float, x1: float, m0: float, m1: float, c: float) -> float:
    """The s in [0, 1] where the cubic Hermite interpolant of (x0, slope m0) at 0 and (x1, m1) at 1
    (slopes per unit s) equals c, known to cross once: Newton from the linear root."""
    s = (x0 - c) / (x0 - x1)
    for _ in range(6):
        s2 = s * s
        s3 = s2 * s
        p = (2 * s3 - 3 * s2 + 1) * x0 + (s3 - 2 * s2 + s) * m0 + (3 * s2 - 2 * s3) * x1 + (s3 - s2) * m1 - c
        dp = (6 * s2 - 6 * s) * x0 + (3 * s2 - 4 * s + 1) * m0 + (6 * s - 6 * s2) * x1 + (3 * s2 - 2 * s) * m1
        if not dp != 0.0:
            break
        s = min(max(s - p / dp, 0.0), 1.0)
    return s


@njit(cache=True, error_model="numpy", inline="always")
def crossing_share(x0: float, x1: float, m0: float, m1: float, b: float) -> float:
    """The engaged share (beyond +-b) of a step over which a switching coordinate goes from x0 to x1
    in another zone, with the slopes m0, m1 (per step) at its ends: the crossings of the cubic
    Hermite interpolant, each located once."""
    z0 = _zone(x0, b)
    z1 = _zone(x1, b)
    if z0 != 0 and z1 == 0:
        return _hermite_root(x0, x1, m0, m1, z0 * b)
    if z0 == 0 and z1 != 0:
        return 1.0 - _hermite_root(x0, x1, m0, m1, z1 * b)
    sa = _hermite_root(x0, x1, m0, m1, z0 * b)
    sb = _hermite_root(x0, x1, m0, m1, z1 * b)
    return sa + 1.0 - max(sb, sa)


@njit(cache=True, error_model="numpy", inline="always")
def _engaged(x: float, b: float, share: float) -> float:
    """The dead zone's slope at x (1 beyond +-b, 0 within), or the located ``share`` when >= 0."""
    if share >= 0.0:
        return share
    return 1.0 if abs(x) > b else 0.0


@njit(cache=True, error_model="numpy", inline="always")
def _tangent_coeffs(ZB, sb, ZT, xr, Z, sr, it, ip, fp, cr, share):
    """The coefficients of the tangent of G_nl (row cr of ZT): ``_coeffs``' derivative at the base
    readouts ZB[sb] applied to the tangent readouts ZT[xr] (loads in row sr of Z, table index it).
    share[e] >= 0 replaces the slope of switching element e (meshes, spline stops, axial stops in
    that order) by its located engaged share of the step."""
    nmesh, nsp, nth, nhl = ip[I_NMESH], ip[I_NSP], ip[I_NTH], ip[I_NHL]
    nax = ip[I_NAX]
    dz = ip[I_DEADZONE]
    tw = ip[O_TABW]
    er = Z[sr, nhl]
    for i in range(nmesh):
        b = fp[ip[O_MB] + i]
        kt = fp[ip[O_KTAB] + i * tw + it]
        sl = 1.0
        if dz == 1:
            sl = _engaged(ZB[sb, 2 * i] - fp[ip[O_ETAB] + i * tw + it] - er, b, share[i])
        ZT[cr, i] = (kt * sl - fp[ip[O_MKM] + i]) * ZT[xr, 2 * i]
        if ip[I_MDAMP] == 1:   # contact-only damping: -c d(dd) for the share spent separated (no saltation)
            ZT[cr, i] -= fp[ip[O_MC] + i] * (1.0 - sl) * ZT[xr, 2 * i + 1]
    for i in range(nsp):
        sl = _engaged(ZB[sb, 2 * nmesh + i], fp[ip[O_SPW] + i], share[nmesh + i])
        ZT[cr, nmesh + i] = fp[ip[O_SPK] + i] * sl * ZT[xr, 2 * nmesh + i]
    for i in range(nth):
        c = 2 * nmesh + nsp + 2 * i
        s = fp[ip[O_THS] + i]
        hf = fp[ip[O_THH0] + i] + s * ZB[sb, c]
        rr = fp[ip[O_THHS] + i] / hf
        r3 = rr * rr * rr
        ZT[cr, nmesh + nsp + i] = fp[ip[O_THD0] + i] * ((r3 - 1.0) * ZT[xr, c + 1] - 3.0 * r3 * s * ZB[sb, c + 1] * ZT[xr, c] / hf)
    for i in range(nax):
        c = 2 * nmesh + nsp + 2 * nth + i
        sl = _engaged(ZB[sb, c], fp[ip[O_AXW] + i], share[nmesh + nsp + i])
        ZT[cr, nmesh + nsp + nth + i] = fp[ip[O_AXK] + i] * sl * ZT[xr, c]
    o = nmesh + nsp + nth + nax
    for k in range(nhl + 1):
        ZT[cr, o + k] = 0.0


@njit(cache=True, error_model="numpy")
def tangent_step(W, yr, ynr, X, xr, xnr, it, h, ip, fp, lr, Z, ZT, ZB, share):
    """The tangent of one ETDRK4 step, X[xr] -> X[xnr], with every switch located: call it after
    ``etd_step`` has taken the base state W[yr] to W[ynr] with scratch Z (its stage coefficients and
    loads are read back from Z). ZT (``NZROWS`` x lr's width) and ZB (5 x q) are scratch, share
    (meshes + spline stops + axial stops) too.

    The step's exact derivative with respect to its start: the variational equations integrated by
    the same ETDRK4 stages along the base trajectory's stages. Where a switching coordinate (a mesh's
    delta - e - b, a spline stop's wind-up, an axial stop's travel) changes zone between the step's
    start and end, the stages' slopes (0 or 1 at each stage state) are replaced by the share of the
    step spent engaged (``crossing_share``: the crossing located on the cubic Hermite interpolant of
    the coordinate and its rate at the step's ends, h the step in s): the stage values would
    otherwise weight the switch by where it falls among the stage times, an O(h) error of the
    tangent per switch that does not shrink steadily with h. The laws are continuous, so the
    tangent needs no jump at a switch; with the share the error per switch is O(h^2).

    With contact-only mesh damping (ip[I_MDAMP] = 1) the mesh force jumps by c_m d(delta)/dt at a
    switch: the tangent takes the damping's derivative -c_m for the separated share of the step but
    has no saltation term for the jump, so an exponent with that option is approximate
    (``docs/dynamics.md``)."""
    n = ip[I_NDOF]
    m = 2 * n
    nmesh, nsp, nth = ip[I_NMESH], ip[I_NSP], ip[I_NTH]
    nax = ip[I_NAX]
    nhl = ip[I_NHL]
    q, r = _sizes(ip)
    w = lr.shape[1]
    rs = m + 3 * r
    tw = ip[O_TABW]
    # the base step's stage readouts (start, a, b, c) and its end
    _state_readouts(W, yr, ip, fp, ZB, 0)
    for l in range(q):
        sa = Z[Z_P, m + l]
        sb = Z[Z_P, m + l]
        sc = Z[Z_P, m + q + l]
        for k in range(r):
            sa += lr[rs + k, l] * Z[Z_CU, k]
            sb += lr[rs + k, l] * Z[Z_CA, k]
            sc += lr[rs + k, q + l] * Z[Z_CU, k] + lr[rs + k, l] * (2.0 * Z[Z_CB, k] - Z[Z_CU, k])
        ZB[1, l] = sa
        ZB[2, l] = sb
        ZB[3, l] = sc
    _state_readouts(W, ynr, ip, fp, ZB, 4)
    # located shares where a switching coordinate changes zone over the step
    if ip[I_DEADZONE] == 1:
        for i in range(nmesh):
            b = fp[ip[O_MB] + i]
            x0 = ZB[0, 2 * i] - fp[ip[O_ETAB] + i * tw + it] - Z[Z_LT, nhl]
            x1 = ZB[4, 2 * i] - fp[ip[O_ETAB] + i * tw + it + 2] - Z[Z_LE, nhl]
            if _zone(x0, b) != _zone(x1, b):
                de = (x1 - ZB[4, 2 * i]) - (x0 - ZB[0, 2 * i])   # the error's change over the step
                share[i] = crossing_share(x0, x1, h * ZB[0, 2 * i + 1] + de, h * ZB[4, 2 * i + 1] + de, b)
            else:
                share[i] = -1.0
    else:
        for i in range(nmesh):
            share[i] = -1.0
    for i in range(nsp):
        wc = fp[ip[O_SPW] + i]
        x0 = ZB[0, 2 * nmesh + i]
        x1 = ZB[4, 2 * nmesh + i]
        share[nmesh + i] = -1.0
        if _zone(x0, wc) != _zone(x1, wc):
            a, c = ip[ip[O_SPIJ] + 2 * i], ip[ip[O_SPIJ] + 2 * i + 1]
            share[nmesh + i] = crossing_share(x0, x1, h * (W[yr, n + a] - W[yr, n + c]),
                                              h * (W[ynr, n + a] - W[ynr, n + c]), wc)
    for i in range(nax):
        c = fp[ip[O_AXW] + i]
        x0 = ZB[0, 2 * nmesh + nsp + 2 * nth + i]
        x1 = ZB[4, 2 * nmesh + nsp + 2 * nth + i]
        share[nmesh + nsp + i] = -1.0
        if _zone(x0, c) != _zone(x1, c):
            dof = ip[ip[O_AXD] + i]
            share[nmesh + nsp + i] = crossing_share(x0, x1, h * W[yr, n + dof], h * W[ynr, n + dof], c)
    # the tangent through the same stages
    _state_readouts(X, xr, ip, fp, ZT, Z_Z)
    _tangent_coeffs(ZB, 0, ZT, Z_Z, Z, Z_LT, it, ip, fp, Z_CU, share)
    for i in range(w):
        ZT[Z_P, i] = 0.0
    for j in range(m):
        x0 = X[xr, j]
        if x0 != 0.0:
            for i in range(w):
                ZT[Z_P, i] += lr[j, i] * x0
    for l in range(q):
        s = ZT[Z_P, m + l]
        for k in range(r):
            s += lr[rs + k, l] * ZT[Z_CU, k]
        ZT[Z_Z, l] = s
    _tangent_coeffs(ZB, 1, ZT, Z_Z, Z, Z_LH, it + 1, ip, fp, Z_CA, share)
    for l in range(q):
        s = ZT[Z_P, m + l]
        for k in range(r):
            s += lr[rs + k, l] * ZT[Z_CA, k]
        ZT[Z_Z, l] = s
    _tangent_coeffs(ZB, 2, ZT, Z_Z, Z, Z_LH, it + 1, ip, fp, Z_CB, share)
    for l in range(q):
        s = ZT[Z_P, m + q + l]
        for k in range(r):
            s += lr[rs + k, q + l] * ZT[Z_CU, k] + lr[rs + k, l] * (2.0 * ZT[Z_CB, k] - ZT[Z_CU, k])
        ZT[Z_Z, l] = s
    _tangent_coeffs(ZB, 3, ZT, Z_Z, Z, Z_LE, it + 2, ip, fp, Z_CC, share)
    for i in range(m):
        X[xnr, i] = ZT[Z_P, i]
    for k in range(r):
        c1 = ZT[Z_CU, k]
        c2 = 2.0 * (ZT[Z_CA, k] + ZT[Z_CB, k])
        c3 = ZT[Z_CC, k]
        for i in range(m):
            X[xnr, i] += (lr[m + k, i] * c1 + lr[m + r + k, i] * c2) + lr[m + 2 * r + k, i] * c3


NROWS = 2  # rows of the state array W (the state and the next)


ST_STEADY, ST_NOT_STEADY, ST_DIVERGED, ST_FILM = 0, 1, 2, 3
NRES = 9  # run_item's res entries


@njit(cache=True, error_model="numpy")
def _sample(W, yr, ip, fp, out):
    n = ip[I_NDOF]
    for i in range(ip[I_NMESH]):
        oi = ip[O_MIDX] + MAXNNZ * i
        ov = ip[O_MVAL] + MAXNNZ * i
        d = 0.0
        dd = 0.0
        for k in range(ip[ip[O_MNNZ] + i]):
            d += fp[ov + k] * W[yr, ip[oi + k]]
            dd += fp[ov + k] * W[yr, n + ip[oi + k]]
        out[2 * i] = d
        out[2 * i + 1] = dd
    for i in range(ip[I_NRING]):
        out[4 + i] = W[yr, ip[ip[O_RIJ] + 2 * i]] - W[yr, ip[ip[O_RIJ] + 2 * i + 1]]


@njit(cache=True, error_model="numpy")
def weighted_distance(W, yr, Ws, ysr, wts, m):
    """sqrt(sum_k wts_k (Ws[ysr, k] - W[yr, k])^2): the norm in which a shadow trajectory's
    separation is measured (Benettin's method)."""
    s = 0.0
    for k in range(m):
        d = Ws[ysr, k] - W[yr, k]
        s += wts[k] * d * d
    return math.sqrt(s)


@njit(cache=True, error_model="numpy")
def shadow_start(W, yr, Ws, ysr, ydir, d0, wts, m):
    """Put the shadow state Ws[ysr] at W[yr] + d0 ydir; returns the separation in the
    ``weighted_distance`` norm (d0 when ydir has unit norm)."""
    for k in range(m):
        Ws[ysr, k] = W[yr, k] + d0 * ydir[k]
    return weighted_distance(W, yr, Ws, ysr, wts, m)


@njit(cache=True, error_model="numpy")
def benettin_renormalise(W, yr, Ws, ysr, wts, m, d0, dt, acc):
    """One renormalisation of Benettin's method for the largest Lyapunov exponent (Benettin,
    Galgani, Giorgilli & Strelcyn 1980): after an interval dt (s) of both trajectories, add
    ln(d / d0) of their separation d to acc[0] and dt to acc[1], count it in acc[2], set the
    estimate acc[3] = acc[0] / acc[1] (1/s), and pull the shadow back along the separation to
    distance d0. Returns False, leaving acc as it was, when d is zero or not finite.

    The one implementation: the compiled driver (``run_item``) and the validation on the Lorenz
    and Ueda systems (``tests/validation/test_lyapunov_flows.py``) both call it."""
    d = weighted_distance(W, yr, Ws, ysr, wts, m)
    if not (d > 0.0 and d < 1e300):
        return False
    acc[0] += math.log(d / d0)
    acc[1] += dt
    acc[2] += 1.0
    acc[3] = acc[0] / acc[1]
    for k in range(m):
        Ws[ysr, k] = W[yr, k] + (Ws[ysr, k] - W[yr, k]) * (d0 / d)
    return True


@njit(cache=True, error_model="numpy")
def project_free(W, yr, Ws, ysr, fp, op, inv_mr, minv, n):
    """Remove the free rotation from a separation Ws[ysr] - W[yr] (a tangent vector with W[yr] = 0):
    its u and v halves each lose their component phi (phi^T M x) / m_r along the rigid-body mode
    phi (M = diag(1 / minv), phi at fp[op:], 1 / m_r = inv_mr). The equations never drive that mode (P_a removes it from every
    force), so the separation along it only drifts (a velocity offset grows a linear wind-up);
    left in, it is a zero exponent that the estimate ends on. A system without a free mode
    (inv_mr = 0: the oscillator, Lorenz, Ueda) is left exactly as it is."""
    if inv_mr == 0.0:
        return
    for part in range(2):
        o = part * n
        c = 0.0
        for k in range(n):
            c += fp[op + k] * (Ws[ysr, o + k] - W[yr, o + k]) / fp[minv + k]
        c *= inv_mr
        for k in range(n):
            Ws[ysr, o + k] -= c * fp[op + k]


@njit(cache=True, error_model="numpy")
def _film_ok(aux, ip, fmin):
    for i in range(ip[I_NTH]):
        if not aux[12 + i] > fmin:
            return False
    return True


# how each metric of one period combines over a window: 0 sum, 1 max, 2 min
KIND = np.zeros(NMET, np.int64)
for _k in (M_FMAX, M_FMAX + 1, M_LSC, M_LSC + 1, M_DMAX, M_DMAX + 1, M_RT, M_RT + 1,
           M_ECC, M_ECC + 1, M_ECC + 2, M_ECC + 3):
    KIND[_k] = 1
for _k in (M_FMIN, M_FMIN + 1, M_DMIN, M_DMIN + 1, M_FILM):
    KIND[_k] = 2


@njit(cache=True, error_model="numpy")
def _reset(met):
    """Empty metrics: sums and the non-negative maxima (LSC, ring torque, eccentricity) at 0."""
    for k in range(met.shape[0]):
        met[k] = 0.0
    for i in range(2):
        met[M_FMAX + i] = -np.inf
        met[M_FMIN + i] = np.inf
        met[M_DMIN + i] = np.inf
        met[M_DMAX + i] = -np.inf
    met[M_FILM] = np.inf


@njit(cache=True, error_model="numpy")
def _window(per, sring, k, nwin, nrec, N, rec, met, series):
    """Combine the per-period records of the last ``nwin`` periods (ring slots, period p in
    slot p % nwin) into the window's metrics, and the series of its last ``nrec`` periods
    (period p in slot p % nrec of ``sring``) into ``series``."""
    _reset(met)
    for i in range(nwin):
        row = (k - nwin + i) % nwin
        for q in range(met.shape[0]):
            v = per[row, q]
            if KIND[q] == 0:
                met[q] += v
            elif KIND[q] == 1:
                met[q] = max(met[q], v)
            else:
                met[q] = min(met[q], v)
    if rec:
        for i in range(nrec):
            row = (k - nrec + i) % nrec
            for j in range(N):
                for c in range(series.shape[1]):
                    series[i * N + j, c] = sring[row * N + j, c]


@njit(cache=True, error_model="numpy")
def _section(pring, k, nv, poin):
    """The last ``nv`` Poincare samples (period p's end in slot p % len(pring)) into poin[:nv]."""
    P = pring.shape[0]
    for r in range(nv):
        row = (k - nv + r) % P
        for q in range(poin.shape[1]):
            poin[r, q] = pring[row, q]


@njit(cache=True, error_model="numpy")
def run_item(ip, fp, mat, y0, ydir, met, poin, series, yend, res):
    """Integrate one item from time t0 = fp[S_T0]; res = [status, window start (periods),
    lyapunov 1/s, lyapunov periods, end time s, lag in forcing periods, the smallest residual
    max |s_k - s_(k - lag)| the steady test reached, the lag (forcing periods) it was reached at,
    the last residual at lag L0] (the residuals NaN when no test ran). The clock runs on
    through the whole run, so the harmonic loads keep their phase.

    Each period's metrics, Poincare sample and series go into ring buffers holding the last
    ``n_window`` periods; the sample at each period boundary k (state at time k T, k = 0 the
    start) also enters the steady-state test. Steady state is declared at k when the samples
    k - n_c + 1 .. k all repeat those lag = p L0 periods earlier (n_c = max(3, min(lag, 10))):
    the motion is periodic from period v = k - n_c + 1 - lag on, and the window is the last
    ``n_window`` periods as soon as they all lie after v -- at once when lag >= n_window, the
    usual case. A run therefore costs about one window plus the decay of its start-up
    transient, not a transient of lag + n_c periods followed by a separate window. Without
    steady state by ``max_transient`` periods, the ``n_window`` periods that follow are the
    window (status 1). The series (ip[I_REC] > 0) are kept for the window's last ip[I_REC]
    periods. The optional Lyapunov estimate runs afterwards over ip[I_LYAP] periods."""
    n = ip[I_NDOF]
    m = 2 * n
    N = ip[I_N]
    h = fp[S_H]
    nmesh = ip[I_NMESH]
    rec = ip[I_REC] >= 1
    nrec = ip[I_REC] if rec else 1
    W = np.zeros((NROWS, m))
    yr, ynr = 0, 1
    for k in range(m):
        W[yr, k] = y0[k]
    lr = _lowrank(ip, fp, mat)
    Z = np.zeros((NZROWS, lr.shape[1]))
    aux = np.zeros(16)
    aux_s = np.zeros(16)
    smp = np.zeros(6)
    L0 = ip[I_L0]
    pmax = ip[I_PMAX]
    lbuf = pmax * L0 + 1
    buf = np.zeros((lbuf, 6))
    nchk = 2 * nmesh + ip[I_NRING]
    matches = np.zeros(pmax + 1, np.int64)
    dref, vref, tol = fp[S_DREF], fp[S_VREF], fp[S_TOL]
    fmin = fp[S_FILMMIN]
    nwin, npoin = ip[I_NWIN], ip[I_NPOIN]
    cur = np.empty(met.shape[0])
    per = np.empty((nwin, met.shape[0]))
    pring = np.full((max(npoin, 1), poin.shape[1]), np.nan)
    sring = np.zeros((nrec * N if rec else 1, series.shape[1]))
    best = np.inf      # the smallest residual of the steady test, its lag and the last one at lag L0
    best_p = 0
    last1 = np.nan
    status = ST_NOT_STEADY
    t0 = fp[S_T0]
    res[4] = t0
    _sample(W, yr, ip, fp, smp)
    for q in range(nchk):
        buf[0, q] = smp[q] / (fp[S_WSC] if q >= 2 * nmesh else (dref if q % 2 == 0 else vref))
    verified = -1      # first period of the verified periodic motion (-1: not steady)
    closing = -1       # period at which the transient cap was reached (-1: not reached)
    win = -1           # first period of the window
    kp = 0
    while True:
        if verified < 0 and closing < 0 and kp >= ip[I_MAXTR]:
            closing = kp                               # no steady state: the next n_window periods are the window
        _reset(cur)
        slot = kp % nwin
        for j in range(N):
            t = t0 + (kp * N + j) * h
            etd_step(W, yr, ynr, t, 2 * j, h, ip, fp, lr, aux, aux_s, Z)
            _metrics(W, yr, t, j, ip, fp, cur, aux, sring, (kp % nrec) * N + j, Z, lr)
            yr, ynr = ynr, yr
        for q in range(met.shape[0]):
            per[slot, q] = cur[q]
        kp += 1
        k = kp
        if not _film_ok(aux, ip, fmin):
            status = ST_FILM
            break
        _sample(W, yr, ip, fp, smp)
        bad = False
        for q in range(nchk):
            v = smp[q] / (fp[S_WSC] if q >= 2 * nmesh else (dref if q % 2 == 0 else vref))
            if not (abs(v) < 1e6):
                bad = True
            buf[k % lbuf, q] = v
        if bad:
            status = ST_DIVERGED
            break
        for q in range(2 * nmesh):
            pring[(k - 1) % pring.shape[0], q] = smp[q]
        if verified < 0 and closing < 0 and k >= ip[I_MINTR]:
            for p in range(1, pmax + 1):
                lag = p * L0
                if k < lag:
                    continue
                diff = 0.0
                for q in range(nchk):
                    diff = max(diff, abs(buf[k % lbuf, q] - buf[(k - lag) % lbuf, q]))
                matches[p] = matches[p] + 1 if diff < tol else 0
                if diff < best:
                    best = diff
                    best_p = p
                if p == 1:
                    last1 = diff
                if matches[p] >= max(3, min(lag, 10)) and verified < 0:
                    status = ST_STEADY
                    res[5] = p
                    verified = k - matches[p] + 1 - lag
        if (verified >= 0 and k - nwin >= verified) or (closing >= 0 and k >= closing + nwin):
            win = k - nwin
            _window(per, sring, k, nwin, nrec, N, rec, met, series)
            # the section: every sample of the verified periodic stretch (at least one period
            # of the motion), or of the whole run when it never repeated, up to npoin
            nv = min(npoin, k - verified) if verified >= 0 else min(npoin, k)
            _section(pring, k, nv, poin)
            break
    res[0] = status
    res[1] = win if win >= 0 else kp
    res[6] = best if best_p > 0 else np.nan
    res[7] = best_p
    res[8] = last1
    t0 = t0 + kp * N * h
    res[4] = t0
    for k in range(m):
        yend[k] = W[yr, k]
    if status >= ST_DIVERGED or ip[I_LYAP] <= 0:
        return
    X = np.zeros((NROWS, m))     # the tangent vector (its start ydir, renormalised to unit norm)
    xr, xnr = 0, 1
    O = np.zeros((1, m))         # the origin of the tangent space, as the renormalisation's base state
    wts = np.empty(m)   # the norm sum_k m_k (w_ref^2 du_k^2 + dv_k^2)
    for k in range(n):
        wts[k] = fp[S_WREF] * fp[S_WREF] / fp[ip[O_MINV] + k]
        wts[n + k] = 1.0 / fp[ip[O_MINV] + k]
    d0 = shadow_start(O, 0, X, xr, ydir, 1.0, wts, m)
    q, r = _sizes(ip)
    ZT = np.zeros((NZROWS, lr.shape[1]))
    ZB = np.zeros((5, max(q, 1)))
    share = np.zeros(max(nmesh + ip[I_NSP] + ip[I_NAX], 1))
    acc = np.zeros(4)
    skip = np.zeros(4)   # the alignment stretch's renormalisations, not counted
    nal = ip[I_LYAPAL]
    for kl in range(nal + ip[I_LYAP]):
        for j in range(N):
            t = t0 + (kl * N + j) * h
            etd_step(W, yr, ynr, t, 2 * j, h, ip, fp, lr, aux, aux_s, Z)
            tangent_step(W, yr, ynr, X, xr, xnr, 2 * j, h, ip, fp, lr, Z, ZT, ZB, share)
            xr, xnr = xnr, xr
            yr, ynr = ynr, yr
        if not _film_ok(aux, ip, fmin):
            break
        project_free(O, 0, X, xr, fp, ip[O_PHI], fp[S_INVMR], ip[O_MINV], n)
        if not benettin_renormalise(O, 0, X, xr, wts, m, d0, N * h, skip if kl < nal else acc):
            break
        res[4] = t0 + (kl + 1) * N * h
        if kl >= nal:
            res[2] = acc[3]
            res[3] = kl + 1 - nal
    for k in range(m):
        yend[k] = W[yr, k]


@njit(cache=True, error_model="numpy", inline="always")
def _metrics(W, yr, t, j, ip, fp, met, aux, series, row, Z, lr):
    """Accumulate the window metrics for the state y at time t (step j of its mesh period),
    after ``etd_step`` from it: aux and Z's row Z_LT hold the values at (y, t)."""
    n = ip[I_NDOF]
    m = 2 * n
    nmesh = ip[I_NMESH]
    dz = ip[I_DEADZONE]
    rec = ip[I_REC] >= 1
    oa = m + 2 * _sizes(ip)[0]   # HROW_i y in the step's pass over y
    met[M_NS] += 1.0
    fsum = 0.0
    for i in range(nmesh):
        F = aux[i]
        fsum += F
        met[M_FMAX + i] = max(met[M_FMAX + i], F)
        met[M_FMIN + i] = min(met[M_FMIN + i], F)
        met[M_FSUM + i] += F
        d = aux[2 + i]
        met[M_DMIN + i] = min(met[M_DMIN + i], d)
        met[M_DMAX + i] = max(met[M_DMAX + i], d)
        acc = Z[Z_P, oa + i] + aux[10 + i]  # HROW_i y + h_i . N(y, t)
        met[M_ASUM + i] += acc
        met[M_ASQ + i] += acc * acc
        x = aux[6 + i]
        b = fp[ip[O_MB] + i]
        if dz == 1 and abs(x) <= b:
            met[M_LOSS + i] += 1.0
        if dz == 1 and x < -b:
            met[M_BACK + i] += 1.0
        # elastic mesh force on the relative motion: at steady state its mean is the power the
        # stiffness variation and transmission error feed in, <k' Phi - k f e'>
        dd = aux[4 + i]
        if ip[I_MDAMP] == 1 and abs(x) <= b:
            # contact-only damping, separated: F has no damping term, and L's damping form
            # (M_DLIN below) counts c dd^2 that the nonlinear part gives back
            met[M_PKIN] -= F * dd
            met[M_DLIN] -= fp[ip[O_MC] + i] * dd * dd
        else:
            met[M_PKIN] -= (F - fp[ip[O_MC] + i] * dd) * dd
        if rec:
            series[row, i] = F
            series[row, 2 + i] = d
            series[row, 4 + i] = acc
    if nmesh == 2:
        if fsum > 0.01 * fp[S_FREF]:
            for i in range(2):
                met[M_LSC + i] = max(met[M_LSC + i], 2.0 * aux[i] / fsum)
        else:
            met[M_LSCSKIP] += 1.0
    for i in range(ip[I_NRING]):
        a = ip[ip[O_RIJ] + 2 * i]
        c = ip[ip[O_RIJ] + 2 * i + 1]
        tq = fp[ip[O_RK] + i] * (W[yr, a] - W[yr, c]) + fp[ip[O_RC] + i] * (W[yr, n + a] - W[yr, n + c])
        if i < ip[I_NSP]:
            tq += aux[8 + i]
            if aux[8 + i] != 0.0:
                met[M_SPL + i] += 1.0
        met[M_RT + i] = max(met[M_RT + i], abs(tq))
        if rec:
            series[row, 6 + i] = tq
    for i in range(ip[I_NJ]):
        ex = fp[ip[O_JOFF] + 2 * i] + W[yr, ip[ip[O_JXY] + 2 * i]]
        ey = fp[ip[O_JOFF] + 2 * i + 1] + W[yr, ip[ip[O_JXY] + 2 * i + 1]]
        met[M_ECC + i] = max(met[M_ECC + i], math.sqrt(ex * ex + ey * ey) / fp[ip[O_JC] + i])
    for i in range(ip[I_NTH]):
        met[M_FILM] = min(met[M_FILM], aux[12 + i])
        r = 1.0 / aux[12 + i]
        vz = W[yr, n + ip[ip[O_THDOF] + i]]
        met[M_DSQ] += -fp[ip[O_THD0] + i] * (r * r * r - 1.0) * vz * vz
    for k in range(ip[I_NHL]):
        met[M_PH + k] += Z[Z_LT, k] * W[yr, n + ip[ip[O_HLD] + k]]
    # v^T (D v): D v as axpys over D's columns (contiguous, vectorised) into the scratch row
    # Z_Y, then one short dot product; the sum over the ~180 (i, j, c) entries with two
    # gathers each took a fifth of the step
    od = m + 4 * _sizes(ip)[1]
    for a in range(n):
        Z[Z_Y, a] = 0.0
    for b in range(n):
        vb = W[yr, n + b]
        for a in range(n):
            Z[Z_Y, a] += lr[od + b, a] * vb
    d0 = 0.0
    d1 = 0.0
    for a in range(0, n - 1, 2):
        d0 += W[yr, n + a] * Z[Z_Y, a]
        d1 += W[yr, n + a + 1] * Z[Z_Y, a + 1]
    if n % 2 == 1:
        d0 += W[yr, 2 * n - 1] * Z[Z_Y, n - 1]
    met[M_DLIN] += d0 + d1
    pc = 0.0
    for e in range(ip[I_NKS]):
        pc -= fp[ip[O_KSV] + e] * W[yr, n + ip[ip[O_KSIJ] + 2 * e]] * W[yr, ip[ip[O_KSIJ] + 2 * e + 1]]
    met[M_PCIRC] += pc


@njit(cache=True, parallel=True)
def run_batch(ip, fp, mat, y0, ydir, met, poin, series, yend, res):
    """``run_item`` for every item of a packed batch (``system.pack``), in parallel."""
    for b in prange(y0.shape[0]):
        run_item(ip[b], fp[b], mat[b], y0[b], ydir[b], met[b], poin[b], series[b], yend[b], res[b])


@njit(cache=True)
def run_batch_serial(ip, fp, mat, y0, ydir, met, poin, series, yend, res):
    """``run_item`` for every item of a packed batch, one after the other (``run_batch`` without
    ``prange``)."""
    for b in range(y0.shape[0]):
        run_item(ip[b], fp[b], mat[b], y0[b], ydir[b], met[b], poin[b], series[b], yend[b], res[b])

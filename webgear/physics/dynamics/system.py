"""A generic system for the compiled integrator, and its packing into batch arrays.

Any model the integrator runs is first written as a ``System``: n slot DOFs, the first-order
linear part L (2n x 2n), the acceleration operator (1/m and the removed rigid mode), constant
forces, mesh elements with dead zones, spline stops, rings, thrust films, axial stops, harmonic loads,
journals (for eccentricities), the step and the transient/window plan. The 26-DOF gear model
(``plan.model_system``) and the one-DOF Kahraman-Singh oscillator (``oscillator``) are both
Systems, so they run through the same kernel and the same backlash function.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import kernel as K
from .elements import KERNEL_LIMITS
from .etd import etd_matrices


@dataclass(kw_only=True)
class System:
    """One item of the compiled kernel: the linear part ``L`` (first-order, y = (u, v)), the inverse masses,
    the step ``h`` (s) and the steps per forcing period, the blocks of every element kind (the kernel's laws),
    and the integration plan (transient, window, Poincare samples, Lyapunov, tolerances, scales)."""

    n: int
    L: np.ndarray
    minv: np.ndarray
    f0: np.ndarray
    n_steps: int
    h: float
    period_s: float
    phi: np.ndarray | None = None
    inv_mr: float = 0.0
    meshes: list = field(default_factory=list)      # (idx, val, km, b, c)
    ktab: np.ndarray | None = None                  # (n_mesh, 2N+1)
    etab: np.ndarray | None = None
    deadzone: bool = True
    contact_damping: bool = False                   # the meshes' damping c acts only in contact (with deadzone)
    splines: list = field(default_factory=list)     # (i, j, k, clearance)
    rings: list = field(default_factory=list)       # (i, j, k, c)
    thrust: list = field(default_factory=list)      # (dof, s, h0, D_s, h_s): h = h0 + s u[dof]
    harmonic: list = field(default_factory=list)    # (dof, amp, w, phase)
    runout: list = field(default_factory=list)      # (amp m, w, phase): separation added to every mesh
    ext_mean: list = field(default_factory=list)    # (dof, mean)
    journals: list = field(default_factory=list)    # (ix, iy, off_x, off_y, clearance)
    axial_stops: list = field(default_factory=list)  # (dof, k, clearance)
    C_diss: np.ndarray | None = None
    K_skew: np.ndarray | None = None
    y0: np.ndarray | None = None
    lyap_dir: np.ndarray | None = None
    # the integration plan: no defaults here, the caller's settings give every one
    # (plan.model_system from SolverSettings, oscillator.ks_system from its arguments)
    L0: int
    p_max: int
    min_transient: int
    max_transient: int
    n_window: int
    n_poincare: int
    lyapunov: bool
    lyapunov_periods: int
    record: bool
    tol: float
    d_ref: float = 1.0
    v_ref: float = 1.0
    f_ref: float = 1.0
    w_ref: float = 1.0
    lyapunov_align: int = 0   # mesh periods of the Lyapunov stretch renormalised before it accumulates
    film_min: float = 0.0
    t0: float = 0.0
    w_scale: float = 1.0
    mats: tuple | None = None
    n_record: int | None = None    # periods of series kept when ``record`` (None: the whole window)

    @property
    def recorded_periods(self) -> int:
        """Mesh periods of the window whose series are kept (its last ones)."""
        return self.n_window if self.n_record is None else min(self.n_record, self.n_window)

    def build_mats(self) -> None:
        """Compute the ETDRK4 matrices of ``L`` for the step ``h`` into ``mats``."""
        self.mats = etd_matrices(self.L, self.h)


@dataclass
class Packed:
    """The flat arrays of a batch of ``System``s for ``kernel.run_batch`` (``pack``): integer and float
    parameters, the step matrices, the initial states and Lyapunov directions (one row per item), and the
    number of recorded series."""

    ip: np.ndarray      # (B, n_int)
    fp: np.ndarray      # (B, n_float)
    mat: np.ndarray     # (B, 4 n_max + 4 n_max, 2 n_max): E^T, E2^T, Q^T, F1^T, F2^T, F3^T
    y0: np.ndarray
    ydir: np.ndarray
    n_series: int


def _coo(A: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    if A is None:
        return np.zeros((0, 2), np.int64), np.zeros(0)
    i, j = np.nonzero(A)
    return np.stack([i, j], 1).astype(np.int64), A[i, j].astype(float)


# The blocks of fp and ip, in their order: (offset name, element kind of KERNEL_LIMITS or None,
# entries per element or per item). A kind's block has room for its limit of elements; the other
# sizes follow the item (n_max DOFs, N_max steps, the nonzeros of the dissipation and skew forms).
_FLOAT_BLOCKS = (("O_MINV", None, "n"), ("O_PHI", None, "n"), ("O_F0", None, "n"), ("O_MVAL", "meshes", K.MAXNNZ),
                 ("O_MKM", "meshes", 1), ("O_MB", "meshes", 1), ("O_MC", "meshes", 1), ("O_SPK", "splines", 1),
                 ("O_SPW", "splines", 1), ("O_RK", "rings", 1), ("O_RC", "rings", 1), ("O_THS", "thrust", 1),
                 ("O_THH0", "thrust", 1), ("O_THHS", "thrust", 1), ("O_THD0", "thrust", 1), ("O_HL", "harmonic", 3),
                 ("O_EXTM", "ext_mean", 1), ("O_JOFF", "journals", 2), ("O_JC", "journals", 1),
                 ("O_HROW", "meshes", "2n"), ("O_CV", None, "nc"), ("O_KSV", None, "nk"), ("O_KTAB", "meshes", "tab"),
                 ("O_ETAB", "meshes", "tab"), ("O_RO", "runout", 3), ("O_AXK", "axial_stops", 1),
                 ("O_AXW", "axial_stops", 1))
_INT_BLOCKS = (("O_MIDX", "meshes", K.MAXNNZ), ("O_MNNZ", "meshes", 1), ("O_SPIJ", "splines", 2), ("O_RIJ", "rings", 2),
               ("O_THDOF", "thrust", 1), ("O_HLD", "harmonic", 1), ("O_EXTD", "ext_mean", 1), ("O_JXY", "journals", 2),
               ("O_CIJ", None, "2nc"), ("O_KSIJ", None, "2nk"), ("O_AXD", "axial_stops", 1))


def _layout(nmax: int, Nmax: int, nc: int, nk: int) -> tuple[dict, int, dict, int]:
    """Offsets of every block in fp and ip (the same for every item of a batch), their sizes from
    the element counts the kernel holds (``elements.KERNEL_LIMITS``)."""
    per = {"n": nmax, "2n": 2 * nmax, "nc": nc, "nk": nk, "2nc": 2 * nc, "2nk": 2 * nk, "tab": 2 * Nmax + 1}

    def offsets(blocks, start):
        out, pos = {}, start
        for name, kind, width in blocks:
            size = per[width] if isinstance(width, str) else width
            out[name], pos = pos, pos + size * (1 if kind is None else KERNEL_LIMITS[kind])
        return out, pos

    fo, pos = offsets(_FLOAT_BLOCKS, K.NS_HEAD)
    io, ipos = offsets(_INT_BLOCKS, K.NI_HEAD)
    return fo, pos, io, ipos


def _limit_problems(s: System) -> list[str]:
    out = [f"{len(getattr(s, kind))} {kind} (the kernel holds {lim})" for kind, lim in KERNEL_LIMITS.items()
           if len(getattr(s, kind)) > lim]
    if not (s.n_window >= 1 and 1 <= s.L0 and s.p_max >= 1 and s.n_steps >= 1):
        out.append("an empty plan (window, forcing period, periods checked and steps must be >= 1)")
    return out


def pack(systems: list[System]) -> Packed:
    """Flat batch arrays for ``kernel.run_batch`` (every item padded to the largest)."""
    B = len(systems)
    for s in systems:
        problems = _limit_problems(s)
        if problems:
            raise ValueError("system outside the kernel's fixed limits: " + "; ".join(problems))
    nmax = max(s.n for s in systems)
    mm = 2 * nmax
    Nmax = max(s.n_steps for s in systems)
    coo_c = [_coo(s.C_diss) for s in systems]
    coo_k = [_coo(s.K_skew) for s in systems]
    nc = max(1, max(len(c[1]) for c in coo_c))
    nk = max(1, max(len(c[1]) for c in coo_k))
    fo, nf, io, ni = _layout(nmax, Nmax, nc, nk)
    ip = np.zeros((B, ni), np.int64)
    fp = np.zeros((B, nf))
    mat = np.zeros((B, 2 * mm + 4 * nmax, mm))
    y0, ydir = np.zeros((B, mm)), np.zeros((B, mm))
    n_series = max((s.recorded_periods * s.n_steps if s.record else 1) for s in systems)
    tw = 2 * Nmax + 1
    for b, s in enumerate(systems):
        if s.mats is None:
            s.build_mats()
        I, F = ip[b], fp[b]
        for name, off in fo.items():
            I[getattr(K, name)] = off
        for name, off in io.items():
            I[getattr(K, name)] = off
        I[K.O_TABW] = tw
        ns, ms = s.n, 2 * s.n
        E, E2, Q, F1, F2, F3 = s.mats
        mat[b, :ms, :ms] = E.T
        mat[b, mm:mm + ms, :ms] = E2.T
        for k, M in enumerate((Q, F1, F2, F3)):
            r0 = 2 * mm + k * nmax
            mat[b, r0:r0 + ns, :ms] = M.T
        (ci, cv), (ki, kv) = coo_c[b], coo_k[b]
        head = {K.I_N: s.n_steps, K.I_NDOF: ns, K.I_NMESH: len(s.meshes), K.I_NSP: len(s.splines),
                K.I_NTH: len(s.thrust), K.I_NHL: len(s.harmonic), K.I_L0: s.L0, K.I_MINTR: s.min_transient,
                K.I_MAXTR: s.max_transient, K.I_NWIN: s.n_window, K.I_NPOIN: s.n_poincare,
                K.I_LYAP: int(s.lyapunov_periods) if s.lyapunov else 0, K.I_REC: s.recorded_periods if s.record else 0, K.I_DEADZONE: int(s.deadzone),
                K.I_NJ: len(s.journals), K.I_NEXT: len(s.ext_mean), K.I_PMAX: s.p_max, K.I_NRING: len(s.rings),
                K.I_NC: len(cv), K.I_NKS: len(kv), K.I_NMAX: nmax,
                K.I_LYAPAL: int(s.lyapunov_align) if s.lyapunov else 0,
                K.I_MDAMP: int(s.contact_damping and s.deadzone)}
        for k, v in head.items():
            I[k] = v
        F[[K.S_H, K.S_TM, K.S_INVMR, K.S_DREF, K.S_VREF, K.S_TOL, K.S_FILMMIN, K.S_FREF, K.S_WREF, K.S_T0, K.S_WSC]] = [
            s.h, s.period_s, s.inv_mr, s.d_ref, s.v_ref, s.tol, s.film_min, s.f_ref, s.w_ref, s.t0,
            s.w_scale]
        F[fo["O_MINV"]:fo["O_MINV"] + nmax] = 1.0
        F[fo["O_MINV"]:fo["O_MINV"] + ns] = s.minv
        if s.phi is not None:
            F[fo["O_PHI"]:fo["O_PHI"] + ns] = s.phi
        F[fo["O_F0"]:fo["O_F0"] + ns] = s.f0
        N = s.n_steps
        for i, (idx, val, km, bh, c) in enumerate(s.meshes):
            I[io["O_MIDX"] + K.MAXNNZ * i: io["O_MIDX"] + K.MAXNNZ * i + len(idx)] = idx
            F[fo["O_MVAL"] + K.MAXNNZ * i: fo["O_MVAL"] + K.MAXNNZ * i + len(idx)] = val
            I[io["O_MNNZ"] + i] = len(idx)
            F[fo["O_MKM"] + i], F[fo["O_MB"] + i], F[fo["O_MC"] + i] = km, bh, c
            F[fo["O_KTAB"] + i * tw: fo["O_KTAB"] + i * tw + 2 * N + 1] = s.ktab[i]
            F[fo["O_ETAB"] + i * tw: fo["O_ETAB"] + i * tw + 2 * N + 1] = s.etab[i]
            hv = np.zeros(ns)
            hv[idx] = val
            F[fo["O_HROW"] + i * mm: fo["O_HROW"] + i * mm + ms] = hv @ s.L[ns:, :]
        for i, (a, c, k, wc) in enumerate(s.splines):
            I[io["O_SPIJ"] + 2 * i: io["O_SPIJ"] + 2 * i + 2] = (a, c)
            F[fo["O_SPK"] + i], F[fo["O_SPW"] + i] = k, wc
        for i, (a, c, k, cc) in enumerate(s.rings):
            I[io["O_RIJ"] + 2 * i: io["O_RIJ"] + 2 * i + 2] = (a, c)
            F[fo["O_RK"] + i], F[fo["O_RC"] + i] = k, cc
        F[fo["O_THH0"]:fo["O_THH0"] + KERNEL_LIMITS["thrust"]] = 1.0   # unused films: ratio 1
        F[fo["O_THHS"]:fo["O_THHS"] + KERNEL_LIMITS["thrust"]] = 1.0
        for i, (d, sg, h0, D0, hs) in enumerate(s.thrust):
            I[io["O_THDOF"] + i] = d
            F[fo["O_THS"] + i], F[fo["O_THH0"] + i], F[fo["O_THD0"] + i], F[fo["O_THHS"] + i] = sg, h0, D0, hs
        for i, (d, amp, w, ph) in enumerate(s.harmonic):
            I[io["O_HLD"] + i] = d
            F[fo["O_HL"] + 3 * i: fo["O_HL"] + 3 * i + 3] = (amp, w, ph)
        I[K.I_NAX] = len(s.axial_stops)
        for i, (d, k, c) in enumerate(s.axial_stops):
            I[io["O_AXD"] + i] = d
            F[fo["O_AXK"] + i], F[fo["O_AXW"] + i] = k, c
        I[K.I_NRO] = len(s.runout)
        for i, (amp, w, ph) in enumerate(s.runout):
            F[fo["O_RO"] + 3 * i: fo["O_RO"] + 3 * i + 3] = (amp, w, ph)
        for i, (d, mean) in enumerate(s.ext_mean):
            I[io["O_EXTD"] + i] = d
            F[fo["O_EXTM"] + i] = mean
        F[fo["O_JC"]:fo["O_JC"] + KERNEL_LIMITS["journals"]] = 1.0
        for i, (ix, iy, ox, oy, c) in enumerate(s.journals):
            I[io["O_JXY"] + 2 * i: io["O_JXY"] + 2 * i + 2] = (ix, iy)
            F[fo["O_JOFF"] + 2 * i: fo["O_JOFF"] + 2 * i + 2] = (ox, oy)
            F[fo["O_JC"] + i] = c
        I[io["O_CIJ"]: io["O_CIJ"] + 2 * len(cv)] = ci.ravel()
        F[fo["O_CV"]: fo["O_CV"] + len(cv)] = cv
        I[io["O_KSIJ"]: io["O_KSIJ"] + 2 * len(kv)] = ki.ravel()
        F[fo["O_KSV"]: fo["O_KSV"] + len(kv)] = kv
        if s.y0 is not None:
            y0[b, :ns], y0[b, ns:ms] = s.y0[:ns], s.y0[ns:ms]
        if s.lyap_dir is not None:
            ydir[b, :ms] = s.lyap_dir
    return Packed(ip, fp, mat, y0, ydir, n_series)


def run_packed(pk: Packed, n_poin_max: int, parallel: bool | None = None, kernel=K):
    """Allocate the outputs and run ``kernel.run_batch`` (or its serial form); returns (met, poin,
    series, yend, res). ``kernel``: the compiled kernel module (another checkout's, to compare)."""
    B, m = pk.y0.shape
    met = np.zeros((B, kernel.NMET))
    poin = np.full((B, max(n_poin_max, 1), 4), np.nan)
    series = np.zeros((B, pk.n_series, kernel.NCH))
    yend = np.zeros((B, m))
    res = np.zeros((B, getattr(kernel, "NRES", 6)))
    par = B > 1 if parallel is None else parallel
    (kernel.run_batch if par else kernel.run_batch_serial)(pk.ip, pk.fp, pk.mat, pk.y0, pk.ydir, met, poin, series,
                                                           yend, res)
    return met, poin, series, yend, res

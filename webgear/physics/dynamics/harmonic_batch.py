"""The linear harmonic balance of many designs in one call: ``harmonic_batch(models or designs)``.

The same balance as ``webgear.physics.dynamics.harmonic.harmonic_response`` (see its docstring for
the physics), with every step after the model's build vectorised over the designs:

* the linearisation: each design's K0, C0, M and mesh directions stacked, the meshes' stamps
  k_m,i h_i h_i^T and c_i h_i h_i^T (``elements.MeshLine.stamp``), the thrust films at their static
  thickness, the spline and end-play stops engaged at rest (``SplineStop.stamp``) and the
  reduction to the model's slots (``statics.reduce``: a rigid ring's rim DOFs are its web's), for
  all the designs of one wiring (the same aliases, stops and forcing parts) at once;
* the mesh excitation: each half's stiffness and transmission error at the ``samples`` phases, and
  their harmonics by a DFT over the phases;
* Hill's block (2P blocks of the dynamic stiffness and one 4P x 4P system per design, by the
  Woodbury identity as ``harmonic._parametric``), the other harmonics and the runout and torque
  parts, each as one stacked solve over the designs;
* the window's sums (``harmonic_window``, one design at a time: its cost is the samples') and the
  metrics.

Pass ``Model`` records, designs with the ``options`` to build them, or a design space's points
with their ``base`` design: designs and points are built together (``harmonic_build.build_models``:
the bearings' equilibria in lockstep, each model ``build_model``'s bit for bit), with a ``table``
(``mesh.harmonics_table.MeshHarmonicsTable``) taking the mesh harmonics from it instead of each
row's own tooth contact analysis (the fast path, within the table's error: ``docs/dynamics.md``).

Equal to ``harmonic_response`` of the same models to 1e-10 relative (tested; measured 3e-15 on DLC,
LSC, RMS, mean and peaks, 8e-13 on the runout and torque amplitudes, a blocked force less a nearly
equal response; the imbalance, a difference of two DLCs, 2e-15 absolute: 5e-11 relative at an
imbalance of 9e-5; ``tests/unit/test_harmonic_batch.py``): the matrices are the same bits, the
solves the same LAPACK calls, the static mesh deflections the same dot products, and what differs is
the order of a few sums (a DFT for the FFT). A design's outputs do not depend on the batch it is in:
the products over DOFs, phases and harmonics are fixed-order sums over the small axis (never a BLAS
product over the designs, whose rounding depends on the batch's shape), the solves are per design,
and the window is one design's; tested bit for bit, alone and in a batch of 1000.
Speed: ``benchmarks/harmonic_batch.py`` (``docs/dynamics.md``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from ..bearing.threads import blas_single
from .excitation import common_period, torque_loads
from .harmonic import MAX_WINDOW_CYCLES, HarmonicResponse, check_settings, window_bins
from .harmonic_window import window_extremes, window_mean_square
from .modal import static_films
from .statics import reduce, used_slots

__all__ = ["HarmonicBatch", "harmonic_batch"]

_BLOCK = 32
"""Designs solved together (the stacked systems' memory: about 0.6 MB a design)."""


@dataclass(frozen=True)
class HarmonicBatch:
    """``harmonic_response``'s outputs for n designs, stacked: ``dlc``, ``lsc``,
    ``rms_acceleration_m_per_s2``, ``mean_share``, ``mesh_periodic_peak``, ``extra_amplitude``
    (n, 2); ``imbalance`` (n,); ``harmonics`` (n, 2, n_h); ``frequencies_rad_per_s`` (n, n_h);
    ``stop_reach`` (n, 2) (NaN where a design has fewer stops: ``n_stops``); ``window_cycles`` (n,)
    (0: the bound); ``status`` (n,): "ok", "open_mesh" (a half not in drive contact at rest, which
    ``harmonic_response`` refuses) or "refused" (the design or ``build_model`` refused), with the
    reason in ``message``; the outputs of a row that is not ok are NaN."""

    dlc: np.ndarray
    imbalance: np.ndarray
    lsc: np.ndarray
    rms_acceleration_m_per_s2: np.ndarray
    mean_share: np.ndarray
    mesh_periodic_peak: np.ndarray
    extra_amplitude: np.ndarray
    harmonics: np.ndarray
    frequencies_rad_per_s: np.ndarray
    stop_reach: np.ndarray
    n_stops: np.ndarray
    window_cycles: np.ndarray
    status: np.ndarray
    message: np.ndarray

    def __len__(self) -> int:
        return len(self.status)

    def response(self, i: int) -> HarmonicResponse:
        """Row ``i`` as ``harmonic_response`` gives it; a ``SolverError`` with the reason for a row
        that is not ok."""
        if self.status[i] != "ok":
            from ..errors import SolverError
            raise SolverError(str(self.message[i]))
        L0 = int(self.window_cycles[i])
        return HarmonicResponse(dlc=self.dlc[i].copy(), imbalance=float(self.imbalance[i]), lsc=self.lsc[i].copy(),
                                rms_acceleration_m_per_s2=self.rms_acceleration_m_per_s2[i].copy(),
                                mean_share=self.mean_share[i].copy(),
                                mesh_periodic_peak=self.mesh_periodic_peak[i].copy(),
                                extra_amplitude=self.extra_amplitude[i].copy(), harmonics=self.harmonics[i].copy(),
                                frequencies_rad_per_s=self.frequencies_rad_per_s[i].copy(),
                                stop_reach=self.stop_reach[i, :int(self.n_stops[i])].copy(),
                                window_cycles=L0 if L0 > 0 else None)


@blas_single
def harmonic_batch(items: Sequence[Any], samples: int = 96, parametric: int = 8, options: Any = None,
                   base: Any = None, table: Any = None) -> HarmonicBatch:
    """The linear harmonic balance of every item, as ``harmonic_response(model, samples,
    parametric)`` of each (see the module docstring). ``items``: ``Model`` records, designs (built
    here with ``build_model(design, options=options)``) or a design space's points (mappings of the
    space's keys, made designs of ``base`` as a dataset makes them, ``datagen.response.design_of``).
    A point or design the model refuses (a geometry check, the bearings), or whose halves are not
    both in drive contact at rest, is a row with its status and NaN outputs. BLAS runs on one
    thread within (``bearing.threads``: the small stacked solves are 10x slower on threads that
    share the cores). Designs and points are built together (``harmonic_build.build_models``: each
    model ``build_model``'s, bit for bit); ``table``: a ``mesh.harmonics_table.MeshHarmonicsTable``
    whose mesh harmonics replace each applicable row's own LTCA (the fast path, within the table's
    error; None: every row's own LTCA, the exact path)."""
    from ..design import Design
    from ..errors import InputError, Problem
    from ..mesh.harmonics_table import MeshHarmonicsTable
    from .harmonic_build import build_models
    from .model import Model
    check_settings(samples, parametric)
    if isinstance(items, (Model, Design, Mapping)) or not hasattr(items, "__len__"):
        raise InputError(Problem("items", type(items).__name__, "must be a sequence of Models, Designs or space "
                                 "points"))
    if options is not None and any(isinstance(it, Model) for it in items):
        raise InputError(Problem("options", type(options).__name__, "are for building designs: a Model among the "
                                 "items is built already (pass designs, or models without options)"))
    if base is not None and not isinstance(base, Design):
        raise InputError(Problem("base", type(base).__name__, "must be the Design the space points change"))
    if table is not None and not isinstance(table, MeshHarmonicsTable):
        raise InputError(Problem("table", type(table).__name__, "must be a MeshHarmonicsTable "
                                 "(webgear.physics.mesh.harmonics_table) or None"))
    n, n_h = len(items), samples // 2 - 1
    out = _empty(n, n_h)
    models: list[Any] = [None] * n
    to_build: list[int] = []
    for r, it in enumerate(items):
        if isinstance(it, Model):
            models[r] = it
        elif isinstance(it, (Design, Mapping)):
            if isinstance(it, Mapping) and base is None:
                raise InputError(Problem(f"items[{r}]", "a space point", "needs base= (the Design it changes)"))
            to_build.append(r)
        else:
            raise InputError(Problem(f"items[{r}]", type(it).__name__, "must be a Model, a Design or a space point"))
    built, messages = build_models([items[r] for r in to_build], options, base, table)
    for r, m, msg in zip(to_build, built, messages):
        models[r] = m
        if m is None:
            out["status"][r], out["message"][r] = "refused", msg
    for r in range(n):
        if models[r] is None:
            continue
        contact = np.atleast_1d(models[r].static.get("mesh_contact", [1, 1]))
        if np.any(contact != 1):
            out["status"][r] = "open_mesh"
            out["message"][r] = ("the harmonic balance linearises both meshes in drive contact; at rest the halves are "
                                 f"{['drive' if c == 1 else 'separated' if c == 0 else 'back' for c in contact]}")
            models[r] = None
    groups: dict[tuple, list[int]] = {}
    for r, m in enumerate(models):
        if m is not None:
            groups.setdefault(_wiring(m), []).append(r)
    for rows in groups.values():
        for s in range(0, len(rows), _BLOCK):
            idx = rows[s:s + _BLOCK]
            res = _block([models[r] for r in idx], samples, parametric)
            for k, v in res.items():
                out[k][idx] = v
            out["status"][idx] = "ok"
    return HarmonicBatch(**out)


def _empty(n: int, n_h: int) -> dict[str, np.ndarray]:
    nan = np.nan
    return {"dlc": np.full((n, 2), nan), "imbalance": np.full(n, nan), "lsc": np.full((n, 2), nan),
            "rms_acceleration_m_per_s2": np.full((n, 2), nan), "mean_share": np.full((n, 2), nan),
            "mesh_periodic_peak": np.full((n, 2), nan), "extra_amplitude": np.full((n, 2), nan),
            "harmonics": np.full((n, 2, n_h), nan), "frequencies_rad_per_s": np.full((n, n_h), nan),
            "stop_reach": np.full((n, 2), nan), "n_stops": np.zeros(n, int), "window_cycles": np.zeros(n, int),
            "status": np.full(n, "", dtype=object), "message": np.full(n, "", dtype=object)}


def _wiring(m) -> tuple:
    """What must be common to designs solved together: the slots, the stops, the films and the
    forcing parts (their count and DOFs)."""
    return (tuple(int(a) for a in m.alias), len(m.meshes), tuple((sp.i, sp.j) for sp in m.splines),
            tuple(st.dof for st in m.axial_stops), tuple(p.dof for p in m.thrust_plates), len(m.runout),
            tuple(int(b[0]) for b in torque_loads(m)[1]), m.M.ndim)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """sum_k a[..., k] b[..., k] in a fixed order (k ascending), broadcast over the other axes."""
    acc = a[..., 0] * b[..., 0]
    for k in range(1, a.shape[-1]):
        acc = acc + a[..., k] * b[..., k]
    return acc


def _dft(x: np.ndarray) -> np.ndarray:
    """X[..., n] = sum_s x[..., s] e^(-2 pi i n s / S) (the FFT's convention), a fixed-order sum."""
    S = x.shape[-1]
    s = np.arange(S)
    W = np.exp(-2j * np.pi * ((s[:, None] * s[None, :]) % S) / S)
    acc = x[..., 0, None] * W[0]
    for j in range(1, S):
        acc = acc + x[..., j, None] * W[j]
    return acc


def _synth(X: np.ndarray, S: int) -> np.ndarray:
    """The real signal 2 Re sum_n X[..., n] e^(2 pi i n s / S), n = 1 .. X.shape[-1] (X's column n -
    1), at s = 0 .. S - 1 (``numpy.fft.irfft`` of S X with no mean and no Nyquist term)."""
    s = np.arange(S)
    acc = np.zeros(X.shape[:-1] + (S,))
    for n in range(1, X.shape[-1] + 1):
        a = 2.0 * np.pi * ((n * s) % S) / S
        acc = acc + 2.0 * (X[..., n - 1, None].real * np.cos(a) - X[..., n - 1, None].imag * np.sin(a))
    return acc


def _mesh_samples(models, phi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each mesh's stiffness and separation at the phases ``phi`` (B, 2, S), as ``MeshLine.stiffness``
    and ``.te`` give them. A tooth contact analysis's half (``mesh.stiffness.MeshStiffness``, or a
    table's ``mesh.harmonics_table.TabledHalf``) is a
    Fourier series in its own phase phi + 2 pi tau: its cos and sin table at these phases is
    computed once for every design of that phase and number of harmonics (the designs of a space
    share them), and each series is that table times its coefficients, the same products
    ``mesh.fourier.fourier_series_value`` forms."""
    from ..mesh.harmonics_table import TabledHalf
    from ..mesh.stiffness import MeshStiffness
    tables: dict[tuple[float, int], tuple[np.ndarray, np.ndarray]] = {}

    def series(fn, mean_of, a_of, b_of):
        obj = getattr(fn, "__self__", None)
        own = getattr(type(obj), getattr(fn, "__name__", ""), None)
        if not isinstance(obj, (MeshStiffness, TabledHalf)) or getattr(fn, "__func__", None) is not own:
            return fn(phi)
        A, B = getattr(obj, a_of), getattr(obj, b_of)
        key = (float(obj.phase), len(A))
        if key not in tables:
            arg = np.outer(obj.own_angle(phi), np.arange(1, len(A) + 1))
            tables[key] = (np.cos(arg), np.sin(arg))
        c, s = tables[key]
        return getattr(obj, mean_of) + c @ A + s @ B

    k_t, te = [], []
    for m in models:
        k_m, e_m = [], []
        for me in m.meshes:
            h = me.half
            k_m.append(series(h.stiffness, "km_N_per_m", "A_N_per_m", "B_N_per_m") if me.stiffness_variation
                       else np.full_like(phi, me.km_N_per_m))
            e = (series(h.te, "unloaded_te_mean_m", "unloaded_te_A_m", "unloaded_te_B_m") if me.transmission_error
                 else np.zeros_like(phi))
            e_m.append(e + me.error_m)
        k_t.append(k_m)
        te.append(e_m)
    return np.array(k_t), np.array(te)


def _dynamic(K, M, C, w):
    """The dynamic stiffness K - w^2 M + i w C of every design (B, n, n) at its frequencies w (B, F),
    its real and imaginary parts written apart (the same bits as the complex expression)."""
    Z = np.empty(w.shape + K.shape[1:], complex)
    np.subtract(K[:, None], (w * w)[:, :, None, None] * M[:, None], out=Z.real)
    np.multiply(w[:, :, None, None], C[:, None], out=Z.imag)
    return Z


def _linear(models, T):
    """K, C, M (B, n, n) in the slots and the mesh directions H (B, 2, n), as ``harmonic_response``
    makes them (``modal.linear_matrices``, the stops engaged at rest, ``statics.reduce``)."""
    K = np.stack([m.K0 for m in models])
    C = np.stack([m.C0 for m in models])
    h = np.stack([np.array([me.h for me in m.meshes]) for m in models])
    km = np.array([[me.km_N_per_m for me in m.meshes] for m in models])
    cm = np.array([[me.c_Ns_per_m for me in m.meshes] for m in models])
    for i in range(h.shape[1]):
        hh = h[:, i, :, None] * h[:, i, None, :]
        K += km[:, i, None, None] * hh
        C += cm[:, i, None, None] * hh
    for b, m in enumerate(models):  # a few scalar stamps per design
        for plate, hs in zip(m.thrust_plates, static_films(m)):
            plate.stamp(K[b], C[b], hs)
        for sp, e in zip(m.splines, np.atleast_1d(m.static.get("spline_engaged", []))):
            sp.stamp(K[b], None, int(e))
        for st, e in zip(m.axial_stops, m.static.get("endplay_engaged") or []):
            st.stamp(K[b], None, int(e))
    M = np.stack([np.diag(m.M) if m.M.ndim == 1 else m.M for m in models])
    if T.shape[0] != T.shape[1] or not np.array_equal(T, np.eye(len(T))):
        # 0/1 columns, at most two DOFs a slot: these products are exact, whatever the order
        K, C, M = (T.T @ X @ T for X in (K, C, M))
        h = h @ T
    return K, C, M, h, km, cm


def _block(models: list, samples: int, parametric: int) -> dict[str, np.ndarray]:
    """The balance of designs of one wiring (``_wiring``), every step over the designs at once."""
    m0 = models[0]
    B, S, P = len(models), samples, parametric
    n_h = S // 2 - 1
    T = reduce(m0)[0][:, used_slots(m0)]
    K, C, M, H, km, cm = _linear(models, T)
    Fs = np.array([m.F_static_N for m in models])
    w_m = np.array([m.omega_mesh_rad_per_s for m in models])
    # the blocked mesh force k(t) (delta_s - e(t) - b) and the stiffness variation over one cycle
    phi = np.arange(S) * (2.0 * np.pi / S)
    # each mesh's static deflection h_i . q_s as harmonic_response takes it (one dot product per
    # design and mesh: q_s holds the rigid rotation, whose parts cancel in the sum, so its order
    # of summation shows in the compression delta_s - e - b at 1e-12)
    d_s = np.array([[me.h @ m.q_static for me in m.meshes] for m in models])
    k_t, te = _mesh_samples(models, phi)
    half_b = np.array([[me.half_backlash_m for me in m.meshes] for m in models])
    blocked = k_t * (d_s[:, :, None] - te - half_b[:, :, None])
    mean = _dot(blocked, np.ones(S)) / S
    Gfull = _dft(blocked - mean[:, :, None]) / S  # (B, 2, S), index n mod S
    dk = _dft(k_t - km[:, :, None]) / S
    # the wind-up vectors of the spline stops (slots), common to the group
    Sv = np.array([T[sp.i] - T[sp.j] for sp in m0.splines]).reshape(len(m0.splines), T.shape[1])
    Qn = np.zeros((B, n_h + 1, T.shape[1]), complex)
    hill: list[tuple[int, np.ndarray]] = []
    if P:
        ns = np.array([n for n in range(-P, P + 1) if n != 0])
        Q = _hill(H, K, M, C, Gfull, dk, w_m, ns)
        hill = [(int(n), Q[:, a]) for a, n in enumerate(ns)]
        for n, q in hill:
            if 1 <= n <= n_h:
                Qn[:, n] = q
    solo = np.arange(P + 1, n_h + 1)
    if solo.size:
        f = -(H[:, 0, None, :] * Gfull[:, 0, solo][:, :, None] + H[:, 1, None, :] * Gfull[:, 1, solo][:, :, None])
        Qn[:, solo] = np.linalg.solve(_dynamic(K, M, C, solo[None, :] * w_m[:, None]), f[..., None])[..., 0]
    n_all = np.arange(1, n_h + 1)
    nw = n_all[None, :] * w_m[:, None]  # (B, n_h)
    d = _dot(Qn[:, 1:, None, :], H[:, None, :, :])  # (B, n_h, 2): h_i . Q_n
    Fh = (Gfull[:, :, 1:n_h + 1] + ((km[:, None, :] + 1j * nw[:, :, None] * cm[:, None, :]) * d).transpose(0, 2, 1))
    Ah = (-(nw ** 2)[:, :, None] * d).transpose(0, 2, 1)
    Wh = _dot(Qn[:, 1:, None, :], Sv[None, None]).transpose(0, 2, 1) if len(Sv) else np.zeros((B, 0, n_h), complex)
    # the parametric products dk[n - m] h Q_m of the solved block, in every harmonic and the mean
    HQ = [(m, _dot(H, q[:, None, :])) for m, q in hill]
    for m, hq in HQ:
        Fh = Fh + dk[:, :, (n_all - m) % S] * hq[:, :, None]
    for m, hq in HQ:
        mean = mean + np.real(dk[:, :, (-m) % S] * hq)
    periodic = mean[:, :, None] + _synth(Fh, S)
    acc_periodic = _synth(Ah, S)
    w_static = np.stack([[m.q_static[sp.i] - m.q_static[sp.j] for sp in m.splines] for m in models]).reshape(B, len(Sv))
    windup_periodic = w_static[:, :, None] + _synth(Wh, S)
    # the runouts and torque harmonics a sin(w t + p), each at its own frequency
    Fp, accp, windp, wp = _parts(models, T, K, M, C, H, km, cm, Sv)
    extra = np.zeros((B, 2))
    for k in range(Fp.shape[1]):
        extra = extra + np.abs(Fp[:, k])
    o = {"dlc": np.empty((B, 2)), "lsc": np.empty((B, 2)), "stop_reach": np.full((B, 2), np.nan),
         "window_cycles": np.zeros(B, int), "rms_acceleration_m_per_s2": np.empty((B, 2))}
    win = np.zeros(B, bool)
    bins = np.zeros(wp.shape, np.int64)
    L0s = np.ones(B, np.int64)
    clear = np.array([[sp.clearance_rad for sp in m.splines] for m in models]).reshape(B, len(Sv))
    for b, m in enumerate(models):
        L0 = common_period(m, MAX_WINDOW_CYCLES) if wp.shape[1] else 1
        q = window_bins(list(wp[b]), float(w_m[b]), L0, S)
        if q is not None:
            win[b], bins[b], L0s[b] = True, q, L0
            Pb = np.vstack([periodic[b], windup_periodic[b]])
            Ab = np.vstack([Fp[b].T, windp[b].T])
            peak, lsc, reach = window_extremes(Pb, Ab, q, int(L0), 0.02 * Fs[b])
            o["window_cycles"][b] = L0
        else:  # the bound, as harmonic_response
            peak = periodic[b].max(axis=1) + extra[b]
            total = periodic[b, 0] + periodic[b, 1]
            shared = total > 0.02 * Fs[b]
            lsc = (np.max(2.0 * periodic[b][:, shared] / total[shared], axis=1) if shared.any() else np.full(2, np.nan))
            reach = np.abs(windup_periodic[b]).max(axis=1) if len(Sv) else np.zeros(0)
        o["dlc"][b], o["lsc"][b] = peak / Fs[b], lsc
        o["stop_reach"][b, :len(Sv)] = reach / clear[b]
    ms = np.empty((B, 2))
    if win.any():
        ms[win] = window_mean_square(Ah[win], accp[win].transpose(0, 2, 1), bins[win], L0s[win])
    if (~win).any():
        ms[~win] = _bound_ms(acc_periodic[~win], accp[~win])
    o["rms_acceleration_m_per_s2"] = np.sqrt(ms)
    dlc = o["dlc"]
    o["imbalance"] = np.abs(dlc[:, 0] - dlc[:, 1]) / ((dlc[:, 0] + dlc[:, 1]) / 2)
    o["mean_share"] = mean / Fs[:, None]
    o["mesh_periodic_peak"] = periodic.max(axis=2) / Fs[:, None]
    o["extra_amplitude"] = extra / Fs[:, None]
    o["harmonics"] = 2.0 * np.abs(Fh) / Fs[:, None, None]
    o["frequencies_rad_per_s"] = nw
    o["n_stops"] = np.full(B, len(Sv))
    return o


def _bound_ms(acc_periodic: np.ndarray, accp: np.ndarray) -> np.ndarray:
    """The mean square without a window: the periodic part's over a cycle plus each part's half
    amplitude squared (B, 2)."""
    S = acc_periodic.shape[-1]
    ms = _dot(acc_periodic * acc_periodic, np.ones(S)) / S
    for k in range(accp.shape[1]):
        ms = ms + 0.5 * np.abs(accp[:, k]) ** 2
    return ms


def _hill(H, K, M, C, G, dk, w_m, ns):
    """``harmonic._parametric`` for every design at once: Q (B, 2P, n) of the harmonics ``ns``."""
    S = dk.shape[-1]
    B, m = len(K), len(ns)
    D = dk[:, :, (ns[:, None] - ns[None, :]) % S]  # (B, 2, 2P, 2P): dk_i[n_a - n_c]
    Z = _dynamic(K, M, C, ns[None, :] * w_m[:, None])
    b = -(H[:, 0, None, :] * G[:, 0, ns][:, :, None] + H[:, 1, None, :] * G[:, 1, ns][:, :, None])  # (B, 2P, n)
    rhs = np.concatenate([b[..., None], np.broadcast_to(H.transpose(0, 2, 1)[:, None], b.shape + (2,))], axis=-1)
    R = np.linalg.solve(Z, rhs)
    y0, W = R[..., 0], R[..., 1:]  # Z^-1 b, Z^-1 U per block
    # U^T Z^-1 U of block a: Sm[b, a, i, j] = h_i . W[:, j]
    Sm = _dot(H[:, None, :, None, :], W.transpose(0, 1, 3, 2)[:, :, None, :, :])  # (B, 2P, 2, 2)
    CS = (D.transpose(0, 2, 1, 3)[..., None] * Sm.transpose(0, 2, 1, 3)[:, None]).reshape(B, 2 * m, 2 * m)
    yH = _dot(y0[:, :, None, :], H[:, None, :, :])  # (B, 2P, 2): h_i . y0_c
    rhs2 = _dot(D.transpose(0, 2, 1, 3), yH.transpose(0, 2, 1)[:, None])  # (B, 2P, 2): sum_c D[i, a, c] yH[c, i]
    z = np.linalg.solve(np.eye(2 * m)[None] + CS, rhs2.reshape(B, 2 * m, 1))[..., 0].reshape(B, m, 2)
    return y0 - (W[..., 0] * z[:, :, None, 0] + W[..., 1] * z[:, :, None, 1])


def _parts(models, T, K, M, C, H, km, cm, Sv):
    """The runouts' and torque harmonics' mesh forces, mesh accelerations and wind-ups (B, K, 2),
    (B, K, 2), (B, K, n_spl) as phasors of e^(i w t) (the phase p - pi/2 of a sin(w t + p)), and
    their frequencies w (B, K)."""
    B = len(models)
    f, g, w, ph = [], [], [], []
    for m, h in zip(models, H):
        fm, gm, wm, pm = [], [], [], []
        for a, om, p in m.runout:
            gg = np.array([-me.km_N_per_m * a for me in m.meshes])
            fm.append(-(h[0] * gg[0] + h[1] * gg[1]))
            gm.append(gg)
            wm.append(om)
            pm.append(p)
        for dof, a, om, p in torque_loads(m)[1]:
            fm.append(a * T[dof].astype(complex))
            gm.append(np.zeros(2))
            wm.append(om)
            pm.append(p)
        f.append(fm)
        g.append(gm)
        w.append(wm)
        ph.append(pm)
    nk = len(w[0])
    if nk == 0:
        return (np.zeros((B, 0, 2), complex), np.zeros((B, 0, 2), complex), np.zeros((B, 0, len(Sv)), complex),
                np.zeros((B, 0)))
    f = np.array(f, complex)
    g, w, ph = np.array(g, float), np.array(w, float), np.array(ph, float)
    Q = np.linalg.solve(_dynamic(K, M, C, w), f[..., None])[..., 0]  # (B, K, n)
    d = _dot(Q[:, :, None, :], H[:, None, :, :])  # (B, K, 2)
    F = g + (km[:, None, :] + 1j * w[:, :, None] * cm[:, None, :]) * d
    acc = -w[:, :, None] * w[:, :, None] * d
    wind = _dot(Q[:, :, None, :], Sv[None, None]) if len(Sv) else np.zeros((B, nk, 0), complex)
    z = np.exp(1j * (ph - np.pi / 2))[:, :, None]
    return F * z, acc * z, wind * z, w

"""Linear harmonic balance of a model: the steady response of the model linearised at its static
solution, in the frequency domain, and the DLC and imbalance it gives.

The nonlinear model's mesh force is F_i = k_i(t) f(delta_i - e_i(t) - r(t)) + c_i d(delta_i)/dt
(``kernel``). At the static deflection delta_s with both halves in drive contact and
delta = delta_s + delta', it is

    F_i = k_i(t) (delta_s,i - e_i(t) - b) + k_m,i delta'_i + c_i d(delta'_i)/dt
          + (k_i(t) - k_m,i) delta'_i - k_i(t) r(t),

and this module keeps everything but the backlash nonlinearity and the spline stops' engaging
and letting go (each stop stays in its static state: open, or engaged with its stiffness), with the parametric product (k_i - k_m,i) delta'_i over the first mesh
harmonics (Hill's method, ``parametric``; 0: none):

* the blocked force g_i(t) = k_i(t) (delta_s,i - e_i(t) - b) minus its mean, periodic in the mesh
  cycle (stiffness variation times the static compression, and the transmission error), acting
  on the structure as -h_i g_i(t), is expanded in its harmonics n w_m. The first ``parametric``
  harmonics (both signs) are solved together, the stiffness variation's Fourier coefficients
  dk_i,p coupling harmonic m into n through dk_i,n-m h_i h_i^T; the higher ones each alone with
  the dynamic stiffness K - (n w)^2 M + i n w C of ``modal.linear_matrices`` (meshes at k_m,
  thrust films at their static thickness). The mesh force harmonic is
  F_i,n = g_i,n + (k_m,i + i n w c_i) h_i . Q_n + sum_m dk_i,n-m h_i . Q_m;
* each runout a sin(w t + p) (common to both meshes, blocked force -k_m,i a) and each torque
  fluctuation (a harmonic torque on its disk) is solved at its own frequency the same way, with its
  phase.

The forcing repeats after L0 mesh cycles (``excitation.common_period``: 850 for the located design,
one gear revolution), the window the integrator analyses. The mesh-periodic part and the runout and
torque parts are summed as time signals over that window, sampled ``samples`` times a mesh cycle:

    F_i(t) = F_mean,i + sum_n F_i,n e^(i n w_m t) + c.c. + sum_k Re(F_i,k e^(i w_k t)),
    DLC_i = max_t F_i(t) / F_static,   LSC_i = max_t 2 F_i / (F_1 + F_2),
    imbalance = |DLC_1 - DLC_2| / mean DLC,   RMS acceleration over the window,

so the peak, the load share and the RMS are those of the superposed response, summed only where
an extreme can be (``harmonic_window``: exact, O(L0) memory; an L0 above ``_MAX_WINDOW_CYCLES``
or an incommensurate forcing falls back to the bound
max F_periodic + sum_k |F_i,k| for the peak and sums of mean squares for the RMS, and leaves the
parts out of the LSC; ``window_cycles`` is None then). The same sum of each spline stop's
wind-up w = theta_g - theta_eg (static plus every part) gives ``stop_reach`` = max_t |w| over the
clearance: a stop open at rest whose reach exceeds 1 engages in the motion, where this linear
balance no longer holds (the nonlinear model's impacts); see the tests.

Validation (``tests/validation/test_harmonic_balance.py``): with the stiffness variation switched
off the model is linear as long as no tooth separates, and this DLC agrees with the time
integration to 1.2e-6 on the located design and its variants (LSC 1.3e-7, RMS acceleration 7e-9
relative); with the stiffness variation on, it is 0.2-0.8 % low on DLC and 1-1.4 % on the RMS
acceleration with the default ``parametric=8`` (at the mean stiffness alone, ``parametric=0``:
0.2-1.6 % and 4-15 %). What is left is the coupling of the stiffness variation with the runout
and torque responses and the rectified mean (the n = 0 block is not solved); adding the first-order
product (k_i(t) - k_m,i) (h_i Q_k(t) - r(t)) of the parts without its own response was tried and
made DLC worse (-0.7 % -> -0.9 % on the located design), so it is left out. It costs one
``build_model`` and about 2.4 ms on one thread: Hill's 416 x 416 system by the Woodbury identity
(``_parametric``: 16 blocks of 26 x 26 and one 32 x 32 system; the dense solve, 37 ms with the old
window sum, is the reference of its test), the other harmonics as one stacked solve, and the
window's sums (17 ms with the former inverse FFT of the whole window). Many designs:
``harmonic_batch`` (the same numbers, about twice as fast a design). It is the response surrogate's
harmonic tier's physics and a check of the integrator, not a replacement of the nonlinear model (no
contact loss, no sub-harmonics, no stop impacts).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..bearing.threads import blas_single
from .excitation import common_period, torque_loads
from .harmonic_window import window_extremes, window_mean_square
from .modal import linear_matrices
from .statics import reduce, used_slots

__all__ = ["HarmonicResponse", "harmonic_response"]

_MAX_WINDOW_CYCLES = 20_000
"""Above this forcing period (mesh cycles) the window is not summed: the bound (module docstring)."""


def window_bins(omegas, w_m: float, L0: int | None, samples: int) -> np.ndarray | None:
    """The window bins w L0 / w_m (integers) of the parts at ``omegas`` (rad/s), or None where
    there is no window: L0 None (incommensurate or above ``_MAX_WINDOW_CYCLES``) or a part off
    the window's harmonics or at or above its Nyquist bin."""
    if L0 is None:
        return None
    N = L0 * samples
    q = [w * L0 / w_m for w in omegas]
    if not all(abs(b - round(b)) < 1e-6 and 0 < round(b) < N // 2 for b in q):
        return None
    return np.array([int(round(b)) for b in q], np.int64)


@dataclass(frozen=True)
class HarmonicResponse:
    """The linear harmonic-balance estimate of one model (see the module docstring).

    ``dlc`` (2,): peak mesh force over F_static per half; ``imbalance``: |DLC_1 - DLC_2| / mean;
    ``lsc`` (2,): peak of 2 F_i / (F_1 + F_2) over the window; ``rms_acceleration_m_per_s2`` (2,):
    RMS of d2(delta_i)/dt2 (every harmonic);
    ``mean_share`` (2,): mean mesh force over F_static; ``mesh_periodic_peak`` (2,): the mesh-cycle
    part's peak over F_static; ``extra_amplitude`` (2,): the runout and torque harmonics' summed
    amplitudes over F_static; ``harmonics`` (2, n): |F_i,n| / F_static of the mesh harmonics
    1 .. n; ``frequencies_rad_per_s``: n w_m; ``stop_reach`` (n_stops,): peak |wind-up| over each
    spline stop's clearance (> 1 for a stop open at rest: it engages in the motion; empty for a
    rigid ring); ``window_cycles``: L0, the mesh cycles the signals were summed over (None: the
    bound, see the module docstring)."""

    dlc: np.ndarray
    imbalance: float
    lsc: np.ndarray
    rms_acceleration_m_per_s2: np.ndarray
    mean_share: np.ndarray
    mesh_periodic_peak: np.ndarray
    extra_amplitude: np.ndarray
    harmonics: np.ndarray
    frequencies_rad_per_s: np.ndarray
    stop_reach: np.ndarray
    window_cycles: int | None


def check_settings(samples: int, parametric: int) -> None:
    """An ``InputError`` naming ``samples`` (an even integer >= 8) or ``parametric`` (an integer
    in [0, samples / 4 - 1]) when either is not allowed."""
    from ..errors import InputError, Problem
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 8 or samples % 2:
        raise InputError(Problem("samples", samples, "must be an even integer >= 8"))
    if isinstance(parametric, bool) or not isinstance(parametric, int) or not 0 <= parametric < samples // 4:
        raise InputError(Problem("parametric", parametric, f"must be an integer in [0, {samples // 4 - 1}] "
                                 f"for {samples} samples"))


def _mesh_force_at(model, H, K, M, C, w: float, f: np.ndarray, blocked: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mesh-force and mesh-acceleration phasors (2,) and the response Q (slots) for the load
    phasor ``f`` at ``w`` (rad/s), blocked force parts added (H: the mesh directions in the solve's
    coordinates)."""
    Q = np.linalg.solve(K - w * w * M + 1j * w * C, f)
    d = H @ Q
    F = np.array([blocked[i] + (me.km_N_per_m + 1j * w * me.c_Ns_per_m) * d[i] for i, me in enumerate(model.meshes)])
    return F, -w * w * d, Q


def _parametric(H, K, M, C, G: np.ndarray, dk: np.ndarray, w_m: float, P: int) -> tuple[np.ndarray, np.ndarray]:
    """Hill's method over the mesh harmonics n = +-1 .. +-P: the responses Q_n (2P, ndof) with the
    parametric coupling sum_m dk_i[n - m] h_i h_i^T Q_m of the stiffness variation (``dk`` (2, S):
    the Fourier coefficients of k_i - k_m,i, index modulo S), forced by the blocked harmonics ``G``
    (2, S). The n = 0 block (the mean deflection the products rectify) is left out: its K is
    singular in the free rotation (and a floating pinion's axial motion), and its effect is of
    second order in the stiffness variation."""
    ns = np.array([n for n in range(-P, P + 1) if n != 0])
    D = dk[:, (ns[:, None] - ns[None, :]) % dk.shape[1]]  # (2, 2P, 2P): dk_i[n_a - n_c]
    # The Hill matrix is block-diagonal, Z_a = K - (n_a w)^2 M + i n_a w C, plus the coupling
    # sum_i D[i, a, c] h_i h_i^T between blocks: Z + U Cc U^T with U = blockdiag(H^T) (2 columns a
    # block) and Cc[(a, i), (c, j)] = delta_ij D[i, a, c]. Solved exactly by the Woodbury identity
    # (Z + U Cc U^T)^-1 = Z^-1 - Z^-1 U (I + Cc U^T Z^-1 U)^-1 Cc U^T Z^-1, which needs only the
    # 2P blocks (26 x 26, three right-hand sides each) and one 4P x 4P system, not the 52P x 52P
    # one (tested against the dense solve).
    w = ns * w_m
    Z = K[None] - (w * w)[:, None, None] * M[None] + 1j * w[:, None, None] * C[None]
    b = -(H[0][None, :] * G[0, ns][:, None] + H[1][None, :] * G[1, ns][:, None])  # (2P, ndof)
    R = np.linalg.solve(Z, np.concatenate([b[:, :, None], np.broadcast_to(H.T, (len(ns),) + H.T.shape)], axis=2))
    y0, W = R[:, :, 0], R[:, :, 1:]  # Z^-1 b, Z^-1 U (per block)
    S = np.einsum("ik,akj->aij", H, W)  # U^T Z^-1 U, block a: (2, 2)
    m = len(ns)
    CS = np.einsum("iac,cik->aick", D, S).reshape(2 * m, 2 * m)
    rhs = np.einsum("iac,ci->ai", D, y0 @ H.T).reshape(2 * m)
    z = np.linalg.solve(np.eye(2 * m) + CS, rhs).reshape(m, 2)
    return ns, y0 - np.einsum("akj,aj->ak", W, z)


@blas_single
def harmonic_response(model, samples: int = 96, parametric: int = 8) -> HarmonicResponse:
    """The linear harmonic balance of ``model`` (a ``build_model`` result), with the mesh cycle
    sampled at ``samples`` phases (harmonics up to samples / 2 - 1 solved); ``parametric``: the
    mesh harmonics (1 .. parametric) solved together with the stiffness variation's parametric
    coupling (Hill's method, ``_parametric``); 0: every harmonic alone at the mean stiffness."""
    from ..arguments import instance
    from ..errors import InputError, Problem
    from .model import Model
    if model is None:
        raise InputError(Problem("model", None, "must be a Model (webgear.build_model(design))"))
    instance(model, Model, "model")
    check_settings(samples, parametric)
    contact = np.atleast_1d(model.static.get("mesh_contact", [1, 1]))
    if np.any(contact != 1):
        from ..errors import SolverError
        raise SolverError(f"the harmonic balance linearises both meshes in drive contact; at rest the halves are "
                          f"{['drive' if c == 1 else 'separated' if c == 0 else 'back' for c in contact]}: "
                          "only the time integration (webgear simulate) models that")
    K, C = linear_matrices(model)
    # a spline stop engaged at rest (a half carrying more than its stop's share of the torque) is
    # in the linearisation: its stiffness joins the ring's
    for sp, e in zip(model.splines, np.atleast_1d(model.static.get("spline_engaged", []))):
        sp.stamp(K, None, int(e))
    for st, e in zip(model.axial_stops, model.static.get("endplay_engaged") or []):  # the same for the end play
        st.stamp(K, None, int(e))
    # the solve's coordinates are the model's slots: a rigid ring's rim DOFs are its web's
    T = reduce(model)[0][:, used_slots(model)]
    K, C = T.T @ K @ T, T.T @ C @ T
    M = T.T @ (np.diag(model.M) if model.M.ndim == 1 else model.M) @ T
    H = np.array([me.h for me in model.meshes]) @ T
    Fs = model.F_static_N
    phi = np.arange(samples) * (2.0 * np.pi / samples)
    blocked, stiff = [], []
    for me in model.meshes:
        d = me.h @ model.q_static
        k = me.stiffness(phi)
        stiff.append(k - me.km_N_per_m)
        blocked.append(k * (d - me.te(phi) - me.half_backlash_m))
    blocked = np.array(blocked)
    mean = blocked.mean(axis=1)
    Gfull = np.fft.fft(blocked - mean[:, None], axis=1) / samples  # index n mod samples
    dk = np.fft.fft(np.array(stiff), axis=1) / samples
    G = Gfull[:, :samples // 2 + 1]
    w_m = model.omega_mesh_rad_per_s
    n_h = samples // 2 - 1  # the Nyquist term of a real signal has no phase: left out
    Fh = np.zeros((2, G.shape[1]), complex)
    Ah = np.zeros((2, G.shape[1]), complex)  # mesh accelerations d2(delta_i)/dt2
    # the spline stops' wind-ups w = theta_g - theta_eg in the solve's coordinates, and their
    # harmonics: a stop that stays open in the linearisation but whose wind-up reaches its
    # clearance in the motion engages there (the balance cannot follow that; see ``stop_reach``)
    S = np.array([T[sp.i] - T[sp.j] for sp in model.splines]).reshape(len(model.splines), T.shape[1])
    Wh = np.zeros((len(S), G.shape[1]), complex)
    hq = {}  # n -> Q_n of the parametric block
    if parametric:
        ns, Q = _parametric(H, K, M, C, Gfull, dk, w_m, parametric)
        hq = {int(n): q for n, q in zip(ns, Q)}
    # every harmonic's response: the parametric block's, the others each alone (one stacked solve)
    Qn = np.zeros((n_h + 1, len(K)), complex)
    for n, q in hq.items():
        if 1 <= n <= n_h:
            Qn[n] = q
    solo = np.array([n for n in range(1, n_h + 1) if n not in hq], int)
    if solo.size:
        w = solo * w_m
        Z = K[None] - (w * w)[:, None, None] * M[None] + 1j * w[:, None, None] * C[None]
        f = -(H[0][None, :] * G[0, solo][:, None] + H[1][None, :] * G[1, solo][:, None])
        Qn[solo] = np.linalg.solve(Z, f[:, :, None])[:, :, 0]
    n_all = np.arange(1, n_h + 1)
    d = Qn[1:] @ H.T  # (n_h, 2): h_i . Q_n
    km = np.array([me.km_N_per_m for me in model.meshes])
    cm = np.array([me.c_Ns_per_m for me in model.meshes])
    Fh[:, 1:n_h + 1] = G[:, 1:n_h + 1] + ((km[None, :] + 1j * (n_all * w_m)[:, None] * cm[None, :]) * d).T
    Ah[:, 1:n_h + 1] = (-((n_all * w_m) ** 2)[:, None] * d).T
    if len(S):
        Wh[:, 1:n_h + 1] = (Qn[1:] @ S.T).T
    # the parametric products dk[n - m] h Q_m of the solved block, in every harmonic
    for m, q in hq.items():
        Fh[:, 1:n_h + 1] += dk[:, (n_all - m) % samples] * (H @ q)[:, None]
    for m, q in hq.items():  # and the mean force they rectify
        mean = mean + np.real(dk[:, (-m) % samples] * (H @ q))
    periodic = mean[:, None] + np.fft.irfft(Fh * samples, n=samples, axis=1)
    acc_periodic = np.fft.irfft(Ah * samples, n=samples, axis=1)
    w_static = np.array([model.q_static[sp.i] - model.q_static[sp.j] for sp in model.splines])
    windup_periodic = w_static[:, None] + np.fft.irfft(Wh * samples, n=samples, axis=1)
    # the runouts a sin(w t + p) and the torque harmonics a sin(w t + p) at their own frequencies:
    # phasors of a e^(i (p - pi/2)) e^(i w t), the real part taken
    parts = []  # (w, mesh force (2,), mesh acceleration (2,), wind-ups (n_spl,)) phasors
    for a, w, p in model.runout:
        g = np.array([-me.km_N_per_m * a for me in model.meshes])
        f = -(H[0] * g[0] + H[1] * g[1])
        F, acc, q = _mesh_force_at(model, H, K, M, C, w, f, g)
        z = np.exp(1j * (p - np.pi / 2))
        parts.append((w, F * z, acc * z, (S @ q) * z))
    for dof, a, w, p in torque_loads(model)[1]:
        f = a * T[dof].astype(complex)
        F, acc, q = _mesh_force_at(model, H, K, M, C, w, f, np.zeros(2))
        z = np.exp(1j * (p - np.pi / 2))
        parts.append((w, F * z, acc * z, (S @ q) * z))
    extra = sum((np.abs(pt[1]) for pt in parts), np.zeros(2))
    L0 = common_period(model, _MAX_WINDOW_CYCLES) if parts else 1
    bins = window_bins([w for w, *_ in parts], w_m, L0, samples)
    window = bins is not None
    if window:
        # the forcing repeats after L0 mesh cycles: sampled over that window (the integrator's),
        # the linear response's peak, load share and RMS are those of the superposed signals;
        # every component is a harmonic of the window's fundamental w_m / L0 (the mesh harmonic n
        # at bin n L0, a part at w at bin w L0 / w_m), summed where an extreme can be (``harmonic_window``)
        P = np.vstack([periodic] + ([windup_periodic] if len(S) else []))
        A = np.array([np.concatenate([pt[1], pt[3]]) for pt in parts], complex).reshape(len(parts), len(P)).T
        peak, lsc, reach_w = window_extremes(P, A, bins, L0, 0.02 * Fs)
        acc = np.array([pt[2] for pt in parts], complex).reshape(len(parts), 2).T
        ms = window_mean_square(Ah[None, :, 1:n_h + 1], acc[None], bins[None], np.array([L0]))[0]
        dlc = peak / Fs
    else:
        # an incommensurate or very long forcing period: the parts' amplitudes add to the peak
        # (an upper bound of the linear superposition) and their mean squares to the RMS
        dlc = periodic.max(axis=1) / Fs + extra / Fs
        ms = np.mean(acc_periodic ** 2, axis=1) + sum((0.5 * np.abs(pt[2]) ** 2 for pt in parts), np.zeros(2))
        # as the integrator: instants where the total mesh force is below 1 % of 2 F_static (the
        # teeth about to separate) have no load share and are skipped; NaN only if every one is
        total = periodic.sum(axis=0)
        shared = total > 0.02 * Fs
        lsc = (np.max(2.0 * periodic[:, shared] / total[shared], axis=1) if shared.any() else np.full(2, np.nan))
        reach_w = np.abs(windup_periodic).max(axis=1) if len(S) else np.zeros(0)
    clear = np.array([sp.clearance_rad for sp in model.splines])
    reach = reach_w / clear if len(S) else np.zeros(0)
    return HarmonicResponse(dlc=dlc, imbalance=float(abs(dlc[0] - dlc[1]) / dlc.mean()), lsc=lsc,
                            rms_acceleration_m_per_s2=np.sqrt(ms), mean_share=mean / Fs,
                            mesh_periodic_peak=periodic.max(axis=1) / Fs, extra_amplitude=extra / Fs,
                            harmonics=2.0 * np.abs(Fh[:, 1:n_h + 1]) / Fs,
                            frequencies_rad_per_s=w_m * np.arange(1, n_h + 1), stop_reach=reach,
                            window_cycles=L0 if window else None)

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
  fluctuation (a harmonic torque on its disk) is solved at its own frequency the same way.

The mesh-periodic part is summed into F_i(t) over one mesh period; the runout and torque
harmonics are incommensurate with it over the analysis window (850 mesh periods with the runouts),
so their amplitudes add to its peak:

    DLC_i ~ (max_t F_i(t) + sum_k |F_i,k|) / F_static,   imbalance = |DLC_1 - DLC_2| / mean DLC.

Validation (``tests/validation/test_harmonic_balance.py``): with the stiffness variation switched
off the model is linear as long as no tooth separates, and this DLC agrees with the time
integration to 2e-4 on the located design and its variants; with the stiffness variation on, it
is 0.2-0.8 % low on DLC and 1-3 % on the RMS acceleration with the default ``parametric=8`` (at
the mean stiffness alone, ``parametric=0``: 0.2-1.6 % and 4-15 %). What is left is the coupling
of the stiffness variation with the runout and torque responses and the rectified mean (the
n = 0 block is not solved). It costs one ``build_model``, one 416 x 416 complex solve and a
few dozen 26 x 26 ones (20 ms; 4 ms with ``parametric=0``): it is a physics feature for the response surrogate and a check of the
integrator, not a replacement of the nonlinear model (no contact loss, no sub-harmonics).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .excitation import torque_loads
from .modal import linear_matrices
from .statics import reduce, used_slots

__all__ = ["HarmonicResponse", "harmonic_response"]


@dataclass(frozen=True)
class HarmonicResponse:
    """The linear harmonic-balance estimate of one model (see the module docstring).

    ``dlc`` (2,): peak mesh force over F_static per half; ``imbalance``: |DLC_1 - DLC_2| / mean;
    ``lsc`` (2,): peak of 2 F_i / (F_1 + F_2) over the mesh cycle (the runouts and torque
    harmonics load both halves alike and are left out of it); ``rms_acceleration_m_per_s2`` (2,):
    RMS of d2(delta_i)/dt2 (every harmonic);
    ``mean_share`` (2,): mean mesh force over F_static; ``mesh_periodic_peak`` (2,): the mesh-cycle
    part's peak over F_static; ``extra_amplitude`` (2,): the runout and torque harmonics' summed
    amplitudes over F_static; ``harmonics`` (2, n): |F_i,n| / F_static of the mesh harmonics
    1 .. n; ``frequencies_rad_per_s``: n w_m."""

    dlc: np.ndarray
    imbalance: float
    lsc: np.ndarray
    rms_acceleration_m_per_s2: np.ndarray
    mean_share: np.ndarray
    mesh_periodic_peak: np.ndarray
    extra_amplitude: np.ndarray
    harmonics: np.ndarray
    frequencies_rad_per_s: np.ndarray


def _mesh_force_at(model, H, K, M, C, w: float, f: np.ndarray, blocked: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mesh-force and mesh-acceleration phasors (2,) for the load phasor ``f`` at ``w`` (rad/s),
    blocked force parts added (H: the mesh directions in the solve's coordinates)."""
    Q = np.linalg.solve(K - w * w * M + 1j * w * C, f)
    d = H @ Q
    F = np.array([blocked[i] + (me.km_N_per_m + 1j * w * me.c_Ns_per_m) * d[i] for i, me in enumerate(model.meshes)])
    return F, -w * w * d


def _parametric(H, K, M, C, G: np.ndarray, dk: np.ndarray, w_m: float, P: int) -> tuple[np.ndarray, np.ndarray]:
    """Hill's method over the mesh harmonics n = +-1 .. +-P: the responses Q_n (2P, ndof) with the
    parametric coupling sum_m dk_i[n - m] h_i h_i^T Q_m of the stiffness variation (``dk`` (2, S):
    the Fourier coefficients of k_i - k_m,i, index modulo S), forced by the blocked harmonics ``G``
    (2, S). The n = 0 block (the mean deflection the products rectify) is left out: its K is
    singular in the free rotation (and a floating pinion's axial motion), and its effect is of
    second order in the stiffness variation."""
    n_dof = len(K)
    ns = [n for n in range(-P, P + 1) if n != 0]
    HH = [np.outer(h, h) for h in H]
    A = np.zeros((len(ns) * n_dof, len(ns) * n_dof), complex)
    b = np.zeros(len(ns) * n_dof, complex)
    for a, n in enumerate(ns):
        w = n * w_m
        r = slice(a * n_dof, (a + 1) * n_dof)
        A[r, r] += K - w * w * M + 1j * w * C
        b[r] = -(H[0] * G[0, n] + H[1] * G[1, n])
        for c, m in enumerate(ns):
            cc = slice(c * n_dof, (c + 1) * n_dof)
            for i in range(2):
                A[r, cc] += dk[i, n - m] * HH[i]
    return np.array(ns), np.linalg.solve(A, b).reshape(len(ns), n_dof)


def harmonic_response(model, samples: int = 96, parametric: int = 8) -> HarmonicResponse:
    """The linear harmonic balance of ``model`` (a ``build_model`` result), with the mesh cycle
    sampled at ``samples`` phases (harmonics up to samples / 2 - 1 solved); ``parametric``: the
    mesh harmonics (1 .. parametric) solved together with the stiffness variation's parametric
    coupling (Hill's method, ``_parametric``); 0: every harmonic alone at the mean stiffness."""
    if samples < 8 or samples % 2:
        raise ValueError(f"samples = {samples}: must be an even number >= 8")
    if not 0 <= parametric < samples // 4:
        raise ValueError(f"parametric = {parametric}: must be in [0, {samples // 4 - 1}] for {samples} samples")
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
        if e != 0:
            for i, j, sign in ((sp.i, sp.i, 1), (sp.j, sp.j, 1), (sp.i, sp.j, -1), (sp.j, sp.i, -1)):
                K[i, j] += sign * sp.k_Nm_per_rad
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
    ms = np.zeros(2)  # mean square of the mesh accelerations
    hq = {}  # n -> (h_1 Q_n, h_2 Q_n) of the parametric block
    if parametric:
        ns, Q = _parametric(H, K, M, C, Gfull, dk, w_m, parametric)
        hq = {int(n): H @ q for n, q in zip(ns, Q)}
    for n in range(1, n_h + 1):
        if n in hq:
            d = hq[n]
            Fh[:, n] = G[:, n] + np.array([(me.km_N_per_m + 1j * n * w_m * me.c_Ns_per_m) * d[i]
                                           for i, me in enumerate(model.meshes)])
            acc = -(n * w_m) ** 2 * d
        else:
            f = -(H[0] * G[0, n] + H[1] * G[1, n])
            Fh[:, n], acc = _mesh_force_at(model, H, K, M, C, n * w_m, f, G[:, n])
        # the parametric products dk[n - m] h Q_m of the solved block, in every harmonic
        for m, d in hq.items():
            Fh[:, n] += dk[:, (n - m) % samples] * d
        ms += 2.0 * np.abs(acc) ** 2  # a harmonic X e^(i n phi) + c.c. has mean square 2 |X|^2
    for m, d in hq.items():  # and the mean force they rectify
        mean = mean + np.real(dk[:, (-m) % samples] * d)
    periodic = mean[:, None] + np.fft.irfft(Fh * samples, n=samples, axis=1)
    extra = np.zeros(2)
    for a, w, _ in model.runout:
        g = np.array([-me.km_N_per_m * a for me in model.meshes])
        f = -(H[0] * g[0] + H[1] * g[1])
        F, acc = _mesh_force_at(model, H, K, M, C, w, f, g)
        extra += np.abs(F)
        ms += 0.5 * np.abs(acc) ** 2  # amplitude |acc|: mean square |acc|^2 / 2
    for dof, a, w, _ in torque_loads(model)[1]:
        f = a * T[dof].astype(complex)
        F, acc = _mesh_force_at(model, H, K, M, C, w, f, np.zeros(2))
        extra += np.abs(F)
        ms += 0.5 * np.abs(acc) ** 2
    peak = periodic.max(axis=1) / Fs
    dlc = peak + extra / Fs
    total = periodic.sum(axis=0)
    lsc = np.max(2.0 * periodic / np.where(total > 0, total, np.nan), axis=1)
    return HarmonicResponse(dlc=dlc, imbalance=float(abs(dlc[0] - dlc[1]) / dlc.mean()), lsc=lsc,
                            rms_acceleration_m_per_s2=np.sqrt(ms), mean_share=mean / Fs,
                            mesh_periodic_peak=peak, extra_amplitude=extra / Fs,
                            harmonics=2.0 * np.abs(Fh[:, 1:n_h + 1]) / Fs,
                            frequencies_rad_per_s=w_m * np.arange(1, n_h + 1))

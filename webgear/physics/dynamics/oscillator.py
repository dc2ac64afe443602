"""The one-degree-of-freedom Kahraman-Singh gear-pair oscillator, run through the same System,
kernel, ETDRK4 step and ``deadzone`` backlash function as the 26-DOF model.

Kahraman & Singh (J. Sound Vib. 142, 1990; 146, 1991), dimensionless, backlash 2 (unit half-gap):

    x'' + 2 zeta x' + k(tau) g(x) = F_m + sum_j F_j (j Omega)^2 cos(j Omega tau),
    k(tau) = 1 - sum_j a_j cos(j Omega tau),  g the unit dead zone.

The linear part L = [[0, 1], [-1, -2 zeta]] holds the mean mesh in contact; the forcing period
2 pi / Omega plays the mesh period. ``ks_frequency_sweep`` continues the steady state in Omega (each point
starts from the last state of the previous one) up and then down, recording the peak-to-peak x
and the motion; jumps between the branches are the softening/hardening jumps of the dead zone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .kernel import ST_STEADY
from .system import System, pack, run_packed


@dataclass(frozen=True)
class KSParameters:
    """The dimensionless parameters of the Kahraman-Singh oscillator: damping ratio ``zeta``, mean force
    ``Fm``, the harmonics' force amplitudes ``F`` and stiffness amplitudes ``a`` (j = 1, 2, ...), and whether
    the backlash's dead zone is on."""

    zeta: float = 0.05
    Fm: float = 0.1
    F: tuple[float, ...] = (0.01, 0.0, 0.0)
    a: tuple[float, ...] = (0.0, 0.0, 0.0)
    backlash: bool = True


def ks_system(p: KSParameters, omega: float, y0=None, steps: int = 64, transient: int = 200,
              window: int = 40, min_transient: int = 20, t0: float = 0.0, lyapunov_periods: int = 0,
              ydir=(0.6, 0.8), lyapunov_align: int = 0) -> System:
    """The oscillator as a kernel ``System``: one mesh of unit stiffness and half-gap, the forcing
    period as the mesh period. With ``lyapunov_periods`` > 0 the kernel's Benettin estimate runs
    after the window over that many forcing periods (norm du^2 + dv^2, the tangent vector started
    along ``ydir``), after ``lyapunov_align`` forcing periods that only align the tangent vector."""
    T = 2 * math.pi / omega
    h = T / steps
    L = np.array([[0.0, 1.0], [-1.0, -2 * p.zeta]])
    ph = np.arange(2 * steps + 1) * (math.pi / steps)
    k = 1.0 - sum(aj * np.cos((j + 1) * ph) for j, aj in enumerate(p.a))
    harm = [(0, Fj * ((j + 1) * omega) ** 2, (j + 1) * omega, math.pi / 2) for j, Fj in enumerate(p.F) if Fj]
    return System(
        n=1, L=L, minv=np.ones(1), f0=np.array([p.Fm + 1.0]), n_steps=steps, h=h, period_s=T,
        meshes=[(np.array([0]), np.array([1.0]), 1.0, 1.0, 0.0)], ktab=k[None, :], etab=np.zeros((1, ph.size)),
        deadzone=p.backlash, harmonic=harm, C_diss=np.array([[2 * p.zeta]]),
        y0=np.array([p.Fm + 1.0, 0.0]) if y0 is None else np.asarray(y0, float), L0=1, p_max=8,
        min_transient=min_transient, max_transient=transient, n_window=window, n_poincare=window,
        d_ref=1.0, v_ref=omega, tol=1e-7, t0=t0, lyapunov=lyapunov_periods > 0,
        lyapunov_periods=max(lyapunov_periods, 1), record=False, lyap_dir=np.asarray(ydir, float) / math.hypot(*ydir),
        w_ref=1.0, lyapunov_align=lyapunov_align)


def response(p: KSParameters, omega: float, y0=None, **kw) -> dict:
    """Steady response at one Omega: peak-to-peak x, status, Poincare samples, end state, and
    (with ``lyapunov_periods``) the largest Lyapunov exponent per unit of tau."""
    return responses(p, omega, [y0], **kw)[0]


def responses(p: KSParameters, omega: float, starts, **kw) -> list[dict]:
    """``response`` from each start state of ``starts`` (None: the static state), one kernel batch:
    coexisting attractors show up as different responses (``webgear sweep --ics`` does this for
    the full model)."""
    ss = [ks_system(p, omega, y0, **kw) for y0 in starts]
    met, poin, _, yend, res = run_packed(pack(ss), max(s.n_poincare for s in ss))
    from .kernel import M_DMAX, M_DMIN
    return [{"omega": omega, "p2p": float(met[b, M_DMAX] - met[b, M_DMIN]), "x_min": float(met[b, M_DMIN]),
             "steady": int(res[b, 0]) == ST_STEADY, "period": int(res[b, 5]) if int(res[b, 0]) == ST_STEADY else 0,
             "transient": int(res[b, 1]), "poincare": poin[b, :, 0], "poincare_v": poin[b, :, 1],
             "lyapunov": float(res[b, 2]) if res[b, 3] >= 1 else math.nan, "y_end": yend[b, :2].copy()}
            for b in range(len(ss))]


def ks_frequency_sweep(p: KSParameters, omegas: np.ndarray, **kw) -> list[dict]:
    """Continuation in Omega (in the given order) from the static state."""
    out = []
    y = None
    for w in omegas:
        r = response(p, float(w), y, **kw)
        y = r["y_end"]
        out.append(r)
    return out


def jumps(omegas: np.ndarray, p2p: np.ndarray, ratio: float = 1.5) -> list[float]:
    """Omega midpoints where the peak-to-peak amplitude changes by more than ``ratio`` (or 1/ratio)
    between neighbouring points of a sweep."""
    r = p2p[1:] / p2p[:-1]
    idx = np.nonzero((r > ratio) | (r < 1 / ratio))[0]
    return [float(0.5 * (omegas[i] + omegas[i + 1])) for i in idx]

"""From an assembled ``Model`` to the ``System`` the integrator runs: slot coordinates, the
linear part L, the step and its stability check, the transient/window plan, the initial state.

Slot coordinates: q = T u (``statics.reduce``), a rigid rim-web joint mapping the rim's DOFs
onto the web's. With M_s, K_s, C_s the slot matrices and phi_s the rigid-body mode, the
acceleration is a = P_a G with P_a = M_s^-1 - phi_s phi_s^T / m_r, m_r = phi_s^T M_s phi_s:
the free rotation's share of every force is taken out, so the state stays M-orthogonal to
the rigid-body mode (the seed's Eq. 10 does the same with relative coordinates).
L = [[0, I], [-P_a K_lin, -P_a C_lin]] with K_lin, C_lin the linearised matrices of ``modal``.

Step: h = T_m / N with N >= ``steps_per_mesh`` and h * w_nl <= ``MAX_PHASE_PER_STEP``, w_nl the
mesh mode's frequency sqrt(k_m / m_eq) (the fastest motion the nonlinear part drives), then
doubled until the ETDRK4 step matrix has spectral radius <= 1 for the nonlinear part's
extreme Jacobians (``etd``): both meshes separated (without their damping when it acts only in
contact), both at their stiffest, the spline stops
(and the axial stops) engaged, and a thrust film at least 10 % thinner than its static thickness (the squeeze
damping grows as h^-3 and is explicit beyond its linearisation); the thinnest film the step
tolerates is found by bisection and enforced by the kernel.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..bearing.threads import blas_single
from ..errors import InputError, Problem, SolverError
from . import dofs
from .etd import etd_matrices, spectral_radius, step_matrix
from .excitation import ForcingPeriod, mesh_tables, model_forcing_period, torque_loads
from .modal import linear_matrices, thrust_linear
from .statics import reduce
from .settings import SolverSettings
from .system import System

if TYPE_CHECKING:
    from .model import Model

MAX_PHASE_PER_STEP = 0.5
"""rad of the mesh mode's period per step (accuracy of the explicit part)."""

PERIOD_N_MAX = 4
"""The steady test looks for motion of period p L0 for p = 1 .. PERIOD_N_MAX (the kernel's p_max;
the Poincare section keeps up to max(window, PERIOD_N_MAX L0) samples, ``SolverSettings.poincare_samples``)."""

TRANSIENT_PERIODS = 3000
TRANSIENT_FORCING_PERIODS = 3
"""The default transient cap (``settings.max_transient_periods = None``) is
max(``TRANSIENT_PERIODS``, 3 L0) mesh periods, so a long forcing period keeps room for its own lag
and confirmation after a start-up transient (a period-1 motion after up to 2 L0 - 10 periods of
transient, a period-2 one after up to L0 - 10)."""

MAX_SERIES_STEPS = 2 ** 19
"""Steps of series kept per item when recording (8 channels: 32 MB, and as much again in the
kernel's ring): a longer window keeps its last whole mesh periods that fit (``System.n_record``)."""

MIN_FILM_MARGIN = 0.1
"""A step must stay stable while a thrust film thins by this fraction of its static thickness (a run
that thins it more stops, status film, and ``solve`` repeats it with 4 times the steps)."""


def linear_part(model: Model) -> dict:
    """The integrator's linear part in slot space, splines open: aliasing matrix ``T``, slot masses ``m``,
    rigid-body mode ``phi`` and its mass ``m_r``, the projector ``Pa`` (inverse mass without the free
    rotation), the reduced ``K`` and ``C``, and the first-order matrix ``L`` (2n x 2n) of y = (u, v)."""
    T, m_slot, phi = reduce(model)
    K, C = linear_matrices(model, spline_engaged=False)
    Ks, Cs = T.T @ K @ T, T.T @ C @ T
    m_r = float(phi @ (m_slot * phi))
    Pa = np.diag(1.0 / m_slot) - np.outer(phi, phi) / m_r
    n = dofs.NDOF
    L = np.zeros((2 * n, 2 * n))
    L[:n, n:] = np.eye(n)
    L[n:, :n] = -Pa @ Ks
    L[n:, n:] = -Pa @ Cs
    return {"T": T, "m": m_slot, "phi": phi, "m_r": m_r, "Pa": Pa, "K": Ks, "C": Cs, "L": L}


def _jacobians(model, lp: dict) -> list[np.ndarray]:
    """Velocity rows of N's Jacobian (n x 2n) at the extreme states of the mesh and spline
    elements: both meshes separated, both at their stiffest, the splines engaged."""
    n = dofs.NDOF
    Pa, T = lp["Pa"], lp["T"]
    sep = np.zeros((n, n))
    sep_c = np.zeros((n, n))   # contact-only mesh damping: separated, N gives L's damping back
    stiff = np.zeros((n, n))
    contact_damping = model.options.mesh_damping == "contact" and model.options.backlash
    for ml in model.meshes:
        hs = T.T @ ml.h
        kt = ml.stiffness(np.linspace(0, 2 * math.pi, 257))
        sep += ml.km_N_per_m * np.outer(hs, hs)
        if contact_damping:
            sep_c += ml.c_Ns_per_m * np.outer(hs, hs)
        stiff -= (kt.max() - ml.km_N_per_m) * np.outer(hs, hs)
    spl = np.zeros((n, n))
    for sp in model.splines:
        e = np.zeros(dofs.NDOF)
        e[sp.i], e[sp.j] = 1.0, -1.0
        es = T.T @ e
        spl -= sp.k_Nm_per_rad * np.outer(es, es)
    for st in model.axial_stops:  # engaged: their stiffness on their DOF
        spl -= T.T @ st.linearised(1)[0] @ T
    out = []
    for Kx, Cx in ((sep, sep_c), (stiff, None), (spl, None), (sep + spl, sep_c)):
        if np.any(Kx):
            J = np.zeros((n, 2 * n))
            J[:, :n] = Pa @ Kx
            if Cx is not None and np.any(Cx):
                J[:, n:] = Pa @ Cx
            out.append(J)
    return out


def _thrust_jacobian(model, lp: dict, film_ratio: float) -> np.ndarray:
    """N's Jacobian when both films are ``film_ratio`` of their static thickness: the squeeze
    damping beyond the linearised one, D ((h_s/h)^3 - 1)."""
    n = dofs.NDOF
    damp = np.zeros((n, n))
    for i, D in thrust_linear(model):
        damp[model.alias[i], model.alias[i]] += D * (film_ratio ** -3 - 1.0)
    J = np.zeros((n, 2 * n))
    J[:, n:] = lp["Pa"] @ damp
    return J


def _stable(mats, J) -> bool:
    return spectral_radius(step_matrix(mats, J)) <= 1.0 + 1e-6


def choose_step(model, lp: dict, steps_min: int) -> tuple[int, tuple, float]:
    """Steps per mesh period, the ETD matrices and the thinnest stable film ratio h/h_s.

    The film ratio is found by bisection on the step matrix with the squeeze-film Jacobian; a
    step that tolerates less than ``MIN_FILM_MARGIN`` of thinning is refined."""
    Tm = model.mesh_period_s
    w_nl = max(math.sqrt(ml.km_N_per_m / ml.m_eq_kg) for ml in model.meshes)
    N = max(steps_min, int(math.ceil(Tm * w_nl / MAX_PHASE_PER_STEP)))
    jac = _jacobians(model, lp)
    for _ in range(6):
        mats = etd_matrices(lp["L"], Tm / N)
        if all(_stable(mats, J) for J in jac):
            film = 0.0
            if model.thrust is not None:
                lo, hi = 0.0, 1.0  # lo: unstable side (ratio), hi: stable
                if not _stable(mats, _thrust_jacobian(model, lp, 0.02)):
                    lo = 0.02
                    for _ in range(30):
                        mid = 0.5 * (lo + hi)
                        lo, hi = (lo, mid) if _stable(mats, _thrust_jacobian(model, lp, mid)) else (mid, hi)
                film = hi
            if film <= 1.0 - MIN_FILM_MARGIN:
                return N, mats, film
        N *= 2
    raise SolverError(_no_step_reason(model, lp, N // 2))


def _no_step_reason(model, lp: dict, n_max: int) -> str:
    """Why no step is stable: a growing mode of the linear part itself (no step can follow a
    steady state that does not exist), named by the operating point, or the step budget."""
    ev = np.linalg.eigvals(lp["L"])
    worst = ev[int(np.argmax(ev.real))]
    op = model.operating
    if worst.real <= 1e-6 * float(np.max(np.abs(ev))):  # round-off of the rigid-body modes is no growth
        return f"no stable step found up to {n_max} steps per mesh period"
    f = abs(worst.imag) / (2 * math.pi)
    f_run = op.speed_rpm / 60.0
    whirl = (f" ({f / f_run:.2f} x the pinion's running speed of {f_run:.4g} Hz: the oil whirl of a lightly "
             "loaded journal bearing)" if f > 0 and 0.3 <= f / f_run <= 0.7 else "")
    return (f"the model is unstable at operating.speed_rpm = {op.speed_rpm:g}, operating.power_kW = {op.power_kW:g}: "
            f"its linear part has a growing mode at {f:.4g} Hz (growth rate {worst.real:.3g} 1/s){whirl}, so there is "
            "no steady response to integrate to; lower the speed or raise the load")


@blas_single
def model_system(model: Model, settings: SolverSettings | None = None, y0: np.ndarray | None = None,
                 lyap_seed: int = 0) -> System:
    """The ``System`` of ``model`` with the solver plan of ``settings`` (default ``SolverSettings()``)."""
    st = settings or SolverSettings()
    lp = linear_part(model)
    n = dofs.NDOF
    N, mats, film = choose_step(model, lp, st.steps_per_mesh)
    Tm = model.mesh_period_s
    h = Tm / N
    T, alias = lp["T"], model.alias
    f0 = model.f0.copy()
    mean, harm = torque_loads(model)
    for d, tq in mean:
        f0[d] += tq
    # every element's kernel block, in the element list's order
    meshes = []
    for ml in model.meshes:
        f0 += ml.km_N_per_m * ml.half_backlash_m * ml.h  # the linear part has k_m (delta - b)
        meshes.append(ml.block(alias))
    ktab, etab = mesh_tables(model, N)
    f0s = T.T @ f0
    rings = [sp.block(alias) for sp in model.ring_springs]
    splines = [sp.block(alias) for sp in model.splines]
    # the kernel's film ratio and explicit damping are relative to the static films h_s
    thrust = [p.block(alias, h_s) for p, h_s in zip(model.thrust_plates, model.static.get("thrust_film_m", []))]
    journals = [j.block(alias) for j in model.journals]
    axial_stops = [e.block(alias) for e in model.axial_stops]
    if y0 is None:
        u0 = np.zeros(n)
        u0[alias] = model.q_static  # aliased DOFs share their value in the static state
        y0 = np.concatenate([u0, np.zeros(n)])
        if st.initial == "linear":
            y0 = linear_periodic_start(model, lp, N, y0)
    forcing = model_forcing_period(model)
    L0 = forcing.mesh_cycles
    if L0 > st.max_common_period:
        raise InputError(period_problem(forcing, st.max_common_period, N))
    win = st.window_periods
    if win is None:
        win = L0 * int(math.ceil(max(st.min_window_periods, st.poincare_samples) / L0))
    n_record = None if win * N <= MAX_SERIES_STEPS else max(1, MAX_SERIES_STEPS // N)
    F_s = model.F_static_N
    k_m = model.meshes[0].km_N_per_m
    d_ref = F_s / k_m
    w_m = model.omega_mesh_rad_per_s
    phi, m_slot = lp["phi"], lp["m"]
    used = np.zeros(n, bool)
    used[alias] = True
    dvec = lyapunov_direction(lp, used, w_m, lyap_seed, slowest=st.lyapunov)
    norm = _tangent_norm(m_slot, w_m, dvec)
    Kskew = 0.5 * (lp["K"] - lp["K"].T)
    Kskew[np.abs(Kskew) < 1e-12 * np.abs(lp["K"]).max()] = 0.0
    lyap_acc = lyapunov_split(st.lyapunov_periods, L0)
    s = System(
        n=n, L=lp["L"], minv=1.0 / m_slot, f0=f0s, n_steps=N, h=h, period_s=Tm, phi=phi, inv_mr=1.0 / lp["m_r"],
        meshes=meshes, ktab=ktab, etab=etab, deadzone=model.options.backlash,
        contact_damping=model.options.mesh_damping == "contact", splines=splines,
        rings=rings, thrust=thrust, harmonic=harm, runout=list(model.runout), ext_mean=[], journals=journals, axial_stops=axial_stops,
        C_diss=lp["C"], K_skew=Kskew,
        y0=y0, lyap_dir=dvec / norm, L0=L0, p_max=PERIOD_N_MAX, min_transient=st.min_transient_periods,
        max_transient=transient_cap(st.max_transient_periods, L0, st.min_transient_periods), n_window=win,
        n_record=n_record, n_poincare=min(st.poincare_samples, win),
        lyapunov=st.lyapunov, lyapunov_periods=lyap_acc, lyapunov_align=st.lyapunov_periods - lyap_acc, record=st.record_series, d_ref=d_ref, v_ref=w_m * d_ref, tol=st.steady_tol,
        f_ref=2 * F_s, w_ref=w_m, film_min=film, mats=mats,
        w_scale=max(abs(w) for w in model.static["ring_windup_rad"]) if rings else 1.0)
    return s


def transient_cap(max_transient_periods: int | None, L0: int, min_transient_periods: int = 0) -> int:
    """Mesh periods after which the steady test gives up: ``max_transient_periods`` as given, or
    for None max(``TRANSIENT_PERIODS``, ``TRANSIENT_FORCING_PERIODS`` L0, min_transient_periods
    + 2 L0) (the last where the test is asked to start late)."""
    if max_transient_periods is not None:
        return max_transient_periods
    return max(TRANSIENT_PERIODS, TRANSIENT_FORCING_PERIODS * L0, min_transient_periods + 2 * L0)


_S_PER_STEP = 1.0e-6
"""About one ETDRK4 step of one item on one core (s; 46 us a mesh period of 48 steps measured,
``docs/dynamics.md``), for the cost a refusal quotes."""


def period_problem(forcing: ForcingPeriod, limit: int, steps: int) -> Problem:
    """The refusal of a forcing period above ``settings.max_common_period``: the tooth counts,
    the period and its parts, the limit, what a run of that period costs and what to do."""
    z1, z2 = forcing.teeth
    L0 = forcing.mesh_cycles
    cost = L0 * steps * _S_PER_STEP    # a steady run: one window and a short transient
    return Problem(f"forcing period (gear_pair.teeth_pinion {z1}, gear_pair.teeth_gear {z2})", L0,
                   f"must be <= settings.max_common_period = {limit} mesh cycles: the forcing repeats after "
                   f"{forcing.text()}, and the steady-state test needs that period (a run of about {cost:.3g} s "
                   f"at {steps} steps per mesh cycle); raise settings.max_common_period to at least {L0}, or "
                   "shorten the period (tooth counts with a common factor, no runout on one member)",
                   "mesh cycles")


def _free_part(lp: dict, used: np.ndarray, dvec: np.ndarray) -> np.ndarray:
    """dvec (u, v) on the used slots, without its component along the free rotation phi."""
    n, phi, m_slot = used.size, lp["phi"], lp["m"]
    out = dvec.copy()
    for part in (slice(0, n), slice(n, 2 * n)):
        v = out[part]
        v[~used] = 0.0
        v -= phi * (phi @ (m_slot * v)) / lp["m_r"]
    return out


def _tangent_norm(m_slot: np.ndarray, w_m: float, dvec: np.ndarray) -> float:
    n = m_slot.size
    return math.sqrt(float(np.sum(m_slot * (w_m ** 2 * dvec[:n] ** 2 + dvec[n:] ** 2))))


LYAP_RANDOM_SHARE = 1e-3
"""Share (in the tangent's norm) of the seeded random direction added to the least-damped mode."""


def lyapunov_direction(lp: dict, used: np.ndarray, w_m: float, seed: int, slowest: bool = True) -> np.ndarray:
    """The Lyapunov tangent vector's starting direction: the least-damped mode of the linear part L (the
    real and imaginary parts of its eigenvector, the free rotation excluded), plus
    ``LYAP_RANDOM_SHARE`` of a random direction drawn from ``seed``, both without the free rotation.
    Benettin's estimate needs its separation along the most unstable Floquet direction; starting
    near the slowest linear mode shortens that alignment from several 1 / (lambda_1 - lambda_2)
    (a random start: 10-25 % of 1000 mesh periods) to the orbit's departure from the linear part.
    ``slowest`` False: the random direction alone (no eigen-decomposition; for a run without the
    estimate)."""
    m_slot = lp["m"]
    rnd = _free_part(lp, used, np.random.default_rng(seed).standard_normal(used.size * 2))
    rnd /= _tangent_norm(m_slot, w_m, rnd)
    if not slowest:
        return rnd
    lam, vec = np.linalg.eig(lp["L"])
    best, rate = None, -np.inf
    for k in np.argsort(-lam.real):
        re, im = _free_part(lp, used, vec[:, k].real), _free_part(lp, used, vec[:, k].imag)
        d = re + im
        full = _tangent_norm(m_slot, w_m, vec[:, k].real + vec[:, k].imag)
        if full > 0 and _tangent_norm(m_slot, w_m, d) > 1e-6 * full:   # not the free rotation nor an unused slot
            best, rate = d, lam[k].real
            break
    if best is None or not np.isfinite(rate):
        return rnd
    return best / _tangent_norm(m_slot, w_m, best) + LYAP_RANDOM_SHARE * rnd


def lyapunov_split(periods: int, L0: int) -> int:
    """The mesh periods of a Lyapunov stretch of ``periods`` that accumulate the estimate; the rest
    come first and only align the tangent vector (renormalised, not counted). The local stretching rate
    follows the phase of the combined forcing (L0 mesh periods), so the estimate accumulates whole
    forcing periods, as many as fit; a stretch shorter than one forcing period accumulates its
    last 90 %."""
    if periods >= L0:
        return periods // L0 * L0
    return periods - periods // 10


def linear_periodic_start(model, lp: dict, N: int, y_static: np.ndarray) -> np.ndarray:
    """Static state plus the steady periodic response of the linear part at t = 0 to the
    first-order excitations: the torque harmonics, the runouts, and per mesh the additive force
    h (k_m (e - e_m) - (k - k_m) F_s / k_m) of the stiffness variation under the static load
    and of the transmission error (harmonics of the 2N-point tables). Starting there leaves the
    slow modes (the floating pinion's axial creep on its squeeze films decays over seconds)
    unexcited by the switch-on of the forcing."""
    n = dofs.NDOF
    L, Pa, T = lp["L"], lp["Pa"], lp["T"]
    I = np.eye(2 * n)
    y = y_static.astype(complex).copy()

    def resp(w: float, force_slot: np.ndarray) -> np.ndarray:
        b = np.zeros(2 * n, complex)
        b[n:] = Pa @ force_slot
        return np.linalg.solve(1j * w * I - L, b)

    _, harm = torque_loads(model)
    out = np.zeros(2 * n)
    for d, amp, w, ph in harm:
        e = np.zeros(n)
        e[model.alias[d]] = 1.0
        out += np.imag(resp(w, e) * amp * np.exp(1j * ph))
    ktab, etab = mesh_tables(model, N)
    if model.runout:  # a separation e_r on both meshes: the force sum_i k_m,i e_r h_i
        f_r = sum(ml.km_N_per_m * (T.T @ ml.h) for ml in model.meshes)
        for amp, w, ph in model.runout:
            out += np.imag(resp(w, f_r) * amp * np.exp(1j * ph))
    for i, ml in enumerate(model.meshes):
        Fs = model.static["mesh_forces_N"][i]
        g = ml.km_N_per_m * (etab[i, :-1] - ml.te_mean_m) - (ktab[i, :-1] - ml.km_N_per_m) * Fs / ml.km_N_per_m
        G = np.fft.rfft(g) / g.size
        hs = T.T @ ml.h
        for j in range(1, G.size - 1):
            if abs(G[j]) > 1e-12 * max(abs(Fs), 1.0):
                out += 2 * np.real(resp(j * model.omega_mesh_rad_per_s, hs) * G[j])
    return np.real(y) + out

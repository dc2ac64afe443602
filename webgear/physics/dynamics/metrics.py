"""From the kernel's raw outputs to a ``Response`` (definitions in ``response``)."""

from __future__ import annotations

import numpy as np

from . import kernel as K
from .classify import N_PEAKS, classify, distinct_points
from .response import Response, Status
from .kernel import ST_DIVERGED, ST_FILM, ST_NOT_STEADY, ST_STEADY

_CH = ("mesh_force_1_N", "mesh_force_2_N", "delta_1_m", "delta_2_m", "acceleration_1_m_per_s2",
       "acceleration_2_m_per_s2", "ring_torque_1_Nm", "ring_torque_2_Nm")


def residual_text(L0: int, tol: float, best: float, best_lag: int, last: float) -> str:
    """What the steady test reached: the smallest residual max |s_k - s_(k - lag)| (in static
    deflections) and its lag, the last one at lag L0, and the tolerance."""
    if not np.isfinite(best):
        return f"the test never compared samples L0 = {L0} mesh periods apart"
    lag = f"{best_lag} L0" if best_lag > 1 else "L0"
    return (f"the smallest residual max|s_k - s_(k - lag)| was {best:.3g} (lag {lag}, L0 = {L0} mesh cycles), the last "
            f"at lag L0 {last:.3g}, against settings.steady_tol = {tol:g}")


def _status(code: int, motion: str, ntr: int, model, film_min: float, residual: str = "") -> tuple[Status, str]:
    """Whether the solve reached a steady state, from the kernel's code alone; what the motion
    is (periodic, chaotic, ...) is ``motion``'s business, never hidden in "ok". ``residual``:
    what the steady test reached (``residual_text``), for a run that never repeated."""
    if code == ST_DIVERGED:
        return Status.DIVERGED, "the state ran away or became non-finite (unstable operating point?)"
    if code == ST_FILM:
        return Status.DIVERGED, (f"a thrust film thinned below {film_min:.3f} of its static thickness, the thinnest the step "
                            "was checked for; "
                            "raise settings.steps_per_mesh or locate the pinion axially")
    if code == ST_NOT_STEADY:
        if motion in ("chaotic", "quasi-periodic"):
            # the solve did its job: such an attractor never repeats, and the window's results
            # are its statistics; the motion field says what it is
            return Status.OK, (f"no repetition of the Poincare samples in {ntr} mesh periods ({residual}): the "
                               f"motion is {motion}; results are those of the last window")
        return Status.NOT_STEADY, (f"Poincare samples did not repeat within {ntr} mesh periods (the transient cap, "
                                   f"settings.max_transient_periods, by default max(3000, 3 L0)): {residual}; a last residual "
                                   "falling towards the tolerance is a slow transient (raise "
                                   "settings.max_transient_periods), one that stays far above it a motion that "
                                   "does not repeat; results are those of the last window")
    return Status.OK, ""


def build_response(models, systems, met, poin, series, yend, res, labels=None) -> Response:
    """The ``Response`` of a batch from the kernel's outputs: per-item metrics, motion labels (classified
    from the Poincare samples and the exponent), series, end states and status; ``labels``: a name
    per item, carried into its JSON (``label``)."""
    B = len(models)
    nan2 = lambda: np.full((B, 2), np.nan)
    r = {k: nan2() for k in ("dlc", "lsc", "mean_mesh_force_N", "max_mesh_force_N", "min_mesh_force_N",
                             "rms_acceleration_m_per_s2", "dte_p2p_m", "contact_loss_fraction",
                             "back_contact_fraction", "spline_engagement_fraction", "ring_torque_max_Nm",
                             "static_ring_windup_rad", "static_mesh_share", "static_pinion_axial_m")}
    scal = {k: np.full(B, np.nan) for k in ("imbalance", "static_mesh_force_N", "thrust_film_min_ratio",
                                            "lyapunov_per_s", "speed_rad_per_s", "operating_power_W")}
    ints = {k: np.zeros(B, int) for k in ("distinct_poincare_points", "motion_period_forcing_periods",
                                          "forcing_period_mesh_cycles", "transient_periods", "window_periods",
                                          "steps_per_mesh", "motion_period_mesh_cycles", "section_samples",
                                          "series_periods")}
    peaks_Hz = np.full((B, N_PEAKS), np.nan)
    ecc_s, ecc_m = np.full((B, 4), np.nan), np.full((B, 4), np.nan)
    pw = {k: np.full(B, np.nan) for k in ("input", "output", "mesh_excitation", "circulatory", "dissipated",
                                          "residual")}
    status, message, motion = [], [], []
    for b, (m, s) in enumerate(zip(models, systems)):
        mt = met[b]
        code = int(res[b, 0])
        ntr = int(res[b, 1])
        Fs = m.F_static_N
        scal["static_mesh_force_N"][b] = Fs
        scal["speed_rad_per_s"][b] = m.operating.speed_rad_per_s
        scal["operating_power_W"][b] = m.operating.power_W
        ints["forcing_period_mesh_cycles"][b] = s.L0
        ints["transient_periods"][b] = ntr
        ints["window_periods"][b] = s.n_window
        ints["series_periods"][b] = s.recorded_periods if s.record else 0
        ints["steps_per_mesh"][b] = s.n_steps
        ecc_s[b] = [m.bearings[j].eccentricity for j in ("p1", "p2", "eg1", "eg2")]
        r["static_ring_windup_rad"][b] = m.static["ring_windup_rad"]
        r["static_mesh_share"][b] = m.static["mesh_share"]
        r["static_pinion_axial_m"][b] = m.static["pinion_axial_m"]
        lyap_done = s.lyapunov and res[b, 3] >= 1
        scal["lyapunov_per_s"][b] = res[b, 2] if lyap_done else np.nan
        d_static = Fs / m.meshes[0].km_N_per_m
        section = poin[b, :, [0, 2]].T
        mo, n_sec, pk = classify(code == ST_STEADY, int(res[b, 5]), s.L0, res[b, 2], m.mesh_period_s, lyap_done,
                                 section, d_static, s.tol)
        peaks_Hz[b] = pk / m.mesh_period_s
        ints["motion_period_mesh_cycles"][b] = n_sec
        ints["section_samples"][b] = int(np.sum(np.all(np.isfinite(section), axis=1)))
        rt = residual_text(s.L0, s.tol, res[b, 6], int(res[b, 7]), res[b, 8]) if res.shape[1] > 8 else ""
        need = s.L0 + max(3, min(s.L0, 10)) - 1    # the lag and the kernel's confirming periods
        if code == ST_NOT_STEADY and s.max_transient < need:
            rt += (f"; the cap of {s.max_transient} mesh periods (settings.max_transient_periods) is shorter than the "
                   f"forcing period and the test's confirming periods, {need}: it could not pass "
                   "(leave the setting at its default, None: max(3000, 3 L0))")
        st, msg = _status(code, mo, ntr, m, s.film_min, rt)
        if code >= ST_DIVERGED:
            mo = "diverged"
        status.append(st)
        message.append(msg)
        motion.append(mo)
        if code >= ST_DIVERGED:
            continue
        ns = mt[K.M_NS]
        r["dlc"][b] = mt[K.M_FMAX + np.arange(2)] / Fs
        r["max_mesh_force_N"][b] = mt[K.M_FMAX + np.arange(2)]
        r["min_mesh_force_N"][b] = mt[K.M_FMIN + np.arange(2)]
        r["mean_mesh_force_N"][b] = mt[K.M_FSUM + np.arange(2)] / ns
        r["lsc"][b] = mt[K.M_LSC + np.arange(2)]
        mean_a = mt[K.M_ASUM + np.arange(2)] / ns
        r["rms_acceleration_m_per_s2"][b] = np.sqrt(np.maximum(mt[K.M_ASQ + np.arange(2)] / ns - mean_a ** 2, 0))
        r["dte_p2p_m"][b] = mt[K.M_DMAX + np.arange(2)] - mt[K.M_DMIN + np.arange(2)]
        r["contact_loss_fraction"][b] = mt[K.M_LOSS + np.arange(2)] / ns
        r["back_contact_fraction"][b] = mt[K.M_BACK + np.arange(2)] / ns
        if s.rings:
            r["spline_engagement_fraction"][b] = mt[K.M_SPL + np.arange(2)] / ns if s.splines else 0.0
            r["ring_torque_max_Nm"][b] = mt[K.M_RT + np.arange(2)]
        dl = r["dlc"][b]
        scal["imbalance"][b] = abs(dl[0] - dl[1]) / np.mean(dl)
        ecc_m[b] = mt[K.M_ECC:K.M_ECC + 4]
        scal["thrust_film_min_ratio"][b] = mt[K.M_FILM] if s.thrust else np.nan
        ph = mt[K.M_PH:K.M_PH + 4] / ns
        p_in_fl = sum(ph[k] for k, hl in enumerate(s.harmonic) if hl[0] == 0)
        p_out_fl = sum(ph[k] for k, hl in enumerate(s.harmonic) if hl[0] != 0)
        pw["input"][b] = m.torque_in_Nm * m.omega_in_rad_per_s + p_in_fl
        pw["output"][b] = m.torque_out_Nm * m.omega_out_rad_per_s - p_out_fl
        pw["mesh_excitation"][b] = mt[K.M_PKIN] / ns
        pw["circulatory"][b] = mt[K.M_PCIRC] / ns
        pw["dissipated"][b] = (mt[K.M_DLIN] + mt[K.M_DSQ]) / ns
        bal = (p_in_fl + p_out_fl + pw["mesh_excitation"][b] + pw["circulatory"][b] - pw["dissipated"][b])
        pw["residual"][b] = bal / pw["dissipated"][b] if pw["dissipated"][b] > 0 else np.nan
        # a periodic motion has exactly its n section points per period; clusters only where
        # nothing repeats (close points of one closed curve would merge into fewer clusters)
        ints["distinct_poincare_points"][b] = n_sec if n_sec > 0 else distinct_points(section, d_static)
        if code == ST_STEADY:
            ints["motion_period_forcing_periods"][b] = int(res[b, 5])
    spectrum, ser_out, step = _series(systems, series)
    return Response(**r, **scal, **ints, eccentricity_static=ecc_s, eccentricity_max=ecc_m, power_W=pw,
                    poincare=poin.copy(), status=status, message=message, motion=motion, labels=list(labels or []),
                    spectrum=spectrum, series=ser_out, final_state=yend.copy(), end_time_s=res[:, 4].copy(),
                    section_peaks_Hz=peaks_Hz, series_step_s=step)


def _series(systems, series: np.ndarray):
    """The window's time series and mesh-force spectrum of every item, each with its own step and
    length. When all items share both: ``t_s`` and ``frequency_Hz`` are one axis for the batch (the
    layout of a single run); otherwise they are (B, n) like the channels, padded with NaN past each
    item's own length (``Response.item_series`` and ``item_spectrum`` trim it)."""
    step = np.array([s.h for s in systems])
    if not all(s.record for s in systems):
        return None, None, step
    B = len(systems)
    lens = [s.recorded_periods * s.n_steps for s in systems]
    uniform = len(set(lens)) == 1 and len({round(s.h, 15) for s in systems}) == 1
    n_max = max(lens)
    nf_max = n_max // 2 + 1
    t = np.full((B, n_max), np.nan)
    ch = {name: np.full((B, n_max), np.nan) for name in _CH}
    f = np.full((B, nf_max), np.nan)
    amp = np.full((B, 2, nf_max), np.nan)
    for b, (s, n) in enumerate(zip(systems, lens)):
        t[b, :n] = np.arange(n) * s.h
        for c, name in enumerate(_CH):
            ch[name][b, :n] = series[b, :n, c]
        F = series[b, :n, 0:2]
        f[b, :n // 2 + 1] = np.fft.rfftfreq(n, s.h)
        amp[b, :, :n // 2 + 1] = (np.abs(np.fft.rfft(F - F.mean(axis=0), axis=0)) * (2.0 / n)).T
    if uniform:
        t, f = t[0], f[0]
    return {"frequency_Hz": f, "amplitude_N": amp}, {"t_s": t, **ch}, step

"""The result record of a (batched) dynamic solve.

Definitions (per half i = 1, 2; plane: the normal plane, forces along the normal line of
action):

* F_i(t) = k_i(t) f(delta_i - e_i(t)) + c_m d(delta_i)/dt, the dynamic mesh force;
* F_static = T_in / (2 r_bp cos beta_b), the nominal normal force of one half;
* DLC_i = max_t F_i / F_static over the analysis window;
* LSC_i = max_t 2 F_i / (F_1 + F_2), over the samples with F_1 + F_2 > 1 % of 2 F_static;
* imbalance = |DLC_1 - DLC_2| / mean(DLC): the seed's "DLC difference between the branches";
* rms_acceleration_i: RMS of d2(delta_i)/dt2, the relative acceleration along mesh line i
  (seed Fig. 11, 13);
* dte_p2p_i: peak-to-peak of delta_i, the dynamic transmission error along the line of action;
* contact_loss_fraction_i / back_contact_fraction_i: share of the window's samples with
  |delta_i - e_i| <= b (teeth apart) / delta_i - e_i < -b (back flank in contact);
* thrust_film_min_ratio: thinnest squeeze film over its static thickness, min h / h_s;
* static_ring_windup: theta_g - theta_eg of each ring at rest, in the model's sign convention
  (rotations about +Z; the gear turns clockwise, so the driven wind-up is negative, where
  ``webgear design show`` gives its magnitude T_ring / k_t);
* static_mesh_share_i: F_i / (F_1 + F_2) at rest (the static solve, errors included), and
  static_pinion_axial_m: the axial positions z_p1, z_p2 of the pinion halves at rest;
* motion: "period-k" (k forcing periods: the motion repeats with lcm(n, L0) mesh periods, n its
  period on the mesh-period Poincare section and L0 the forcing's), "quasi-periodic", "chaotic"
  or "not settled" (``classify``), with its evidence: motion_period_mesh_cycles (n, 0 when not
  periodic), distinct_poincare_points (n for a periodic motion, else clusters of the section
  samples), section_samples (how many), section_peaks_Hz (strongest peaks of the section's
  spectrum, aliased into [0, f_m / 2]) and lyapunov_per_s;
* forcing_period_mesh_cycles: L0, the period of the combined forcing the steady test and the
  window use; window_periods: the analysis window (whole forcing periods by default);
  series_periods: the window's last mesh periods whose series are kept (all of them unless the
  window has more than ``plan.MAX_SERIES_STEPS`` steps; 0 when not recorded);
* SI throughout: static_ring_windup_rad, speed_rad_per_s, operating_power_W; ``to_dict`` (the JSON of
  ``webgear simulate --json``) keeps its documented keys static_ring_windup_deg, speed_rpm and
  power_kW, converted there;
* power_W: input = T_m1 w_in + <T~_in v_in>, output = T_out w_out - <T~_out v_out> (the
  fluctuating torques' work on the elastic motion), mesh_excitation = -<sum_i k_i f_i
  d(delta_i)/dt> (the power the stiffness variation and transmission error feed in through
  the prescribed rotation), circulatory = -<v^T K_skew u> (bearing cross-coupling),
  dissipated = <v^T C v> + squeeze-film excess; residual = (input - output + mesh_excitation +
  circulatory - dissipated) / dissipated.

``status`` per item is a ``Status``, a string enum that says only how the solve ended: "ok" (the
solve found what it looks for: the Poincare samples repeated, or the motion is chaotic or
quasi-periodic, an attractor that never repeats, described by the last window), "not_steady"
(no repetition within ``SolverSettings.max_transient_periods`` and no evidence of a
non-periodic attractor: motion "not settled"; the results are those of the last window),
"diverged" (the state ran away, or a thrust film thinned below what the step was checked for)
and, in a sweep's rows, "failed" (the model of that point could not be built). What the motion
is, is ``motion``'s.

Arrays have the batch as leading axis; ``response[i]`` is item i as a batch of one and
``to_dict()`` gives plain JSON types (NaN as None), a single dict for a batch of one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from enum import StrEnum
from typing import Any

import numpy as np

_PER_ITEM_LISTS = ("status", "message", "motion", "labels")
LARGE_KEYS = ("poincare_delta_m", "spectrum", "series")
"""The keys of ``Response.item_dict`` that hold whole arrays, only with ``series=True``."""


class Status(StrEnum):
    """How a solve ended (see module docstring); compares equal to its string."""

    OK = "ok"
    NOT_STEADY = "not_steady"
    DIVERGED = "diverged"
    FAILED = "failed"


@dataclass
class Response:
    """The full model's answer for a batch: DLC, LSC, imbalance, accelerations, contact loss, motion and
    its evidence, optional series and spectra, and a ``Status`` per item; ``to_dict``/``item_dict`` for
    JSON."""
    dlc: np.ndarray
    lsc: np.ndarray
    imbalance: np.ndarray
    static_mesh_force_N: np.ndarray
    mean_mesh_force_N: np.ndarray
    max_mesh_force_N: np.ndarray
    min_mesh_force_N: np.ndarray
    rms_acceleration_m_per_s2: np.ndarray
    dte_p2p_m: np.ndarray
    contact_loss_fraction: np.ndarray
    back_contact_fraction: np.ndarray
    spline_engagement_fraction: np.ndarray
    ring_torque_max_Nm: np.ndarray
    static_ring_windup_rad: np.ndarray
    static_mesh_share: np.ndarray
    static_pinion_axial_m: np.ndarray
    eccentricity_static: np.ndarray
    eccentricity_max: np.ndarray
    thrust_film_min_ratio: np.ndarray
    lyapunov_per_s: np.ndarray
    distinct_poincare_points: np.ndarray
    motion_period_forcing_periods: np.ndarray
    forcing_period_mesh_cycles: np.ndarray
    transient_periods: np.ndarray
    window_periods: np.ndarray
    steps_per_mesh: np.ndarray
    speed_rad_per_s: np.ndarray
    operating_power_W: np.ndarray
    power_W: dict[str, np.ndarray]
    poincare: np.ndarray
    status: list[Status]
    message: list[str]
    motion: list[str]
    labels: list[str] = field(default_factory=list)
    spectrum: dict[str, np.ndarray] | None = None
    series: dict[str, np.ndarray] | None = None
    final_state: np.ndarray | None = None
    end_time_s: np.ndarray | None = None
    motion_period_mesh_cycles: np.ndarray | None = None
    section_samples: np.ndarray | None = None
    section_peaks_Hz: np.ndarray | None = None
    series_step_s: np.ndarray | None = None
    series_periods: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.status)

    def __getitem__(self, i: int) -> "Response":
        if not -len(self) <= i < len(self):
            raise IndexError(i)
        i = i % len(self)
        out = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name in _PER_ITEM_LISTS:
                out[f.name] = [v[i]] if v else []
            elif isinstance(v, np.ndarray):
                out[f.name] = v[i:i + 1]
            elif isinstance(v, dict):
                out[f.name] = {k: (a[i:i + 1] if isinstance(a, np.ndarray) and a.ndim and a.shape[0] == len(self)
                                   and k not in ("t_s", "frequency_Hz") else a) for k, a in v.items()}
            else:
                out[f.name] = v
        if self.series is not None and self.series["t_s"].ndim == 2:  # per-item layout: back to one axis
            t, ser = self.item_series(i)
            out["series"] = {"t_s": t, **{k: a[None, :] for k, a in ser.items()}}
            fq, amp = self.item_spectrum(i)
            out["spectrum"] = {"frequency_Hz": fq, "amplitude_N": amp[None]}
        return Response(**out)

    def item_series(self, i: int) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Item i's window series: (t_s, {channel: values}), its own step and length."""
        if self.series is None:
            raise ValueError("no series recorded (settings.record_series = False)")
        t = self.series["t_s"]
        if t.ndim == 2:
            t = t[i][np.isfinite(t[i])]
        return t, {k: v[i, :t.size] for k, v in self.series.items() if k != "t_s"}

    def item_spectrum(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """Item i's mesh-force spectrum: (frequency_Hz, amplitude_N of shape (2, n_f))."""
        if self.spectrum is None:
            raise ValueError("no spectrum (settings.record_series = False)")
        f = self.spectrum["frequency_Hz"]
        if f.ndim == 2:
            f = f[i][np.isfinite(f[i])]
        return f, self.spectrum["amplitude_N"][i, :, :f.size]

    @property
    def ok(self) -> np.ndarray:
        """Per item, whether its solve ended ok."""
        return np.array([s == Status.OK for s in self.status])

    def item_dict(self, i: int = 0, series: bool = False) -> dict[str, Any]:
        """Item i as plain JSON types (NaN -> None): a summary of a few kB.

        ``series``: add the large arrays (``LARGE_KEYS``): the window's time series (when
        recorded), the mesh-force spectrum and the Poincare samples ``poincare_delta_m``, which
        make the dict about 1 MB. Left out by default (``webgear simulate --json``, the
        verified designs of a campaign's ``summary.json``); ``simulate --series`` adds them."""
        def val(a):
            a = np.asarray(a)
            if a.ndim == 0:
                x = float(a)
                return x if math.isfinite(x) else None
            return [val(x) for x in a]
        d = {
            "status": str(self.status[i]), "message": self.message[i], "motion": self.motion[i],
            "dlc": val(self.dlc[i]), "lsc": val(self.lsc[i]), "imbalance": val(self.imbalance[i]),
            "static_mesh_force_N": val(self.static_mesh_force_N[i]),
            "mean_mesh_force_N": val(self.mean_mesh_force_N[i]), "max_mesh_force_N": val(self.max_mesh_force_N[i]),
            "min_mesh_force_N": val(self.min_mesh_force_N[i]),
            "rms_acceleration_m_per_s2": val(self.rms_acceleration_m_per_s2[i]),
            "dte_p2p_m": val(self.dte_p2p_m[i]), "contact_loss_fraction": val(self.contact_loss_fraction[i]),
            "back_contact_fraction": val(self.back_contact_fraction[i]),
            "spline_engagement_fraction": val(self.spline_engagement_fraction[i]),
            "ring_torque_max_Nm": val(self.ring_torque_max_Nm[i]),
            "static_ring_windup_deg": val(np.degrees(self.static_ring_windup_rad[i])),
            "static_mesh_share": val(self.static_mesh_share[i]),
            "static_pinion_axial_m": val(self.static_pinion_axial_m[i]),
            "eccentricity_static": val(self.eccentricity_static[i]), "eccentricity_max": val(self.eccentricity_max[i]),
            "thrust_film_min_ratio": val(self.thrust_film_min_ratio[i]),
            "lyapunov_per_s": val(self.lyapunov_per_s[i]),
            "distinct_poincare_points": int(self.distinct_poincare_points[i]),
            "motion_period_forcing_periods": int(self.motion_period_forcing_periods[i]),
            "forcing_period_mesh_cycles": int(self.forcing_period_mesh_cycles[i]),
            "transient_periods": int(self.transient_periods[i]), "window_periods": int(self.window_periods[i]),
            "steps_per_mesh": int(self.steps_per_mesh[i]), "speed_rpm": val(self.speed_rad_per_s[i] * 60.0 / (2.0 * np.pi)),
            "power_kW": val(self.operating_power_W[i] * 1e-3),
            "power_W": {k: val(v[i]) for k, v in self.power_W.items()},
        }
        if self.motion_period_mesh_cycles is not None:
            d["motion_period_mesh_cycles"] = int(self.motion_period_mesh_cycles[i])
            d["section_samples"] = int(self.section_samples[i])
            d["section_peaks_Hz"] = val(self.section_peaks_Hz[i])
        if self.series_periods is not None:
            d["series_periods"] = int(self.series_periods[i])
        if self.labels:
            d["label"] = self.labels[i]
        if not series:
            return d
        d["poincare_delta_m"] = val(self.poincare[i, :, [0, 2]].T)
        if self.spectrum is not None:
            fq, amp = self.item_spectrum(i)
            d["spectrum"] = {"frequency_Hz": val(fq), "amplitude_N": val(amp)}
        if self.series is not None:
            t, ser = self.item_series(i)
            d["series"] = {"t_s": val(t), **{k: val(v) for k, v in ser.items()}}
        return d

    def to_dict(self, series: bool = False) -> dict[str, Any]:
        """One dict for a batch of one, else {"batch": [dict, ...]}."""
        if len(self) == 1:
            return self.item_dict(0, series)
        return {"batch": [self.item_dict(i, series) for i in range(len(self))]}

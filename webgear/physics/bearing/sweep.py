"""Speed sweeps of a journal bearing (the kind of curves of seed Fig. 8).

Two sweeps, both in the global frame (x horizontal, y vertical):

- fixed eccentricity: the dimensionless solution is the same at every speed, so the load
  the bearing carries grows as W ~ N, the stiffness as K ~ N and the damping
  C = (W / (c omega)) C_bar stays constant. Curves at fixed e cannot fall with speed;
- fixed load (equilibrium): e falls as the speed rises, and K and C fall with it; this is
  the behaviour the seed describes for its Fig. 8.
"""

from __future__ import annotations

import math

import numpy as np

from ..design import JournalBearing
from .journal import BearingCoefficients, coefficients_at_eccentricity, journal_coefficients
from .protocol import BearingModel
from .warm import WarmStarts

COLUMNS = ("sweep", "speed_rpm", "eccentricity", "attitude_deg", "load_N",
           "Kxx_N_per_m", "Kxy_N_per_m", "Kyx_N_per_m", "Kyy_N_per_m",
           "Cxx_Ns_per_m", "Cxy_Ns_per_m", "Cyx_Ns_per_m", "Cyy_Ns_per_m")


def _row(kind: str, r: BearingCoefficients) -> dict:
    k, c = r.K_N_per_m, r.C_Ns_per_m
    return {"sweep": kind, "speed_rpm": r.speed_rpm, "eccentricity": r.eccentricity,
            "attitude_deg": math.degrees(r.attitude_rad), "load_N": r.load_N,
            "Kxx_N_per_m": k[0, 0], "Kxy_N_per_m": k[0, 1], "Kyx_N_per_m": k[1, 0], "Kyy_N_per_m": k[1, 1],
            "Cxx_Ns_per_m": c[0, 0], "Cxy_Ns_per_m": c[0, 1], "Cyx_Ns_per_m": c[1, 0], "Cyy_Ns_per_m": c[1, 1]}


def speed_sweep(bearing: JournalBearing, speeds_rpm: np.ndarray, eccentricities: tuple[float, ...] = (0.3, 0.5, 0.7),
                load_N: float | None = None, load_angle_rad: float = 0.0, rotation: int = 1,
                model: BearingModel | None = None) -> list[dict]:
    """Rows (``COLUMNS``) of both sweeps.

    Parameters
    ----------
    bearing : JournalBearing
        The bearing.
    speeds_rpm : array_like
        Journal speeds, rpm.
    eccentricities : tuple of float
        Fixed eccentricity ratios of the first sweep, -.
    load_N : float, optional
        Static load of the equilibrium sweep, N (None: no equilibrium sweep).
    load_angle_rad, rotation, model
        As in ``journal_coefficients``.

    With the default model the sweep owns one ``WarmStarts`` for its points (each equilibrium
    starts from those solved before it): the rows are the same every time the sweep is run.
    """
    warm = WarmStarts() if model is None else None
    rows = []
    for e in eccentricities:
        for n in np.asarray(speeds_rpm, float):
            r = coefficients_at_eccentricity(bearing, float(e), float(n), load_angle_rad, rotation, model, warm)
            rows.append(_row(f"e={e:g}", r))
    if load_N is not None:
        for n in np.asarray(speeds_rpm, float):
            r = journal_coefficients(bearing, load_N, float(n), load_angle_rad, rotation, model, warm)
            rows.append(_row(f"W={load_N:g} N", r))
    return rows

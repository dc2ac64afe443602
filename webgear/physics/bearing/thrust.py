"""Squeeze-film thrust plates (seed Eq. 18-24, Fig. 7).

An annular plate (radii R1 < R2) faces a thrust collar across a film h with no sliding
between them. Axisymmetric squeeze flow (seed Eq. 20) with supply pressure p_in at R1 and
ambient at R2 (Eq. 21) gives (Eq. 22)

    p(r) = 3 mu hdot / h^3 [r^2 - R2^2 - (R1^2 - R2^2) ln(r/R2) / ln(R1/R2)] + p_in ln(r/R2) / ln(R1/R2),

and the film force pushing the surfaces apart (Eq. 23)

    W(h, hdot) = W_s - B(h) hdot,
    W_s  = 2 pi p_in / ln(R1/R2) [(R1^2 - R2^2) / 4 - R1^2 ln(R1/R2) / 2]     (independent of h),
    B(h) = 3 pi mu / (2 h^3) [R2^4 - R1^4 - (R2^2 - R1^2)^2 / ln(R2/R1)]       (> 0).

Signs: W > 0 pushes the surfaces apart; hdot > 0 means the film is thickening, which
sucks the surfaces together (the bracket of Eq. 22 is negative inside the annulus). The
seed's D = dW/d(hdot) is therefore -B: its Eq. 24 damping is negative in this sign
convention, and B is the damping coefficient of an equation of motion.

What the seed's "stiffness" K = dW/dh of Eq. 24 really is: K = 3 B(h) hdot / h. It is
proportional to hdot, so it vanishes at rest: at a fixed supply pressure the film has
no static stiffness at all (W_s does not depend on h, because a pressure-fed annulus
with a fixed supply pressure carries the same pressure profile at any gap). A steady
axial load on a pinion floating between two such films makes it creep at
zdot = F / (B1 + B2); since B grows as h^-3 the gap closes ever more slowly and never
reaches zero in finite time. The dynamics must integrate the nonlinear W(h, hdot) (with h
from the axial displacement, ``thrust_pair_force``), not a linear spring.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ..design import ThrustPlate
from ..errors import InputError, Problem


def _film(h_m: ArrayLike, field: str = "h_m") -> np.ndarray:
    h = np.asarray(h_m, float)
    bad = ~np.isfinite(h) | (h <= 0.0)
    if np.any(bad):
        raise InputError(Problem(field, float(np.ravel(h)[np.flatnonzero(np.ravel(bad))[0]]),
                                 "film thickness must be finite and > 0 (the plate touches its collar)", "m"))
    return h


def _viscosity(mu: float) -> float:
    if not (np.isfinite(mu) and mu > 0):
        raise InputError(Problem("viscosity_Pa_s", mu, "must be finite and > 0", "Pa s"))
    return float(mu)


def supply_force(plate: ThrustPlate) -> float:
    """W_s, the film force of the supply pressure alone, N (seed Eq. 23, second term)."""
    r1, r2 = plate.inner_radius_m, plate.outer_radius_m
    lg = math.log(r1 / r2)
    return 2.0 * math.pi * plate.supply_pressure_Pa / lg * ((r1 * r1 - r2 * r2) / 4.0 - 0.5 * r1 * r1 * lg)


def squeeze_film_damping(plate: ThrustPlate, viscosity_Pa_s: float, h_m: ArrayLike) -> np.ndarray | float:
    """B(h) = -dW/d(hdot), N s/m (> 0), for film thickness ``h_m`` in m (vectorised)."""
    h = _film(h_m)
    mu = _viscosity(viscosity_Pa_s)
    r1, r2 = plate.inner_radius_m, plate.outer_radius_m
    geom = r2 ** 4 - r1 ** 4 - (r2 * r2 - r1 * r1) ** 2 / math.log(r2 / r1)
    out = 1.5 * math.pi * mu * geom / h ** 3
    return float(out) if out.ndim == 0 else out


def squeeze_film_force(plate: ThrustPlate, viscosity_Pa_s: float, h_m: ArrayLike,
                       hdot_m_per_s: ArrayLike) -> np.ndarray | float:
    """W(h, hdot) = W_s - B(h) hdot, N: the force pushing plate and collar apart.

    Parameters
    ----------
    plate : ThrustPlate
        Radii and supply pressure.
    viscosity_Pa_s : float
        Oil viscosity, Pa s (the design uses the journal bearings' oil).
    h_m : array_like
        Film thickness, m (> 0).
    hdot_m_per_s : array_like
        dh/dt, m/s; positive when the film thickens. Broadcasts against ``h_m``.
    """
    hdot = np.asarray(hdot_m_per_s, float)
    if not np.all(np.isfinite(hdot)):
        raise InputError(Problem("hdot_m_per_s", hdot_m_per_s, "must be finite", "m/s"))
    out = supply_force(plate) - np.asarray(squeeze_film_damping(plate, viscosity_Pa_s, h_m)) * hdot
    return float(out) if np.ndim(out) == 0 else out


def squeeze_film_pressure(plate: ThrustPlate, viscosity_Pa_s: float, h_m: float, hdot_m_per_s: float,
                          r_m: ArrayLike) -> np.ndarray:
    """p(r) of seed Eq. 22, Pa, at radii ``r_m`` in [R1, R2] (m)."""
    h = float(_film(h_m))
    mu = _viscosity(viscosity_Pa_s)
    r1, r2 = plate.inner_radius_m, plate.outer_radius_m
    r = np.asarray(r_m, float)
    if np.any((r < r1 * (1 - 1e-12)) | (r > r2 * (1 + 1e-12))):
        raise InputError(Problem("r_m", r_m, f"must lie in [R1, R2] = [{r1}, {r2}]", "m"))
    frac = np.log(r / r2) / math.log(r1 / r2)
    return 3.0 * mu * hdot_m_per_s / h ** 3 * (r * r - r2 * r2 - (r1 * r1 - r2 * r2) * frac) \
        + plate.supply_pressure_Pa * frac


def seed_stiffness(plate: ThrustPlate, viscosity_Pa_s: float, h_m: ArrayLike,
                   hdot_m_per_s: ArrayLike) -> np.ndarray | float:
    """The seed's K = dW/dh (Eq. 24) = 3 B(h) hdot / h, N/m: zero at rest (see module doc)."""
    h = _film(h_m)
    out = 3.0 * np.asarray(squeeze_film_damping(plate, viscosity_Pa_s, h)) * np.asarray(hdot_m_per_s, float) / h
    return float(out) if np.ndim(out) == 0 else out


def thrust_pair_force(plate: ThrustPlate, viscosity_Pa_s: float, z_m: ArrayLike,
                      zdot_m_per_s: ArrayLike) -> np.ndarray | float:
    """Net axial force, N, on a shaft floating between two identical plates.

    The shaft sits at axial displacement ``z_m`` (m, + toward the +z plate) from the
    centred position with film ``plate.film_m`` on both sides: the +z film is
    h+ = h0 - z and pushes toward -z, the -z film is h- = h0 + z and pushes toward +z.
    The supply forces cancel; what is left is -(B(h+) + B(h-)) zdot.
    """
    z = np.asarray(z_m, float)
    zdot = np.asarray(zdot_m_per_s, float)
    h0 = plate.film_m
    plus = squeeze_film_force(plate, viscosity_Pa_s, _film(h0 - z, "z_m (h = film_m - z)"), -zdot)
    minus = squeeze_film_force(plate, viscosity_Pa_s, _film(h0 + z, "z_m (h = film_m + z)"), zdot)
    out = np.asarray(minus) - np.asarray(plus)
    return float(out) if out.ndim == 0 else out


AMBIENT_PA = 1.0e5
"""Ambient pressure: a film's gauge pressure cannot fall below -AMBIENT_PA (it cavitates)."""
MAX_MEAN_FILM_PRESSURE_PA = 1.0e8
"""Above about 100 MPa an oil's viscosity rises many-fold with pressure (Barus), which the
isoviscous squeeze-film model of seed Eq. 20-24 leaves out."""


def hdot_range(plate: ThrustPlate, viscosity_Pa_s: float, h_m: float) -> tuple[float, float]:
    """The film speeds dh/dt (m/s) the squeeze-film model holds for at film ``h_m``: a mean
    film pressure W / (pi (R2^2 - R1^2)) from -AMBIENT_PA (a separating film cavitates there:
    the formula's suction is not there to be had) to MAX_MEAN_FILM_PRESSURE_PA (closing)."""
    area = math.pi * (plate.outer_radius_m ** 2 - plate.inner_radius_m ** 2)
    b = float(squeeze_film_damping(plate, viscosity_Pa_s, h_m))
    ws = supply_force(plate)
    return (ws - MAX_MEAN_FILM_PRESSURE_PA * area) / b, (ws + AMBIENT_PA * area) / b

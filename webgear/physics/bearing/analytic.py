"""Closed-form journal-bearing limits, in Lund's load frame (x along the load, y 90 degrees
ahead in the direction of rotation; K c / W, C c omega / W, S = mu N L D (R/c)^2 / W).

They are references for the finite-difference solver and starting points for its
equilibrium search; they are not used in its results. ``ShortBearing`` puts the short-bearing
closed form behind the ``BearingModel`` protocol (the dynamics' fast "short" option and the
data pipeline's cheap evaluator ``bearing.ocvirk``).

- Short bearing (Ocvirk), L/D -> 0, pi-film: Friswell, Penny, Garvey & Lees, *Dynamics of
  Rotating Machines*, Cambridge University Press, 2010, sec. 5.5.
- Long bearing (Sommerfeld), L/D -> infinity, half-Sommerfeld (Gumbel) film.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError, Problem
from .protocol import DimensionlessCoefficients


def ocvirk(eccentricity: ArrayLike, ld: ArrayLike = 1.0) -> DimensionlessCoefficients:
    """Short-bearing (Ocvirk) solution: S, attitude and the 8 coefficients.

    Parameters
    ----------
    eccentricity : array_like
        Eccentricity ratio e/c in (0, 1), -.
    ld : array_like
        L/D, -; enters only S (S = (D/L)^2 (1-e^2)^2 / (pi e sqrt(16 e^2 + pi^2 (1-e^2)))).
    """
    e, ld = np.broadcast_arrays(np.asarray(eccentricity, float), np.asarray(ld, float))
    pi2 = math.pi ** 2
    e2 = e * e
    s = np.sqrt(1.0 - e2)
    a = pi2 * (1.0 - e2) + 16.0 * e2
    h0 = a ** -1.5
    k = np.empty(e.shape + (2, 2))
    c = np.empty(e.shape + (2, 2))
    # Friswell's (u, v) are (y, -x) of Lund's frame: Kxx = a_vv, Kxy = -a_vu, Kyx = -a_uv,
    # Kyy = a_uu, Cxy = Cyx = -b_uv (checked against the finite-difference solver at L/D = 0.02,
    # and against the sign pattern of Lund & Thomsen's finite-length table).
    k[..., 0, 0] = h0 * 4.0 * (pi2 * (1.0 + 2.0 * e2) + 32.0 * e2 * (1.0 + e2) / (1.0 - e2))
    k[..., 0, 1] = h0 * math.pi * (pi2 * (1.0 - e2) * (1.0 + 2.0 * e2) + 32.0 * e2 * (1.0 + e2)) / (e * s)
    k[..., 1, 0] = -h0 * math.pi * (pi2 * (1.0 - e2) ** 2 - 16.0 * e2 * e2) / (e * s)
    k[..., 1, 1] = h0 * 4.0 * (pi2 * (2.0 - e2) + 16.0 * e2)
    c[..., 0, 0] = h0 * 2.0 * math.pi * (pi2 * (1.0 - e2) ** 2 + 48.0 * e2) / (e * s)
    c[..., 0, 1] = c[..., 1, 0] = h0 * 8.0 * (pi2 * (1.0 + 2.0 * e2) - 16.0 * e2)
    c[..., 1, 1] = h0 * 2.0 * math.pi * s * (pi2 * (1.0 + 2.0 * e2) - 16.0 * e2) / e
    somm = (1.0 - e2) ** 2 / (math.pi * e * np.sqrt(a) * ld ** 2)
    att = np.arctan2(math.pi * s, 4.0 * e)
    return DimensionlessCoefficients(ld, e, somm, att, k, c, "reynolds")


class ShortBearing:
    """Ocvirk's short-bearing closed form (``ocvirk``) as a ``BearingModel``.

    Exact for its own assumptions (L/D -> 0, pi film), so it is a fast approximation of a
    finite bearing: the coefficients do not depend on L/D and both cavitation models return the
    same pi-film solution (labelled with the model asked for).
    """

    name = "ocvirk-short"
    eccentricity_range = (1e-3, 0.99)

    def dimensionless(self, ld: ArrayLike, eccentricity: ArrayLike,
                      cavitation: str = "reynolds") -> DimensionlessCoefficients:
        """S, attitude and the 8 coefficients at L/D ``ld`` (> 0) and e ``eccentricity`` in (0, 1)."""
        if cavitation not in ("reynolds", "gumbel"):
            raise InputError(Problem("cavitation", cavitation, "must be 'reynolds' or 'gumbel'"))
        ld, e = np.broadcast_arrays(np.asarray(ld, dtype=float), np.asarray(eccentricity, dtype=float))
        if not np.all((e > 0) & (e < 1)):
            raise InputError(Problem("eccentricity", float(e[~((e > 0) & (e < 1))].flat[0]), "must be in (0, 1)"))
        if not np.all(ld > 0):
            raise InputError(Problem("ld", float(ld[~(ld > 0)].flat[0]), "must be > 0"))
        return replace(ocvirk(e, ld), cavitation=cavitation)


def half_sommerfeld_long(eccentricity: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Infinitely long bearing, Gumbel film: (S, attitude_rad).

    S = (2 + e^2)(1 - e^2) / (6 pi e sqrt(pi^2 - e^2 (pi^2 - 4))), tan(phi) = pi sqrt(1-e^2) / (2 e).
    S here uses the bearing's own L, so it is finite as L/D -> infinity.
    """
    e = np.asarray(eccentricity, float)
    e2 = e * e
    pi2 = math.pi ** 2
    somm = (2.0 + e2) * (1.0 - e2) / (6.0 * math.pi * e * np.sqrt(pi2 - e2 * (pi2 - 4.0)))
    att = np.arctan2(math.pi * np.sqrt(1.0 - e2), 2.0 * e)
    return somm, att


def concentric_short(ld: float) -> tuple[float, float]:
    """Short (Ocvirk, pi-film) bearing at e -> 0: (Kf_xy, Cf_xx) = (pi (L/D)^2, 2 pi (L/D)^2).

    Film-scaled, Kf = K c / (mu omega R L (R/c)^2) and Cf = C c / (mu R L (R/c)^2)
    (``webgear.physics.bearing.light``): from ``ocvirk`` as e -> 0, S -> 1 / (pi^2 e (L/D)^2),
    K_xy c/W -> 1/e, C_xx c omega/W = C_yy c omega/W -> 2/e, and Kf = (K c/W) / (pi S).
    Dimensional: K_xy = -K_yx = pi mu omega R L^3 / (4 c^3), C_xx = C_yy = pi mu R L^3 / (2 c^3)
    (K_xy = omega C_xx / 2: half-frequency whirl); K_xx, K_yy, C_xy vanish like e.
    """
    return math.pi * ld ** 2, 2.0 * math.pi * ld ** 2


def concentric_long() -> tuple[float, float]:
    """Long half-Sommerfeld (Gumbel) bearing at e -> 0, film-scaled as ``concentric_short``:
    (Kf_xy, Cf_xx) = (3 pi, 6 pi).

    With h = c - X cos t - Y sin t (journal displaced by X, moving at X') the long-bearing
    Reynolds equation (h^3 p_t)_t = 6 mu R^2 (omega h_t + 2 h_dot) gives, to first order, the
    wedge pressure p = -6 mu omega (R/c)^2 (X/c) sin t (positive on half the circle) and the
    squeeze pressure 12 mu (R/c)^2 X' cos t / c. Integrated over the positive half with R L dt
    (int sin^2 = int cos^2 = pi/2, int sin cos = 0):
    |F| = 3 pi mu omega R L (R/c)^2 X / c, perpendicular to the displacement, and the damping
    6 pi mu R L (R/c)^2 / c in every direction. Consistent with ``half_sommerfeld_long``:
    1 / (pi S) -> 3 pi e.
    """
    return 3.0 * math.pi, 6.0 * math.pi

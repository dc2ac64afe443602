"""Light and zero loads on a journal bearing: eccentricities below a model's search range.

As W -> 0 the journal moves to the centre: S ~ 1/e (S e tends to a constant with an O(e^2)
correction), and the coefficients made dimensionless by the load, K c/W and C c omega/W,
diverge like 1/e. The dimensional coefficients do not: scaled by the film instead of the load,

    Kf = K c / (mu omega R L (R/c)^2) = (K c/W) / (pi S),
    Cf = C c / (mu R L (R/c)^2)       = (C c omega/W) / (pi S)

(because W = mu omega R L (R/c)^2 / (pi S)), they are smooth in e with finite limits at e = 0:
the direct stiffness and the cross damping vanish like e, the cross stiffness and the direct
damping tend to constants (short bearing: Kf_xy = pi (L/D)^2, Cf_xx = 2 pi (L/D)^2; long
half-Sommerfeld bearing: 3 pi and 6 pi; ``analytic.concentric_short`` / ``concentric_long``).

- 0 < W, S above the model's range (e < e_lo): the model is solved at the e the load gives,
  down to ``E_FLOOR``; the finite-difference solver is accurate there (its film-scaled
  coefficients at e = 1e-3 ... 1e-8 differ by O(e), tests/validation/test_bearing_light.py).
- e below ``E_FLOOR``: the eccentricity follows from S e = const (relative error O(E_FLOOR^2))
  and the coefficients are the model's at ``E_FLOOR``; their error against the true tiny e is
  |dKf/de| E_FLOOR, at most about 3e-7 of the cross stiffness (Ocvirk: (4/pi) e).
- W = 0: the journal is concentric (e = 0). A plain concentric bearing is rotationally
  symmetric, so its coefficients commute with rotations (K = a I + b J); the limit of a
  vanishing load along one direction is nearly that (exactly for the pi film, 0.3 % apart for
  the Swift-Stieber film at L/D 0.5), and the rotation-invariant part is taken: the average
  over the direction of the vanishing load. A grooved bearing has no such limit: its grooves
  are placed relative to a load line that a zero load does not have.
"""

from __future__ import annotations

import numpy as np

from .equilibrium import LightLoad, scalar_coefficients, sommerfeld_slope, solve_sommerfeld
from .protocol import BearingModel, DimensionlessCoefficients

E_FLOOR = 1e-7
"""Smallest eccentricity the model is asked for; below it the coefficients are taken there."""


def film_scaled(dc: DimensionlessCoefficients) -> tuple[np.ndarray, np.ndarray]:
    """(Kf, Cf) of a scalar solution: K c/(mu omega R L (R/c)^2) and C c/(mu R L (R/c)^2), -."""
    f = 1.0 / (np.pi * float(dc.sommerfeld))
    return np.asarray(dc.K, float).reshape(2, 2) * f, np.asarray(dc.C, float).reshape(2, 2) * f


def light_equilibrium(model: BearingModel, ld: float, sommerfeld: float, cavitation: str,
                      light: LightLoad) -> tuple[DimensionlessCoefficients, float]:
    """Equilibrium of a load lighter than the model's range (``light``: the refusal, with the
    lightest point solved). Returns (the model's solution, eccentricity of the journal): at the
    true e when e >= ``E_FLOOR`` (then the two agree), else the solution at ``E_FLOOR`` and
    e = E_FLOOR S(E_FLOOR) / S (see the module docstring)."""
    e_b, s_b = float(light.eccentricity), float(light.sommerfeld)

    def evaluate(e: float):
        dc = scalar_coefficients(model.dimensionless(ld, e, cavitation))
        return float(dc.sommerfeld), sommerfeld_slope(dc), dc

    guess = e_b * s_b / sommerfeld  # S e = const + O(e^2): within ~e_b^2 of the root
    if guess > E_FLOOR:
        try:
            e, dc = solve_sommerfeld(evaluate, sommerfeld, E_FLOOR, e_b, min(guess, e_b), rtol=1e-9)
            return dc, e
        except LightLoad:
            pass
    floor = scalar_coefficients(model.dimensionless(ld, E_FLOOR, cavitation))
    return floor, E_FLOOR * float(floor.sommerfeld) / sommerfeld


def concentric(model: BearingModel, ld: float, cavitation: str
               ) -> tuple[np.ndarray, np.ndarray, DimensionlessCoefficients]:
    """Film-scaled (Kf, Cf) of the concentric plain bearing (rotation-invariant part of the
    e -> 0 limit, module docstring) and the model's solution at ``E_FLOOR`` they come from."""
    dc = scalar_coefficients(model.dimensionless(ld, E_FLOOR, cavitation))
    return (*(_isotropic(m) for m in film_scaled(dc)), dc)


def _isotropic(m: np.ndarray) -> np.ndarray:
    """a I + b J with a, b the mean of m over all rotations R(t) m R(t)^T."""
    a, b = 0.5 * (m[0, 0] + m[1, 1]), 0.5 * (m[0, 1] - m[1, 0])
    return np.array([[a, b], [-b, a]])

"""Static equilibrium of a journal bearing from any ``BearingModel``.

Given the Sommerfeld number S = mu N L D (R/c)^2 / W of the operating point, find the
eccentricity ratio e with S_model(L/D, e) = S. S falls monotonically with e (from
infinity at e -> 0 to 0 at e -> 1), so a bracketed root of ln S(e) - ln S_target always
exists inside the model's range when the load can be carried there.

The search is Newton's method on ln S with the slope taken from the model's own
stiffness, safeguarded by bisection of the bracket. Along the equilibrium locus the load
frame keeps F_y = 0, so dq_y = r dq_x with r = -K_yx / K_yy, and

    d ln S / d e = -(K_xx + r K_xy) / (cos(phi) + r sin(phi))

(K = K c / W in the load frame, phi the attitude angle). This is exact for the
Reynolds model; for a surrogate the slope is only a good guess and the bisection
guarantees convergence anyway. Only ``dimensionless`` is called, so every model works.
"""

from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np

from ..errors import InputError, Problem, SolverError
from .analytic import ocvirk
from .protocol import BearingModel, DimensionlessCoefficients

DEFAULT_RANGE = (1e-3, 0.99)


class LightLoad(InputError):
    """The load is lighter than the model's eccentricity range reaches (S > S(e_lo)).

    Not a wrong input: ``webgear.physics.bearing.light`` solves such loads below the range. The
    attributes are the lightest point the search evaluated, the start of that solve:
    ``eccentricity`` (-) and its ``sommerfeld`` (-)."""

    def __init__(self, problem: Problem, eccentricity: float, sommerfeld: float):
        super().__init__(problem)
        self.eccentricity, self.sommerfeld = eccentricity, sommerfeld


def scalar_coefficients(dc: DimensionlessCoefficients) -> DimensionlessCoefficients:
    """One point of a (possibly batched) result: scalars and 2 x 2 matrices."""
    return DimensionlessCoefficients(
        ld=np.asarray(dc.ld).reshape(-1)[0], eccentricity=np.asarray(dc.eccentricity).reshape(-1)[0],
        sommerfeld=np.asarray(dc.sommerfeld).reshape(-1)[0], attitude_rad=np.asarray(dc.attitude_rad).reshape(-1)[0],
        K=np.asarray(dc.K).reshape(2, 2), C=np.asarray(dc.C).reshape(2, 2), cavitation=dc.cavitation, std=dc.std,
        from_solver=None if dc.from_solver is None else np.asarray(dc.from_solver).reshape(-1)[0])


def sommerfeld_slope(dc: DimensionlessCoefficients) -> float:
    """The slope of the Sommerfeld number with the eccentricity ratio that the equilibrium search's
    Newton steps use, estimated from the dimensionless stiffness at the point (NaN where undefined)."""
    k = np.asarray(dc.K).reshape(2, 2)
    phi = float(dc.attitude_rad)
    r = -k[1, 0] / k[1, 1] if abs(k[1, 1]) > 1e-9 else 0.0
    den = math.cos(phi) + r * math.sin(phi)
    return -(k[0, 0] + r * k[0, 1]) / den if abs(den) > 1e-9 else float("nan")


def initial_guess(ld: float, sommerfeld: float, lo: float, hi: float) -> float:
    """Eccentricity from Ocvirk's S times a rough finite-length factor (a start only:
    ln(S / S_Ocvirk) ~ 0.27 (L/D)^1.5 - 0.74 (L/D)^0.55 ln(1 - e), fitted to the solver to ~20 %)."""
    grid = np.linspace(lo, hi, 400)
    s = ocvirk(grid, ld).sommerfeld * np.exp(0.27 * ld ** 1.5 - 0.74 * ld ** 0.55 * np.log1p(-grid))
    i = int(np.clip(np.searchsorted(-s, -sommerfeld), 1, grid.size - 1))
    return float(np.clip(grid[i], lo + 1e-3, hi - 1e-3))


def solve_sommerfeld(evaluate: Callable[[float], tuple[float, float, Any]], sommerfeld: float, lo: float,
                     hi: float, guess: float, rtol: float = 1e-8, max_iter: int = 60,
                     accept: bool = False) -> tuple[float, Any]:
    """Root of ln S(e) = ln ``sommerfeld`` on [lo, hi]; ``evaluate(e)`` -> (S, dlnS/de, payload).

    Newton steps on ln S, replaced by bisection of the current bracket whenever a step
    leaves it or the slope is not negative. Returns (e, payload of the last evaluation).
    With ``accept`` a Newton step taken from |ln S - target| < 10 sqrt(rtol) is returned
    without evaluating it (its error is then ~ rtol by quadratic convergence; the payload
    is None and the caller evaluates the final point itself). The steps are ``sommerfeld_search``'s.
    """
    search = sommerfeld_search(sommerfeld, lo, hi, guess, rtol, max_iter, accept)
    e = next(search)
    while True:
        try:
            e = search.send(evaluate(e))
        except StopIteration as done:
            return done.value


def sommerfeld_search(sommerfeld: float, lo: float, hi: float, guess: float, rtol: float = 1e-8,
                      max_iter: int = 60, accept: bool = False):
    """``solve_sommerfeld``'s search as a generator: it yields each eccentricity to evaluate and is
    sent back (S, dlnS/de, payload); it returns (e, payload). Many searches can so be driven in
    lockstep with one batched model call per step (``webgear.physics.bearing.batch``), each taking
    exactly the steps it takes alone."""
    if not (np.isfinite(sommerfeld) and sommerfeld > 0):
        raise InputError(Problem("sommerfeld", sommerfeld, "must be finite and > 0"))
    target = math.log(sommerfeld)
    a, b = lo, hi              # bracket: ln S(a) > target > ln S(b) once evaluated
    fa = fb = None
    e = guess
    best = None
    for _ in range(max_iter):
        somm, slope, payload = yield e
        g = math.log(somm) - target
        if best is None or abs(g) < abs(best[0]):
            best = (g, e)
        if abs(g) < rtol:
            return e, payload
        if g > 0:
            a, fa = e, g
        else:
            b, fb = e, g
        e_new = e - g / slope if (np.isfinite(slope) and slope < 0) else float("nan")
        if accept and abs(g) < 10.0 * math.sqrt(rtol) and a < e_new < b:
            return e_new, None
        if not (a < e_new < b):
            if fb is None:             # the heavy end has not been reached yet
                e_new = 0.5 * (e + hi) if e < hi - 1e-7 else hi
            elif fa is None:
                e_new = 0.5 * (e + lo) if e > lo + 1e-7 else lo
            else:
                e_new = 0.5 * (a + b)
        if e_new == e or b - a < 1e-14:
            break
        e = e_new
    if fb is None:
        raise InputError(Problem("sommerfeld", sommerfeld, f"the load is more than the bearing can carry within "
                                 f"e <= {hi} (S = {sommerfeld:.4g} is below S(e = {hi}) = {math.exp(best[0] + target):.4g})"))
    if fa is None:
        raise LightLoad(Problem("sommerfeld", sommerfeld, f"the load is too light for the model's range e >= {lo} "
                                f"(S = {sommerfeld:.4g} is above S(e = {lo}) = {math.exp(best[0] + target):.4g})"),
                        best[1], math.exp(best[0] + target))
    raise SolverError(f"equilibrium search did not converge in {max_iter} iterations "
                      f"(|ln S - ln S_target| = {abs(best[0]):.3g}, e in [{a:.8f}, {b:.8f}])")


def equilibrium_eccentricity(model: BearingModel, ld: float, sommerfeld: float, cavitation: str = "reynolds",
                             rtol: float = 1e-8) -> DimensionlessCoefficients:
    """The model's load-frame solution whose Sommerfeld number equals ``sommerfeld``
    (only ``model.dimensionless`` is used)."""
    lo, hi = getattr(model, "eccentricity_range", DEFAULT_RANGE)

    def evaluate(e: float):
        dc = scalar_coefficients(model.dimensionless(ld, e, cavitation))
        return float(dc.sommerfeld), sommerfeld_slope(dc), dc

    _, dc = solve_sommerfeld(evaluate, sommerfeld, lo, hi, initial_guess(ld, sommerfeld, lo, hi), rtol)
    return dc

"""One film solve: static pressure, resultant and its eight first-order derivatives.

For a journal centre at (X, Y) c in a computational frame (theta measured from its x axis
in the direction of surface motion when ``spin`` = +1), the film force on the journal is

    F = -mu omega R L (R/c)^2 f,      f = int_0^1 int P (cos, sin) dtheta dzeta,

and its linearisation F = F0 - K dq - C dq/dt gives, with q = c (X, Y) and
dq/dt = c omega (X', Y'),

    K = mu omega R L (R/c)^2 / c       x df/d(X, Y),
    C = mu omega R L (R/c)^2 / (c omega) x df/d(X', Y').

The derivatives come from the first-order perturbation equations (seed Eq. 16) solved on
the frozen cavitation boundary of the static solution. With the Reynolds condition the
static pressure and its gradient vanish on that boundary, so its first-order motion adds
nothing: the frozen-boundary result is the true derivative. With the Gumbel condition
the clipped force is int max(P, 0), whose derivative is the perturbation pressure
integrated over the static positive region (again exact to first order).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError, Problem
from .cavitation import factorise, solve_gumbel, solve_reynolds, subcell_boundary
from .grid import Mesh
from .threads import blas_single
from .reynolds import couette_rhs, film, force_weights, operator, perturbation_rhs

CAVITATION_MODELS = ("reynolds", "gumbel")
FILM_MODELS = CAVITATION_MODELS + ("none",)  # "none": full film, sub-ambient pressure kept


@dataclass(frozen=True)
class FilmSolution:
    """Dimensionless result of one film solve in its computational frame.

    Attributes
    ----------
    f : ndarray (2,)
        Pressure resultant (see module docstring), -.
    dfdq : ndarray (2, 2)
        df_i / dX_j (displacements in units of c), -.
    dfdv : ndarray (2, 2)
        df_i / dX'_j (velocities in units of c omega), -.
    pressure : ndarray (m, n)
        P on the half bearing, -.
    free : ndarray (m, n) of bool
        Pressurised nodes (Reynolds) or the positive region (Gumbel).
    min_film : float
        Smallest H on the grid, -.
    """

    f: np.ndarray
    dfdq: np.ndarray
    dfdv: np.ndarray
    pressure: np.ndarray
    free: np.ndarray
    min_film: float
    iterations: int


def check_cavitation(cavitation: str) -> None:
    """Refuse a cavitation model that is not 'reynolds' or 'gumbel' (``InputError``)."""
    if cavitation not in CAVITATION_MODELS:
        raise InputError(Problem("cavitation", cavitation, "must be 'reynolds' or 'gumbel'"))


@blas_single
def solve_film(mesh: Mesh, ld: float, qx: float, qy: float, cavitation: str = "reynolds",
               spin: float = 1.0, start: np.ndarray | None = None, static_only: bool = False) -> FilmSolution:
    """Solve the static film and the perturbation equations at journal centre (qx, qy) c.

    ``cavitation`` is "reynolds", "gumbel" or "none" (a full film that keeps sub-ambient
    pressure, e.g. a flooded squeeze film); ``spin`` = 0 removes the wedge term (a journal
    that does not turn), and ``start`` is a first guess of the pressurised nodes.
    ``static_only`` skips the damping and the sub-cell boundary refinement: ``dfdq`` is
    then the derivative of the discrete static force on its frozen node set (good for a
    Newton step, first-order accurate) and ``dfdv`` is NaN."""
    if cavitation not in FILM_MODELS:
        raise InputError(Problem("cavitation", cavitation, "must be 'reynolds', 'gumbel' or 'none'"))
    h_node, h_face = film(mesh, qx, qy)
    hmin = float(min(h_node.min(), h_face.min()))
    if hmin <= 0.0:
        raise InputError(Problem("eccentricity", float(np.hypot(qx, qy)), "must be < 1 (journal touches the bore)"))
    op = operator(mesh, ld, h_node ** 3, h_face ** 3)
    b = couette_rhs(mesh, h_face, spin)
    open_nodes = np.broadcast_to(~mesh.fixed[:, None], b.shape)
    if cavitation == "reynolds":
        sol = solve_reynolds(op, b, open_nodes, start)
    else:
        sol = solve_gumbel(op, b, open_nodes, clip=(cavitation == "gumbel"))
    g = force_weights(mesh)
    rhs = perturbation_rhs(mesh, ld, h_node, h_face, sol.p_full, spin)
    factor = sol.factor
    if static_only:
        rhs = rhs[..., :2]
    elif cavitation == "reynolds":
        extra = subcell_boundary(op, mesh.dth_link, mesh.dz_link, sol.p, sol.active, open_nodes)
        if np.any(extra):
            factor = factorise(op, sol.active, extra)
    dp = factor.solve(rhs) * sol.active[..., None]
    deriv = np.einsum("imn,mnr->ir", g, dp)
    f = np.einsum("imn,mn->i", g, sol.p)
    dfdv = np.full((2, 2), np.nan) if static_only else deriv[:, 2:]
    return FilmSolution(f, deriv[:, :2], dfdv, sol.p, sol.active, hmin, sol.iterations)

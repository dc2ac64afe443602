"""The contact problem of Conry & Seireg (1971) at one mesh position, solved two ways.

Unknowns: the contact forces p (N) at the n potential contact points and the approach delta
(m) of the two bodies along the normal line of action (the loaded transmission error).

    F p + e - delta 1 = y,   p >= 0,   y >= 0,   p_i y_i = 0,   1^T p = P

F (m/N) is the compliance matrix (symmetric positive definite), e (m) the initial separations
and y (m) the gaps left after loading. These are the KKT conditions of the strictly convex QP

    min 1/2 p^T F p + e^T p   subject to   p >= 0,  1^T p = P,

with delta the multiplier of the load constraint. ``solve_active_set`` is a primal active-set
method (Nocedal & Wright 2006, Alg. 16.3) started from the Conry-Seireg elimination of
negative forces; ``solve_cvxpy`` hands the same QP to an interior-point conic solver (Clarabel).
Both work on the problem scaled by the median diagonal of F and the load P, so the solvers see
numbers of order one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import cho_factor, cho_solve

from ..errors import SolverError


@dataclass(frozen=True)
class ContactSolution:
    """Loads (N), approach delta (m), KKT residual (relative) and iterations."""

    load_N: np.ndarray
    approach_m: float
    residual: float
    iterations: int


def _scaled(F: np.ndarray, e: np.ndarray, P: float) -> tuple[np.ndarray, np.ndarray, float]:
    # the median, not the mean: a sliver of contact line has a huge Hertz compliance
    f0 = float(np.median(np.diag(F)))
    return F / f0, e / (f0 * P), f0


def kkt_residual(F: np.ndarray, e: np.ndarray, P: float, p: np.ndarray, delta: float) -> float:
    """Largest violation of the contact conditions, relative to the load and to F P / n."""
    Fs, es, f0 = _scaled(F, e, P)
    q, d = p / P, delta / (f0 * P)
    y = Fs @ q + es - d
    scale = max(abs(d), float(np.max(np.abs(Fs @ q))), 1e-300)
    return max(float(-min(q.min(), 0.0)), abs(float(q.sum()) - 1.0), float(-min(y.min(), 0.0)) / scale,
               float(np.max(np.abs(q * y))) / scale)


def _eqp(Fs: np.ndarray, es: np.ndarray, S: np.ndarray) -> tuple[np.ndarray, float]:
    """Minimiser with p = 0 off the free set S and 1^T p = 1: (q, delta)."""
    c = cho_factor(Fs[np.ix_(S, S)])
    u = cho_solve(c, np.ones(S.size))
    v = cho_solve(c, es[S])
    delta = (1.0 + v.sum()) / u.sum()
    q = np.zeros(es.size)
    q[S] = delta * u - v
    return q, float(delta)


def solve_active_set(F: np.ndarray, e: np.ndarray, P: float, max_iter: int | None = None) -> ContactSolution:
    """Fast exact solution by a primal active-set method.

    Parameters
    ----------
    F : (n, n) compliance matrix, m/N (symmetric positive definite).
    e : (n,) initial separations, m.
    P : total normal load, N (> 0).
    """
    Fs, es, f0 = _scaled(F, e, P)
    n = es.size
    free = np.ones(n, dtype=bool)
    it = 0
    # Conry-Seireg start: drop points with negative force until the rest is feasible
    while True:
        it += 1
        q, delta = _eqp(Fs, es, np.flatnonzero(free))
        neg = free & (q < 0)
        if not neg.any():
            break
        free &= ~neg
    max_iter = max_iter or 10 * n + 50
    while it < max_iter:
        y = Fs @ q + es - delta
        tol = 1e-12 * max(abs(delta), float(np.max(np.abs(Fs @ q))))
        cand = np.where(free, np.inf, y)
        j = int(np.argmin(cand))
        if cand[j] >= -tol:
            p = q * P
            d = delta * f0 * P
            return ContactSolution(p, d, kkt_residual(F, e, P, p, d), it)
        free[j] = True
        while True:          # step towards the minimiser on the enlarged free set
            it += 1
            q_hat, d_hat = _eqp(Fs, es, np.flatnonzero(free))
            if np.all(q_hat[free] >= 0):
                q, delta = q_hat, d_hat
                break
            step = q_hat - q
            blocking = free & (step < 0)
            ratios = q[blocking] / -step[blocking]
            alpha = min(1.0, float(ratios.min()))
            q = q + alpha * step
            idx = np.flatnonzero(blocking)
            drop = idx[ratios <= alpha * (1 + 1e-12)]
            q[drop] = 0.0
            free[drop] = False
            if it >= max_iter:
                break
    raise SolverError(f"contact active-set method did not converge in {max_iter} iterations "
                      f"(n = {n}, KKT residual {kkt_residual(F, e, P, q * P, delta * f0 * P):.3e})")


def solve_cvxpy(F: np.ndarray, e: np.ndarray, P: float, solver: str = "CLARABEL") -> ContactSolution:
    """The same QP solved by cvxpy (interior point, tight tolerances)."""
    import cvxpy as cp

    Fs, es, f0 = _scaled(F, e, P)
    n = es.size
    q = cp.Variable(n)
    objective = cp.Minimize(0.5 * cp.quad_form(q, cp.psd_wrap(Fs)) + es @ q)
    prob = cp.Problem(objective, [q >= 0, cp.sum(q) == 1])
    opts = {"tol_gap_abs": 1e-13, "tol_gap_rel": 1e-13, "tol_feas": 1e-13, "tol_ktratio": 1e-10,
            "max_iter": 400} if solver == "CLARABEL" else {}
    try:
        prob.solve(solver=solver, **opts)
    except cp.SolverError as err:
        raise SolverError(f"cvxpy/{solver} failed on the contact QP (n = {n}): {err}") from None
    if prob.status != cp.OPTIMAL or q.value is None:
        raise SolverError(f"cvxpy/{solver} returned status '{prob.status}' on the contact QP (n = {n})")
    qv = np.asarray(q.value, dtype=float)
    # sum_i q_i (F q + e)_i = delta sum_i q_i by complementarity, and sum q = 1
    delta = float(qv @ (Fs @ qv + es)) / float(qv.sum())
    p, d = qv * P, delta * f0 * P
    return ContactSolution(p, d, kkt_residual(F, e, P, p, d), int(prob.solver_stats.num_iters or 0))

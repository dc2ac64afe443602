"""Eigen-analysis of the linearised model and the stable step of the explicit integrator.

The linearisation takes each mesh at its mean stiffness in drive-side contact, the thrust films
at their static thickness (squeeze damping only, no stiffness), and the spline stops open or,
for the step, engaged (the stiffer state). The free rotation is removed exactly by working in
a basis Z of the M-orthogonal complement of the rigid-body mode (phi^T M Z = 0), in the slot
coordinates (a rigid rim-web joint's absorbed DOFs dropped):

    M_r = Z^T M Z,  K_r = Z^T K Z,  C_r = Z^T C Z,

and the eigenvalues are those of the first-order system x' = A x, A = [[0, I], [-M_r^-1 K_r,
-M_r^-1 C_r]]. The axial and lateral groove modes and the bearing/thrust damping give
eigenvalues far above the mesh frequency; classical RK4 is stable for a step h when every
lambda h lies in its stability region |1 + z + z^2/2 + z^3/6 + z^4/24| <= 1, which
``rk4_stable_step`` finds by bisection.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import null_space

from .statics import reduce, used_slots


@dataclass(frozen=True)
class Linearised:
    """Reduced linear model: M_r, K_r, C_r (n x n), Z (26 x n slot basis) and eigenvalues (1/s)."""

    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    Z: np.ndarray
    eigenvalues: np.ndarray

    @property
    def natural_frequencies_Hz(self) -> np.ndarray:
        """Damped natural frequencies |Im lambda| / 2 pi of the oscillatory modes, ascending."""
        lam = self.eigenvalues[self.eigenvalues.imag > 0]
        return np.sort(lam.imag) / (2 * np.pi)

    @property
    def undamped_frequencies_Hz(self) -> np.ndarray:
        """sqrt of the eigenvalues of (K_sym, M) / 2 pi, ascending (K symmetrised)."""
        Ks = 0.5 * (self.K + self.K.T)
        L = np.linalg.cholesky(self.M)
        Li = np.linalg.inv(L)
        w2 = np.linalg.eigvalsh(Li @ Ks @ Li.T)
        return np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)


def linear_matrices(model, spline_engaged: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """q-space K and C of the linearised model (see module docstring)."""
    K = model.K0.copy()
    C = model.C0.copy()
    for m in model.meshes:
        m.stamp(K, C)
    if spline_engaged:
        for sp in model.splines:
            sp.stamp(K, None, 1)
    for plate, h in zip(model.thrust_plates, static_films(model)):
        plate.stamp(K, C, h)
    return K, C


def static_films(model) -> list[float]:
    """The thrust plates' static film thickness h_s, m (their nominal h0 before the statics)."""
    plates = model.thrust_plates
    films = model.static.get("thrust_film_m") if model.static is not None else None
    return list(films) if films is not None else [p.film.h0_m for p in plates]


def thrust_linear(model) -> list[tuple[int, float]]:
    """(DOF, D) of each thrust film linearised at its static thickness h_s: D = D0 (h0 / h_s)^3,
    the squeeze damping (N s/m, negative: W = D dh/dt) the linear part carries."""
    return [(p.dof, p.damping(h)) for p, h in zip(model.thrust_plates, static_films(model))]


def linearise(model, spline_engaged: bool = False) -> Linearised:
    """The reduced linear model and its eigenvalues."""
    T, m_slot, phi = reduce(model)
    keep = used_slots(model)
    K, C = linear_matrices(model, spline_engaged)
    Ks, Cs = (T.T @ K @ T)[np.ix_(keep, keep)], (T.T @ C @ T)[np.ix_(keep, keep)]
    Ms = np.diag(m_slot[keep])
    Z = null_space((phi[keep] * m_slot[keep])[None, :])
    Mr, Kr, Cr = Z.T @ Ms @ Z, Z.T @ Ks @ Z, Z.T @ Cs @ Z
    n = Mr.shape[0]
    Mi = np.linalg.inv(Mr)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ Kr, -Mi @ Cr]])
    full = np.zeros((len(phi), n))
    full[keep] = Z
    return Linearised(Mr, Kr, Cr, full, np.linalg.eigvals(A))


def rk4_amplification(z: np.ndarray) -> np.ndarray:
    """|R(z)| of the classical RK4 step, R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24, at z = lambda h."""
    return np.abs(1 + z + z ** 2 / 2 + z ** 3 / 6 + z ** 4 / 24)


def rk4_stable_step(eigenvalues: np.ndarray) -> float:
    """Largest h with |R(lambda h)| <= 1 for every decaying eigenvalue (bisection on log h), s.

    Eigenvalues with Re >= 0 (an unstable linearisation, e.g. oil whirl) are left out: no
    step stabilises them, and the caller reports them."""
    lam = eigenvalues[(np.abs(eigenvalues) > 0) & (eigenvalues.real < 0)]
    lo, hi = 1e-3 / np.max(np.abs(lam)), 10.0 / np.max(np.abs(lam))
    for _ in range(80):
        mid = np.sqrt(lo * hi)
        lo, hi = (mid, hi) if np.all(rk4_amplification(lam * mid) <= 1 + 1e-12) else (lo, mid)
    return lo

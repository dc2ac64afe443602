"""Matrices of the ETDRK4 scheme and the check that a step is stable.

Cox & Matthews' (2002) fourth-order exponential time differencing Runge-Kutta scheme for
y' = L y + N(y, t) integrates the linear part exactly, so the oil-film damping of the light
journal nodes (eigenvalues down to -1e8 1/s at low speed) and the stiff groove modes set no
step limit; only the nonlinear part N does. With phi_0 = exp and
phi_k(z) = (phi_(k-1)(z) - 1/(k-1)!) / z:

    a = E2 y + Q N(y, t)                      E2 = exp(L h/2), Q = (h/2) phi_1(L h/2)
    b = E2 y + Q N(a, t + h/2)
    c = E2 a + Q (2 N(b, t + h/2) - N(y, t))
    y+ = E y + F1 N(y) + 2 F2 (N(a) + N(b)) + F3 N(c)
    E = exp(L h), F1 = h (phi_1 - 3 phi_2 + 4 phi_3), F2 = h (phi_2 - 2 phi_3), F3 = h (4 phi_3 - phi_2)

The phi_k are read off one matrix exponential of an augmented block matrix (Sidje 1998,
Expokit; Al-Mohy & Higham 2011): expm([[A, I, 0, 0], [0, 0, I, 0], [0, 0, 0, I], [0, 0, 0, 0]])
has phi_1(A), phi_2(A), phi_3(A) in its first block row. That needs no inverse of L, which is
singular here (the free rotation).

Stability: for the linear test problem N(y) = J y the step is a matrix G(h) (built below from
the same matrices). The nonlinear part's worst Jacobians (both meshes separated, the spline
stops engaged, the stiffness at its extreme) are checked: the step is accepted when the spectral
radius of G stays <= 1 for each.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import expm


def phi_functions(A: np.ndarray, order: int = 3) -> list[np.ndarray]:
    """[phi_0(A), ..., phi_order(A)] by one augmented matrix exponential."""
    n = A.shape[0]
    big = np.zeros(((order + 1) * n, (order + 1) * n))
    big[:n, :n] = A
    for k in range(order):
        big[k * n:(k + 1) * n, (k + 1) * n:(k + 2) * n] = np.eye(n)
    ex = expm(big)
    return [ex[:n, k * n:(k + 1) * n] for k in range(order + 1)]


def etd_matrices(L: np.ndarray, h: float) -> tuple[np.ndarray, ...]:
    """(E, E2, Q, F1, F2, F3) for the step h (s); N only enters the velocity half of y, so Q and
    the F keep only their last n columns.

    y = (u, v) mixes metres and metres per second, so L's blocks differ by the square of the
    highest frequency (1-norm ~1e6 against a spectral radius ~10 for hL): the exponential is
    taken of the balanced D L D^-1, D = diag(1, 1/w) with w = sqrt(||L_vu||), and transformed
    back (phi_k(D A D^-1) = D phi_k(A) D^-1), which keeps scaling-and-squaring short."""
    n = L.shape[0] // 2
    w = math.sqrt(max(float(np.max(np.abs(L[n:, :n]).sum(axis=1))), 1e-300))
    d = np.concatenate([np.ones(n), np.full(n, 1.0 / w)])
    Lb = L * d[:, None] / d[None, :]
    back = lambda A: A / d[:, None] * d[None, :]
    E, p1, p2, p3 = (back(A) for A in phi_functions(Lb * h, 3))
    E2, q1 = (back(A) for A in phi_functions(Lb * (0.5 * h), 1))
    Q = 0.5 * h * q1
    F1 = h * (p1 - 3 * p2 + 4 * p3)
    F2 = h * (p2 - 2 * p3)
    F3 = h * (4 * p3 - p2)
    return E, E2, Q[:, n:], F1[:, n:], F2[:, n:], F3[:, n:]


def step_matrix(mats: tuple[np.ndarray, ...], J: np.ndarray) -> np.ndarray:
    """One ETDRK4 step of y' = L y + [0; J y] (J: n x 2n), as a matrix."""
    E, E2, Q, F1, F2, F3 = mats
    m = E.shape[0]
    I = np.eye(m)
    nu = J  # N(y) = J y (velocity part only)
    a = E2 + Q @ nu
    na = J @ a
    b = E2 + Q @ na
    nb = J @ b
    c = E2 @ a + Q @ (2 * nb - nu)
    nc = J @ c
    G = E @ I + F1 @ nu + 2 * F2 @ (na + nb) + F3 @ nc
    return G


def spectral_radius(G: np.ndarray) -> float:
    """The largest eigenvalue modulus of ``G`` (a step matrix is stable when it is <= 1)."""
    return float(np.max(np.abs(np.linalg.eigvals(G))))

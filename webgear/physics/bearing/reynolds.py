"""Conservative finite-volume form of the dimensionless Reynolds equation (seed Eq. 15).

With p = mu omega (R/c)^2 P, H = h / c, tau = omega t and zeta = 2 z / L,

    d/dtheta(H^3 dP/dtheta) + (D/L)^2 d/dzeta(H^3 dP/dzeta) = 6 s dH/dtheta + 12 dH/dtau,

s = +1 when the journal surface moves toward increasing theta. For a journal centre at
(X, Y) c the film is H = 1 - X cos(theta) - Y sin(theta). (Seed Eq. 15 writes the same
equation in the line-of-centres frame with P scaled by 1/2; its squeeze term
+2 e' cos(phi) inside the bracket has the sign of an angle measured from the *minimum*
film, while its H = 1 + e cos(phi) measures from the maximum: with phi from the maximum,
dH/dtau = e' cos(phi) and the bracket must read e (1 - 2 phi') sin(phi) - 2 e' cos(phi).
We use the fixed-frame form above, which has no such ambiguity.)

Each node (j, k) owns a cell; the equation is integrated over it, so the discrete operator
is A P = b with A symmetric, diagonally dominant with non-positive off-diagonals (an
M-matrix): A = sum over faces of conductance x (P_here - P_there). Face conductances use
the exact film at the face, so the discrete perturbation equations below are the exact
derivatives of the discrete static equations (the stiffness of the grid problem).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .grid import Mesh


@dataclass(frozen=True)
class Operator:
    """Face conductances of A: ``gth[j, k]`` joins (j, k)-(j+1, k), ``gz[j, k]`` joins (j, k)-(j, k+1)
    (for k = n-1 the ambient end, P = 0)."""

    gth: np.ndarray
    gz: np.ndarray

    def diagonal(self) -> np.ndarray:
        """The diagonal of the five-point Reynolds operator at every node (the sum of the neighbour
        conductances)."""
        gz_below = np.zeros_like(self.gz)
        gz_below[:, 1:] = self.gz[:, :-1]
        return self.gth + np.roll(self.gth, 1, axis=0) + self.gz + gz_below

    def apply(self, p: np.ndarray) -> np.ndarray:
        """A @ P for P of shape (m, n) or (m, n, r)."""
        gth, gz = (self.gth, self.gz) if p.ndim == 2 else (self.gth[..., None], self.gz[..., None])
        d_next = p - np.roll(p, -1, axis=0)
        out = gth * d_next
        out -= np.roll(gth * d_next, 1, axis=0)
        p_up = np.zeros_like(p)
        p_up[:, :-1] = p[:, 1:]
        flux_z = gz * (p - p_up)
        out += flux_z
        out[:, 1:] -= flux_z[:, :-1]
        return out


def film(mesh: Mesh, qx: float, qy: float) -> tuple[np.ndarray, np.ndarray]:
    """Dimensionless film H at the nodes and at the circumferential faces."""
    h_node = 1.0 - qx * np.cos(mesh.theta) - qy * np.sin(mesh.theta)
    h_face = 1.0 - qx * np.cos(mesh.theta_face) - qy * np.sin(mesh.theta_face)
    return h_node, h_face


def operator(mesh: Mesh, ld: float, a_node: np.ndarray, a_face: np.ndarray) -> Operator:
    """Conductances for face coefficients ``a`` (H^3 for A; 3 H^2 dH for its derivative)."""
    link = np.where(mesh.link, 1.0 / mesh.dth_link, 0.0)
    gth = (a_face * link)[:, None] * mesh.dz_cell[None, :]
    gz = (a_node * mesh.dth_cell)[:, None] * (1.0 / (ld * ld) / mesh.dz_link)[None, :]
    return Operator(gth, gz)


def couette_rhs(mesh: Mesh, h_face: np.ndarray, spin: float) -> np.ndarray:
    """b of the wedge term: -6 s [H(face j+1/2) - H(face j-1/2)] dzeta (cell integral)."""
    dh = h_face - np.roll(h_face, 1)
    return (-6.0 * spin * dh)[:, None] * mesh.dz_cell[None, :]


def squeeze_rhs(mesh: Mesh, hdot_node: np.ndarray) -> np.ndarray:
    """b of the squeeze term: -12 dH/dtau x cell area."""
    return (-12.0 * hdot_node * mesh.dth_cell)[:, None] * mesh.dz_cell[None, :]


def force_weights(mesh: Mesh) -> np.ndarray:
    """(2, m, n) weights g with f = sum(g * P): the pressure resultant over the half bearing,
    f = int_0^1 int P (cos, sin) dtheta dzeta; the film force on the journal is
    F = -mu omega R L (R/c)^2 f."""
    area = mesh.dth_cell[:, None] * mesh.dz_cell[None, :]
    return np.stack([np.cos(mesh.theta)[:, None] * area, np.sin(mesh.theta)[:, None] * area])


def perturbation_rhs(mesh: Mesh, ld: float, h_node: np.ndarray, h_face: np.ndarray,
                     p0: np.ndarray, spin: float) -> np.ndarray:
    """Right-hand sides (m, n, 4) of the first-order equations A dP = rhs for the journal
    displacements X, Y and velocities X', Y' (seed Eq. 16's perturbations, in x-y form)."""
    out = np.empty(p0.shape + (4,))
    for i, trig in enumerate((np.cos, np.sin)):
        dh_node, dh_face = -trig(mesh.theta), -trig(mesh.theta_face)
        d_op = operator(mesh, ld, 3.0 * h_node ** 2 * dh_node, 3.0 * h_face ** 2 * dh_face)
        out[..., i] = couette_rhs(mesh, dh_face, spin) - d_op.apply(p0)
        out[..., 2 + i] = squeeze_rhs(mesh, dh_node)
    return out

"""Compliance of one helical tooth: potential-energy beam, fillet foundation, Hertz, face coupling.

Model (all compliances per unit length of tooth, m^2/N, force and deflection along the flank
normal):

* Section. The tooth is bent in its normal section, the profile of the virtual spur gear
  z_n = z / (cos^2(beta_b) cos(beta)) with m_n, alpha_n and the same profile shift (ISO 21771;
  the section that ISO 6336 uses too). The normal force lies in that section. A contact point
  of the real transverse profile at radius r maps to the virtual involute at the same fraction
  of the involute's height, (r - r_b) / (r_a - r_b): base to base, tip to tip.
* Beam (potential-energy method, Yang & Lin 1987; Tian 2004; Wu, Zuo & Parey 2008; Chaari,
  Fakhfakh & Haddar 2009). The tooth is a cantilever of half-thickness Y(X) along its centre
  line X, clamped where the flank meets the root circle; below the base circle (r_f < r_b)
  it keeps the base-circle thickness (Tian's straight root segment). A unit normal force at a
  flank point with load angle alpha_1 = xi - alpha_2 (xi the involute roll angle, alpha_2 the
  half tooth angle at the base circle) has moment M(X) = r_b - cos(alpha_1) X (its line is
  tangent to the base circle), shear cos(alpha_1) and compression sin(alpha_1):
      c_ij = int_0^{min(X_i, X_j)} [M_i M_j / (E' I) + 1.2 cos a_i cos a_j / (G A)
                                     + sin a_i sin a_j / (E' A)] dX,
  I = (2Y)^3 / 12, A = 2Y, E' = E / (1 - nu^2) (plane strain: the face is wide against the
  tooth). The diagonal is exactly Tian's bending/shear/compression compliance; the off-diagonal
  terms (Maxwell-Betti cross terms) give the deflection at one flank point due to a load at
  another on the same slice.
* Fillet foundation (Sainsot, Velex & Duverger 2004, J. Mech. Des. 126:748-752): the gear body
  below the root circle, an annulus clamped at the bore radius r_int,
      c_f = cos^2(alpha_1) / E [L* (u/S_f)^2 + M* (u/S_f) + P* (1 + Q* tan^2(alpha_1))],
  L*, M*, P*, Q* their polynomials in h_fi = r_f / r_int and theta_f. The expression is a
  quadratic form in (u cos a / S_f, cos a, sin a), i.e. in the root loads; its bilinear form
  gives the cross terms.
* Hertz (Yang & Lin 1987): 1/k_h = 4 (1 - nu^2) / (pi E) per unit contact length for two
  bodies of the same material, load independent (linear, so the contact problem stays a QP).
  It is local to each contact point.
* Face coupling. The beam of each slice is joined to its neighbours: a Kantorovich reduction of
  the Kirchhoff plate energy, w(y, zeta) = phi(y) a(zeta) with phi the tip-loaded cantilever
  mode of a plate of height h_e (the root-to-reference-circle height), gives the generalised
  (Pasternak plus plate-bending) foundation
      k_w (a - lambda_1^2 a'' + lambda_2^4 a'''') = p,  lambda_1^2 = (0.8 - nu) h_e^2,
      lambda_2^4 = (11/140) h_e^4,
  with free face ends (natural boundary conditions). Its Green's function G (per unit
  foundation stiffness, discretised on the slices by its energy) spreads a point load along
  the tooth; a uniform load along the face is carried exactly as by independent slices.
  The structural compliance of two points on one tooth is (c_beam + c_fillet)_ij G_ij, a Schur
  product of positive semi-definite kernels, hence positive semi-definite.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, Problem
from .geometry import involute

# Sainsot et al. (2004), Table 1: X* = A/theta_f^2 + B h_fi^2 + C h_fi/theta_f + D/theta_f + E h_fi + F
SAINSOT = np.array([
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],     # L*
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],     # M*
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],      # P*
    [-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904],    # Q*
])


def sainsot_coefficients(h_fi: float, theta_f: float) -> np.ndarray:
    """(L*, M*, P*, Q*) of the fillet-foundation formula."""
    return SAINSOT @ np.array([1 / theta_f ** 2, h_fi ** 2, h_fi / theta_f, 1 / theta_f, h_fi, 1.0])


def hertz_compliance(E: float, nu: float) -> float:
    """Linear Hertzian contact compliance times contact length (Yang & Lin), m^2/N."""
    return 4.0 * (1.0 - nu ** 2) / (math.pi * E)


@dataclass(frozen=True)
class ToothPoints:
    """Per-point quantities of flank points on one tooth (arrays over points)."""

    a: np.ndarray       # M(X) = a - c xi, m (per unit force)
    c: np.ndarray       # cos(alpha_1)
    s: np.ndarray       # sin(alpha_1)
    xi: np.ndarray      # contact point's distance from the clamp along the centre line, m
    v0: np.ndarray      # u cos(alpha_1) / S_f of the fillet formula


class VirtualTooth:
    """The normal-section tooth of one gear and its compliance tables.

    Parameters
    ----------
    z, x : tooth number and profile shift of the real gear.
    normal_module_m, normal_pressure_angle_rad, helix_angle_rad, base_helix_angle_rad : geometry.
    addendum_coef, dedendum_coef : h_a*, h_f* (in m_n).
    E_Pa, nu : Young's modulus (Pa) and Poisson's ratio of the gear.
    root_to_bore_ratio : h_fi = r_f / r_int of the real gear body (> 1), the fillet-foundation
        model's body proportion (the virtual gear only stands in for the tooth section).
    grid : nodes of the integration tables.
    """

    def __init__(self, z: int, x: float, normal_module_m: float, normal_pressure_angle_rad: float,
                 helix_angle_rad: float, base_helix_angle_rad: float, addendum_coef: float,
                 dedendum_coef: float, E_Pa: float, nu: float, root_to_bore_ratio: float, grid: int = 4001):
        mn, an = normal_module_m, normal_pressure_angle_rad
        zn = z / (math.cos(base_helix_angle_rad) ** 2 * math.cos(helix_angle_rad))
        rn = 0.5 * zn * mn
        self.rb = rn * math.cos(an)
        self.ra = rn + (addendum_coef + x) * mn
        self.rf = rn - (dedendum_coef - x) * mn
        self.alpha2 = math.pi / (2 * zn) + involute(an) + 2 * x * math.tan(an) / zn
        self.E, self.nu = E_Pa, nu
        self.Ep = E_Pa / (1 - nu ** 2)
        self.G = E_Pa / (2 * (1 + nu))
        self.h_e = rn - self.rf
        X, Y = self._profile(grid)
        self.X0 = X[0]
        xi = X - X[0]
        w_b = 12.0 / (self.Ep * (2 * Y) ** 3)
        self.xi_tab = xi
        self.tables = np.array([_cumtrapz(w_b, xi), _cumtrapz(w_b * xi, xi), _cumtrapz(w_b * xi ** 2, xi),
                                _cumtrapz(1.2 / (self.G * 2 * Y), xi), _cumtrapz(1.0 / (self.Ep * 2 * Y), xi)])
        theta_f = math.asin(Y[0] / self.rf)
        self.S_f = 2 * self.rf * theta_f
        h_fi = root_to_bore_ratio
        if not (math.isfinite(h_fi) and h_fi > 1.0):
            raise InputError(Problem("root_to_bore_ratio", h_fi, "must be > 1: the bore lies inside the root circle"))
        L, M, P, Q = sainsot_coefficients(h_fi, theta_f)
        self.fillet_form = np.array([[L, 0.5 * M, 0.0], [0.5 * M, P, 0.0], [0.0, 0.0, P * Q]]) / E_Pa
        if np.linalg.eigvalsh(self.fillet_form).min() <= 0:
            raise InputError(Problem("root_to_bore_ratio", h_fi, "puts the fillet-foundation formula outside "
                                     f"its range (theta_f = {theta_f:.4f} rad): not positive definite"))

    def _profile(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        """Centre-line coordinate X and half thickness Y from the clamp to the tip (m)."""
        rb, a2 = self.rb, self.alpha2
        xi_tip = math.sqrt((self.ra / rb) ** 2 - 1)
        if self.rf < rb:
            yb = rb * math.sin(a2)
            n_root = max(n // 8, 16)
            X_root = np.linspace(math.sqrt(self.rf ** 2 - yb ** 2), rb * math.cos(a2), n_root, endpoint=False)
            Y_root = np.full(n_root, yb)
            roll = np.linspace(0.0, xi_tip, n - n_root)
        else:
            X_root = Y_root = np.empty(0)
            roll = np.linspace(math.sqrt((self.rf / rb) ** 2 - 1), xi_tip, n)
        al = a2 - roll
        X = rb * (np.cos(al) - roll * np.sin(al))
        Y = rb * (np.sin(al) + roll * np.cos(al))
        return np.concatenate([X_root, X]), np.concatenate([Y_root, Y])

    def points(self, fraction: np.ndarray) -> ToothPoints:
        """Flank points at ``fraction`` of the involute height, (r - r_b) / (r_a - r_b)."""
        r = self.rb + np.asarray(fraction, dtype=float) * (self.ra - self.rb)
        roll = np.sqrt(np.maximum((r / self.rb) ** 2 - 1, 0.0))
        a1 = roll - self.alpha2
        c, s = np.cos(a1), np.sin(a1)
        X = self.rb * (c + roll * s)
        Y = self.rb * (roll * c - s)
        u = X - Y * np.tan(a1) - self.rf
        return ToothPoints(a=self.rb - c * self.X0, c=c, s=s, xi=X - self.X0, v0=u * c / self.S_f)

    def self_compliance(self, fraction: np.ndarray) -> dict[str, np.ndarray]:
        """Bending, shear, compression and fillet compliance of single loads, m^2/N."""
        p = self.points(fraction)
        J0, J1, J2, S, T = (np.interp(p.xi, self.xi_tab, t) for t in self.tables)
        v = np.stack([p.v0, p.c, p.s])
        return {"bending": p.a ** 2 * J0 - 2 * p.a * p.c * J1 + p.c ** 2 * J2, "shear": p.c ** 2 * S,
                "compression": p.s ** 2 * T, "fillet": np.einsum("in,ij,jn->n", v, self.fillet_form, v)}

    def cross_compliance(self, p: ToothPoints) -> np.ndarray:
        """Beam plus fillet compliance between every pair of the points, (n, n), m^2/N."""
        return self.beam_compliance(p) + self.fillet_compliance(p)

    def beam_compliance(self, p: ToothPoints) -> np.ndarray:
        """Bending, shear and compression compliance between every pair of the points, m^2/N
        (independent of the bore: ``webgear.physics.mesh.reuse`` keeps it across rim bores)."""
        m = np.minimum(p.xi[:, None], p.xi[None, :])
        J0, J1, J2, S, T = (np.interp(m, self.xi_tab, t) for t in self.tables)
        a, c, s = p.a, p.c, p.s
        return (np.outer(a, a) * J0 - (np.outer(a, c) + np.outer(c, a)) * J1 + np.outer(c, c) * (J2 + S)
                + np.outer(s, s) * T)

    def fillet_compliance(self, p: ToothPoints, form: np.ndarray | None = None) -> np.ndarray:
        """Fillet-foundation compliance v^T A v between every pair of the points, m^2/N; ``form``
        the 3x3 A (default this tooth's, which holds its bore through h_fi)."""
        v = np.stack([p.v0, p.c, p.s])
        return v.T @ (self.fillet_form if form is None else form) @ v

    def face_kernel(self, slices: int, slice_length_m: float, coupled: bool = True) -> np.ndarray:
        """Green's function of the face coupling on the slices, (slices, slices), 1/m.

        ``slice_length_m`` is the length of one slice along the tooth (m). Uncoupled: the
        identity over the slice length (independent slices).
        """
        d = slice_length_m
        K = np.eye(slices) * d
        if coupled and slices > 1:
            l1, l2 = (0.8 - self.nu) * self.h_e ** 2, (11.0 / 140.0) * self.h_e ** 4
            D1 = np.diff(np.eye(slices), axis=0)
            K += l1 / d * D1.T @ D1
            if slices > 2:
                D2 = np.diff(np.eye(slices), n=2, axis=0)
                K += l2 / d ** 3 * D2.T @ D2
        return np.linalg.inv(K)


def _cumtrapz(f: np.ndarray, x: np.ndarray) -> np.ndarray:
    out = np.zeros_like(f)
    out[1:] = np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(x))
    return out

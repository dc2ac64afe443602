"""The ring on its radial load path: a bonded conical layer between web (inside) and rim (outside).

The seed's Eq. 26-32 (``webgear.physics.ring``) load the ring along its axis: one end face on the rim,
the other on the web. The seed's Fig. 1 draws the elastic material *radially* between rim and
web: the ring's bore is bonded to the web and its outer face to the rim's bore, so torque,
radial and axial force all pass through the ring's thickness h as deformation of a thin bonded
layer (``ring.load_path = "radial"``). Geometry is that of ``webgear.physics.ring``: at the axial
position z (0 at the big end) the layer lies between r_i(z) = rho(z) and r_o(z) = rho(z) + h.

Each stiffness is a Gauss-Legendre quadrature over thin slices dz, every slice a bonded annular
layer between r_i(z) and r_o(z) carrying its share in parallel (all slices see the same rigid
relative motion of web and rim), per unit length:

* torsion  k_t' = 4 pi G / (1/r_i^2 - 1/r_o^2) (1 + tan^2 a)      (exact for a long tube, a = 0)
* axial    k_z' = 2 pi G / ln(r_o/r_i) (1 + E_c/G tan^2 a)        (exact for a long tube, a = 0)
* radial   k_r' = plane-strain solution of a bonded annulus, any nu (``radial_per_length``)
* tilting  k_psi = int k_r' (z - z_c)^2 dz + int m' dz, about the elastic centre z_c, where
  m' = pi G r_i^2 (r_i^2 + r_o^2) / (r_o^2 - r_i^2) (1 + E_c/G tan^2 a) is the antiplane
  (axial-shear) rocking of a slice.

Why the cone factors: the layer's faces are inclined at a, so a slice's shear path normal to the
faces is h cos(a) while its bonded area is 2 pi r dz / cos(a); for torsion that is the factor
1/cos^2 a = 1 + tan^2 a (the same as counting the strain du_theta/dz of the slice field). An axial
motion d of the web has the normal component d sin(a) on the faces, a compression of the whole
layer with the bulging compression modulus E_c of a bonded strip (``compression_modulus``):
k = shear part + E_c tan^2 a / G times it. Radially the inclination is an O(tan^2 a) effect and is
left out (0.3 % at 3 deg).

Validity: the slices are in plane strain, i.e. the long-bush limit. For a finite bush, whose ends
are free to bulge, the plane-strain field is kinematically admissible (it fixes u_z = 0, which
the free ends do not forbid), so the radial and tilting values are upper bounds; they are close
to the truth for L >> (r_o - r_i) and, for nearly incompressible rubber, also need
L >> r_o (end bulging relieves the pressure). The axial-shear field likewise leaves a shear
traction on the end faces (an upper bound for a short bush); only torsion of a tube (a = 0) is
exact for any length (its field leaves the end faces free).

Validation (tests/validation/test_ring_radial.py): a = 0 against the bonded-bushing closed forms
(torsion 4 pi G L / (1/r_i^2 - 1/r_o^2), axial shear 2 pi G L / ln(r_o/r_i), the incompressible
long-bush radial stiffness of Adkins & Gent (1954) ``radial_incompressible_long_bush``), the
plane-strain solution against an independent numerical BVP solve of the Navier equations, and
the thin-layer limits.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .errors import Problem
from .materials import Material
from .ring_kernels import axial_shear_unit, gauss_nodes, layer_sums, radial_unit, rocking_unit, torsion_unit


@dataclass(frozen=True)
class RadialRingStiffness:
    """Stiffness of one ring on the radial path: N/m, N m/rad, N/m, N m/rad; elastic centre m."""

    axial_N_per_m: float
    torsional_Nm_per_rad: float
    radial_N_per_m: float
    tilting_Nm_per_rad: float
    elastic_centre_m: float
    """Axial position (from the big end) of the radial stiffness centre, the tilting axis, m."""

    @property
    def bending_N_per_m(self) -> float:
        """The lateral rim-web spring (what the dynamics puts in x and y): the radial stiffness."""
        return self.radial_N_per_m


def _eta(nu: ArrayLike) -> np.ndarray | float:
    """mu / (lambda + 2 mu) = (1 - 2 nu) / (2 (1 - nu)): 0 for an incompressible solid, never divided by."""
    return (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu))


def torsion_per_length(r_i: ArrayLike, r_o: ArrayLike, G: ArrayLike) -> np.ndarray:
    """Torsional stiffness per unit length of a bonded annulus, N m/rad per m: 4 pi G / (1/r_i^2 - 1/r_o^2)."""
    return G * torsion_unit(np.asarray(r_i, float), np.asarray(r_o, float))


def axial_shear_per_length(r_i: ArrayLike, r_o: ArrayLike, G: ArrayLike) -> np.ndarray:
    """Axial (telescopic) shear stiffness per unit length, N/m per m: 2 pi G / ln(r_o/r_i)."""
    return G * axial_shear_unit(np.asarray(r_i, float), np.asarray(r_o, float))


def rocking_per_length(r_i: ArrayLike, r_o: ArrayLike, G: ArrayLike) -> np.ndarray:
    """Moment per unit length and unit rotation of the antiplane field w = (A r + B/r) cos(theta)
    that an inner face tilting by psi imposes (w(r_i) = r_i psi, w(r_o) = 0), N m/rad per m."""
    return G * rocking_unit(np.asarray(r_i, float), np.asarray(r_o, float))


def radial_per_length(r_i: ArrayLike, r_o: ArrayLike, G: ArrayLike, nu: ArrayLike) -> np.ndarray | float:
    """Plane-strain radial stiffness of a bonded annulus (rigid inner core displaced, outer fixed),
    N/m per m, for any nu in (-1, 0.5]; arrays broadcast (a float for scalar arguments).

    With u_r = U(r) cos(theta), u_theta = V(r) sin(theta), the Navier equations give the
    dilatation e = 2 eta (P r + Q / r) cos(theta) and the rotation (P r - Q / r) sin(theta) with
    eta = mu / (lambda + 2 mu); integrating,
        U = (3 eta - 1) P r^2 / 4 + Q ((1 + eta) ln(r/r_i) + eta - 1) + C1 + C2 / r^2
        V = (3 - eta)  P r^2 / 4 - Q (1 + eta) ln(r/r_i)          - C1 + C2 / r^2.
    The four constants follow from U(r_i) = -V(r_i) = 1, U(r_o) = V(r_o) = 0: the sums and
    differences of those equations give P = 2 (1 - eta) Q / ((1 + eta)(r_i^2 + r_o^2)) and
    Q = -1 / D with D = (1 + eta) ln(r_o/r_i) - (1 - eta)^2 (r_o^2 - r_i^2) / ((1 + eta)(r_i^2 + r_o^2)).
    The force on the core, F_x = pi r_i (S_rr - S_rt) per unit displacement, has no P, C1 or C2
    term (their coefficients cancel identically in nu), so F_x = 4 pi G Q and

        k_r' = 4 pi G / D.

    For nu = 0.5 (eta = 0) this is Adkins & Gent's long-bush formula; nothing is divided by eta.
    (Until the batch analytics needed it vectorised, the 4 x 4 system was solved numerically per
    slice; tests/unit/test_ring_batch.py keeps that solve as the reference, agreeing to 1e-12.)
    """
    out = G * radial_unit(np.asarray(r_i, float), np.asarray(r_o, float), np.asarray(nu, float))
    return float(out) if np.ndim(out) == 0 else out


def radial_incompressible_long_bush(r_i: float, r_o: float, G: float, length_m: float) -> float:
    """Radial stiffness of a long bonded bush of incompressible rubber, N/m (Adkins & Gent, 1954,
    "Load-deflexion relations of rubber bush mountings", Brit. J. Appl. Phys. 5, 354):
        K = 4 pi G L (b^2 + a^2) / ((b^2 + a^2) ln(b/a) - (b^2 - a^2)),  a = r_i, b = r_o.
    Valid for L >> b (no end effect) and nu = 0.5; thin-layer limit 12 pi G L a^3 / (b - a)^3."""
    a2, b2 = r_i ** 2, r_o ** 2
    return 4.0 * math.pi * G * length_m * (a2 + b2) / ((a2 + b2) * math.log(r_o / r_i) - (b2 - a2))


def compression_modulus(width_m: float, thickness_m: float, material: Material) -> float:
    """Apparent compression modulus of a bonded strip (width w, thickness t, long the other way), Pa.

    E_c = E / (1 - nu^2) + M (1 - tanh(x) / x),  x = S sqrt(12 eta),  S = w / (2 t),
    capped at the confined modulus M = lambda + 2 mu. The second term is the pressure (lubrication)
    solution of the bonded layer with its bulk compressibility kept, the approach of Gent & Lindley
    (1959); limits: incompressible 4 G (1 + S^2) (Gent & Lindley's strip), and M for S -> inf.
    Written as 4 G S^2 g(x), g = 3 (1 - tanh x / x) / x^2 -> 1, so nu -> 0.5 is not a 0 / 0.
    """
    one = lambda v: np.array([float(v)])  # noqa: E731
    return float(compression_moduli(one(width_m), one(thickness_m), one(material.E), one(material.G),
                                    one(material.nu))[0])


def compression_moduli(width_m: np.ndarray, thickness_m: np.ndarray, E: np.ndarray, G: np.ndarray,
                       nu: np.ndarray) -> np.ndarray:
    """``compression_modulus`` over 1-D arrays of strips and materials (m, m, Pa, Pa, -), Pa."""
    eta = _eta(nu)
    S = 0.5 * width_m / thickness_m
    x = S * np.sqrt(12.0 * eta)
    small = x < 1e-3
    xs = np.where(small, 1.0, x)  # the series branch never divides by x
    g = np.where(small, 1.0 - 2.0 * x * x / 15.0, 3.0 * (1.0 - np.tanh(xs) / xs) / (xs * xs))
    ec = E / (1.0 - nu * nu) + 4.0 * G * S * S * g
    confined = G / np.where(eta == 0, 1.0, eta)
    return np.where(eta == 0, ec, np.minimum(ec, confined))


def layer_stiffness_arrays(length_m: np.ndarray, rho_big_m: np.ndarray, thickness_m: np.ndarray,
                           tan_alpha: np.ndarray, cos_alpha: np.ndarray, E: np.ndarray, G: np.ndarray,
                           nu: np.ndarray, n_points: int = 24) -> tuple[np.ndarray, ...]:
    """The slice quadrature of ``conical_layer_stiffness`` over 1-D arrays of layers (the array core
    that it and ``webgear.physics.ring_batch`` share; m, -, Pa, -).

    Returns
    -------
    k_axial (N/m), k_torsion (N m/rad), k_radial (N/m), k_tilting (N m/rad), elastic centre (m),
    and the torsion integral per unit G, int k_t'(z) dz / G (m^3; ``radial_shear_stress`` needs it).
    """
    q, w = gauss_nodes(n_points)
    f = lambda v: np.ascontiguousarray(v, dtype=float)  # noqa: E731
    L = f(length_m)
    sums = layer_sums(L, f(rho_big_m), f(thickness_m), f(tan_alpha), f(nu), q, w)
    half = 0.5 * L
    t2 = tan_alpha * tan_alpha
    # the whole layer (slant width L / cos a, normal thickness h cos a) compressed by d sin a
    ec = compression_moduli(L / cos_alpha, thickness_m * cos_alpha, E, G, nu)
    normal = 1.0 + ec / G * t2
    torsion_unit_m3 = half * sums[:, 0]
    m0, m1, m2 = sums[:, 2], sums[:, 3], sums[:, 4]
    # int k_r' (z - z_c)^2 dz = L^2 (m2 - m1^2 / m0) in the moments of q
    k_tilt = G * half * (L * L * (m2 - m1 * m1 / m0) + sums[:, 5] * normal)
    return (G * half * sums[:, 1] * normal, G * torsion_unit_m3 * (1.0 + t2), G * half * m0, k_tilt,
            L * m1 / m0, torsion_unit_m3)


def _slices(length_m: float, rho_big_m: float, cone_angle_rad: float, n: int):
    x, w = np.polynomial.legendre.leggauss(n)
    z = 0.5 * length_m * (x + 1.0)
    return z, 0.5 * length_m * w, rho_big_m - z * math.tan(cone_angle_rad)


def conical_layer_stiffness(length_m: float, rho_big_m: float, thickness_m: float, cone_angle_rad: float,
                            material: Material, n_points: int = 24) -> RadialRingStiffness:
    """Stiffness of a bonded conical layer (radial load path) by quadrature over thin slices.

    Parameters
    ----------
    length_m : float
        Axial length L, m.
    rho_big_m : float
        Bore (bonded inner face) radius at the big end, m.
    thickness_m : float
        Radial layer thickness h, m.
    cone_angle_rad : float
        Inclination a of both bonded faces to the axis, rad.
    material : Material
        G and nu (E for the compression modulus) are used.
    n_points : int
        Gauss-Legendre nodes.
    """
    one = lambda v: np.array([float(v)])  # noqa: E731
    out = layer_stiffness_arrays(one(length_m), one(rho_big_m), one(thickness_m), one(math.tan(cone_angle_rad)),
                                 one(math.cos(cone_angle_rad)), one(material.E), one(material.G),
                                 one(material.nu), n_points)
    k_z, k_t, k_r, k_tilt, zc, _ = (float(v[0]) for v in out)
    return RadialRingStiffness(k_z, k_t, k_r, k_tilt, zc)


def radial_ring_stiffness(ring, material: Material, n_points: int = 24) -> RadialRingStiffness:
    """Radial-path stiffness of the design's ``ElasticRing`` made of ``material``."""
    return conical_layer_stiffness(ring.length_m, ring.big_inner_radius_m, ring.thickness_m,
                                   ring.cone_angle_rad, material, n_points=n_points)


def radial_shear_stress(r_i: np.ndarray, thickness_m: np.ndarray | float, torque_Nm: np.ndarray | float,
                        torsion_unit: np.ndarray | float, cos_alpha: np.ndarray | float) -> np.ndarray:
    """Shear stress at the inner bonded face of the slice at bore radius r_i, Pa:
    |T| k_t'(r_i) / k_t cos(a) / (2 pi r_i^2), with ``torsion_unit`` = int k_t' dz / G (m^3).
    k_t' / r_i^2 = 4 pi r_o^2 / (r_o^2 - r_i^2) grows with r_i (its derivative has the sign of r_i),
    so along a cone it is largest at the big end."""
    per_len = torsion_per_length(r_i, r_i + thickness_m, 1.0)
    return np.abs(torque_Nm) * per_len / torsion_unit * cos_alpha / (2.0 * math.pi * r_i ** 2)


def radial_max_shear_stress(ring, torque_Nm: float, n: int = 65) -> float:
    """Largest shear stress of the bonded layer under torque T, Pa: at the inner bonded face,
    tau(z) = T'(z) cos(a) / (2 pi r_i^2), with T'(z) = T k_t'(z) / k_t the torque per unit length
    a slice carries (all slices twist alike). For a tube: T / (2 pi r_i^2 L)."""
    z = np.linspace(0.0, ring.length_m, n)
    r_i = ring.big_inner_radius_m - z * math.tan(ring.cone_angle_rad)
    _, wq, rq = _slices(ring.length_m, ring.big_inner_radius_m, ring.cone_angle_rad, 24)
    total = float(wq @ torsion_per_length(rq, rq + ring.thickness_m, 1.0))
    return float(np.max(radial_shear_stress(r_i, ring.thickness_m, torque_Nm, total, math.cos(ring.cone_angle_rad))))


def radial_fit_problems(d) -> list[Problem]:
    """Why a design's ring cannot sit radially between its web and rim (empty when it can).

    The layer is bonded inside the rim's bore, so it must be no longer than the rim (the face
    width of one half), and onto a web hub, which must have material outside the web's journal:
    the ring's bore must exceed the journal diameter (the web runs on it, seed Fig. 4)."""
    r, out = d.ring, []
    if r.length_m > d.gear_pair.face_width_m:
        out.append(Problem("ring.length_m", r.length_m,
                           f"must be <= the rim width gear_pair.face_width_m = {d.gear_pair.face_width_m} m: on the "
                           "radial load path the layer is bonded inside the rim's bore", "m"))
    if r.min_aperture_m <= d.bearing.journal.diameter_m:
        out.append(Problem("ring.min_aperture_m", r.min_aperture_m,
                           f"must exceed the web journal diameter bearing.journal.diameter_m = "
                           f"{d.bearing.journal.diameter_m} m: on the radial load path the ring's bore is bonded "
                           "to a web hub outside the journal", "m"))
    return out

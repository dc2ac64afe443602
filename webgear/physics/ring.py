"""Stiffness and damping of the conical elastic ring between rim and web (seed Eq. 25-33).

Geometry (seed Fig. 9). The ring is a conical tube of axial length L and constant radial
wall thickness h whose bore widens from d0/2 at the small end to d0/2 + L tan(alpha) at the
big end. The seed writes rho(z) = rho0 + z tan(alpha) with rho0 = d0/2 - L tan(alpha) while
calling rho0 the *maximum* aperture at the origin; those three statements cannot all hold.
webgear takes the physically consistent reading: the origin is at the big (fixed) end,

    rho(z) = rho_big - z tan(alpha),   rho_big = d0/2 + L tan(alpha),   0 <= z <= L,

so rho(L) = d0/2 is the minimum aperture. Axial and torsional stiffness do not depend on
which end is which; the cantilever bending does (the moment is largest at the fixed end).

Every stiffness is the quadrature (Gauss-Legendre, ``n_points`` nodes) of its compliance
integral with the exact annular section A = pi((rho+h)^2 - rho^2), I = pi/4((rho+h)^4 - rho^4),
J = 2 I:

* axial (seed Eq. 26 with the exact area):      1/k_z = int_0^L dz / (E A(z))
  The seed's Eq. 27, k = 2 pi h E tan(alpha) / ln(rho_big/rho_small), is the thin-wall case
  A = 2 pi rho h of the same integral (``axial_stiffness_seed_eq27``).
* torsional:                                    1/k_t = int_0^L dz / (G J(z))
  The seed's closed form Eq. 28-29 is dimensionally inconsistent: its compliance is
  T / (tan(alpha) pi G h) times a dimensionless bracket, so Delta phi comes out in m^2,
  not rad, where the exact integral has 2 T / (tan(alpha) pi G h^3) times
  ln(u / sqrt(u^2 + h^2)) between the ends, u = 2 rho + h (``torsional_stiffness_exact``).
  For the reference ring Eq. 29 is about 800 times too stiff; it is kept only as
  ``torsional_stiffness_seed_eq29`` to document the discrepancy.
* bending: cantilever of seed Eq. 30 (big end fixed, radial force F at the small end):
      1/k_b = int_0^L (L - z)^2 / (E I(z)) dz  +  int_0^L dz / (kappa(z) G A(z))
  The second (Timoshenko shear) term dominates for a ring as short and thick-walled as the
  reference one; ``shear=False`` gives the seed's Euler-Bernoulli value alone. kappa is
  Cowper's (1966) shear coefficient of a hollow circular section.
* damping (seed Eq. 33): c_j = 2 xi sqrt(k_j M), with M the two-body reduced mass (or
  reduced inertia, in torsion) of the rim and web nodes the ring joins -- the mass of the
  rim-on-ring oscillator, which is what a damping *ratio* is defined against.

alpha = 0 (a plain tube) needs no special case: the quadrature never divides by tan(alpha).

This is the ``ring.load_path = "axial"`` model (the default, the seed's). ``ring_stiffness`` and
``max_shear_stress`` dispatch on the load path, so callers (the summary, the dynamics) need not
know which one a design uses; the radial path is in ``webgear.physics.ring_radial`` (docs/ring.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .errors import InputError, Problem
from .materials import Material
from .ring_kernels import axial_sums, cowper_inverse, gauss_nodes, section
from .ring_radial import RadialRingStiffness, radial_max_shear_stress, radial_ring_stiffness

if TYPE_CHECKING:
    from .design import ElasticRing


@dataclass(frozen=True)
class RingStiffness:
    """Stiffness of one elastic ring: axial N/m, torsional N m/rad, bending (lateral) N/m."""

    axial_N_per_m: float
    torsional_Nm_per_rad: float
    bending_N_per_m: float
    bending_euler_bernoulli_N_per_m: float
    shear_fraction: float
    """Share of the lateral compliance due to shear deformation, -."""


def _sections(rho: np.ndarray, h: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Area, second moment and polar moment of the annulus rho..rho+h (m^2, m^4, m^4)."""
    area, inertia = section(rho, h)
    return area, inertia, 2.0 * inertia


def cowper_kappa(r_in: np.ndarray | float, r_out: np.ndarray | float, nu: np.ndarray | float) -> np.ndarray:
    """Cowper's (1966) shear coefficient of a hollow circular section, -."""
    return 1.0 / cowper_inverse(np.asarray(r_in, float), np.asarray(r_out, float), nu)


def conical_compliances(length_m: np.ndarray, rho_big_m: np.ndarray, thickness_m: np.ndarray,
                        tan_alpha: np.ndarray, E: np.ndarray, G: np.ndarray, nu: np.ndarray,
                        n_points: int = 24, shear: bool = True) -> tuple[np.ndarray, ...]:
    """Compliance integrals of conical tubes, one per entry of the 1-D arrays (the array core that
    ``conical_ring_stiffness`` and ``webgear.physics.ring_batch`` share).

    Parameters
    ----------
    length_m, rho_big_m, thickness_m : ndarray
        L, big-end bore radius and wall thickness h, m.
    tan_alpha : ndarray
        tan of the bore inclination, -.
    E, G : ndarray
        Young's and shear modulus, Pa.
    nu : ndarray
        Poisson's ratio, - (Cowper's coefficient).
    n_points : int
        Gauss-Legendre nodes.
    shear : bool
        Compute the Timoshenko shear term (else it is 0).

    Returns
    -------
    c_axial (m/N), c_torsion (rad/(N m)), c_bending (m/N, Euler-Bernoulli), c_shear (m/N).
    """
    q, w = gauss_nodes(n_points)
    f = lambda v: np.ascontiguousarray(v, dtype=float)  # noqa: E731
    L = f(length_m)
    sums = axial_sums(L, f(rho_big_m), f(thickness_m), f(tan_alpha), f(nu), q, w, shear)
    half = 0.5 * L
    return (half * sums[:, 0] / E, half * sums[:, 1] / G, half * L * L * sums[:, 2] / E, half * sums[:, 3] / G)


def conical_ring_stiffness(length_m: float, rho_big_m: float, thickness_m: float, cone_angle_rad: float,
                           material: Material, shear: bool = True, n_points: int = 24) -> RingStiffness:
    """Stiffness of a conical tube from its dimensions (m, rad) by Gauss quadrature.

    Parameters
    ----------
    length_m : float
        Axial length L, m.
    rho_big_m : float
        Bore radius at the big (fixed) end, m.
    thickness_m : float
        Radial wall thickness h, m.
    cone_angle_rad : float
        Bore inclination alpha, rad (0 for a cylinder).
    material : Material
        E, G and nu are used.
    shear : bool
        Include Timoshenko shear in the bending stiffness.
    n_points : int
        Gauss-Legendre nodes (24 converge to ~1e-12 for the reference ring).
    """
    rho_small = rho_big_m - length_m * math.tan(cone_angle_rad)
    if rho_small < 0:
        raise InputError(Problem("ring.cone_angle_deg", math.degrees(cone_angle_rad),
                                 "closes the bore before the small end", "deg"))
    if n_points < 2:
        raise InputError(Problem("n_points", n_points, "must be >= 2"))
    one = lambda v: np.array([float(v)])  # noqa: E731
    c = conical_compliances(one(length_m), one(rho_big_m), one(thickness_m), one(math.tan(cone_angle_rad)),
                            one(material.E), one(material.G), one(material.nu), n_points, shear)
    c_axial, c_tors, c_bend, c_shear = (float(v[0]) for v in c)
    return RingStiffness(
        axial_N_per_m=1.0 / c_axial,
        torsional_Nm_per_rad=1.0 / c_tors,
        bending_N_per_m=1.0 / (c_bend + c_shear),
        bending_euler_bernoulli_N_per_m=1.0 / c_bend,
        shear_fraction=c_shear / (c_bend + c_shear),
    )


def ring_stiffness(ring: ElasticRing, material: Material, shear: bool = True,
                   n_points: int = 24) -> RingStiffness | RadialRingStiffness:
    """Stiffness of the design's ``ElasticRing`` made of ``material`` on its ``load_path``:
    the seed's axial tube (this module) or the bonded radial layer (``webgear.physics.ring_radial``,
    where ``shear`` has no meaning). Both results carry ``axial_N_per_m``,
    ``torsional_Nm_per_rad`` and ``bending_N_per_m`` (the lateral rim-web spring)."""
    if getattr(ring, "load_path", "axial") == "radial":
        return radial_ring_stiffness(ring, material, n_points=n_points)
    return conical_ring_stiffness(ring.length_m, ring.big_inner_radius_m, ring.thickness_m,
                                  ring.cone_angle_rad, material, shear=shear, n_points=n_points)


# --- the seed's closed forms, kept to test limits and document discrepancies ---------------

def axial_stiffness_seed_eq27(ring: ElasticRing, material: Material) -> float:
    """Seed Eq. 27 (thin-wall axial stiffness), N/m; undefined for alpha = 0 (use E 2 pi rho h / L)."""
    t = math.tan(ring.cone_angle_rad)
    return abs(2 * math.pi * ring.thickness_m * material.E * t
               / math.log(ring.big_inner_radius_m / ring.small_inner_radius_m))


def torsional_stiffness_seed_eq29(ring: ElasticRing, material: Material) -> float:
    """Seed Eq. 29 as printed (with its rho0 = d0/2 - L tan(alpha)), N m/rad. Dimensionally wrong.

    At alpha = 0 (a plain tube, the lower end of the design space) the printed form is 0/0: its
    bracket vanishes with tan(alpha). The value there is the limit alpha -> 0, from the
    bracket's derivative in x = 2 rho0 (dx/dt = -2L):
    pi G h / (2 L [1/(d0 + h) - 2h/(h^2 + (d0 + h)^2)]); below |tan(alpha)| = 1e-6 the printed
    form loses its digits to cancellation, so the limit serves there too."""
    t, h, d0, G, L = math.tan(ring.cone_angle_rad), ring.thickness_m, ring.min_aperture_m, material.G, ring.length_m
    if abs(t) < 1e-6:
        return abs(math.pi * G * h / (2 * L * (1 / (d0 + h) - 2 * h / (h ** 2 + (d0 + h) ** 2))))
    rho0 = d0 / 2 - L * t
    bracket = (math.log((h * d0 + h ** 2) / (2 * h * rho0 + h ** 2))
               - 2 * (math.atan((d0 + h) / h) - math.atan((2 * rho0 + h) / h)))
    return abs(t * math.pi * G * h / bracket)


def axial_stiffness_exact(length_m: float, rho_big_m: float, h: float, alpha: float, E: float) -> float:
    """Closed form of the exact-area axial integral: 2 pi E h tan(a) / ln((2 rho_b + h)/(2 rho_s + h))."""
    if alpha == 0:
        return E * math.pi * h * (2 * rho_big_m + h) / length_m
    t = math.tan(alpha)
    rs = rho_big_m - length_m * t
    return 2 * math.pi * E * h * t / math.log((2 * rho_big_m + h) / (2 * rs + h))


def torsional_stiffness_exact(length_m: float, rho_big_m: float, h: float, alpha: float, G: float) -> float:
    """Closed form of the torsion integral with u = 2 rho + h:
    1/k = 2 / (G pi h^3 tan(a)) [ln(u / sqrt(u^2 + h^2))]_{u_s}^{u_b}."""
    if alpha == 0:
        return G * 0.5 * math.pi * ((rho_big_m + h) ** 4 - rho_big_m ** 4) / length_m
    t = math.tan(alpha)
    f = lambda rho: math.log((2 * rho + h) / math.hypot(2 * rho + h, h))
    rs = rho_big_m - length_m * t
    return G * math.pi * h ** 3 * t / (2.0 * (f(rho_big_m) - f(rs)))


# --- design level: damping, wind-up, stress ------------------------------------------------

@dataclass(frozen=True)
class RingDamping:
    """Viscous damping of one ring, seed Eq. 33: axial N s/m, torsional N m s/rad, bending N s/m."""

    axial_Ns_per_m: float
    torsional_Nms_per_rad: float
    bending_Ns_per_m: float


def ring_damping(k: RingStiffness, damping_ratio: float, mass_kg: float, inertia_kgm2: float) -> RingDamping:
    """c = 2 xi sqrt(k M) for each direction; M the equivalent mass (kg) or inertia (kg m^2)."""
    c = lambda kk, m: 2.0 * damping_ratio * math.sqrt(kk * m)
    return RingDamping(c(k.axial_N_per_m, mass_kg), c(k.torsional_Nm_per_rad, inertia_kgm2),
                       c(k.bending_N_per_m, mass_kg))


def axial_shear_stress(rho: np.ndarray, thickness_m: np.ndarray | float, torque_Nm: np.ndarray | float) -> np.ndarray:
    """Torsional shear stress at the outer surface of the section rho..rho+h, Pa: |T| r_o / J.
    It falls as rho grows (r_o / J ~ 1 / (4 rho^2 h) for a thin wall; d(J / r_o)/d rho > 0 for
    any h), so along a cone it is largest at the small end."""
    _, _, polar = _sections(rho, thickness_m)
    return np.abs(torque_Nm) * (rho + thickness_m) / polar


def max_shear_stress(ring: ElasticRing, torque_Nm: float, n: int = 65) -> float:
    """Largest torsional shear stress of the ring on its load path, Pa: axial path T r_o / J along
    the tube (largest at the small end); radial path see ``ring_radial.radial_max_shear_stress``."""
    if getattr(ring, "load_path", "axial") == "radial":
        return radial_max_shear_stress(ring, torque_Nm, n)
    z = np.linspace(0.0, ring.length_m, n)
    rho = ring.big_inner_radius_m - z * math.tan(ring.cone_angle_rad)
    return float(np.max(axial_shear_stress(rho, ring.thickness_m, torque_Nm)))

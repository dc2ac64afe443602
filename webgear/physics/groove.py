"""Stiffness and damping of the relief-groove shaft sections (seed Fig. 3: k_tp, k_bp, k_bzp
between the pinion halves; k_tg, k_bg, k_bzg between the web halves).

A groove section of outer diameter D, bore d and length l (m) made of the gear material:

* torsion   k_t = G J / l,  J = pi (D^4 - d^4) / 32
* axial     k_z = E A / l,  A = pi (D^2 - d^2) / 4
* lateral   fixed-guided beam (both halves keep their axes parallel, the usual assumption
  for a short shaft between two wheels) with Timoshenko shear:
            1/k_b = l^3 / (12 E I) + l / (kappa G A),  I = J / 2,
  kappa from Cowper (1966). For the reference grooves (l/D = 0.3-0.5) the shear term is
  about 90 % of the compliance, so it cannot be left out (such stubby sections are at the
  edge of beam theory; the number is an estimate, not a finite-element result).
* damping c = 2 xi sqrt(k M), xi the gear material's damping ratio, M the reduced mass
  (inertia in torsion) of the two nodes joined.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .materials import Material
from .ring import cowper_kappa

if TYPE_CHECKING:
    from .design import ReliefGroove


@dataclass(frozen=True)
class GrooveStiffness:
    """A relief groove's shaft-section stiffness: torsion (N m/rad), axial and lateral (N/m)."""
    torsional_Nm_per_rad: float
    axial_N_per_m: float
    lateral_N_per_m: float
    lateral_shear_fraction: float


@dataclass(frozen=True)
class GrooveDamping:
    """A relief groove's damping from its material's damping ratio: torsion (N m s/rad), axial and lateral
    (N s/m)."""
    torsional_Nms_per_rad: float
    axial_Ns_per_m: float
    lateral_Ns_per_m: float


def groove_stiffness(groove: ReliefGroove, material: Material, shear: bool = True) -> GrooveStiffness:
    """Stiffness of a ``ReliefGroove`` (diameter_m, length_m, bore_m) of ``material``."""
    k_t, k_z, k_b, frac = groove_stiffness_arrays(groove.diameter_m, groove.bore_m, groove.length_m,
                                                  material.E, material.G, material.nu, shear)
    return GrooveStiffness(float(k_t), float(k_z), float(k_b), float(frac))


def groove_stiffness_arrays(D, d, l, E, G, nu, shear: bool = True) -> tuple[np.ndarray, ...]:
    """The closed forms of the module docstring on arrays (broadcast): outer diameter ``D``, bore
    ``d`` and length ``l`` (m), moduli ``E``, ``G`` (Pa), Poisson ratio ``nu``. Returns torsional
    (N m/rad), axial and lateral (N/m) stiffness and the lateral shear fraction (-). The one
    implementation of the formulas: ``groove_stiffness`` and ``webgear.physics.statics_batch`` use it."""
    D, d, l = (np.asarray(v, float) for v in (D, d, l))
    area = np.pi * (D ** 2 - d ** 2) / 4
    polar = np.pi * (D ** 4 - d ** 4) / 32
    c_bend = l ** 3 / (12 * E * polar / 2)
    c_shear = l / (cowper_kappa(d / 2, D / 2, nu) * G * area) if shear else np.zeros_like(c_bend)
    return G * polar / l, E * area / l, 1.0 / (c_bend + c_shear), c_shear / (c_bend + c_shear)


def groove_damping(k: GrooveStiffness, damping_ratio: float, mass_kg: float, inertia_kgm2: float) -> GrooveDamping:
    """c = 2 xi sqrt(k M) with the reduced mass (kg) / inertia (kg m^2) of the joined nodes."""
    c = lambda kk, m: 2.0 * damping_ratio * math.sqrt(kk * m)
    return GrooveDamping(c(k.torsional_Nm_per_rad, inertia_kgm2), c(k.axial_N_per_m, mass_kg),
                         c(k.lateral_N_per_m, mass_kg))

"""Tooth stiffness by ISO 6336-1:2006 (method B): single stiffness c' and mesh stiffness c_gamma.

    q'     = 0.04723 + 0.15551/z_n1 + 0.25791/z_n2 - 0.00635 x1 - 0.11654 x1/z_n1
             - 0.00193 x2 - 0.24188 x2/z_n2 + 0.00529 x1^2 + 0.00182 x2^2      (mm um / N)
    c'_th  = 1 / q'
    c'     = c'_th C_M C_R C_B cos(beta)       [ x (F_t K_A / b / 100)^0.25 if F_t K_A / b < 100 N/mm ]
    C_B    = [1 + 0.5 (1.2 - h_fP/m_n)] [1 - 0.02 (20 deg - alpha_n)]
    c_gamma_alpha = c' (0.75 eps_alpha + 0.25),   c_gamma_beta = 0.85 c_gamma_alpha
    z_n    = z / (cos^2(beta_b) cos(beta))       (virtual spur gear of the normal section)

C_M = 0.8 (measured against theoretical stiffness) and C_R = 1 (solid gear blank) as in the
standard. h_fP is the basic-rack dedendum, ``dedendum_coef`` m_n here.

Plane. The stiffnesses are per unit face width with load and deflection along the line of
action in the transverse plane: the normal-section virtual spur gear gives q' per unit length
of tooth (b / cos(beta)); the factor cos(beta) is the standard's approximation of the exact
conversion cos^2(beta_b) / cos(beta) to the transverse plane per unit face width (F_bt = F_n
cos(beta_b), delta_bt = delta_n / cos(beta_b)). It is the plane the standard uses them in (the
dynamic factor works with transverse forces and base radii). Along the normal line of action,
which is where the dynamics' mesh spring acts, the same spring is k_n = k_t / cos^2(beta_b)
(equal strain energy: delta_n = delta_t cos(beta_b)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..errors import InputError, Problem
from .geometry import helical_geometry

if TYPE_CHECKING:
    from ..design import GearPair
    from .geometry import HelicalGeometry


@dataclass(frozen=True)
class IsoStiffness:
    """ISO 6336-1 method B stiffness of one helical half. Per-width values in N/(mm um)."""

    q_prime_mm_um_per_N: float
    single_theoretical_N_per_mm_um: float   # c'_th
    single_N_per_mm_um: float               # c'
    mesh_alpha_N_per_mm_um: float           # c_gamma_alpha
    mesh_beta_N_per_mm_um: float            # c_gamma_beta
    basic_rack_factor: float                # C_B
    line_load_N_per_mm: float | None        # F_t K_A / b used for the low-load factor, if given
    mesh_transverse_N_per_m: float          # c_gamma_alpha * b, transverse plane (ISO's own)
    mesh_normal_N_per_m: float              # the same spring along the normal line of action

    def as_dict(self) -> dict[str, float | None]:
        """The record as a dict of its fields."""
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def q_prime(zn1: float, zn2: float, x1: float, x2: float) -> float:
    """Minimum flexibility of a tooth pair q' (mm um/N), ISO 6336-1 Eq. (72)."""
    return (0.04723 + 0.15551 / zn1 + 0.25791 / zn2 - 0.00635 * x1 - 0.11654 * x1 / zn1
            - 0.00193 * x2 - 0.24188 * x2 / zn2 + 0.00529 * x1 ** 2 + 0.00182 * x2 ** 2)


def iso6336_stiffness(pair: GearPair, line_load_N_per_mm: float | None = None, C_M: float = 0.8,
                      C_R: float = 1.0, geometry: HelicalGeometry | None = None) -> IsoStiffness:
    """ISO 6336-1 method B single and mesh stiffness of one half of ``pair`` (a ``GearPair``).

    Parameters
    ----------
    pair : GearPair
        Geometry of one helical half; ``dedendum_coef`` is the basic-rack dedendum h_fP/m_n.
    line_load_N_per_mm : float, optional
        F_t K_A / b in N/mm. Below 100 N/mm the standard's low-load factor
        (F_t K_A / b / 100)^0.25 is applied; ``None`` applies none (full-load stiffness).
    C_M, C_R : float
        Correction factor (0.8 in the standard) and gear-blank factor (1 for solid blanks), -.
    """
    if line_load_N_per_mm is not None and not (math.isfinite(line_load_N_per_mm) and line_load_N_per_mm > 0):
        raise InputError(Problem("line_load_N_per_mm", line_load_N_per_mm, "must be a finite number > 0", "N/mm"))
    g = helical_geometry(pair) if geometry is None else geometry  # the pair's, when the caller has it
    cb = math.cos(g.base_helix_angle_rad)
    zfac = cb ** 2 * math.cos(g.helix_angle_rad)
    zn1, zn2 = g.teeth_pinion / zfac, g.teeth_gear / zfac
    q = q_prime(zn1, zn2, pair.profile_shift_pinion, pair.profile_shift_gear)
    c_th = 1.0 / q
    C_B = (1 + 0.5 * (1.2 - pair.dedendum_coef)) * (1 - 0.02 * (20.0 - pair.normal_pressure_angle_deg))
    c1 = c_th * C_M * C_R * C_B * math.cos(g.helix_angle_rad)
    if line_load_N_per_mm is not None and line_load_N_per_mm < 100.0:
        c1 *= (line_load_N_per_mm / 100.0) ** 0.25
    c_ga = c1 * (0.75 * g.contact_ratio_transverse + 0.25)
    # 1 N/(mm um) = 1e9 N/m^2; times the face width gives N/m
    k_t = c_ga * 1e9 * g.face_width_m
    return IsoStiffness(q_prime_mm_um_per_N=q, single_theoretical_N_per_mm_um=c_th, single_N_per_mm_um=c1,
                        mesh_alpha_N_per_mm_um=c_ga, mesh_beta_N_per_mm_um=0.85 * c_ga, basic_rack_factor=C_B,
                        line_load_N_per_mm=line_load_N_per_mm, mesh_transverse_N_per_m=k_t,
                        mesh_normal_N_per_m=k_t / cb ** 2)

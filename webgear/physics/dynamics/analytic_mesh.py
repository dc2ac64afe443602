"""Closed-form mesh stiffness models: constant, and proportional to the contact-line length.

These need no tooth contact analysis. ``constant`` is the limit the statics check uses (no
stiffness variation, no transmission error). ``contact_line`` is the classical rigid-tooth
model of helical gears (e.g. Maatar & Velex 1996): the mesh stiffness is proportional to the
total length of the contact lines in the plane of action,

    L(u) = sum_n |{w in [0, b]: 0 <= (u + n) p_bt - w tan(beta_b) <= g_alpha}| / cos(beta_b),

u the mesh-cycle fraction, p_bt the transverse base pitch, g_alpha the path of contact and b the
face width. Its mean is eps_alpha b / cos(beta_b); its peak-to-peak / mean is
min(f_a, 1 - f_a, f_b, 1 - f_b) / (eps_alpha eps_beta) with f the fractional parts of the
contact ratios. Neither model has a transmission error.

The mean stiffness, unless given, is the ISO 6336-1 estimate c_gamma_alpha b with the standard
single stiffness c' = 14 N/(mm um) (ISO 6336-1:2019, 9.3.2, for solid steel spur and helical
gears of the basic rack profile) and c_gamma_alpha = c' (0.75 eps_alpha + 0.25); the
tooth-contact model of ``webgear.physics.mesh`` supersedes it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

import numpy as np

from ..errors import InputError, Problem
from ..mesh.geometry import helical_geometry

if TYPE_CHECKING:
    from ..design import Design, GearPair
    from ..mesh.geometry import HelicalGeometry

C_PRIME_N_PER_M2 = 14e9
"""ISO 6336-1 standard single stiffness, 14 N/(mm um) = 14e9 N/m per m of face width."""


@dataclass(frozen=True)
class MeshHalf:
    """What the dynamics needs of one helical half's mesh.

    ``stiffness(phi)`` and ``te(phi)`` take the mesh phase phi = w_m t (rad, any shape) and
    include this half's stagger; stiffness in N/m and TE in m, both along the normal line of
    action.
    """

    km_N_per_m: float
    stiffness: Callable[[np.ndarray], np.ndarray]
    te: Callable[[np.ndarray], np.ndarray]
    te_mean_m: float
    source: str


def iso_mean_stiffness(pair: GearPair, geometry: HelicalGeometry | None = None) -> float:
    """c_gamma_alpha b with c' = 14 N/(mm um), N/m (``geometry``: the pair's, when the caller has it)."""
    g = helical_geometry(pair) if geometry is None else geometry
    return C_PRIME_N_PER_M2 * (0.75 * g.contact_ratio_transverse + 0.25) * pair.face_width_m


def contact_line_length(pair: GearPair, u: np.ndarray) -> np.ndarray:
    """Total contact-line length (m) in the plane of action at mesh-cycle fraction ``u``."""
    g = helical_geometry(pair)
    pbt, ga, b, bb = g.transverse_base_pitch_m, g.path_of_contact_m, pair.face_width_m, g.base_helix_angle_rad
    t = math.tan(bb)
    u = np.asarray(u, dtype=float) % 1.0
    n_lo = -1
    n_hi = int(math.ceil((ga + b * t) / pbt)) + 1
    total = np.zeros_like(u)
    for n in range(n_lo, n_hi + 1):
        s0 = (u + n) * pbt  # where line n crosses w = 0
        w_lo = np.maximum(0.0, (s0 - ga) / t)
        w_hi = np.minimum(b, s0 / t)
        total += np.maximum(0.0, w_hi - w_lo)
    return total / math.cos(bb)


def analytic_mesh(design: Design, shape: str = "contact_line", km_N_per_m: float | None = None,
                  geometry: HelicalGeometry | None = None) -> tuple[MeshHalf, MeshHalf]:
    """The two halves of a closed-form mesh model ('constant' or 'contact_line').

    Half 2 lags half 1 by the stagger: its teeth are turned by ``stagger_deg`` of pinion
    rotation, i.e. by stagger_deg z1 / 360 of a mesh cycle.
    """
    if shape not in ("constant", "contact_line"):
        raise InputError(Problem("options.mesh", shape, "must be 'ltca', 'contact_line' or 'constant'"))
    pair = design.gear_pair
    g = helical_geometry(pair) if geometry is None else geometry
    km = iso_mean_stiffness(pair, g) if km_N_per_m is None else float(km_N_per_m)
    if not km > 0:
        raise InputError(Problem("km_N_per_m", km, "must be > 0", "N/m"))
    mean_len = g.contact_ratio_transverse * pair.face_width_m / math.cos(g.base_helix_angle_rad)
    zero = lambda phi: np.zeros_like(np.asarray(phi, dtype=float))
    halves = []
    for shift in (0.0, pair.stagger_deg * pair.teeth_pinion / 360.0):
        if shape == "constant":
            k = lambda phi: np.full_like(np.asarray(phi, dtype=float), km)
        else:
            k = (lambda s: lambda phi: km * contact_line_length(pair, np.asarray(phi) / (2 * math.pi) - s)
                 / mean_len)(shift)
        halves.append(MeshHalf(km, k, zero, 0.0, f"analytic {shape}"))
    return halves[0], halves[1]

"""Axial compliance between the two helical halves: what lets a herringbone pair share its load.

A load difference dF = F_1 - F_2 between the halves leaves a net axial force dF sin(beta_b)
on the pinion and the opposite one on the gear rims (the halves have opposite hands, so their
axial components cancel only when the loads are equal). The pinion and the gear then move
apart axially as rigid sets (their common mode), and that relative motion dz changes the two
mesh deflections by -+ sin(beta_b) dz: it relieves the heavier half. The more compliant this
path, the better the two halves share a timing error or a torsional wind-up.

In statics the common-mode displacements follow from the supports alone, whatever the
grooves between the halves do (their axial springs carry only the differential mode):

* pinion: both half nodes have a locating spring k_p (``bearing.pinion_axial``), so the
  average axial position is F_net / (2 k_p); a floating pinion (squeeze-film plates, no
  static stiffness) has infinite compliance here and shares its load exactly;
* gear: each rim hangs on its ring (axial stiffness k_r, infinite for a rigid joint) and each
  web on its support k_w (``bearing.web_axial``), so the rims' average moves by
  F_net / 2 (1/k_w + 1/k_r).

``tests/validation/test_axial_compliance.py`` checks these against the full model's static
solve.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .design import Design
from .mesh.geometry import helical_geometry
from .ring import ring_stiffness


@dataclass(frozen=True)
class AxialCompliance:
    """Common-mode axial compliances of the pinion and the gear, m/N (``inf``: floating)."""

    pinion_m_per_N: float
    gear_support_m_per_N: float
    gear_ring_m_per_N: float
    sin_base_helix: float

    @property
    def gear_m_per_N(self) -> float:
        """The gear side's axial compliance, m/N: its support and its ring in series."""
        return self.gear_support_m_per_N + self.gear_ring_m_per_N

    @property
    def total_m_per_N(self) -> float:
        """The axial compliance between the two mesh halves, m/N: pinion side plus gear side."""
        return self.pinion_m_per_N + self.gear_m_per_N

    def share(self, part: str) -> float:
        """Fraction of the total compliance in ``part`` ('pinion', 'gear_support' or
        'gear_ring'); 0 for every part but the pinion when the pinion floats."""
        value = {"pinion": self.pinion_m_per_N, "gear_support": self.gear_support_m_per_N,
                 "gear_ring": self.gear_ring_m_per_N}[part]
        if math.isinf(self.total_m_per_N):
            return 1.0 if math.isinf(value) else 0.0
        return value / self.total_m_per_N

    @property
    def load_sharing_compliance_m_per_N(self) -> float:
        """2 sin^2(beta_b) C_total: the compliance this path adds in series with the meshes'
        against a difference of their deflections, m/N."""
        return 2.0 * self.sin_base_helix ** 2 * self.total_m_per_N


def axial_compliance(design: Design) -> AxialCompliance:
    """The common-mode axial compliances of ``design`` (see the module docstring)."""
    pa = design.bearing.pinion_axial
    c_p = math.inf if pa is None else 1.0 / (2.0 * pa.stiffness_N_per_m)
    c_w = 1.0 / (2.0 * design.bearing.web_axial.stiffness_N_per_m)
    mat = design.ring_material
    c_r = 0.0 if mat is None else 1.0 / (2.0 * ring_stiffness(design.ring, mat).axial_N_per_m)
    s = math.sin(helical_geometry(design.gear_pair).base_helix_angle_rad)
    return AxialCompliance(c_p, c_w, c_r, s)

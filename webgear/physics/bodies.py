"""Masses and polar inertias of the lumped nodes, from geometry and density.

Following the seed's lumping rule (the mass of a shaft section between two nodes is
shared equally by the nodes at its ends; the web, isolation plate and elastic ring form
one node):

* pinion half: solid cylinder of the reference diameter d_1 and face width b (the usual
  equivalent body of a toothed wheel: the teeth fill about half of the tooth-height
  annulus), minus the pinion bore, plus half of the pinion relief-groove section;
* gear rim: annulus from the ring's largest outer radius to the reference radius d_2/2,
  width b;
* web node: ``web.mass_kg * web.mass_factor`` (inertia likewise) plus the ring's own mass
  and inertia plus half of the gear relief-groove section.

Optional ``pinion_mass_kg`` / ``rim_mass_kg`` (and inertias) in ``[gear_pair]`` override
the geometric values.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .mesh.geometry import HelicalGeometry, helical_geometry

if TYPE_CHECKING:
    from .design import Design


@dataclass(frozen=True)
class Body:
    """A lumped node: mass kg, polar inertia kg m^2."""

    mass_kg: float
    inertia_kgm2: float


def annulus(rho: float, r_out: float, r_in: float, length: float) -> Body:
    """Hollow cylinder of density rho kg/m^3, radii m, length m."""
    m = rho * math.pi * (r_out ** 2 - r_in ** 2) * length
    return Body(m, 0.5 * m * (r_out ** 2 + r_in ** 2))


def ring_body(design: Design) -> Body:
    """Mass and polar inertia of one elastic ring (exact conical annulus, Gauss quadrature)."""
    mat = design.ring_material
    if mat is None:
        return Body(0.0, 0.0)
    r = design.ring
    x, w = np.polynomial.legendre.leggauss(16)
    z = 0.5 * r.length_m * (x + 1.0)
    rho_z = r.big_inner_radius_m - z * math.tan(r.cone_angle_rad)
    ro = rho_z + r.thickness_m
    area = math.pi * (ro ** 2 - rho_z ** 2)
    jp = 0.5 * math.pi * (ro ** 4 - rho_z ** 4)
    half = 0.5 * r.length_m
    return Body(mat.rho * half * float(w @ area), mat.rho * half * float(w @ jp))


def pinion_half(design: Design, geometry: HelicalGeometry | None = None) -> Body:
    """The pinion half's mass and inertia (``geometry``: the pair's ``helical_geometry``, when the
    caller has it)."""
    gp = design.gear_pair
    if gp.pinion_mass_kg is not None and gp.pinion_inertia_kgm2 is not None:
        return Body(gp.pinion_mass_kg, gp.pinion_inertia_kgm2)
    g = helical_geometry(gp) if geometry is None else geometry
    rho = design.gear_material.rho
    gr = design.groove.pinion
    wheel = annulus(rho, g.reference_diameter_pinion_m / 2, gr.bore_m / 2, gp.face_width_m)
    shaft = annulus(rho, gr.diameter_m / 2, gr.bore_m / 2, gr.length_m / 2)
    m = gp.pinion_mass_kg if gp.pinion_mass_kg is not None else wheel.mass_kg + shaft.mass_kg
    j = gp.pinion_inertia_kgm2 if gp.pinion_inertia_kgm2 is not None else wheel.inertia_kgm2 + shaft.inertia_kgm2
    return Body(m, j)


def gear_rim(design: Design, geometry: HelicalGeometry | None = None) -> Body:
    """The gear rim's mass and inertia (``geometry`` as for ``pinion_half``)."""
    gp = design.gear_pair
    if gp.rim_mass_kg is not None and gp.rim_inertia_kgm2 is not None:
        return Body(gp.rim_mass_kg, gp.rim_inertia_kgm2)
    g = helical_geometry(gp) if geometry is None else geometry
    rim = annulus(design.gear_material.rho, g.reference_diameter_gear_m / 2,
                  design.ring.outer_diameter_m / 2, gp.face_width_m)
    return Body(gp.rim_mass_kg if gp.rim_mass_kg is not None else rim.mass_kg,
                gp.rim_inertia_kgm2 if gp.rim_inertia_kgm2 is not None else rim.inertia_kgm2)


def web_node(design: Design) -> Body:
    """The mass and polar inertia of one gear web node: the web and plate (times ``mass_factor``), one
    elastic ring and half the gear's relief-groove section."""
    w = design.web
    gr = design.groove.gear
    shaft = annulus(design.gear_material.rho, gr.diameter_m / 2, gr.bore_m / 2, gr.length_m / 2)
    ring = ring_body(design)
    return Body(w.mass_kg * w.mass_factor + ring.mass_kg + shaft.mass_kg,
                w.inertia_kgm2 * w.mass_factor + ring.inertia_kgm2 + shaft.inertia_kgm2)


def reduced(a: float, b: float) -> float:
    """Two-body reduced mass (or inertia) a b / (a + b)."""
    return a * b / (a + b)

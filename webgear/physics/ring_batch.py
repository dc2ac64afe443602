"""The exact ring quantities of a batch of designs, vectorised over columns.

``exact_quantities(base, X)`` gives, for every row of a batch ``X`` (dotted design keys -> 1-D
arrays, see ``webgear.physics.ring_batch_columns``), what ``webgear.physics.datagen.response.analytic_of`` gives
for the Design ``design_of(base, row)``: ring stiffnesses, static wind-up, largest shear stress and
its margin, on each row's load path -- plus what the campaigns' exact constraints need:
the spline clearance, the ring's outer diameter and its rim backup ratio, the allowable stress.
``feasibility(base, X)`` says which rows are designs that can be built (``webgear.physics.ring_batch_fit``).

Nothing is learned or approximated: the arrays run the same code as the per-design path. The
quadratures are the scalar functions' own array cores (``webgear.physics.ring.conical_compliances``,
``webgear.physics.ring_radial.layer_stiffness_arrays``: the same Gauss-Legendre nodes, Cowper's shear
coefficient, the same slices); torque, wind-up and margin are ``ring_summary``'s expressions. One
difference of method, exact in arithmetic: ``max_shear_stress`` scans 65 points along the ring
for the largest stress; here it is evaluated where it lies -- the small end on the axial path,
the big end on the radial one, both proved monotone in ``axial_shear_stress`` /
``radial_shear_stress`` -- which the scan also samples exactly (z = L and z = 0).

The quantities of a row that cannot be built (a ring that reaches the root circle) are those of
its geometry; mask them with ``feasibility``. A row outside the formulas' domain (a length <= 0,
a modulus <= 0, nu outside (-1, 0.5), a rigid ring) raises ``InputError`` naming the key.

Agreement with the per-design path and speed: tests/unit/test_ring_batch.py, benchmarks/ring_batch.py.
"""

from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np

from .errors import InputError, Problem
from .mesh.geometry import helical_geometry
from .ring import axial_shear_stress, conical_compliances
from .ring_batch_columns import Columns, columns
from .ring_batch_fit import feasibility, feasibility_of
from .ring_radial import layer_stiffness_arrays, radial_shear_stress

__all__ = ["EXACT_OUTPUTS", "exact_batch", "exact_quantities", "feasibility"]

EXACT_OUTPUTS = {
    "ring_axial_stiffness_N_per_m": "N/m", "ring_torsional_stiffness_Nm_per_rad": "N m/rad",
    "ring_lateral_stiffness_N_per_m": "N/m", "ring_static_windup_rad": "rad",
    "ring_max_shear_stress_Pa": "Pa", "ring_shear_stress_margin": "-",
    # for the campaigns' exact constraints
    "ring_allowable_shear_stress_Pa": "Pa", "ring_spline_clearance_rad": "rad",
    "ring_outer_diameter_m": "m", "ring_rim_backup_ratio": "-", "ring_torque_Nm": "N m",
}
"""The keys of ``exact_quantities``: ``webgear.physics.datagen.response.ANALYTIC_OUTPUTS`` first."""

def exact_quantities(base: Any, X: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """The exact ring quantities of every row of ``X`` on ``base`` (a ``webgear.physics.design.Design``).

    Parameters
    ----------
    base : Design
        The design the rows vary; keys ``X`` leaves out take its values.
    X : mapping of str to 1-D array
        Columns of one length: ``ring.length_m`` (m), ``ring.min_aperture_m`` (m),
        ``ring.thickness_m`` (m), ``ring.cone_angle_deg`` (deg), ``ring.load_path`` ('axial' or
        'radial'), ``ring.spline_engage_load_ratio`` (-), ``operating.speed_rpm`` (rpm),
        ``operating.power_kW`` (kW), the ring material as names ``ring.material`` or as the five
        virtual columns ``material.*`` (Pa, -, kg/m^3, -, -), and the keys that do not enter the
        ring (grooves, web, timing error), accepted so that one batch serves both functions.

    Returns
    -------
    dict of str to ndarray
        ``EXACT_OUTPUTS`` (SI units in the keys); the spline clearance is the wind-up at which the
        spline engages, ``spline_engage_load_ratio`` x the wind-up at the row's torque, and the rim
        backup ratio is ring_summary's (gear root circle - ring outer diameter) / 2 over the tooth depth.
    """
    return quantities_of(columns(base, X), base)


def exact_batch(base: Any, X: Mapping[str, Any], mesh: str = "ltca") -> tuple[dict[str, np.ndarray], np.ndarray,
                                                                              np.ndarray]:
    """``exact_quantities`` and ``feasibility`` of one batch, its columns checked once:
    (quantities, ok, reason)."""
    c = columns(base, X)
    return (quantities_of(c, base), *feasibility_of(c, base, mesh))


def quantities_of(c: Columns, base: Any) -> dict[str, np.ndarray]:
    """``exact_quantities`` of checked columns (``webgear.physics.ring_batch_columns.columns``)."""
    _domain(c)
    n = c.n
    b = lambda v: np.broadcast_to(np.asarray(v, float), (n,))  # noqa: E731
    L, d0, h = b(c.value("ring.length_m")), b(c.value("ring.min_aperture_m")), b(c.value("ring.thickness_m"))
    alpha = np.radians(b(c.value("ring.cone_angle_deg")))
    tan_a, cos_a = np.tan(alpha), np.cos(alpha)
    rho_big = 0.5 * d0 + L * tan_a  # ElasticRing.big_inner_radius_m
    E, G, nu = b(c.E), b(c.G), b(c.nu)
    radial = np.broadcast_to(np.asarray(c.radial, bool), (n,))
    k_ax, k_t, k_lat, tau_unit = (np.empty(n) for _ in range(4))
    for path, rows in (("axial", np.flatnonzero(~radial)), ("radial", np.flatnonzero(radial))):
        i = rows
        args = (L[i], rho_big[i], h[i], tan_a[i])
        if path == "axial":
            ca, ct, cb, cs = conical_compliances(*args, E[i], G[i], nu[i])
            k_ax[i], k_t[i], k_lat[i] = 1.0 / ca, 1.0 / ct, 1.0 / (cb + cs)
        else:
            k_ax[i], k_t[i], k_lat[i], _, _, tau_unit[i] = layer_stiffness_arrays(*args, cos_a[i], E[i], G[i], nu[i])
    torque = _ring_torque(c, base)
    windup = torque / k_t
    tau = np.where(radial,
                   radial_shear_stress(rho_big, h, torque, np.where(radial, tau_unit, 1.0), cos_a),
                   axial_shear_stress(rho_big - L * tan_a, h, torque))
    allowable = b(c.allowable)
    g = helical_geometry(base.gear_pair)
    outer = 2.0 * (rho_big + h)
    depth = (base.gear_pair.addendum_coef + base.gear_pair.dedendum_coef) * base.gear_pair.normal_module_m
    out = {"ring_axial_stiffness_N_per_m": k_ax, "ring_torsional_stiffness_Nm_per_rad": k_t,
           "ring_lateral_stiffness_N_per_m": k_lat, "ring_static_windup_rad": windup,
           "ring_max_shear_stress_Pa": tau, "ring_shear_stress_margin": allowable / tau - 1.0,
           "ring_allowable_shear_stress_Pa": allowable,
           "ring_spline_clearance_rad": c.value("ring.spline_engage_load_ratio") * windup,
           "ring_outer_diameter_m": outer, "ring_rim_backup_ratio": (g.root_diameter_gear_m - outer) / 2 / depth,
           "ring_torque_Nm": torque}
    return {k: np.array(np.broadcast_to(v, (n,)), dtype=float) for k, v in out.items()}


def _ring_torque(c: Columns, base: Any) -> np.ndarray | float:
    """``design_torques(d)["ring_torque_Nm"]`` with ``Operating.input_torque_Nm``'s own expression, N m."""
    speed_rad_per_s = c.value("operating.speed_rpm") * 2.0 * math.pi / 60.0
    t_in = c.value("operating.power_kW") * 1e3 / speed_rad_per_s
    return t_in * base.gear_pair.gear_ratio / 2


def _domain(c: Columns) -> None:
    """Raise ``InputError`` for the first key whose rows lie outside the ring formulas' domain."""
    checks = [("ring.length_m", c.value("ring.length_m"), lambda v: v > 0, "must be > 0", "m"),
              ("ring.min_aperture_m", c.value("ring.min_aperture_m"), lambda v: v > 0, "must be > 0", "m"),
              ("ring.thickness_m", c.value("ring.thickness_m"), lambda v: v > 0, "must be > 0", "m"),
              ("ring.cone_angle_deg", c.value("ring.cone_angle_deg"), lambda v: (v >= 0) & (v < 30), "must be in [0, 30)",
               "deg"),
              ("operating.speed_rpm", c.value("operating.speed_rpm"), lambda v: v > 0, "must be > 0", "rpm"),
              ("operating.power_kW", c.value("operating.power_kW"), lambda v: v > 0, "must be > 0", "kW"),
              ("ring.material", c.rigid, lambda v: ~v, f"has no ring quantities when it is 'rigid' (no ring)", "-"),
              ("material.youngs_modulus_Pa", c.E, lambda v: v > 0, "must be > 0", "Pa"),
              ("material.poisson_ratio", c.nu, lambda v: (v > -1) & (v < 0.5), "must be in (-1, 0.5)", "-"),
              ("material.allowable_shear_strain", c.allowable, lambda v: v > 0, "must be > 0", "-")]
    for key, v, ok, allowed, unit in checks:
        good = np.asarray(ok(np.asarray(v)))
        if not good.all():
            bad = np.broadcast_to(~good, (c.n,)) if good.ndim else np.ones(c.n, bool)
            i = int(np.argmax(bad))
            shown = np.broadcast_to(np.asarray(v), (c.n,))[i]
            raise InputError(Problem(key, shown.item() if hasattr(shown, "item") else shown,
                                     f"{allowed} for the exact ring quantities (row {i}, {int(bad.sum())} rows)", unit))

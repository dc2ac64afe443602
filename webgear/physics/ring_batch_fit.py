"""Which rows of a batch are designs that can be built, vectorised (``webgear.physics.ring_batch``).

A row is infeasible exactly when the per-design path of a dataset point refuses it
(``webgear.physics.datagen.response_run.evaluate_points``): ``design_of`` raises (the field checks of the
sections the batch varies, ``webgear.physics.fit.fit_problems``, ``ring_radial.radial_fit_problems``), or
the model cannot be built -- the fillet-foundation mesh model clamps the gear body at the ring's
outer radius (``webgear.physics.mesh.stiffness.body_radii_m``) and refuses a root-to-clamp ratio whose
Sainsot form is not positive definite (``webgear.physics.mesh.tooth.VirtualTooth``); the pinion's clamp
is the journal, which a batch does not vary, so its check is the base's. Each check names the key
the per-design error names, so a reason lists the same fields as the design's ``DesignError``.

Not covered: a learned bearing refusing an operating point outside its training range (that is
the bearing model's range, not geometry) and solver failures.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any, Mapping

import numpy as np

from .errors import InputError
from .mesh.geometry import helical_geometry
from .ring_batch_columns import Columns, columns


def feasibility(base: Any, X: Mapping[str, Any], mesh: str = "ltca") -> tuple[np.ndarray, np.ndarray]:
    """Whether each row of ``X`` on ``base`` is a design that can be built, and why not.

    Parameters
    ----------
    base : Design
        The design the rows vary (``webgear.physics.ring_batch.exact_quantities`` for the keys of ``X``).
    X : mapping of str to 1-D array
        The batch's columns.
    mesh : str
        The model's mesh (``ModelOptions.mesh``): 'ltca' adds the fillet-foundation check.

    Returns
    -------
    ok : ndarray of bool
    reason : ndarray of object
        None where ok, else "key: what is wrong" for every failed check, joined by "; ".
    """
    return feasibility_of(columns(base, X), base, mesh)


def feasibility_of(c: Columns, base: Any, mesh: str = "ltca") -> tuple[np.ndarray, np.ndarray]:
    """``feasibility`` of checked columns (``webgear.physics.ring_batch_columns.columns``)."""
    checks = _checks(c, base, mesh)
    code = np.zeros(c.n, dtype=np.int64)
    for bit, (_, fails) in enumerate(checks):
        fails = np.asarray(fails, bool)
        if fails.ndim:
            code += fails * np.int64(1 << bit)
        elif fails:  # a check the batch does not vary fails every row
            code += np.int64(1 << bit)
    ok = code == 0
    reason = np.full(c.n, None, dtype=object)
    bad = np.flatnonzero(~ok)
    if len(bad):
        codes, inverse = np.unique(code[bad], return_inverse=True)
        texts = np.array(["; ".join(t for bit, (t, _) in enumerate(checks) if int(k) >> bit & 1) for k in codes],
                         dtype=object)
        reason[bad] = texts[inverse]
    return ok, reason


def _checks(c: Columns, base: Any, mesh: str) -> list[tuple[str, Any]]:
    """(reason, failing rows) of every check; the reason starts with the key the design names."""
    v, d = c.value, base
    g = helical_geometry(d.gear_pair)
    L, d0, h, deg = v("ring.length_m"), v("ring.min_aperture_m"), v("ring.thickness_m"), v("ring.cone_angle_deg")
    tan_a = np.tan(np.radians(deg))
    rho_big = 0.5 * d0 + L * tan_a
    outer = 2.0 * (rho_big + h)
    e = d.gear_pair.errors
    closed = np.abs(v("gear_pair.errors.timing_error_m")) + 2.0 * (e.runout_pinion_m + e.runout_gear_m)
    out = [(f"ring.{k}: must be > 0", v(f"ring.{k}") <= 0) for k in ("length_m", "min_aperture_m", "thickness_m")]
    out += [("ring.cone_angle_deg: must be in [0, 30)", (deg < 0) | (deg >= 30)),
            ("ring.spline_engage_load_ratio: must be in [1, 10]",
             (v("ring.spline_engage_load_ratio") < 1) | (v("ring.spline_engage_load_ratio") > 10))]
    for gr in ("pinion", "gear"):
        out += [(f"groove.{gr}.diameter_m: must be > 0", v(f"groove.{gr}.diameter_m") <= 0),
                (f"groove.{gr}.length_m: must be > 0", v(f"groove.{gr}.length_m") <= 0),
                (f"groove.{gr}.bore_m: must be >= 0", v(f"groove.{gr}.bore_m") < 0),
                (f"groove.{gr}.bore_m: must be < diameter_m", v(f"groove.{gr}.bore_m") >= v(f"groove.{gr}.diameter_m"))]
    mf = v("web.mass_factor")
    out += [("web.mass_factor: must be in [0.001, 1000.0]", (mf < 1e-3) | (mf > 1e3)),
            ("operating.power_kW: must be > 0", v("operating.power_kW") <= 0),
            ("operating.speed_rpm: must be > 0", v("operating.speed_rpm") <= 0),
            (f"gear_pair.errors.timing_error_m: closes the backlash: |timing_error_m| + 2 (runout_pinion_m + runout_gear_m) "
             f"must be < backlash_m = {d.gear_pair.backlash_m * 1e6:.3f} um (the pair would bind)",
             (closed >= d.gear_pair.backlash_m) & (closed > 0))]
    out += _material_checks(c)
    root_g, root_p, journal = g.root_diameter_gear_m, g.root_diameter_pinion_m, d.bearing.journal.diameter_m
    out += [(f"ring.thickness_m: makes the ring's outer diameter (big end) reach the gear root circle "
             f"{root_g * 1e3:.3f} mm: the ring must fit inside the rim", outer >= root_g),
            (f"ring.length_m: must be <= the rim width gear_pair.face_width_m = {d.gear_pair.face_width_m} m: on the "
             "radial load path the layer is bonded inside the rim's bore", c.radial & (L > d.gear_pair.face_width_m)),
            (f"ring.min_aperture_m: must exceed the web journal diameter bearing.journal.diameter_m = {journal} m: on "
             "the radial load path the ring's bore is bonded to a web hub outside the journal", c.radial & (d0 <= journal)),
            ("ring.min_aperture_m: must exceed the web bore groove.gear.bore_m", d0 <= v("groove.gear.bore_m"))]
    for gr, root in (("pinion", root_p), ("gear", root_g)):
        out.append((f"groove.{gr}.diameter_m: must be < the {gr} root diameter {root * 1e3:.3f} mm (a relief groove "
                    "is cut below the teeth)", v(f"groove.{gr}.diameter_m") >= root))
    out += [(f"groove.pinion.bore_m: must be < the journal diameter bearing.journal.diameter_m = {journal}",
             v("groove.pinion.bore_m") >= journal),
            ("bearing.thrust.inner_radius_m: must exceed the pinion bore radius",
             d.bearing.thrust.inner_radius_m <= 0.5 * v("groove.pinion.bore_m")),
            ("ring.cone_angle_deg: closes the bore before the small end", ~c.radial & (rho_big - L * tan_a < 0))]
    if mesh == "ltca":
        out += _mesh_checks(d, outer)
    return out


def _material_checks(c: Columns) -> list[tuple[str, Any]]:
    """``Material``'s checks of the ring material (a library material passes them all)."""
    key = "materials.virtual." if "material.youngs_modulus_Pa" in c.given else "ring.material."
    rigid = c.rigid
    with np.errstate(invalid="ignore"):  # a rigid row's properties are NaN: it has no material
        return [(f"{key}density_kg_per_m3: must be > 0", ~rigid & ~(np.asarray(c.density) > 0)),
                (f"{key}youngs_modulus_Pa: must be > 0", ~rigid & ~(np.asarray(c.E) > 0)),
                (f"{key}shear_modulus_Pa: must be > 0", ~rigid & ~(np.asarray(c.G) > 0)),
                (f"{key}poisson_ratio: must be in (-1, 0.5) for a stable isotropic solid",
                 ~rigid & ~((np.asarray(c.nu) > -1) & (np.asarray(c.nu) < 0.5))),
                (f"{key}damping_ratio: must be in [0, 1)",
                 ~rigid & ~((np.asarray(c.damping) >= 0) & (np.asarray(c.damping) < 1))),
                (f"{key}allowable_shear_stress_Pa: must be > 0", ~rigid & ~(np.asarray(c.allowable) > 0))]


def _mesh_checks(d: Any, outer_diameter_m: np.ndarray | float) -> list[tuple[str, Any]]:
    """The clamp checks of the LTCA's fillet-foundation model (``body_radii_m``, ``VirtualTooth``)."""
    g = helical_geometry(d.gear_pair)
    r1, r2 = 0.5 * d.bearing.journal.diameter_m, 0.5 * outer_diameter_m
    rf_p, rf_g = 0.5 * g.root_diameter_pinion_m, 0.5 * g.root_diameter_gear_m
    out = [(f"bearing.journal.diameter_m: must be < the pinion root diameter {2 * rf_p * 1e3:.4f} mm: the mesh model "
            "clamps the pinion body there (fillet foundation)", not 2 * r1 < 2 * rf_p)]
    if 2 * r1 < 2 * rf_p:
        out.append(("root_to_bore_ratio: the pinion's puts the fillet-foundation formula outside its range",
                    not _fillet_ok(d, "pinion", np.array([rf_p / r1]))[0]))
    r2a = np.atleast_1d(np.asarray(r2, float))
    with np.errstate(divide="ignore"):
        fails = (r2a < rf_g) & ~_fillet_ok(d, "gear", rf_g / r2a)
    out.append(("root_to_bore_ratio: the gear body clamped at the ring's outer radius puts the fillet-foundation "
                "formula outside its range", fails if np.ndim(r2) else bool(fails[0])))
    return out


def _fillet_ok(d: Any, which: str, h_fi: np.ndarray) -> np.ndarray:
    """Sainsot's form [[L, M/2, 0], [M/2, P, 0], [0, 0, P Q]] positive definite at h_fi = r_f / r_clamp
    (``VirtualTooth``'s check, by its eigenvalues in closed form)."""
    from .mesh.tooth import SAINSOT
    theta = _theta_f(d.gear_pair, d.gear_material.E, d.gear_material.nu, which)
    basis = np.stack([np.full_like(h_fi, 1 / theta ** 2), h_fi ** 2, h_fi / theta, np.full_like(h_fi, 1 / theta),
                      h_fi, np.ones_like(h_fi)])
    Ls, Ms, Ps, Qs = SAINSOT @ basis
    lam_2x2 = 0.5 * (Ls + Ps) - np.hypot(0.5 * (Ls - Ps), 0.5 * Ms)
    return (h_fi > 1.0) & (lam_2x2 > 0) & (Ps * Qs > 0)


@lru_cache(maxsize=16)
def _theta_f(pair: Any, E: float, nu: float, which: str) -> float:
    """The fillet angle theta_f of a gear's virtual tooth (``VirtualTooth.S_f`` / (2 r_f)), rad."""
    from .mesh.tooth import VirtualTooth
    g = helical_geometry(pair)
    z, x = (g.teeth_pinion, pair.profile_shift_pinion) if which == "pinion" else (g.teeth_gear, pair.profile_shift_gear)
    common = dict(normal_module_m=g.normal_module_m, normal_pressure_angle_rad=g.normal_pressure_angle_rad,
                  helix_angle_rad=g.helix_angle_rad, base_helix_angle_rad=g.base_helix_angle_rad,
                  addendum_coef=pair.addendum_coef, dedendum_coef=pair.dedendum_coef, E_Pa=E, nu=nu)
    for ratio in (1.5, 1.1, 2.0, 3.0, 1.01):  # theta_f does not depend on it; one that passes the check
        try:
            tooth = VirtualTooth(z, x, root_to_bore_ratio=ratio, **common)
        except InputError:
            continue
        return tooth.S_f / (2 * tooth.rf)  # of the virtual tooth's root circle, as VirtualTooth has it
    return math.nan  # no ratio passes: every clamp fails

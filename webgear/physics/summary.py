"""Every derived quantity of a design in one nested dict (SI, unit in each key).

This is what ``webgear design show`` prints and what ``--json`` returns. Nothing here is
stored on the design: it is all recomputed from the design and the component modules.
"""

from __future__ import annotations

import math
from typing import Any

from . import __version__
from .axial import axial_compliance
from .bodies import gear_rim, pinion_half, reduced, ring_body, web_node
from .design import Design
from .groove import groove_damping, groove_stiffness
from .mesh.geometry import helical_geometry
from .ring import max_shear_stress, ring_damping, ring_stiffness, torsional_stiffness_seed_eq29


def design_torques(d: Design) -> dict[str, float]:
    """Mean torques, N m: the input, each pinion half, the output, each ring (its half's share)."""
    t_in = d.operating.input_torque_Nm
    t_out = t_in * d.gear_pair.gear_ratio  # a reducer's mean torques balance with z2/z1
    return {"input_torque_Nm": t_in, "pinion_half_torque_Nm": t_in / 2,
            "output_torque_Nm": t_out, "ring_torque_Nm": t_out / 2}


def ring_summary(d: Design) -> dict[str, Any]:
    """Stiffness, damping, wind-up, stress and margin of one ring of the design, on its load path.

    Both paths give ``axial_*``, ``torsional_*`` and ``lateral_stiffness_N_per_m`` (the rim-web
    spring in x and y that the dynamics uses: the cantilever bending of the axial path, the radial
    stiffness of the radial path); the axial path adds its bending details (its lateral damping is
    ``bending_damping_Ns_per_m``), the radial path its radial, tilting and elastic-centre values
    (``lateral_damping_Ns_per_m``).
    """
    mat = d.ring_material
    g = helical_geometry(d.gear_pair)
    backup = (g.root_diameter_gear_m - d.ring.outer_diameter_m) / 2 / (
        (d.gear_pair.addendum_coef + d.gear_pair.dedendum_coef) * d.gear_pair.normal_module_m)
    out: dict[str, Any] = {"material": d.ring.material, "rigid": mat is None, "load_path": d.ring.load_path,
                           "outer_diameter_m": d.ring.outer_diameter_m,
                           "big_end_bore_m": 2 * d.ring.big_inner_radius_m,
                           "rim_backup_ratio": backup}
    if mat is None:
        return out
    k = ring_stiffness(d.ring, mat)
    rim, web = gear_rim(d), web_node(d)
    c = ring_damping(k, mat.damping_ratio, reduced(rim.mass_kg, web.mass_kg),
                     reduced(rim.inertia_kgm2, web.inertia_kgm2))
    torque = design_torques(d)["ring_torque_Nm"]
    windup = torque / k.torsional_Nm_per_rad
    tau = max_shear_stress(d.ring, torque)
    body = ring_body(d)
    out.update({"axial_stiffness_N_per_m": k.axial_N_per_m, "torsional_stiffness_Nm_per_rad": k.torsional_Nm_per_rad,
                "lateral_stiffness_N_per_m": k.bending_N_per_m})
    if d.ring.load_path == "radial":
        out.update({"radial_stiffness_N_per_m": k.radial_N_per_m, "tilting_stiffness_Nm_per_rad": k.tilting_Nm_per_rad,
                    "elastic_centre_from_big_end_m": k.elastic_centre_m})
    else:
        out.update({
            "bending_stiffness_N_per_m": k.bending_N_per_m,
            "bending_stiffness_euler_bernoulli_N_per_m": k.bending_euler_bernoulli_N_per_m,
            "bending_shear_fraction": k.shear_fraction,
            "torsional_stiffness_seed_eq29_Nm_per_rad": torsional_stiffness_seed_eq29(d.ring, mat)})
    out.update({
        "axial_damping_Ns_per_m": c.axial_Ns_per_m,
        "torsional_damping_Nms_per_rad": c.torsional_Nms_per_rad,
        ("bending_damping_Ns_per_m" if d.ring.load_path == "axial" else "lateral_damping_Ns_per_m"): c.bending_Ns_per_m,
        "damping_ratio": mat.damping_ratio,
        "mass_kg": body.mass_kg,
        "torque_Nm": torque,
        "static_windup_deg": math.degrees(windup),
        "spline_clearance_deg": math.degrees(d.ring.spline_engage_load_ratio * windup),
        "max_shear_stress_Pa": tau,
        "allowable_shear_stress_Pa": mat.allowable_shear_stress_Pa,
        "shear_stress_margin": mat.allowable_shear_stress_Pa / tau - 1.0,
    })
    return out


def groove_summary(d: Design, which: str) -> dict[str, Any]:
    """Stiffness and damping of the pinion's or the gear's relief groove (``which``), SI."""
    gr = getattr(d.groove, which)
    mat = d.gear_material
    k = groove_stiffness(gr, mat)
    a = pinion_half(d) if which == "pinion" else web_node(d)
    c = groove_damping(k, mat.damping_ratio, reduced(a.mass_kg, a.mass_kg), reduced(a.inertia_kgm2, a.inertia_kgm2))
    return {"torsional_stiffness_Nm_per_rad": k.torsional_Nm_per_rad, "axial_stiffness_N_per_m": k.axial_N_per_m,
            "lateral_stiffness_N_per_m": k.lateral_N_per_m, "lateral_shear_fraction": k.lateral_shear_fraction,
            "torsional_damping_Nms_per_rad": c.torsional_Nms_per_rad, "axial_damping_Ns_per_m": c.axial_Ns_per_m,
            "lateral_damping_Ns_per_m": c.lateral_Ns_per_m}


def design_summary(d: Design) -> dict[str, Any]:
    """All derived quantities of ``d`` as a nested dict (SI, unit suffix on every key)."""
    from .arguments import design
    from .dynamics.excitation import forcing_period   # the dynamics package imports this module
    design(d)
    g = helical_geometry(d.gear_pair)
    tq = design_torques(d)
    op = d.operating
    f_in = op.speed_rpm / 60.0
    f_out = f_in / d.gear_pair.gear_ratio
    fn = tq["pinion_half_torque_Nm"] / (g.base_radius_pinion_m * math.cos(g.base_helix_angle_rad))
    geo = {
        "transverse_module_m": g.transverse_module_m,
        "transverse_pressure_angle_deg": math.degrees(g.transverse_pressure_angle_rad),
        "working_pressure_angle_deg": math.degrees(g.working_pressure_angle_rad),
        "base_helix_angle_deg": math.degrees(g.base_helix_angle_rad),
        "reference_diameter_pinion_m": g.reference_diameter_pinion_m,
        "reference_diameter_gear_m": g.reference_diameter_gear_m,
        "base_radius_pinion_m": g.base_radius_pinion_m, "base_radius_gear_m": g.base_radius_gear_m,
        "tip_diameter_pinion_m": g.tip_diameter_pinion_m, "tip_diameter_gear_m": g.tip_diameter_gear_m,
        "root_diameter_pinion_m": g.root_diameter_pinion_m, "root_diameter_gear_m": g.root_diameter_gear_m,
        "centre_distance_m": g.centre_distance_m,
        "contact_ratio_transverse": g.contact_ratio_transverse,
        "contact_ratio_overlap": g.contact_ratio_overlap, "contact_ratio_total": g.contact_ratio_total,
    }
    bodies = {}
    for name, b in (("pinion_half", pinion_half(d)), ("gear_rim", gear_rim(d)), ("web_node", web_node(d))):
        bodies[f"{name}_mass_kg"] = b.mass_kg
        bodies[f"{name}_inertia_kgm2"] = b.inertia_kgm2
    loads = dict(tq)
    loads.update({"mesh_frequency_Hz": f_in * d.gear_pair.teeth_pinion, "input_frequency_Hz": f_in,
                  "output_speed_rpm": op.speed_rpm / d.gear_pair.gear_ratio,
                  "blade_pass_frequency_Hz": f_out * op.blades * op.blade_harmonic,
                  "nominal_normal_mesh_force_per_half_N": fn,
                  "nominal_transverse_force_per_half_N": tq["pinion_half_torque_Nm"] / g.base_radius_pinion_m})
    return {"name": d.meta.name, "webgear_version": __version__, "loads": loads, "geometry": geo,
            "bodies": bodies, "ring": ring_summary(d),
            "groove": {"pinion": groove_summary(d, "pinion"), "gear": groove_summary(d, "gear")},
            "axial": axial_summary(d), "forcing_period": forcing_period(d).to_dict()}


def axial_summary(d: Design) -> dict[str, Any]:
    """The common-mode axial compliances that let the halves share the load (``webgear.physics.axial``)
    and each part's share of them; a floating pinion has no static axial stiffness (None)."""
    c = axial_compliance(d)
    floats = math.isinf(c.pinion_m_per_N)
    return {"pinion_floats": floats,
            "pinion_compliance_m_per_N": None if floats else c.pinion_m_per_N,
            "gear_support_compliance_m_per_N": c.gear_support_m_per_N,
            "gear_ring_compliance_m_per_N": c.gear_ring_m_per_N,
            "pinion_share": c.share("pinion"), "gear_support_share": c.share("gear_support"),
            "gear_ring_share": c.share("gear_ring")}

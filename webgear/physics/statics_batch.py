"""The full model's static solution for a batch of design-space points, without a Model per row.

``static_batch(base, X, table)`` gives, for every row of ``X`` (the spec's variables, as
``webgear.physics.ring_batch_columns`` reads them), what ``build_model(design_of(base, row)).static`` holds:
mesh forces and shares, contact states, spline states, ring wind-ups -- by the same
piecewise-linear iteration as ``webgear.physics.dynamics.statics.solve_statics``.

Structure. Inside the space the static stiffness is K = K_fixed + sum_j k_j P_j: P_j the stamps at
unit stiffness of the base model's elements (``webgear.physics.dynamics.elements``) whose stiffness
the rows vary -- the ``Spring`` elements of the rings g_i-eg_i (bending in x and y, axial z, torsion
theta, both halves alike) and of the pinion groove p1-p2 and the gear groove eg1-eg2 (lateral x and
y, axial, torsion; ``VARYING``), the meshes k_m,i h_i h_i^T in contact and the engaged spline stops
-- and K_fixed everything else, taken from the base's own assembled ``Model`` (``build_model(base).K0``
less those elements' own stamps: shafts, axial supports). A row sets the varying elements'
stiffness; the wiring (which DOFs each element joins) is the base model's. The
journals' x and y are held at zero (``solve_statics``), so their bearings never enter (the base is
built with the short bearing); the disks theta_in and theta_out, which only the fixed shafts
touch, are condensed once (exact: the shafts pass T_in and T_out on); the free rotation is removed
by holding theta_p1 at zero -- K phi = 0 and phi^T f = 0, so every force, wind-up and mesh
deflection is independent of the gauge (``solve_statics`` uses phi^T M u = 0: the same solution
up to a rigid rotation). 15 unknowns per row remain.

Forces: the input torque P / omega on theta_in and T_in z2/z1 on theta_out, the mesh terms
k_m,i (e_i + s_i b) h_i with e_i = unloaded TE mean (``MeshStiffnessTable.te_mean_m``) and
e_2 -= timing error (the ``MeshLine`` elements), the spline terms, and the base's f0.

Spring values: rings from ``webgear.physics.ring_batch.exact_quantities`` (the lateral stiffness is what
``build_model`` puts in x and y), grooves from ``webgear.physics.groove.groove_stiffness_arrays`` with the
base's gear material, k_m from the ``MeshStiffnessTable`` at the row's clamp radius (the ring's
big-end outer radius) and nominal load per half (or given exactly, ``km_N_per_m``).

Rows ``webgear.physics.ring_batch`` calls infeasible, rows outside the table, and rows whose statics the
model refuses (no half in drive contact, states that do not settle) are NaN with their status.
Agreement with ``build_model`` and speed: tests/unit/test_statics_batch.py, benchmarks/statics_batch.py.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any, Mapping

import numpy as np

from .dynamics import dofs
from .dynamics.model import build_model, spline_stiffness
from .dynamics.settings import ModelOptions
from .groove import groove_stiffness_arrays
from .mesh.geometry import helical_geometry
from .ring_batch import quantities_of
from .ring_batch_columns import columns
from .ring_batch_fit import feasibility_of
from .statics_solve import iterate_states
from .statics_table import MeshStiffnessTable

__all__ = ["StaticAssembly", "static_assembly", "static_batch", "STATUS"]

STATUS = ("ok", "infeasible", "outside_table", "no_drive_contact", "not_settled")
"""``static_status`` codes: index into this tuple."""

D = dofs.dof


@dataclass(frozen=True, eq=False)
class StaticAssembly:
    """The base's fixed part on the 15 unknowns ``keep`` (indices into the 26 DOFs): K_fixed,
    the constant force and the force per N m of input torque, the varying patterns (ring bending,
    axial, torsion; pinion groove lateral, axial, torsion; gear groove the same; mesh 1, 2;
    spline 1, 2), the mesh directions h (2, 15) and the wind-up pairs (2, 2) in ``keep``."""

    keep: np.ndarray
    K_fixed: np.ndarray
    f_fixed: np.ndarray
    f_per_torque: np.ndarray
    patterns: np.ndarray
    h: np.ndarray
    windup: np.ndarray
    spline_vec: np.ndarray
    pinion_z: np.ndarray
    half_backlash_m: float
    spline_k_Nm_per_rad: float
    gear_ratio: float
    load_arm_m: float
    options: ModelOptions


VARYING = (("ring.1.x", "ring.1.y", "ring.2.x", "ring.2.y"), ("ring.1.z", "ring.2.z"), ("ring.1.theta", "ring.2.theta"),
           ("groove.pinion.x", "groove.pinion.y"), ("groove.pinion.z",), ("groove.pinion.theta",),
           ("groove.gear.x", "groove.gear.y"), ("groove.gear.z",), ("groove.gear.theta",))
"""The base model's springs whose stiffness the rows vary, in groups of one stiffness each (both
halves of a ring alike, x and y alike), in the order of ``iterate_states``' ``k_spring`` columns."""


def static_assembly(base: Any, options: ModelOptions | None = None) -> StaticAssembly:
    """The fixed part of ``base``'s static problem (one ``build_model`` of the base, short bearing)."""
    options = replace(options or ModelOptions(mesh_reuse=True), bearing="short")
    model = build_model(base, options=options)
    if base.ring_material is None:
        raise ValueError("static_assembly needs an elastic ring on the base (a rigid ring has no ring springs)")
    if model.axial_stops:
        from .errors import InputError, Problem
        raise InputError(Problem("bearing.pinion_endplay", "given", "is not in the batch statics (its rows solve the "
                                 "meshes' and spline stops' states only): leave it out of the base design"))
    springs = {e.name: e for e in model.springs}
    groups = [[springs[name] for name in group] for group in VARYING]
    # the varying springs' patterns (their elements' stamps at k = 1; the DOFs of a group are disjoint)
    patterns = [sum(e.pattern() for e in group) for group in groups]
    halves = [springs["ring.1.theta"], springs["ring.2.theta"]]
    spl = [e.pattern() for e in halves]  # a spline stop acts on its ring's wind-up
    mesh = [np.outer(m.h, m.h) for m in model.meshes]
    # the base's own varying springs, taken out of its K0 (the bearings sit on held DOFs only)
    K = model.K0.copy()
    for P, group in zip(patterns, groups):
        K -= group[0].k * P
    held = {D(n, a) for n in dofs.JOURNALS for a in ("x", "y")}
    cond = [dofs.IN, dofs.OUT]
    free = [i for i in range(dofs.NDOF) if i not in held and i not in cond]
    varying = np.array(patterns + mesh + spl)
    if np.any(varying[:, cond, :] != 0):
        raise AssertionError("a varying spring touches a condensed disk")  # structure of the model, not input
    Kcc_inv = np.linalg.inv(K[np.ix_(cond, cond)])
    Kfc = K[np.ix_(free, cond)]
    Kc = K[np.ix_(free, free)] - Kfc @ Kcc_inv @ K[np.ix_(cond, free)]
    f0 = model.f0  # the base's constant forces (thrust supply; its bearing reactions sit on held DOFs)
    f_fixed = f0[free] - Kfc @ Kcc_inv @ f0[cond]
    f_tq = -Kfc @ Kcc_inv @ np.array([1.0, model.torque_out_Nm / model.torque_in_Nm])
    gauge = free.index(D("p1", "theta"))
    k = [i for i in range(len(free)) if i != gauge]
    keep = np.array(free)[k]
    pos = {int(d): n for n, d in enumerate(keep)}
    sub = lambda P: P[np.ix_(keep, keep)]  # noqa: E731
    g = helical_geometry(base.gear_pair)
    sp = [np.zeros(len(keep)) for _ in halves]
    for v, e in zip(sp, halves):
        v[pos[e.i]], v[pos[e.j]] = 1.0, -1.0
    return StaticAssembly(
        keep=keep, K_fixed=Kc[np.ix_(k, k)], f_fixed=f_fixed[k], f_per_torque=f_tq[k],
        patterns=np.array([sub(P) for P in varying]), h=np.array([m.h[keep] for m in model.meshes]),
        windup=np.array([[pos[e.i], pos[e.j]] for e in halves]),
        spline_vec=np.array(sp), pinion_z=np.array([pos[D("p1", "z")], pos[D("p2", "z")]]),
        half_backlash_m=model.meshes[0].half_backlash_m,
        spline_k_Nm_per_rad=float(spline_stiffness(base)),
        gear_ratio=model.torque_out_Nm / model.torque_in_Nm,
        load_arm_m=g.base_radius_pinion_m * math.cos(g.base_helix_angle_rad), options=options)


_CACHE: dict = {}


def _assembly_of(base: Any, options: ModelOptions | None) -> StaticAssembly:
    key = (id(base), options)
    hit = _CACHE.get(key)
    if hit is None or hit[0] is not base:
        if len(_CACHE) > 8:
            _CACHE.clear()
        hit = _CACHE[key] = (base, static_assembly(base, options))
    return hit[1]


def static_batch(base: Any, X: Mapping[str, Any], table: MeshStiffnessTable | None,
                 options: ModelOptions | None = None, km_N_per_m: np.ndarray | None = None,
                 assembly: StaticAssembly | None = None,
                 exact: tuple[Mapping[str, np.ndarray], np.ndarray] | None = None) -> dict[str, np.ndarray]:
    """The static solution of every row of ``X`` on ``base`` (see the module docstring).

    Parameters
    ----------
    base : Design
        The design the rows vary (an elastic ring; its gear material, shafts, supports, backlash).
    X : mapping of str to 1-D array
        The spec's variables (``webgear.physics.ring_batch_columns.KEYS``; SI, rpm, kW, deg as the keys say).
    table : MeshStiffnessTable or None
        k_m of both halves over clamp radius and load (None only with ``km_N_per_m``).
    options : ModelOptions, optional
        The model's options (default ``ModelOptions(mesh_reuse=True)``): ``spline`` and
        ``transmission_error`` act as in ``build_model``; the bearing is irrelevant.
    km_N_per_m : ndarray (2, n), optional
        Exact mean mesh stiffness of each half and row, N/m, instead of the table.
    assembly : StaticAssembly, optional
        ``static_assembly(base, options)``, made (and cached per base) when not given.
    exact : (quantities, ok), optional
        ``webgear.physics.ring_batch.exact_batch(base, X, options.mesh)[:2]`` when the caller has it
        already (a surrogate's prediction does): the ring quantities and feasibility are then not
        computed a second time.

    Returns
    -------
    dict of str to ndarray (n,)
        ``static_mesh_force_{1,2}_N``, ``static_mesh_share_{1,2}``, ``static_mean_load_imbalance``
        (|F1 - F2| / mean), ``static_mesh_contact_{1,2}`` (1 drive, 0 separated, -1 back),
        ``static_spline_engaged_{1,2}`` (1, 0, -1), ``static_ring_windup_{1,2}_rad``,
        ``static_mesh_deflection_{1,2}_m``, ``static_pinion_axial_{1,2}_m``,
        ``static_km_{1,2}_N_per_m``; NaN where ``static_status`` (index into ``STATUS``) is not 0.
    """
    a = assembly or _assembly_of(base, options)
    c = columns(base, X)
    n = c.n
    ok = feasibility_of(c, base, a.options.mesh)[0] if exact is None else np.asarray(exact[1], bool)
    status = np.where(ok, 0, 1).astype(np.int8)
    rows = np.flatnonzero(ok)
    if km_N_per_m is not None:
        km_all = np.asarray(km_N_per_m, float)
        if km_all.shape != (2, n):
            from .errors import InputError, Problem
            raise InputError(Problem("km_N_per_m", f"shape {km_all.shape}", f"must be (2, {n})", "N/m"))
    elif table is None:
        from .errors import InputError, Problem
        raise InputError(Problem("table", None, "must be a MeshStiffnessTable (or km_N_per_m given)"))
    out = {k: np.full(n, np.nan) for k in _KEYS}
    if rows.size:
        sub = {k: np.asarray(v)[rows] for k, v in X.items()}
        cs = columns(base, sub)
        q = quantities_of(cs, base) if exact is None else {k: np.asarray(v)[rows] for k, v in exact[0].items()}
        b = lambda v: np.broadcast_to(np.asarray(v, float), (rows.size,))  # noqa: E731
        t_in = b(cs.value("operating.power_kW") * 1e3 / (cs.value("operating.speed_rpm") * 2.0 * math.pi / 60.0))
        load = 0.5 * t_in / a.load_arm_m
        radius = 0.5 * q["ring_outer_diameter_m"]
        if km_N_per_m is not None:
            km = km_all[:, rows]
            te = np.zeros(2)
            te = table.te_mean_m if table is not None else te
        else:
            km, te = table.km(radius, load), table.te_mean_m
        te = np.asarray(te, float) if a.options.transmission_error else np.zeros(2)
        inside = np.all(np.isfinite(km), axis=0)
        status[rows[~inside]] = 2
        gm = base.gear_material
        gro = [groove_stiffness_arrays(b(cs.value(f"groove.{g}.diameter_m")), b(cs.value(f"groove.{g}.bore_m")),
                                       b(cs.value(f"groove.{g}.length_m")), gm.E, gm.G, gm.nu)
               for g in ("pinion", "gear")]
        k_spring = np.stack([q["ring_lateral_stiffness_N_per_m"], q["ring_axial_stiffness_N_per_m"],
                             q["ring_torsional_stiffness_Nm_per_rad"],
                             gro[0][2], gro[0][1], gro[0][0], gro[1][2], gro[1][1], gro[1][0]], axis=1)
        t_ring = t_in * a.gear_ratio / 2
        clearance = b(cs.value("ring.spline_engage_load_ratio")) * t_ring / q["ring_torsional_stiffness_Nm_per_rad"]
        e = np.stack([np.full(rows.size, te[0]), te[1] - b(cs.value("gear_pair.errors.timing_error_m"))], axis=1)
        good = np.flatnonzero(inside)
        res, st = iterate_states(a, k_spring[good], km[:, good].T, e[good], t_in[good], clearance[good],
                                 a.options.spline)
        status[rows[good]] = st
        idx = rows[good]
        for k, v in res.items():
            out[k][idx] = np.where(st == 0, v, np.nan)
        out["static_km_1_N_per_m"][rows] = km[0]
        out["static_km_2_N_per_m"][rows] = km[1]
        out["static_km_1_N_per_m"][status != 0] = np.nan
        out["static_km_2_N_per_m"][status != 0] = np.nan
    out["static_status"] = status
    out["static_ok"] = status == 0
    return out


_KEYS = ("static_mesh_force_1_N", "static_mesh_force_2_N", "static_mesh_share_1", "static_mesh_share_2",
         "static_mean_load_imbalance", "static_mesh_contact_1", "static_mesh_contact_2", "static_spline_engaged_1",
         "static_spline_engaged_2", "static_ring_windup_1_rad", "static_ring_windup_2_rad",
         "static_mesh_deflection_1_m", "static_mesh_deflection_2_m", "static_pinion_axial_1_m",
         "static_pinion_axial_2_m", "static_km_1_N_per_m", "static_km_2_N_per_m")

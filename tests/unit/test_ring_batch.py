"""webgear.physics.ring_batch against the per-design path it vectorises.

Reference: for every row, ``design_of(base, row)`` (the dataset's Design), ``analytic_of`` and
``ring_summary`` (the exact quantities) and ``design_of``'s DesignError / the mesh model's clamp
check (feasibility). Tolerance: 1e-10 relative on every quantity (measured: under 1e-13), the
feasible flag equal on every row, and every field the design's error names among the reason's.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

import webgear  # noqa: F401 -- registers the bearing surrogate the spec names
from webgear.physics.datagen.response import ANALYTIC_OUTPUTS, analytic_of, design_of
from webgear.physics.datagen.sampling import sample
from webgear.physics.datagen.spec import load_spec
from webgear.physics.design import shipped_design
from webgear.physics.errors import InputError
from webgear.physics.mesh.geometry import helical_geometry
from webgear.physics.mesh.tooth import VirtualTooth
from webgear.physics.ring_batch import EXACT_OUTPUTS, exact_batch, exact_quantities, feasibility
from webgear.physics.ring_radial import radial_per_length
from webgear.physics.summary import ring_summary

RTOL = 1e-10


@pytest.fixture(scope="module")
def base():
    return shipped_design("located")


@pytest.fixture(scope="module")
def batch():
    spec = load_spec("datasets/specs/web_design.toml")
    return {k: v for k, v in sample(spec.space, 96, seed=3).items() if k != "stratum"}


def _reference(base, point):
    """(quantities or None, the fields of the design's error)."""
    try:
        d = design_of(base, point)
    except InputError as err:
        return None, {p.field for p in err.problems}
    s = ring_summary(d)
    return {**analytic_of(d), "ring_allowable_shear_stress_Pa": s["allowable_shear_stress_Pa"],
            "ring_spline_clearance_rad": math.radians(s["spline_clearance_deg"]),
            "ring_outer_diameter_m": s["outer_diameter_m"], "ring_rim_backup_ratio": s["rim_backup_ratio"],
            "ring_torque_Nm": s["torque_Nm"]}, set()


def _fields(reason):
    return set() if reason is None else {r.split(":")[0] for r in reason.split("; ")}


def test_spec_points_agree_with_the_per_design_path(base, batch):
    q, ok, why = exact_batch(base, batch)
    assert list(q)[:len(ANALYTIC_OUTPUTS)] == list(ANALYTIC_OUTPUTS) and set(q) == set(EXACT_OUTPUTS)
    paths, n_bad = set(), 0
    for i in range(len(batch["ring.length_m"])):
        ref, fields = _reference(base, {k: v[i] for k, v in batch.items()})
        assert ok[i] == (ref is not None), (i, why[i], fields)
        assert fields == _fields(why[i]), i
        if ref is None:
            n_bad += 1
            continue
        paths.add(batch["ring.load_path"][i])
        for k, v in ref.items():
            assert_allclose(q[k][i], v, rtol=RTOL, atol=1e-12 if k == "ring_shear_stress_margin" else 0, err_msg=k)
    assert paths == {"axial", "radial"} and 0 < n_bad < len(ok)  # both paths and both outcomes were tested


def test_separate_calls_equal_the_combined_one(base, batch):
    q, ok, why = exact_batch(base, batch)
    q2, (ok2, why2) = exact_quantities(base, batch), feasibility(base, batch)
    assert all(np.array_equal(q[k], q2[k]) for k in q) and np.array_equal(ok, ok2) and list(why) == list(why2)


def test_library_materials_by_name(base):
    names = np.array(["beryllium_copper", "silicone_rubber", "spring_steel", "ni40cr20co20mo_physical"], dtype=object)
    X = {"ring.material": names, "ring.load_path": np.array(["axial", "radial", "radial", "axial"], dtype=object),
         "ring.thickness_m": np.array([0.004, 0.003, 0.005, 0.006])}
    q = exact_quantities(base, X)
    for i in range(4):
        ref, _ = _reference(base, {k: v[i] for k, v in X.items()})
        for k, v in ref.items():
            assert_allclose(q[k][i], v, rtol=RTOL, err_msg=k)


def test_out_of_range_rows_are_infeasible_with_the_designs_fields(base):
    rows = [{"ring.thickness_m": -1e-3}, {"ring.cone_angle_deg": 35.0}, {"web.mass_factor": 1e4},
            {"gear_pair.errors.timing_error_m": 40e-6}, {"groove.gear.bore_m": 0.06}, {"operating.power_kW": -1.0},
            {"ring.thickness_m": 0.012}, {"ring.load_path": "radial", "ring.length_m": 0.03}]
    for r in rows:
        X = {k: np.array([v], dtype=object if isinstance(v, str) else float) for k, v in r.items()}
        ok, why = feasibility(base, X)
        ref, fields = _reference(base, r)
        assert ref is None and not ok[0] and fields <= _fields(why[0]), (r, why[0], fields)
    m = {"material.youngs_modulus_Pa": -1.0, "material.poisson_ratio": 0.5, "material.density_kg_per_m3": 1e3,
         "material.damping_ratio": 0.1, "material.allowable_shear_strain": 0.01}
    ok, why = feasibility(base, {k: np.array([v]) for k, v in m.items()})
    assert not ok[0] and _reference(base, m)[1] == _fields(why[0])


def test_gear_clamp_check_equals_the_virtual_tooths(base):
    """The LTCA clamps the gear body at the ring's outer radius; VirtualTooth refuses a ratio whose
    Sainsot form is not positive definite (a small ring). Reference: VirtualTooth itself."""
    g, pair = helical_geometry(base.gear_pair), base.gear_pair
    outer = np.geomspace(1e-4, 0.069, 60)  # ring outer diameters, m
    X = {"ring.min_aperture_m": outer / 2, "ring.thickness_m": outer / 4, "ring.cone_angle_deg": np.zeros(60),
         "groove.gear.bore_m": np.zeros(60)}
    ok, why = feasibility(base, X)
    m = base.gear_material
    for i, d_out in enumerate(outer):
        try:
            VirtualTooth(g.teeth_gear, pair.profile_shift_gear, g.normal_module_m, g.normal_pressure_angle_rad,
                         g.helix_angle_rad, g.base_helix_angle_rad, pair.addendum_coef, pair.dedendum_coef, m.E, m.nu,
                         root_to_bore_ratio=g.root_diameter_gear_m / d_out)
            tooth_ok = True
        except InputError:
            tooth_ok = False
        assert ok[i] == tooth_ok, (d_out, why[i])
    assert not ok.all() and ok.any()


def _radial_per_length_solve(r_i, r_o, G, nu):
    """The former per-slice 4 x 4 solve of the plane-strain bonded annulus (the reference)."""
    eta, a = (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu)), r_i

    def rows(r):
        lg = math.log(r / a)
        return (np.array([(3 * eta - 1) * r * r / 4, (1 + eta) * lg + eta - 1, 1.0, 1.0 / r ** 2]),
                np.array([(3 - eta) * r * r / 4, -(1 + eta) * lg, -1.0, 1.0 / r ** 2]))

    (ua, va), (ub, vb) = rows(r_i), rows(r_o)
    s = np.array([1.0 / a ** 2, 1.0, 1.0, a ** 2])
    c = np.linalg.solve(np.array([ua, va, ub, vb]) * s, np.array([1.0, -1.0, 0.0, 0.0])) * s
    du = np.array([(3 * eta - 1) * a / 2, (1 + eta) / a, 0.0, -2.0 / a ** 3])
    dv = np.array([(3 - eta) * a / 2, -(1 + eta) / a, 0.0, -2.0 / a ** 3])
    s_rr = (2.0 * G * nu / (1.0 - nu) * np.array([a, 1.0 / a, 0.0, 0.0]) + 2.0 * G * du) @ c
    s_rt = G * (dv - (ua + va) / a) @ c
    return float(-math.pi * a * (s_rr - s_rt))


def test_radial_closed_form_equals_the_linear_solve():
    rng = np.random.default_rng(4)
    a = rng.uniform(0.005, 0.05, 300)
    b = a * (1 + rng.uniform(0.01, 1.0, 300))
    nu = rng.uniform(0.0, 0.5, 300)
    ref = [_radial_per_length_solve(x, y, 2e6, n) for x, y, n in zip(a, b, nu)]
    assert_allclose(radial_per_length(a, b, 2e6, nu), ref, rtol=1e-11)


@pytest.mark.parametrize("X, field", [
    ({"ring.lenght_m": [0.01]}, "ring.lenght_m"),
    ({"ring.length_m": [0.01, 0.02], "ring.thickness_m": [0.003]}, "ring.thickness_m"),
    ({"ring.load_path": np.array(["axial", "sideways"], dtype=object)}, "ring.load_path"),
    ({"ring.length_m": [0.01, math.nan]}, "ring.length_m"),
    ({"ring.length_m": np.array(["a"])}, "ring.length_m"),
    ({"ring.length_m": [[0.01]]}, "ring.length_m"),
    ({"material.youngs_modulus_Pa": [1e9]}, "material.poisson_ratio"),
    ({"ring.material": np.array(["unobtainium"], dtype=object)}, "ring.material"),
])
def test_bad_input_names_the_field(base, X, field):
    for f in (exact_quantities, feasibility):
        with pytest.raises(InputError) as err:
            f(base, X)
        assert field in {p.field for p in err.value.problems}


def test_quantities_refuse_rows_outside_the_formulas(base):
    for X, field in (({"ring.thickness_m": [0.003, -0.001]}, "ring.thickness_m"),
                     ({"ring.material": np.array(["rigid"], dtype=object)}, "ring.material")):
        with pytest.raises(InputError) as err:
            exact_quantities(base, X)
        assert [p.field for p in err.value.problems] == [field]

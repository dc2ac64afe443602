"""webgear.physics.statics_batch against build_model's own statics (webgear.physics.dynamics.statics.solve_statics).

Reference: for every row, ``build_model(design_of(base, row), options=ModelOptions(mesh_reuse=True,
bearing='short')).static`` (the journals are held in statics, so the bearing never enters it).
Tolerances: with the model's own k_m (``km_N_per_m``) forces, shares and wind-ups 1e-9 relative
(measured: forces 4e-10 on the softest rings, 2 MPa, wind-ups of 12 rad; shares 1e-11), every
contact and spline state equal; the MeshStiffnessTable against direct LTCAs 1e-5 relative
(measured 7e-8 with the default 24 radii; 12 radii here: 6e-6).
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import webgear  # noqa: F401 -- registers the bearing surrogate the spec names
from webgear.physics.datagen.response import design_of
from webgear.physics.datagen.sampling import sample
from webgear.physics.datagen.spec import load_spec
from webgear.physics.design import shipped_design
from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.settings import ModelOptions
from webgear.physics.errors import InputError
from webgear.physics.statics_batch import static_batch
from webgear.physics.statics_table import MeshStiffnessTable, direct_km, space_table

OPT = ModelOptions(mesh_reuse=True, bearing="short")


@pytest.fixture(scope="module")
def base():
    return shipped_design("located")


@pytest.fixture(scope="module")
def spec():
    return load_spec("datasets/specs/web_design.toml")


@pytest.fixture(scope="module")
def batch(spec):
    X = {k: v for k, v in sample(spec.space, 24, seed=7).items() if k != "stratum"}
    # two constructed rows: the largest timing error (+-10 um) at the lightest load opens one half
    # and puts the whole torque on the other ring, beyond its spline clearance (1.4 x half the torque)
    for k in X:
        X[k] = np.concatenate([X[k], X[k][:2]])
    X["gear_pair.errors.timing_error_m"][-2:] = [10e-6, -10e-6]
    X["operating.power_kW"][-2:] = 50.0
    X["operating.speed_rpm"][-2:] = 10000.0
    for k, v in (("ring.length_m", 0.005), ("ring.min_aperture_m", 0.040), ("ring.thickness_m", 0.006),
                 ("ring.cone_angle_deg", 0.0), ("material.youngs_modulus_Pa", 4e11), ("material.poisson_ratio", 0.3),
                 ("groove.gear.diameter_m", 0.068), ("groove.gear.length_m", 0.005), ("groove.gear.bore_m", 0.0),
                 ("groove.pinion.diameter_m", 0.045), ("groove.pinion.length_m", 0.005)):
        X[k][-2:] = v  # stiff rings and grooves: the web cannot absorb the error
    X["ring.load_path"][-2:] = "axial"
    return X


@pytest.fixture(scope="module")
def reference(base, batch):
    n = len(batch["operating.power_kW"])
    keys = ("mesh_forces_N", "mesh_share", "mesh_contact", "spline_engaged", "ring_windup_rad", "km")
    ref = {k: np.full((n, 2), np.nan) for k in keys}
    for i in range(n):
        try:
            m = build_model(design_of(base, {k: v[i] for k, v in batch.items()}), options=OPT)
        except InputError:
            continue
        for k in keys[:-1]:
            ref[k][i] = m.static[k]
        ref["km"][i] = [ml.km_N_per_m for ml in m.meshes]
    return ref


def test_exact_km_agrees_with_build_model(base, batch, reference):
    km = np.where(np.isfinite(reference["km"]), reference["km"], 4e8).T
    r = static_batch(base, batch, None, options=OPT, km_N_per_m=km)
    built = np.isfinite(reference["km"][:, 0])
    assert_allclose(r["static_ok"], built)  # infeasible exactly where the design cannot be built
    assert built.sum() >= 12
    for i, (a, b) in enumerate((("static_mesh_force_1_N", "static_mesh_force_2_N"),
                                ("static_mesh_share_1", "static_mesh_share_2"),
                                ("static_ring_windup_1_rad", "static_ring_windup_2_rad"))):
        want = reference[("mesh_forces_N", "mesh_share", "ring_windup_rad")[i]][built]
        got = np.stack([r[a][built], r[b][built]], axis=1)
        # the reduced, scaled 15 x 15 LU against the full model's own static solve: two float64
        # solves of a system whose springs span 1e3-1e11 in their units, so their roundings are
        # amplified by its conditioning and measured against the largest value, not each one
        assert_allclose(got, want, rtol=1e-9, atol=1e-9 * np.abs(want).max())
    for k, (a, b) in (("mesh_contact", ("static_mesh_contact_1", "static_mesh_contact_2")),
                      ("spline_engaged", ("static_spline_engaged_1", "static_spline_engaged_2"))):
        assert_allclose(np.stack([r[a][built], r[b][built]], axis=1), reference[k][built], rtol=0, atol=0)
    # the constructed rows: one half open, its partner's spline engaged (the sign of the wind-up)
    assert_allclose(reference["mesh_contact"][-2:], [[0, 1], [1, 0]], atol=0)
    assert_allclose(np.abs(reference["spline_engaged"][-2:]), [[0, 1], [1, 0]], atol=0)
    f = r["static_mean_load_imbalance"][built]
    F = reference["mesh_forces_N"][built]
    # atol 5e-12: build_model's own imbalance is 1.4e-12 off a 40-digit solve of the same system on
    # the most balanced row (1.04e-4; the batch 1.4e-13: the difference of two nearly equal forces)
    assert_allclose(f, np.abs(F[:, 0] - F[:, 1]) / F.mean(axis=1), rtol=1e-9, atol=5e-12)


def test_table_against_direct_ltca_and_statics(base, spec, batch, reference):
    low = {v.name: v.low for v in spec.space.continuous}
    high = {v.name: v.high for v in spec.space.continuous}
    table = MeshStiffnessTable.from_dict(space_table(base, OPT, low, high, n_radius=12, n_load=4).to_dict())
    rng = np.random.default_rng(3)
    r = rng.uniform(table.radius_m[0], table.radius_m[-1], 4)
    F = np.exp(rng.uniform(table.log_load[0], table.log_load[-1], 4))
    want = np.array([direct_km(base, OPT, a, b)[0] for a, b in zip(r, F)]).T
    assert_allclose(table.km(r, F), want, rtol=1e-5)
    assert np.isnan(table.km(np.array([table.radius_m[-1] * 1.01]), np.array([2000.0]))).all()
    out = static_batch(base, batch, table, options=OPT)
    built = out["static_ok"]
    # the table's k_m error (< 1e-5) moves the shares by less than it
    assert_allclose(out["static_mesh_share_1"][built], reference["mesh_share"][built, 0], rtol=1e-5)


def test_bad_input_names_the_key(base, batch):
    with pytest.raises(InputError, match="ring.colour"):
        static_batch(base, {**batch, "ring.colour": np.zeros(len(batch["ring.length_m"]))}, None,
                     options=OPT, km_N_per_m=np.ones((2, len(batch["ring.length_m"]))))
    short = {**batch, "ring.length_m": batch["ring.length_m"][:3]}
    with pytest.raises(InputError, match="ring.length_m"):
        static_batch(base, short, None, options=OPT, km_N_per_m=np.ones((2, 26)))
    with pytest.raises(InputError, match="km_N_per_m"):
        static_batch(base, batch, None, options=OPT, km_N_per_m=np.ones((2, 3)))


def test_threads_do_not_change_the_result(base, batch):
    """Rows solved on one thread or on all of numba's: the same bits (each row alone)."""
    import numba
    km = np.full((2, len(batch["ring.length_m"])), 2.0e8)
    before = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = static_batch(base, batch, None, options=OPT, km_N_per_m=km)
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
        many = static_batch(base, batch, None, options=OPT, km_N_per_m=km)
    finally:
        numba.set_num_threads(before)
    for k in one:
        assert np.array_equal(one[k], many[k], equal_nan=True), k
    assert np.isfinite(one["static_mesh_share_1"]).sum() >= 10


def test_an_endplay_stop_on_the_base_is_refused(base):
    """The batch statics solve the meshes' and spline stops' states only: a base with the pinion's
    end-play stop is refused rather than solved without it."""
    from webgear.physics.statics_batch import static_assembly
    d = base.updated({"bearing.pinion_axial.stiffness_N_per_m": 1e9, "bearing.pinion_endplay.clearance_m": 1e-6,
                      "bearing.pinion_endplay.stiffness_N_per_m": 1e9})
    with pytest.raises(InputError, match="bearing.pinion_endplay"):
        static_assembly(d, ModelOptions(mesh="contact_line"))

"""The response surrogate (webgear.surrogates.response) on a synthetic dataset of the web_design space.

The data are points of datasets/specs/web_design.toml with exact feasibility and smooth made-up
responses (no physics solve: seconds, not minutes); what is tested is the machinery: encoding
(a user material in range predicted exactly like the equivalent dataset point, out of range
refused naming the property), refusals, the exact part against the per-design path, save/load
bit for bit, the physics fingerprint, and that the ensembles learn a smooth function.
"""

from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.datagen.response import ANALYTIC_OUTPUTS, analytic_of, design_of, resolve_settings
from webgear.physics.design import shipped_design
from webgear.physics.errors import InputError
from webgear.physics.space import DesignSpace
from webgear.surrogates.response import ResponseSurrogate
from webgear.surrogates.response_exact import exact_columns
from webgear.surrogates.response_io import PhysicsMismatchWarning, load_response, physics_mismatches, read_response_meta

ROOT = Path(__file__).resolve().parents[2]
N = 400


def _synthetic(space, base, n, seed):
    """Sobol-free uniform points with exact feasibility and smooth responses of the unit inputs."""
    rng = np.random.default_rng(seed)
    U = rng.random((n, len(space.continuous)))
    X = space.from_unit(U, {v.name: rng.integers(0, len(v.levels), n) for v in space.categorical})
    _, ok, _ = exact_columns(base, X)
    u = {v.name: U[:, j] for j, v in enumerate(space.continuous)}
    t, p = u["ring.thickness_m"], u["operating.power_kW"]
    Y = {"dlc_1": 1.1 + 0.3 * t + 0.1 * np.sin(3 * p), "dlc_2": 1.2 + 0.2 * p,
         "lsc_1": 1.0 + 0.05 * t, "lsc_2": 1.0 + 0.05 * p, "imbalance": 0.2 * (u["gear_pair.errors.timing_error_m"]
                                                                           - 0.5) ** 2 + 0.01 * t,
         "mean_load_imbalance": 0.1 * t * p, "rms_acceleration_1_m_per_s2": 300 + 200 * p,
         "rms_acceleration_2_m_per_s2": 300 + 150 * t, "contact_loss_fraction_1": np.zeros(n),
         "contact_loss_fraction_2": np.zeros(n), "spline_engagement_fraction_1": 0.1 * t,
         "spline_engagement_fraction_2": 0.1 * p, "thrust_film_min_ratio": np.full(n, np.nan)}
    status = np.where(ok, "ok", "infeasible").astype(object)
    status[ok & (u["web.mass_factor"] > 0.93)] = "not_steady"  # a failure class the classifier can learn
    motion = np.where(status == "ok", "period-1", np.where(status == "infeasible", None, "not settled"))
    for v in Y.values():
        v[~ok] = np.nan
    return {**X, **Y, "status": status, "motion": motion}, ok


@pytest.fixture(scope="module")
def setup():
    import tomllib
    space = DesignSpace.from_dict(tomllib.loads((ROOT / "datasets/specs/web_design.toml").read_text())["variables"])
    base = shipped_design("located")
    resolved = resolve_settings({"base_design": "located", "bearing": "short"})[0]
    manifest = {"name": "synthetic", "evaluator": {"name": "dynamics.full", "settings": resolved}}
    data, _ = _synthetic(space, base, N, 1)
    model = ResponseSurrogate(space, base, members=3, hidden=(32, 32), cls_hidden=(8,), epochs=150,
                              patience=40, seed=3).fit(data, manifest=manifest)
    return space, base, model


def test_point_and_its_design_encode_alike(setup):
    """design_of(base, point) read back by the encoder gives the point's features (to rounding)."""
    space, base, model = setup
    data, ok = _synthetic(space, base, 20, 7)
    rows = np.flatnonzero(ok)[:5]
    for i in rows:
        point = {k: data[k][i] for k in space.names}
        d = design_of(base, point)
        back = model.encoder.values_of(d)
        for k in space.names:
            if isinstance(point[k], str):
                assert back[k] == point[k]
            else:  # the strain goes through stress = strain * G and back: rounding only
                assert_allclose(back[k], point[k], rtol=1e-13)
        f_point = model.encoder.features(model.encoder.columns(point))
        f_design = model.encoder.features(model.encoder.values_of_designs([d]))
        # float64 features of values equal to 1e-13 relative (above): a feature is 2 (x - low) /
        # (high - low) - 1, which scales that by 2 |x| / (high - low), at most ~10 in this space
        assert_allclose(f_design, f_point, rtol=0, atol=1e-11)


def _user(base, E, name="my_pu"):
    """A user's own ring material in a [materials.NAME] table (a cast polyurethane, Shore 90A-like):
    5 MPa allowable shear, or half the shear modulus where that is less (a physical material's
    allowable shear strain stays below 1)."""
    table = {"density_kg_per_m3": 1200.0, "youngs_modulus_Pa": E, "poisson_ratio": 0.48, "damping_ratio": 0.1,
             "allowable_shear_stress_Pa": min(5e6, 0.5 * E / (2 * 1.48)), "source": "test: a user's polyurethane"}
    return base.updated({"materials": {name: table}, "ring.material": name, "ring.thickness_m": 0.004})


def test_user_material_inside_range_is_predicted_like_its_virtual_point(setup):
    space, base, model = setup
    d = _user(base, 8.0e7)
    p = model.predict_all(d)
    assert p.feasible[0] and np.all(np.isfinite(p.mean)) and np.all(np.isfinite(p.std))
    point = model.encoder.values_of(d)
    q = model.predict_all({k: np.asarray([v]) if not isinstance(v, str) else np.asarray([v], dtype=object)
                           for k, v in point.items()})
    assert_allclose(p.mean, q.mean, rtol=1e-12)  # the same features, the same answer


def test_user_material_outside_range_is_refused_naming_the_property(setup):
    _, base, model = setup
    with pytest.raises(InputError) as err:
        model.predict_all(_user(base, 1.0e6))  # below the trained 2 MPa
    text = str(err.value)
    assert "ring material youngs_modulus_Pa = 1000000.0" in text and "[2000000.0, 400000000000.0]" in text


def test_variable_outside_range_is_refused(setup):
    _, base, model = setup
    with pytest.raises(InputError, match=r"operating.speed_rpm = 12000.0 rpm: must be in the trained range "
                                         r"\[6000.0, 10000.0\]"):
        model.predict_all(base.updated({"operating.speed_rpm": 12000.0}))


def test_other_base_design_is_refused_naming_the_key(setup):
    _, base, model = setup
    with pytest.raises(InputError, match=r"gear_pair.backlash_m = 5e-05: must be 6e-05 as in the model's base"):
        model.predict_all(base.updated({"gear_pair.backlash_m": 50e-6}))
    with pytest.raises(InputError, match="rigid"):
        model.predict_all(base.updated({"ring.material": "rigid"}))


def test_exact_quantities_equal_the_per_design_path(setup):
    space, base, model = setup
    data, ok = _synthetic(space, base, 30, 11)
    p = model.predict_all({k: data[k] for k in space.names})
    assert np.array_equal(p.feasible, ok)
    for i in np.flatnonzero(ok)[:8]:
        ref = analytic_of(design_of(base, {k: data[k][i] for k in space.names}))
        for k in ANALYTIC_OUTPUTS:
            # the batched closed forms against the per-design code: the same formulas in another
            # order (and numpy's vector functions against math's), a few roundings each; 1e-9
            # leaves room for the cancellations in the stiffness combinations
            assert_allclose(p.exact[k][i], ref[k], rtol=1e-9)
    bad = np.flatnonzero(~ok)
    assert len(bad) and np.all(np.isnan(p.mean[bad])) and np.all(np.isnan(p.proba[bad]))
    assert all(p.reason[i] for i in bad) and not any(p.reason[i] for i in np.flatnonzero(ok))


def test_ensembles_learn_the_smooth_function(setup):
    """Held-out points of the synthetic responses: DLC within a few percent, the all-zero fraction
    exactly, the all-null film ratio left out, probabilities summing to one."""
    space, base, model = setup
    assert model.dropped_ == ["thrust_film_min_ratio"]
    data, ok = _synthetic(space, base, 200, 5)
    p = model.predict_all({k: data[k] for k in space.names})
    good = ok & (data["status"] == "ok")
    j = model.outputs_.index("dlc_1")
    rel = np.abs(p.mean[good, j] / data["dlc_1"][good] - 1)
    assert np.percentile(rel, 95) < 0.05  # a 0.1-0.3 span learned from ~200 points: a few percent
    assert np.all(p.mean[good, model.outputs_.index("contact_loss_fraction_1")] == 0.0)
    assert_allclose(p.proba[ok].sum(axis=1), 1.0, rtol=1e-6)
    assert np.all(p.std[good] >= 0)


def test_save_load_round_trip_is_bit_exact(setup, tmp_path):
    space, base, model = setup
    data, _ = _synthetic(space, base, 50, 9)
    X = {k: data[k] for k in space.names}
    a = model.predict_all(X)
    path = model.save(tmp_path / "m.pt")
    with pytest.raises(InputError, match="exists already"):
        model.save(path)
    b = load_response(path).predict_all(X)
    for x, y in ((a.mean, b.mean), (a.std, b.std), (a.proba, b.proba)):
        assert np.array_equal(x, y, equal_nan=True)
    meta, _ = read_response_meta(path)
    assert meta["base_design"] == "located" and len(meta["physics_fingerprint"]) == 16


def test_physics_fingerprint_mismatch_is_refused_or_warned(setup, tmp_path, monkeypatch):
    import webgear.physics.fingerprint as fp
    _, _, model = setup
    path = model.save(tmp_path / "m.pt")
    monkeypatch.setattr(fp, "PHYSICS_MODEL_VERSION", fp.PHYSICS_MODEL_VERSION + 1)  # the physics changed
    with pytest.raises(InputError, match="physics_fingerprint"):
        load_response(path)
    with pytest.warns(PhysicsMismatchWarning, match="physics_fingerprint"):
        assert load_response(path, on_mismatch="warn").outputs_ == model.outputs_
    meta, _ = read_response_meta(path)
    monkeypatch.undo()
    assert physics_mismatches(meta) == []
    meta["base_design_digest"] = "0" * 16  # the shipped base design was edited since
    assert [p.field for p in physics_mismatches(meta)] == ["base_design_digest"]


def test_too_little_usable_data_names_what_the_data_holds(setup):
    """Data with fewer than 4 ok period-1 points is refused naming the status counts (and the ok
    points' motions), so the cause (every point not steady, say) shows in the one line."""
    space, base, _ = setup
    data, ok = _synthetic(space, base, 40, 11)
    status = np.where(ok, "not_steady", "infeasible").astype(object)
    status[np.flatnonzero(ok)[:2]] = "ok"
    motion = np.where(status == "ok", "period-1", None).astype(object)
    with pytest.raises(InputError) as err:
        ResponseSurrogate(space, base, members=2, hidden=(8,), epochs=2).fit({**data, "status": status,
                                                                               "motion": motion})
    text = str(err.value)
    n_ns, n_inf = int((status == "not_steady").sum()), int((status == "infeasible").sum())
    assert f"2 ok period-1 points of 40 (2 ok (2 period-1), {n_inf} infeasible, {n_ns} not_steady)" in text, text
    assert "at least 4" in text

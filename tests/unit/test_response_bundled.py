"""The shipped response surrogate (surrogates/data/response_located.pt, made by
``make response-model``): it loads on a fresh clone with the installed physics, carries its
quality record, and answers for the located design what the full model says, within its own
stated uncertainty."""

import math

import numpy as np
import pytest

import webgear
from physics.design import shipped_design
from physics.evaluate import evaluate
from surrogates.response_io import read_response_meta


@pytest.fixture(scope="module")
def model():
    return webgear.bundled_response()  # refuses (InputError) if the physics changed since training


def test_bundled_model_is_the_located_space_with_its_quality_record(model):
    assert model.meta_["base_design"] == "located"
    q = model.quality_
    for key in ("headline", "calibration", "classifier", "parity", "learning_curve", "active_learning"):
        assert q.get(key) is not None, key
    assert q["n_test"] >= 1000  # the held-out Sobol' set
    assert q["period_1"]["n"] >= 1000
    sizes = [row["n_train"] for row in q["learning_curve"]]
    assert sizes == sorted(sizes) and len(sizes) >= 3


def test_bundled_model_predicts_the_located_design_like_the_full_model(model):
    """Reference: the full model (Reynolds bearings, default settings) on the located design.
    Tolerance: 3 calibrated standard deviations of the prediction (a calibrated model puts about
    99.7 % of its errors there; the data's learned bearing and the Reynolds one differ too)."""
    d = shipped_design("located")
    p = model.predict_all(d)
    assert p.feasible[0] and p.proba[0, 0] > 0.5
    r = evaluate(d)
    assert str(r.status[0]) == "ok"
    truth = {"imbalance": float(r.imbalance[0]), "dlc_1": float(r.dlc[0, 0]), "dlc_2": float(r.dlc[0, 1]),
             "lsc_1": float(r.lsc[0, 0]), "lsc_2": float(r.lsc[0, 1])}
    for k, v in truth.items():
        j = model.outputs_.index(k)
        mean, std = p.mean[0, j], p.std[0, j]
        assert math.isfinite(mean) and std > 0
        assert abs(mean - v) <= 3 * std, (k, mean, std, v)


def test_bundled_file_records_the_physics_that_made_it():
    from importlib import resources
    path = resources.files("surrogates") / "data" / "response_located.pt"
    meta, state = read_response_meta(path)
    assert meta["physics_fingerprint"] and meta["base_design_digest"]
    assert meta["settings"]["bearing"] == "surrogate" and meta["settings"]["options"]["mesh_reuse"] is True
    assert all(np.all(np.isfinite(t.numpy())) for t in state.values())

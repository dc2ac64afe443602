"""The shipped response surrogates (webgear/surrogates/data/response_located.pt and
response_located_harmonic.pt, made by ``make response-model``): they load on a fresh clone with
the installed physics, carry their quality records, and answer for the located design what the
full model says, within their own stated uncertainty (the harmonic tier: within the accuracy
targets too)."""

import math

import numpy as np
import pytest

import webgear
from webgear.physics.design import shipped_design
from webgear.physics.evaluate import evaluate
from webgear.surrogates.response_io import read_response_meta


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
    path = resources.files("webgear.surrogates") / "data" / "response_located.pt"
    meta, state = read_response_meta(path)
    assert meta["physics_fingerprint"] and meta["base_design_digest"]
    assert meta["settings"]["bearing"] == "surrogate" and meta["settings"]["options"]["mesh_reuse"] is True
    assert all(np.all(np.isfinite(t.numpy())) for t in state.values())


@pytest.fixture(scope="module")
def harmonic():
    return webgear.bundled_response(tier="harmonic")


def test_bundled_harmonic_tier_meets_the_targets_where_trusted(harmonic):
    """Its own quality record (``make response-model``'s held-out set): the trusted designs'
    p95 errors within the accuracy targets, the gate measured against the full model."""
    from webgear.surrogates.response_quality import TARGETS
    gate = harmonic.quality_["gate"]
    assert gate["n_trusted"] >= 1000 and gate["gate_balanced_accuracy"] > 0.95
    head = gate["trusted"]["headline"]
    for key in ("imbalance_abs_p95", "imbalance_low_tenth_abs_p95", "dlc_rel_p95", "lsc_rel_p95",
                "rms_acceleration_rel_p95"):
        assert head[key] <= TARGETS[key], (key, head[key], TARGETS[key])
    lo, hi = TARGETS["coverage_2std"]
    for out in ("imbalance", "dlc_1", "dlc_2", "lsc_1", "lsc_2"):
        assert lo <= gate["trusted"]["calibration_within_2std"][out] <= hi, out
    assert harmonic.train_info_["n_regression_trusted"] >= 1000


@pytest.mark.parametrize("changes", [{}, {"ring.thickness_m": 0.004}, {"web.mass_factor": 3.0}])
def test_bundled_harmonic_tier_predicts_like_the_full_model(harmonic, changes):
    """Reference: the full model with the data's own settings (learned bearing, LTCA reuse).
    Tolerance: the accuracy targets (imbalance 0.005 absolute; DLC 1 %, LSC 0.5 %, RMS
    acceleration 5 % relative), and imbalance, DLC and LSC within 3 calibrated std; measured:
    0.0007 / 0.07 % / 0.04 % / 0.4 % at most, 1.6 std at most."""
    from webgear.surrogates.response_harmonic import _options_of
    d = shipped_design("located").updated(changes) if changes else shipped_design("located")
    p = harmonic.predict_all(d)
    assert p.feasible[0] and p.trusted[0]
    _, opts = _options_of(harmonic.manifest_["evaluator"]["settings"])
    r = evaluate(d, options=opts)
    assert str(r.status[0]) == "ok"
    truth = {"imbalance": (float(r.imbalance[0]), 0.005, False)}
    for i in (0, 1):
        truth[f"dlc_{i + 1}"] = (float(r.dlc[0, i]), 0.01, True)
        truth[f"lsc_{i + 1}"] = (float(r.lsc[0, i]), 0.005, True)
        truth[f"rms_acceleration_{i + 1}_m_per_s2"] = (float(r.rms_acceleration_m_per_s2[0, i]), 0.05, True)
    for k, (v, tol, relative) in truth.items():
        j = harmonic.outputs_.index(k)
        mean, std = p.mean[0, j], p.std[0, j]
        err = abs(mean - v) / (abs(v) if relative else 1.0)
        assert err <= tol, (k, mean, v)
        if not k.startswith("rms"):
            assert abs(mean - v) <= 3 * std, (k, mean, std, v)

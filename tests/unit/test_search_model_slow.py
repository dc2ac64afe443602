"""The search model's calibration on held-out full-model points of the located campaign (about 2
minutes on 2 cores: 64 candidates at 3 band points on the full model)."""

import numpy as np
import pytest

from webgear.optimize.search_model import BalanceSearchModel, needed_outputs

from search_model_helpers import located_points, located_problem

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def fitted(tmp_path_factory):
    spec, space_spec, problem = located_problem()
    root = tmp_path_factory.mktemp("points")
    train = located_points(root / "train", 40, 1)
    test = located_points(root / "test", 24, 2)
    model = BalanceSearchModel(space_spec.space, problem.base, space_spec.settings, needed_outputs(spec), workers=1)
    return model.fit(train), test


def test_the_correction_is_calibrated_on_held_out_points(fitted):
    """The held-out z-scores: at least 80 % inside the 2-std band (a calibrated Gaussian: 95 %; the
    uncalibrated GP std gave 57-83 % on these outputs), a robust spread (1.4826 x median |z|: 1 for
    a standard normal) between 0.3 and 1.5 -- the std is not many times too small or too large."""
    model, test = fitted
    pred = model.predict_all(test)
    ok = (test["status"].to_numpy() == "ok") & pred.feasible
    assert ok.sum() >= 30
    for j, name in enumerate(pred.outputs):
        z = (test[name].to_numpy(float)[ok] - pred.mean[ok, j]) / pred.std[ok, j]
        assert np.all(np.isfinite(z)), name
        assert np.mean(np.abs(z) <= 2.0) >= 0.8, (name, np.sort(np.abs(z)))
        assert 0.3 <= 1.4826 * np.median(np.abs(z)) <= 1.5, (name, np.median(np.abs(z)))


def test_the_correction_improves_on_the_balance(fitted):
    """DLC: the corrected prediction's median error held out is below the balance's own."""
    model, test = fitted
    pred = model.predict_all(test)
    ok = (test["status"].to_numpy() == "ok") & pred.feasible
    for half in (1, 2):
        y = test[f"dlc_{half}"].to_numpy(float)[ok]
        corrected = np.median(np.abs(pred.column(f"dlc_{half}")[ok] - y))
        balance = np.median(np.abs(pred.harmonic[f"hb_dlc_{half}"][ok] - y))
        assert corrected < balance, (half, corrected, balance)


def test_flagged_full_gives_flagged_designs_no_prediction(fitted):
    model, test = fitted
    spec, space_spec, problem = located_problem()
    full = BalanceSearchModel(space_spec.space, problem.base, space_spec.settings, ["imbalance"], flagged="full",
                              workers=1)
    full._cache = dict(model._cache)   # the same balance, solved once
    pred = full.fit(test).predict_all(test)
    both = model.predict_all(test)
    flagged = both.feasible & ~both.trusted
    assert flagged.any()
    assert not pred.feasible[flagged].any()
    assert all("spline stop reaches its clearance" in r for r in pred.reason[flagged])
    assert np.all(np.isfinite(pred.mean[pred.feasible]))

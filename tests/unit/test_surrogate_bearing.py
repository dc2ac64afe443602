"""The bearing surrogate pipeline on the Ocvirk fixture: accuracy, determinism, checkpoints,
the BearingModel protocol and out-of-range handling."""

import json
import warnings

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.bearing.protocol import BearingModel
from webgear.physics.datagen import DatasetSpec, InProcessExecutor, generate
from webgear.physics.bearing.analytic import ShortBearing
from webgear.physics.errors import InputError
from webgear.physics.space import DesignSpace
from webgear.surrogates.bearing import BearingSurrogate, SurrogateRangeWarning
from webgear.surrogates.model import MLPSurrogate
from webgear.surrogates.train import assess_bearing, train_bearing
from webgear.cli.main import main

VARS = {"ld": {"low": 0.25, "high": 2.0, "scale": "log"},
        "eccentricity": {"low": 0.02, "high": 0.95, "scale": "logit"},
        "cavitation": {"levels": ["reynolds", "gumbel"]}}
FAST = {"members": 3, "epochs": 150, "hidden": (48, 48), "batch_size": 32}


def _spec(n, seed):
    return DatasetSpec.from_dict({"dataset": {"name": f"ocvirk{seed}", "evaluator": "bearing.ocvirk",
                                              "n_points": n, "seed": seed, "chunk_size": 256}, "variables": VARS})


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    root = tmp_path_factory.mktemp("surr")
    generate(_spec(768, 1), root / "train", InProcessExecutor(), progress=False)
    generate(_spec(512, 2), root / "test", InProcessExecutor(), progress=False)
    return root


@pytest.fixture(scope="module")
def trained(data):
    return train_bearing(data / "train", **FAST)


def test_learns_the_fixture_on_a_held_out_sobol_set(trained, data):
    rep = assess_bearing(trained, data / "test")
    # a deliberately small 3 x (48, 48) ensemble, 150 epochs on 768 points (2 s): observed S p99
    # 2.4 %, coefficients p99 1.8 % of the matrix norm, attitude worst 0.6 deg, coverage 95 %;
    # the tolerances leave a factor ~2.5 for machine variation (the shipped model is judged by
    # benchmarks/surrogate_bearing.py against the targets)
    assert rep["errors"]["sommerfeld"]["p99"] < 0.06
    assert rep["coefficients_p99"] < 0.05
    assert rep["errors"]["attitude_deg"]["max"] < 1.5
    assert 0.85 < rep["coverage"]["all"] < 1.0


def test_same_seed_same_model_other_seed_other_model(trained, data):
    again = train_bearing(data / "train", **FAST)
    other = train_bearing(data / "train", **{**FAST, "seed": 1})
    a = trained.dimensionless([0.5, 1.5], [0.3, 0.8], "gumbel")
    b = again.dimensionless([0.5, 1.5], [0.3, 0.8], "gumbel")
    c = other.dimensionless([0.5, 1.5], [0.3, 0.8], "gumbel")
    assert_allclose(a.K, b.K, rtol=0, atol=0)  # bit-identical for the same seed
    assert_allclose(a.std["K"], b.std["K"], rtol=0, atol=0)
    assert not np.allclose(a.K, c.K, rtol=1e-6)


def test_checkpoint_round_trip_and_mismatched_space_refused(trained, tmp_path):
    path = trained.model.save(tmp_path / "m.pt")
    with pytest.raises(InputError, match="exists already"):
        trained.model.save(path)
    back = BearingSurrogate.load(path)
    a, b = trained.dimensionless(0.7, [0.1, 0.5, 0.9]), back.dimensionless(0.7, [0.1, 0.5, 0.9])
    assert_allclose(a.sommerfeld, b.sommerfeld, rtol=0, atol=0)
    assert_allclose(a.std["C"], b.std["C"], rtol=0, atol=0)
    assert back.model.manifest_["spec_digest"] == trained.model.manifest_["spec_digest"]
    other = DesignSpace.from_dict({**VARS, "ld": {"low": 0.25, "high": 3.0, "scale": "log"}})
    with pytest.raises(InputError, match="was trained on the design space"):
        MLPSurrogate.load(path, space=other)
    MLPSurrogate.load(path, space=DesignSpace.from_dict(VARS))  # the right space loads
    junk = tmp_path / "junk.pt"
    junk.write_bytes(b"not a model")
    with pytest.raises(InputError, match="is not a webgear model file"):
        MLPSurrogate.load(junk)


def test_protocol_shapes_and_std(trained):
    assert isinstance(trained, BearingModel)
    r = trained.dimensionless(np.array([[0.5], [1.0]]), np.array([0.2, 0.4, 0.6]), "reynolds")
    assert r.sommerfeld.shape == (2, 3) and r.K.shape == (2, 3, 2, 2) and r.C.shape == (2, 3, 2, 2)
    assert set(r.std) == {"sommerfeld", "attitude_rad", "K", "C"}
    assert np.all(r.std["K"] > 0) and r.std["C"].shape == (2, 3, 2, 2)
    assert r.from_solver.shape == (2, 3) and not r.from_solver.any()  # all predictions


def test_out_of_range_is_an_error_or_an_announced_fallback(trained):
    with pytest.raises(InputError, match="eccentricity = 0.97"):
        trained.dimensionless(0.5, [0.5, 0.97])
    with pytest.raises(InputError, match="ld = 3.0"):
        trained.dimensionless(3.0, 0.5)
    fb = BearingSurrogate(trained.model, on_out_of_range="fallback", fallback=ShortBearing())
    with pytest.warns(SurrogateRangeWarning, match="1 bearing point"):
        r = fb.dimensionless(0.5, [0.5, 0.97])
    exact = ShortBearing().dimensionless(0.5, 0.97)
    assert_allclose(r.K[1], exact.K, rtol=0)          # the outside point is the fallback's answer
    # ... and is marked as such: not a prediction, its std = 0 is no claim of certainty
    assert r.from_solver.tolist() == [False, True]
    assert r.std["K"][0].min() > 0 and np.all(r.std["K"][1] == 0) and np.all(np.isfinite(r.std["C"]))
    assert_allclose(r.sommerfeld[0], ShortBearing().dimensionless(0.5, 0.5).sommerfeld, rtol=0.05)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fb.dimensionless(0.5, 0.5)  # inside: no warning


def test_validation_split_is_calibrated_to_95_percent(trained, data):
    from webgear.physics.datagen import load_dataset
    from webgear.surrogates.metrics import coverage
    df, _ = load_dataset(data / "train")
    val = df.iloc[trained.model.val_rows_]
    m, s = trained.model.predict_mean_std(val)
    names = trained.model.outputs_
    cov = coverage(dict(zip(names, m.T)), dict(zip(names, s.T)), val)
    # the std scale is the 95th percentile of |error|/std on this split, so per output the
    # coverage is 95 % up to one point in 115
    for k in names:
        assert_allclose(cov[k], 0.95, atol=0.01)


def test_cli_train_bearing(data, tmp_path, capsys):
    out = tmp_path / "cli.pt"
    argv = ["train", "bearing", "--data", str(data / "train"), "--test", str(data / "test"), "--out", str(out),
            "--members", "2", "--epochs", "20", "--hidden", "16,16", "--json"]
    assert main(argv) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["n_test"] == 512 and set(rep["errors"]) >= {"sommerfeld", "attitude_deg", "Kxy", "Cyy"}
    assert out.is_file() and rep["size_bytes"] == out.stat().st_size
    assert main(argv) == 2  # no silent overwrite
    assert "exists already" in capsys.readouterr().err

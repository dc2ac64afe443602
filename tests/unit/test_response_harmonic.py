"""The response surrogate's harmonic tier (webgear.surrogates.response_harmonic) on a tiny space: the
harmonic balance's columns beside a dataset (equal to the per-design balance, resumable), the
tier trained and predicting through the CLI, its gate, save/load, and the full-model fallback of
a design it does not trust.

Ten points of dynamics.full over the ring thickness and the timing error of the located design
with the cheapest settings that settle (as test_response_e2e): the numbers are not physics to
use, but every step a user takes.
"""

import json

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from webgear.physics.datagen import InProcessExecutor, generate
from webgear.physics.datagen.response import design_of
from webgear.physics.datagen.spec import DatasetSpec
from webgear.physics.design import shipped_design
from webgear.cli.main import main

from response_helpers import TINY_TRAIN, run_cli as _run, tiny_spec

SPEC = tiny_spec("tiny_harmonic", seed=5)


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    root = tmp_path_factory.mktemp("harmonic")
    generate(DatasetSpec.from_dict(SPEC), root / "ds", InProcessExecutor(), progress=False)
    assert main(["dataset", "harmonic", str(root / "ds"), "--workers", "1", "--json"]) == 0
    code = main(["train", "response", "--harmonic", "--data", str(root / "ds"), "--out", str(root / "m.pt"),
                 *TINY_TRAIN, "--json"])
    assert code == 0
    return root


def _balance(point):
    """The per-design path: the dataset's settings, build_model, harmonic_response."""
    from webgear.physics.dynamics.harmonic import harmonic_response
    from webgear.physics.dynamics.model import build_model
    from webgear.surrogates.response_harmonic import _options_of
    base, opts = _options_of(SPEC["settings"] | {"base_design": "located"})
    return harmonic_response(build_model(design_of(base, point), options=opts))


def test_dataset_columns_are_the_per_design_balance(trained):
    from webgear.surrogates.response_harmonic import HB_COLUMNS, harmonic_file
    hb = pd.read_parquet(harmonic_file(trained / "ds"))
    data = pd.read_parquet(trained / "ds" / "data.parquet")
    assert list(hb.columns) == ["point", *HB_COLUMNS]
    assert set(hb["point"]) == set(data.loc[data["status"] != "infeasible", "point"])
    row = data[data["point"] == hb["point"].iloc[3]].iloc[0]
    h = _balance({k: row[k] for k in SPEC["variables"]})
    got = hb.iloc[3]
    # the columns come from harmonic_batch: equal to the per-design balance to 1e-10 relative (the
    # imbalance, a difference of two DLCs, to 2e-15 absolute)
    assert_allclose([got["hb_dlc_1"], got["hb_dlc_2"], got["hb_imbalance"], got["hb_reach_2"]],
                    [h.dlc[0], h.dlc[1], h.imbalance, h.stop_reach[1]], rtol=1e-10)
    assert not (trained / "ds" / "harmonic_s96_p8.parts").exists()  # joined and cleaned up


def test_dataset_harmonic_resumes_from_its_stored_parts(trained, tmp_path, monkeypatch):
    """An interrupted run keeps its finished parts: a rerun reads them instead of solving again."""
    import shutil

    from webgear.surrogates import response_harmonic as rh
    ds = tmp_path / "ds"
    shutil.copytree(trained / "ds", ds)
    done = pd.read_parquet(rh.harmonic_file(ds))
    rh.harmonic_file(ds).unlink()
    parts = rh.harmonic_file(ds).with_suffix(".parts")
    parts.mkdir()
    done.assign(hb_dlc_1=-1.0).to_parquet(parts / "part_00000.parquet")  # the one 512-point block, marked

    def refuse(*a, **k):
        raise AssertionError("a stored part was computed again")
    monkeypatch.setattr(rh, "_chunk", refuse)
    out = pd.read_parquet(rh.harmonic_dataset(ds, workers=1, progress=False))
    assert (out["hb_dlc_1"] == -1.0).all() and len(out) == len(done)


def test_train_harmonic_writes_the_tier_with_its_gate_record(trained):
    from webgear.surrogates.response_harmonic import HarmonicResponseSurrogate
    from webgear.surrogates.response_io import load_response
    m = load_response(trained / "m.pt")
    assert isinstance(m, HarmonicResponseSurrogate) and m.tier == "harmonic"
    assert (m.samples, m.parametric) == (96, 8)
    gate = m.quality_["gate"]
    assert gate["n_period_1"] == m.quality_["period_1"]["n"]
    assert sum(map(sum, gate["gate_confusion"]["counts"])) == gate["n_period_1"]


def test_predict_json_carries_the_gate_and_the_balance(trained, capsys):
    from webgear.surrogates.response_io import load_response
    code, out, err = _run(capsys, ["predict", "--model", str(trained / "m.pt"), "--design", "located",
                                   "--set", "ring.thickness_m=0.004", "--json"])
    assert code == 0, err
    got = json.loads(out)
    assert got["tier"] == "harmonic"
    timing = shipped_design("located").gear_pair.errors.timing_error_m
    h = _balance({"ring.thickness_m": 0.004, "gear_pair.errors.timing_error_m": timing})
    assert_allclose(got["stop_reach"], h.stop_reach, rtol=1e-12)
    assert_allclose(got["harmonic_balance"]["dlc_1"], h.dlc[0], rtol=1e-12)
    assert got["trusted"] is bool(np.all(h.stop_reach <= 1))
    p = load_response(trained / "m.pt").predict_all(shipped_design("located").updated({"ring.thickness_m": 0.004}))
    j = p.outputs.index("dlc_1")
    assert_allclose(got["dlc"][0], p.mean[0, j], rtol=1e-12)
    # DLC is the balance's times a learned ratio near 1 (the balance is within a few % of the full model)
    assert 0.8 < got["dlc"][0] / h.dlc[0] < 1.25


def test_columns_given_or_computed_predict_alike_and_round_trip(trained, tmp_path):
    from webgear.surrogates.response_harmonic import HB_COLUMNS, with_harmonic
    from webgear.surrogates.response_io import load_response
    m = load_response(trained / "m.pt")
    df, _ = with_harmonic(trained / "ds", compute=False)
    given = m.predict_all(df)
    computed = m.predict_all(df.drop(columns=list(HB_COLUMNS)))
    assert_allclose(computed.mean, given.mean, rtol=1e-12, equal_nan=True)
    np.testing.assert_array_equal(computed.trusted, given.trusted)
    m.save(tmp_path / "again.pt")
    again = load_response(tmp_path / "again.pt").predict_all(df)
    np.testing.assert_array_equal(again.mean, given.mean)
    np.testing.assert_array_equal(again.std, given.std)


def test_untrusted_design_is_flagged_and_falls_back_to_the_full_model(trained, capsys, monkeypatch):
    from webgear.surrogates import response_harmonic as rh
    real = rh.harmonic_columns

    def reaching(*a, **k):  # as if the ring's spline stop reached its clearance
        H = real(*a, **k)
        H[:, rh.HB_COLUMNS.index("hb_reach_2")] = 1.2
        return H
    monkeypatch.setattr(rh, "harmonic_columns", reaching)
    code, out, err = _run(capsys, ["predict", "--model", str(trained / "m.pt"), "--design", "located", "--json"])
    assert code == 0, err
    got = json.loads(out)
    assert got["trusted"] is False and got["stop_reach"][1] == 1.2
    assert "reaches its clearance" in got["untrusted_reason"]
    code, out, err = _run(capsys, ["predict", "--model", str(trained / "m.pt"), "--design", "located"])
    assert code == 0 and "NOT trusted" in out and "--fallback full" in out
    code, out, err = _run(capsys, ["predict", "--model", str(trained / "m.pt"), "--design", "located",
                                   "--fallback", "full", "--json"])
    assert code == 0, err
    got = json.loads(out)
    assert got["source"] == "full model" and "spline stop reach" in got["source_reason"]
    assert got["surrogate"]["trusted"] is False and len(got["dlc"]) == 2


def test_columns_of_other_balance_settings_are_refused(trained):
    from webgear.physics.errors import InputError
    from webgear.surrogates.response_harmonic import with_harmonic
    from webgear.surrogates.response_io import load_response
    m = load_response(trained / "m.pt")
    df, _ = with_harmonic(trained / "ds", compute=False)
    assert df.attrs["harmonic_settings"] == {"samples": 96, "parametric": 8}
    df.attrs["harmonic_settings"] = {"samples": 48, "parametric": 4}   # as with_harmonic(..., 48, 4) makes them
    with pytest.raises(InputError, match="other harmonic-balance settings"):
        m.predict_all(df)


def test_harmonic_training_needs_its_columns_or_says_which_command(trained, tmp_path):
    import shutil

    from webgear.physics.errors import InputError
    from webgear.surrogates.response_harmonic import harmonic_file, with_harmonic
    ds = tmp_path / "ds"
    shutil.copytree(trained / "ds", ds)
    harmonic_file(ds).unlink()
    with pytest.raises(InputError, match="webgear dataset harmonic"):
        with_harmonic(ds, compute=False)


def test_bundled_harmonic_tier_is_named_by_its_tier():
    from webgear.physics.errors import InputError
    from webgear.surrogates.response_io import bundled_response
    with pytest.raises(InputError, match="tier"):
        bundled_response(tier="medium")


def test_design_the_balance_refuses_gets_no_numbers_and_says_why(trained, capsys, monkeypatch):
    """A buildable design whose balance cannot be solved (a half open at rest): NaN predictions
    (null in JSON), not trusted, and the reason; never a number from a NaN input."""
    from webgear.surrogates import response_harmonic as rh
    from webgear.surrogates.response_io import load_response
    monkeypatch.setattr(rh, "harmonic_columns", lambda settings, rows, *a, **k: np.full((len(rows), len(rh.HB_COLUMNS)),
                                                                                       np.nan))
    p = load_response(trained / "m.pt").predict_all(shipped_design("located"))
    assert p.feasible[0] and not p.trusted[0] and np.isnan(p.mean[0]).all() and np.isnan(p.std[0]).all()
    code, out, err = _run(capsys, ["predict", "--model", str(trained / "m.pt"), "--design", "located", "--json"])
    assert code == 0, err
    got = json.loads(out)
    assert got["dlc"] == [None, None] and got["trusted"] is False
    assert "could not be solved" in got["untrusted_reason"]


def test_trusted_and_flagged_rows_are_answered_by_their_own_ensembles(trained):
    """Trusted rows: the ensemble trained on trusted designs only, with its calibration; flagged
    rows: the one trained on every period-1 design, calibrated on the flagged validation rows."""
    from webgear.surrogates import response_harmonic as rh
    from webgear.surrogates.response_harmonic import HB_COLUMNS, with_harmonic
    from webgear.surrogates.response_io import load_response
    m = load_response(trained / "m.pt")
    info = m.train_info_
    assert 4 <= info["n_regression_trusted"] <= info["n_regression"]
    df, _ = with_harmonic(trained / "ds", compute=False)
    df = df[df["status"] != "infeasible"].reset_index(drop=True)
    p = m.predict_all(df)
    assert p.trusted.any()
    flagged = df.copy()
    flagged["hb_reach_1"] = 1.5  # the same designs, as if a stop reached its clearance
    q = m.predict_all(flagged)
    assert not q.trusted.any()
    t = np.flatnonzero(p.trusted)

    def features(frame):  # by hand: the balance's features, the static offsets
        from webgear.surrogates.response_exact import exact_columns
        m._hb_now = frame[list(HB_COLUMNS)].to_numpy(float)
        try:
            cols = m.values(frame)
            exact, feasible, _ = exact_columns(m.base, cols, m.mesh)
            st = m.statics(cols, exact, feasible)
            return m.features(cols, exact, st), m.offsets(st)
        finally:
            del m._hb_now
    ratio = [j for j, c in enumerate(m.outputs_) if rh.RATIO.get(c.replace("_m_per_s2", ""))]
    keep = [j for j in range(len(m.outputs_)) if j not in ratio]   # not scaled by the balance afterwards
    F, O = features(df)
    want_t = m._ensemble(m.reg_trusted_, m.transform_trusted_, m.std_scale_trusted_, F[t], O[t])
    assert_allclose(p.mean[t][:, keep], want_t[0][:, keep], rtol=1e-12)
    assert_allclose(p.std[t][:, keep], want_t[1][:, keep], rtol=1e-12)
    assert_allclose(m.predict_all_features(F[t], O[t], trusted=np.ones(len(t), bool)), want_t[0], rtol=1e-12)
    F, O = features(flagged)
    want_f = m._ensemble(m.reg_, m.transform_, m.std_scale_groups_[1], F[t], O[t])
    assert_allclose(m.predict_all_features(F[t], O[t]), want_f[0], rtol=1e-12)
    assert_allclose(q.mean[t][:, keep], want_f[0][:, keep], rtol=1e-12)
    assert_allclose(q.std[t][:, keep], want_f[1][:, keep], rtol=1e-12)
    # (the tiny set's period-1 designs are all trusted, so both ensembles learned the same rows):
    # shifting the trusted ensemble's output layer moves the trusted answers only
    from webgear.surrogates.response_net import NumpyEnsemble
    net = m.reg_trusted_
    m.reg_trusted_ = NumpyEnsemble(net.weights, net.biases[:-1] + [net.biases[-1] + 0.5])
    p2, q2 = m.predict_all(df), m.predict_all(flagged)
    # (the tiny set's balance is exact to 1e-8: the learned parts are that small, hence exact equality)
    assert not np.array_equal(p2.mean[t], p.mean[t])
    np.testing.assert_array_equal(q2.mean, q.mean)


def test_a_harmonic_model_file_without_the_trusted_regression_is_refused(trained, tmp_path):
    """Files of the earlier single-regression harmonic tier: refused, naming the command that remakes them."""
    from webgear.physics.errors import InputError
    from webgear.surrogates.checkpoint import write_blob
    from webgear.surrogates.response_io import FORMAT, load_response, read_response_meta
    meta, state = read_response_meta(trained / "m.pt")
    meta["harmonic"].pop("trusted")
    old = {k: v for k, v in state.items() if not k.startswith("reg_trusted.")}
    write_blob(tmp_path / "old.pt", FORMAT, meta, old)
    with pytest.raises(InputError, match="webgear train response --harmonic"):
        load_response(tmp_path / "old.pt")


def test_too_few_trusted_training_points_are_refused(trained):
    from webgear.physics.errors import InputError
    from webgear.surrogates.response_harmonic import HarmonicResponseSurrogate, with_harmonic
    from webgear.surrogates.response_io import load_response
    m = load_response(trained / "m.pt")
    df, man = with_harmonic(trained / "ds", compute=False)
    df["hb_reach_2"] = 2.0  # no design trusted
    with pytest.raises(InputError, match="trusted ok period-1 points"):
        HarmonicResponseSurrogate(m.space, m.base, members=2, epochs=5, hidden=(8,)).fit(df, df, manifest=man)


@pytest.mark.slow  # the workers start and import the model: about 25 s on a loaded 2-core machine
def test_a_worker_pool_gives_the_in_process_columns_in_order():
    """Two workers (the datasets' local pool, which Ctrl-C stops cleanly) over two chunks (64
    designs and 3) return the in-process columns, bit for bit and in the rows' order."""
    from webgear.surrogates import response_harmonic as rh
    rows = [{"ring.thickness_m": t, "gear_pair.errors.timing_error_m": 0.0}
            for t in np.linspace(0.003, 0.006, rh.CHUNK + 3)]
    one = rh.harmonic_columns(SPEC["settings"], rows, workers=1)
    two = rh.harmonic_columns(SPEC["settings"], rows, workers=2)
    assert one.shape == (len(rows), len(rh.HB_COLUMNS)) and np.isfinite(one).all()
    np.testing.assert_array_equal(two, one)

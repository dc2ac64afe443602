"""Active learning (webgear.surrogates.active): the acquisition, the diverse batch, and the loop through
the real data-generation pipeline (on the seconds-long Ocvirk evaluator, with a stand-in model
whose uncertainty is known, so the chosen points can be checked)."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from webgear.physics.datagen import InProcessExecutor, generate, load_spec
from webgear.physics.errors import InputError
from webgear.surrogates.active import greedy_diverse, propose, run_active, scores, unit_coordinates
from webgear.surrogates.response import ResponsePrediction

SPEC = Path(__file__).resolve().parents[2] / "datasets" / "specs" / "bearing_ocvirk_demo.toml"


class Oracle:
    """A model whose spread grows with the eccentricity and whose imbalance is low at small L/D."""

    def __init__(self, space):
        self.space = space

    def predict_all(self, X):
        ld, e = np.asarray(X["ld"], float), np.asarray(X["eccentricity"], float)
        n = len(ld)
        mean = np.column_stack([ld / 2, np.ones(n), np.ones(n)])
        std = np.column_stack([0.01 + e, 0.01 + e, 0.01 + e])
        feasible = e < 0.9  # a stand-in for exact infeasibility
        proba = np.column_stack([np.ones(n), np.zeros(n), np.zeros(n)])
        return ResponsePrediction(["imbalance", "dlc_1", "lsc_1"], mean, std, proba, {}, feasible,
                                  np.array([""] * n, dtype=object))


def _spec():
    s = load_spec(SPEC)
    return type(s)(**{**s.__dict__, "n_points": 16, "chunk_size": 8})


def test_scores_rank_by_spread_and_never_pick_infeasible():
    spec = _spec()
    X = {"ld": np.array([0.5, 0.5, 1.0, 0.3]), "eccentricity": np.array([0.1, 0.5, 0.5, 0.95]),
         "cavitation": np.array(["reynolds"] * 4, dtype=object)}
    d, w = scores(Oracle(spec.space).predict_all(X))
    assert np.isneginf(d[3]) and np.isneginf(w[3])
    assert d[1] > d[0]                       # more spread, more disagreement
    assert_allclose(d[1], d[2], rtol=1e-12)  # same spread
    assert w[1] > w[2]                       # same spread, but lower imbalance: where an optimiser looks


def test_a_gated_model_is_taught_only_where_it_is_trusted():
    # the harmonic tier's flagged designs go to the full model: no point is spent on them
    spec = _spec()
    X = {"ld": np.array([0.5, 0.5, 1.0, 0.3]), "eccentricity": np.array([0.1, 0.5, 0.5, 0.95]),
         "cavitation": np.array(["reynolds"] * 4, dtype=object)}
    p = Oracle(spec.space).predict_all(X)
    p.trusted = np.array([True, False, True, True])
    d, w = scores(p)
    assert np.isneginf(d[1]) and np.isneginf(w[1])  # the most uncertain, but flagged
    assert np.isneginf(d[3])                        # trusted but not buildable
    assert np.isfinite(d[[0, 2]]).all() and np.isfinite(w[[0, 2]]).all()
    p.trusted = np.zeros(4, bool)
    with pytest.raises(InputError, match="trusts"):
        scores(p)


def test_greedy_batch_keeps_its_distance():
    U = np.array([[0.0, 0.0], [0.01, 0.0], [0.5, 0.5], [1.0, 1.0]])
    score = np.array([4.0, 3.0, 2.0, -np.inf])
    assert greedy_diverse(score, U, 3, 0.1) == [0, 2]           # 1 too close to 0; 3 infeasible
    assert greedy_diverse(score, U, 3, 0.1, taken=np.array([2])) == [0]


def test_propose_takes_buildable_diverse_points_half_by_interest():
    spec = _spec()
    pts = propose(Oracle(spec.space), spec.space, 8, 512, seed=3, min_distance=0.05)
    assert len(pts["ld"]) == 8
    assert np.all(pts["eccentricity"] < 0.9)
    U = unit_coordinates(spec.space, pts)
    dist = np.linalg.norm(U[:, None] - U[None], axis=-1) + np.eye(8)
    assert dist.min() >= 0.05


def test_loop_evaluates_each_round_and_resumes(tmp_path):
    spec = _spec()
    init = generate(spec, tmp_path / "init", InProcessExecutor(), progress=False).data
    fits = []

    def fit(data):
        fits.append(len(data))
        return Oracle(spec.space)

    res = run_active(spec, init, fit, tmp_path / "al", batch=4, rounds=2, n_candidates=256, seed=1,
                     executor_factory=InProcessExecutor, progress=False)
    assert fits == [16, 20]
    assert len(res.data) == 24 and res.data["point"].is_unique
    assert [r["added"] for r in res.rounds] == [4, 4]
    assert set(res.data["source"].dropna()) == {"active round 1", "active round 2"}
    # a rerun proposes the same batches and finds them stored
    again = run_active(spec, init, fit, tmp_path / "al", batch=4, rounds=2, n_candidates=256, seed=1,
                       executor_factory=InProcessExecutor, progress=False)
    pd.testing.assert_frame_equal(again.data, res.data)


def test_each_round_goes_through_frame_of(tmp_path):
    # the harmonic tier's rounds get their balance columns this way (with_harmonic(folder))
    spec = _spec()
    init = generate(spec, tmp_path / "init", InProcessExecutor(), progress=False).data
    seen = []

    def frame_of(folder):
        seen.append(Path(folder).name)
        df = pd.read_parquet(Path(folder) / "data.parquet")
        return df.assign(extra=1.0)

    res = run_active(spec, init, lambda d: Oracle(spec.space), tmp_path / "al", batch=4, rounds=2, n_candidates=256,
                     seed=1, executor_factory=InProcessExecutor, progress=False, frame_of=frame_of)
    assert seen == ["round_1", "round_2"]
    assert res.data["extra"].iloc[16:].eq(1.0).all() and res.data["extra"].iloc[:16].isna().all()
    assert res.data["point"].is_unique


def test_bad_loop_arguments_are_refused():
    spec = _spec()
    with pytest.raises(InputError, match="batch"):
        run_active(spec, pd.DataFrame({"point": [0]}), lambda d: None, "unused", batch=1, rounds=1,
                   executor_factory=InProcessExecutor)

"""Generate -> train -> predict for the response surrogate on a tiny space, through the CLI.

Ten points of dynamics.full over the ring thickness and the timing error of the located design,
with the cheapest settings that still settle (constant mesh stiffness, 8 steps per mesh period,
the short bearing): numbers that are not physics to use, but the whole path a user takes.
"""

import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.datagen import InProcessExecutor, generate
from webgear.physics.datagen.response import analytic_of
from webgear.physics.datagen.spec import DatasetSpec
from webgear.physics.design import shipped_design
from webgear.cli.main import main

from response_helpers import TINY_TRAIN, run_cli as _run, tiny_spec

SPEC = tiny_spec("tiny_response", seed=3)


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    root = tmp_path_factory.mktemp("response")
    generate(DatasetSpec.from_dict(SPEC), root / "ds", InProcessExecutor(), progress=False)
    code = main(["train", "response", "--data", str(root / "ds"), "--out", str(root / "m.pt"), *TINY_TRAIN,
                 "--json"])
    assert code == 0
    return root


def test_train_writes_a_model_with_its_quality_record(trained, capsys):
    from webgear.surrogates.response_io import load_response
    m = load_response(trained / "m.pt")
    rec = m.quality_
    assert rec["n_test"] == 3 and "held out" in rec["test_data"]  # 30 % of 10 points
    assert set(rec["headline"]) == {"imbalance_abs_p95", "imbalance_low_tenth_abs_p95", "dlc_rel_p95",
                                    "lsc_rel_p95", "rms_acceleration_rel_p95"}
    assert m.train_info_["n_regression"] + m.train_info_["n_regression_incomplete"] <= 7
    assert m.meta_["base_design"] == "located"


def test_predict_json_matches_python_and_exact_part(trained, capsys):
    from webgear.surrogates.response_io import load_response
    code, out, err = _run(capsys, ["predict", "--model", str(trained / "m.pt"), "--design", "located",
                                   "--set", "ring.thickness_m=0.004", "--json"])
    assert code == 0, err
    got = json.loads(out)
    d = shipped_design("located").updated({"ring.thickness_m": 0.004})
    p = load_response(trained / "m.pt").predict_all(d)
    j = p.outputs.index("dlc_1")
    assert_allclose(got["dlc"][0], p.mean[0, j], rtol=1e-12)
    assert_allclose(got["std"]["dlc"][0], p.std[0, j], rtol=1e-12)
    assert set(got["motion_probabilities"]) == {"period-1", "other motion", "failed"}
    assert_allclose(sum(got["motion_probabilities"].values()), 1.0, rtol=1e-6)
    ref = analytic_of(d)  # the exact part is the per-design analytic path
    assert_allclose(got["exact"]["ring_torsional_stiffness_Nm_per_rad"], ref["ring_torsional_stiffness_Nm_per_rad"],
                    rtol=1e-9)
    assert got["feasible"] is True and np.isfinite(got["imbalance"])


def test_predict_refuses_outside_the_space_in_one_line(trained, capsys):
    code, out, err = _run(capsys, ["predict", "--model", str(trained / "m.pt"), "--design", "located",
                                   "--set", "ring.thickness_m=0.007"])
    errors = [line for line in err.strip().splitlines() if not line.startswith("webgear: warning: ")]
    assert code == 2 and len(errors) == 1  # (the tiny model's missed targets are a warning line before it)
    assert "ring.thickness_m = 0.007 m: must be in the trained range [0.003, 0.006]" in err
    code, out, err = _run(capsys, ["predict", "--model", str(trained / "m.pt"), "--design", "located",
                                   "--set", "ring.length_m=0.012"])
    assert code == 2 and "ring.length_m = 0.012: must be 0.015 as in the model's base design" in err


def test_train_refusals_before_work(trained, capsys):
    import torch
    args = ["train", "response", "--data", str(trained / "ds"), "--out", str(trained / "m.pt")]
    code, _, err = _run(capsys, args)
    assert code == 2 and "--out" in err and "exists" in err
    if not torch.cuda.is_available():
        code, _, err = _run(capsys, args[:-1] + [str(trained / "n.pt"), "--device", "cuda"])
        assert code == 2 and "--device = 'cuda': is not available" in err


def test_predict_falls_back_to_the_full_model_when_asked(trained, capsys):
    """A design the surrogate refuses (a key outside its space), with --fallback full: answered by
    the full model at default settings, the same numbers as webgear.physics.evaluate (reference, 1e-12)."""
    from webgear.physics.evaluate import evaluate
    code, out, err = _run(capsys, ["predict", "--model", str(trained / "m.pt"), "--design", "located",
                                   "--set", "ring.length_m=0.012", "--fallback", "full", "--json"])
    assert code == 0, err
    got = json.loads(out)
    assert got["source"] == "full model" and "ring.length_m" in got["source_reason"]
    r = evaluate(shipped_design("located").updated({"ring.length_m": 0.012}))
    assert_allclose(got["imbalance"], float(r.imbalance[0]), rtol=1e-12)
    assert_allclose(got["dlc"], r.dlc[0], rtol=1e-12)

"""Long campaign cases (``make test-slow``): from scratch, and Ctrl-C in the verification then --resume."""

import json
import time

import pytest
from numpy.testing import assert_allclose

from optimize.campaign import run_campaign

pytestmark = pytest.mark.slow


def test_quick_from_scratch_campaign(tmp_path):
    """--quick --from-scratch: the campaign's own full-model points, a surrogate trained on them,
    the search and the verification; the recommended design verified feasible and better than the
    baseline on the verified robust objective. The issue's target is 2 minutes on 2 cores; the
    bound here leaves room for a loaded CI machine."""
    t0 = time.perf_counter()
    res = run_campaign("located", out=tmp_path / "run", quick=True, from_scratch=True, progress=False)
    wall = time.perf_counter() - t0
    assert res.status == "complete"
    run = res.run_dir
    m = json.loads((run / "data" / "initial" / "manifest.json").read_text())
    assert m["counts"]["points"] == 48           # [budget.quick] dataset_points, 16 candidates x 3 band points
    assert (run / "surrogate-r0.pt").exists()
    s = res.summary
    assert s["recommended"]["objective"]["verified"] < s["baseline"]["objective"]["verified"]
    assert all(c["satisfied"] for c in s["recommended"]["constraints"])
    assert wall < 360, wall


def test_ctrl_c_in_verification_then_resume_gives_the_uninterrupted_result(campaign_run, tmp_path, monkeypatch):
    import optimize.verify as verify_mod
    real = verify_mod.verify
    calls = {"n": 0}

    def flaky(*a, **kw):
        calls["n"] += 1
        if calls["n"] == 2:          # the first call is the baseline's; the second is round 0's
            raise KeyboardInterrupt
        return real(*a, **kw)

    monkeypatch.setattr(verify_mod, "verify", flaky)
    with pytest.raises(KeyboardInterrupt):
        run_campaign("located", out=tmp_path / "run", quick=True, progress=False)
    m = json.loads((tmp_path / "run" / "manifest.json").read_text())
    assert m["stages"]["verify-r0"]["status"] == "interrupted" and m["stages"]["search-r0"]["status"] == "done"
    monkeypatch.setattr(verify_mod, "verify", real)
    res = run_campaign("located", out=tmp_path / "run", resume=True, quick=True, progress=False)
    a, b = res.summary["recommended"], campaign_run.summary["recommended"]
    assert a["params"] == b["params"]
    assert_allclose(a["objective"]["verified"], b["objective"]["verified"], rtol=1e-9)
    assert_allclose(a["verified"]["dlc"], b["verified"]["dlc"], rtol=1e-9)

"""Long campaign cases (``make test-slow``): from scratch, and Ctrl-C in the verification then --resume."""

import json
import time

import pytest
from numpy.testing import assert_allclose

from webgear.optimize.campaign import run_campaign

pytestmark = pytest.mark.slow


def test_quick_from_scratch_campaign(tmp_path):
    """--quick --from-scratch with ``search_model = "network"``: the campaign's own full-model points
    (and one active-learning round), a surrogate trained on them,
    the search and the verification; the recommended design verified feasible and better than the
    baseline on the verified robust objective. The target is 2 minutes on 2 cores; the
    bound here leaves room for a loaded CI machine."""
    import dataclasses

    from webgear.optimize.campaign import load
    spec = load("located", quick=True)
    # one active-learning round of 12 points (4 candidates x 3 band points), where the surrogate is least sure
    spec = dataclasses.replace(spec, budget=dataclasses.replace(spec.budget, active_rounds=1, active_batch=12,
                                                                search_model="network", full_model_evaluations=80))
    t0 = time.perf_counter()
    res = run_campaign(spec, out=tmp_path / "run", from_scratch=True, progress=False)
    wall = time.perf_counter() - t0
    assert res.status == "complete"
    run = res.run_dir
    m = json.loads((run / "data" / "initial" / "manifest.json").read_text())
    assert m["counts"]["points"] == 48           # [budget.quick] dataset_points, 16 candidates x 3 band points
    assert json.loads((run / "data" / "active-1" / "manifest.json").read_text())["counts"]["points"] == 12
    assert (run / "surrogate-r0.pt").exists()
    s = res.summary
    assert s["recommended"]["objective"]["verified"] < s["baseline"]["objective"]["verified"]
    assert all(c["satisfied"] for c in s["recommended"]["constraints"])
    assert wall < 360, wall


def test_ctrl_c_in_verification_then_resume_gives_the_uninterrupted_result(campaign_run, tmp_path, monkeypatch):
    import webgear.optimize.verify as verify_mod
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


def test_refinement_round_retrains_in_a_trust_region_and_verifies_again(tmp_path):
    """With z = 0 every verified value 'disagrees' with its prediction, so the campaign refines:
    new full-model points in the trust region around the incumbent, a surrogate trained on the
    campaign's points (and its verified rows), another search, another verification; the
    recommended design is the best verified one of both rounds."""
    import dataclasses

    from webgear.optimize.campaign import load
    spec = load("located", quick=True)
    spec = dataclasses.replace(spec, budget=dataclasses.replace(spec.budget, refine_rounds=1, refine_points=24),
                               verification=dataclasses.replace(spec.verification, z=0.0))
    res = run_campaign(spec, out=tmp_path / "run", progress=False)
    st = json.loads((res.run_dir / "manifest.json").read_text())["stages"]
    assert all(st[k]["status"] == "done" for k in ("data-r1", "train-r1", "search-r1", "verify-r1"))
    assert json.loads((res.run_dir / "data" / "refine-1" / "manifest.json").read_text())["counts"]["points"] == 24
    r0 = json.loads((res.run_dir / "verification" / "r0.json").read_text())["candidates"]
    r1 = json.loads((res.run_dir / "verification" / "r1.json").read_text())["candidates"]
    # the trust region holds the incumbent's material and load path
    inc = min((c for c in r0 if c["verified_feasible"]), key=lambda c: c["objective_verified"])
    assert {c["params"]["ring.material"] for c in r1} == {inc["params"]["ring.material"]}
    best = min((c for c in r0 + r1 if c["verified_feasible"]), key=lambda c: c["objective_verified"])
    rec = res.summary["recommended"]
    assert_allclose(rec["objective"]["verified"], best["objective_verified"], rtol=1e-12)
    # the recommended file is the verified design itself, whichever round found it
    assert rec["params"] == best["params"]
    assert f'material = "{best["params"]["ring.material"]}"' in (res.run_dir / "recommended.toml").read_text()
    import pandas as pd
    rows = pd.read_csv(res.run_dir / "verification.csv")
    assert set(rows["stage"]) == {"baseline", "r0", "r1"}


def test_a_campaign_file_runs_from_another_working_folder(tmp_path, monkeypatch, capsys):
    """A campaign file whose base design and space are files beside it (``mine.toml``,
    ``space.toml``), run through the command line from another folder (``--quick --from-scratch``):
    every stage finds them, and the run completes with a verified recommendation."""
    from pathlib import Path

    from webgear.cli.main import main
    from webgear.optimize.config import DEFAULT_CAMPAIGN
    from webgear.physics.design import shipped_design
    root = Path(__file__).resolve().parents[2]
    sub = tmp_path / "gearbox"
    sub.mkdir()
    (sub / "mine.toml").write_text(shipped_design("located").to_toml(), encoding="utf-8")
    (sub / "space.toml").write_text((root / "datasets" / "specs" / "web_design.toml").read_text(encoding="utf-8"),
                                    encoding="utf-8")
    (sub / "c.toml").write_text(DEFAULT_CAMPAIGN.read_text(encoding="utf-8")
                                .replace('base_design = "located"', 'base_design = "mine.toml"')
                                .replace('space = "web_design"', 'space = "space.toml"'), encoding="utf-8")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    code = main(["campaign", "run", "../gearbox/c.toml", "--quick", "--from-scratch", "--out", "run", "--json"])
    assert code == 0, capsys.readouterr().err
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "complete"
    saved = json.loads((elsewhere / "run" / "campaign.json").read_text(encoding="utf-8"))["spec"]
    assert saved["base_design"] == str((sub / "mine.toml").resolve())
    assert saved["space"] == str((sub / "space.toml").resolve())
    assert (elsewhere / "run" / "recommended.toml").is_file()

"""The main job end to end: ``webgear campaign run|status|worker`` on the shared tiny campaign.

References: the full model itself (``webgear simulate`` of the recommended file, the verified
band rows in verification.csv), the baseline's verified objective, and an uninterrupted run of
the same seed (resume)."""

import csv
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.optimize.campaign import Runner, load, run_campaign
from webgear.physics.errors import InputError
from webgear.cli.main import main


def test_campaign_recommends_a_verified_design_better_than_the_baseline(campaign_run):
    s = campaign_run.summary
    assert campaign_run.status == "complete"
    rec, base = s["recommended"], s["baseline"]
    # the recommended design is a verified one and beats the located baseline on the verified robust
    # objective (worst imbalance over the +-5 um band): 0.45 for the baseline's beryllium copper ring
    assert rec["objective"]["verified"] is not None
    assert rec["objective"]["verified"] < base["objective"]["verified"]
    assert_allclose(base["objective"]["verified"], 0.4534, rtol=0.02)   # measured with the full model
    assert all(c["satisfied"] for c in rec["constraints"]), rec["constraints"]
    assert {"buildable", "shear_safety_factor", "max_windup_deg", "dlc_max", "period1_probability"} <= {
        c["name"] for c in rec["constraints"]}
    # the summary speaks the keys of `webgear simulate --json`, predicted and verified
    for who in (rec, base):
        assert {"imbalance", "dlc", "lsc"} <= set(who["predicted"]) and len(who["predicted"]["dlc"]) == 2
        assert who["verified"]["status"] == "ok" and len(who["verified"]["lsc"]) == 2


def test_recommended_file_is_reproduced_by_simulate(campaign_run, capsys):
    rec = campaign_run.summary["recommended"]
    path = campaign_run.run_dir / "recommended.toml"
    assert main(["simulate", "--design", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for k in ("imbalance", "dlc", "lsc", "rms_acceleration_m_per_s2", "mean_mesh_force_N"):
        assert_allclose(out[k], rec["verified"][k], rtol=1e-6, err_msg=k)
    # with the base design's nominal timing error (+5 um), not a band point's
    assert "timing_error_m = 5e-06" in path.read_text()


def test_verified_objective_is_the_worst_band_row(campaign_run):
    """The robust objective of a verified candidate is the largest imbalance of its band rows in
    verification.csv (the full model at -5, 0, +5 um): an independent reduction of the rows."""
    table = json.loads((campaign_run.run_dir / "verification" / "r0.json").read_text())
    with open(campaign_run.run_dir / "verification" / "r0.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 3 * len(table["candidates"])
    for c in table["candidates"]:
        band = [float(r["verified.imbalance"]) for r in rows if int(r["candidate"]) == c["candidate"]]
        assert sorted(float(r["scenario.gear_pair.errors.timing_error_m"]) for r in rows
                      if int(r["candidate"]) == c["candidate"]) == pytest.approx([-5e-6, 0.0, 5e-6])
        assert_allclose(c["objective_verified"], max(band), rtol=1e-12)
        assert all(r["bearing"] == "reynolds" for r in rows)


def test_status_reports_stages_and_the_best_verified_design(campaign_run, capsys):
    assert main(["campaign", "status", str(campaign_run.run_dir), "--json"]) == 0
    st = json.loads(capsys.readouterr().out)
    assert st["state"] == "complete"
    assert {"surrogate", "baseline", "search-r0", "verify-r0", "finish"} <= set(st["stages"])
    assert all(v["status"] == "done" for v in st["stages"].values())
    assert_allclose(st["best_verified"]["objective"], campaign_run.summary["recommended"]["objective"]["verified"])
    assert st["storage"].endswith("optuna.journal")
    assert st["objective"] == {"kind": "robust", "output": "imbalance"}
    assert main(["campaign", "status", str(campaign_run.run_dir)]) == 0
    line = next(ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("best verified"))
    assert line.startswith("best verified: robust imbalance (fraction) ")   # the objective and its unit


def test_a_finished_run_resumes_without_recomputing(campaign_run, tmp_path):
    copy = tmp_path / "run"
    shutil.copytree(campaign_run.run_dir, copy)
    before = json.loads((copy / "manifest.json").read_text())["stages"]
    again = run_campaign("located", out=copy, resume=True, quick=True, progress=False)
    assert again.summary["recommended"]["objective"] == campaign_run.summary["recommended"]["objective"]
    after = json.loads((copy / "manifest.json").read_text())["stages"]
    assert {k: v["attempts"] for k, v in after.items()} == {k: v["attempts"] for k, v in before.items()}


def test_an_existing_run_is_not_overwritten(campaign_run):
    with pytest.raises(InputError, match="--resume"):
        run_campaign("located", out=campaign_run.run_dir, quick=True, progress=False)
    with pytest.raises(InputError, match="another campaign"):   # not the same options (--quick)
        run_campaign("located", out=campaign_run.run_dir, resume=True, progress=False)


def test_a_worker_joins_a_running_search(campaign_run, tmp_path):
    """A second process's view: the worker rebuilds the study's problem and surrogate from the run
    folder and completes the study's budget (here raised by 32 trials)."""
    import optuna

    from webgear.optimize.campaign import join_worker
    copy = tmp_path / "run"
    shutil.copytree(campaign_run.run_dir, copy)
    m = json.loads((copy / "manifest.json").read_text())
    m["current_search"]["budget"] += 32
    (copy / "manifest.json").write_text(json.dumps(m))
    out = join_worker(copy, progress=False)
    assert out["complete"] == out["budget"] == m["current_search"]["budget"]
    study = optuna.load_study(study_name=out["study"], storage=optuna.storages.JournalStorage(
        optuna.storages.journal.JournalFileBackend(str(copy / "optuna.journal"))))
    done = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    assert len(done) == out["budget"]
    assert len({json.dumps(t.params, sort_keys=True) for t in done}) == len(done)   # none evaluated twice


def test_interrupted_search_resumes_to_the_same_trials(tmp_path, monkeypatch):
    """Ctrl-C in the middle of the search and --resume ask the same trials, with the same values,
    as an uninterrupted run of the same seed (the sampler is re-seeded per batch)."""
    import dataclasses

    import webgear.optimize.search as search
    spec = load("located", quick=True)
    spec = dataclasses.replace(spec, budget=dataclasses.replace(spec.budget, trials=64, batch_size=32))

    def trials(study):
        import optuna
        done = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
        return [(json.dumps(t.params, sort_keys=True), t.value) for t in done]

    def search_only(out, resume):
        r = Runner(spec, out, resume=resume, quick=True, from_scratch=False, progress=False)
        s = r.surrogate_stage()
        from webgear.optimize.problem import SearchProblem
        p = SearchProblem.from_spec(spec, s.space, s.base)
        return r.search_stage(0, p, s)

    whole = trials(search_only(tmp_path / "a", False))
    real = search.make_batch_evaluator
    calls = {"n": 0}

    def flaky(problem, surrogate):
        fn = real(problem, surrogate)

        def evaluate(ts):
            calls["n"] += 1
            if calls["n"] == 2:
                raise KeyboardInterrupt
            return fn(ts)
        return evaluate

    monkeypatch.setattr(search, "make_batch_evaluator", flaky)
    with pytest.raises(KeyboardInterrupt):
        search_only(tmp_path / "b", False)
    manifest = json.loads((tmp_path / "b" / "manifest.json").read_text())
    assert manifest["stages"]["search-r0"]["status"] != "done"   # (Runner.run marks it interrupted)
    monkeypatch.setattr(search, "make_batch_evaluator", real)
    resumed = trials(search_only(tmp_path / "b", True))
    assert len(resumed) == len(whole) == 64
    assert [p for p, _ in resumed] == [p for p, _ in whole]
    assert_allclose([v for _, v in resumed], [v for _, v in whole], rtol=1e-12)


def test_a_bad_campaign_file_exits_2_before_any_work(tmp_path, capsys):
    f = tmp_path / "bad.toml"
    f.write_text('[campaign]\nname = "x"\nbase_design = "located"\nspace = "web_design"\n'
                 '[objective]\noutput = "imbalanse"\n[budget]\ntrials = 0\n', encoding="utf-8")
    assert main(["campaign", "run", str(f), "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err
    assert "objective.output" in err and "budget.trials" in err
    assert not (tmp_path / "run").exists()


def test_python_front_door_matches_the_cli(campaign_run):
    import webgear
    from webgear.optimize.campaign import resolve_config
    assert webgear.campaign_status(campaign_run.run_dir)["best_verified"]["objective"] == pytest.approx(
        campaign_run.summary["recommended"]["objective"]["verified"])
    spec = webgear.load_campaign(resolve_config("located"), quick=True)
    saved = json.loads((campaign_run.run_dir / "campaign.json").read_text())
    assert saved["spec"]["budget"] == dataclasses_asdict(spec.budget)
    assert np.isfinite(campaign_run.timings_s["search-r0"])


def dataclasses_asdict(x):
    import dataclasses
    return dataclasses.asdict(x)


def test_trust_region_bounds_stay_inside_the_space():
    """A trust region reaching a log variable's upper end keeps high <= the space's bound
    (exp(log(10)) rounds to 10.000000000000007)."""
    import dataclasses

    from webgear.optimize.data import trust_region
    from webgear.optimize.problem import SearchProblem
    from webgear.surrogates.response_io import bundled_response
    spec = load("located", quick=True)
    s = bundled_response()
    p = SearchProblem.from_spec(spec, s.space, s.base)
    centre = {**{k: p.value(k, {}) for k in p.distributions()}, "web.mass_factor": 10.0}
    narrowed = trust_region(spec, p, centre, 0.15)
    lo, hi = narrowed.search.bounds["web.mass_factor"]
    assert hi <= 10.0 and lo == pytest.approx(10.0 ** (1 - 0.3))   # 0.15 of the log range 0.1-10 below 10
    SearchProblem.from_spec(dataclasses.replace(narrowed), s.space, s.base)   # accepted by the space


def test_rank_pool_verifies_the_harmonic_tiers_best(tmp_path):
    """``[budget] rank_pool``: the best distinct candidates of the search re-ranked on the shipped
    harmonic tier, the top_k of them (trusted and feasible first, by its objective) verified."""
    import dataclasses

    spec = load("located", quick=True)
    spec = dataclasses.replace(spec, budget=dataclasses.replace(spec.budget, trials=64, batch_size=32, rank_pool=6,
                                                                top_k=2))
    r = Runner(spec, tmp_path / "run", resume=False, quick=True, from_scratch=False, progress=False)
    s = r.surrogate_stage()
    from webgear.optimize.problem import SearchProblem
    p = SearchProblem.from_spec(spec, s.space, s.base)
    study = r.search_stage(0, p, s)
    table = r.verify_stage(0, p, s, study)
    rank = table.ranking
    assert rank["tier"] == "harmonic" and rank["pool"] == 6 and rank["top_k"] == 2
    # the ranking tier's own quality record travels with the ranking (the report shows it)
    from webgear.surrogates.response_quality import TARGETS
    assert rank["model"]["n_trusted_test"] >= 1000
    assert all(rank["model"]["trusted_headline"][k] <= TARGETS[k] for k in ("imbalance_abs_p95", "dlc_rel_p95"))
    rows = rank["candidates"]
    chosen = [c for c in rows if c["chosen"]]
    assert len(chosen) == 2
    good = sorted((c for c in rows if c["trusted"] and c["feasible_harmonic"]), key=lambda c: c["objective_harmonic"])
    assert len(good) >= 2, rows   # the quick search's best are designs the harmonic tier trusts
    assert [c["params"] for c in chosen] == [c["params"] for c in good[:2]]
    # the verified candidates are the chosen ones, in that order
    assert [c.params for c in table.candidates] == [c["params"] for c in chosen]
    assert all(c.objective_verified is not None for c in table.candidates)


def test_rank_pool_is_checked_with_the_budget(tmp_path):
    f = tmp_path / "c.toml"
    src = (Path(__file__).resolve().parents[2] / "webgear" / "optimize" / "campaigns" / "located.toml").read_text()
    f.write_text(src.replace("rank_pool = 40 ", "rank_pool = 3 ", 1))   # not more than top_k = 4
    with pytest.raises(InputError, match="budget.rank_pool"):
        load(str(f))

"""The full-model budget's arithmetic (webgear.optimize.campaign_budget): its parts, a round cut to
what is left, the trust region's rule and the reasons a campaign stops; and a campaign file whose
parts exceed it refused before any work."""

from dataclasses import replace

import pytest

from webgear.optimize import campaign_budget as cb
from webgear.optimize.specs import Budget
from webgear.physics.errors import InputError


def test_derived_dataset_and_rounding_to_whole_designs():
    b = Budget(full_model_evaluations=300)
    assert cb.dataset_designs(b, 3, "balance") == 30           # 30 % of 300 = 90 points, 30 designs x 3
    assert cb.dataset_designs(b, 3, "network") == 60
    assert cb.dataset_designs(replace(b, dataset_points=50), 3, "balance") == 17   # rounded up: 51 points
    assert cb.baseline_cost(3, True) == 8 and cb.baseline_cost(3, False) == 5


def test_parts_that_exceed_the_budget_are_refused_naming_the_fields():
    b = Budget(full_model_evaluations=100, dataset_points=90, top_k=4)
    with pytest.raises(InputError) as err:
        cb.check(b, 3, True, True, "balance")
    (p,) = err.value.problems
    assert p.field == "budget.full_model_evaluations" and p.value == 100
    assert "the baseline 8 + budget.dataset_points 90 + budget.top_k x 3 band points 12 = 110" in p.allowed
    cb.check(b, 3, True, False, "balance")                     # the shipped surrogate: no dataset of its own
    cb.check(replace(b, full_model_evaluations=110), 3, True, True, "balance")


def test_a_round_is_cut_to_what_is_left_points_first():
    b = Budget(top_k=4, refine_points=24)
    assert cb.round_plan(b, 100, 3) == (8, 4)                   # the whole round: 24 + 12
    assert cb.round_plan(b, 20, 3) == (2, 4)                    # 12 for the candidates, 6 of the 24 points
    assert cb.round_plan(b, 7, 3) == (0, 2)                     # no points, two candidates
    assert cb.round_plan(b, 2, 3) == (0, 0)                     # not one design


def test_trust_region_doubles_halves_and_converges_after_three_failures():
    t = cb.TrustRegion(0.15, 0.15)
    t.update(True)
    assert t.radius == pytest.approx(0.3) and t.failures == 0
    t.update(True)
    t.update(True)
    assert t.radius == cb.MAX_RADIUS
    t = cb.TrustRegion(0.15, 0.15)
    for n in range(2):
        t.update(False)
        assert not t.converged
    t.update(False)
    assert t.converged and t.failures == 3 and t.radius == pytest.approx(0.15 / 8)


def test_stop_reasons():
    b = Budget(refine_rounds=8, tolerance=5e-4)
    t = cb.TrustRegion(0.15, 0.15)
    assert cb.stop_reason(b, 1, 50, 3, t) is None
    assert cb.stop_reason(b, 1, 2, 3, t).startswith("budget spent (2 evaluations left")
    assert cb.stop_reason(b, 8, 50, 3, t) == "rounds used (budget.refine_rounds = 8)"
    for _ in range(3):
        t.update(False)
    assert cb.stop_reason(b, 4, 50, 3, t).startswith("converged: the trust region shrank to 0.0187 after 3 rounds")


def test_spent_counts_the_datasets_the_verified_rows_and_the_bearing_effect(tmp_path):
    import json

    import pandas as pd
    for name, n in (("initial", 90), ("refine-1", 24)):
        (tmp_path / "data" / name).mkdir(parents=True)
        (tmp_path / "data" / name / "manifest.json").write_text(json.dumps({"counts": {"points": n}}))
    pd.DataFrame({"x": range(15)}).to_parquet(tmp_path / "verified_points.parquet")
    assert cb.spent(tmp_path, False) == 129
    assert cb.spent(tmp_path, True) == 131


def test_a_campaign_whose_parts_exceed_its_budget_is_refused_before_any_work(tmp_path):
    from webgear.optimize.campaign import load, run_campaign
    spec = load("located", quick=True)
    spec = replace(spec, budget=replace(spec.budget, full_model_evaluations=40))
    with pytest.raises(InputError, match="budget.full_model_evaluations"):
        run_campaign(spec, out=tmp_path / "run", from_scratch=True, progress=False)
    assert not (tmp_path / "run").exists() or not any((tmp_path / "run").iterdir())


def test_a_run_folder_from_before_the_budget_is_refused_on_resume_but_still_read(campaign_run, tmp_path):
    """A run folder whose campaign.json has no budget.full_model_evaluations (written before campaigns
    had one): --resume is refused in one line saying why; campaign status still reads it."""
    import json
    import shutil

    from webgear.optimize.campaign import campaign_status, run_campaign
    old = tmp_path / "old"
    shutil.copytree(campaign_run.run_dir, old)
    saved = json.loads((old / "campaign.json").read_text())
    for k in ("full_model_evaluations", "search_model", "flagged", "balance_trials"):
        del saved["spec"]["budget"][k]
    (old / "campaign.json").write_text(json.dumps(saved))
    m = json.loads((old / "manifest.json").read_text())
    m["campaign_digest"] = "0" * 16          # its digest was of the older spec
    (old / "manifest.json").write_text(json.dumps(m))
    with pytest.raises(InputError, match="made before campaigns had a full-model budget.*new folder"):
        run_campaign("located", out=old, resume=True, quick=True, progress=False)
    assert campaign_status(old)["state"] == "complete"


def test_campaign_check_shows_the_plan_and_refuses_a_budget_its_parts_exceed(tmp_path, capsys):
    from pathlib import Path

    from webgear.cli.main import main
    assert main(["campaign", "check", "located"]) == 0
    out = capsys.readouterr().out
    assert ("budget: 300 full-model evaluations: the baseline <= 8, from scratch a dataset of 90, then rounds of 24 "
            "trust-region points and 4 x 3 band points verified") in out
    text = (Path(__file__).resolve().parents[2] / "webgear" / "optimize" / "campaigns" / "located.toml").read_text()
    f = tmp_path / "small.toml"
    f.write_text(text.replace("full_model_evaluations = 300", "full_model_evaluations = 50", 1)
                 .replace("dataset_points = 0 ", "dataset_points = 48", 1))
    assert main(["campaign", "check", str(f)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "budget.full_model_evaluations = 50: must cover the baseline 8 + " \
        "budget.dataset_points 48 + budget.top_k x 3 band points 12 = 68" in err

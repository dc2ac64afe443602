"""A campaign from scratch on its own harmonic balance spends its full-model budget and says why it
stopped (``make test-slow``: about 2 minutes on 2 cores)."""

import json
from dataclasses import replace

import pandas as pd
import pytest

from webgear.optimize.campaign import campaign_status, load, run_campaign

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def spent_run(tmp_path_factory):
    """The located campaign's --quick budget raised to 96 evaluations with up to 8 rounds after the
    first: 48 dataset points, then rounds of 12 trust-region points and 2 candidates at 3 band points."""
    spec = load("located", quick=True)
    spec = replace(spec, budget=replace(spec.budget, full_model_evaluations=96, refine_rounds=8))
    return run_campaign(spec, out=tmp_path_factory.mktemp("budget") / "run", from_scratch=True, progress=False)


def _counted(run_dir):
    """The full-model runs in the folder, counted from its files: the datasets' points, every
    verified row of verification.csv, and the bearing effect's two runs."""
    n = sum(json.loads(m.read_text())["counts"]["points"] for m in (run_dir / "data").glob("*/manifest.json"))
    return n + len(pd.read_csv(run_dir / "verification.csv")) + 2


def test_the_campaign_spends_its_budget_and_says_why_it_stopped(spent_run):
    b = spent_run.summary["budget"]
    assert b["full_model_evaluations"] == 96
    assert b["spent"] == _counted(spent_run.run_dir)              # the record is the folder's own count
    assert 96 - 3 < b["spent"] <= 96                               # spent within one design's band points
    assert b["left"] == 96 - b["spent"]
    assert b["stopped"].startswith(("budget spent", "converged")), b["stopped"]
    assert b["rounds"] >= 2
    rounds = spent_run.summary["rounds"]
    assert rounds[-1]["stopped"] == b["stopped"] and len(rounds) == b["rounds"]
    st = campaign_status(spent_run.run_dir)
    assert st["budget"] == json.loads((spent_run.run_dir / "manifest.json").read_text())["stages"]["finish"]["info"][
        "budget"]
    assert st["budget"]["stopped"] == b["stopped"]


def test_later_rounds_verify_designs_not_verified_before(spent_run):
    from webgear.optimize.problem import SearchProblem
    from webgear.optimize.select import distance
    from webgear.optimize.campaign_parts import space_spec_of
    from webgear.physics.design import load_design
    spec = load("located", quick=True)
    base = load_design(spec.base_design)
    problem = SearchProblem.from_spec(spec, space_spec_of(spec, base).space, base)
    seen = []
    for f in sorted((spent_run.run_dir / "verification").glob("r*.json"), key=lambda p: int(p.stem[1:])):
        for c in json.loads(f.read_text())["candidates"]:
            assert all(distance(problem, c["params"], p) >= spec.budget.min_distance for p in seen)
            seen.append(c["params"])


def test_the_campaign_from_scratch_beats_its_baseline(spent_run):
    """From scratch on the shipped located gearbox, its own balance and correction: the recommended
    design verified feasible and better than the base design on the verified robust objective."""
    s = spent_run.summary
    assert spent_run.status == "complete"
    assert all(c["satisfied"] for c in s["recommended"]["constraints"])
    assert s["recommended"]["objective"]["verified"] < 0.5 * s["baseline"]["objective"]["verified"]


def test_status_prints_the_budget_line(spent_run, capsys):
    from webgear.cli.main import main
    assert main(["campaign", "status", str(spent_run.run_dir)]) == 0
    out = capsys.readouterr().out
    b = spent_run.summary["budget"]
    assert f"budget: {b['spent']} of 96 full-model evaluations spent, {b['left']} left; stopped: " in out

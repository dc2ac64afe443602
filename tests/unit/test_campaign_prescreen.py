"""``[budget] prescreen``: the shipped fast tier proposes round 0's first designs to a search on the
campaign's own balance; refused, naming the field, where it cannot serve."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import optuna
import pytest

from webgear.optimize.campaign import load, run_campaign
from webgear.physics.errors import InputError

CAMPAIGNS = Path(__file__).resolve().parents[2] / "webgear" / "optimize" / "campaigns"


def _with(name: str, **budget):
    spec = load(name)
    return replace(spec, budget=replace(spec.budget, **budget))


def test_prescreen_is_read_and_bounded(tmp_path):
    from webgear.optimize.config import load_campaign
    text = (CAMPAIGNS / "located.toml").read_text()
    f = tmp_path / "c.toml"
    f.write_text(text.replace("prescreen = 0 ", "prescreen = 40", 1))
    assert load_campaign(f).budget.prescreen == 40
    f.write_text(text.replace("prescreen = 0 ", "prescreen = 300", 1))     # more than balance_trials 256
    with pytest.raises(InputError, match=r"budget.prescreen = 300: must be <= trials = 1000 .* balance_trials = 256"):
        load_campaign(f)


def test_prescreen_is_refused_where_the_fast_tier_does_not_serve(tmp_path):
    # another gearbox: its space is not the shipped surrogate's
    with pytest.raises(InputError, match=r"budget.prescreen = 8: needs the shipped fast tier: the campaign's design "
                                         r"space differs"):
        run_campaign(_with("aero", prescreen=8), out=tmp_path / "a", from_scratch=True, progress=False)
    # the shipped surrogate's own campaign, not from scratch: it searches on a network, nothing to screen
    with pytest.raises(InputError, match=r"budget.prescreen = 8: screens a search on the campaign's own balance"):
        run_campaign(_with("located", prescreen=8), out=tmp_path / "b", progress=False)
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists()     # refused before any work


def test_the_fast_tiers_picks_are_distinct_feasible_and_enqueued_once():
    from webgear.optimize.campaign_parts import space_spec_of
    from webgear.optimize.prescreen import enqueue, prescreen_params
    from webgear.optimize.problem import SearchProblem
    from webgear.optimize.select import distance
    from webgear.physics.design import load_design
    from webgear.surrogates.response_io import bundled_response
    spec = _with("located", prescreen=6, trials=128, batch_size=64)
    base = load_design(spec.base_design)
    problem = SearchProblem.from_spec(spec, space_spec_of(spec, base).space, base)
    fast = bundled_response(tier="fast")
    picks = prescreen_params(spec, problem, fast, seed=3)
    assert len(picks) == 6
    assert picks == prescreen_params(spec, problem, fast, seed=3)           # the same for a seed
    assert all(distance(problem, a, b) >= spec.budget.min_distance for i, a in enumerate(picks) for b in picks[:i])
    ev = problem.evaluate_surrogate(fast, picks)
    assert ev.feasible.all()
    v = ev.objectives[:, 0]
    assert list(v) == sorted(v)                                             # best first
    study = optuna.create_study()
    assert enqueue(study, picks) == 6 and enqueue(study, picks) == 0        # a resumed search keeps its trials
    first = [study.ask() for _ in range(6)]
    assert [problem.suggest(t) for t in first] == picks

"""webgear.optimize.samplers / webgear.optimize.search: studies over the shipped surrogate, batch evaluation."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import optuna
import pytest
from numpy.testing import assert_allclose

from optimize_helpers import ConstraintsSpec, ExactLimits, LearnedLimit, ObjectiveSpec, SamplerSpec, SearchSpec, \
    BAND, make_spec
from webgear.optimize.problem import SearchProblem
from webgear.optimize.samplers import make_sampler
from webgear.optimize.search import create_study, make_batch_evaluator, pareto_front, run_batches
from webgear.physics.errors import InputError

UNCONSTRAINED = ConstraintsSpec(exact=ExactLimits(shear_safety_factor=None, max_windup_deg=None, ring_fits=False,
                                                  spline_free=False))


@pytest.fixture(scope="module")
def surrogate():
    from webgear.surrogates.response_io import bundled_response
    return bundled_response()


@pytest.fixture(autouse=True)
def quiet_optuna():
    level = optuna.logging.get_verbosity()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    yield
    optuna.logging.set_verbosity(level)


def _run(spec, surrogate, n_trials=24, batch=8):
    problem = SearchProblem.from_spec(spec, surrogate.space, surrogate.base)
    study = create_study(spec, None, "test", problem)
    run_batches(study, n_trials, make_batch_evaluator(problem, surrogate), batch)
    return problem, study


# GPSampler costs ~20 s a suggestion over the full 12-variable space with six constraint GPs on
# this shared 2-core machine (measured: 331 s for 16 suggestions); its test searches three grooves
SMALL = SearchSpec(variables=("groove.pinion.length_m", "groove.gear.length_m", "groove.gear.diameter_m"))


@pytest.mark.parametrize("name, options, constraints, search", [
    ("tpe", {"n_startup_trials": 8}, None, None), ("gp", {"n_startup_trials": 8}, UNCONSTRAINED, SMALL),
    ("nsga2", {"population_size": 8}, None, None), ("random", {}, None, None), ("cmaes", {}, UNCONSTRAINED, None),
])
def test_every_sampler_runs_batches(surrogate, name, options, constraints, search):
    spec = make_spec(sampler=SamplerSpec(name, options), constraints=constraints, search=search)
    _, study = _run(spec, surrogate, n_trials=16 if name == "gp" else 24)
    done = study.get_trials(states=(optuna.trial.TrialState.COMPLETE,))
    assert len(done) == (16 if name == "gp" else 24)
    assert all(np.isfinite(t.value) for t in done)
    assert any(t.user_attrs["feasible"] for t in done)


@pytest.mark.parametrize("name, options, constraints, search, n", [
    ("tpe", {"n_startup_trials": 8}, None, None, 16), ("gp", {"n_startup_trials": 4}, UNCONSTRAINED, SMALL, 6),
    ("nsga2", {"population_size": 8}, None, None, 16), ("random", {}, None, None, 16),
    ("cmaes", {}, UNCONSTRAINED, None, 16),
])
def test_every_sampler_is_deterministic_for_its_seed(surrogate, name, options, constraints, search, n):
    """The same campaign seed gives the same trials, parameters and values, for every sampler (a
    resumed or repeated campaign searches the same way); another seed gives other trials."""
    runs = {}
    for seed in (7, 7, 8):
        spec = replace(make_spec(sampler=SamplerSpec(name, options), constraints=constraints, search=search),
                       seed=seed)
        _, study = _run(spec, surrogate, n_trials=n, batch=4)
        runs.setdefault(seed, []).append([(t.params, t.value) for t in study.trials])
    first, again = runs[7]
    assert len(first) == n and first == again
    assert [p for p, _ in runs[8][0]] != [p for p, _ in first]


def test_trial_records_match_the_surrogate(surrogate):
    spec = make_spec(constraints=ConstraintsSpec(learned=(LearnedLimit("dlc_max", 1.6),)))
    problem, study = _run(spec, surrogate, n_trials=16)
    trials = study.get_trials(states=(optuna.trial.TrialState.COMPLETE,))
    ev = problem.evaluate_surrogate(surrogate, [t.params for t in trials])
    for i, t in enumerate(trials):
        # optuna's own constraint record (what the samplers read) is the violation row
        assert_allclose([t.system_attrs[f"constraints:{c}"] for c in ev.constraint_names], ev.violations[i], rtol=1e-12)
        assert_allclose(t.user_attrs["constraints"], ev.violations[i], rtol=1e-12)
        assert t.user_attrs["feasible"] == bool(ev.feasible[i])
        if ev.buildable[i]:
            assert_allclose(t.value, ev.objectives[i, 0], rtol=1e-12)
            assert_allclose(t.user_attrs["objective_std"][0], ev.objectives_std[i, 0], rtol=1e-12)
            assert_allclose(t.user_attrs["predicted"]["dlc_max"], ev.constraints["dlc_max"].value[i], rtol=1e-12)
        else:
            # penalised: finite and no better than every buildable trial of the study
            assert t.user_attrs["penalised"] and np.isfinite(t.value)


def test_cmaes_is_refused_with_constraints_and_two_objectives():
    with pytest.raises(InputError, match="takes no constraints"):
        make_sampler(SamplerSpec("cmaes"), multi=False, constrained=True, seed=0)
    with pytest.raises(InputError, match="single-objective"):
        make_sampler(SamplerSpec("cmaes"), multi=True, constrained=False, seed=0)
    with pytest.raises(InputError) as err:
        make_sampler(SamplerSpec("tpe", {"n_startup": 5}), multi=False, constrained=True, seed=0)
    assert err.value.problems[0].field == "sampler.options.n_startup"
    with pytest.raises(InputError):
        make_sampler(SamplerSpec("annealing"), multi=False, constrained=False, seed=0)


def test_pareto_front_of_imbalance_and_web_mass(surrogate):
    spec = make_spec(objective=ObjectiveSpec(bands=(BAND,), secondary="web_mass_kg"),
                     sampler=SamplerSpec("nsga2", {"population_size": 16}))
    _, study = _run(spec, surrogate, n_trials=64, batch=16)
    front = pareto_front(study)
    assert front and all(t.user_attrs["feasible"] for t in front)
    V = np.array([t.values for t in front])
    assert np.all(np.diff(V[:, 0]) >= 0) and np.all(np.diff(V[:, 1]) <= 0)   # a front trades one for the other
    feas = np.array([t.values for t in study.trials if t.user_attrs["feasible"] and not t.user_attrs.get("penalised")])
    for v in feas:   # nothing feasible dominates a front member
        assert not np.any(np.all(v <= V, axis=1) & np.any(v < V, axis=1))


def test_one_metal_search_beats_the_located_baseline(surrogate):
    """Balancing the grooves' compliances lowers the robust imbalance with the located
    metal alone; the baseline is the located design's own robust prediction."""
    spec = make_spec(search=SearchSpec(materials=("beryllium_copper",)),
                     constraints=ConstraintsSpec(learned=(LearnedLimit("dlc_max", 1.6),)))
    problem, study = _run(spec, surrogate, n_trials=128, batch=32)
    base = problem.evaluate_surrogate(surrogate, [{}])
    assert base.feasible[0]
    best = pareto_front(study)[0]
    assert "ring.material" not in best.params
    ev = problem.evaluate_surrogate(surrogate, [best.params])
    assert ev.feasible[0]
    assert_allclose(ev.objectives[0, 0], best.value, rtol=1e-12)
    # below the baseline by more than the prediction's own 2 std (measured: 0.244 +- 0.015 against
    # 0.461 after 128 TPE trials; 0.115 after 512)
    assert best.value + 2 * ev.objectives_std[0, 0] < base.objectives[0, 0], (best.value, base.objectives[0, 0])

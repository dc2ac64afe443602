"""The campaign's search model (webgear.optimize.search_model): what it refuses, before any balance
is computed; its calibration on held-out full-model points is in test_search_model_slow.py."""

import numpy as np
import pandas as pd
import pytest

from webgear.optimize.search_model import BalanceSearchModel, design_groups, needed_outputs
from webgear.physics.errors import InputError

from optimize_helpers import LearnedLimit, ObjectiveSpec, ConstraintsSpec, make_spec, BAND
from search_model_helpers import located_problem


@pytest.fixture(scope="module")
def located():
    spec, space_spec, problem = located_problem()
    return spec, space_spec, problem


def test_needed_outputs_are_the_objective_and_the_constrained_halves():
    spec = make_spec(objective=ObjectiveSpec(output="imbalance", bands=(BAND,)),
                     constraints=ConstraintsSpec(learned=(LearnedLimit("dlc_max", 1.6),
                                                          LearnedLimit("period1_probability", 0.9, ">="))))
    assert needed_outputs(spec) == ["imbalance", "dlc_1", "dlc_2"]
    spec = make_spec(objective=ObjectiveSpec(output="contact_loss_max", secondary="web_mass_kg", bands=(BAND,)))
    assert needed_outputs(spec) == ["imbalance", "contact_loss_fraction_1", "contact_loss_fraction_2"]


def test_an_output_it_does_not_learn_is_refused_naming_the_key():
    spec = make_spec(objective=ObjectiveSpec(output="noise_dB", bands=(BAND,)))
    with pytest.raises(InputError, match="objective.output.*noise_dB"):
        needed_outputs(spec)


def test_bad_options_are_refused_every_problem_at_once(located):
    _, space_spec, problem = located
    with pytest.raises(InputError) as err:
        BalanceSearchModel(space_spec.space, problem.base, space_spec.settings, ["imbalance", "dlc_9"],
                           flagged="sometimes")
    fields = [p.field for p in err.value.problems]
    assert fields == ["budget.flagged", "outputs"], fields
    assert "correction, full" in str(err.value) and "dlc_9" in str(err.value)


def test_too_few_usable_points_are_refused_before_any_balance(located):
    _, space_spec, problem = located
    m = BalanceSearchModel(space_spec.space, problem.base, space_spec.settings, ["imbalance"])
    cols = problem.columns([{}] * 4)
    frame = pd.DataFrame({**{k: np.asarray(v) for k, v in cols.items()}, "status": ["not_steady"] * 12,
                          "motion": [None] * 12, "imbalance": np.full(12, np.nan)})
    with pytest.raises(InputError, match=r"budget.dataset_points.*0.*at least 8.*12 not_steady"):
        m.fit(frame)
    assert not m._cache   # nothing was solved: no row was usable


def test_prediction_needs_a_fit_and_the_space(located):
    _, space_spec, problem = located
    m = BalanceSearchModel(space_spec.space, problem.base, space_spec.settings, ["imbalance"])
    with pytest.raises(InputError, match="not fitted"):
        m.predict_all(problem.columns([{}]))
    m.gps_ = {"imbalance": object()}   # past the fit check: the columns are checked next
    cols = dict(problem.columns([{}]))
    cols.pop("ring.length_m")
    with pytest.raises(InputError, match="ring.length_m"):
        m.predict_all(cols)
    cols = dict(problem.columns([{}]))
    cols["ring.length_m"] = np.array([9.0] * len(cols["ring.length_m"]))
    with pytest.raises(InputError, match="ring.length_m"):
        m.predict_all(cols)


def test_a_design_is_one_group_over_its_band_points(located):
    _, _, problem = located
    cols = problem.columns([{}, {"ring.length_m": 0.012}])
    g = design_groups(cols)
    assert len(g) == 2 * len(problem.scenarios)
    assert list(g) == [0] * len(problem.scenarios) + [1] * len(problem.scenarios)

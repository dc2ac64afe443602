"""The campaign file reader (webgear.optimize.config): the shipped default campaign, and every kind of
bad file reported at once, one problem each, naming the field, the value and what is allowed."""

from __future__ import annotations

import copy
from pathlib import Path
import math

import pytest

from webgear.optimize.config import (DEFAULT_CAMPAIGN, LEARNED_OUTPUTS, campaign_from_dict, constrained, load_campaign,
                             quick, searched_variables)
from webgear.optimize.config_run import BEARINGS, QUICK
from webgear.optimize.specs import Band, Budget, ExactLimits, ExecutorSpec, LearnedLimit, SamplerSpec, SearchSpec, \
    StorageSpec, VerificationSpec
from webgear.physics.errors import InputError
from webgear.physics.tomlio import read_toml

SHIPPED = read_toml(DEFAULT_CAMPAIGN)
ROOT = DEFAULT_CAMPAIGN.parent


def table(**changes):
    """The shipped campaign with dotted-path changes (a value of ``...`` deletes the key)."""
    t = copy.deepcopy(SHIPPED)
    for path, value in changes.items():
        node = t
        *head, last = path.split("__")
        for part in head:
            node = node.setdefault(part, {})
        if value is ...:
            node.pop(last, None)
        else:
            node[last] = value
    return t


def load(t, **kw):
    return campaign_from_dict(t, source="test.toml", base_dir=ROOT, **kw)


def problems(t, **kw):
    with pytest.raises(InputError) as info:
        load(t, **kw)
    return info.value.problems


def find(probs, field, text=""):
    """The one problem on ``field`` whose text contains ``text``."""
    hits = [p for p in probs if p.field == field and text in str(p)]
    assert hits, f"no problem on {field} with {text!r} in: " + "; ".join(str(p) for p in probs)
    return hits[0]


# --- the shipped file ---------------------------------------------------------------------
def test_shipped_campaign_loads_with_its_documented_values():
    spec = load_campaign(DEFAULT_CAMPAIGN)
    assert spec.name == "located" and spec.base_design == "located" and spec.space == "web_design"
    assert spec.objective.kind == "robust" and spec.objective.output == "imbalance" and not spec.objective.multi
    assert spec.objective.bands == (Band("gear_pair.errors.timing_error_m", -5e-6, 5e-6, 3),)
    assert spec.constraints.learned == (LearnedLimit("dlc_max", 1.6, "<="),
                                        LearnedLimit("period1_probability", 0.9, ">="))
    assert spec.budget == Budget(full_model_evaluations=300, trials=1000, batch_size=64, top_k=4, rank_pool=40)
    # where the file does not override, the spec is specs.py's defaults
    assert spec.search == SearchSpec()
    assert spec.constraints.exact == ExactLimits() and spec.constraints.k_std == 2.0
    assert (spec.sampler, spec.storage, spec.executor, spec.verification) == \
        (SamplerSpec(), StorageSpec(), ExecutorSpec(), VerificationSpec())
    assert spec.space_table == read_toml(ROOT.parents[2] / "datasets" / "specs" / "web_design.toml")["variables"]
    assert constrained(spec.constraints)


def _keys(t, prefix=""):
    for k, v in t.items():
        if isinstance(v, dict) and v:
            yield from _keys(v, f"{prefix}{k}__")
        else:
            yield f"{prefix}{k}"


# keys whose value in the file differs from specs.py's default (the file's comments say so) or that
# have no default (the name, the band, the quick budget)
_NOT_DEFAULT = {"campaign__name", "campaign__description", "budget__top_k", "budget__rank_pool"}


@pytest.mark.parametrize("key", [k for k in _keys(SHIPPED) if k not in _NOT_DEFAULT
                                 and not k.startswith(("objective__bands", "constraints__learned", "budget__quick"))])
def test_a_key_left_out_takes_the_value_the_file_writes(key):
    """The file says: a key left out takes the default written beside it."""
    assert load(table(**{key: ...})) == load(table())


def test_quick_budget_from_the_file_and_from_code():
    q = load_campaign(DEFAULT_CAMPAIGN, quick=True).budget
    assert q == Budget(full_model_evaluations=72, dataset_points=48, trials=256, balance_trials=96, batch_size=32,
                       top_k=2, refine_rounds=0, refine_points=12, rank_pool=8)
    spec = load(table(budget__quick=...))
    assert load(table(budget__quick=...), quick=True).budget == quick(spec).budget
    assert all(getattr(quick(spec).budget, k) == v for k, v in QUICK.items())


def test_lists_kept_equal_to_their_owners():
    from webgear.physics.datagen.response import BEARINGS as physics_bearings
    from webgear.surrogates.response import REGRESSION
    assert list(LEARNED_OUTPUTS) == REGRESSION
    assert BEARINGS == physics_bearings


def test_searched_variables_default_and_fixed():
    spec = load(table(search__fixed={"ring.load_path": "axial", "ring.material": "spring_steel"}))
    from webgear.physics.space import DesignSpace
    names = searched_variables(spec.search, DesignSpace.from_dict(spec.space_table))
    assert "ring.load_path" not in names and "ring.material" not in names
    assert "ring.length_m" in names and not any(n.startswith(("material.", "operating.", "gear_pair.")) for n in names)


def test_multi_objective_and_a_campaigns_own_material_load():
    mat = {"density_kg_per_m3": 8000.0, "youngs_modulus_Pa": 190e9, "poisson_ratio": 0.3, "damping_ratio": 0.02,
           "allowable_shear_stress_Pa": 300e6, "source": "test"}
    spec = load(table(objective__secondary="web_mass_kg", sampler__name="gp", materials={"my_alloy": mat},
                      search__materials=["my_alloy", "spring_steel"]))
    assert spec.objective.multi and spec.sampler.name == "gp" and spec.search.materials == ("my_alloy", "spring_steel")
    assert spec.materials == {"my_alloy": mat}


def test_relative_base_design_and_space_paths(tmp_path):
    from webgear.physics.design import shipped_design
    (tmp_path / "mine.toml").write_text(shipped_design("located").to_toml(), encoding="utf-8")
    (tmp_path / "space.toml").write_text((ROOT.parents[2] / "datasets" / "specs" / "web_design.toml")
                                         .read_text(encoding="utf-8"), encoding="utf-8")
    t = table(campaign__base_design="mine.toml", campaign__space="space.toml")
    spec = campaign_from_dict(t, source=str(tmp_path / "c.toml"))
    # kept resolved against the campaign file's folder: the run loads the same files from any folder
    assert spec.base_design == str((tmp_path / "mine.toml").resolve())
    assert spec.space == str((tmp_path / "space.toml").resolve())
    assert spec.space_table == load(table()).space_table
    assert campaign_from_dict(table(), source=str(tmp_path / "c.toml")).base_design == "located"   # a name stays


def test_a_campaign_file_read_from_another_folder_finds_its_files(tmp_path, monkeypatch):
    """The run's own loaders (the base design, the space's spec file) find what the campaign file
    names relative to its folder, whatever the working folder."""
    from webgear.physics.design import load_design, shipped_design
    sub = tmp_path / "gearbox"
    sub.mkdir()
    (sub / "mine.toml").write_text(shipped_design("located").to_toml(), encoding="utf-8")
    (sub / "space.toml").write_text((ROOT.parents[2] / "datasets" / "specs" / "web_design.toml")
                                    .read_text(encoding="utf-8"), encoding="utf-8")
    (sub / "c.toml").write_text((DEFAULT_CAMPAIGN.read_text(encoding="utf-8")
                                 .replace('base_design = "located"', 'base_design = "mine.toml"')
                                 .replace('space = "web_design"', 'space = "space.toml"')), encoding="utf-8")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    spec = load_campaign("../gearbox/c.toml")
    assert load_design(spec.base_design).to_toml() == shipped_design("located").to_toml()
    assert Path(spec.space) == (sub / "space.toml").resolve() and Path(spec.space).is_file()   # the spec's [settings]


# --- every kind of bad file -------------------------------------------------------------------
def test_unknown_section_and_key_with_did_you_mean():
    t = table(objectve={"kind": "robust"}, budget__trails=100)
    probs = problems(t)
    assert "did you mean 'objective'" in str(find(probs, "objectve", "is not a key"))
    assert "did you mean 'trials'" in str(find(probs, "budget.trails"))


def test_every_problem_at_once_in_one_error():
    t = table(budget__trials=0, sampler__name="tpee", objective__output="imbalanse", campaign__seed=-1,
              verification__z=-2.0)
    with pytest.raises(InputError) as info:
        load(t)
    fields = sorted(p.field for p in info.value.problems)
    assert fields == ["budget.trials", "campaign.seed", "objective.output", "sampler.name", "verification.z"]
    assert str(info.value).count("\n  - ") == 5


def test_unknown_and_unsearchable_variables():
    probs = problems(table(search__variables=["ring.lenght_m", "gear_pair.errors.timing_error_m",
                                              "material.youngs_modulus_Pa"]))
    assert "did you mean 'ring.length_m'" in str(find(probs, "search.variables", "not a design variable"))
    find(probs, "search.variables", "uncertain input")
    find(probs, "search.variables", "search the ring material as ring.material")


def test_bounds_outside_the_space_or_reversed():
    probs = problems(table(search__bounds={"ring.length_m": {"low": 0.001, "high": 0.02},
                                           "ring.thickness_m": {"low": 0.006, "high": 0.003},
                                           "operating.speed_rpm": {"low": 7000.0, "high": 9000.0},
                                           "ring.material": {"low": 0.0, "high": 1.0}}))
    assert "[0.005, 0.025]" in str(find(probs, "search.bounds.ring.length_m", "inside the space"))
    find(probs, "search.bounds.ring.thickness_m.low", "reversed")
    find(probs, "search.bounds.operating.speed_rpm", "not a searched variable")
    find(probs, "search.bounds.ring.material", "categorical")


def test_band_on_a_design_variable_an_unknown_one_or_outside_the_range():
    probs = problems(table(objective__bands={
        "ring.length_m": {"low": 0.01, "high": 0.02},
        "gear_pair.errors.timing_eror_m": {"low": -5e-6, "high": 5e-6},
        "operating.speed_rpm": {"low": 5000.0, "high": 9000.0, "points": 1}}))
    find(probs, "objective.bands.ring.length_m", "not an uncertain input")
    assert "did you mean 'gear_pair.errors.timing_error_m'" in str(
        find(probs, "objective.bands.gear_pair.errors.timing_eror_m", "not a variable of the space"))
    find(probs, "objective.bands.operating.speed_rpm.points", "integer >= 2")


def test_objective_output_the_surrogate_lacks():
    probs = problems(table(objective__output="imbalanse", objective__secondary="web_mas_kg"))
    assert "did you mean 'imbalance'" in str(find(probs, "objective.output"))
    assert "did you mean 'web_mass_kg'" in str(find(probs, "objective.secondary"))
    # the shipped surrogate dropped the thrust-film ratio (no films on a located pinion)
    outputs = [o for o in LEARNED_OUTPUTS if o != "thrust_film_min_ratio"]
    probs = problems(table(objective__output="thrust_film_min_ratio"), outputs=outputs)
    find(probs, "objective.output", "not an output of the surrogate")


def test_limits_with_the_wrong_unit():
    probs = problems(table(constraints__max_windup_deg=..., constraints__max_windup_rad=0.01,
                           constraints__shear_safety_factor=-1.5, constraints__learned__dlc_max="1.6"))
    p = find(probs, "constraints.max_windup_rad")
    # the hint converts, the key is still refused: 0.01 rad = 0.572958 deg
    assert "max_windup_deg = 0.572958" in p.hint and math.isclose(math.degrees(0.01), 0.572958, rel_tol=1e-6)
    find(probs, "constraints.shear_safety_factor", ">= 1")
    find(probs, "constraints.learned.dlc_max", "finite number")
    probs = problems(table(constraints__max_windup_deg="1 deg", constraints__max_windup=1.0))
    find(probs, "constraints.max_windup_deg", "no unit in the value")
    assert "in deg: write max_windup_deg" in str(find(probs, "constraints.max_windup"))


def test_learned_limit_out_of_range_or_unknown():
    probs = problems(table(constraints__learned={"period1_probability": 1.5, "dlc_maxx": 1.6}))
    find(probs, "constraints.learned.period1_probability", "<= 1.0")
    assert "did you mean 'dlc_max'" in str(find(probs, "constraints.learned.dlc_maxx"))


def test_empty_search_space_after_fixing():
    base = load(table())
    from webgear.physics.space import DesignSpace
    names = searched_variables(base.search, DesignSpace.from_dict(base.space_table))
    values = {"ring.material": "spring_steel", "ring.load_path": "axial"}
    space = DesignSpace.from_dict(base.space_table)
    fixed = {n: values.get(n) or (space[n].low + space[n].high) / 2 for n in names}
    find(problems(table(search__fixed=fixed)), "search", "search space is empty")


def test_inline_space_empty_and_one_that_works():
    t = table(campaign__space=...)
    t["space"] = {"variables": {}}
    find(problems(t), "space.variables", "empty space")
    t["space"] = {"variables": {"ring.length_m": {"low": 0.01, "high": 0.02, "unit": "m"}}}
    # the shipped band's timing error is not a variable of this space
    find(problems(t), "objective.bands.gear_pair.errors.timing_error_m", "not a variable of the space")
    t["objective"] = {"kind": "nominal", "output": "imbalance"}
    spec = load(t)
    assert spec.space == "inline" and spec.search == SearchSpec() and spec.objective.bands == ()


def test_unknown_unphysical_and_out_of_range_materials():
    soft = {"density_kg_per_m3": 1000.0, "youngs_modulus_Pa": 1e6, "poisson_ratio": 0.45, "damping_ratio": 0.1,
            "allowable_shear_stress_Pa": 1e5, "source": "test foam"}
    probs = problems(table(materials={"foam": soft}, search__materials=["spring_stel", "ni40cr20co20mo", "foam"]))
    assert "did you mean 'spring_steel'" in str(find(probs, "search.materials", "not a material"))
    find(probs, "search.materials", "unphysical")
    p = find(probs, "search.materials", "youngs_modulus_Pa = 1e+06 Pa")
    assert "[2e+06, 4e+11]" in p.allowed
    find(problems(table(materials={"spring_steel": soft})), "materials.spring_steel", "shadows")


def test_unknown_sampler_and_sampler_options():
    assert "did you mean 'tpe'" in str(find(problems(table(sampler__name="tpee")), "sampler.name"))
    probs = problems(table(sampler__options={"n_startup_trial": 10, "seed": 3}))
    assert "did you mean 'n_startup_trials'" in str(find(probs, "sampler.options.n_startup_trial"))
    find(probs, "sampler.options.seed", "[campaign] seed")


def test_cmaes_refused_with_constraints():
    find(problems(table(sampler__name="cmaes")), "sampler.name", "takes no constraints")


def test_single_objective_sampler_with_two_objectives():
    off = {"shear_safety_factor": False, "max_windup_deg": False, "ring_fits": False, "spline_free": False,
           "k_std": 2.0}
    probs = problems(table(sampler__name="cmaes", constraints=off, objective__secondary="dlc_max"))
    find(probs, "sampler.name", "single-objective only")
    assert not any("takes no constraints" in str(p) for p in probs)
    assert load(table(sampler__name="nsga2", objective__secondary="dlc_max")).objective.multi


@pytest.mark.parametrize("key,value,text", [
    ("trials", 0, "positive integer"), ("top_k", 2.5, "positive integer"), ("batch_size", "64", "positive integer"),
    ("refine_rounds", -1, "integer >= 0"), ("dataset_points", True, "integer >= 0"),
    ("trust_radius", 1.5, "<= 1.0"), ("full_model_evaluations", 0, "positive integer"),
    ("full_model_evaluations", 70_000, "<= 65,536"), ("balance_trials", 0, "positive integer"),
    ("search_model", "neural", "one of balance, network"), ("flagged", "sometimes", "one of correction, full")])
def test_budgets_not_positive_integers(key, value, text):
    find(problems(table(**{f"budget__{key}": value})), f"budget.{key}", text)


def test_storage_url_unreachable_through_check_url():
    seen = []

    def fake(url):
        seen.append(url)
        from webgear.physics.errors import Problem
        raise InputError(Problem("storage.url", url, "cannot be reached (connection refused)"))

    url = "postgresql+psycopg://webgear@db.invalid:5432/campaigns"
    find(problems(table(storage={"url": url}), check_url=fake), "storage.url", "cannot be reached")
    assert seen == [url]
    spec = load(table(storage={"url": url}), check_url=lambda u: None)
    assert spec.storage == StorageSpec("rdb", url, None)


def test_password_in_the_url_is_refused_and_never_shown():
    called = []
    url = "postgresql+psycopg://webgear:s3cr3t@db:5432/campaigns"
    with pytest.raises(InputError) as info:
        load(table(storage={"url": url}), check_url=called.append)
    assert "s3cr3t" not in str(info.value) and "webgear:***@db:5432" in str(info.value)
    assert "environment" in find(info.value.problems, "storage.url", "password").hint
    assert called == []


def test_rdb_url_from_the_environment():
    url = "postgresql+psycopg://webgear:s3cr3t@db:5432/campaigns"
    seen = []
    spec = load(table(storage={"kind": "rdb"}), check_url=seen.append, environ={"WEBGEAR_STORAGE_URL": url})
    assert seen == [url] and spec.storage == StorageSpec("rdb", None, None)
    find(problems(table(storage={"kind": "rdb"}), environ={}), "storage.url", "WEBGEAR_STORAGE_URL")


def test_objective_kinds_need_their_tables():
    find(problems(table(objective__bands=...)), "objective.bands", "needs at least one")
    find(problems(table(objective__kind="envelope")), "objective.envelope", "needs at least one")
    find(problems(table(objective__kind="nominal")), "objective.bands", "not used by kind = 'nominal'")
    env = {"operating.speed_rpm": {"low": 7000.0, "high": 9000.0, "points": 3}}
    spec = load(table(objective__kind="envelope", objective__envelope=env))
    assert spec.objective.envelope == (Band("operating.speed_rpm", 7000.0, 9000.0, 3),)


def test_base_design_missing_and_executor_address_without_dask():
    probs = problems(table(campaign__base_design="locatd", executor__address="tcp://x:8786"))
    assert "did you mean 'located'" in str(find(probs, "campaign.base_design"))
    find(probs, "executor.address", "only with kind = 'dask'")


def test_campaign_name_must_be_a_folder_name():
    find(problems(table(campaign__name="../elsewhere")), "campaign.name", "plain folder name")

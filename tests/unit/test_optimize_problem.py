"""webgear.optimize.problem / webgear.optimize.evaluation against the shipped surrogate and hand-computed values."""

from __future__ import annotations

import math

import numpy as np
import optuna
import pytest
from numpy.testing import assert_allclose

from optimize_helpers import BAND, TIMING, ConstraintsSpec, LearnedLimit, ObjectiveSpec, SearchSpec, make_spec, Band
from webgear.optimize.problem import SearchProblem
from webgear.physics.bodies import web_node
from webgear.physics.errors import InputError
from webgear.physics.materials import builtin_materials
from webgear.physics.ring_batch import exact_quantities
from webgear.physics.summary import ring_summary

SPEED = "operating.speed_rpm"
# a buildable located-like candidate (the located ring, other grooves, another metal)
GOOD = {"ring.material": "spring_steel", "ring.length_m": 0.015, "ring.min_aperture_m": 0.048,
        "ring.thickness_m": 0.005, "ring.cone_angle_deg": 3.0, "ring.load_path": "axial",
        "groove.pinion.diameter_m": 0.03, "groove.pinion.length_m": 0.02, "groove.gear.diameter_m": 0.05,
        "groove.gear.length_m": 0.02, "groove.gear.bore_m": 0.01, "web.mass_factor": 1.0}


@pytest.fixture(scope="module")
def surrogate():
    from webgear.surrogates.response_io import bundled_response
    return bundled_response()


@pytest.fixture(scope="module")
def problem(surrogate):
    return SearchProblem.from_spec(make_spec(), surrogate.space, surrogate.base)


def test_distributions_follow_the_space(problem, surrogate):
    d = problem.distributions()
    # every non-uncertain variable, the five material columns as one categorical
    assert "ring.material" in d and not any(k.startswith("material.") for k in d)
    assert not any(k.startswith(("operating.", "gear_pair.errors.")) for k in d)
    assert d["web.mass_factor"].log and not d["ring.length_m"].log      # log where the space is log
    assert (d["ring.length_m"].low, d["ring.length_m"].high) == (0.005, 0.025)
    assert d["ring.load_path"].choices == ("axial", "radial")
    # the seed's as-printed alloy is unphysical; polyurethane's nu = 0.498 lies above the trained 0.49
    assert "ni40cr20co20mo" not in d["ring.material"].choices
    assert "not physical" in problem.excluded_materials["ni40cr20co20mo"]
    assert "poisson_ratio" in problem.excluded_materials["polyurethane_93a"]
    assert set(d["ring.material"].choices) == {"beryllium_copper", "ni40cr20co20mo_physical", "spring_steel",
                                              "silicone_rubber", "gear_steel", "peek", "glass_epoxy_qi", "ti6al4v"}


def test_narrow_bounds_fixed_values_and_one_material(surrogate):
    spec = make_spec(search=SearchSpec(bounds={"ring.length_m": (0.01, 0.02)}, fixed={"ring.load_path": "radial"},
                                       materials=("ti6al4v",)))
    p = SearchProblem.from_spec(spec, surrogate.space, surrogate.base)
    d = p.distributions()
    assert (d["ring.length_m"].low, d["ring.length_m"].high) == (0.01, 0.02)
    assert "ring.load_path" not in d and "ring.material" not in d       # one material: fixed, not searched
    cols = p.candidate_columns([{}])
    assert cols["ring.load_path"][0] == "radial"
    assert_allclose(cols["material.youngs_modulus_Pa"][0], 113.8e9, rtol=1e-12)


@pytest.mark.parametrize("search, field", [
    (SearchSpec(variables=("ring.lenght_m",)), "search.variables"),
    (SearchSpec(variables=(TIMING,)), "search.variables"),
    (SearchSpec(bounds={"ring.length_m": (0.001, 0.02)}), "search.bounds.ring.length_m"),
    (SearchSpec(bounds={"ring.length_m": (0.02, 0.01)}), "search.bounds.ring.length_m"),
    (SearchSpec(variables=("ring.load_path",), fixed={"ring.load_path": "axial"}), "search.variables"),
    (SearchSpec(fixed={"ring.material": "polyurethane_93a"}), "search.fixed.ring.material"),
    (SearchSpec(materials=("unobtainium",)), "search.materials"),
])
def test_bad_search_is_an_input_error(surrogate, search, field):
    with pytest.raises(InputError) as err:
        SearchProblem.from_spec(make_spec(search=search), surrogate.space, surrogate.base)
    assert err.value.problems[0].field == field


def test_scenarios_are_the_grid_of_the_bands(surrogate):
    obj = ObjectiveSpec(kind="envelope", bands=(BAND,), envelope=(Band(SPEED, 7000.0, 9000.0, 2),))
    p = SearchProblem.from_spec(make_spec(objective=obj), surrogate.space, surrogate.base)
    got = [(s[TIMING], s[SPEED], s["operating.power_kW"]) for s in p.scenarios]
    want = [(t, v, 100.0) for t in (-5e-6, 0.0, 5e-6) for v in (7000.0, 9000.0)]
    assert_allclose(np.array(got), np.array(want), rtol=1e-12, atol=1e-18)
    assert p.nominal_index is None                 # 8000 rpm is not a grid point
    # robust over the band: the located +5 um is its upper end; nominal alone adds it when missing
    assert SearchProblem.from_spec(make_spec(), surrogate.space, surrogate.base).nominal_index == 2
    q = SearchProblem.from_spec(make_spec(objective=ObjectiveSpec(kind="nominal", bands=(Band(TIMING, -2e-6, 2e-6, 2),))),
                                surrogate.space, surrogate.base)
    assert len(q.scenarios) == 3 and q.nominal_index == 2
    assert_allclose(q.scenarios[2][TIMING], 5e-6, rtol=1e-12)


def test_columns_are_candidate_major_with_catalogue_properties(problem):
    other = dict(GOOD, **{"ring.material": "peek", "ring.thickness_m": 0.004})
    cols = problem.columns([GOOD, other])
    assert len(cols[TIMING]) == 6
    assert_allclose(cols[TIMING], [-5e-6, 0, 5e-6] * 2, atol=1e-18)
    assert_allclose(cols["ring.thickness_m"], [0.005] * 3 + [0.004] * 3, rtol=0)
    lib = builtin_materials()
    for i, name in ((0, "spring_steel"), (3, "peek")):
        m = lib[name]
        assert_allclose([cols["material.youngs_modulus_Pa"][i], cols["material.poisson_ratio"][i],
                         cols["material.density_kg_per_m3"][i], cols["material.damping_ratio"][i],
                         cols["material.allowable_shear_strain"][i]],
                        [m.youngs_modulus_Pa, m.poisson_ratio, m.density_kg_per_m3, m.damping_ratio,
                         m.allowable_shear_stress_Pa / m.shear_modulus_Pa], rtol=1e-12)


def test_robust_objective_is_the_worst_prediction_over_the_band(problem, surrogate):
    cands = [GOOD, dict(GOOD, **{"ring.material": "ti6al4v", "groove.gear.length_m": 0.03})]
    ev = problem.evaluate_surrogate(surrogate, cands)
    for i, c in enumerate(cands):
        # independently: one design per band point, through the surrogate's own design reader
        designs = [problem.design(c, {TIMING: t}) for t in (-5e-6, 0.0, 5e-6)]
        pred = surrogate.predict_all(designs)
        imb, sd = pred.column("imbalance"), pred.std[:, pred.outputs.index("imbalance")]
        j = int(np.argmax(imb))
        assert_allclose(ev.objectives[i, 0], imb[j], rtol=1e-12)
        assert_allclose(ev.objectives_std[i, 0], sd[j], rtol=1e-12)
        d1, d2 = pred.column("dlc_1"), pred.column("dlc_2")
        assert_allclose(ev.outputs["dlc_max"][i], np.maximum(d1, d2), rtol=1e-12)
    assert ev.buildable.all()


def test_exact_constraints_equal_ring_summary(surrogate):
    spec = make_spec(constraints=ConstraintsSpec(learned=(LearnedLimit("dlc_max", 1.6),)))
    p = SearchProblem.from_spec(spec, surrogate.space, surrogate.base)
    cands = [GOOD, dict(GOOD, **{"ring.material": "silicone_rubber", "ring.load_path": "radial",
                                 "ring.min_aperture_m": 0.045, "ring.cone_angle_deg": 5.0})]
    ev = p.evaluate_surrogate(surrogate, cands)
    for i, c in enumerate(cands):
        d = p.design(c)
        r = ring_summary(d)
        assert r["load_path"] == c["ring.load_path"]
        # the batched exact path (webgear.physics.ring_batch) against the per-design ring summary:
        # the same closed forms in another order, numpy's vector functions against math's (each
        # within an ulp or two); 1e-9 leaves room for the stiffness combinations' cancellations
        assert_allclose(ev.constraints["shear_safety_factor"].value[i],
                        r["allowable_shear_stress_Pa"] / r["max_shear_stress_Pa"], rtol=1e-9)
        assert_allclose(ev.constraints["max_windup_deg"].value[i], abs(r["static_windup_deg"]), rtol=1e-9)
        assert_allclose(ev.constraints["ring_fits"].value[i], r["rim_backup_ratio"], rtol=1e-9)
        # spline clearance over the peak static wind-up = engage ratio / (1 + input fluctuation)
        assert_allclose(ev.constraints["spline_free"].value[i], 1.4 / 1.05, rtol=1e-9)
    exact, ok, _ = p.exact(cands)
    assert ok.all()
    # a sum of a few body masses, each a product of dimensions, on both sides: a few roundings
    assert_allclose(exact["web_mass_kg"], [web_node(p.design(c)).mass_kg for c in cands], rtol=1e-12)


def test_radial_path_uses_every_ring_variable(surrogate):
    """Why CONDITIONAL is empty: on the radial path each ring variable moves the ring's stiffness."""
    p = SearchProblem.from_spec(make_spec(), surrogate.space, surrogate.base)
    rad = dict(GOOD, **{"ring.load_path": "radial", "ring.min_aperture_m": 0.045})
    for name in ("ring.length_m", "ring.min_aperture_m", "ring.thickness_m", "ring.cone_angle_deg"):
        q0 = exact_quantities(p.base, p.candidate_columns([rad]) | {"operating.speed_rpm": np.array([8000.0]),
                                                                   "operating.power_kW": np.array([100.0])})
        q1 = exact_quantities(p.base, p.candidate_columns([dict(rad, **{name: rad[name] * 1.05})])
                              | {"operating.speed_rpm": np.array([8000.0]), "operating.power_kW": np.array([100.0])})
        for k in ("ring_axial_stiffness_N_per_m", "ring_torsional_stiffness_Nm_per_rad"):
            assert abs(q1[k][0] / q0[k][0] - 1.0) > 1e-4, (name, k)


def test_conditional_variable_is_sampled_only_where_it_matters(surrogate):
    cond = {"ring.cone_angle_deg": ("ring.load_path", ("axial",))}
    p = SearchProblem(make_spec(), surrogate.space, surrogate.base, conditions=cond)
    study = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=1))
    study.enqueue_trial({"ring.load_path": "radial"})
    study.enqueue_trial({"ring.load_path": "axial"})
    radial, axial = (p.suggest(study.ask()) for _ in range(2))
    assert "ring.cone_angle_deg" not in radial and "ring.cone_angle_deg" in axial
    assert_allclose(p.candidate_columns([radial])["ring.cone_angle_deg"], [3.0], rtol=1e-12)  # the base's


def test_design_carries_a_campaign_material(surrogate):
    table = {"density_kg_per_m3": 4500.0, "youngs_modulus_Pa": 100e9, "poisson_ratio": 0.33,
             "damping_ratio": 0.03, "allowable_shear_stress_Pa": 200e6, "source": "test"}
    spec = make_spec(materials={"my_alloy": table})
    p = SearchProblem.from_spec(spec, surrogate.space, surrogate.base)
    assert "my_alloy" in p.distributions()["ring.material"].choices
    d = p.design(dict(GOOD, **{"ring.material": "my_alloy"}), {TIMING: -5e-6})
    assert d.ring.material == "my_alloy"
    assert_allclose([d.ring_material.youngs_modulus_Pa, d.gear_pair.errors.timing_error_m], [100e9, -5e-6], rtol=1e-12)
    assert_allclose(p.design(GOOD).gear_pair.errors.timing_error_m, 5e-6, rtol=1e-12)  # None: the base's nominal


def test_reduce_by_hand(surrogate):
    """Two candidates, three scenarios, hand-computed reductions."""
    lim = ConstraintsSpec(learned=(LearnedLimit("dlc_max", 1.5), LearnedLimit("period1_probability", 0.9, ">=")),
                          k_std=2.0)
    out = {"imbalance": np.array([[0.01, 0.03, 0.02], [0.05, 0.04, 0.06]]),
           "dlc_1": np.array([[1.2, 1.3, 1.1], [1.0, 1.0, 1.0]]), "dlc_2": np.array([[1.25, 1.1, 1.0], [1.0, 1.6, 1.0]])}
    std = {"imbalance": np.array([[0.001, 0.002, 0.003], [0.004, 0.005, 0.006]]),
           "dlc_1": np.full((2, 3), 0.05), "dlc_2": np.full((2, 3), 0.1)}
    proba = np.array([[0.99, 0.95, 0.97], [0.5, 0.99, 0.99]])
    exact = {"ring_allowable_shear_stress_Pa": np.array([300e6, 300e6]), "ring_max_shear_stress_Pa": np.array([100e6, 250e6]),
             "ring_static_windup_rad": np.radians([0.2, 0.6]), "ring_rim_backup_ratio": np.array([1.0, 0.5]),
             "ring_spline_clearance_rad": np.radians([0.28, 0.84])}
    ok = np.array([True, True])
    results = {}
    for kind in ("robust", "mean", "nominal"):
        p = SearchProblem.from_spec(make_spec(objective=ObjectiveSpec(kind=kind, bands=(BAND,)), constraints=lim),
                                    surrogate.space, surrogate.base)
        results[kind] = p.reduce(out, std, proba, exact, ok)
    assert_allclose(results["robust"].objectives[:, 0], [0.03, 0.06], rtol=1e-12)
    assert_allclose(results["robust"].objectives_std[:, 0], [0.002, 0.006], rtol=1e-12)
    assert_allclose(results["mean"].objectives[:, 0], [0.02, 0.05], rtol=1e-12)
    assert_allclose(results["mean"].objectives_std[:, 0], [0.002, 0.005], rtol=1e-12)
    assert_allclose(results["nominal"].objectives[:, 0], [0.02, 0.06], rtol=1e-12)   # +5 um: index 2
    ev = results["robust"]
    # dlc_max per scenario: [1.25, 1.3, 1.1] (std .1 .05 .05), [1.0, 1.6, 1.0] (1.0 ties -> half 1)
    assert_allclose(ev.constraints["dlc_max"].value, [max(1.25 + 0.2, 1.3 + 0.1, 1.1 + 0.1), 1.6 + 0.2], rtol=1e-12)
    assert_allclose(ev.constraints["period1_probability"].value, [0.95, 0.5], rtol=1e-12)
    assert_allclose(ev.constraints["shear_safety_factor"].value, [3.0, 1.2], rtol=1e-12)
    assert_allclose(ev.constraints["max_windup_deg"].value, [0.2, 0.6], rtol=1e-12)
    # the located design's input fluctuation is 0.05: clearance / (1.05 x wind-up)
    assert_allclose(ev.constraints["spline_free"].value, [1.4 / 1.05, 1.4 / 1.05], rtol=1e-12)
    names = ev.constraint_names
    assert names == ["buildable", "shear_safety_factor", "max_windup_deg", "ring_fits", "spline_free", "dlc_max",
                     "period1_probability"]
    assert_allclose(ev.violations[0], [0, (1.5 - 3) / 1.5, (0.2 - 0.5) / 0.5, -1.0, (1 - 1.4 / 1.05), (1.45 - 1.5) / 1.5,
                                       (0.9 - 0.95) / 0.9], rtol=1e-9, atol=1e-15)
    assert ev.feasible.tolist() == [True, False]
    assert "shear_safety_factor" in ev.reason[1] and "dlc_max" in ev.reason[1]
    # std None (full-model values): the plain values
    plain = p.reduce(out, None, proba, exact, ok)
    assert_allclose(plain.constraints["dlc_max"].value, [1.3, 1.6], rtol=1e-12)
    assert_allclose(plain.objectives_std, 0.0, atol=0)


def test_unbuildable_candidate_is_infeasible_with_finite_violations(problem, surrogate):
    bad = dict(GOOD, **{"ring.load_path": "radial", "ring.min_aperture_m": 0.035})   # bore inside the 40 mm journal
    ev = problem.evaluate_surrogate(surrogate, [bad, GOOD])
    assert ev.buildable.tolist() == [False, True]
    assert np.isfinite(ev.violations).all() and ev.violations[0, 0] == 1.0
    assert "journal" in ev.reason[0]
    assert math.isnan(ev.objectives[0, 0])

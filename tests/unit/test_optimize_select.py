"""webgear.optimize.select: top-k distinct feasible candidates, single- and multi-objective."""

from __future__ import annotations

import math

import optuna
import pytest
from numpy.testing import assert_allclose

from optimize_helpers import make_spec
from webgear.optimize.problem import SearchProblem
from webgear.optimize.select import distance, select_candidates, table_of

BASE = {"ring.material": "beryllium_copper", "ring.length_m": 0.015, "ring.min_aperture_m": 0.048,
        "ring.thickness_m": 0.005, "ring.cone_angle_deg": 3.0, "ring.load_path": "axial",
        "groove.pinion.diameter_m": 0.03, "groove.pinion.length_m": 0.015, "groove.gear.diameter_m": 0.05,
        "groove.gear.length_m": 0.015, "groove.gear.bore_m": 0.02, "web.mass_factor": 1.0}


def _p(**kw):
    return {**BASE, **{k.replace("__", "."): v for k, v in kw.items()}}


@pytest.fixture(scope="module")
def problem():
    from webgear.surrogates.response_io import bundled_response
    s = bundled_response()
    return SearchProblem.from_spec(make_spec(), s.space, s.base)


def test_distance_in_the_unit_cube(problem):
    d = problem.distributions()["ring.length_m"]
    # a linear variable: the difference over the distribution's width
    assert_allclose(distance(problem, BASE, _p(ring__length_m=0.0151)), 0.0001 / (d.high - d.low), rtol=1e-9)
    w = problem.distributions()["web.mass_factor"]
    assert w.log   # a log variable: the difference of logs over the log width
    assert_allclose(distance(problem, BASE, _p(web__mass_factor=2.0)), math.log(2.0) / math.log(w.high / w.low),
                    rtol=1e-9)
    assert_allclose(distance(problem, BASE, _p(ring__material="spring_steel")), 1.0)   # another level: 1


def test_top_k_distinct_feasible_best_first(problem):
    table = [{"params": _p(ring__length_m=0.010), "values": 0.001, "feasible": False},  # best, infeasible
             {"params": _p(ring__length_m=0.012), "values": 0.010, "feasible": True},
             {"params": _p(ring__length_m=0.0121), "values": 0.011, "feasible": True},  # 0.005 from the one above
             {"params": _p(ring__length_m=0.012, ring__material="spring_steel"), "values": 0.012, "feasible": True},
             {"params": _p(ring__length_m=0.020), "values": 0.020, "feasible": True},
             {"params": _p(ring__length_m=0.022), "values": float("nan"), "feasible": True}]
    got = select_candidates(table, problem, k=3, min_distance=0.05)
    assert got == [table[1]["params"], table[3]["params"], table[4]["params"]]
    assert select_candidates(table, problem, k=10, min_distance=0.0) == [table[i]["params"] for i in (1, 2, 3, 4)]


def test_multi_objective_spreads_along_the_front(problem):
    values = [(0.0, 1.0), (0.5, 0.5), (1.0, 0.0), (0.9, 0.9), (0.2, 0.9)]
    table = [{"params": _p(web__mass_factor=0.5 + i), "values": list(v), "feasible": True}
             for i, v in enumerate(values)]
    got = select_candidates(table, problem, k=5, min_distance=0.01)
    # extremes, then the front point farthest from them (0.5, 0.5), then (0.2, 0.9), then the dominated one
    assert got == [table[i]["params"] for i in (0, 2, 1, 4, 3)]


def test_from_a_study(problem):
    dists = problem.distributions()
    study = optuna.create_study(direction="minimize")
    for i, (v, ok) in enumerate(((0.03, True), (0.01, False), (0.02, True))):
        params = _p(ring__length_m=0.010 + 0.005 * i)
        study.add_trial(optuna.trial.create_trial(params=params, distributions=dists, value=v,
                                                  user_attrs={"feasible": ok}))
    assert [r["feasible"] for r in table_of(study)] == [True, False, True]
    got = select_candidates(study, problem, k=2, min_distance=0.05)
    assert [g["ring.length_m"] for g in got] == [0.020, 0.010]

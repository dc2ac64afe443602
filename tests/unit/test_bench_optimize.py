"""The optimize benchmark's own arithmetic: CMA-ES's penalised values, a direct method's best at a smaller
budget read from its longer run's history (equal to the shorter run itself), the targets, and the table
over the parts."""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _module(name: str):
    spec = importlib.util.spec_from_file_location(f"bench_{name}", ROOT / "benchmarks" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        spec.loader.exec_module(mod)
    finally:
        sys.path.remove(str(ROOT / "benchmarks"))
    return mod


@pytest.fixture(scope="module")
def bench():
    return _module("optimize")


@pytest.fixture(scope="module")
def table():
    return _module("optimize_table")


def test_penalised_values_rank_every_infeasible_design_below_every_feasible_one(bench):
    assert bench.penalised(0.012, [-0.3, 0.0]) == 0.012                  # every limit holds: the objective
    assert bench.penalised(0.012, [0.25, -1.0, 0.5]) == pytest.approx(0.012 + 1.0 + 0.75)
    assert bench.penalised(math.nan, [0.0]) == 1.0                       # a failed solve: 1 + its violations
    assert bench.penalised(math.inf, [0.2]) == pytest.approx(1.2)
    # a feasible design of the worst objective (a load fraction < 1) still beats the mildest violation
    assert bench.penalised(0.99, [0.0]) < bench.penalised(0.0, [1e-9])


def test_best_at_reads_the_trials_within_the_budget(bench):
    history = [(3, None), (6, 0.05), (6, None), (9, 0.02), (12, 0.03), (15, 0.01)]
    assert bench.best_at(history, 2) is None
    assert bench.best_at(history, 6) == 0.05
    assert bench.best_at(history, 11) == 0.02                           # trial 5 (12 evaluations) not yet paid
    assert bench.best_at(history, 15) == 0.01


def test_targets_compare_the_campaign_with_the_best_direct_median(bench):
    runs = [{"method": "campaign", "budget": 100, "seed": s, "best": v} for s, v in enumerate([0.006, 0.007, 0.009])]
    runs += [{"method": "tpe", "budget": 100, "seed": s, "best": v} for s, v in enumerate([0.012, 0.010, 0.030])]
    runs += [{"method": "random", "budget": 100, "seed": s, "best": v} for s, v in enumerate([0.02, None, 0.05])]
    medians, targets = bench.targets_of(runs, [100])
    assert medians["campaign@100"] == 0.007 and medians["tpe@100"] == 0.012 and medians["random@100"] == 0.05
    assert targets["campaign_median_le_0.7x_best_direct@100"] is True        # 0.007 <= 0.7 x 0.012
    assert targets["campaign_worst_seed_le_best_direct_median@100"] is True  # 0.009 <= 0.012
    runs[2]["best"] = None                                                    # a seed with no feasible design
    _, targets = bench.targets_of(runs, [100])
    assert targets["campaign_worst_seed_le_best_direct_median@100"] is False


def test_the_table_takes_the_reference_over_every_run_and_judges_each_budget(table):
    def run(m, b, s, v):
        return {"method": m, "budget": b, "seed": s, "best": v, "wall_s": 1.0, "cpu_s": 2.0, "evals": b}
    part = {"benchmark": "optimize_x", "campaign": {"name": "located"},
            "runs": [run("campaign", 1000, s, v) for s, v in enumerate([0.0081, 0.0085, 0.0090])]
            + [run("tpe", 1000, s, v) for s, v in enumerate([0.011, 0.012, 0.013])]
            + [run("shipped", 1000, s, v) for s, v in enumerate([0.0080, 0.0082, 0.0084])]}
    ref = {"benchmark": "optimize", "runs": [], "reference": {"budget": 1500, "best": 0.0079}}
    s = table.summarise([part], [ref])["located"]
    assert s["reference"]["best"] == 0.0079 and "reference" in s["reference"]["from"]
    t = s["targets"]["1000"]
    assert t["best_direct"] == "tpe" and t["ratio"] == pytest.approx(0.0085 / 0.012)
    assert t["median_le_0.7x"] is False and t["worst_seed_le_direct_median"] is True
    assert t["within_0.001_of_reference"] is True          # 0.0085 - 0.0079 = 0.0006
    assert t["within_0.001_of_shipped"] is True            # 0.0085 - 0.0082
    md = table.markdown({"located": s})
    assert "| 1000 | campaign | 3 | 0.81 / 0.85 / 0.9 | **0.85** |" in md and "missed (<= 0.7)" in md


@pytest.mark.slow
def test_a_direct_runs_history_gives_the_shorter_run_it_contains(bench):
    # the claim the benchmark's smaller budgets rest on: a run of 36 evaluations, read at 15, is the run
    # of 15 (trials asked in pairs, each pair told before the next; the short run's last "pair" is one trial)
    from webgear.optimize.campaign import load
    spec = load("aero")
    long = bench.direct(spec, "tpe", 3, 36, 2)
    short = bench.direct(spec, "tpe", 3, 15, 2)
    assert long["history"][:len(short["history"])] == short["history"]
    assert bench.best_at(long["history"], 15) == short["best"] and short["evals"] == 15

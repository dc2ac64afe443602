"""webgear.optimize.verify: 2 candidates x 2 band points on the full model, against evaluate() called
directly; the disagreement test with and without the bearing effect; verification.csv."""

from __future__ import annotations

import csv
import io
import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose

from optimize_helpers import TIMING, Band, ConstraintsSpec, LearnedLimit, ObjectiveSpec, make_spec
from webgear.optimize.problem import SearchProblem
from webgear.optimize.results import write_verification_csv
from webgear.optimize.specs import ExecutorSpec, VerificationSpec
from webgear.optimize.verify import bearing_effect, compare, verify
from webgear.physics.datagen.response import design_of
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings
from webgear.physics.evaluate import evaluate
from webgear.physics.summary import ring_summary

SERIAL = ExecutorSpec(kind="serial")
NO_LYAP = SolverSettings(lyapunov=False, record_series=False)
# the located ring and grooves, and a spring-steel ring with other grooves
LOCATED = {"ring.material": "beryllium_copper", "ring.length_m": 0.015, "ring.min_aperture_m": 0.048,
           "ring.thickness_m": 0.005, "ring.cone_angle_deg": 3.0, "ring.load_path": "axial",
           "groove.pinion.diameter_m": 0.03, "groove.pinion.length_m": 0.015, "groove.gear.diameter_m": 0.05,
           "groove.gear.length_m": 0.015, "groove.gear.bore_m": 0.02, "web.mass_factor": 1.0}
OTHER = {**LOCATED, "ring.material": "spring_steel", "groove.pinion.length_m": 0.02, "groove.gear.length_m": 0.02,
         "groove.gear.bore_m": 0.01}


@pytest.fixture(scope="module")
def surrogate():
    from webgear.surrogates.response_io import bundled_response
    return bundled_response()


@pytest.fixture(scope="module")
def problem(surrogate):
    spec = make_spec(objective=ObjectiveSpec(bands=(Band(TIMING, -5e-6, 5e-6, 2),)),
                     constraints=ConstraintsSpec(learned=(LearnedLimit("dlc_max", 1.6),
                                                          LearnedLimit("period1_probability", 0.9, ">="))))
    return SearchProblem.from_spec(spec, surrogate.space, surrogate.base)


@pytest.fixture(scope="module")
def result(problem, surrogate):
    return verify(problem, [LOCATED, OTHER], SERIAL, VerificationSpec(z=2.0), progress=False, surrogate=surrogate)


def test_scenario_designs_are_the_candidate_design_updated(problem):
    # run_full solves design_of(problem.design(c), scenario): it must be problem.design(c, scenario)
    for c in (LOCATED, OTHER):
        for sc in problem.scenarios:
            assert design_of(problem.design(c), sc).to_dict() == problem.design(c, sc).to_dict()


def test_verified_values_equal_evaluate(problem, result):
    """Reference: webgear.physics.evaluate at default options (no mesh reuse) without the Lyapunov estimate;
    the verification's mesh reuse differs by round-off only (measured < 3e-14 relative)."""
    designs = [problem.design(c, sc) for c in (LOCATED, OTHER) for sc in problem.scenarios]
    r = evaluate(designs, options=ModelOptions(), settings=NO_LYAP)
    n, s = 2, len(problem.scenarios)
    assert s == 2 and list(result.run.status.ravel()) == [str(x) for x in r.status]
    for name, got in (("dlc_1", r.dlc[:, 0]), ("dlc_2", r.dlc[:, 1]), ("lsc_1", r.lsc[:, 0]),
                      ("imbalance", r.imbalance), ("rms_acceleration_2_m_per_s2", r.rms_acceleration_m_per_s2[:, 1])):
        assert_allclose(result.verified_values[name], np.reshape(got, (n, s)), rtol=1e-9, err_msg=name)
    imb = np.reshape(r.imbalance, (n, s))
    # the robust objective: the worst imbalance over the band (hand-computed from evaluate)
    assert_allclose(result.verified.objectives[:, 0], imb.max(axis=1), rtol=1e-12)
    dlc_max = np.reshape(r.dlc.max(axis=1), (n, s)).max(axis=1)
    assert_allclose(result.verified.constraints["dlc_max"].value, dlc_max, rtol=1e-12)
    p1 = np.reshape([(st == "ok") & (m == "period-1") for st, m in zip(r.status, r.motion)], (n, s))
    assert_allclose(result.verified.constraints["period1_probability"].value, p1.min(axis=1).astype(float))
    expect = result.verified.feasible & p1.all(axis=1)
    assert list(result.verified_feasible) == list(expect)


def test_exact_constraints_agree_with_ring_summary(problem, result):
    for i, c in enumerate((LOCATED, OTHER)):
        rs = ring_summary(problem.design(c))
        # batched and per-design closed forms of the stress (no solve, no cancellation): a few
        # roundings apart, so 1e-12 holds on any machine
        assert_allclose(result.run.exact["ring_max_shear_stress_Pa"][i], rs["max_shear_stress_Pa"], rtol=1e-12)
        sf = rs["allowable_shear_stress_Pa"] / rs["max_shear_stress_Pa"]
        assert_allclose(result.verified.constraints["shear_safety_factor"].value[i], sf, rtol=1e-12)
    exact_rows = [r for r in result.table if r["kind"] == "exact"]
    assert exact_rows and not any(r["disagrees"] for r in exact_rows)   # batched path == per-design path


def test_disagreement_with_and_without_the_bearing_effect(problem, surrogate, result):
    v, m, sd = (result.verified_values["imbalance"], result.predicted_mean["imbalance"],
                result.predicted_std["imbalance"])
    gap = np.abs(v - m)
    assert np.all(np.isfinite(gap))
    # z = 0, no bearing effect: any difference disagrees
    r0 = dataclasses.replace(result, z=0.0, effect={})
    compare(r0, problem, surrogate)
    assert_allclose(r0.disagree["imbalance"], gap > 0)
    assert r0.disagrees.any()
    # a bearing effect just larger than every gap: the same differences are the bearing's, no disagreement
    r1 = dataclasses.replace(result, z=0.0, effect={"imbalance": float(gap.max()) * 1.01, "dlc_max": np.inf})
    compare(r1, problem, surrogate)
    assert not r1.disagree["imbalance"].any() and not r1.disagrees.any()
    # the rule itself at the campaign's z, at each scenario and on the reduced (robust) objective
    assert_allclose(result.disagree["imbalance"], gap > 2.0 * sd)
    obj = [r for r in result.table if r["kind"] == "objective"]
    assert [r["candidate"] for r in obj] == [0, 1]
    assert_allclose([r["predicted"] for r in obj], result.predicted.objectives[:, 0], rtol=0)
    j = np.argmax(m, axis=1)                       # the worst predicted band point: its std
    assert_allclose([r["predicted"] for r in obj], m.max(axis=1), rtol=0)
    assert_allclose([r["predicted_std"] for r in obj], sd[[0, 1], j], rtol=0)
    expect = np.abs(v.max(axis=1) - m.max(axis=1)) > 2.0 * sd[[0, 1], j]
    assert [r["disagrees"] for r in obj] == list(expect)
    assert [r["disagrees_at_a_scenario"] for r in obj] == list(result.disagree["imbalance"].any(axis=1))


def test_verification_csv(tmp_path, result):
    path = write_verification_csv(tmp_path / "verification.csv", result)
    rows = list(csv.DictReader(io.StringIO(path.read_text())))
    assert len(rows) == 4 and [int(r["scenario"]) for r in rows] == [0, 1, 0, 1]
    assert_allclose([float(r["verified.imbalance"]) for r in rows], result.verified_values["imbalance"].ravel(),
                    rtol=1e-12)
    assert {"predicted.imbalance", "predicted_std.imbalance", "status", "motion", f"scenario.{TIMING}",
            "param.ring.material", "disagrees"} <= set(rows[0])


def test_bearing_effect_is_surrogate_minus_reynolds(problem):
    """Reference: evaluate() with the bundled bearing surrogate and with the Reynolds solver."""
    from webgear.surrogates.bearing import bundled
    design = problem.design(LOCATED)
    eff = bearing_effect(problem, design, executor_spec=SERIAL)
    a = evaluate(design, options=ModelOptions(bearing=bundled()), settings=NO_LYAP)
    b = evaluate(design, options=ModelOptions(), settings=NO_LYAP)
    assert_allclose(eff["imbalance"], abs(a.imbalance[0] - b.imbalance[0]), rtol=1e-6, atol=1e-12)  # mesh reuse: round-off
    assert_allclose(eff["dlc_max"], max(abs(a.dlc[0] - b.dlc[0])), rtol=1e-6, atol=1e-12)  # mesh reuse: round-off
    assert eff["thrust_film_min_ratio"] == 0.0        # null with both bearings on a located design
    print("bearing effect at the located design:", {k: f"{v:.3g}" for k, v in eff.items()})


@pytest.mark.slow
def test_process_pool_gives_the_serial_result(problem, result):
    """Two worker processes (each loads the compiled kernels: ~20 s) give the serial rows exactly."""
    pooled = verify(problem, [LOCATED, OTHER], ExecutorSpec(kind="process", workers=2), progress=False)
    assert pooled.run.executor["kind"] == "process-pool"
    for k in ("imbalance", "dlc_1", "rms_acceleration_1_m_per_s2"):
        assert_allclose(pooled.verified_values[k], result.verified_values[k], rtol=1e-12, err_msg=k)
    assert (pooled.run.status == result.run.status).all()

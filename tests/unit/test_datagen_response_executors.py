"""dynamics.full on every executor: the local process pool, Dask (a worker killed mid-chunk),
resume after an interruption, and the bearing it uses by default.

A tiny space (three variables) with cheap model and solver settings (contact-line mesh, short
bearing, at most 40 transient periods, a 16-period window): these check the machinery -- every
point once, the same values bit for bit whichever executor ran them -- not the physics values.
No point settles in 40 periods, so the datasets are generated with ``check_first_chunk=False``.
"""


import numpy as np
import pandas as pd
import pytest

from webgear.physics.datagen import DatasetSpec, InProcessExecutor, LocalPoolExecutor, Store, generate, load_dataset

SOLVER = {"max_transient_periods": 40, "min_transient_periods": 10, "window_periods": 16,
          "lyapunov": False, "record_series": False}


def _spec(n=8, chunk=2, bearing="short", **options):
    return DatasetSpec.from_dict({
        "dataset": {"name": "full_tiny", "evaluator": "dynamics.full", "n_points": n, "seed": 3, "chunk_size": chunk},
        "settings": {"base_design": "located", "bearing": bearing, "solver": SOLVER,
                     "options": {"mesh": "contact_line", **options}},
        "variables": {"ring.thickness_m": {"low": 0.003, "high": 0.006, "unit": "m"},
                      "operating.power_kW": {"low": 60.0, "high": 140.0, "unit": "kW"},
                      "gear_pair.errors.timing_error_m": {"low": -8e-6, "high": 8e-6, "unit": "m"}}})


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    return generate(_spec(), tmp_path_factory.mktemp("ref") / "d", InProcessExecutor(), progress=False,
                    check_first_chunk=False).data


def _same(a: pd.DataFrame, b: pd.DataFrame) -> None:
    pd.testing.assert_frame_equal(a.reset_index(drop=True), b.reset_index(drop=True), check_exact=True)


def test_reference_is_solved(reference):
    assert len(reference) == 8 and set(reference["status"]) <= {"ok", "not_steady"}
    assert reference["dlc_1"].notna().all() and reference["imbalance"].notna().all()


def test_process_pool_gives_the_in_process_dataset(tmp_path, reference):
    generate(_spec(), tmp_path / "d", LocalPoolExecutor(2), progress=False, check_first_chunk=False)
    df, m = load_dataset(tmp_path / "d")
    _same(df, reference)
    assert m["evaluator"]["settings"]["options"]["mesh_reuse"] is True   # the manifest says it


@pytest.mark.slow  # two pool starts (imports, kernel cache load): ~15 s on an idle 2-core machine
def test_interrupted_pool_run_resumes_to_the_same_dataset(tmp_path, reference):
    seen = []

    def stop_after_one(res):
        seen.append(res["chunk_id"])
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        generate(_spec(), tmp_path / "d", LocalPoolExecutor(2), progress=False, check_first_chunk=False,
                 on_chunk=stop_after_one)
    assert Store(tmp_path / "d").done_chunks() == set(seen)
    r = generate(_spec(), tmp_path / "d", LocalPoolExecutor(2), resume=True, progress=False, check_first_chunk=False)
    assert r.skipped_chunks == 1 and r.computed_chunks == 4 - 1
    _same(load_dataset(tmp_path / "d")[0], reference)


@pytest.mark.slow  # a LocalCluster of two workers: ~20 s on an idle 2-core machine
def test_dask_worker_killed_mid_chunk_loses_and_duplicates_nothing(tmp_path, reference):
    from dask_helpers import generate_killing_a_worker
    res, killed = generate_killing_a_worker(_spec(), tmp_path / "d")
    assert killed and killed["tasks"] >= 1
    df, m = load_dataset(tmp_path / "d")
    assert df["point"].is_unique and list(df["point"]) == list(range(8))
    assert res.failed_points == int((df["status"] != "ok").sum())
    _same(df, reference)
    assert m["runs"][0]["executor"]["kind"] == "dask"


def test_learned_bearing_is_the_default_and_reynolds_works():
    import webgear  # noqa: F401 -- registers the bundled bearing surrogate
    from webgear.physics.datagen.response import resolve_settings
    from webgear.physics.datagen.response_run import make_full
    from webgear.surrogates.bearing import BearingSurrogate
    resolved, _, opts, _ = resolve_settings({})
    assert resolved["bearing"] == "surrogate" and resolved["bearing_loader"]
    assert resolved["options"]["mesh_reuse"] is True
    values = {"ring.thickness_m": np.array([0.004]), "operating.power_kW": np.array([90.0]),
              "gear_pair.errors.timing_error_m": np.array([2e-6])}
    seen = {}
    from webgear.physics.dynamics import model as model_module
    build = model_module.build_model

    def spy(design, operating=None, options=None, warm=None):
        seen.setdefault("bearings", []).append(options.bearing)
        return build(design, operating, options, warm)

    model_module.build_model = spy
    try:
        out = {}
        for bearing in ("surrogate", "reynolds"):
            ev = make_full({"bearing": bearing, "solver": SOLVER, "options": {"mesh": "contact_line"}})
            out[bearing] = ev(values)
    finally:
        model_module.build_model = build
    assert isinstance(seen["bearings"][0], BearingSurrogate) and seen["bearings"][1] == "reynolds"
    for r in out.values():
        assert r["status"][0] in ("ok", "not_steady") and np.isfinite(r["dlc_1"][0])
    # the learned bearing stands in for the Reynolds solver: the same response within its error
    # (reference: the Reynolds run; 2 % on DLC, the surrogate's bearing error is ~1 % in K and C)
    np.testing.assert_allclose(out["surrogate"]["dlc_1"], out["reynolds"]["dlc_1"], rtol=0.02)

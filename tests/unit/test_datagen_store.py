"""The dataset store: manifest contents, failures recorded with their error, CLI round trip."""

import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics import __version__
from webgear.physics.datagen import DatasetSpec, InProcessExecutor, generate, load_dataset
from webgear.physics.datagen import evaluators as E
from webgear.physics.bearing.analytic import ShortBearing
from webgear.physics.errors import InputError
from webgear.physics.space import DesignSpace
from webgear.cli.main import main

SPEC = {"dataset": {"name": "t", "evaluator": "bearing.ocvirk", "n_points": 40, "seed": 3, "chunk_size": 16},
        "variables": {"ld": {"low": 0.25, "high": 2.0, "scale": "log"},
                      "eccentricity": {"low": 0.02, "high": 0.95, "scale": "logit"},
                      "cavitation": {"levels": ["reynolds", "gumbel"]}}}


def test_dataset_matches_the_evaluator_and_the_manifest_says_everything(tmp_path):
    res = generate(DatasetSpec.from_dict(SPEC), tmp_path / "d", InProcessExecutor(), progress=False)
    df, m = load_dataset(tmp_path / "d")
    assert list(df["point"]) == list(range(40)) and res.failed_points == 0
    for level in ("reynolds", "gumbel"):
        part = df[df["cavitation"] == level]
        r = ShortBearing().dimensionless(part["ld"].to_numpy(), part["eccentricity"].to_numpy(), level)
        assert_allclose(part["sommerfeld"], r.sommerfeld, rtol=1e-15)  # stored exactly as computed
        assert_allclose(part["Kxy"], r.K[:, 0, 1], rtol=1e-15)
    assert m["status"] == "complete" and m["seed"] == 3 and m["sampler"] == "sobol"
    assert m["webgear_version"] == __version__ and m["git_revision"]
    assert m["evaluator"]["settings"] == {}
    assert set(m["columns"]) == set(df.columns)
    assert all("unit" in c for c in m["columns"].values()) and m["columns"]["attitude_rad"]["unit"] == "rad"
    assert m["counts"] == {"points": 40, "ok": 40, "failed": 0}
    assert m["timing"]["elapsed_s"] > 0 and len(m["runs"]) == 1
    assert DesignSpace.from_dict(m["spec"]["variables"]) == DatasetSpec.from_dict(SPEC).space


@pytest.fixture
def flaky(monkeypatch):
    """An evaluator that fails where L/D > 1 (a physics failure, to be recorded)."""
    def make(settings):
        base = E._make_ocvirk({})

        def run(values):
            if np.any(np.asarray(values["ld"]) > 1.0):
                raise E.InputError(E.Problem("ld", float(np.max(values["ld"])), "too long for this test"))
            return base(values)
        return E.Evaluator("test.flaky", base.inputs, base.outputs, {}, run, base.groups)
    monkeypatch.setitem(E.REGISTRY, "test.flaky", make)
    E._CACHE.clear()
    yield
    E._CACHE.clear()


def test_failed_points_are_recorded_with_their_error_not_dropped(tmp_path, flaky):
    spec = DatasetSpec.from_dict({**SPEC, "dataset": {**SPEC["dataset"], "evaluator": "test.flaky"}})
    res = generate(spec, tmp_path / "d", InProcessExecutor(), progress=False)
    df, m = load_dataset(tmp_path / "d")
    bad = df["ld"] > 1.0
    assert bad.sum() > 0 and len(df) == 40
    assert (df.loc[bad, "status"] == "failed").all() and (df.loc[~bad, "status"] == "ok").all()
    assert df.loc[bad, "error"].str.contains("too long for this test").all()
    assert df.loc[bad, "sommerfeld"].isna().all()       # null, not a made-up number
    assert df.loc[~bad, "sommerfeld"].notna().all()     # good points of a failing chunk survive
    assert res.failed_points == int(bad.sum()) == m["counts"]["failed"]
    assert len(m["failures"]) == int(bad.sum())


def test_existing_output_is_not_overwritten_without_being_asked(tmp_path):
    spec = DatasetSpec.from_dict(SPEC)
    generate(spec, tmp_path / "d", InProcessExecutor(), progress=False)
    with pytest.raises(InputError, match="exists already"):
        generate(spec, tmp_path / "d", InProcessExecutor(), progress=False)
    other = DatasetSpec.from_dict({**SPEC, "dataset": {**SPEC["dataset"], "seed": 4}})
    with pytest.raises(InputError, match="differs from the spec"):
        generate(other, tmp_path / "d", InProcessExecutor(), resume=True, progress=False)
    again = generate(spec, tmp_path / "d", InProcessExecutor(), resume=True, progress=False)
    assert again.computed_chunks == 0  # a complete dataset resumes to itself


def test_cli_generate_and_info(tmp_path, capsys):
    spec = tmp_path / "s.toml"
    spec.write_text('[dataset]\nname = "cli"\nevaluator = "bearing.ocvirk"\nn_points = 24\nseed = 1\nchunk_size = 8\n'
                    '[variables.ld]\nlow = 0.5\nhigh = 1.0\n[variables.eccentricity]\nlow = 0.1\nhigh = 0.8\n'
                    '[variables.cavitation]\nlevels = ["gumbel"]\n')
    out = tmp_path / "o"
    assert main(["dataset", "generate", str(spec), "--out", str(out), "--in-process", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["points"] == 24
    assert main(["dataset", "info", str(out), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["ok"] == 24 and info["failed"] == 0
    assert 0.5 <= info["ranges"]["ld"]["min"] < info["ranges"]["ld"]["max"] <= 1.0
    assert info["ranges"]["cavitation"]["counts"] == {"gumbel": 24}
    assert main(["dataset", "info", str(out)]) == 0
    assert "sommerfeld" in capsys.readouterr().out
    assert main(["dataset", "check", str(spec)]) == 0
    assert main(["dataset", "generate", str(spec), "--out", str(tmp_path / "x"), "--workers", "2",
                 "--dask-local", "2"]) == 2
    assert "choose one way to run the evaluations" in capsys.readouterr().err


def test_a_damaged_store_is_a_data_error_that_says_what_is_wrong(tmp_path):
    from webgear.physics.datagen import Store

    def stop(res):
        raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        generate(DatasetSpec.from_dict(SPEC), tmp_path / "d", InProcessExecutor(), progress=False, on_chunk=stop)
    store = Store(tmp_path / "d")
    (part,) = sorted(store.parts.glob("chunk-*.parquet"))   # the first chunk of 16 points
    (store.parts / "chunk-000099.parquet").write_bytes(part.read_bytes())  # the same rows twice
    with pytest.raises(InputError) as err:
        store.finish(40)
    # 32 rows stored for 40 points: the second copy of 16 points duplicates them, 24 points are missing
    assert "32 rows for 40 points (24 missing, 16 duplicated, 0 out of range)" in str(err.value)
    assert "did not converge" not in str(err.value)


def test_a_dataset_interrupted_before_its_first_run_is_not_running():
    """An interrupt between the manifest's creation and its first recorded run leaves a manifest
    "running" with no run: the creating process, recorded with it, tells a reader it is gone."""
    import os
    import platform
    import subprocess
    import sys

    from webgear.cli.dataset import run_status
    gone = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True, check=True)
    dead = {"status": "running", "runs": [], "created_by": {"pid": int(gone.stdout), "host": platform.node()}}
    assert run_status(dead).startswith("interrupted")
    alive = {**dead, "created_by": {"pid": os.getpid(), "host": platform.node()}}
    assert run_status(alive) == "running"
    assert run_status({"status": "running", "runs": []}).startswith("running or interrupted")

"""A real Dask LocalCluster loses a worker mid-run; the dataset still has every point once."""

import numpy as np
import pandas as pd

from dask_helpers import generate_killing_a_worker
from webgear.physics.datagen import DaskExecutor, DatasetSpec, InProcessExecutor, generate, load_dataset

# real work per chunk (the Reynolds solver on a coarse grid, ~0.05-0.15 s per chunk of 8), so that
# a worker is busy when it is killed
SPEC = {"dataset": {"name": "dask", "evaluator": "bearing.reynolds", "n_points": 320, "seed": 5, "chunk_size": 8},
        "settings": {"grid": {"n_circ": 48, "n_axial": 8}},
        "variables": {"ld": {"low": 0.25, "high": 2.0, "scale": "log"},
                      "eccentricity": {"low": 0.02, "high": 0.95, "scale": "logit"},
                      "cavitation": {"levels": ["reynolds", "gumbel"]}}}


def test_killing_a_worker_mid_run_loses_nothing_and_duplicates_nothing(tmp_path):
    spec = DatasetSpec.from_dict(SPEC)
    res, killed = generate_killing_a_worker(spec, tmp_path / "d")
    assert killed and killed["tasks"] >= 1
    df, m = load_dataset(tmp_path / "d")
    assert len(df) == 320 and df["point"].is_unique and list(df["point"]) == list(range(320))
    assert res.failed_points == 0 and m["counts"]["ok"] == 320
    ref = generate(spec, tmp_path / "ref", InProcessExecutor(), progress=False).data
    pd.testing.assert_frame_equal(df, ref, check_exact=True)
    assert m["runs"][0]["executor"]["kind"] == "dask"


def test_dask_local_executor_starts_and_closes_its_cluster(tmp_path):
    spec = DatasetSpec.from_dict({**SPEC, "dataset": {**SPEC["dataset"], "n_points": 32, "evaluator": "bearing.ocvirk"},
                                  "settings": {}})
    res = generate(spec, tmp_path / "d", DaskExecutor(local_workers=2), progress=False)
    assert len(res.data) == 32 and np.all(res.data["status"] == "ok")


def test_cli_runs_on_a_running_scheduler(tmp_path, capsys):
    from distributed import LocalCluster

    from webgear.cli.main import main
    spec = tmp_path / "s.toml"
    spec.write_text('[dataset]\nname = "remote"\nevaluator = "bearing.ocvirk"\nn_points = 48\nseed = 2\n'
                    'chunk_size = 8\n[variables.ld]\nlow = 0.5\nhigh = 1.0\n[variables.eccentricity]\n'
                    'low = 0.1\nhigh = 0.8\n[variables.cavitation]\nlevels = ["gumbel"]\n')
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        assert main(["dataset", "generate", str(spec), "--out", str(tmp_path / "d"), "--scheduler",
                     cluster.scheduler_address, "--json"]) == 0
    df, m = load_dataset(tmp_path / "d")
    assert len(df) == 48 and m["runs"][0]["executor"]["scheduler"].startswith("tcp://")
    assert main(["dataset", "generate", str(spec), "--out", str(tmp_path / "e"), "--scheduler", "localhost:1"]) == 2
    assert "must be an address like tcp://host:8786" in capsys.readouterr().err

"""Interrupted process-pool runs resume to exactly the uninterrupted result."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from webgear.physics.datagen import DatasetSpec, InProcessExecutor, LocalPoolExecutor, Store, generate, load_dataset

ROOT = Path(__file__).resolve().parents[2]


def default_sigint() -> None:
    """SIGINT's default disposition in the child (a runner in a background shell inherits it ignored)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)

# real work per chunk (the Reynolds solver on a coarse grid), so that a run can be interrupted midway
SPEC = {"dataset": {"name": "resume", "evaluator": "bearing.reynolds", "n_points": 160, "seed": 11, "chunk_size": 8},
        "settings": {"grid": {"n_circ": 48, "n_axial": 8}},
        "variables": {"ld": {"low": 0.25, "high": 2.0, "scale": "log"},
                      "eccentricity": {"low": 0.02, "high": 0.95, "scale": "logit"},
                      "cavitation": {"levels": ["reynolds", "gumbel"]}}}


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    spec = DatasetSpec.from_dict(SPEC)
    return generate(spec, tmp_path_factory.mktemp("ref") / "d", InProcessExecutor(), progress=False).data


def _same_values(a: pd.DataFrame, b: pd.DataFrame) -> None:
    pd.testing.assert_frame_equal(a.reset_index(drop=True), b.reset_index(drop=True), check_exact=True)


def test_interrupted_pool_run_resumes_to_the_uninterrupted_result(tmp_path, reference):
    spec = DatasetSpec.from_dict(SPEC)
    out = tmp_path / "d"
    seen = []

    def stop_after_three(res):
        seen.append(res["chunk_id"])
        if len(seen) == 3:
            raise KeyboardInterrupt  # what Ctrl-C does in the parent

    with pytest.raises(KeyboardInterrupt):
        generate(spec, out, LocalPoolExecutor(2), progress=False, on_chunk=stop_after_three)
    store = Store(out)
    stored = store.done_chunks()
    assert set(seen) == stored and not store.complete()
    assert store.manifest()["status"] == "interrupted"
    res = generate(spec, out, LocalPoolExecutor(2), resume=True, progress=False)
    assert res.skipped_chunks == 3 and res.computed_chunks == 20 - 3  # nothing stored is computed again
    df, m = load_dataset(out)
    assert df["point"].is_unique and len(df) == 160
    _same_values(df, reference)  # bit for bit those of the uninterrupted in-process run
    assert [r["status"] for r in m["runs"]] == ["interrupted", "complete"]


def test_ctrl_c_on_the_cli_then_resume(tmp_path, reference):
    spec = tmp_path / "s.toml"
    spec.write_text('[dataset]\nname = "resume"\nevaluator = "bearing.reynolds"\nn_points = 160\nseed = 11\n'
                    'chunk_size = 8\n[settings.grid]\nn_circ = 48\nn_axial = 8\n'
                    '[variables.ld]\nlow = 0.25\nhigh = 2.0\nscale = "log"\n'
                    '[variables.eccentricity]\nlow = 0.02\nhigh = 0.95\nscale = "logit"\n'
                    '[variables.cavitation]\nlevels = ["reynolds", "gumbel"]\n')
    out = tmp_path / "d"
    cmd = [sys.executable, "-m", "webgear", "dataset", "generate", str(spec), "--out", str(out), "--workers", "2",
           "--json"]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, preexec_fn=default_sigint)
    deadline = time.monotonic() + 60
    while len(Store(out).done_chunks()) < 2 and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err.decode()
    assert b"interrupted" in err
    n_before = len(Store(out).done_chunks())
    assert 2 <= n_before < 20
    done = subprocess.run(cmd + ["--resume"], env=env, capture_output=True, timeout=120)
    assert done.returncode == 0, done.stderr.decode()
    df, _ = load_dataset(out)
    _same_values(df, reference)

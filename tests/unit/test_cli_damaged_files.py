"""Files and folders the tool wrote, then damaged, and folders of the wrong kind: every command
that reads one back refuses it in one line naming the file (exit 2, no traceback), and says how
to recover. One test per kind of damage, run over every entry point that reads that kind of file."""

import json
from pathlib import Path

import pytest

from webgear.physics.datagen import DatasetSpec, InProcessExecutor, generate
from webgear.physics.errors import InputError

from response_helpers import run_cli

SPEC = {"dataset": {"name": "t", "evaluator": "bearing.ocvirk", "n_points": 40, "seed": 3, "chunk_size": 16},
        "variables": {"ld": {"low": 0.25, "high": 2.0, "scale": "log"},
                      "eccentricity": {"low": 0.02, "high": 0.95, "scale": "logit"},
                      "cavitation": {"levels": ["reynolds", "gumbel"]}}}

# every command that reads a dataset folder, as (name, argv of the folder, a scratch folder)
DATASET_READERS = {
    "dataset info": lambda d, tmp: ["dataset", "info", d],
    "dataset harmonic": lambda d, tmp: ["dataset", "harmonic", d, "--workers", "1", "--json"],
    "train bearing": lambda d, tmp: ["train", "bearing", "--data", d, "--out", str(tmp / "m.pt"), "--json"],
    "train response": lambda d, tmp: ["train", "response", "--data", d, "--out", str(tmp / "m.pt"), "--json"],
    "dataset generate --resume": lambda d, tmp: ["dataset", "generate", _spec_file(tmp), "--out", d, "--resume",
                                                 "--in-process", "--json"],
}
# every command that reads a campaign run folder
RUN_READERS = {
    "campaign status": lambda d, tmp: ["campaign", "status", d],
    "campaign worker": lambda d, tmp: ["campaign", "worker", d, "--json"],
    "report campaign": lambda d, tmp: ["report", "campaign", d, "--out", str(tmp / "r.html")],
    "campaign run --resume": lambda d, tmp: ["campaign", "run", "located", "--quick", "--out", d, "--resume",
                                             "--json"],
}
READERS = {**DATASET_READERS, **RUN_READERS}


def _spec_file(tmp: Path) -> str:
    f = tmp / "spec.toml"
    f.write_text(_toml(SPEC))
    return str(f)


def refused(capsys, argv, *words):
    """``argv`` exits 2 with one-line errors holding every word (a traceback would raise here)."""
    code, out, err = run_cli(capsys, argv)
    assert code == 2, (argv, out, err)
    assert "Traceback" not in err and "webgear: error:" in err, err
    for w in words:
        assert w in err, (w, err)
    return err


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    """A complete 40-point dataset folder (the analytic short bearing: milliseconds)."""
    out = tmp_path_factory.mktemp("ds") / "d"
    generate(DatasetSpec.from_dict(SPEC), out, InProcessExecutor(), progress=False)
    return out


def _copy(src: Path, dst: Path) -> Path:
    import shutil
    shutil.copytree(src, dst)
    return dst


DAMAGED_JSON = {
    "not UTF-8": b'{"format": "webgear-dataset/1", "name": "\xff\xfe"}',
    "malformed": b'{"format": "webgear-dataset/1", name: t}',
    "truncated": b'{"format": "webgear-dataset/1", "name": "t", "col',
    "not an object": b'["webgear-dataset/1"]',
}


@pytest.mark.parametrize("damage", list(DAMAGED_JSON))
@pytest.mark.parametrize("command", list(READERS))
def test_a_damaged_manifest_is_named_by_every_reader(capsys, tmp_path, command, damage):
    d = tmp_path / "folder"
    d.mkdir()
    (d / "manifest.json").write_bytes(DAMAGED_JSON[damage])
    refused(capsys, READERS[command](str(d), tmp_path), "manifest.json", "is damaged")


@pytest.mark.parametrize("command", list(DATASET_READERS))
def test_a_truncated_data_parquet_is_named_by_every_dataset_reader(capsys, tmp_path, dataset, command):
    d = _copy(dataset, tmp_path / "d")
    data = (d / "data.parquet").read_bytes()
    (d / "data.parquet").write_bytes(data[: len(data) // 2])
    refused(capsys, DATASET_READERS[command](str(d), tmp_path), "data.parquet", "is damaged", "--resume")


@pytest.mark.parametrize("command", list(DATASET_READERS))
def test_a_data_parquet_that_does_not_match_its_manifest_is_named(capsys, tmp_path, dataset, command):
    import pandas as pd
    d = _copy(dataset, tmp_path / "d")
    pd.read_parquet(d / "data.parquet").head(10).to_parquet(d / "data.parquet")
    refused(capsys, DATASET_READERS[command](str(d), tmp_path), "data.parquet", "holds 10 rows, the manifest 40")


@pytest.mark.parametrize("command", ["dataset info", "dataset generate --resume"])
def test_a_truncated_part_of_an_unfinished_dataset_is_named(capsys, tmp_path, command):
    spec = DatasetSpec.from_dict(SPEC)

    def stop(res):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        generate(spec, tmp_path / "d", InProcessExecutor(), progress=False, on_chunk=stop)
    part = next((tmp_path / "d" / "parts").glob("chunk-*.parquet"))
    part.write_bytes(part.read_bytes()[:100])
    (tmp_path / "spec.toml").write_text(_toml(SPEC))
    argv = (["dataset", "info", str(tmp_path / "d")] if command == "dataset info" else
            ["dataset", "generate", str(tmp_path / "spec.toml"), "--out", str(tmp_path / "d"), "--resume",
             "--in-process", "--json"])
    refused(capsys, argv, part.name, "is damaged", "--resume")


def _toml(d: dict) -> str:
    from webgear.physics.tomlio import dumps
    return dumps(d)


def test_a_complete_dataset_without_its_data_says_damaged_and_resume_makes_it_again(capsys, tmp_path, dataset):
    d = _copy(dataset, tmp_path / "d")
    (d / "data.parquet").unlink()
    code, out, err = run_cli(capsys, ["dataset", "info", str(d)])
    assert code == 0 and "damaged" in out and "data.parquet is missing" in out and "0 of 40" in out, out
    res = generate(DatasetSpec.from_dict(SPEC), d, InProcessExecutor(), resume=True, progress=False)
    assert res.computed_chunks == 3 and (d / "data.parquet").is_file()
    code, out, _ = run_cli(capsys, ["dataset", "info", str(d)])
    assert "complete, 40 of 40 points stored" in out


@pytest.mark.parametrize("command", list(READERS))
def test_a_missing_folder_is_said_not_to_exist(capsys, tmp_path, command):
    words = ("nothing to resume", "does not exist") if command.endswith("--resume") else ("does not exist",)
    refused(capsys, READERS[command](str(tmp_path / "nowhere"), tmp_path), *words)
    assert not (tmp_path / "nowhere").exists()


@pytest.mark.parametrize("command", list(RUN_READERS))
def test_a_dataset_folder_is_not_a_campaign_run(capsys, tmp_path, dataset, command):
    refused(capsys, RUN_READERS[command](str(dataset), tmp_path), "is a dataset folder, not a campaign run folder")


@pytest.mark.parametrize("command", list(DATASET_READERS))
def test_a_campaign_run_is_not_a_dataset_folder(capsys, tmp_path, command):
    d = tmp_path / "run"
    d.mkdir()
    (d / "manifest.json").write_text(json.dumps({"format": "webgear-campaign/1", "stages": {}, "runs": []}))
    refused(capsys, DATASET_READERS[command](str(d), tmp_path), "is a campaign run folder, not a dataset folder",
            "campaign status")


MODEL_READERS = {
    "predict": lambda m: ["predict", "--model", m, "--design", "located"],
    "bearing coefficients": lambda m: ["bearing", "coefficients", "--ld", "1", "--eccentricity", "0.5", "--model", m],
    "simulate --bearing-model": lambda m: ["simulate", "--bearing-model", m],
}


@pytest.mark.parametrize("command", list(MODEL_READERS))
def test_a_truncated_model_file_is_named(capsys, tmp_path, command):
    from webgear.surrogates.response_io import bundled_response
    m = tmp_path / "m.pt"
    bundled_response().save(tmp_path / "whole.pt")
    m.write_bytes((tmp_path / "whole.pt").read_bytes()[:4000])
    refused(capsys, MODEL_READERS[command](str(m)), "m.pt", "is not a webgear model file")


def test_the_python_readers_raise_input_errors(tmp_path, dataset):
    """The same refusals from the Python functions behind the commands."""
    import webgear
    from webgear.physics.datagen import load_dataset
    d = _copy(dataset, tmp_path / "d")
    (d / "manifest.json").write_bytes(DAMAGED_JSON["truncated"])
    with pytest.raises(InputError, match="manifest.json.*is damaged: truncated JSON"):
        load_dataset(d)
    with pytest.raises(InputError, match="is a dataset folder, not a campaign run folder"):
        webgear.campaign_status(dataset)


def test_a_damaged_sweep_checkpoint_chunk_is_computed_again_not_trusted(tmp_path):
    import numpy as np

    from webgear.physics.dynamics.integrate import _PARTS, _load_chunk, _save_chunk
    from webgear.physics.dynamics.kernel import NRES
    parts = tuple(np.arange(2.0 * NRES).reshape(2, NRES) + k for k in range(len(_PARTS)))
    f = _save_chunk(tmp_path / "chunk-x.npz", parts) and tmp_path / "chunk-x.npz"
    assert all(np.array_equal(a, b) for a, b in zip(_load_chunk(f), parts))
    old = tmp_path / "chunk-old.npz"         # an older kernel's record (fewer result entries): computed again
    _save_chunk(old, tuple(p[:, :6] for p in parts))
    assert _load_chunk(old) is None
    f.write_bytes(f.read_bytes()[: f.stat().st_size // 2])
    assert _load_chunk(f) is None           # truncated: computed again
    f.write_bytes(b"\xff" * 64)
    assert _load_chunk(f) is None           # not a checkpoint at all


@pytest.mark.parametrize("damage", ["not UTF-8", "a cut row"])
def test_a_damaged_paper_demo_csv_is_named(tmp_path, damage):
    from webgear.reports.paper_data import read_csv
    f = tmp_path / "speed.csv"
    f.write_bytes(b"speed_rpm,imbalance\n1000,0.1\n2000,\xff\n" if damage == "not UTF-8" else
                  b"speed_rpm,imbalance\n1000,0.1\n2000\n")
    with pytest.raises(InputError, match="speed.csv.*is damaged.*report paper"):
        read_csv(f)

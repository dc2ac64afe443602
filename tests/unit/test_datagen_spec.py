"""Dataset specs: every mistake reported before any work is done."""

import copy
import json

import pytest

from webgear.physics.datagen import DatasetSpec, load_spec
from webgear.physics.errors import InputError
from webgear.cli.main import main

GOOD = {"dataset": {"name": "t", "evaluator": "bearing.ocvirk", "n_points": 32, "seed": 1, "chunk_size": 8},
        "variables": {"ld": {"low": 0.25, "high": 2.0, "scale": "log"},
                      "eccentricity": {"low": 0.02, "high": 0.95, "scale": "logit"},
                      "cavitation": {"levels": ["reynolds", "gumbel"]}}}


def _with(path, value):
    d = copy.deepcopy(GOOD)
    node = d
    *parents, leaf = path.split(".")
    for p in parents:
        node = node.setdefault(p, {})
    if value is None:
        del node[leaf]
    else:
        node[leaf] = value
    return d


def test_good_spec_loads_and_its_digest_is_stable():
    a, b = DatasetSpec.from_dict(GOOD), DatasetSpec.from_dict(copy.deepcopy(GOOD))
    assert a.digest() == b.digest()
    assert a.digest() != DatasetSpec.from_dict(_with("dataset.seed", 2)).digest()


@pytest.mark.parametrize("path, value, field, text", [
    ("variables.width", {"low": 0.1, "high": 0.2}, "variables.width", "not an input of evaluator"),
    ("variables.eccentricty", {"low": 0.1, "high": 0.2}, "variables.eccentricty", "did you mean 'eccentricity'"),
    ("variables.ld", {"low": 1.0, "high": 1.0}, "variables.ld.high", "empty range"),
    ("variables.ld", {"low": 2.0, "high": 0.25}, "variables.ld.low", "bounds reversed"),
    ("variables.eccentricity", None, "variables.eccentricity", "must be declared"),
    ("variables.eccentricity", {"low": 0.5, "high": 1.2}, "variables.eccentricity", "must lie within"),
    ("variables.cavitation", {"levels": ["reynolds", "swift"]}, "variables.cavitation.levels", "must be among"),
    ("variables.cavitation", {"low": 0.1, "high": 0.2}, "variables.cavitation.kind", "categorical"),
    ("dataset.evaluator", "bearing.magic", "dataset.evaluator", "not a known evaluator"),
    ("dataset.n_points", 0, "dataset.n_points", ">= 1"),
    ("dataset.n_points", 2.5, "dataset.n_points", "integer"),
    ("dataset.seed", None, "dataset.seed", "required"),
    ("dataset.sampler", "halton", "dataset.sampler", "must be one of"),
    ("dataset.chunksize", 8, "dataset.chunksize", "did you mean 'chunk_size'"),
    ("settings.grid_size", 10, "evaluator.settings.grid_size", "not a setting"),
    ("varables", {}, "varables", "did you mean 'variables'"),
])
def test_bad_specs_name_the_field(path, value, field, text):
    with pytest.raises(InputError) as err:
        DatasetSpec.from_dict(_with(path, value))
    assert any(p.field == field and text in str(p) for p in err.value.problems), str(err.value)


def test_several_mistakes_are_reported_together():
    d = _with("variables.ld", {"low": 2.0, "high": 0.25})
    d["dataset"]["n_points"] = -3
    with pytest.raises(InputError) as err:
        DatasetSpec.from_dict(d)
    assert {"variables.ld.low", "dataset.n_points"} <= {p.field for p in err.value.problems}


def test_cli_rejects_a_bad_spec_before_any_work(tmp_path, capsys):
    spec = tmp_path / "bad.toml"
    spec.write_text('[dataset]\nname = "t"\nevaluator = "bearing.ocvirk"\nn_points = 8\nseed = 0\n'
                    '[variables.ld]\nlow = 2.0\nhigh = 0.5\n[variables.eccentricity]\nlow = 0.1\nhigh = 0.5\n'
                    '[variables.cavitation]\nlevels = ["reynolds"]\n[variables.speed_rpm]\nlow = 1.0\nhigh = 2.0\n')
    out = tmp_path / "out"
    assert main(["dataset", "generate", str(spec), "--out", str(out), "--in-process"]) == 2
    err = capsys.readouterr().err
    assert "variables.ld.low = 2.0: must be < high = 0.5 (bounds reversed)" in err
    assert "variables.speed_rpm" in err and "not an input of evaluator 'bearing.ocvirk'" in err
    assert not out.exists()


def test_shipped_specs_are_valid():
    from pathlib import Path
    root = Path(__file__).resolve().parents[2] / "datasets" / "specs"
    specs = sorted(root.glob("*.toml"))
    assert specs
    for p in specs:
        s = load_spec(p)
        assert s.n_points >= 1
        json.dumps(s.to_dict())

"""Classes: dataset sizes that cannot fit, and names that would become paths outside their
folder. Both are refused by ``dataset check`` and ``dataset generate`` before any work."""

import math
import re
from pathlib import Path

import pytest

from webgear.physics.datagen.spec import load_spec, memory_bytes, name_problems, size_problems
from webgear.cli.main import main

SPEC = Path("datasets/specs/bearing_ocvirk_demo.toml")


def _spec(tmp_path, **dataset):
    text = SPEC.read_text(encoding="utf-8")
    for k, v in dataset.items():
        lines = [(f"{k} = {v}" if line.startswith(f"{k} =") else line) for line in text.splitlines()]
        text = "\n".join(lines) + "\n"
    path = tmp_path / "spec.toml"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize("cmd", [["dataset", "check"], ["dataset", "generate", "--in-process"]])
def test_1e13_points_refused_with_the_memory_needed(capsys, tmp_path, cmd):
    path = _spec(tmp_path, n_points=10**13, sampler='"lhs"')
    assert main(cmd + [str(path)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert "dataset.n_points = 10000000000000" in err and re.search("[TP]iB of memory", err) and "this machine has" in err
    assert not (tmp_path / "datasets").exists()


def test_memory_estimate_by_hand(tmp_path):
    """Ocvirk demo: 2 continuous inputs, 1 categorical (2 strata), 10 outputs. Per point when the
    parts are joined: 2 x (8 B x (2 + 10 + 2 numeric) + 64 B x (1 + 2 strings)) = 608 B; sampling
    (Sobol', each stratum rounded up to 2^k): 2 x 8 B x 2 x drawn points."""
    spec = load_spec(_spec(tmp_path, n_points=1000))
    ev = spec.build_evaluator()
    assert len(ev.outputs) == 10
    drawn = 2 * 2 ** math.ceil(math.log2(500))  # 2 strata of 500 points -> 2 x 512
    assert memory_bytes(spec, ev) == 1000 * 608 + 2 * 8 * 2 * drawn
    assert size_problems(spec, ev, total=640_000) and not size_problems(spec, ev, total=641_000)  # 640 768 B


def test_sobol_limit(tmp_path):
    """scipy's Sobol' engine has 30 bits: at most 2^30 points per stratum (2 strata here)."""
    from webgear.physics.errors import InputError
    with pytest.raises(InputError, match="must be <= 2147483648 with sampler 'sobol'"):
        load_spec(_spec(tmp_path, n_points=2**32))


@pytest.mark.parametrize("name", ["../../x", "/tmp/abs", "a/b", "a\\b", "..", ".", ".hidden", "", "x" * 101,
                                  "name with space"])
def test_names_that_escape_are_refused(capsys, tmp_path, name):
    path = _spec(tmp_path, name=f'"{name}"' if "\\" not in name else "'" + name + "'")
    assert main(["dataset", "check", str(path)]) == 2
    err = capsys.readouterr().err
    assert "dataset.name" in err and "plain folder name" in err and "Traceback" not in err
    assert main(["dataset", "generate", "--in-process", str(path)]) == 2
    capsys.readouterr()
    assert not (tmp_path / "x").exists() and not Path("/tmp/abs").exists()


@pytest.mark.parametrize("name", ["bearing_reynolds", "run-2.v1", "A1"])
def test_plain_names_pass(name):
    assert name_problems(name) == []


def test_default_out_is_contained(monkeypatch, tmp_path):
    from webgear.physics.errors import InputError
    from webgear.cli.dataset import default_out
    monkeypatch.chdir(tmp_path)
    assert default_out("ok") == Path("datasets/out/ok")
    with pytest.raises(InputError):
        default_out("../escape")

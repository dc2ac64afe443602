"""Sizes and counts bounded by what a run costs, refused before any work with the limit and why;
models that missed their training targets used with a warning; --allow-mismatch's warning."""

import json
import time
from pathlib import Path

import numpy as np
import pytest

import webgear
from webgear.cli.main import main
from webgear.physics.errors import InputError

CAMPAIGN = Path("webgear/optimize/campaigns/located.toml")

SIZES = [  # (argv, flag, the limit as the message writes it)
    (["mesh", "--positions", "10000000"], "--positions", "[8, 8192]"),
    (["mesh", "--positions", "100000"], "--positions", "[8, 8192]"),
    (["mesh", "--harmonics", "100000"], "--harmonics", "[1, 1000]"),
    (["mesh", "--load-N", "1e15"], "--load-N", "<= 46967.6"),
    (["bearing", "thrust", "--hdot-m-per-s", "1e6"], "--hdot-m-per-s", "[-2.762, 0.003893]"),
    (["bearing", "thrust", "--hdot-m-per-s", "-1e6"], "--hdot-m-per-s", "[-2.762, 0.003893]"),
    (["bearing", "sweep", "--points", "100000"], "--points", "<= 10000"),
    (["sweep", "--param", "speed_rpm", "--from", "1000", "--to", "2000", "--points", "100000"], "--points", "<= 4096"),
    (["simulate", "--steps", "100000"], "--steps", "<= 8192"),
    (["bearing", "solve", "--load-N", "2000", "--speed-rpm", "1e300"], "--speed-rpm", "<= 253412"),
    (["bearing", "sweep", "--speed-max-rpm", "1e300"], "--speed-max-rpm", "<= 253412"),
    (["sweep", "--param", "speed_rpm", "--from", "1000", "--to", "2000", "--steps", "100000"], "--steps", "<= 8192"),
    (["train", "bearing", "--data", "nowhere", "--out", "m.pt", "--members", "1000"], "--members", "[1, 64]"),
    (["train", "bearing", "--data", "nowhere", "--out", "m.pt", "--epochs", "1000000000"], "--epochs", "[1, 100000]"),
    (["train", "response", "--data", "nowhere", "--out", "m.pt", "--members", "1000"], "--members", "[1, 64]"),
    (["train", "response", "--data", "nowhere", "--out", "m.pt", "--cls-hidden", "-3"], "--cls-hidden", "[1, 4096]"),
]


@pytest.mark.parametrize("argv,flag,limit", SIZES, ids=[" ".join(a[:2]) + " " + f for a, f, _ in SIZES])
def test_sizes_are_refused_before_any_work(capsys, tmp_path, monkeypatch, argv, flag, limit):
    monkeypatch.chdir(tmp_path)  # nothing may be written, here or anywhere
    t = time.perf_counter()
    assert main(argv) == 2
    elapsed = time.perf_counter() - t
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Traceback" not in err[0], err
    assert f"{flag} = " in err[0] and limit in err[0] and "(" in err[0], err[0]  # the limit and why
    assert elapsed < 30  # before the work (1e7 positions would take hours and 24 GB)
    assert not any(tmp_path.iterdir())


def _mesh(**kw):
    from webgear.physics.mesh.stiffness import mesh_excitation
    return lambda d: mesh_excitation(d, **kw)


@pytest.mark.parametrize("call,field", [
    (lambda d: webgear.ModelOptions(mesh_positions=10**7), "options.mesh_positions"),
    (lambda d: webgear.ModelOptions(n_harmonics=10**5), "options.n_harmonics"),
    (lambda d: webgear.build_model(d, options=webgear.ModelOptions(mesh_load_N=1e15)), "load_N"),
    (_mesh(positions=10**7), "positions"), (_mesh(n_harmonics=10**5), "n_harmonics"), (_mesh(load_N=1e15), "load_N"),
    (lambda d: webgear.SolverSettings(steps_per_mesh=10**6), "settings.steps_per_mesh"),
    (lambda d: webgear.SolverSettings(max_transient_periods=10**9), "settings.max_transient_periods"),
    (lambda d: webgear.SolverSettings(window_periods=10**9), "settings.window_periods"),
    (lambda d: webgear.SolverSettings(lyapunov_periods=10**9), "settings.lyapunov_periods"),
], ids=["options.positions", "options.harmonics", "options.load", "mesh.positions", "mesh.harmonics", "mesh.load",
        "steps", "transient", "window", "lyapunov"])
def test_sizes_from_python(call, field):
    with pytest.raises(InputError) as ex:
        call(webgear.load_design("reference"))
    p = ex.value.problems[0]
    assert p.field == field and "must be" in p.allowed and "(" in p.allowed  # the limit and why


@pytest.mark.parametrize("key", ["trials", "dataset_points", "top_k", "refine_points"])
def test_campaign_budget_counts_are_bounded_when_the_file_is_read(tmp_path, capsys, key):
    text = CAMPAIGN.read_text(encoding="utf-8")
    lines = [f"{key} = 100000000000" if line.split("=")[0].strip() == key and not line.startswith(" ") else line
             for line in text.splitlines()]
    path = tmp_path / "c.toml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    with pytest.raises(InputError, match=rf"budget\.{key} = 100000000000: must be <= [\d,]+ \(") as ex:
        webgear.load_campaign(path)
    assert all("100000000000" in str(p.value) for p in ex.value.problems)
    assert main(["campaign", "run", str(path), "--out", str(tmp_path / "run")]) == 2
    assert f"budget.{key} = 100000000000" in capsys.readouterr().err
    assert not (tmp_path / "run").exists()


def test_thrust_range_by_hand(ref):
    """The range's ends give a mean film pressure of -1 bar and +100 MPa: W = W_s - B hdot over
    the plate area pi (R2^2 - R1^2)."""
    from webgear.physics.bearing.thrust import hdot_range, squeeze_film_force
    p, mu = ref.bearing.thrust, ref.bearing.journal.viscosity_Pa_s
    area = np.pi * (p.outer_radius_m ** 2 - p.inner_radius_m ** 2)
    lo, hi = hdot_range(p, mu, p.film_m)
    assert squeeze_film_force(p, mu, p.film_m, hi) / area == pytest.approx(-1e5, rel=1e-9)
    assert squeeze_film_force(p, mu, p.film_m, lo) / area == pytest.approx(1e8, rel=1e-9)


def test_sweep_points_1_with_two_ends_is_refused(capsys):
    assert main(["sweep", "--param", "speed_rpm", "--from", "1000", "--to", "2000", "--points", "1"]) == 2
    assert "--points = 1: must be >= 2 for --from 1000 --to 2000" in capsys.readouterr().err


def test_predict_warns_of_missed_targets(capsys):
    """The shipped fast tier's training record says which targets it missed: predict names them."""
    from webgear.surrogates.response_io import bundled_response, missed_targets
    missed = missed_targets(bundled_response())
    assert missed  # the record of the shipped model (webgear/surrogates/data/response_located.pt)
    assert main(["predict", "--model", "bundled", "--design", "located", "--json"]) == 0
    out, err = capsys.readouterr()
    assert json.loads(out)["source"] == "surrogate"
    warning = [line for line in err.splitlines() if line.startswith("webgear: warning: model bundled")]
    assert len(warning) == 1 and all(m in warning[0] for m in missed)


def test_missed_targets_of_a_record():
    from types import SimpleNamespace

    from webgear.surrogates.response_io import missed_targets, missed_targets_line
    m = SimpleNamespace(quality_={"meets": {"a_p95": True, "b_p95": False, "c_p95": False}})
    assert missed_targets(m) == ["b_p95", "c_p95"]
    assert "b_p95, c_p95" in missed_targets_line(m, "x.pt")
    assert missed_targets_line(SimpleNamespace(quality_={"meets": {"a": True}}), "x.pt") is None
    assert missed_targets(SimpleNamespace()) == []


@pytest.fixture(scope="module")
def mismatched(tmp_path_factory):
    """The shipped fast tier with another physics fingerprint."""
    from importlib import resources

    from webgear.surrogates.checkpoint import write_blob
    from webgear.surrogates.response_io import FORMAT, read_response_meta
    meta, state = read_response_meta(resources.files("webgear.surrogates") / "data" / "response_located.pt")
    meta["physics_fingerprint"] = "0000000000000000"
    path = tmp_path_factory.mktemp("model") / "other.pt"
    write_blob(path, FORMAT, meta, state)
    return path


def test_allow_mismatch_loads_with_one_warning_line(capsys, mismatched):
    assert main(["predict", "--model", str(mismatched), "--design", "located"]) == 2
    err = capsys.readouterr().err
    assert "made by other physics (--allow-mismatch loads it anyway" in err
    assert main(["predict", "--model", str(mismatched), "--design", "located", "--allow-mismatch", "--json"]) == 0
    out, err = capsys.readouterr()
    assert json.loads(out)["feasible"] is True
    lines = err.strip().splitlines()
    assert any(line.startswith("webgear: warning: model") and "physics_fingerprint = '0000000000000000'" in line
               for line in lines)
    assert all(line.startswith("webgear: warning: ") for line in lines)  # no Python warning format


@pytest.fixture(scope="module")
def bearing_data(tmp_path_factory):
    from webgear.physics.datagen import DatasetSpec, InProcessExecutor, generate
    root = tmp_path_factory.mktemp("bearing")
    spec = DatasetSpec.from_dict({"dataset": {"name": "ocvirk", "evaluator": "bearing.ocvirk", "n_points": 64,
                                              "seed": 1, "chunk_size": 64},
                                  "variables": {"ld": {"low": 0.25, "high": 2.0, "scale": "log"},
                                                "eccentricity": {"low": 0.02, "high": 0.95, "scale": "logit"},
                                                "cavitation": {"levels": ["reynolds", "gumbel"]}}})
    generate(spec, root / "train", InProcessExecutor(), progress=False)
    (root / "empty").mkdir()
    (root / "file.txt").write_text("not a dataset\n", encoding="utf-8")
    return root


@pytest.mark.parametrize("wrong", ["missing", "empty", "file.txt"])
def test_train_bearing_checks_the_test_set_before_training(bearing_data, tmp_path, capsys, monkeypatch, wrong):
    import webgear.surrogates.train as train

    def no_training(*a, **k):
        raise AssertionError("training started before --test was checked")
    monkeypatch.setattr(train, "train_bearing", no_training)
    out = tmp_path / "m.pt"
    argv = ["train", "bearing", "--data", str(bearing_data / "train"), "--test", str(bearing_data / wrong),
            "--out", str(out), "--epochs", "2"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("webgear: error: --test = "), err
    assert not out.exists()


def test_a_bearing_model_that_missed_its_targets_warns_where_it_is_used(bearing_data, tmp_path, capsys):
    """A two-epoch model misses the targets; train bearing keeps that in the file, and every use
    of the file says so in one warning line."""
    out = tmp_path / "weak.pt"
    assert main(["train", "bearing", "--data", str(bearing_data / "train"), "--out", str(out), "--members", "1",
                 "--epochs", "2", "--hidden", "4", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    missed = [k for k, e in report["errors"].items() if not e["meets_target"]]
    assert missed and report["train"]["missed_targets"] == missed
    assert main(["bearing", "coefficients", "--ld", "0.5", "--eccentricity", "0.5", "--model", str(out)]) == 0
    warning = [line for line in capsys.readouterr().err.splitlines() if line.startswith("webgear: warning:")]
    assert len(warning) == 1 and f"model {out} did not meet its accuracy targets" in warning[0]
    assert all(k in warning[0] for k in missed)

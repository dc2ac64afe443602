"""Classes: no option silently ignored (contradictory or out-of-range options are refused before
any work), messages name the real flag, training hyper-parameters are checked like design
values, `sweep --param` suggests the nearest name and handles integer parameters, designs are
found by file or shipped name, `--set` adds optional sections, `design init` names the design."""

import json

import pytest

from webgear.physics.design import reference_design, shipped_designs
from webgear.cli.main import main

SPEC = "datasets/specs/bearing_ocvirk_demo.toml"


def _refused(capsys, argv, *expect):
    assert main([str(a) for a in argv]) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert "Traceback" not in err
    if len(lines) > 1:  # several problems: a count, then exactly one line per problem
        assert lines[0] == f"webgear: error: {len(lines) - 1} problems", err
        lines = [" ".join(lines)]
    for e in expect:
        assert e in lines[0], err
    return lines[0]


@pytest.mark.parametrize("argv,expect", [
    # simulate
    (["simulate", "--steps", "0"], ["--steps = 0", "integer >= 8"]),
    (["simulate", "--steps", "-3"], ["--steps = -3"]),
    (["simulate", "--series"], ["--series", "only with --json"]),
    (["simulate", "--bearing", "short", "--bearing-model", "m.pt"], ["--bearing-model", "contradicts --bearing"]),
    (["simulate", "--seed", "3"], ["--seed", "--ics > 1"]),
    (["simulate", "--ics", "0"], ["--ics = 0"]),
    (["simulate", "--ics", "99"], ["--ics = 99"]),
    (["simulate", "--pinion-axial", "-1"], ["--pinion-axial = -1.0", "> 0"]),
    (["simulate", "--pinion-axial", "1e9", "--set", "bearing.pinion_axial.stiffness_N_per_m=1e8"],
     ["--pinion-axial", "contradicts --set"]),
    (["simulate", "--speed-rpm", "5000", "--set", "operating.speed_rpm=6000"], ["--speed-rpm", "contradicts --set"]),
    (["simulate", "--speed-rpm", "-5"], ["--speed-rpm", "operating.speed_rpm = -5.0", "must be > 0"]),
    # sweep
    (["sweep", "--param", "speed_rpm", "--values", "1000", "--from", "1", "--to", "2"],
     ["--from", "contradicts --values"]),
    (["sweep", "--param", "speed_rpm", "--values", "1000", "--points", "5"], ["--points", "contradicts --values"]),
    (["sweep", "--param", "speed_rpm", "--values", "1000", "--log"], ["--log", "contradicts --values"]),
    (["sweep", "--param", "ring_material", "--from", "1", "--to", "2"], ["--from", "categorical"]),
    (["sweep", "--param", "speed_rpm", "--from", "1000", "--to", "1000", "--points", "3"], ["--points = 3"]),
    (["sweep", "--param", "speed_rpm", "--from", "1000", "--to", "2000", "--points", "0"], ["--points = 0"]),
    (["sweep", "--param", "speed_rpm", "--from", "0", "--to", "2000", "--log"], ["--from/--to", "--log"]),
    (["sweep", "--param", "speed_rpm", "--values", "1", "--mesh", "constant", "--shared-mesh"],
     ["--shared-mesh", "--mesh ltca"]),
    (["sweep", "--param", "speed_rpm", "--values", "1,,2"], ["--values", "empty"]),
    (["sweep", "--param", "speed_rmp", "--values", "1"], ["--param = 'speed_rmp'", "did you mean 'speed_rpm'?"]),
    (["sweep", "--param", "gear_pair.helix_angel_deg", "--values", "20"],
     ["--param", "did you mean 'gear_pair.helix_angle_deg'?"]),
    (["sweep", "--param", "gear_pair.teeth_pinion", "--from", "20", "--to", "30", "--points", "4"],
     ["--points = 4", "integer", "--points 11 gives every integer"]),
    # dataset
    (["dataset", "generate", SPEC, "--resume", "--force"], ["--resume", "contradicts --force"]),
    (["dataset", "generate", SPEC, "--retries", "2"], ["--retries", "--dask-local or --scheduler"]),
    (["dataset", "generate", SPEC, "--workers", "0"], ["--workers = 0"]),
    (["dataset", "generate", SPEC, "--workers", "2", "--in-process"], ["--in-process", "choose one way"]),
    # bearing
    (["bearing", "coefficients", "--ld", "0.5", "--eccentricity", "0.5", "--model", "bundled",
      "--groove-width-deg", "30"], ["--groove-width-deg", "the solver"]),
    (["bearing", "sweep", "--speed-min-rpm", "5000", "--speed-max-rpm", "100"], ["--speed-max-rpm", "must exceed"]),
    (["bearing", "sweep", "--eccentricities", "1.5"], ["--eccentricities = 1.5"]),
    (["bearing", "solve", "--load-N", "nan"], ["--load-N = nan"]),
    (["bearing", "thrust", "--film-m", "0"], ["--film-m = 0.0"]),
    # mesh
    (["mesh", "--positions", "0"], ["--positions = 0"]),
    (["mesh", "--harmonics", "0"], ["--harmonics = 0"]),
    (["mesh", "--slices", "0"], ["--slices = 0"]),
    # design
    (["design", "show", "reference", "--design", "other.toml"], ["--design", "contradicts the positional"]),
    (["design", "show", "--design", "refrence"], ["--design = 'refrence'", "did you mean 'reference'?"]),
    (["design", "show", "--set", "ring.material=steel", "--set", "ring.material=rigid"], ["--set", "second time"]),
])
def test_refused(capsys, argv, expect):
    _refused(capsys, argv, *expect)


@pytest.mark.parametrize("flag,value,expect", [
    ("--lr", "0", "--lr = 0.0"), ("--lr", "nan", "--lr = nan"), ("--lr", "5", "(0, 1]"),
    ("--members", "0", "--members = 0"), ("--epochs", "-1", "--epochs = -1"), ("--batch-size", "0", "--batch-size"),
    ("--patience", "0", "--patience = 0"), ("--hidden", "64,0", "--hidden"), ("--hidden", "a,b", "--hidden"),
    ("--seed", "-1", "--seed = -1"), ("--n-train", "1", "--n-train = 1"),
])
def test_training_hyperparameters(capsys, tmp_path, flag, value, expect):
    """Checked before any data is read (the --data folder does not even exist)."""
    line = _refused(capsys, ["train", "bearing", "--data", tmp_path / "none", "--out", tmp_path / "m.pt",
                             flag, value], expect)
    assert "dataset" not in line


def test_training_problems_from_python():
    from webgear.physics.errors import InputError
    from webgear.surrogates.train import check_hyperparameters, hyperparameter_problems
    assert hyperparameter_problems({"lr": 3e-3, "members": 5, "hidden": (64, 64), "epochs": 10}) == []
    with pytest.raises(InputError, match="lr = -1"):
        check_hyperparameters({"lr": -1.0})
    assert [p.field for p in hyperparameter_problems({"epocs": 5})] == ["epocs"]


def test_learning_curve_with_n_train(capsys, tmp_path):
    _refused(capsys, ["train", "bearing", "--data", tmp_path, "--test", tmp_path, "--learning-curve", "10,20",
                      "--n-train", "5"], "--n-train", "contradicts --learning-curve")


def test_argparse_errors_are_one_line(capsys):
    with pytest.raises(SystemExit) as info:
        main(["simulate", "--steps", "many"])
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--steps" in err[0] and "'many'" in err[0]


def test_integer_parameter_gets_integer_points(monkeypatch, capsys):
    import webgear.cli.simulate as sim
    seen = {}

    def fake_sweep(design, param, values, settings, **kw):
        seen.update(param=param, values=values, kw=kw)
        raise KeyboardInterrupt  # stop before any work; main turns it into exit 130
    monkeypatch.setattr(sim, "sweep", fake_sweep)
    assert main(["sweep", "--param", "gear_pair.teeth_pinion", "--from", "20", "--to", "30", "--points", "6"]) == 130
    assert seen["values"] == [20, 22, 24, 26, 28, 30] and all(type(v) is int for v in seen["values"])


def test_simulate_pinion_axial_and_ics_reach_the_model(monkeypatch):
    import webgear.cli.simulate as sim
    seen = {}

    def fake_sweep(design, param, values, settings, **kw):
        seen.update(design=design, kw=kw)
        raise KeyboardInterrupt
    monkeypatch.setattr(sim, "sweep", fake_sweep)
    assert main(["simulate", "--pinion-axial", "2e8", "--ics", "3", "--seed", "7", "--bearing", "short"]) == 130
    assert seen["design"].bearing.pinion_axial.stiffness_N_per_m == 2e8
    assert seen["kw"]["initial_conditions"] == 3 and seen["kw"]["seed"] == 7


def test_sweep_material_with_pinion_axial_keeps_every_option(monkeypatch, tmp_path):
    """It used to go through material_comparison, which dropped --ics, --seed and --checkpoint."""
    import webgear.cli.simulate as sim
    seen = {}

    def fake_sweep(design, param, values, settings, **kw):
        seen.update(design=design, values=values, kw=kw)
        raise KeyboardInterrupt
    monkeypatch.setattr(sim, "sweep", fake_sweep)
    ck = tmp_path / "ck"
    assert main(["sweep", "--param", "ring_material", "--pinion-axial", "1e9", "--ics", "2", "--seed", "4",
                 "--checkpoint", str(ck)]) == 130
    assert seen["design"].bearing.pinion_axial.stiffness_N_per_m == 1e9
    assert seen["kw"]["initial_conditions"] == 2 and seen["kw"]["seed"] == 4 and seen["kw"]["checkpoint"] == str(ck)


def test_set_adds_an_optional_section(capsys):
    assert reference_design().bearing.pinion_axial is None
    assert main(["design", "show", "--set", "bearing.pinion_axial.stiffness_N_per_m=1e9", "--json"]) == 0
    pa = json.loads(capsys.readouterr().out)["design"]["bearing"]["pinion_axial"]
    assert pa["stiffness_N_per_m"] == 1e9 and pa["damping_ratio"] == 0.02  # the other key takes its default
    _refused(capsys, ["design", "show", "--set", "bearing.nosuch.stiffness_N_per_m=1"], "'nosuch' is not a section")


def test_shipped_designs_by_name(capsys):
    names = shipped_designs()
    assert "reference" in names
    for name in names:  # every shipped file works by name, on --design and the positional form
        assert main(["design", "check", name]) == 0
        capsys.readouterr()
        assert main(["design", "check", "--design", name, "--json"]) == 0
        assert json.loads(capsys.readouterr().out)["file"] == name


def test_shipped_design_names_come_from_the_files(monkeypatch, tmp_path):
    """A new file in webgear/physics/data is a new name, with nothing else to change."""
    import importlib.resources as res

    import webgear.physics.design as pd
    data = tmp_path / "data"
    data.mkdir()
    text = reference_design().updated({"meta.name": "located"}).to_toml()
    (data / "located.toml").write_text(text, encoding="utf-8")
    (data / "reference.toml").write_text(reference_design().to_toml(), encoding="utf-8")

    class Root:
        def __truediv__(self, other):
            return data if other == "data" else None
    monkeypatch.setattr(res, "files", lambda pkg: Root())
    assert pd.shipped_designs() == ["located", "reference"]
    assert pd.load_design("located").meta.name == "located"


def test_design_init_names_the_design(capsys, tmp_path):
    out = tmp_path / "my_gear.toml"
    assert main(["design", "init", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["name"] == "my_gear"
    assert reference_design().__class__.from_toml(out).meta.name == "my_gear"
    other = tmp_path / "b.toml"
    assert main(["design", "init", str(other), "--name", "Gear B"]) == 0
    assert reference_design().__class__.from_toml(other).meta.name == "Gear B"

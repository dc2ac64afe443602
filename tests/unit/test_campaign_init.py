"""``webgear campaign init``: a campaign and a design space for one's own gearbox, and ``campaign check``.

References: the design validator itself (every sampled design built through ``Design.updated``),
the ISO 1328-1:2013 single-pitch tolerance the located design's comments compute by hand (5.86 um
on the 55.17 mm pinion, 4.99 um along the line of action), the models' operating range
(``webgear.physics.limits``) and the campaign checker."""

import json
import time
from pathlib import Path

import numpy as np
import pytest

from webgear.cli.main import main
from webgear.optimize.campaign_init import derive, single_pitch_tolerance_m, space_of
from webgear.optimize.config import DEFAULT_CAMPAIGN, load_campaign
from webgear.physics.datagen.response import design_of
from webgear.physics.datagen.sampling import sample
from webgear.physics.design import load_design, shipped_design
from webgear.physics.space import Continuous

REFERENCE = Path(__file__).resolve().parents[2] / "webgear" / "physics" / "data" / "reference.toml"


def _value(design, dotted):
    node = design
    for part in dotted.split("."):
        node = getattr(node, part)
    return node


@pytest.mark.parametrize("design", ["located", str(REFERENCE)])
def test_init_writes_a_campaign_that_passes_the_check(tmp_path, capsys, design):
    out = tmp_path / "mine" / "my_campaign.toml"
    assert main(["campaign", "init", "--design", design, "--out", str(out), "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    space_file = out.with_name("my_campaign_space.toml")
    assert res["campaign"] == str(out) and res["space"] == str(space_file) and space_file.is_file()
    assert res["buildable"] == res["checked"] == 1024
    # every bound says why, in the JSON and as a comment in the file
    text = space_file.read_text(encoding="utf-8")
    for name, b in res["bounds"].items():
        assert b["why"] and (f"# {b['why']}\n[variables.\"{name}\"]" in text if "low" in b else b["why"] in text)
    assert main(["campaign", "check", str(out)]) == 0
    assert "ok" in capsys.readouterr().out
    spec = load_campaign(out)
    base = load_design(design)
    # the space holds the base design: every variable's value in the base lies inside its range
    space = space_of_file(space_file)
    for var in space.variables:
        if isinstance(var, Continuous) and not var.name.startswith("material."):
            assert var.low <= _value(base, var.name) <= var.high, var.name
    assert spec.objective.bands[0].variable == "gear_pair.errors.timing_error_m"
    assert spec.objective.bands[0].high == pytest.approx(4.99e-6, abs=5e-9)


def space_of_file(path):
    from webgear.physics.space import DesignSpace
    from webgear.physics.tomlio import read_toml
    return DesignSpace.from_dict(read_toml(path)["variables"], str(path))


def test_every_sampled_design_passes_the_design_validator():
    """Independent of the batched feasibility the derivation checks with: 128 Sobol' points of the
    located design's space, each built as a Design (the validator's own fit and range checks)."""
    base = shipped_design("located")
    res = derive(base)
    pts = sample(space_of(res.bounds), 128, seed=3, method="sobol")
    pts.pop("stratum")
    for i in range(128):
        design_of(base, {k: v[i] for k, v in pts.items()})   # raises DesignError for a design that cannot be built
    # the ring's largest corner reaches towards the rim: the upper bounds are not needlessly small
    b = {x.name: x for x in res.bounds}
    outer = (b["ring.min_aperture_m"].high + 2 * b["ring.length_m"].high * np.tan(np.radians(
        b["ring.cone_angle_deg"].high)) + 2 * b["ring.thickness_m"].high)
    assert 0.9 * 0.07003 < outer < 0.07003


def test_the_timing_band_is_the_iso_1328_single_pitch_tolerance():
    located = shipped_design("located")
    # (0.001 d + 0.4 m_n + 5) um = 5.855 um at d = 55.17 mm, m_n = 2 mm; x cos(alpha_t) cos(beta_b) = 4.99 um
    assert single_pitch_tolerance_m(located, 5) == pytest.approx(4.99e-6, abs=5e-9)
    # each class is sqrt(2) coarser
    assert single_pitch_tolerance_m(located, 7) == pytest.approx(2 * single_pitch_tolerance_m(located, 5))
    res = derive(located, iso_class=4)
    b = {x.name: x for x in res.bounds}
    assert res.band_m == pytest.approx(4.99e-6 / np.sqrt(2), abs=5e-9)
    # the space twice the band, and the design's own +5 um inside it
    assert b["gear_pair.errors.timing_error_m"].high == pytest.approx(max(2 * res.band_m, 5e-6), abs=1e-8)


def test_the_envelope_is_25_percent_inside_the_operating_range():
    from webgear.physics import limits
    from webgear.physics.mesh.geometry import helical_geometry
    located = shipped_design("located")
    b = {x.name: x for x in derive(located).bounds}
    assert (b["operating.speed_rpm"].low, b["operating.speed_rpm"].high) == (6000.0, 10000.0)
    assert (b["operating.power_kW"].low, b["operating.power_kW"].high) == (75.0, 125.0)
    # near the unit-load limit (54 N/mm^2 at 100 kW, 8000 rpm): 1600 kW +25 % at 6000 rpm would load the
    # teeth to 1440 N/mm^2; the envelope stops below 1000 N/mm^2 at its slowest speed
    heavy = located.updated({"operating.power_kW": 1600.0})
    res = derive(heavy)
    b = {x.name: x for x in res.bounds}
    g = helical_geometry(heavy.gear_pair)
    corner = heavy.updated({"operating.power_kW": b["operating.power_kW"].high,
                            "operating.speed_rpm": b["operating.speed_rpm"].low})
    assert b["operating.power_kW"].high < 1.25 * 1600.0
    assert limits.unit_load_N_per_mm2(corner, g) <= limits.MAX_UNIT_LOAD_N_PER_MM2
    assert res.feasible == res.checked
    assert any("operating range" in n for n in res.notes)


def test_init_refuses_to_overwrite_without_force(tmp_path, capsys):
    out = tmp_path / "c.toml"
    assert main(["campaign", "init", "--design", "located", "--out", str(out)]) == 0
    out.write_text("# mine\n", encoding="utf-8")
    capsys.readouterr()
    assert main(["campaign", "init", "--design", "located", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "--out" in err and "exists already; pass --force" in err and "Traceback" not in err
    assert out.read_text(encoding="utf-8") == "# mine\n"
    assert main(["campaign", "init", "--design", "located", "--out", str(out), "--force"]) == 0
    assert out.read_text(encoding="utf-8").startswith("# Campaign c ")
    assert main(["campaign", "init", "--design", "located", "--out", str(tmp_path / "c.txt")]) == 2
    assert main(["campaign", "init", "--design", "located", "--out", str(tmp_path / "d.toml"), "--iso-class", "0"]) == 2
    assert not (tmp_path / "d.toml").exists() and not (tmp_path / "d_space.toml").exists()


def test_check_reads_paths_from_the_files_folder_and_exits_2_on_problems(tmp_path, monkeypatch, capsys):
    (tmp_path / "g").mkdir()
    assert main(["campaign", "init", "--design", str(REFERENCE), "--out", str(tmp_path / "g" / "c.toml")]) == 0
    monkeypatch.chdir(tmp_path)
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.chdir(tmp_path / "elsewhere")
    capsys.readouterr()
    assert main(["campaign", "check", "../g/c.toml", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["ok"] and out["base_design"] == str(REFERENCE.resolve()) and out["space"] == str(
        (tmp_path / "g" / "c_space.toml").resolve())
    bad = tmp_path / "g" / "bad.toml"
    bad.write_text(DEFAULT_CAMPAIGN.read_text(encoding="utf-8") + "\n[solver]\nsteps_per_mesh = 2\n", encoding="utf-8")
    assert main(["campaign", "check", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "solver.steps_per_mesh = 2" in err[0]


def test_the_shipped_located_campaign_is_not_an_init_file():
    assert "campaign init" not in DEFAULT_CAMPAIGN.read_text(encoding="utf-8")
    assert load_campaign(DEFAULT_CAMPAIGN).budget.rank_pool == 40


@pytest.mark.slow
def test_a_quick_from_scratch_campaign_runs_from_an_init_file(tmp_path, capsys):
    out = tmp_path / "box" / "box.toml"
    assert main(["campaign", "init", "--design", "located", "--out", str(out)]) == 0
    capsys.readouterr()
    t0 = time.perf_counter()
    code = main(["campaign", "run", str(out), "--quick", "--from-scratch", "--out", str(tmp_path / "run"), "--json"])
    assert code == 0, capsys.readouterr().err
    s = json.loads(capsys.readouterr().out)
    assert s["status"] == "complete"
    m = json.loads((tmp_path / "run" / "data" / "initial" / "manifest.json").read_text())
    assert m["counts"]["points"] == 48 and m["status_counts"].get("infeasible", 0) == 0   # every point buildable
    rec = s["summary"]["recommended"]
    assert rec["objective"]["verified"] <= s["summary"]["baseline"]["objective"]["verified"]
    assert time.perf_counter() - t0 < 600


def test_the_bounds_follow_another_gearbox():
    """A bigger hunting-tooth pair (3 mm module, 29/41 teeth, 30 mm face, 50 mm journals): the bounds
    come from its own rim, roots and shafts, and every sampled design of it can be built."""
    from webgear.physics.mesh.geometry import helical_geometry
    big = shipped_design("located").updated({"gear_pair.normal_module_m": 0.003, "gear_pair.teeth_pinion": 29,
                                             "gear_pair.teeth_gear": 41, "gear_pair.face_width_m": 0.030,
                                             "bearing.journal.diameter_m": 0.050, "ring.min_aperture_m": 0.070,
                                             "ring.thickness_m": 0.007})
    g = helical_geometry(big.gear_pair)
    res = derive(big)
    b = {x.name: x for x in res.bounds}
    assert res.feasible == res.checked == 1024
    assert b["ring.length_m"].high == pytest.approx(0.030)                       # the rim width
    assert 0.050 < b["ring.min_aperture_m"].low <= 0.051                         # above the journal
    assert b["groove.gear.diameter_m"].high <= 0.97 * g.root_diameter_gear_m
    assert b["groove.pinion.diameter_m"].high <= 0.9 * g.root_diameter_pinion_m
    assert res.band_m == pytest.approx(single_pitch_tolerance_m(big, 5), abs=1e-8)
    assert res.band_m > 4.99e-6                                                  # a bigger pinion: a wider tolerance
    # the located ring (48 mm bore) over these 50 mm journals cannot sit radially: the axial path only, said why
    small = derive(big.updated({"ring.min_aperture_m": 0.048}))
    b = {x.name: x for x in small.bounds}
    assert b["ring.load_path"].levels == ("axial",) and "cannot sit radially" in b["ring.load_path"].why
    assert small.feasible == small.checked

"""The shipped gearboxes' campaigns from scratch (``make test-slow``): ``--from-scratch --quick`` on
webgear/optimize/campaigns/aero.toml and marine.toml makes each campaign's own full-model data in its
design space, fits its own harmonic balance's correction on it, searches and verifies, and recommends a design the full
model verifies feasible and no worse than its baseline on the robust objective (the worst
imbalance over the timing-error band: +-3.25 um for aero, +-7.8 um for marine, whose 2077-cycle
forcing every stage solves at the default settings)."""

import json
from pathlib import Path

import pytest

from webgear.cli.main import main

pytestmark = pytest.mark.slow

CAMPAIGNS = Path(__file__).resolve().parents[2] / "webgear" / "optimize" / "campaigns"


def _quick_from_scratch(name, tmp_path, capsys):
    code = main(["campaign", "run", str(CAMPAIGNS / f"{name}.toml"), "--quick", "--from-scratch",
                 "--out", str(tmp_path / "run"), "--json"])
    assert code == 0, capsys.readouterr().err
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "complete"
    run = Path(out["run_dir"])
    assert json.loads((run / "data" / "initial" / "manifest.json").read_text())["counts"]["points"] == 48
    return out["summary"], run


# name: the base design's robust imbalance (full model, the -end of the band: README) and speed
BASELINES = {"aero": (0.201, 17500.0), "marine": (0.284, 1800.0)}


@pytest.mark.parametrize("name", BASELINES)
def test_campaign_from_scratch_recommends_a_verified_design_no_worse_than_the_baseline(name, tmp_path, capsys):
    s, run = _quick_from_scratch(name, tmp_path, capsys)
    rec, base = s["recommended"], s["baseline"]
    assert all(c["satisfied"] for c in rec["constraints"])
    assert rec["objective"]["verified"] <= base["objective"]["verified"]
    # the baseline is the design itself (Reynolds bearings in the verification, learned ones in the README's)
    robust, speed = BASELINES[name]
    assert base["params"]["ring.material"] == "beryllium_copper"
    assert base["objective"]["verified"] == pytest.approx(robust, abs=0.01)
    # the recommended file is the design with the verified ring and grooves
    from webgear.physics.design import load_design
    d = load_design(run / "recommended.toml")
    assert d.meta.name == name and d.operating.speed_rpm == speed
    assert d.ring.material == rec["params"]["ring.material"]
    assert d.groove.gear.diameter_m == pytest.approx(rec["params"]["groove.gear.diameter_m"], rel=1e-12)

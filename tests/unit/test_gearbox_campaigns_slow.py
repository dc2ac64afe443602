"""The shipped gearboxes' campaigns from scratch (``make test-slow``): ``--from-scratch --quick`` on
webgear/optimize/campaigns/aero.toml makes its own full-model data in the aero design space, trains a
surrogate on it, searches and verifies, and recommends a design the full model verifies feasible
and no worse than the aero baseline on the robust objective (the worst imbalance over the +-3.25 um
timing-error band)."""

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


def test_aero_campaign_from_scratch_recommends_a_verified_better_design(tmp_path, capsys):
    s, run = _quick_from_scratch("aero", tmp_path, capsys)
    rec, base = s["recommended"], s["baseline"]
    assert all(c["satisfied"] for c in rec["constraints"])
    assert rec["objective"]["verified"] <= base["objective"]["verified"]
    # the baseline is the aero design itself: its robust imbalance is the -3.25 um end of the band
    assert base["params"]["ring.material"] == "beryllium_copper"
    assert 0.15 < base["objective"]["verified"] < 0.25
    # the recommended file is the aero design with the verified ring and grooves
    from webgear.physics.design import load_design
    d = load_design(run / "recommended.toml")
    assert d.meta.name == "aero" and d.operating.speed_rpm == 17500.0
    assert d.ring.material == rec["params"]["ring.material"]
    assert d.groove.gear.diameter_m == pytest.approx(rec["params"]["groove.gear.diameter_m"], rel=1e-12)

"""A user's own hunting-tooth gearbox, end to end from the command line at the default settings:
`design init` with tooth counts whose forcing repeats after thousands of mesh cycles, `simulate`,
`campaign init`, and a from-scratch campaign on the file it wrote, with no setting changed."""

from __future__ import annotations

import json
import math

import pytest

from webgear.cli.main import main


@pytest.mark.slow
def test_an_own_hunting_tooth_gearbox_designs_from_scratch_at_the_defaults(tmp_path, capsys):
    z1, z2 = 47, 97                                     # coprime, both runouts: 4559 mesh cycles
    assert math.gcd(z1, z2) == 1
    box = tmp_path / "mine" / "box.toml"
    assert main(["design", "init", str(box), "--design", "located", "--set", f"gear_pair.teeth_pinion={z1}",
                 "--set", f"gear_pair.teeth_gear={z2}", "--set", "gear_pair.normal_module_m=0.001"]) == 0
    capsys.readouterr()
    assert main(["simulate", "--design", str(box), "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["status"] == "ok", r["message"]
    assert r["forcing_period"]["mesh_cycles"] == z1 * z2 and r["window_periods"] == z1 * z2
    camp = tmp_path / "mine" / "box_campaign.toml"
    assert main(["campaign", "init", "--design", str(box), "--out", str(camp)]) == 0
    assert main(["campaign", "check", str(camp)]) == 0
    capsys.readouterr()
    code = main(["campaign", "run", str(camp), "--quick", "--from-scratch", "--out", str(tmp_path / "run"), "--json"])
    assert code == 0, capsys.readouterr().err
    s = json.loads(capsys.readouterr().out)
    assert s["status"] == "complete"
    rec, base = s["summary"]["recommended"], s["summary"]["baseline"]
    assert rec["objective"]["verified"] <= base["objective"]["verified"]

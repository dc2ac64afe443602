"""[gear_pair.errors]: defaults, the moved lead slopes, bad values, and --set on the commands."""

import copy
import json
import tomllib

import pytest
from numpy.testing import assert_allclose

from webgear.physics.design import Design, reference_design
from webgear.physics.errors import DesignError
from webgear.cli.main import main


@pytest.fixture
def raw():
    return copy.deepcopy(tomllib.loads(reference_design().to_toml()))


def test_errors_default_to_none_and_round_trip(ref, raw):
    e = ref.gear_pair.errors
    assert (e.timing_error_m, e.runout_pinion_m, e.runout_gear_m, e.lead_slope_m) == (0.0, 0.0, 0.0, 0.0)
    d = ref.updated({"gear_pair.errors.timing_error_m": 7e-6, "gear_pair.errors.runout_gear_phase_deg": 45.0})
    again = Design.from_dict(tomllib.loads(d.to_toml()))
    assert again == d
    assert_allclose(again.gear_pair.errors.runout_gear_phase_rad, 0.785398163397, rtol=1e-12)


def test_lead_slope_in_the_old_place_warns_and_moves(raw):
    raw["gear_pair"]["modifications"]["lead_slope_m"] = 5e-6
    with pytest.warns(FutureWarning, match=r"gear_pair\.errors\.lead_slope_m"):
        d = Design.from_dict(raw)
    assert d.gear_pair.errors.lead_slope_m == 5e-6
    assert "lead_slope_m" not in d.to_dict()["gear_pair"]["modifications"]


def test_lead_slope_in_both_places_is_a_problem(raw):
    raw["gear_pair"]["modifications"]["lead_slope_m"] = 5e-6
    raw["gear_pair"]["errors"]["lead_slope_m"] = 3e-6
    with pytest.raises(DesignError) as info:
        Design.from_dict(raw)
    assert [p.field for p in info.value.problems] == ["gear_pair.modifications.lead_slope_m"]


@pytest.mark.parametrize("changes, field, phrase", [
    ({"gear_pair.errors.timing_error_m": 60e-6}, "gear_pair.errors.timing_error_m", "closes the backlash"),
    ({"gear_pair.errors.timing_error_m": -61e-6}, "gear_pair.errors.timing_error_m", "closes the backlash"),
    ({"gear_pair.errors.runout_pinion_m": 20e-6, "gear_pair.errors.runout_gear_m": 10e-6},
     "gear_pair.errors.runout_pinion_m", "closes the backlash"),
    ({"gear_pair.errors.runout_gear_m": -1e-6}, "gear_pair.errors.runout_gear_m", ">= 0"),
    ({"gear_pair.errors.runout_pinion_phase_deg": 360.0}, "gear_pair.errors.runout_pinion_phase_deg", "[0, 360)"),
    ({"gear_pair.errors.runout_gear_phase_deg": -10.0}, "gear_pair.errors.runout_gear_phase_deg", "[0, 360)"),
    ({"gear_pair.errors.timing_error_m": "ten"}, "gear_pair.errors.timing_error_m", "number"),
    ({"gear_pair.errors.timing_eror_m": 1e-6}, "gear_pair.errors.timing_eror_m", "not a known key"),
])
def test_bad_errors_are_reported(ref, changes, field, phrase):
    with pytest.raises(DesignError) as info:
        ref.updated(changes)
    probs = {p.field: p for p in info.value.problems}
    assert field in probs, probs
    assert phrase in probs[field].allowed + (probs[field].hint or "")


def test_errors_within_the_backlash_are_accepted(ref):
    d = ref.updated({"gear_pair.errors.timing_error_m": -30e-6, "gear_pair.errors.runout_pinion_m": 10e-6,
                     "gear_pair.errors.runout_gear_m": 4e-6})  # 30 + 2 (14) = 58 um < 60 um
    assert d.gear_pair.errors.timing_error_m == -30e-6


def test_set_works_on_design_commands(capsys):
    assert main(["design", "show", "--json", "--set", "gear_pair.errors.timing_error_m=10e-6"]) == 0
    out = json.loads(capsys.readouterr().out)
    text = json.dumps(out)
    assert "timing_error_m" in text and "1e-05" in text
    assert main(["mesh", "--json", "--set", "gear_pair.errors.timing_error_m=10e-6"]) == 0
    capsys.readouterr()
    assert main(["simulate", "--mesh", "constant", "--bearing", "short", "--no-lyapunov", "--json",
                 "--set", "gear_pair.errors.timing_error_m=10e-6"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["status"] == "ok"


def test_bad_error_on_the_command_line_exits_2(capsys):
    assert main(["design", "check", "--set", "gear_pair.errors.timing_error_m=1e-4"]) == 2
    err = capsys.readouterr().err
    assert "gear_pair.errors.timing_error_m" in err and "backlash" in err
    assert main(["simulate", "--set", "gear_pair.errors.runout_gear_phase_deg=400"]) == 2
    assert "runout_gear_phase_deg" in capsys.readouterr().err

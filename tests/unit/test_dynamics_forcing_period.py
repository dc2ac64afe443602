"""Long forcing periods: hunting-tooth pairs (coprime tooth counts with both runouts repeat after
z1 z2 mesh cycles) solve at their true period by default, a period above the limit is refused
before any integration, and a run that does not settle says what its steady test reached.

The pairs are the located design with other tooth counts (valid as they are: the design
validator accepts them); contact-line mesh and short bearings where the physics values are not
the point.
"""

import json
import math

import numpy as np
import pytest

from webgear.cli.main import main
from webgear.physics.design import shipped_design
from webgear.physics.dynamics import integrate, plan
from webgear.physics.dynamics.excitation import forcing_period
from webgear.physics.dynamics.model import build_model
from webgear.physics.dynamics.settings import ModelOptions, SolverSettings
from webgear.physics.errors import InputError

FAST = SolverSettings(lyapunov=False, record_series=False)
CHEAP = ModelOptions(mesh="contact_line", bearing="short")


def _pair(z1: int, z2: int):
    return shipped_design("located").updated({"gear_pair.teeth_pinion": z1, "gear_pair.teeth_gear": z2})


@pytest.mark.parametrize("z1, z2", [(25, 34), (29, 43), (31, 67), (47, 97)])
def test_hunting_pairs_with_both_runouts_repeat_after_z1_z2(z1, z2):
    f = forcing_period(_pair(z1, z2))
    assert math.gcd(z1, z2) == 1 and f.mesh_cycles == z1 * z2
    parts = dict(f.parts)
    assert parts["pinion_runout"] == z1 and parts["gear_runout"] == z2 and parts["input_torque_fluctuation"] == z1
    assert parts["output_torque_fluctuation"] * 4 == z2        # blade order 4 of one gear revolution
    assert f.to_dict()["gear_runout_mesh_cycles"] == z2 and f"{z1 * z2} mesh cycles = lcm(1, " in f.text()


def test_period_parts_without_runout_or_fluctuation():
    d = shipped_design("reference")                       # no runout: lcm(25, 34 / 4) = 425
    assert forcing_period(d).mesh_cycles == 425
    assert forcing_period(d, fluctuations=False).mesh_cycles == 1 and forcing_period(d, fluctuations=False).parts == ()
    m = build_model(d, options=ModelOptions(mesh="constant", bearing="short", fluctuations=False))
    assert m.forcing_period.mesh_cycles == 1


def test_a_1247_cycle_pair_settles_at_its_true_period_by_default():
    r = integrate.solve(build_model(_pair(29, 43), options=CHEAP), FAST)
    assert r.status[0] == "ok" and r.motion[0] == "period-1", r.message[0]
    assert r.forcing_period_mesh_cycles[0] == 1247 and r.window_periods[0] == 1247
    assert r.motion_period_forcing_periods[0] == 1
    # a run costs one window and the start-up transient (the linear periodic start is close)
    assert r.transient_periods[0] < 200


def test_a_pair_near_10000_cycles_solves_at_the_default_settings():
    d = _pair(97, 103)                                   # 9991 mesh cycles, both runouts
    r = integrate.solve(build_model(d, options=CHEAP), SolverSettings(lyapunov=False))
    assert r.status[0] == "ok" and r.forcing_period_mesh_cycles[0] == 97 * 103, r.message[0]
    assert r.window_periods[0] == 9991 and r.series_periods[0] == 9991     # the whole window's series kept
    # its start-up transient (about 1900 mesh periods) fits in the default cap's room of 2 L0,
    # where the old cap of 3000 periods could not even hold the lag
    assert 3000 < r.transient_periods[0] + 9991 < 3 * 9991 and r.motion_period_forcing_periods[0] >= 1


def test_the_default_transient_cap_leaves_room_for_the_true_period():
    assert FAST.max_transient_periods is None
    assert plan.transient_cap(None, 850, 50) == 3000          # the shipped 850-cycle design: unchanged
    assert plan.transient_cap(None, 4559, 50) == 3 * 4559
    assert plan.transient_cap(None, 850, 5000) == 5000 + 2 * 850   # a late start keeps its room
    assert plan.transient_cap(40, 4559, 10) == 40                  # a given cap is used as given
    s = plan.model_system(build_model(_pair(47, 97), options=CHEAP), FAST)
    assert (s.L0, s.max_transient, s.n_window) == (4559, 3 * 4559, 4559)


def test_a_period_above_the_limit_is_refused_before_integrating(monkeypatch):
    def never(*a, **k):
        raise AssertionError("integrated")
    monkeypatch.setattr(integrate, "run_packed", never)
    m = build_model(_pair(47, 97), options=CHEAP)
    with pytest.raises(InputError) as e:
        integrate.solve(m, FAST.updated(max_common_period=4000))
    (p,) = e.value.problems
    text = str(p)
    assert p.value == 4559 and "gear_pair.teeth_pinion 47" in text and "gear_pair.teeth_gear 97" in text
    assert "settings.max_common_period = 4000" in text and "gear runout 97 (one gear revolution)" in text
    assert "raise settings.max_common_period to at least 4559" in text


def test_cli_refuses_a_long_period_in_one_line(capsys):
    code = main(["simulate", "--bearing", "short", "--mesh", "contact_line", "--set", "gear_pair.teeth_pinion=47",
                 "--set", "gear_pair.teeth_gear=97", "--design", "located", "--solver", "max_common_period=4000"])
    out, err = capsys.readouterr()
    lines = [ln for ln in err.splitlines() if ln.startswith("webgear: error")]
    assert code == 2 and len(lines) == 1 and "4559" in lines[0] and "Traceback" not in err


def test_simulate_json_and_design_show_state_the_period_and_its_parts(capsys):
    keys = ["--set", "gear_pair.teeth_pinion=29", "--set", "gear_pair.teeth_gear=43"]
    assert main(["design", "show", "located", *keys, "--json"]) == 0
    fp = json.loads(capsys.readouterr().out)["forcing_period"]
    assert fp["mesh_cycles"] == 1247 and fp["pinion_runout_mesh_cycles"] == 29 and fp["gear_runout_mesh_cycles"] == 43
    assert fp["output_torque_fluctuation_mesh_cycles"] == 43 / 4
    code = main(["simulate", "--design", "located", *keys, "--bearing", "short", "--mesh", "contact_line",
                 "--no-lyapunov", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["status"] == "ok" and out["forcing_period_mesh_cycles"] == 1247
    assert out["forcing_period"]["mesh_cycles"] == 1247 and "gear runout 43" in out["forcing_period"]["made_of"]


def test_a_run_that_does_not_settle_says_what_its_test_reached():
    m = build_model(shipped_design("located"), options=CHEAP)
    r = integrate.solve(m, FAST.updated(steady_tol=1e-15))
    msg = r.message[0]
    assert r.status[0] == "not_steady" and r.transient_periods[0] == 3000
    assert "settings.steady_tol = 1e-15" in msg and "L0 = 850 mesh cycles" in msg and "could not pass" not in msg
    best = float(msg.split("max|s_k - s_(k - lag)| was ")[1].split(" ")[0])
    last = float(msg.split("the last at lag L0 ")[1].split(",")[0])
    # the motion is periodic (it settles at the default tolerance): the residuals are small but
    # not below 1e-15
    assert 1e-15 < best <= last < 2e-4
    # a cap too short for the forcing period: said so, and the test never compared
    short = integrate.solve(m, FAST.updated(max_transient_periods=100))
    assert short.status[0] == "not_steady" and short.transient_periods[0] == 100
    assert "shorter than the forcing period and the test's confirming periods, 859" in short.message[0]
    assert "never compared samples L0 = 850 mesh periods apart" in short.message[0]


def test_a_long_recording_keeps_the_windows_last_periods(monkeypatch):
    m = build_model(shipped_design("located"), options=CHEAP)
    st = FAST.updated(record_series=True)
    full = integrate.solve(m, st)
    N = int(full.steps_per_mesh[0])
    monkeypatch.setattr(plan, "MAX_SERIES_STEPS", 100 * N + 7)
    cut = integrate.solve(m, st)
    assert full.series_periods[0] == 850 and cut.series_periods[0] == 100
    assert cut.window_periods[0] == 850 and np.array_equal(cut.dlc, full.dlc)     # the metrics see the whole window
    for k in ("mesh_force_1_N", "ring_torque_2_Nm"):
        assert np.array_equal(cut.series[k][0], full.series[k][0][-100 * N:])
    assert cut.series["t_s"].size == 100 * N


def test_a_sweep_and_a_dataset_point_solve_a_1247_cycle_pair(tmp_path):
    from webgear.physics.datagen.response_run import make_full
    from webgear.physics.dynamics.sweep import sweep
    d = _pair(29, 43)
    sr = sweep(d, "speed_rpm", [7000.0, 8000.0], options=CHEAP, settings=FAST, chunk=None)
    assert list(sr.response.status) == ["ok", "ok"] and set(sr.response.forcing_period_mesh_cycles) == {1247}
    base = tmp_path / "hunting.toml"
    base.write_text(d.to_toml())
    ev = make_full({"base_design": str(base), "bearing": "short", "options": {"mesh": "contact_line"}})
    res = ev({"ring.thickness_m": np.array([0.004]), "operating.power_kW": np.array([90.0])})
    assert res["status"][0] == "ok" and res["window_periods"][0] == 1247, res.get("error")

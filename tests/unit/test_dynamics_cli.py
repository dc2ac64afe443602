"""webgear simulate / sweep: JSON keys and values (hand numbers, balances), files, errors."""

import json
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.physics.materials import builtin_materials
from webgear.physics.ring import torsional_stiffness_exact
from webgear.cli.main import main

KEYS = ("dlc", "lsc", "imbalance", "mean_mesh_force_N", "max_mesh_force_N", "rms_acceleration_m_per_s2",
        "contact_loss_fraction", "motion", "status")


def test_simulate_json_against_hand_numbers_and_balances(capsys, ref):
    """``webgear simulate --json`` on the reference design (100 kW, 8000 rpm, z 25/34, 4 blades).
    The documented keys are there, and their values meet references the solver does not set:

    * F_static = T_half / (r_1 cos alpha_n cos beta) by the reference-circle route: T_half =
      1e5 / (2 * 837.758) = 59.6831 N m, r_1 = 27.5844 mm, F_t = 2163.65 N, F_n = 2540.537 N;
    * the forcing repeats after N mesh cycles with N / 25 (input turns) and N * 4 / 34 (blade
      passes) whole numbers: N = lcm(25, 17) = 425;
    * the ring's static wind-up is T_ring / k_t: T_ring = T_in * 34 / 25 / 2 = 81.1690 N m and
      k_t from the closed form of the cone's torsion integral (``torsional_stiffness_exact``);
    * over a whole periodic window the mean mesh force balances the input torque (the means of
      the accelerations and of the damping force c_m d(delta)/dt vanish): mean F_i = F_static,
      1e-4 (a discretisation error: measured 2.3e-5 at 48 steps per mesh, 1.8e-7 at 96);
    * energy: input - output + mesh excitation + circulatory = dissipated, to 1 % of the
      dissipation (measured 0.4 % at 48 steps, 0.09 % at 96: discretisation of the averages);
    * mirror symmetry (no stagger, no errors): the two halves' mean forces agree to 1e-6
      (measured 4e-9) and the static shares are 1/2 each to 1e-9;
    * the lowest force stays > 0, so the teeth never separate: contact loss fraction 0."""
    rc = main(["simulate", "--mesh", "contact_line", "--bearing", "short", "--no-lyapunov", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0
    for k in KEYS:
        assert k in out
    for k in ("dlc", "lsc", "mean_mesh_force_N", "max_mesh_force_N", "rms_acceleration_m_per_s2"):
        assert len(out[k]) == 2
    assert out["status"] == "ok" and out["motion"].startswith("period-")

    assert_allclose([out["speed_rpm"], out["power_kW"]], [8000.0, 100.0], rtol=1e-12)
    Fs = 2540.537
    assert_allclose(out["static_mesh_force_N"], Fs, rtol=1e-6)
    assert out["forcing_period_mesh_cycles"] == 425 and out["window_periods"] % 425 == 0
    r = ref.ring
    k_t = torsional_stiffness_exact(r.length_m, r.big_inner_radius_m, r.thickness_m, r.cone_angle_rad,
                                    builtin_materials()["silicone_rubber"].G)
    T_ring = 1e5 / (8000 * 2 * math.pi / 60) * 34 / 25 / 2
    assert_allclose(T_ring, 81.1690, rtol=1e-6)
    # signed in the JSON (the sense of the model's ring DOF; negative here), a magnitude in design show
    assert_allclose(np.abs(out["static_ring_windup_deg"]), math.degrees(T_ring / k_t), rtol=1e-9)

    assert_allclose(out["mean_mesh_force_N"], [Fs, Fs], rtol=1e-4)
    assert_allclose(out["mean_mesh_force_N"][0], out["mean_mesh_force_N"][1], rtol=1e-6)
    assert_allclose(out["static_mesh_share"], [0.5, 0.5], rtol=1e-9)
    assert all(lo < m < hi for lo, m, hi in zip(out["min_mesh_force_N"], out["mean_mesh_force_N"],
                                                 out["max_mesh_force_N"]))
    assert min(out["min_mesh_force_N"]) > 0 and out["contact_loss_fraction"] == [0.0, 0.0]
    # DLC is max F / F_static (the documented definition) with the hand F_static
    assert_allclose(out["dlc"], np.array(out["max_mesh_force_N"]) / Fs, rtol=1e-6)
    dl = out["dlc"]
    assert_allclose(out["imbalance"], abs(dl[0] - dl[1]) / np.mean(dl), rtol=1e-12)
    p = out["power_W"]
    assert_allclose(p["input"], 1e5, rtol=1e-5)   # T w plus the fluctuating torques' small work (1.1e-6)
    assert_allclose(p["input"] - p["output"] + p["mesh_excitation"] + p["circulatory"], p["dissipated"], rtol=0.01)


def test_sweep_csv_and_table(tmp_path, capsys):
    csv_path = tmp_path / "s.csv"
    rc = main(["sweep", "--param", "web_mass_factor", "--values", "0.5,2", "--mesh", "constant",
               "--bearing", "short", "--no-lyapunov", "--csv", str(csv_path)])
    assert rc == 0
    lines = csv_path.read_text().splitlines()
    assert len(lines) == 3 and lines[0].startswith("web_mass_factor,initial_condition,status")
    assert "web.mass_factor" in capsys.readouterr().out
    rc = main(["sweep", "--param", "web_mass_factor", "--values", "1", "--mesh", "constant", "--csv", str(csv_path)])
    assert rc == 2  # refuses to overwrite
    assert "--force" in capsys.readouterr().err


@pytest.mark.parametrize("argv,field", [
    (["simulate", "--material", "unobtainium"], "ring.material"),
    (["simulate", "--speed-rpm", "-5"], "speed_rpm"),
    (["sweep", "--param", "speed_rpm"], "--from/--to"),
    (["sweep", "--param", "gear_pair.nonsense", "--values", "1"], "gear_pair.nonsense"),
])
def test_bad_input_is_one_clear_line(argv, field, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert field in err and "Traceback" not in err


def test_mesh_damping_flag(capsys):
    """``--mesh-damping contact`` reaches the model: on the located design at 1 kW half 1 never
    touches, so its mesh force is exactly zero (with the default the damping alone pushes it);
    a value outside the two is refused in one line naming the flag."""
    base = ["simulate", "--design", "located", "--power-kW", "1", "--no-lyapunov", "--json"]
    out = {}
    for md in ("always", "contact"):
        assert main(base + ["--mesh-damping", md]) == 0
        out[md] = json.loads(capsys.readouterr().out)
        assert out[md]["status"] == "ok" and out[md]["contact_loss_fraction"][0] == 1.0
    assert out["contact"]["max_mesh_force_N"][0] == 0.0 and out["contact"]["dlc"][0] == 0.0
    assert out["always"]["max_mesh_force_N"][0] > 0.0
    with pytest.raises(SystemExit) as e:
        main(["simulate", "--mesh-damping", "sometimes"])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert "--mesh-damping" in err and "Traceback" not in err

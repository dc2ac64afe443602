"""``webgear bearing`` commands."""

import json
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from webgear.cli.main import main


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_solve_and_coefficients_agree_with_a_hand_sommerfeld_number(capsys):
    """``bearing solve`` on the reference bearing (D 40 mm, L 20 mm, c 40 um, mu 0.02 Pa s, no
    grooves) at W = 2000 N, 8000 rpm. By hand: S = mu N L D (R/c)^2 / W
    = 0.02 * (400/3) * 0.020 * 0.040 * 500^2 / 2000 = 4/15 (0.266667) exactly. ``bearing
    coefficients`` at the eccentricity ``solve`` found must give back that S (the two commands
    meet only through the physics), and the SI stiffness is K c / W scaled by W / c."""
    s_hand = 4 / 15
    sol = _json(capsys, ["bearing", "solve", "--load-N", "2000", "--speed-rpm", "8000", "--json"])
    # the search runs on static solves (no sub-cell boundary refinement); the final solve has it:
    # S of the result meets the target to ~2e-7
    assert_allclose(sol["sommerfeld"], s_hand, rtol=1e-6)
    assert_allclose(sol["min_film_m"], 40e-6 * (1 - sol["eccentricity"]), rtol=1e-12)
    co = _json(capsys, ["bearing", "coefficients", "--ld", "0.5", "--eccentricity", repr(sol["eccentricity"]),
                        "--json"])
    # the same film solve at the same e (cold, deterministic): equal to round-off
    assert_allclose(co["sommerfeld"], sol["sommerfeld"], rtol=1e-12)
    assert_allclose(co["attitude_deg"], sol["attitude_deg"], atol=1e-9)
    # the SI matrices scale with the load the film carries at that e (2000 N to the same ~2e-7)
    w = sol["load_N"]
    assert_allclose(w, 2000.0, rtol=1e-6)
    assert_allclose(np.array(sol["K_load_N_per_m"]), np.array(co["K"]) * w / 40e-6, rtol=1e-12)
    omega = 8000 * 2 * math.pi / 60
    assert_allclose(np.array(sol["C_load_Ns_per_m"]), np.array(co["C"]) * w / (40e-6 * omega), rtol=1e-12)


def test_thrust_json(capsys):
    out = _json(capsys, ["bearing", "thrust", "--json"])
    assert out["damping_Ns_per_m"] > 0 and out["static_stiffness_N_per_m"] == 0.0


def test_sweep_writes_csv_and_figure(tmp_path, capsys):
    csv, png = tmp_path / "s.csv", tmp_path / "s.png"
    assert main(["bearing", "sweep", "--points", "3", "--eccentricities", "0.5", "--csv", str(csv),
                 "--plot", str(png)]) == 0
    assert csv.read_text().count("\n") == 1 + 3 + 3 and png.stat().st_size > 10000
    # finished output is not replaced unless asked
    assert main(["bearing", "sweep", "--points", "3", "--csv", str(csv)]) == 2
    assert "exists already" in capsys.readouterr().err


@pytest.mark.parametrize("argv", [
    ["bearing", "coefficients", "--ld", "0.5", "--eccentricity", "1.0"],
    ["bearing", "coefficients", "--ld", "0", "--eccentricity", "0.5"],
    ["bearing", "solve", "--load-N", "1e8", "--speed-rpm", "100"],
    ["bearing", "solve", "--load-N", "2000", "--set", "bearing.journal.radial_clearance_m=-1"],
])
def test_bad_input_is_one_line_and_exit_2(capsys, argv):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("webgear: error:") and "Traceback" not in err
